#!/usr/bin/env bash
# The README's figures, made by the figures code every user runs (`fly --plot`, `reference
# --plot`), shrunk to small PNGs (720 px wide, 96 colours):
#   paper_fig4_reference.png, paper_fig5_path_3d.png, paper_fig6_errors.png,
#   paper_fig8_heading.png    the paper's experiment (config/paper.yaml, scenario paper)
#   rectangle_top_view.png, rectangle_errors.png   config/rectangle.yaml (planned, scenario paper)
#   race_plan_top_view.png, race_plan_profile.png   config/race_room.yaml planned (`plan --plot`)
#   race_fly_top_view.png, race_fly_errors.png      the race room flown (`fly --plot`)
#   race_report.png, race_mp4_frame.png             its page's first view in headless Chromium
#                                                   (`fly --report`), its MP4 at 8 s (`--animate`)
# Usage: bash scripts/readme_figures.sh [BUILD_DIR]   (writes out/readme/ and docs/figures/;
# FLATFLIGHT_BIN=PROGRAM uses that program instead of building one)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD="${1:-build}"
if [ -n "${FLATFLIGHT_BIN:-}" ]; then
  BIN="$FLATFLIGHT_BIN"
else
  cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release -DFLATFLIGHT_BUILD_TESTS=OFF >/dev/null
  cmake --build "$BUILD" -j "$(nproc)" --target flatflight
  BIN="$BUILD/flatflight"
fi
mkdir -p out/readme docs/figures
"$BIN" fly --config config/paper.yaml --plot --out out/readme/paper
"$BIN" reference --config config/paper.yaml --plot out/readme/fig4_reference.png
"$BIN" fly --config config/rectangle.yaml --plot --out out/readme/rectangle
"$BIN" plan --config config/race_room.yaml --plot --out out/readme/race_plan
"$BIN" fly --config config/race_room.yaml --plot --report --animate --out out/readme/race_fly
chromium --headless=new --no-sandbox --disable-gpu --disable-dev-shm-usage --window-size=1400,950 \
  --virtual-time-budget=15000 --screenshot="$PWD/out/readme/race_report.png" \
  "file://$PWD/out/readme/race_fly/report.html" 2>/dev/null
ffmpeg -v error -y -ss 8 -i out/readme/race_fly/flight.mp4 -frames:v 1 out/readme/race_mp4_frame.png
/usr/bin/python3 - <<'PY'
from PIL import Image

pairs = [("out/readme/fig4_reference.png", "paper_fig4_reference.png"),
         ("out/readme/paper/fig5_path_3d.png", "paper_fig5_path_3d.png"),
         ("out/readme/paper/fig6_errors.png", "paper_fig6_errors.png"),
         ("out/readme/paper/fig8_heading.png", "paper_fig8_heading.png"),
         ("out/readme/rectangle/top_view.png", "rectangle_top_view.png"),
         ("out/readme/rectangle/fig6_errors.png", "rectangle_errors.png"),
         ("out/readme/race_plan/plan_top_view.png", "race_plan_top_view.png"),
         ("out/readme/race_plan/plan_profile.png", "race_plan_profile.png"),
         ("out/readme/race_fly/top_view.png", "race_fly_top_view.png"),
         ("out/readme/race_fly/fig6_errors.png", "race_fly_errors.png"),
         ("out/readme/race_report.png", "race_report.png"),
         ("out/readme/race_mp4_frame.png", "race_mp4_frame.png")]
for src, name in pairs:
    im = Image.open(src).convert("RGB")
    w = 720
    im = im.resize((w, round(im.height * w / im.width)), Image.LANCZOS)
    im.quantize(colors=96, method=Image.Quantize.MEDIANCUT).save(f"docs/figures/{name}",
                                                                 optimize=True)
    print("wrote docs/figures/" + name)
PY
