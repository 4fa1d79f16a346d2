#!/usr/bin/env bash
# Configures, builds and runs every test (C++ unit tests, CLI tests, Python tests) from a clean
# build directory. Usage: bash scripts/test.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD="${1:-build-test}"
rm -rf "$BUILD"
cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release -DFLATFLIGHT_BUILD_PYTHON=ON
cmake --build "$BUILD" -j "$(nproc)"
ctest --test-dir "$BUILD" -j "$(nproc)" --output-on-failure
