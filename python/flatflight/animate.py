"""An MP4 of a flatflight run in 3-D, through matplotlib's ffmpeg writer (Debian ffmpeg): the
ground (altitude 0) as a plane, a course's gates as frames across the path and its inserted
points, the reference path, the flown trail, the reference point, and the vehicle: its arms and
rotor discs from the configured airframe, enlarged to be seen when the course is large (the
legend says by how much), with its body axes labelled (x forward red, y right green, z down
blue, from the logged attitude). Altitude is up; axes in metres.
"""

import os

import matplotlib.pyplot as plt
import numpy as np
import yaml
from matplotlib import animation
from mpl_toolkits.mplot3d.art3d import Poly3DCollection

from . import course as _course

# NED to the picture's (east, north, up): swap the first two axes, negate the third.
NED_TO_VIEW = np.array([[0, 1, 0], [1, 0, 0], [0, 0, -1]])


def _rotation(roll, pitch, yaw):
    """R_ib of ZYX Euler angles: body FRD to NED (docs/notation.md)."""
    cr, sr, cp, sp, cy, sy = (np.cos(roll), np.sin(roll), np.cos(pitch), np.sin(pitch),
                              np.cos(yaw), np.sin(yaw))
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def rotor_positions_b(config):
    """The rotors' positions in the body frame FRD (K x 3) [m] from a run's config.yaml, else a
    0.2 m quad's."""
    rotors = (config or {}).get("vehicle", {}).get("rotors") or []
    if rotors:
        return np.array([r["position_b_m"] for r in rotors], dtype=float)
    a = 0.2 / np.sqrt(2.0)
    return np.array([[a, a, 0], [-a, a, 0], [-a, -a, 0], [a, -a, 0]])


def drawn_scale(arm_m, span_m):
    """How much the vehicle is enlarged: enough that its arm is 7% of the course's extent, never
    shrunk."""
    return max(1.0, 0.07 * span_m / max(arm_m, 1e-6))


def gate_frame(center_ned, along_ned, side_m):
    """A square gate frame (5 x 3 corners, closed, NED) of side side_m, upright, across the
    horizontal direction along_ned."""
    d = np.array([along_ned[0], along_ned[1], 0.0])
    d = d / np.linalg.norm(d) if np.linalg.norm(d) > 1e-9 else np.array([1.0, 0.0, 0.0])
    across = np.array([-d[1], d[0], 0.0]) * 0.5 * side_m
    up = np.array([0.0, 0.0, -0.5 * side_m])
    return np.array([center_ned + s * across + u * up
                     for s, u in ((1, 1), (-1, 1), (-1, -1), (1, -1), (1, 1))])


def _gates(course):
    """Each gate's frame (NED), across the straight polygon through it."""
    wp = course["waypoints_ned_m"]
    side = 2.0 * course["corridor_m"] if course["corridor_m"] else 0.5
    frames = []
    for i in np.flatnonzero(~course["inserted"]):
        a, b = wp[max(i - 1, 0)], wp[min(i + 1, len(wp) - 1)]
        frames.append(gate_frame(wp[i], b - a, side))
    return frames


