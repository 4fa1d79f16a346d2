#!/usr/bin/env bash
# Installs the build into a temporary prefix and builds a project against it with
# find_package(flatflight). Usage: install_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
BUILD="$1"
SRC="$2"
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
cmake --install "$BUILD" --prefix "$TMP/prefix" >/dev/null
cmake -S "$SRC/examples/cmake_consumer" -B "$TMP/consumer" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$TMP/prefix" >/dev/null
cmake --build "$TMP/consumer" >/dev/null
out=$("$TMP/consumer/consumer")
echo "$out"
grep -q "thrust_N=14.7" <<<"$out"
echo "1 passed, 0 failed"
