#!/usr/bin/env bash
# Checks the formatting and the Python (scripts/lint.sh), then configures, builds and runs every
# test from clean build directories:
#   1. Release build (gcc): C++ unit tests, CLI tests, Python tests, install + find_package;
#   2. AddressSanitizer + UndefinedBehaviorSanitizer build (clang): the unit and CLI tests
#      again, and the libFuzzer targets for FLATFLIGHT_FUZZ_SECONDS (30) seconds each; the
#      benchmark program is compiled (not run).
# Usage: bash scripts/test.sh [BUILD_DIR]   (the sanitizer build goes to BUILD_DIR-asan)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD="${1:-build-test}"
bash scripts/lint.sh  # clang-format and pyflakes, before anything is built
rm -rf "$BUILD" "$BUILD-asan"
# Both builds are unity builds (CMAKE_UNITY_BUILD: a target's files compiled a few at a time as
# one, sharing the headers and the templates each had compiled again; the test programs' files
# all as one, FLATFLIGHT_UNITY_TESTS): from clean, on two cores, the builds are most of this
# command's time. The benchmarks are compiled by the sanitizer build (their LTO link here: 66 s).
cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release -DFLATFLIGHT_BUILD_PYTHON=ON \
  -DCMAKE_UNITY_BUILD=ON -DFLATFLIGHT_BUILD_BENCHMARKS=OFF
cmake --build "$BUILD" -j "$(nproc)"
ctest --test-dir "$BUILD" -j "$(nproc)" --output-on-failure

# -O1 with line tables only: the sanitizers' usual level, quicker to compile than -O2 -g (the
# builds dominate the test command's time on a 2-core machine).
CC=clang CXX=clang++ cmake -S . -B "$BUILD-asan" -G Ninja -DCMAKE_BUILD_TYPE=None \
  -DCMAKE_CXX_FLAGS="-O1 -gline-tables-only" -DFLATFLIGHT_BUILD_FUZZERS=ON \
  -DCMAKE_UNITY_BUILD=ON -DFLATFLIGHT_BUILD_PYTHON=OFF -DFLATFLIGHT_BUILD_BENCHMARKS=ON
cmake --build "$BUILD-asan" -j "$(nproc)"
# halt_on_error: the first report fails the test. The install test is the Release build's, and
# so is the comparison of the bounded check with a 1 kHz sampling on 100 random courses (6 min
# under the sanitizers, 17 s in Release beside the other tests; the bounds' code runs under them
# in the other tests).
ASAN_OPTIONS=halt_on_error=1:detect_leaks=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
  ctest --test-dir "$BUILD-asan" -j "$(nproc)" --output-on-failure \
  -E 'install_and_find_package|ExactCheck.OnAHundredRandomCourses'
