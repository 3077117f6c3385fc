#!/usr/bin/env bash
# End-to-end tests: build dist/ (unless SKIP_BUILD=1; a dist/ given is checked to be a
# publishable build, scripts/check-dist.sh) and the CLI (for the sweep parity check),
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
if [ "${SKIP_BUILD:-0}" != 1 ]; then bash scripts/build-web.sh; else bash scripts/check-dist.sh dist; fi
cargo build --locked --release --bin hcrg
if [ ! -d tests/e2e/node_modules/playwright-core ] || [ ! -d tests/e2e/node_modules/axe-core ]; then
  (cd tests/e2e && PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 npm ci --no-audit --no-fund)
fi
status=0
# The page tests in order, each given dist/ and the CLI (those with parity checks use it):
# worker faults (killed live / sweep workers, solver panic) and edge values; the classroom
# (typed values applied on Enter / blur / pause; banners), guided tours (stories) and mesh
# canvas (the Ω drag at 4× CPU throttle is a speed target: it runs in scripts/bench-web.sh,
# with the other speed targets); the operating-point rpm row under Ω (oppoint); the orbit
# continuation (branch: the S-curve, parity with `hcrg branch`); the basins of attraction
# (basins: parity with `hcrg basins --csv` and its fractions); the design study (study:
# parity with `hcrg design` and `hcrg campbell`).
for t in e2e sweep stiffness deploy offline hostile faults edges classroom design map kv \
  stories mesh units oppoint branch basins study; do
  node "tests/e2e/$t.mjs" dist target/release/hcrg || status=1
done
exit $status
