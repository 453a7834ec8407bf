#!/usr/bin/env bash
# Sets up, builds and serves the calculator at http://localhost:${PORT:-8080}/
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build-web.sh
cargo build --release --bin trackvib
port=${PORT:-8080}
echo "trackvib: open http://localhost:$port/ (Ctrl-C stops)"
exec python3 -m http.server "$port" --bind 127.0.0.1 --directory www
