#!/usr/bin/env bash
# `pip install .` into a fresh virtual environment (Debian's pip, offline, no build isolation),
# then import and fly from another directory. Usage: pip_test.sh SOURCE_DIR PYTHON
set -euo pipefail
SRC="$1"
PY="$2"
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
# A copy of the sources, so that the build writes nothing into the checkout.
tar -C "$SRC" --exclude='./build*' --exclude='./out*' --exclude='*/node_modules' \
  --exclude='./.git' -cf - . | { mkdir "$TMP/src" && tar -C "$TMP/src" -xf -; }
"$PY" -m venv --system-site-packages "$TMP/venv"
# Unoptimised (FLATFLIGHT_CMAKE_ARGS, read by setup.py): this test is of the packaging, and the
# Release build of the same module is what the Python tests import; -O3 with LTO took 350 s here.
FLATFLIGHT_CMAKE_ARGS="-DCMAKE_BUILD_TYPE=None -DCMAKE_CXX_FLAGS=-O0" \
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
