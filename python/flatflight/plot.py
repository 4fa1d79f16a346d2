"""Figures of flatflight runs, after the paper's Figs. 4-9 (matplotlib).

Reads only the files a run writes (log.csv, summary.json, config.yaml), so it needs numpy,
matplotlib and PyYAML but not the compiled module. Importing it leaves matplotlib's backend
alone (inline plots in a notebook keep working); the command line's script chooses Agg.
"""

import json
import os

import matplotlib.pyplot as plt
import numpy as np
import yaml

# The paper's hardware bounds (Fig. 6: constant heading; Fig. 9: rotating heading) [m].
PAPER_BOUND_M = {"constant": 0.10, "rotating": 0.15, "rate": 0.15}


def read_log(path):
    """log.csv as a dict of 1-D numpy arrays keyed by column name."""
    data = np.genfromtxt(path, delimiter=",", names=True)
    if data.size == 0:
        raise ValueError(f"{path}: no rows")
    data = np.atleast_1d(data)
    return {name: data[name] for name in data.dtype.names}


def _run_info(run_dir):
    with open(os.path.join(run_dir, "summary.json"), encoding="utf-8") as f:
        summary = json.load(f)
    with open(os.path.join(run_dir, "config.yaml"), encoding="utf-8") as f:
        config = yaml.safe_load(f)
    return summary, config


def _title(what, summary):
    return (f"{what}\nscenario {summary['scenario']}, controller {summary['controller']}, "
            f"heading {summary['heading']}")


def _save(fig, path):
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_commands(log, summary, config, path):
    """Fig. 4: roll and pitch commands [deg] and speed [m/s] along one lap (or the flight)."""
    traj = config["trajectory"]
    lap = traj.get("lap_s", traj.get("period_s"))
    t = log["t_s"]
    if lap is None:  # hover, waypoints: the whole flight
        sel = np.ones_like(t, dtype=bool)
    else:
        start = float(config["simulation"]["metrics_start_s"])
        sel = (t >= start) & (t <= start + float(lap))
        if not sel.any():
            sel = np.ones_like(t, dtype=bool)
    fig, ax = plt.subplots(figsize=(8, 4.5))
    ax.plot(t[sel], np.degrees(log["roll_cmd_rad"][sel]), label="roll command [deg]")
    ax.plot(t[sel], np.degrees(log["pitch_cmd_rad"][sel]), label="pitch command [deg]")
    speed = np.sqrt(log["vn_mps"] ** 2 + log["ve_mps"] ** 2 + log["vd_mps"] ** 2)
    ax.plot(t[sel], speed[sel], "k--", label="speed [m/s]")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("angle [deg] / speed [m/s]")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper right")
    ax.set_title(_title("Roll and pitch commands and speed along one lap (paper Fig. 4)", summary))
    return _save(fig, path)


def plot_path_3d(log, summary, path):
    """Figs. 5 and 7: desired and actual path in 3-D (altitude up)."""
    fig = plt.figure(figsize=(7, 6))
    ax = fig.add_subplot(projection="3d")
    ax.plot(log["pn_ref_m"], log["pe_ref_m"], -log["pd_ref_m"], "k--", label="desired")
    ax.plot(log["pn_m"], log["pe_m"], -log["pd_m"], "tab:blue", lw=1.2, label="actual")
    ax.set_xlabel("north [m]")
    ax.set_ylabel("east [m]")
    ax.set_zlabel("altitude -pd [m]")
    ax.legend(loc="upper left")
    ax.set_title(_title("Desired and actual path (paper Figs. 5, 7)", summary))
    return _save(fig, path)


