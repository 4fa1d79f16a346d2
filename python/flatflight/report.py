"""One self-contained HTML page of a flatflight run (Plotly, no network): the 3-D path (the
reference and the flight, rotatable and zoomable), the position and heading errors, and the
commands, each against time. Reads the files a run writes (log.csv, summary.json, config.yaml)
and needs numpy, PyYAML and plotly (Debian python3-plotly); plotly.js is embedded whole.
"""

import json
import os

import numpy as np
import plotly.graph_objects as go
from plotly.subplots import make_subplots


def _read(run_dir):
    data = np.atleast_1d(np.genfromtxt(os.path.join(run_dir, "log.csv"), delimiter=",",
                                       names=True))
    if data.size == 0:
        raise ValueError(f"{run_dir}/log.csv: no rows")
    log = {n: data[n] for n in data.dtype.names}
    with open(os.path.join(run_dir, "summary.json"), encoding="utf-8") as f:
        summary = json.load(f)
    return log, summary


def write_report(run_dir, path=None):
    """Writes RUN_DIR/report.html (or path); returns its path."""
    log, s = _read(run_dir)
    path = path or os.path.join(run_dir, "report.html")
    t = log["t_s"]
    fig = make_subplots(
        rows=3, cols=2, column_widths=[0.55, 0.45],
        specs=[[{"type": "scene", "rowspan": 3}, {"type": "xy"}],
               [None, {"type": "xy"}], [None, {"type": "xy"}]],
        subplot_titles=("path (altitude up; north, east, up [m])", "position error [m]",
                        "roll and pitch commands [deg]", "thrust command [N]"))
    # NED to a right-handed (north, east, up) view: up = -down, east mirrored so the picture
    # is the one seen from above with north up and east right.
    for name, n, e, d, style in (
            ("reference", log["pn_ref_m"], log["pe_ref_m"], log["pd_ref_m"], "dash"),
            ("flight", log["pn_m"], log["pe_m"], log["pd_m"], "solid")):
        fig.add_trace(go.Scatter3d(x=e, y=n, z=-d, mode="lines", name=name,
                                   line={"dash": style, "width": 4}), row=1, col=1)
    for col, label in (("err_n_m", "north"), ("err_e_m", "east"), ("err_d_m", "down")):
        fig.add_trace(go.Scatter(x=t, y=log[col], name=f"error {label}", mode="lines"),
                      row=1, col=2)
    fig.add_trace(go.Scatter(x=t, y=np.degrees(log["roll_cmd_rad"]), name="roll command"),
                  row=2, col=2)
    fig.add_trace(go.Scatter(x=t, y=np.degrees(log["pitch_cmd_rad"]), name="pitch command"),
                  row=2, col=2)
    fig.add_trace(go.Scatter(x=t, y=log["thrust_cmd_N"], name="thrust command"), row=3, col=2)
    fig.update_xaxes(title_text="time [s]", row=3, col=2)
    fig.update_scenes(aspectmode="data", xaxis_title="east [m]", yaxis_title="north [m]",
                      zaxis_title="up [m]", camera={"eye": {"x": 1.5, "y": -1.9, "z": 1.3}})
    rms = s["rms_error_m"]["3d"]
    fig.update_layout(
        title=(f"flatflight: scenario {s['scenario']}, controller {s['controller']}, heading "
               f"{s['heading']}; rms 3-D error {rms:.4f} m from {s['metrics_start_s']:.1f} s"
               + ("; DIVERGED: " + s["message"] if s.get("diverged") else "")),
        height=900, template="plotly_white")
    html = fig.to_html(include_plotlyjs=True, full_html=True)
    tmp = path + ".tmp"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(html)
    os.replace(tmp, path)
    return path
