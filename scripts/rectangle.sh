#!/usr/bin/env bash
# Plans and flies config/rectangle.yaml (scenario paper) and draws the README's top view of
# the rectangle: the straight polygon, the planned reference and the flown path, to scale.
# Usage: bash scripts/rectangle.sh [BUILD_DIR]   (writes out/rectangle/ and
# docs/figures/rectangle_top.png)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD="${1:-build}"
cmake -S . -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=Release -DFLATFLIGHT_BUILD_TESTS=OFF >/dev/null
cmake --build "$BUILD" -j "$(nproc)" --target flatflight
"$BUILD/flatflight" plan --config config/rectangle.yaml
"$BUILD/flatflight" fly --config config/rectangle.yaml --out out/rectangle
/usr/bin/python3 - out/rectangle docs/figures/rectangle_top.png <<'PY'
import csv, sys
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

run, png = sys.argv[1], sys.argv[2]
with open(f"{run}/log.csv") as f:
    rows = list(csv.DictReader(f))
col = lambda k: [float(r[k]) for r in rows]
corners_n, corners_e = [0, 2, 2, 0, 0], [0, 0, 1, 1, 0]
err = [((float(r["pn_m"]) - float(r["pn_ref_m"])) ** 2 +
        (float(r["pe_m"]) - float(r["pe_ref_m"])) ** 2) ** 0.5 for r in rows]
fig, ax = plt.subplots(figsize=(6.4, 4.2))
ax.plot(corners_e, corners_n, color="0.75", lw=6, label="straight edges", zorder=1)
ax.plot(col("pe_ref_m"), col("pn_ref_m"), "k--", lw=1.2, label="planned reference", zorder=3)
ax.plot(col("pe_m"), col("pn_m"), color="tab:blue", lw=1.2,
        label=f"flown, scenario paper (max horizontal error {max(err):.3f} m)", zorder=2)
ax.plot(corners_e[:-1], corners_n[:-1], "ks", ms=6, label="stops", zorder=4)
ax.plot([0], [0], "o", color="tab:green", ms=9, label="start and end", zorder=5)
ax.set_xlabel("east [m]")
ax.set_ylabel("north [m]")
ax.set_aspect("equal")
ax.set_xlim(-0.35, 1.35)
ax.set_ylim(-0.25, 2.25)
ax.grid(alpha=0.3)
ax.set_title("2 m x 1 m rectangle, top view (north up)")
ax.legend(loc="center left", bbox_to_anchor=(1.02, 0.5), fontsize=8)
fig.tight_layout()
fig.savefig(png, dpi=110, bbox_inches="tight")
print(f"wrote {png}")
PY
