#!/usr/bin/env bash
# Set-up command 1 of the README: install dependencies, build, and render scenes/demo.rib
# to demo.png in the current folder. Usage: deploy/demo.sh [output-image]
set -euo pipefail
OUT="${1:-$PWD/demo.png}"
cd "$(dirname "$0")/.."
bash deploy/install-deps.sh
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build build -j "$(nproc)"
./build/bin/reyes render scenes/demo.rib -o "$OUT"
echo "wrote $OUT"
