"""An MP4 of a flatflight run in 3-D: the reference path, the flown trail, the vehicle's body
axes (forward red, right green, down blue, from the logged attitude) and the reference point,
through matplotlib's ffmpeg writer (Debian ffmpeg). Altitude is up; axes in metres.
"""

import os

import matplotlib.pyplot as plt
import numpy as np
from matplotlib import animation


def _rotation(roll, pitch, yaw):
    """R_ib of ZYX Euler angles: body FRD to NED (docs/notation.md)."""
    cr, sr, cp, sp, cy, sy = (np.cos(roll), np.sin(roll), np.cos(pitch), np.sin(pitch),
                              np.cos(yaw), np.sin(yaw))
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def write_animation(run_dir, path=None, fps=20, arm_m=None):
    """Writes RUN_DIR/flight.mp4 (or path): one frame per 1/fps s of the flight; returns it."""
    data = np.atleast_1d(np.genfromtxt(os.path.join(run_dir, "log.csv"), delimiter=",",
                                       names=True))
    if data.size < 2:
        raise ValueError(f"{run_dir}/log.csv: fewer than two rows")
    log = {n: data[n] for n in data.dtype.names}
    path = path or os.path.join(run_dir, "flight.mp4")
    t = log["t_s"]
    # (east, north, up) for a right-handed picture seen from above with north up.
    ref = np.column_stack([log["pe_ref_m"], log["pn_ref_m"], -log["pd_ref_m"]])
    pos = np.column_stack([log["pe_m"], log["pn_m"], -log["pd_m"]])
    span = max(np.ptp(np.vstack([ref, pos]), axis=0).max(), 0.5)
    arm = arm_m or 0.12 * span
    frames = np.searchsorted(t, np.arange(t[0], t[-1], 1.0 / fps))
    fig = plt.figure(figsize=(6.4, 5.4), dpi=80)
    ax = fig.add_subplot(projection="3d")
    ax.plot(*ref.T, "k--", lw=0.8, label="reference")
    trail, = ax.plot([], [], [], color="tab:orange", lw=1.5, label="flight")
    point, = ax.plot([], [], [], "ko", ms=3)
    axes = [ax.plot([], [], [], color=c, lw=2)[0] for c in ("r", "g", "b")]
    lo, hi = np.vstack([ref, pos]).min(axis=0), np.vstack([ref, pos]).max(axis=0)
    mid = 0.5 * (lo + hi)
    for setter, m in zip((ax.set_xlim, ax.set_ylim, ax.set_zlim), mid):
        setter(m - 0.5 * span - arm, m + 0.5 * span + arm)
    ax.set_box_aspect((1, 1, 1))
    ax.set_xlabel("east [m]")
    ax.set_ylabel("north [m]")
    ax.set_zlabel("up [m]")
    ax.legend(loc="upper left", fontsize=8)
    title = ax.set_title("")
    # NED to (east, north, up): swap the first two axes, negate the third.
    ned_to_view = np.array([[0, 1, 0], [1, 0, 0], [0, 0, -1]])

    def draw(k):
        i = frames[k]
        trail.set_data_3d(*pos[: i + 1].T)
        point.set_data_3d(*ref[i : i + 1].T)
        R = ned_to_view @ _rotation(log["roll_rad"][i], log["pitch_rad"][i], log["psi_rad"][i])
        for j, line in enumerate(axes):
            tip = pos[i] + arm * R[:, j]
            line.set_data_3d(*np.column_stack([pos[i], tip]))
        title.set_text(f"t = {t[i]:5.2f} s")
        return [trail, point, *axes, title]

    anim = animation.FuncAnimation(fig, draw, frames=len(frames), blit=False)
    tmp = path + ".tmp.mp4"
    anim.save(tmp, writer=animation.FFMpegWriter(fps=fps, bitrate=1200))
    plt.close(fig)
    os.replace(tmp, path)
    return path
