"""One self-contained HTML page of a flatflight run (Plotly, no network). At the top the summary
table and, in the first view, the course from above (equal axes, fitting every gate, the
corridor and the inserted points) beside the path in 3-D (rotatable); below, against time, the
position error with its bound, the heading error, the attitude commands and the rotor speeds
with their limits, every span in which a command saturated shaded.

Reads the files a run writes (log.csv, summary.json, config.yaml, course.json) and needs numpy,
PyYAML and plotly (Debian python3-plotly). The page embeds plotly.js: the minified 2-D and 3-D
bundle (npm plotly.js-gl3d-dist-min, 1.6 MB) when it is found, else plotly's whole one (8.7 MB
in Debian's package). Long flights are decimated to MAX_POINTS samples per trace, keeping each
interval's extremes of the errors, so that a page stays under 3 MB.
"""

import html
import json
import os

import numpy as np
import plotly.graph_objects as go
import yaml
from plotly.subplots import make_subplots

from . import course as _course

MAX_POINTS = 2400
BUNDLE = os.path.join("plotly.js-gl3d-dist-min", "plotly-gl3d.min.js")


def plotly_js():
    """The plotly.js the page embeds: $FLATFLIGHT_PLOTLY_JS, the bundle installed beside this
    file, the source tree's (python/plotlyjs, scripts/install-deps.sh), else plotly's own."""
    given = os.environ.get("FLATFLIGHT_PLOTLY_JS")
    if given:
        with open(given, encoding="utf-8") as f:  # named, so a missing file is an error
            return f.read()
    here = os.path.dirname(os.path.abspath(__file__))
    for path in (os.path.join(here, os.path.basename(BUNDLE)),
                 os.path.join(here, "..", "plotlyjs", "node_modules", BUNDLE)):
        if os.path.isfile(path):
            with open(path, encoding="utf-8") as f:
                return f.read()
    from plotly.offline import get_plotlyjs

    return get_plotlyjs()


def _read(run_dir):
    data = np.atleast_1d(np.genfromtxt(os.path.join(run_dir, "log.csv"), delimiter=",",
                                       names=True))
    if data.size == 0:
        raise ValueError(f"{run_dir}/log.csv: no rows")
    log = {n: data[n] for n in data.dtype.names}
    with open(os.path.join(run_dir, "summary.json"), encoding="utf-8") as f:
        summary = json.load(f)
    config = {}
    config_path = os.path.join(run_dir, "config.yaml")
    if os.path.exists(config_path):
        with open(config_path, encoding="utf-8") as f:
            config = yaml.safe_load(f) or {}
    return log, summary, config


