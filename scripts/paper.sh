#!/usr/bin/env bash
# Builds flatflight and reproduces the paper's experiment: the figure eight with the rotating
# heading (Figs. 5-9) and the constant heading (Fig. 6), the baselines side by side, the LQR
# gains and the feed-forward profile of Fig. 4, and the aggressive-flight benchmark. Everything
# lands in out/ (out/paper_rotating/report.html is the interactive view).
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DFLATFLIGHT_BUILD_PYTHON=ON \
  -DFLATFLIGHT_BUILD_TESTS=OFF >/dev/null
cmake --build build -j "$(nproc)"
mkdir -p out
./build/flatflight gains
./build/flatflight reference --out out/reference.csv --plot out/fig4_reference.png
./build/flatflight fly --out out/paper_rotating --plot --report
./build/flatflight fly --set trajectory.heading=constant --out out/paper_constant --plot
./build/flatflight compare --out out/compare --plot
# Beyond the paper: the aggressive-flight benchmark (README, "Fast flight").
./build/flatflight compare --suite aggressive --out out/aggressive
echo "figures and data in out/"