def plot_errors(log, summary, config, path):
    """Figs. 6 and 9: position errors per axis over time, with the paper's bound."""
    fig, ax = plt.subplots(figsize=(8, 4.5))
    t = log["t_s"]
    for col, name in (("err_n_m", "north"), ("err_e_m", "east"), ("err_d_m", "down")):
        ax.plot(t, log[col], label=name)
    bound = PAPER_BOUND_M.get(summary["heading"], 0.15)
    ax.axhline(bound, color="gray", ls=":", label=f"paper bound +-{bound:.2f} m")
    ax.axhline(-bound, color="gray", ls=":")
    ax.axvline(float(config["simulation"]["metrics_start_s"]), color="gray", ls="--", lw=0.8,
               label="statistics start")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("position error (actual - desired) [m]")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper right", ncol=2)
    rms = summary["rms_error_m"]["3d"]
    ax.set_title(_title(f"Position errors (paper Figs. 6, 9); rms 3-D {rms:.4f} m", summary))
    return _save(fig, path)


def plot_heading(log, summary, path):
    """Fig. 8: desired and actual heading, wrapped to (-pi, pi]."""
    fig, ax = plt.subplots(figsize=(8, 4))
    t = log["t_s"]
    ax.plot(t, log["psi_ref_rad"], "k--", label="desired")
    ax.plot(t, log["psi_rad"], "tab:orange", lw=1.0, label="actual")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("heading psi [rad]")
    ax.set_ylim(-3.5, 3.5)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper right")
    ax.set_title(_title("Desired and actual heading (paper Fig. 8)", summary))
    return _save(fig, path)


def plot_rotors(log, summary, config, path):
    """Rotor speeds with their limits, and the thrust command."""
    cols = sorted((c for c in log if c.startswith("rotor") and c.endswith("_radps")),
                  key=lambda c: int(c[5:-6]))
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    t = log["t_s"]
    for c in cols:
        a1.plot(t, log[c], lw=0.8, label=c.replace("_radps", ""))
    v = config["vehicle"]
    a1.axhline(float(v["max_speed_radps"]), color="r", ls=":", label="speed limits")
    a1.axhline(float(v["min_speed_radps"]), color="r", ls=":")
    a1.set_ylabel("rotor speed [rad/s]")
    a1.grid(True, alpha=0.3)
    a1.legend(loc="center right", ncol=2, fontsize=8)
    a2.plot(t, log["thrust_cmd_N"], "k", label="thrust command")
    a2.set_xlabel("time [s]")
    a2.set_ylabel("thrust [N]")
    a2.grid(True, alpha=0.3)
    a2.legend(loc="upper right")
    a1.set_title(_title("Rotor speeds and thrust command", summary))
    return _save(fig, path)


def plot_run(run_dir):
    """Writes every figure of a `flatflight fly` run directory; returns their paths."""
    summary, config = _run_info(run_dir)
    log = read_log(os.path.join(run_dir, "log.csv"))
    out = lambda name: os.path.join(run_dir, name)  # noqa: E731
    return [
        plot_commands(log, summary, config, out("fig4_commands.png")),
        plot_path_3d(log, summary, out("fig5_path_3d.png")),
        plot_errors(log, summary, config, out("fig6_errors.png")),
        plot_heading(log, summary, out("fig8_heading.png")),
        plot_rotors(log, summary, config, out("rotors_thrust.png")),
    ]


def plot_compare(compare_dir):
    """Overlays every controller's 3-D position error of a `flatflight compare` directory."""
    with open(os.path.join(compare_dir, "compare.json"), encoding="utf-8") as f:
        rows = json.load(f)
    fig, ax = plt.subplots(figsize=(8, 4.8))
    for row in rows:
        log = read_log(os.path.join(compare_dir, f"log_{row['controller']}.csv"))
        err = np.sqrt(log["err_n_m"] ** 2 + log["err_e_m"] ** 2 + log["err_d_m"] ** 2)
        label = f"{row['controller']} (rms {row['rms_error_m']['3d']:.3f} m"
        label += ", diverged)" if row["diverged"] else ")"
        ax.semilogy(log["t_s"], np.maximum(err, 1e-5), lw=1.0, label=label)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("3-D position error [m] (log scale)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(loc="lower right", fontsize=8)
    first = rows[0]
    ax.set_title(f"Position error of each controller\nscenario {first['scenario']}, "
                 f"heading {first['heading']}")
    return [_save(fig, os.path.join(compare_dir, "compare_errors.png"))]
