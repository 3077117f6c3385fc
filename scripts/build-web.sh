#!/usr/bin/env bash
# Build the explorer page into dist/ (release, offline: nothing is downloaded), the publishable
# build: scripts/check-dist.sh then checks that it carries no development live-reload client.
# (scripts/serve.sh builds into target/serve-dist/, never here.)
set -euo pipefail
cd "$(dirname "$0")/.."
# Trunk finds wasm-opt on PATH (Trunk.toml pins its version).
export PATH="$PWD/tools/web/node_modules/.bin:$HOME/.cargo/bin:$PATH"
cargo fetch --locked
trunk build --release --offline "$@"
bash scripts/check-dist.sh dist
