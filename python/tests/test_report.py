"""`flatflight fly --report` (a Plotly page, loaded in a real headless Chromium) and
`fly --animate` (an MP4 through ffmpeg), for a normal and a diverged flight."""

import json
import os
import re
import shutil
import subprocess

import pytest

BIN = os.environ.get("FLATFLIGHT_BIN", "build/flatflight")

# Added to a copy of the page by the test: records uncaught errors and console.error calls,
# and after the load writes them into the DOM, where --dump-dom shows them.
PROBE = """<script>
window.__errors = [];
window.addEventListener('error', e => window.__errors.push('uncaught: ' + e.message));
window.addEventListener('unhandledrejection', e => window.__errors.push('rejection: ' + e.reason));
const __error = console.error;
console.error = (...a) => { window.__errors.push('console.error: ' + a.join(' ')); __error(...a); };
// The page's layout as drawn: the viewport, the top view's plot area and every gate's pixel
// (from the axes' own mapping of data to pixels), the traces' names, the shaded spans and the
// summary table's cells.
function layout() {
  const gd = document.getElementById('report');
  if (!gd || !gd._fullLayout) return null;
  const fl = gd._fullLayout, r = gd.getBoundingClientRect();
  const xa = fl.xaxis, ya = fl.yaxis;  // the first 2-D subplot: the view from above
  const gates = gd.data.find(t => t.name === 'gates (waypoints)');
  return {viewport: [window.innerWidth, window.innerHeight],
    area: [r.left + xa._offset, r.top + ya._offset, r.left + xa._offset + xa._length,
           r.top + ya._offset + ya._length],
    gates: gates ? gates.x.map((x, i) => [r.left + xa._offset + xa.l2p(x),
                                         r.top + ya._offset + ya.l2p(gates.y[i])]) : [],
    traces: gd.data.map(t => t.name),
    shaded: (gd.layout.shapes || []).filter(s => s.type === 'rect').length,
    summary: Array.from(document.querySelectorAll('#summary td')).map(td => td.textContent)};
}
window.addEventListener('load', () => setTimeout(() => {
  const p = document.createElement('pre');
  p.id = 'probe';
  p.textContent = JSON.stringify({errors: window.__errors,
    svgs: document.querySelectorAll('svg.main-svg').length,
    gl: document.querySelectorAll('canvas').length, layout: layout()});
  document.body.appendChild(p);
}, 1500));
</script>"""


def fly(tmp_path, name, *args, expect=0):
    out = tmp_path / name
    res = subprocess.run([BIN, "fly", "--out", str(out), *args], capture_output=True, text=True)
    assert res.returncode == expect, res.stderr
    return out


def chromium():
    exe = shutil.which("chromium") or shutil.which("chromium-browser")
    assert exe, "chromium is not installed (scripts/install-deps.sh installs Debian's)"
    return [exe, "--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
            "--window-size=1400,950", "--virtual-time-budget=15000"]


def load_in_browser(html, tmp_path):
    probed = tmp_path / "probed.html"
    probed.write_text(html.read_text(encoding="utf-8").replace("<head>", "<head>" + PROBE, 1),
                      encoding="utf-8")
    dom = subprocess.run(chromium() + ["--dump-dom", probed.as_uri()], capture_output=True,
                         text=True, timeout=120).stdout
    m = re.search(r'<pre id="probe">(.*?)</pre>', dom, re.S)
    assert m, "the page never finished loading:\n" + dom[-2000:]
    return json.loads(m.group(1).replace("&quot;", '"').replace("&amp;", "&"))


