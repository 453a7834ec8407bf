#!/usr/bin/env bash
# Benchmarks: the standard cases natively and in wasm (headless Chromium), the page's weight and
# its time to first paint and first plot, each view's default computation in the page, and the
# train cases as the page runs them (two workers).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh --browser
scripts/dist.sh >/dev/null 2>&1
cargo run --release --quiet --example bench
node scripts/bench-browser.mjs
