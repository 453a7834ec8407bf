#!/usr/bin/env bash
# Rewrites the pins after a deliberate change of a result: tests/golden/pins.json (every
# output of tests/golden/pin_cases.json as the native build computes it) and
# tests/golden/pins_wasm.json (the wasm build's fingerprint of each, printed by its test in
# Node). `git diff tests/golden` then shows what moved. About 4 minutes on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo run --release --example golden
export WASM_BINDGEN_TEST_TIMEOUT=${WASM_BINDGEN_TEST_TIMEOUT:-300}
out=$(mktemp)
# The check fails until the fingerprints are written: its printed lines are what is kept.
cargo test --release --target wasm32-unknown-unknown --features full --test wasm -- \
  --nocapture every_pinned_output >"$out" 2>&1 || true
grep -o 'pin-fingerprint [^ ]* [0-9a-f]*' "$out" | awk '!seen[$2]++' | awk '
  BEGIN { print "{" }
  { line[NR] = sprintf("  \"%s\": \"%s\"", $2, $3) }
  END { for (i = 1; i <= NR; i++) print line[i] (i < NR ? "," : ""); print "}" }
' >tests/golden/pins_wasm.json
n=$(grep -c '": "' tests/golden/pins_wasm.json || true)
[ "$n" -gt 0 ] || { cat "$out"; echo "no wasm fingerprints printed" >&2; exit 1; }
echo "wrote tests/golden/pins.json and tests/golden/pins_wasm.json ($n wasm fingerprints)"