def test_the_report_loads_in_chromium_without_errors_and_draws(tmp_path):
    ok = fly(tmp_path, "ok", "--report", "--set", "simulation.duration_s=10")
    bad = fly(tmp_path, "diverged", "--report", "--set", "controller.type=small_angle", expect=3)
    for run in (ok, bad):
        html = run / "report.html"
        text = html.read_text(encoding="utf-8")
        # Self-contained: plotly.js inline, nothing fetched (this machine has no network, so a
        # page that needed one would draw nothing below).
        assert not re.search(r'<script[^>]*\ssrc=', text[:2000] + text[-200000:])
        probe = load_in_browser(html, tmp_path)
        assert probe["errors"] == [], probe["errors"]
        assert probe["svgs"] >= 1 and probe["gl"] >= 1, probe  # the plots and the 3-D scene
    assert "DIVERGED" in (bad / "report.html").read_text(encoding="utf-8")
    # A deliberately broken page is caught by the same probe (the check can fail).
    broken = tmp_path / "broken.html"
    broken.write_text("<html><head></head><body><script>nosuchfunction();</script></body></html>")
    assert load_in_browser(broken, tmp_path)["errors"]
    # A screenshot of the page: a real picture, not an empty one.
    shot = tmp_path / "shot.png"
    subprocess.run(chromium() + [f"--screenshot={shot}", (ok / "report.html").as_uri()],
                   capture_output=True, timeout=120, check=True)
    assert shot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and shot.stat().st_size > 50_000


RACE_ROOM = os.path.join(os.environ.get("FLATFLIGHT_SOURCE", "."), "config", "race_room.yaml")


def test_a_courses_report_fits_every_gate_in_its_first_view_under_3_mb(tmp_path):
    run = fly(tmp_path, "race", "--report", "--config", RACE_ROOM)
    html = run / "report.html"
    assert html.stat().st_size < 3_000_000, html.stat().st_size
    probe = load_in_browser(html, tmp_path)
    assert probe["errors"] == [], probe["errors"]
    lay = probe["layout"]
    course = json.loads((run / "course.json").read_text())
    gates = [p for p, ins in zip(course["waypoints_ned_m"], course["inserted"]) if not ins]
    # Every gate the user gave (7 distinct points; the start is also the finish), drawn inside
    # the view from above and inside the window as it opens, with nothing scrolled.
    assert len(lay["gates"]) == len(gates) == 8, lay
    w, h = lay["viewport"]
    left, top, right, bottom = lay["area"]
    assert 0 <= left < right <= w and 0 <= top < bottom <= h, lay
    for x, y in lay["gates"]:
        assert left <= x <= right and top <= y <= bottom, (x, y, lay["area"])
    # North is up and east right: the northmost gate is drawn highest, the eastmost rightmost.
    north = [g[0] for g in gates]
    east = [g[1] for g in gates]
    ys = [p[1] for p in lay["gates"]]
    xs = [p[0] for p in lay["gates"]]
    assert ys[north.index(max(north))] == min(ys) and xs[east.index(max(east))] == max(xs)
    for name in ("inserted for the corridor", "corridor +-0.3 m", "heading error",
                 "rotor1", "error 3-D"):
        assert name in lay["traces"], (name, lay["traces"])
    summary = dict(zip(lay["summary"][::2], lay["summary"][1::2]))
    s = json.loads((run / "summary.json").read_text())
    assert summary["rms error 3-D [m]"].startswith(f"{s['rms_error_m']['3d']:.4g}")
    assert summary["statistics over"] == f"0 s to {s['metrics_end_s']:.4g} s"
    assert "after the path: rms / max 3-D [m]" in summary
    assert lay["shaded"] == 0 and s["saturated_fraction"] == 0.0


def test_a_flights_figures_mark_the_course_as_its_plan_does(tmp_path, monkeypatch):
    run = fly(tmp_path, "race", "--plot", "--config", RACE_ROOM)
    course = json.loads((run / "course.json").read_text())
    assert (sum(course["inserted"]), len(course["inserted"]), course["corridor_m"]) == (6, 14, 0.3)
    import yaml
    given = yaml.safe_load(open(RACE_ROOM))["trajectory"]["waypoints_ned_m"]
    gates = [p for p, ins in zip(course["waypoints_ned_m"], course["inserted"]) if not ins]
    assert gates == [[float(v) for v in p] for p in given]
    # The figures' own marks: what the top view and the 3-D path put in their legends.
    from flatflight import plot
    seen = {}
    monkeypatch.setattr(plot, "_save", lambda fig, path: seen.setdefault(
        os.path.basename(path), [t.get_text() for a in fig.axes if a.get_legend()
                                 for t in a.get_legend().get_texts()]))
    plot.plot_run(str(run))
    for name in ("top_view.png", "fig5_path_3d.png"):
        assert "gates (waypoints)" in seen[name] and "inserted for the corridor" in seen[name]
    assert "corridor +-0.3 m" in seen["top_view.png"]
    assert any("corridor (trajectory.corridor_m) +-0.3 m" in t for t in seen["fig6_errors.png"])


