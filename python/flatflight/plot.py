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

from . import course as _course
from .course import error_bound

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


def _shade_saturation(ax, log, label=True):
    """Shades the time spans in which any command saturated."""
    for i, (a, b) in enumerate(_course.saturated_spans(log)):
        ax.axvspan(a, b, color="tab:red", alpha=0.12, lw=0,
                   label="saturated" if (label and i == 0) else None)


def _one_lap(log, config):
    traj = config["trajectory"]
    lap = traj.get("lap_s", traj.get("period_s"))
    t = log["t_s"]
    if lap is None:  # hover, waypoints: the whole flight
        return np.ones_like(t, dtype=bool), "the flight"
    start = float(config["simulation"]["metrics_start_s"])
    sel = (t >= start) & (t <= start + float(lap))
    if not sel.any():
        return np.ones_like(t, dtype=bool), "the flight"
    return sel, "one lap"


def plot_commands(log, summary, config, path):
    """Fig. 4: roll and pitch commands [deg] and speed [m/s] along one lap (or the flight),
    on separate axes."""
    sel, span = _one_lap(log, config)
    t = log["t_s"]
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    a1.plot(t[sel], np.degrees(log["roll_cmd_rad"][sel]), label="roll command")
    a1.plot(t[sel], np.degrees(log["pitch_cmd_rad"][sel]), label="pitch command")
    a1.set_ylabel("angle [deg]")
    speed = np.sqrt(log["vn_mps"] ** 2 + log["ve_mps"] ** 2 + log["vd_mps"] ** 2)
    a2.plot(t[sel], speed[sel], "k", label="speed")
    a2.set_ylabel("speed [m/s]")
    a2.set_xlabel("time [s]")
    for a in (a1, a2):
        a.grid(True, alpha=0.3)
        _shade_saturation(a, {k: v[sel] for k, v in log.items()}, label=a is a1)
        a.legend(loc="upper right")
    a1.set_title(_title(f"Roll and pitch commands and speed along {span} (paper Fig. 4)",
                        summary))
    return _save(fig, path)


def plot_reference(csv_path, path, title="the configured trajectory"):
    """The paper's Fig. 4 from `flatflight reference`: the feed-forward roll and pitch [deg],
    the speed [m/s] and the thrust [N] of the reference, on separate axes."""
    ref = read_log(csv_path)
    t = ref["t_s"]
    fig, (a1, a2, a3) = plt.subplots(3, 1, figsize=(8, 7.5), sharex=True)
    a1.plot(t, np.degrees(ref["roll_rad"]), label="roll")
    a1.plot(t, np.degrees(ref["pitch_rad"]), label="pitch")
    a1.set_ylabel("angle [deg]")
    speed = np.sqrt(ref["vn_mps"] ** 2 + ref["ve_mps"] ** 2 + ref["vd_mps"] ** 2)
    a2.plot(t, speed, "k", label="speed")
    a2.set_ylabel("speed [m/s]")
    a3.plot(t, ref["thrust_N"], "tab:red", label="thrust")
    a3.set_ylabel("thrust [N]")
    a3.set_xlabel("time [s]")
    for a in (a1, a2, a3):
        a.grid(True, alpha=0.3)
        a.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0))
    a1.set_title(f"Feed-forward reference of {title} (paper Fig. 4)")
    return _save(fig, path)


