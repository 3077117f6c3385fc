#!/usr/bin/env bash
# End-to-end tests: build dist/ (unless SKIP_BUILD=1) and the CLI (for the sweep parity check),
# then drive the page in headless Debian Chromium with Playwright: tests/e2e/e2e.mjs (live
# panel), then tests/e2e/sweep.mjs (sweeps, presets, zoom, export, parity with `hcrg
# bifurcation`), tests/e2e/stiffness.mjs (mesh-stiffness panel), tests/e2e/deploy.mjs (served
# from the root and from nested paths, opened from file://, a wasm that fails to load),
# tests/e2e/offline.mjs (service worker: offline reload, "updated — reload") and
# tests/e2e/hostile.mjs (200 garbled URL hashes). Each prints one "e2e: N passed, M failed"
# line. Screenshots: tests/e2e/screenshots/, docs/fig4-page.png, docs/fig7b-page.png.
# The soak test is separate: scripts/soak.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="$HOME/.cargo/bin:$PATH"
if [ "${SKIP_BUILD:-0}" != 1 ]; then bash scripts/build-web.sh; fi
cargo build --locked --release --bin hcrg
if [ ! -d tests/e2e/node_modules/playwright-core ] || [ ! -d tests/e2e/node_modules/axe-core ]; then
  (cd tests/e2e && PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 npm ci --no-audit --no-fund)
fi
status=0
node tests/e2e/e2e.mjs dist || status=1
node tests/e2e/sweep.mjs dist target/release/hcrg || status=1
node tests/e2e/stiffness.mjs dist target/release/hcrg || status=1
node tests/e2e/deploy.mjs dist || status=1
node tests/e2e/offline.mjs dist || status=1
node tests/e2e/hostile.mjs dist || status=1
# Issue 13: worker faults (killed live / sweep workers, solver panic) and edge values.
node tests/e2e/faults.mjs dist || status=1
node tests/e2e/edges.mjs dist || status=1
# Issue 12: the classroom (typed values applied on Enter / blur / pause; banners).
node tests/e2e/classroom.mjs dist || status=1
node tests/e2e/design.mjs dist target/release/hcrg || status=1
node tests/e2e/map.mjs dist target/release/hcrg || status=1
node tests/e2e/kv.mjs dist || status=1
# Issue 12 item 3: the guided tours (stories).
node tests/e2e/stories.mjs dist || status=1
# Issue 12 item 4: the mesh canvas. (Item 6, the Ω drag at 4× CPU throttle, is a speed
# target: it runs in scripts/bench-web.sh, as the brief keeps speed targets in benchmarks.)
node tests/e2e/mesh.mjs dist || status=1
node tests/e2e/units.mjs dist target/release/hcrg || status=1
# Issue 11 item 5: the operating point's rpm row under Ω.
node tests/e2e/oppoint.mjs dist target/release/hcrg || status=1
exit $status