def test_a_long_flights_report_is_decimated_keeping_its_peak(tmp_path):
    # 200 s at 100 Hz: 20,000 rows, kept to at most report.MAX_POINTS per trace.
    run = fly(tmp_path, "long", "--report", "--set", "simulation.duration_s=200")
    html = (run / "report.html").read_text(encoding="utf-8")
    assert len(html.encode()) < 3_000_000, len(html.encode())
    from flatflight import report
    import numpy as np
    rng = np.random.default_rng(1)
    y = rng.normal(size=100_000)
    y[77_777] = 50.0
    keep = report.kept_samples([y])
    assert len(keep) <= report.MAX_POINTS and 77_777 in keep and np.argmin(y) in keep
    assert keep[0] == 0 and keep[-1] == len(y) - 1 and np.all(np.diff(keep) > 0)
    assert np.array_equal(report.kept_samples([y[:100]]), np.arange(100))


def test_the_summary_table_shows_a_null_statistic_as_a_dash():
    # summary.json writes a statistic that is not a number as null (a flight that diverged at
    # once): the page says "-" rather than failing to be written.
    from flatflight import report
    axes = {"north": None, "east": None, "down": None, "3d": None}
    s = {"metrics_start_s": 0.0, "metrics_end_s": None, "rms_error_m": axes,
         "max_abs_error_m": axes, "rms_heading_error_rad": None,
         "max_abs_heading_error_rad": None, "saturated_fraction": 1.0, "max_tilt_rad": None,
         "max_speed_mps": 3.0, "thrust_N": {"min": 0.0, "max": 9.5}, "flown_s": 0.01,
         "diverged": True, "message": "position error beyond 10 m", "heading": "constant"}
    rows = dict(report.summary_rows(s, {}))
    assert rows["rms error 3-D [m]"] == "- (N -, E -, D -)"
    assert rows["statistics over"] == "0 s to the end"
    assert rows["flown [s]"] == "0.01 DIVERGED: position error beyond 10 m"
    assert rows["max tilt [deg], max speed [m/s]"] == "-, 3"


def test_saturation_is_shaded_on_the_page(tmp_path):
    # A tilt limit below the 3.6 deg the paper's path needs: the tilt saturates, as the page shows.
    run = fly(tmp_path, "sat", "--report", "--set", "simulation.duration_s=12",
              "--set", "vehicle.max_tilt_deg=2", "--set", "simulation.force=true")
    s = json.loads((run / "summary.json").read_text())
    assert s["saturated_fraction"] > 0.05, s["saturated_fraction"]
    probe = load_in_browser(run / "report.html", tmp_path)
    assert probe["errors"] == [] and probe["layout"]["shaded"] > 0, probe


def frames_and_size(mp4):
    out = subprocess.run(["ffprobe", "-v", "error", "-count_frames", "-select_streams", "v:0",
                          "-show_entries", "stream=nb_read_frames,width,height,codec_name",
                          "-of", "json", str(mp4)], capture_output=True, text=True, check=True)
    s = json.loads(out.stdout)["streams"][0]
    return int(s["nb_read_frames"]), s["width"], s["height"], s["codec_name"]


