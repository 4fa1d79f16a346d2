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
passed=1
# The installed program plots with its installed script (no source tree needed), and the
# installed Python package imports and flies from any directory.
if [ -x "$TMP/prefix/bin/flatflight" ]; then
  [ -f "$TMP/prefix/share/flatflight/flatflight_plot.py" ]
  (cd "$TMP" && "$TMP/prefix/bin/flatflight" fly --set simulation.duration_s=4 --out run --plot >/dev/null)
  [ -s "$TMP/run/fig6_errors.png" ]
  passed=$((passed + 1))
fi
pkg=$(find "$TMP/prefix/lib" -maxdepth 4 -type d -name flatflight -path "*-packages*" | head -1)
if [ -n "$pkg" ]; then
  (cd "$TMP" && PYTHONPATH="$(dirname "$pkg")" /usr/bin/python3 -c "
import flatflight, os
assert flatflight.__file__.startswith('$TMP'), flatflight.__file__
log, s = flatflight.fly({'scenario': 'ideal', 'simulation': {'duration_s': 3}})
assert not s['diverged']
print('installed package flew', round(s['rms_error_m']['3d'], 4))")
  passed=$((passed + 1))
fi
echo "$passed passed, 0 failed"