def kept_samples(series, max_points=MAX_POINTS):
    """Indices of the samples a page keeps: all of them up to max_points, else in each of about
    max_points / (1 + 2 len(series)) intervals its first sample and every series' smallest and
    largest (so a peak error survives the decimation)."""
    n = len(series[0])
    if n <= max_points:
        return np.arange(n)
    buckets = max(1, max_points // (1 + 2 * len(series)))
    edges = np.linspace(0, n, buckets + 1).astype(int)
    keep = [edges[:-1], [n - 1]]
    for y in series:
        for a, b in zip(edges[:-1], edges[1:]):
            keep.append([a + int(np.argmin(y[a:b])), a + int(np.argmax(y[a:b]))])
    return np.unique(np.concatenate([np.asarray(k, dtype=int) for k in keep]))


def _num(v, digits=4):
    """A summary number as text; "-" for one summary.json holds as null (not a number)."""
    return "-" if v is None else f"{v:.{digits}g}"


def summary_rows(s, config):
    """The summary table's rows (label, value) from summary.json."""
    end = s.get("metrics_end_s")
    window = f"{_num(s['metrics_start_s'])} s to " + ("the end" if end is None else f"{_num(end)} s")
    rms, mx = s["rms_error_m"], s["max_abs_error_m"]
    bound, source = _course.error_bound(s, config)
    tilt = s.get("max_tilt_rad")
    rows = [("statistics over", window),
            ("rms error 3-D [m]", f"{_num(rms['3d'])} (N {_num(rms['north'], 3)}, "
                                  f"E {_num(rms['east'], 3)}, D {_num(rms['down'], 3)})"),
            ("max error 3-D [m]", f"{_num(mx['3d'])} against the {source} {bound:.3g}"),
            ("rms / max heading error [rad]",
             f"{_num(s['rms_heading_error_rad'])} / {_num(s['max_abs_heading_error_rad'])}"),
            ("saturated fraction", _num(s["saturated_fraction"], 3)),
            ("max tilt [deg], max speed [m/s]",
             f"{_num(None if tilt is None else np.degrees(tilt))}, {_num(s['max_speed_mps'], 3)}"),
            ("thrust [N]", f"{_num(s['thrust_N']['min'], 3)} .. {_num(s['thrust_N']['max'], 3)}")]
    after = s.get("after_metrics_end")
    if after:
        rows.append(("after the path: rms / max 3-D [m]",
                     f"{_num(after['rms_error_m']['3d'])} / {_num(after['max_abs_error_m']['3d'])}"))
    rows.append(("flown [s]", _num(s["flown_s"]) + (" DIVERGED: " + s["message"]
                                                    if s.get("diverged") else "")))
    return rows


def _refs(fig, row, col):
    """The axis references ("x2", "y2") of a 2-D subplot, for shapes placed by hand (plotly
    5.4's add_hline and add_vrect fail on a figure holding a 3-D trace)."""
    sp = fig.get_subplot(row, col)
    return (sp.xaxis.plotly_name.replace("axis", ""), sp.yaxis.plotly_name.replace("axis", ""))


def _hline(fig, y, row, col, color):
    x, yr = _refs(fig, row, col)
    fig.add_shape(type="line", x0=0, x1=1, xref=x + " domain", y0=y, y1=y, yref=yr,
                  line={"dash": "dot", "color": color, "width": 1})


def _vrect(fig, x0, x1, row, col):
    x, y = _refs(fig, row, col)
    fig.add_shape(type="rect", x0=x0, x1=x1, xref=x, y0=0, y1=1, yref=y + " domain",
                  fillcolor="red", opacity=0.12, line={"width": 0}, layer="below")


def _figure(log, s, config, course):
    t = log["t_s"]
    err3 = np.sqrt(log["err_n_m"] ** 2 + log["err_e_m"] ** 2 + log["err_d_m"] ** 2)
    i = kept_samples([err3, np.abs(log["err_psi_rad"])])
    rotors = sorted((c for c in log if c.startswith("rotor") and c.endswith("_radps")),
                    key=lambda c: int(c[5:-6]))
    fig = make_subplots(
        rows=3, cols=2, column_widths=[0.5, 0.5], row_heights=[0.44, 0.28, 0.28],
        vertical_spacing=0.08, horizontal_spacing=0.08,
        specs=[[{"type": "xy"}, {"type": "scene"}], [{"type": "xy"}, {"type": "xy"}],
               [{"type": "xy"}, {"type": "xy"}]],
        subplot_titles=("from above (east right, north up) [m]", "path in 3-D (east, north, up) [m]",
                        "position error, actual - desired [m]", "heading error [deg]",
                        "roll and pitch, commanded and flown [deg]",
                        "rotor speeds [rad/s]" if rotors else "thrust command [N]"))
    r = lambda v, d: np.round(v[i], d)  # noqa: E731 - shorter numbers, a smaller page
    if course is not None:
        en = course["waypoints_ned_m"][:, [1, 0]]
        if course["corridor_m"] is not None:  # a trace per shape: overlaps stay filled
            name = f"corridor +-{course['corridor_m']:g} m"
            for k, shape in enumerate(_course.corridor_outlines(en, course["corridor_m"])):
                fig.add_trace(go.Scatter(x=np.round(shape[:, 0], 4), y=np.round(shape[:, 1], 4),
                                         mode="lines", fill="toself", line={"width": 0},
                                         fillcolor="rgba(44,160,44,0.15)", hoverinfo="skip",
                                         legendgroup="corridor", showlegend=k == 0, name=name),
                              row=1, col=1)
        g, ins = _course.gates(course), _course.inserted(course)
        fig.add_trace(go.Scatter(x=g[:, 1], y=g[:, 0], mode="markers", name="gates (waypoints)",
                                 marker={"symbol": "square-open", "size": 12, "color": "black",
                                         "line": {"width": 2}}), row=1, col=1)
        if len(ins):
            fig.add_trace(go.Scatter(x=ins[:, 1], y=ins[:, 0], mode="markers",
                                     name="inserted for the corridor",
                                     marker={"size": 6, "color": "crimson"}), row=1, col=1)
        fig.add_trace(go.Scatter3d(x=g[:, 1], y=g[:, 0], z=-g[:, 2], mode="markers",
                                   name="gates in 3-D", marker={"symbol": "square", "size": 5,
                                                                "color": "black"}), row=1, col=2)
    for name, n, e, d, dash, color in (
            ("desired", log["pn_ref_m"], log["pe_ref_m"], log["pd_ref_m"], "dash", "black"),
            ("flown", log["pn_m"], log["pe_m"], log["pd_m"], "solid", "royalblue")):
        fig.add_trace(go.Scatter(x=r(e, 4), y=r(n, 4), mode="lines", name=name,
                                 line={"dash": dash, "color": color, "width": 1.5}), row=1, col=1)
        fig.add_trace(go.Scatter3d(x=r(e, 4), y=r(n, 4), z=r(-d, 4), mode="lines",
                                   name=name + " (3-D)", showlegend=False,
                                   line={"dash": dash, "color": color, "width": 4}), row=1, col=2)
    fig.update_yaxes(scaleanchor="x", scaleratio=1, row=1, col=1)
    tt = r(t, 4)
    for col, label in (("err_n_m", "north"), ("err_e_m", "east"), ("err_d_m", "down")):
        fig.add_trace(go.Scatter(x=tt, y=r(log[col], 6), name=f"error {label}", mode="lines",
                                 line={"width": 1}), row=2, col=1)
    fig.add_trace(go.Scatter(x=tt, y=r(err3, 6), name="error 3-D", mode="lines",
                             line={"width": 1, "color": "black"}), row=2, col=1)
    bound, source = _course.error_bound(s, config)
    peak = float(np.nanmax(err3)) if np.isfinite(err3).any() else 0.0
    if _course.bound_in_scale(bound, peak):
        for sign in (1, -1):
            _hline(fig, sign * bound, 2, 1, "gray")
    else:
        x, y = _refs(fig, 2, 1)
        fig.add_annotation(x=0.01, y=0.98, xref=x + " domain", yref=y + " domain",
                           xanchor="left", showarrow=False, font={"size": 10},
                           text=f"{source} +-{bound:.3g} m: beyond this scale "
                                f"(largest error {peak:.3g} m)")
    fig.add_trace(go.Scatter(x=tt, y=np.round(np.degrees(log["err_psi_rad"][i]), 4),
                             name="heading error", mode="lines",
                             line={"width": 1, "color": "darkorange"}), row=2, col=2)
    for name in ("roll", "pitch"):
        fig.add_trace(go.Scatter(x=tt, y=np.round(np.degrees(log[f"{name}_cmd_rad"][i]), 3),
                                 name=f"{name} command", line={"width": 1, "dash": "dash"}),
                      row=3, col=1)
        fig.add_trace(go.Scatter(x=tt, y=np.round(np.degrees(log[f"{name}_rad"][i]), 3),
                                 name=f"{name} flown", line={"width": 1}), row=3, col=1)
    if rotors:
        for c in rotors:
            fig.add_trace(go.Scatter(x=tt, y=r(log[c], 1), name=c.replace("_radps", ""),
                                     line={"width": 1}), row=3, col=2)
        v = config.get("vehicle", {})
        for key in ("min_speed_radps", "max_speed_radps"):
            if key in v:
                _hline(fig, float(v[key]), 3, 2, "red")
    else:
        fig.add_trace(go.Scatter(x=tt, y=r(log["thrust_cmd_N"], 4), name="thrust command"),
                      row=3, col=2)
    duration = float(t[-1] - t[0]) if len(t) > 1 else 1.0
    for a, b in _course.saturated_spans(log, 0.005 * duration):
        for row, col in ((2, 1), (2, 2), (3, 1), (3, 2)):
            _vrect(fig, a, b, row, col)
    for row, col in ((2, 1), (2, 2), (3, 1), (3, 2)):
        fig.update_xaxes(title_text="time [s]", row=row, col=col)
    fig.update_xaxes(title_text="east [m]", row=1, col=1)
    fig.update_yaxes(title_text="north [m]", row=1, col=1)
    fig.update_scenes(aspectmode="data", xaxis_title="east [m]", yaxis_title="north [m]",
                      zaxis_title="up [m]", camera={"eye": {"x": 0.8, "y": -2.3, "z": 2.1}})
    fig.update_layout(height=1250, template="plotly_white", margin={"t": 40, "b": 40},
                      legend={"font": {"size": 10}})
    return fig


PAGE = """<!DOCTYPE html>
<html>
<head>
<meta charset="utf-8">
<title>{title}</title>
<style>
body {{ font-family: sans-serif; margin: 8px 16px; }}
h1 {{ font-size: 16px; margin: 4px 0; }}
table#summary {{ border-collapse: collapse; font-size: 12px; margin: 4px 0 0 0; }}
table#summary td {{ padding: 1px 10px 1px 0; }}
table#summary td:first-child {{ color: #555; }}
</style>
<script type="text/javascript">{plotly}</script>
</head>
<body>
<h1>{title}</h1>
<table id="summary">{rows}</table>
<div id="report"></div>
<script type="text/javascript">
const figure = {figure};
Plotly.newPlot("report", figure.data, figure.layout, {{responsive: true}});
</script>
</body>
</html>
"""


def write_report(run_dir, path=None):
    """Writes RUN_DIR/report.html (or path); returns its path."""
    log, s, config = _read(run_dir)
    path = path or os.path.join(run_dir, "report.html")
    course = _course.load(run_dir, config)
    fig = _figure(log, s, config, course)
    title = (f"flatflight: scenario {s['scenario']}, controller {s['controller']}, heading "
             f"{s['heading']}" + ("; DIVERGED" if s.get("diverged") else ""))
    # Two rows per table row: the page's first view holds the table and the course.
    items = summary_rows(s, config)
    cells = []
    for k in range(0, len(items), 2):
        pair = items[k:k + 2]
        cells.append("<tr>" + "".join(f"<td>{html.escape(a)}</td><td>{html.escape(b)}</td>"
                                      for a, b in pair) + "</tr>")
    # The figure's JSON inside a script: "</" written as "<\\/" cannot end the script early.
    page = PAGE.format(title=html.escape(title), rows="".join(cells), plotly=plotly_js(),
                       figure=fig.to_json().replace("</", "<\\/"))
    tmp = path + ".tmp"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(page)
    os.replace(tmp, path)
    return path