def write_animation(run_dir, path=None, fps=20):
    """Writes RUN_DIR/flight.mp4 (or path): one frame per 1/fps s of the flight; returns it."""
    data = np.atleast_1d(np.genfromtxt(os.path.join(run_dir, "log.csv"), delimiter=",",
                                       names=True))
    if data.size < 2:
        raise ValueError(f"{run_dir}/log.csv: fewer than two rows")
    log = {n: data[n] for n in data.dtype.names}
    config = {}
    if os.path.exists(os.path.join(run_dir, "config.yaml")):
        with open(os.path.join(run_dir, "config.yaml"), encoding="utf-8") as f:
            config = yaml.safe_load(f) or {}
    course = _course.load(run_dir, config)
    path = path or os.path.join(run_dir, "flight.mp4")
    t = log["t_s"]
    ref = np.column_stack([log["pe_ref_m"], log["pn_ref_m"], -log["pd_ref_m"]])
    pos = np.column_stack([log["pe_m"], log["pn_m"], -log["pd_m"]])
    gates = [f @ NED_TO_VIEW.T for f in _gates(course)] if course is not None else []
    pts = np.vstack([ref, pos, *gates, np.zeros((1, 3))])  # the ground in view
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    span = max(np.ptp(pts, axis=0).max(), 0.5)
    rotors_b = rotor_positions_b(config)
    arm = float(np.linalg.norm(rotors_b, axis=1).max())
    scale = drawn_scale(arm, span)
    axis_len = 1.6 * arm * scale
    margin = axis_len + 0.05 * span
    mid = 0.5 * (lo + hi)
    frames = np.searchsorted(t, np.arange(t[0], t[-1], 1.0 / fps))
    fig = plt.figure(figsize=(6.4, 5.4), dpi=80)
    ax = fig.add_subplot(projection="3d")
    half = 0.5 * span + margin
    ax.set_xlim(mid[0] - half, mid[0] + half)
    ax.set_ylim(mid[1] - half, mid[1] + half)
    ax.set_zlim(0.0, max(hi[2], 0.0) + margin)
    ax.set_box_aspect((1, 1, (max(hi[2], 0.0) + margin) / (2 * half)), zoom=1.1)
    fig.subplots_adjust(left=0.0, right=1.0, bottom=0.02, top=0.95)
    gx, gy = (mid[0] - half, mid[0] + half), (mid[1] - half, mid[1] + half)
    ax.add_collection3d(Poly3DCollection(
        [[(gx[0], gy[0], 0), (gx[1], gy[0], 0), (gx[1], gy[1], 0), (gx[0], gy[1], 0)]],
        facecolor=(0.55, 0.45, 0.3, 0.25), edgecolor="0.5"))
    ax.plot([], [], color=(0.55, 0.45, 0.3), lw=6, alpha=0.5, label="ground (altitude 0)")
    for k, g in enumerate(gates):
        ax.plot(*g.T, color="k", lw=1.8, label="gates" if k == 0 else None)
    if course is not None and course["inserted"].any():
        ins = _course.inserted(course) @ NED_TO_VIEW.T
        ax.scatter(*ins.T, color="tab:red", s=8, depthshade=False,
                   label="inserted for the corridor")
    ax.plot(*ref.T, "k--", lw=0.8, label="reference")
    trail, = ax.plot([], [], color="tab:orange", lw=1.5, label="flight")
    point, = ax.plot([], [], [], "ko", ms=3)
    body = f"vehicle (drawn {scale:.0f}x its size)" if scale > 1.05 else "vehicle"
    arms = [ax.plot([], [], [], color="0.2", lw=2.2, label=body if j == 0 else None)[0]
            for j in range(len(rotors_b))]
    ring = np.linspace(0.0, 2.0 * np.pi, 17)
    disc_r = 0.45 * arm
    discs = [ax.plot([], [], [], color="0.35", lw=1.0)[0] for _ in rotors_b]
    axes = [ax.plot([], [], [], color=c, lw=2)[0] for c in ("r", "g", "b")]
    labels = [ax.text(0, 0, 0, name, color=c, fontsize=8)
              for name, c in (("x fwd", "r"), ("y right", "g"), ("z down", "b"))]
    ax.set_xlabel("east [m]")
    ax.set_ylabel("north [m]")
    ax.set_zlabel("up [m]")
    ax.legend(loc="upper left", fontsize=6)
    title = ax.set_title("")

    def draw(k):
        i = frames[k]
        trail.set_data_3d(*pos[: i + 1].T)
        point.set_data_3d(*ref[i : i + 1].T)
        R = NED_TO_VIEW @ _rotation(log["roll_rad"][i], log["pitch_rad"][i], log["psi_rad"][i])
        c = pos[i]
        for j, p_b in enumerate(rotors_b):
            tip = c + scale * (R @ p_b)
            arms[j].set_data_3d(*np.column_stack([c, tip]))
            circle_b = p_b + disc_r * np.column_stack([np.cos(ring), np.sin(ring), 0 * ring])
            discs[j].set_data_3d(*(c + scale * (circle_b @ R.T)).T)
        for j, (line, text) in enumerate(zip(axes, labels)):
            tip = c + axis_len * R[:, j]
            line.set_data_3d(*np.column_stack([c, tip]))
            text.set_position_3d(tip)
        title.set_text(f"t = {t[i]:5.2f} s")
        return [trail, point, *arms, *discs, *axes, *labels, title]

    anim = animation.FuncAnimation(fig, draw, frames=len(frames), blit=False)
    tmp = path + ".tmp.mp4"
    anim.save(tmp, writer=animation.FFMpegWriter(fps=fps, bitrate=1200))
    plt.close(fig)
    os.replace(tmp, path)
    return path
