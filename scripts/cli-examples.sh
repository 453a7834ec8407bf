#!/usr/bin/env bash
# Runs every `trackvib …` example of README.md and docs/usage.md, and a set of refused
# inputs, and prints one line per command: the md5 of its stdout, of its stderr, and its exit
# code. Two trees whose lines are equal answer those commands byte for byte the same, which is
# what a refactoring that must not change behaviour shows (docs/usage.md, "Layout").
#   scripts/cli-examples.sh > before.txt; (change); scripts/cli-examples.sh | diff before.txt -
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet --bin trackvib
bin="$PWD/target/release/trackvib"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
examples() {
    # Concrete examples only: lines that start with `trackvib ` and hold no placeholder.
    grep -h '^trackvib ' "$OLDPWD/README.md" "$OLDPWD/docs/usage.md" |
        grep -v '\[\|\.\.\.\|…\|FMIN\|NAME' | sed 's/ *>.*$//' | sort -u
}
refused() {
    cat <<'LIST'
trackvib receptance --freqs 0:1600:1 --at 0.3 --set kr=-1
trackvib receptance --freqs 10:1 --at 0.3
trackvib receptance --freqs 0:1600:1 --at nan
trackvib moving --speed 400 --freqs 0:1600:1 --at 0.3
trackvib history --speed 20 --freq 480 --duration -1
trackvib history --speed 20 --freq 480 --duration 0.2 --dt 1e-9
trackvib green --at 0.3 --source 0 --duration 0.1 --band 1e9
trackvib matrix --speed 0 --duration 0.1
trackvib interaction --speed 80 --duration 0.3 --band 1e6
trackvib interaction --speed 50 --duration 0.2 --band 4000
trackvib interaction --speed 13.9 --duration 0.2 --band 4000 --impact flat:0.05
trackvib interaction --speed 80 --duration 0.3 --axles 2.5,-1
trackvib interaction --speed 80 --duration 0.3 --impact flat:-0.05
trackvib interaction --speed 80 --duration 0.3 --roughness harmonic:0:1e-6
trackvib interaction --speed 80 --duration 0.3 --vehicle coach --cars 1.5
trackvib interaction --speed 80 --duration 0.3 --load 2e7
trackvib interaction --speed 80 --duration 0.3 --defect 2000:kb*0.01
trackvib interaction --speed 80 --duration 0.3 --wheel-mode 400:150
trackvib interaction --speed 80 --duration 0.1 --vehicle coach --vehicle-set wings=2
trackvib decay --spans 0
trackvib sweep --param nope --range 1:2 --freqs 0:100:1 --at 0.3
trackvib fit --data missing.csv --quantity receptance
trackvib nosuchcommand
LIST
}
{ examples; refused; } | while read -r line; do
    args=${line#trackvib }
    set +e
    # shellcheck disable=SC2086
    "$bin" $args >out 2>err
    rc=$?
    set -e
    printf '%s  %s  %3d  %s\n' "$(md5sum <out | cut -c1-12)" "$(md5sum <err | cut -c1-12)" "$rc" "$line"
done