def test_the_animation_is_an_mp4_with_a_frame_per_twentieth_of_a_second(tmp_path):
    ok = fly(tmp_path, "ok", "--animate", "--set", "simulation.duration_s=3")
    frames, w, h, codec = frames_and_size(ok / "flight.mp4")
    assert frames == 60 and (w, h) == (512, 432) and codec in ("h264", "mpeg4"), (frames, w, h)
    # A diverged flight is animated up to the divergence.
    bad = fly(tmp_path, "diverged", "--animate", "--set", "controller.type=small_angle", expect=3)
    summary = json.loads((bad / "summary.json").read_text())
    frames, _, _, _ = frames_and_size(bad / "flight.mp4")
    assert frames == pytest.approx(20 * summary["flown_s"], abs=2)


def test_the_error_figures_bound_is_the_configs():
    # simulation.error_bound_m first, then a planned path's corridor, then the paper's bound
    # for the heading (the paper's +-0.15 m was drawn on every user's course).
    from flatflight.plot import error_bound
    summary = {"heading": "constant"}
    assert error_bound(summary, {"simulation": {}, "trajectory": {}}) == (0.10, "paper bound")
    assert error_bound({"heading": "rotating"}, {})[0] == 0.15
    corridor = {"simulation": {}, "trajectory": {"corridor_m": 0.3}}
    assert error_bound(summary, corridor) == (0.3, "corridor (trajectory.corridor_m)")
    given = {"simulation": {"error_bound_m": 0.02}, "trajectory": {"corridor_m": 0.3}}
    assert error_bound(summary, given)[0] == 0.02
    # What a flight records: the config.yaml of a planned course with a corridor.
    import flatflight
    import yaml
    text = flatflight.config_yaml(None, ["trajectory.type=waypoints", "trajectory.corridor_m=0.2",
                                         "simulation.error_bound_m=0.05"])
    config = yaml.safe_load(text)
    assert config["trajectory"]["corridor_m"] == 0.2
    assert error_bound(summary, config)[0] == 0.05
    del config["simulation"]["error_bound_m"]
    assert error_bound(summary, config)[0] == 0.2


def test_the_animation_shows_the_ground_the_gates_and_a_vehicle_sized_to_be_seen(tmp_path):
    from flatflight import animate
    import numpy as np
    from PIL import Image
    run = fly(tmp_path, "race", "--animate", "--config", RACE_ROOM, "--set",
              "simulation.duration_s=1.5")
    frame = tmp_path / "frame.png"
    subprocess.run(["ffmpeg", "-v", "error", "-y", "-ss", "1", "-i", str(run / "flight.mp4"),
                    "-frames:v", "1", str(frame)], check=True)
    im = np.asarray(Image.open(frame).convert("RGB")).astype(int)
    # The ground plane's brown over white covers a large part of the picture.
    ground = (np.abs(im - np.array([213, 207, 198])).max(axis=2) < 10).mean()
    assert ground > 0.1, ground
    # A 5-inch quad's 0.11 m arm in a 10 m room is enlarged to 7% of the room; a big vehicle in
    # a small room is never shrunk.
    assert animate.drawn_scale(0.11, 10.0) == pytest.approx(0.7 / 0.11)
    assert animate.drawn_scale(0.5, 1.0) == 1.0
    # A gate is an upright square across the path: its top edge is horizontal and at right
    # angles to the direction of flight, its side the corridor's width.
    g = animate.gate_frame(np.array([1.0, 2.0, -1.5]), np.array([3.0, 0.0, 0.4]), 0.6)
    top = g[1] - g[0]
    assert np.allclose(g[0], g[4]) and abs(top @ [1.0, 0.0, 0.0]) < 1e-12
    assert np.linalg.norm(top) == pytest.approx(0.6) and top[2] == 0.0
    assert g[0][2] == pytest.approx(-1.8) and g[2][2] == pytest.approx(-1.2)  # up is -d
    # The airframe's rotors from the run's configuration.
    import yaml
    config = yaml.safe_load((run / "config.yaml").read_text())
    rotors = animate.rotor_positions_b(config)
    assert rotors.shape == (4, 3) and np.linalg.norm(rotors[0]) == pytest.approx(0.11)
