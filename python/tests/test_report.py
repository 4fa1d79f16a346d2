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
window.addEventListener('load', () => setTimeout(() => {
  const p = document.createElement('pre');
  p.id = 'probe';
  p.textContent = JSON.stringify({errors: window.__errors,
    svgs: document.querySelectorAll('svg.main-svg').length,
    gl: document.querySelectorAll('canvas').length});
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
    return json.loads(m.group(1).replace("&quot;", '"'))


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
