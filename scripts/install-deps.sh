#!/usr/bin/env bash
# Installs every package flatflight needs to build, test and plot, from Debian 12's archive, and
# two npm packages: node-mavlink (an independent MAVLink implementation the tests cross-check
# against, pinned by tests/bridge/peer/package-lock.json) and plotly.js-gl3d-dist-min (the
# report page's plotting library, pinned by python/plotlyjs/package-lock.json). Run as root
# (or with sudo). Idempotent.
set -euo pipefail
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
PACKAGES=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev        # linear algebra (Riccati, dynamics)
  libnlopt-cxx-dev     # time allocation of the minimum-snap planner (NLopt, C++ API)
  libyaml-cpp-dev      # configuration files
  libcli11-dev         # command line
  nlohmann-json3-dev   # summary.json and compare output
  libfmt-dev           # formatting of numbers and messages
  libgtest-dev libgmock-dev googletest  # unit tests
  libbenchmark-dev     # benchmarks
  pybind11-dev python3-dev python3-numpy  # Python module
  python3-matplotlib python3-pytest python3-yaml  # figures and Python tests
  python3-pip python3-venv python3-setuptools  # pip install . into a venv (its test)
  python3-plotly       # fly --report: the interactive page (plotly.js embedded, no network)
  ffmpeg               # fly --animate: the MP4 (matplotlib's ffmpeg writer)
  chromium             # the report's test: loaded in a real headless browser
  python3-distributed  # campaigns on a Dask cluster (and its tests: a real LocalCluster)
  clang-format python3-pyflakes  # scripts/lint.sh: formatting and Python checks
  clang libclang-rt-14-dev  # AddressSanitizer + UBSan build and libFuzzer targets (test.sh)
)
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ "${#missing[@]}" -gt 0 ]; then
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
# Node.js and npm: Debian's, unless the machine already has them.
if ! command -v node >/dev/null || ! command -v npm >/dev/null; then
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends nodejs npm
fi
npm ci --prefix "$(dirname "$0")/../tests/bridge/peer" --no-audit --no-fund --silent
# plotly.js's 2-D and 3-D bundle (plotly.js-gl3d-dist-min), minified: the report's page embeds
# it (1.6 MB) instead of the python3-plotly's whole unminified plotly.js (8.7 MB).
npm ci --prefix "$(dirname "$0")/../python/plotlyjs" --no-audit --no-fund --silent
