"""The marks of a course in its figures: the gates (the waypoints the user gave), the points the
corridor inserted, the corridor, the error bound drawn and the spans a command saturated. Shared by the plan's figures (plan_figures.py), a flight's
(plot.py), its page (report.py) and its animation (animate.py).

A course is a dict: waypoints_ned_m (N x 3), inserted (N bools), corridor_m (None or metres),
as `flatflight fly --out` writes it into course.json and `plan --out` into plan.json."""

import json
import os

import numpy as np

# Flags of a control step that mean a saturation (position_controller.h): thrust, tilt, yaw
# rate, body rate, and the vehicle's mixer.
SATURATION_FLAGS = 1 | 2 | 4 | 64 | 128


def saturated(log):
    """Per sample of a log.csv (dict of columns): whether any command saturated."""
    sat = (log["flags"].astype(np.int64) & SATURATION_FLAGS) != 0
    if "mixer_saturated" in log:
        sat |= log["mixer_saturated"] != 0
    return sat


def saturated_spans(log, min_gap_s=0.0):
    """The time spans [start, end] in which any command saturated, those closer than min_gap_s
    merged (the page draws a shape for each)."""
    t = log["t_s"]
    edges = np.flatnonzero(np.diff(np.concatenate(([0], saturated(log).astype(int), [0]))))
    dt = float(np.median(np.diff(t))) if len(t) > 1 else 0.01
    spans = []
    for a, b in zip(edges[::2], edges[1::2]):
        start, end = float(t[a]), float(t[b - 1]) + dt
        if spans and start - spans[-1][1] < min_gap_s:
            spans[-1][1] = end
        else:
            spans.append([start, end])
    return spans


# The paper's hardware bounds (Fig. 6: constant heading; Fig. 9: rotating heading) [m].
PAPER_BOUND_M = {"constant": 0.10, "rotating": 0.15, "rate": 0.15}


def error_bound(summary, config):
    """The bound the error figures draw [m] and what it is: simulation.error_bound_m, else the
    corridor of a planned path, else the paper's for the heading."""
    given = config.get("simulation", {}).get("error_bound_m")
    if given is not None:
        return float(given), "error bound (simulation.error_bound_m)"
    corridor = config.get("trajectory", {}).get("corridor_m")
    if corridor is not None:
        return float(corridor), "corridor (trajectory.corridor_m)"
    return PAPER_BOUND_M.get(summary["heading"], 0.15), "paper bound"


def bound_in_scale(bound, largest_error):
    """Whether an error figure draws the bound's lines: only when they are within 4 times its
    largest error (millimetres of error under a 0.3 m corridor would be a flat line); else the
    figure names the bound instead."""
    return bound <= 4.0 * largest_error


def load(run_dir, config=None):
    """The course of a run directory: its course.json (or plan.json), else the waypoints of its
    configuration, all of them gates; None for a trajectory without waypoints."""
    for name in ("course.json", "plan.json"):
        path = os.path.join(run_dir, name)
        if os.path.exists(path):
            with open(path, encoding="utf-8") as f:
                return from_dict(json.load(f))
    traj = (config or {}).get("trajectory", {})
    if traj.get("type") != "waypoints" or not traj.get("waypoints_ned_m"):
        return None
    pts = [w["position_ned_m"] if isinstance(w, dict) else w for w in traj["waypoints_ned_m"]]
    return {"waypoints_ned_m": np.array(pts, dtype=float),
            "inserted": np.zeros(len(pts), dtype=bool), "corridor_m": traj.get("corridor_m")}


def from_dict(info):
    wp = np.array(info["waypoints_ned_m"], dtype=float).reshape(-1, 3)
    inserted = np.array(info.get("inserted", [False] * len(wp)), dtype=bool)
    if inserted.shape != (len(wp),):
        raise ValueError(f"inserted has {inserted.size} entries for {len(wp)} waypoints")
    corridor = info.get("corridor_m")
    return {"waypoints_ned_m": wp, "inserted": inserted,
            "corridor_m": None if corridor is None else float(corridor)}


def gates(course):
    """The waypoints the user gave (N x 3, NED)."""
    return course["waypoints_ned_m"][~course["inserted"]]


def inserted(course):
    """The points the corridor inserted (M x 3, NED)."""
    return course["waypoints_ned_m"][course["inserted"]]


def corridor_outlines(points_en, width_m, arc_points=24):
    """The corridor from above as closed outlines (east, north): a rectangle along each leg of
    the straight polygon and a circle around each point, for a page's filled shapes."""
    shapes = []
    for a, b in zip(points_en[:-1], points_en[1:]):
        d = b - a
        n = np.array([-d[1], d[0]]) / max(np.hypot(*d), 1e-12) * width_m
        shapes.append(np.array([a + n, b + n, b - n, a - n, a + n]))
    ang = np.linspace(0.0, 2.0 * np.pi, arc_points + 1)
    ring = width_m * np.column_stack([np.cos(ang), np.sin(ang)])
    shapes.extend(p + ring for p in points_en)
    return shapes


def draw_corridor(ax, points_en, width_m):
    """The corridor from above: every point within width_m of the straight polygon."""
    from matplotlib.patches import Circle, Polygon  # the page (report.py) needs no matplotlib

    for a, b in zip(points_en[:-1], points_en[1:]):
        d = b - a
        n = np.array([-d[1], d[0]]) / max(np.hypot(*d), 1e-12) * width_m
        ax.add_patch(Polygon([a + n, b + n, b - n, a - n], closed=True, color="tab:green",
                             alpha=0.12, lw=0))
    for p in points_en:
        ax.add_patch(Circle(p, width_m, color="tab:green", alpha=0.12, lw=0))


def draw_top(ax, course):
    """On a top view (east right, north up): the corridor, the straight polygon, the gates and
    the inserted points, each with a legend entry."""
    en = course["waypoints_ned_m"][:, [1, 0]]
    if course["corridor_m"] is not None:
        draw_corridor(ax, en, course["corridor_m"])
        ax.plot([], [], color="tab:green", alpha=0.3, lw=6,
                label=f"corridor +-{course['corridor_m']:g} m")
    ax.plot(en[:, 0], en[:, 1], color="0.6", lw=0.8, ls=":", label="straight polygon")
    g, ins = gates(course), inserted(course)
    ax.plot(g[:, 1], g[:, 0], "ks", ms=8, mfc="none", mew=1.5, label="gates (waypoints)")
    if len(ins):
        ax.plot(ins[:, 1], ins[:, 0], "o", color="tab:red", ms=4,
                label="inserted for the corridor")


def draw_3d(ax, course, view="neu"):
    """On a 3-D axes whose axes are (north, east, up) ("neu") or (east, north, up) ("enu"): the
    gates and the inserted points."""
    order = [0, 1] if view == "neu" else [1, 0]

    def xyz(p):
        return p[:, order[0]], p[:, order[1]], -p[:, 2]

    g, ins = gates(course), inserted(course)
    ax.scatter(*xyz(g), color="k", marker="s", s=40, depthshade=False, label="gates (waypoints)")
    if len(ins):
        ax.scatter(*xyz(ins), color="tab:red", s=12, depthshade=False,
                   label="inserted for the corridor")