def plot_path_3d(log, summary, config, path, course=None):
    """Figs. 5 and 7: desired and actual path in 3-D (altitude up), equal aspect, with start
    and end markers, the heading as arrows and a course's gates and inserted points."""
    fig = plt.figure(figsize=(7, 6))
    ax = fig.add_subplot(projection="3d")
    n, e, up = log["pn_m"], log["pe_m"], -log["pd_m"]
    ax.plot(log["pn_ref_m"], log["pe_ref_m"], -log["pd_ref_m"], "k--", label="desired")
    ax.plot(n, e, up, "tab:blue", lw=1.2, label="actual")
    ax.scatter([n[0]], [e[0]], [up[0]], color="tab:green", s=40, label="start")
    ax.scatter([n[-1]], [e[-1]], [up[-1]], color="tab:red", marker="s", s=40, label="end")
    step = max(1, len(n) // 24)
    span = max(np.ptp(n), np.ptp(e), np.ptp(up), 0.1)
    psi = log["psi_rad"][::step]
    ax.quiver(n[::step], e[::step], up[::step], np.cos(psi), np.sin(psi), 0 * psi,
              length=0.08 * span, color="tab:orange", lw=0.8, label="heading")
    if course is not None:
        _course.draw_3d(ax, course, "neu")
    ax.set_box_aspect((max(np.ptp(n), 1e-3), max(np.ptp(e), 1e-3), max(np.ptp(up), 1e-3)))
    ax.set_xlabel("north [m]")
    ax.set_ylabel("east [m]")
    ax.set_zlabel("altitude -pd [m]")
    ax.legend(loc="upper left", fontsize=8)
    ax.set_title(_title("Desired and actual path, equal axes (paper Figs. 5, 7)", summary))
    return _save(fig, path)


def plot_top_view(log, summary, config, path, course=None):
    """The path seen from above (north up, east right), equal aspect, start, end, and a course's
    corridor, gates and inserted points."""
    fig, ax = plt.subplots(figsize=(7, 6))
    if course is not None:
        _course.draw_top(ax, course)
    ax.plot(log["pe_ref_m"], log["pn_ref_m"], "k--", label="desired")
    ax.plot(log["pe_m"], log["pn_m"], "tab:blue", lw=1.2, label="actual")
    ax.plot(log["pe_m"][0], log["pn_m"][0], "o", color="tab:green", label="start")
    ax.plot(log["pe_m"][-1], log["pn_m"][-1], "s", color="tab:red", label="end")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("east [m]")
    ax.set_ylabel("north [m]")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize=8)
    ax.set_title(_title("Top view, equal axes", summary))
    return _save(fig, path)


def plot_errors(log, summary, config, path):
    """Figs. 6 and 9: position errors per axis over time, with the bound of error_bound()."""
    fig, ax = plt.subplots(figsize=(8, 4.5))
    t = log["t_s"]
    for col, name in (("err_n_m", "north"), ("err_e_m", "east"), ("err_d_m", "down")):
        ax.plot(t, log[col], label=name)
    bound, source = error_bound(summary, config)
    err = np.abs(np.concatenate([log["err_n_m"], log["err_e_m"], log["err_d_m"]]))
    largest = float(np.nanmax(err)) if np.isfinite(err).any() else 0.0
    if _course.bound_in_scale(bound, largest):
        ax.axhline(bound, color="gray", ls=":", label=f"{source} +-{bound:.3g} m")
        ax.axhline(-bound, color="gray", ls=":")
    else:
        ax.plot([], [], " ", label=f"{source} +-{bound:.3g} m: beyond this scale")
    ax.axvline(float(config["simulation"]["metrics_start_s"]), color="gray", ls="--", lw=0.8,
               label="statistics start")
    end = config["simulation"].get("metrics_end_s")
    if end is not None:
        ax.axvline(float(end), color="gray", ls="-.", lw=0.8, label="path's end (hover after)")
    _shade_saturation(ax, log)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("position error (actual - desired) [m]")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper right", ncol=2)
    rms = summary["rms_error_m"]["3d"]
    ax.set_title(_title(f"Position errors (paper Figs. 6, 9); rms 3-D {rms:.4f} m", summary))
    return _save(fig, path)


def plot_heading(log, summary, path):
    """Fig. 8: desired and actual heading, unwrapped, and the heading error."""
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    t = log["t_s"]
    a1.plot(t, np.unwrap(log["psi_ref_rad"]), "k--", label="desired")
    a1.plot(t, np.unwrap(log["psi_rad"]), "tab:orange", lw=1.0, label="actual")
    a1.set_ylabel("heading psi, unwrapped [rad]")
    a2.plot(t, np.degrees(log["err_psi_rad"]), "tab:orange", lw=1.0, label="actual - desired")
    a2.set_ylabel("heading error [deg]")
    a2.set_xlabel("time [s]")
    for a in (a1, a2):
        a.grid(True, alpha=0.3)
        _shade_saturation(a, log, label=a is a1)
        a.legend(loc="upper left")
    a1.set_title(_title("Desired and actual heading (paper Fig. 8)", summary))
    return _save(fig, path)


