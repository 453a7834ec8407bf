#!/usr/bin/env bash
# Benchmarks of the standard cases (www/bench-cases.json): native, then wasm in headless Chromium.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh --browser
scripts/build-web.sh >/dev/null 2>&1
cargo run --release --quiet --example bench
node scripts/bench-browser.mjs
