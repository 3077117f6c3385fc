#!/usr/bin/env bash
# Install what is missing, then serve the explorer at http://127.0.0.1:8080/ (trunk serve).
# A development build: Trunk adds its live-reload client (a websocket to the serving address),
# which fails on every load once copied to a static host. So it is built into its own folder,
# target/serve-dist/, never dist/: dist/ is only ever scripts/build-web.sh's publishable build.
# The page registers its offline copy (service worker, scripts/post-build.sh) here too: after a
# rebuild, Trunk's auto-reload shows the cached build with an "updated — reload" notice; click it
# (or use a private window) to see the new build.
set -euo pipefail
cd "$(dirname "$0")/.."
# Trunk finds wasm-opt on PATH (Trunk.toml pins its version).
export PATH="$PWD/tools/web/node_modules/.bin:$HOME/.cargo/bin:$PATH"
bash scripts/install-web-tools.sh
cargo fetch --locked
exec trunk serve --release --offline --dist target/serve-dist "$@"
