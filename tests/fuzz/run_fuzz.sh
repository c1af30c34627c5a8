#!/usr/bin/env bash
# Builds the libFuzzer target with clang and runs it for a bounded time on a seed corpus
# made from scenes/ (every .rib there, small archives included), then replays the kept
# regression inputs in tests/fuzz/regressions/. Exits non-zero on any crash.
#   tests/fuzz/run_fuzz.sh [SECONDS]   (default 60)
set -euo pipefail
cd "$(dirname "$0")/../.."
seconds="${1:-60}"
build=build-fuzz
# -O1 -g1, as the sanitizer builds of .ci/run: libFuzzer's usual level, line tables for reports.
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DREYES_FUZZ=ON \
  "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG" "-DCMAKE_C_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG" \
  -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 > /dev/null
cmake --build "$build" -j "$(nproc)" --target rib_fuzzer
corpus="$build/corpus"
mkdir -p "$corpus" "$build/artifacts"
# Seeds: scene files up to 64 KiB (the fuzzer mutates better from small inputs).
find scenes tests/fuzz/regressions -name '*.rib' -size -64k -exec cp -t "$corpus" {} + 2>/dev/null || true
export ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=1
export UBSAN_OPTIONS=print_stacktrace=1
# Regressions first: each must run clean.
if compgen -G "tests/fuzz/regressions/*" > /dev/null; then
  "$build/bin/rib_fuzzer" -rss_limit_mb=2048 tests/fuzz/regressions/*
fi
"$build/bin/rib_fuzzer" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
  -max_len=65536 -print_final_stats=1 -artifact_prefix="$build/artifacts/" "$corpus"
echo "fuzz: ${seconds}s without a crash"
