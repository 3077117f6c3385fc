#!/usr/bin/env bash
# Every test, from a fresh clone: installs what is missing (version-guarded, so a warm machine
# skips it), then formatting, lints, the wasm32 build of the science, the native tests (unit,
# science, CLI, protocol, TVMS), the browser tests (wasm-bindgen-test in headless Chromium)
# and the end-to-end test of the built page (Playwright + Debian's Chromium).
# Ends with one "N passed, N failed" line; exits non-zero on the first failure.
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="$HOME/.cargo/bin:$PATH"
log=$(mktemp)
trap 'rm -f "$log"' EXIT
step() { printf '\n==> %s\n' "$*"; }

step "tools"
bash scripts/install-web-tools.sh
rustup component add rustfmt clippy >/dev/null 2>&1 || true

step "cargo fetch"
cargo fetch --locked

step "cargo fmt --check"
cargo fmt --all -- --check

step "cargo clippy (native, all targets)"
cargo clippy --locked --all-targets -- -D warnings

step "cargo clippy (wasm32: library and binaries)"
cargo clippy --locked --target wasm32-unknown-unknown --lib --bins -- -D warnings

step "cargo build --lib --target wasm32-unknown-unknown"
cargo build --locked --lib --target wasm32-unknown-unknown

step "cargo doc (native and wasm32; every public item documented, links resolve)"
RUSTDOCFLAGS="-D warnings" cargo doc --locked --no-deps --lib
RUSTDOCFLAGS="-D warnings" cargo doc --locked --no-deps --lib --target wasm32-unknown-unknown

step "native tests"
cargo test --locked 2>&1 | tee -a "$log"

step "browser tests (wasm-bindgen-test, headless Chromium)"
bash scripts/test-browser.sh 2>&1 | tee -a "$log"

step "end-to-end test (built page in headless Chromium)"
bash scripts/e2e.sh 2>&1 | tee -a "$log"

sum() { grep -Eo '[0-9]+' | awk '{ s += $1 } END { print s + 0 }'; }
passed=$(grep -Eo '(test result: ok\.|e2e:) [0-9]+ passed' "$log" | grep -Eo '[0-9]+ passed' | sum)
failed=$(grep -Eo '(test result: [a-zA-Z]+\.|e2e:) [0-9]+ passed; [0-9]+ failed|e2e: [0-9]+ passed, [0-9]+ failed' "$log" | grep -Eo '[0-9]+ failed' | sum)
printf '\nall: %s passed, %s failed\n' "${passed:-0}" "${failed:-0}"