def plot_attitude(log, summary, path):
    """Commanded against actual roll and pitch: the inner loop's lag, in degrees."""
    fig, axes = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    t = log["t_s"]
    for a, name in zip(axes, ("roll", "pitch")):
        a.plot(t, np.degrees(log[f"{name}_cmd_rad"]), "k--", lw=1.0, label=f"{name} command")
        a.plot(t, np.degrees(log[f"{name}_rad"]), "tab:blue", lw=1.0, label=f"{name} flown")
        a.set_ylabel(f"{name} [deg]")
        a.grid(True, alpha=0.3)
        _shade_saturation(a, log, label=name == "roll")
        a.legend(loc="upper right")
    axes[-1].set_xlabel("time [s]")
    axes[0].set_title(_title("Commanded and flown attitude", summary))
    return _save(fig, path)


def plot_rotors(log, summary, config, path):
    """Rotor speeds with their limits and the hover speed, and the thrust command."""
    cols = sorted((c for c in log if c.startswith("rotor") and c.endswith("_radps")),
                  key=lambda c: int(c[5:-6]))
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    t = log["t_s"]
    for c in cols:
        a1.plot(t, log[c], lw=0.8, label=c.replace("_radps", ""))
    v = config["vehicle"]
    a1.axhline(float(v["max_speed_radps"]), color="r", ls=":", label="speed limits")
    a1.axhline(float(v["min_speed_radps"]), color="r", ls=":")
    n_rotors = len(v.get("rotors", [])) or len(cols)
    hover = np.sqrt(float(v["mass_kg"]) * float(v["gravity_mps2"]) /
                    (n_rotors * float(v["kf_N_per_radps2"])))
    a1.axhline(hover, color="gray", ls="--", lw=0.8, label="hover speed")
    a1.set_ylabel("rotor speed [rad/s]")
    a2.plot(t, log["thrust_cmd_N"], "k", label="thrust command")
    a2.set_xlabel("time [s]")
    a2.set_ylabel("thrust [N]")
    for a in (a1, a2):
        a.grid(True, alpha=0.3)
        _shade_saturation(a, log, label=a is a1)
        a.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8)  # outside the data
    a1.set_title(_title("Rotor speeds and thrust command", summary))
    return _save(fig, path)


FIGURES = ("fig4_commands.png", "fig5_path_3d.png", "top_view.png", "fig6_errors.png",
           "fig8_heading.png", "attitude.png", "rotors_thrust.png")


