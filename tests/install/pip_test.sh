#!/usr/bin/env bash
# `pip install .` into a fresh virtual environment (Debian's pip, offline, no build isolation),
# then import and fly from another directory. The module is built against the C++ libraries of
# BUILD_DIR installed into a prefix (FLATFLIGHT_PREFIX, read by setup.py): a pip build of the
# whole source was a third build of every library, the longest test (347 s of the Release run).
# Usage: pip_test.sh SOURCE_DIR PYTHON BUILD_DIR
set -euo pipefail
SRC="$1"
PY="$2"
BUILD="$3"
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
# A copy of the sources, so that the build writes nothing into the checkout.
tar -C "$SRC" --exclude='./build*' --exclude='./out*' --exclude='*/node_modules' \
  --exclude='./.git' -cf - . | { mkdir "$TMP/src" && tar -C "$TMP/src" -xf -; }
"$PY" -m venv --system-site-packages "$TMP/venv"
cmake --install "$BUILD" --prefix "$TMP/prefix" >/dev/null
# Unoptimised (FLATFLIGHT_CMAKE_ARGS, read by setup.py): this test is of the packaging, and the
# Release build of the same module is what the Python tests import.
FLATFLIGHT_PREFIX="$TMP/prefix" FLATFLIGHT_CMAKE_ARGS="-DCMAKE_BUILD_TYPE=None -DCMAKE_CXX_FLAGS=-O0" \
  "$TMP/venv/bin/pip" install --no-build-isolation --no-index --quiet "$TMP/src"
cd "$TMP"
"$TMP/venv/bin/python" -c "
import flatflight
assert flatflight.__file__.startswith('$TMP/venv'), flatflight.__file__
log, s = flatflight.fly({'scenario': 'ideal', 'simulation': {'duration_s': 3}})
assert not s['diverged'] and len(log['t_s']) == 301
print('pip-installed package flew', round(s['rms_error_m']['3d'], 4))
from importlib.metadata import version
assert version('flatflight') == flatflight.__version__ == open('$SRC/VERSION').read().strip()"
echo "1 passed, 0 failed"
