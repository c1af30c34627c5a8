#!/usr/bin/env bash
# Set-up command 2 of the README: install dependencies, build (Release) and run the whole
# test suite with ctest. Usage: deploy/test.sh [build-dir]
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD="${1:-build}"
bash deploy/install-deps.sh
cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build "$BUILD" -j "$(nproc)"
ctest --test-dir "$BUILD" -j "$(nproc)" --output-on-failure