def plot_run(run_dir):
    """Writes every figure (FIGURES) of a `flatflight fly` run directory, a diverged flight's
    too (up to the divergence); returns their paths."""
    summary, config = _run_info(run_dir)
    log = read_log(os.path.join(run_dir, "log.csv"))
    course = _course.load(run_dir, config)
    out = lambda name: os.path.join(run_dir, name)  # noqa: E731
    return [
        plot_commands(log, summary, config, out("fig4_commands.png")),
        plot_path_3d(log, summary, config, out("fig5_path_3d.png"), course),
        plot_top_view(log, summary, config, out("top_view.png"), course),
        plot_errors(log, summary, config, out("fig6_errors.png")),
        plot_heading(log, summary, out("fig8_heading.png")),
        plot_attitude(log, summary, out("attitude.png")),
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


def _campaign_table(out_dir):
    import csv

    with open(os.path.join(out_dir, "flights.csv"), encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise ValueError(f"{out_dir}/flights.csv: no rows")
    fixed = ("flight", "controller", "status", "attempts")
    first_stat = list(rows[0]).index("rms_n_m")
    params = [c for c in list(rows[0])[len(fixed):first_stat]]
    # A column that never varies (an axis drawn from [0, 0]) tells nothing: left out.
    params = [c for c in params if len({r[c] for r in rows}) > 1]
    return rows, params


CAMPAIGN_FIGURES = ("campaign_cdf.png", "campaign_vs_values.png", "campaign_failure_map.png")


def plot_campaign(out_dir, map_keys=None):
    """The figures of a `flatflight campaign` directory: the CDF of the rms 3-D error per
    controller, the rms error against each drawn value, and the failure map over two drawn
    values (map_keys, default the first two); returns their paths."""
    rows, params = _campaign_table(out_dir)
    controllers = list(dict.fromkeys(r["controller"] for r in rows))
    ok = lambda r: r["status"] == "ok"  # noqa: E731
    paths = []
    fig, ax = plt.subplots(figsize=(8, 5))
    for c in controllers:
        e = np.sort([float(r["rms_3d_m"]) for r in rows if r["controller"] == c and ok(r)])
        n = sum(r["controller"] == c for r in rows)
        if len(e):  # the fraction of all of the controller's flights: failures never arrive
            ax.step(e, np.arange(1, len(e) + 1) / n, where="post",
                    label=f"{c} ({100 * (1 - len(e) / n):.1f}% failed)")
    ax.set_xscale("log")
    ax.set_xlabel("rms 3-D position error [m]")
    ax.set_ylabel("fraction of flights")
    ax.set_ylim(0, 1.02)
    ax.grid(True, alpha=0.3, which="both")
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8)
    ax.set_title("Campaign: error distribution per controller")
    paths.append(_save(fig, os.path.join(out_dir, "campaign_cdf.png")))

    cols = min(3, max(1, len(params)))
    nrows = max(1, -(-len(params) // cols))
    fig, axes = plt.subplots(nrows, cols, figsize=(4.2 * cols, 3.2 * nrows), squeeze=False)
    for k, p in enumerate(params):
        a = axes[k // cols][k % cols]
        for c in controllers:
            sel = [r for r in rows if r["controller"] == c and ok(r)]
            a.scatter([float(r[p]) for r in sel], [float(r["rms_3d_m"]) for r in sel], s=4,
                      alpha=0.5, label=c)
        a.set_xlabel(p, fontsize=8)
        a.set_ylabel("rms 3-D [m]", fontsize=8)
        a.set_yscale("log")
        a.grid(True, alpha=0.3)
    for k in range(len(params), nrows * cols):
        axes[k // cols][k % cols].axis("off")
    if params:
        axes[0][0].legend(fontsize=7, markerscale=3)
    fig.suptitle("Campaign: rms error against each drawn value (flights that did not fail)")
    paths.append(_save(fig, os.path.join(out_dir, "campaign_vs_values.png")))

    keys = list(map_keys) if map_keys else params[:2]
    if len(keys) != 2 or any(k not in params for k in keys):
        raise ValueError(f"the failure map needs two drawn values of {params}, got {keys}")
    fig, axes = plt.subplots(1, len(controllers), figsize=(3.6 * len(controllers), 3.6),
                             squeeze=False)
    for a, c in zip(axes[0], controllers):
        sel = [r for r in rows if r["controller"] == c and r["status"] != "invalid"]
        good = [r for r in sel if ok(r)]
        bad = [r for r in sel if not ok(r)]
        a.scatter([float(r[keys[0]]) for r in good], [float(r[keys[1]]) for r in good], s=4,
                  color="0.7", label="flown")
        a.scatter([float(r[keys[0]]) for r in bad], [float(r[keys[1]]) for r in bad], s=14,
                  color="tab:red", marker="x", label="failed")
        a.set_title(f"{c}: {len(bad)} of {len(sel)} failed", fontsize=9)
        a.set_xlabel(keys[0], fontsize=8)
        a.set_ylabel(keys[1], fontsize=8)
    axes[0][0].legend(fontsize=7)
    fig.suptitle("Campaign: failures over two drawn values")
    paths.append(_save(fig, os.path.join(out_dir, "campaign_failure_map.png")))
    return paths
