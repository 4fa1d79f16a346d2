#!/usr/bin/env bash
# The README's figures, made by the figures code every user runs (`fly --plot`, `reference
# --plot`), shrunk to small PNGs (720 px wide, 96 colours):
#   paper_fig4_reference.png, paper_fig5_path_3d.png, paper_fig6_errors.png,
#   paper_fig8_heading.png    the paper's experiment (config/paper.yaml, scenario paper)
#   rectangle_top_view.png, rectangle_errors.png   config/rectangle.yaml (planned, scenario paper)
#   race_plan_top_view.png, race_plan_profile.png   config/race_room.yaml planned (`plan --plot`)
# Usage: bash scripts/readme_figures.sh [BUILD_DIR]   (writes out/readme/ and docs/figures/)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD="${1:-build}"
cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release -DFLATFLIGHT_BUILD_TESTS=OFF >/dev/null
cmake --build "$BUILD" -j "$(nproc)" --target flatflight
mkdir -p out/readme docs/figures
"$BUILD/flatflight" fly --config config/paper.yaml --plot --out out/readme/paper
"$BUILD/flatflight" reference --config config/paper.yaml --plot out/readme/fig4_reference.png
"$BUILD/flatflight" fly --config config/rectangle.yaml --plot --out out/readme/rectangle
"$BUILD/flatflight" plan --config config/race_room.yaml --plot --out out/readme/race_plan
/usr/bin/python3 - <<'PY'
from PIL import Image

pairs = [("out/readme/fig4_reference.png", "paper_fig4_reference.png"),
         ("out/readme/paper/fig5_path_3d.png", "paper_fig5_path_3d.png"),
         ("out/readme/paper/fig6_errors.png", "paper_fig6_errors.png"),
         ("out/readme/paper/fig8_heading.png", "paper_fig8_heading.png"),
         ("out/readme/rectangle/top_view.png", "rectangle_top_view.png"),
         ("out/readme/rectangle/fig6_errors.png", "rectangle_errors.png"),
         ("out/readme/race_plan/plan_top_view.png", "race_plan_top_view.png"),
         ("out/readme/race_plan/plan_profile.png", "race_plan_profile.png")]
for src, name in pairs:
    im = Image.open(src).convert("RGB")
    w = 720
    im = im.resize((w, round(im.height * w / im.width)), Image.LANCZOS)
    im.quantize(colors=96, method=Image.Quantize.MEDIANCUT).save(f"docs/figures/{name}",
                                                                 optimize=True)
    print("wrote docs/figures/" + name)
PY
