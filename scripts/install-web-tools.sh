#!/usr/bin/env bash
# Install what the web explorer needs to build and test, skipping whatever is already there
# (each step is version-guarded, so a warm machine does nothing). Idempotent.
#   trunk 0.21.14, wasm-bindgen-cli 0.2.130 (= the crate's pinned wasm-bindgen),
#   the wasm32 target, Debian's chromium + chromedriver, playwright-core (tests/e2e),
#   Debian's GNU parallel (the regime-map recipe, tests/map_cli.rs), binaryen's wasm-opt
#   (npm, tools/web: Trunk shrinks both wasm files with it).
set -euo pipefail
cd "$(dirname "$0")/.."

TRUNK_VERSION=0.21.14
WASM_BINDGEN_VERSION=0.2.130
export PATH="$HOME/.cargo/bin:$PATH"
SUDO=""
if [ "$(id -u)" != 0 ] && command -v sudo >/dev/null; then SUDO=sudo; fi

say() { printf '[install-web-tools] %s\n' "$*"; }

if rustup target list --installed 2>/dev/null | grep -qx wasm32-unknown-unknown; then
  say "wasm32-unknown-unknown: present"
else
  say "adding the wasm32-unknown-unknown target"
  rustup target add wasm32-unknown-unknown
fi

if trunk --version 2>/dev/null | grep -q " ${TRUNK_VERSION}\$"; then
  say "trunk ${TRUNK_VERSION}: present"
else
  say "installing trunk ${TRUNK_VERSION} (about 9 minutes on 2 cores)"
  cargo install --locked "trunk@${TRUNK_VERSION}"
fi

if wasm-bindgen --version 2>/dev/null | grep -q " ${WASM_BINDGEN_VERSION}\$" &&
   wasm-bindgen-test-runner --version 2>/dev/null | grep -q " ${WASM_BINDGEN_VERSION}\$"; then
  say "wasm-bindgen-cli ${WASM_BINDGEN_VERSION}: present"
else
  # Not --locked: its lock file wants a webpki-roots the registry here lacks (DESIGN.md).
  say "installing wasm-bindgen-cli ${WASM_BINDGEN_VERSION} (about 5 minutes)"
  cargo install --force "wasm-bindgen-cli@${WASM_BINDGEN_VERSION}"
fi

if [ -x /usr/bin/chromium ] && [ -x /usr/bin/chromedriver ]; then
  say "chromium + chromedriver: present"
else
  say "installing Debian's chromium and chromium-driver"
  $SUDO apt-get update
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y chromium chromium-driver
fi

if parallel --version 2>/dev/null | head -n 1 | grep -q '^GNU parallel'; then
  say "GNU parallel: present"
else
  say "installing Debian's parallel (GNU parallel)"
  $SUDO apt-get update
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y parallel
fi

want_pw=$(node -e 'console.log(require("./tests/e2e/package.json").dependencies["playwright-core"])')
have_pw=$(node -e 'try{console.log(require("./tests/e2e/node_modules/playwright-core/package.json").version)}catch(e){console.log("")}')
want_axe=$(node -e 'console.log(require("./tests/e2e/package.json").dependencies["axe-core"] || "")')
have_axe=$(node -e 'try{console.log(require("./tests/e2e/node_modules/axe-core/package.json").version)}catch(e){console.log("")}')
if [ "$have_pw" = "$want_pw" ] && [ "$have_axe" = "$want_axe" ]; then
  say "playwright-core ${want_pw}, axe-core ${want_axe}: present"
else
  say "installing playwright-core ${want_pw} and axe-core ${want_axe} in tests/e2e (no browser download)"
  (cd tests/e2e && PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 npm ci --no-audit --no-fund)
fi
want_binaryen=$(node -e 'console.log(require("./tools/web/package.json").dependencies.binaryen)')
have_binaryen=$(node -e 'try{console.log(require("./tools/web/node_modules/binaryen/package.json").version)}catch(e){console.log("")}')
if [ "$have_binaryen" = "$want_binaryen" ]; then
  say "binaryen ${want_binaryen} (wasm-opt): present"
else
  # npm's binaryen, not Debian's: Debian's 108 breaks the release page (DESIGN.md).
  say "installing binaryen ${want_binaryen} (wasm-opt) in tools/web"
  (cd tools/web && npm ci --no-audit --no-fund)
fi
say "done"
