#!/usr/bin/env bash
# Runs the libFuzzer targets longer than the test suite does. Usage:
#   bash scripts/fuzz.sh [SECONDS_PER_TARGET (600)] [BUILD_DIR (build-fuzz)]
# Crashes are written to BUILD_DIR/tests/fuzz/crash-*; new inputs to BUILD_DIR/tests/fuzz/*_corpus.
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_PER_TARGET="${1:-600}"
BUILD="${2:-build-fuzz}"
CC=clang CXX=clang++ cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DFLATFLIGHT_BUILD_FUZZERS=ON -DFLATFLIGHT_BUILD_PYTHON=OFF -DFLATFLIGHT_BUILD_BENCHMARKS=OFF \
  -DFLATFLIGHT_BUILD_TESTS=OFF -DFLATFLIGHT_FUZZ_SECONDS="$SECONDS_PER_TARGET" >/dev/null
cmake --build "$BUILD" -j "$(nproc)" --target config_fuzzer mavlink_fuzzer
F="$BUILD/tests/fuzz"
"$F/config_fuzzer" -max_total_time="$SECONDS_PER_TARGET" -rss_limit_mb=2048 -max_len=4096 \
  -timeout=10 -artifact_prefix="$F/" "$F/config_corpus" tests/fuzz/corpus
mkdir -p "$F/mavlink_corpus"
"$F/mavlink_fuzzer" -max_total_time="$SECONDS_PER_TARGET" -rss_limit_mb=2048 -max_len=2048 \
  -timeout=10 -artifact_prefix="$F/mavlink-" "$F/mavlink_corpus"
