"""The figures of a planned path (`flatflight plan --out DIR --plot`), drawn before it is flown:
the top view and the 3-D path with the gates (the waypoints given), the points the corridor
inserted, the corridor and the planned speed in colour; the profile of everything the check
limits (thrust, tilt, yaw rate, roll and pitch rates, rotor speeds) against its limit.

Reads DIR/plan.csv (the samples) and DIR/plan.json (waypoints, inserted, corridor, peaks and
limits), as `flatflight plan --out` writes them."""

import csv
import json
import os

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.collections import LineCollection

from . import course as _course


def read_plan(plan_dir):
    with open(os.path.join(plan_dir, "plan.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise ValueError(f"{plan_dir}/plan.csv has no samples")
    samples = {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}
    with open(os.path.join(plan_dir, "plan.json")) as f:
        info = json.load(f)
    return samples, info


def _peak(info, quantity):
    return next((p for p in info["peaks"] if p["quantity"] == quantity), None)


def plot_plan_top_view(samples, info, path):
    fig, ax = plt.subplots(figsize=(8, 6))
    course = _course.from_dict(info)
    _course.draw_top(ax, course)
    pts = np.column_stack([samples["pe_m"], samples["pn_m"]])
    segs = np.stack([pts[:-1], pts[1:]], axis=1)
    lines = LineCollection(segs, cmap="viridis", lw=2.5)
    lines.set_array(samples["speed_mps"][:-1])
    ax.add_collection(lines)
    fig.colorbar(lines, ax=ax, label="planned speed [m/s]")
    ax.plot(*pts[0], "o", color="tab:green", ms=8, label="start")
    ax.set_aspect("equal", adjustable="datalim")
    ax.autoscale_view()
    ax.set_xlabel("east [m]")
    ax.set_ylabel("north [m]")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize=8)
    ax.set_title(f"Planned path from above: {samples['t_s'][-1]:.2f} s, "
                 f"top speed {samples['speed_mps'].max():.2f} m/s")
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return path


def plot_plan_3d(samples, info, path):
    fig = plt.figure(figsize=(8, 6))
    ax = fig.add_subplot(projection="3d")
    n, e, up = samples["pn_m"], samples["pe_m"], -samples["pd_m"]
    s = ax.scatter(n, e, up, c=samples["speed_mps"], cmap="viridis", s=3)
    fig.colorbar(s, ax=ax, shrink=0.7, label="planned speed [m/s]")
    _course.draw_3d(ax, _course.from_dict(info))
    ax.set_box_aspect((max(np.ptp(n), 1e-3), max(np.ptp(e), 1e-3), max(np.ptp(up), 0.2)))
    ax.set_xlabel("north [m]")
    ax.set_ylabel("east [m]")
    ax.set_zlabel("altitude -pd [m]")
    ax.legend(loc="upper left", fontsize=8)
    ax.set_title("Planned path, equal axes, speed in colour")
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return path


def plot_plan_profile(samples, info, path):
    """Each limited quantity over the path with its limit (dashed), as the check judges it."""
    t = samples["t_s"]
    rotors = sorted(k for k in samples if k.startswith("rotor"))
    panels = [("speed [m/s]", [("speed", samples["speed_mps"])], "speed", False),
              ("thrust [N]", [("T", samples["thrust_N"])], "thrust (largest)", False),
              ("tilt [deg]", [("tilt", samples["tilt_deg"])], "tilt", False),
              ("yaw rate r [rad/s]", [("r", samples["r_radps"])], "yaw rate", True),
              ("roll, pitch rate [rad/s]",
               [("p", samples["p_radps"]), ("q", samples["q_radps"])], "roll/pitch rate", True)]
    if rotors:
        panels.append(("rotor speed [rad/s]", [(k[:-6], samples[k]) for k in rotors],
                       "rotor (fastest)", False))
    fig, axes = plt.subplots(len(panels), 1, figsize=(8, 1.9 * len(panels)), sharex=True)
    for ax, (label, series, quantity, symmetric) in zip(axes, panels):
        for name, v in series:
            ax.plot(t, v, lw=1, label=name)
        for q in (quantity, "thrust (smallest)" if quantity == "thrust (largest)" else None,
                  "rotor (slowest)" if quantity == "rotor (fastest)" else None):
            p = _peak(info, q) if q else None
            if p is None or p["limit"] is None:
                continue
            lim = float(p["limit"])
            ax.axhline(lim, color="tab:red", ls="--", lw=0.9, label=f"limit ({p['key']})")
            if symmetric:
                ax.axhline(-lim, color="tab:red", ls="--", lw=0.9)
        ax.set_ylabel(label, fontsize=8)
        ax.grid(True, alpha=0.3)
        handles, names = ax.get_legend_handles_labels()
        seen = dict(zip(names, handles))
        ax.legend(seen.values(), seen.keys(), fontsize=6, loc="upper right", ncol=3)
    axes[-1].set_xlabel("time [s]")
    fig.suptitle(f"Planned profile against the limits, the vehicle {info.get('vehicle', '')}",
                 fontsize=9)
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return path


def plot_plan(plan_dir):
    samples, info = read_plan(plan_dir)
    return [plot_plan_top_view(samples, info, os.path.join(plan_dir, "plan_top_view.png")),
            plot_plan_3d(samples, info, os.path.join(plan_dir, "plan_path_3d.png")),
            plot_plan_profile(samples, info, os.path.join(plan_dir, "plan_profile.png"))]
