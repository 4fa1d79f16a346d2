"""The Python module against the C++ library: same numbers, same messages, and figures."""

import json
import math
import os
import subprocess
import sys

import numpy as np
import pytest
import yaml

import flatflight

BIN = os.environ.get("FLATFLIGHT_BIN", "build/flatflight")
SOURCE = os.environ.get("FLATFLIGHT_SOURCE", ".")
SAME = 1e-12  # "the same numbers": identical up to printing round-off


def run_cli(*args, check=True):
    return subprocess.run([BIN, *args], capture_output=True, text=True, check=check)


def test_trajectory_scalar_and_array_sampling_agree():
    f = flatflight.FigureEight(heading="rotating")
    t = np.linspace(0.0, 15.0, 301)
    many = f.sample(t)
    assert many["p_ned_m"].shape == (301, 3) and many["psi_rad"].shape == (301,)
    for i in (0, 17, 300):
        one = f.sample(float(t[i]))
        for key in ("p_ned_m", "v_ned_mps", "a_ned_mps2", "j_ned_mps3", "s_ned_mps4"):
            np.testing.assert_allclose(many[key][i], one[key], rtol=0, atol=0)
        assert many["psi_rad"][i] == one["psi_rad"]
    assert f.omega_radps() == pytest.approx(4 * math.pi / 15, abs=1e-15)


def test_min_snap_waypoints_match_the_cli_reference():
    pts = [[0.0, 0.0, -1.0], [1.0, 0.0, -1.5], [1.0, 1.0, -1.0]]
    traj = flatflight.MinSnapTrajectory(pts, segment_s=[2.0, 3.0])
    assert traj.knot_times_s() == [0.0, 2.0, 5.0]
    np.testing.assert_allclose(traj.sample(2.0)["p_ned_m"], pts[1], atol=1e-9)
    np.testing.assert_allclose(traj.sample(5.0)["v_ned_mps"], np.zeros(3), atol=1e-9)
    out = run_cli("reference", "--set", "trajectory.type=waypoints",
                  "--set", "trajectory.waypoints_ned_m=[[0,0,-1],[1,0,-1.5],[1,1,-1]]",
                  "--set", "trajectory.segment_s=[2,3]").stdout.strip().splitlines()
    row = [float(v) for v in out[1 + 137].split(",")]
    y = traj.sample(row[0])
    assert max(abs(row[1 + k] - y["p_ned_m"][k]) for k in range(3)) <= SAME
    with pytest.raises(flatflight.ConfigError, match="one per segment"):
        flatflight.MinSnapTrajectory(pts, segment_s=[1.0])
    # Waypoints far beyond a course are refused, not asserted (this killed the interpreter).
    with pytest.raises(flatflight.ConfigError, match=r"within \+-1e5 m"):
        flatflight.MinSnapTrajectory([[0, 0, -1], [1e300, 0, -1], [-1e300, 0, -1]])


def test_eq29_matches_the_formula():
    f = flatflight.FigureEight()
    w, t = 4 * math.pi / 15, 2.7
    p = f.sample(t)["p_ned_m"]
    assert abs(p[0] - math.cos(w * t / 2)) < SAME
    assert abs(p[1] - 0.75 * math.sin(w * t)) < SAME
    assert abs(p[2] + 0.5 * math.sin(w * t) + 1.0) < SAME


def test_reference_profile_equals_the_cli_csv():
    out = run_cli("reference").stdout.strip().splitlines()
    header = out[0].split(",")
    rows = np.array([[float(v) for v in line.split(",")] for line in out[1:]])
    f = flatflight.FigureEight()
    # The vehicle as the controller believes it: scenario paper's plant is 5% heavier.
    believed_mass_kg = 1.5 * (1.0 - 0.05 / 1.05)
    for i in (0, 123, 777, 1500):
        y = f.sample(float(rows[i, 0]))
        ff = flatflight.feed_forward(y, believed_mass_kg)
        got = dict(zip(header, rows[i]))
        # The CSV prints 17 significant digits: the same doubles.
        for key in ("thrust_N", "roll_rad", "pitch_rad", "yaw_rate_radps"):
            assert abs(got[key] - ff[key]) <= SAME * max(1.0, abs(ff[key])), key
        for k, key in enumerate(("pn_m", "pe_m", "pd_m")):
            assert abs(got[key] - y["p_ned_m"][k]) <= SAME


def test_inverse_map_round_trip_and_the_singularity():
    rng = np.random.default_rng(3)
    for _ in range(500):
        psi, phi, theta = rng.uniform(-3.1, 3.1), rng.uniform(-1.2, 1.2), rng.uniform(-0.3, 0.3)
        u = flatflight.thrust_acceleration(20.0, phi, theta, psi, 1.5)
        back = flatflight.thrust_attitude_from_acceleration(u, psi, 1.5)
        assert back["status"] == "ok"
        assert abs(back["roll_rad"] - phi) < 1e-9 and abs(back["pitch_rad"] - theta) < 1e-9
        assert abs(back["thrust_N"] - 20.0) < 1e-9
    ff = flatflight.thrust_attitude_from_acceleration(np.zeros(3), 0.0, 1.5)
    assert "free fall" in ff["status"]
    assert not any(math.isnan(ff[k]) for k in ("roll_rad", "pitch_rad", "thrust_N"))


def test_lqr_double_integrator_and_errors():
    A = np.array([[0.0, 1.0], [0.0, 0.0]])
    B = np.array([[0.0], [1.0]])
    r = flatflight.lqr(A, B, np.eye(2), np.eye(1))
    assert r["K"][0, 0] == pytest.approx(1.0, abs=1e-12)
    assert r["K"][0, 1] == pytest.approx(math.sqrt(3.0), abs=1e-12)
    with pytest.raises(flatflight.LqrError, match="positive semidefinite"):
        flatflight.lqr(A, B, -np.eye(2), np.eye(1))
    with pytest.raises(flatflight.LqrError, match="not stabilizable"):
        flatflight.lqr(np.eye(2), np.array([[1.0], [0.0]]), np.eye(2), np.eye(1))


def test_design_gains_equals_the_cli():
    g = flatflight.design_gains()
    assert g["K"].shape == (4, 11)
    assert max(g["closed_loop_eigenvalues"].real) < 0
    cli = json.loads(run_cli("gains", "--json").stdout)
    np.testing.assert_allclose(np.array(cli["K"]), g["K"], rtol=0, atol=SAME)
    np.testing.assert_allclose(np.array(cli["S"]), g["S"], rtol=0, atol=SAME)
    eig = np.array(cli["closed_loop_eigenvalues"])
    np.testing.assert_allclose(np.sort_complex(eig[:, 0] + 1j * eig[:, 1]),
                               np.sort_complex(g["closed_loop_eigenvalues"]), atol=SAME)


def test_controller_step_is_the_feed_forward_on_the_reference():
    # No latency to predict over: the measured state is taken as it is.
    c = flatflight.TrackingController(overrides=["controller.latency_compensation_s=0",
                                                 "environment.mismatch.mass_fraction=0"])
    f = flatflight.FigureEight(heading="rotating")
    for t in (0.0, 4.0, 9.5):
        y = f.sample(t)
        out = c.step(t, flatflight.reference_state(y))
        ff = flatflight.feed_forward(y, 1.5)
        for key in ("thrust_N", "roll_rad", "pitch_rad", "yaw_rate_radps"):
            assert abs(out[key] - ff[key]) < 1e-9, key
        assert np.max(np.abs(out["error"])) < SAME


def test_fly_matches_the_cli_to_round_off(tmp_path):
    log, summary = flatflight.fly(None, ["simulation.duration_s=8", "simulation.metrics_start_s=2"])
    run_cli("fly", "--set", "simulation.duration_s=8", "--set", "simulation.metrics_start_s=2",
            "--out", str(tmp_path))
    with open(tmp_path / "summary.json", encoding="utf-8") as f:
        cli = json.load(f)
    for axis in ("north", "east", "down", "3d"):
        assert summary["rms_error_m"][axis] == pytest.approx(cli["rms_error_m"][axis], abs=SAME)
        assert summary["max_abs_error_m"][axis] == pytest.approx(cli["max_abs_error_m"][axis], abs=SAME)
    csv = np.genfromtxt(tmp_path / "log.csv", delimiter=",", names=True)
    np.testing.assert_allclose(csv["pn_m"], log["x"][:, 0], rtol=1e-8, atol=1e-12)
    np.testing.assert_allclose(csv["err_e_m"], log["error"][:, 1], rtol=1e-8, atol=1e-12)
    assert log["rotor_speed_radps"].shape == (len(log["t_s"]), 6)
    assert summary["scenario"] == "paper" and summary["controller"] == "flatness"


def test_fly_from_a_dict_and_from_a_yaml_file(tmp_path):
    cfg = {"scenario": "ideal", "simulation": {"duration_s": 6}}
    _, a = flatflight.fly(cfg)
    path = tmp_path / "c.yaml"
    path.write_text("scenario: ideal\nsimulation:\n  duration_s: 6\n")
    _, b = flatflight.fly(str(path))
    assert a["rms_error_m"] == b["rms_error_m"]
    # The paper's method in scenario ideal keeps the attitude loop's lag: 0.0099 m measured.
    assert a["max_abs_error_m"]["3d"] < 1.3 * 0.0099


@pytest.mark.parametrize("overrides, message", [
    (["vehicle.mass_kg=0"], "vehicle.mass_kg = 0 is not allowed: must be > 0"),
    (["trajectory.lap_s=abc"], "trajectory.lap_s = 'abc' is not allowed: must be a finite number"),
    (["trajectory.spin=1"], "unknown key 'trajectory.spin'"),
])
def test_config_errors_carry_the_cpp_message(overrides, message):
    with pytest.raises(flatflight.ConfigError) as err:
        flatflight.fly(None, overrides)
    assert message in str(err.value)
    cli = run_cli("fly", *[a for o in overrides for a in ("--set", o)], "--out", "/tmp/ff_unused",
                  check=False)
    assert cli.returncode == 1 and message in cli.stderr


def test_infeasible_trajectory_raises_with_the_cpp_message():
    with pytest.raises(flatflight.InfeasibleTrajectoryError,
                       match=r"beyond 35 deg \(vehicle.max_tilt_deg\).*trajectory.lap_s=5.1,") as err:
        flatflight.fly(None, ["trajectory.lap_s=4"])
    cli = run_cli("fly", "--set", "trajectory.lap_s=4", "--out", "/tmp/ff_unused", check=False)
    assert str(err.value) in cli.stderr
    with pytest.raises(flatflight.ConfigError, match="heading"):
        flatflight.FigureEight(heading="sideways")
    with pytest.raises(flatflight.Error):  # the common base
        flatflight.FigureEight(lap_s=-1)


def test_fly_plot_writes_every_figure_for_a_normal_and_a_diverged_flight(tmp_path):
    from flatflight.plot import FIGURES
    assert "top_view.png" in FIGURES and "attitude.png" in FIGURES
    res = run_cli("fly", "--plot", "--out", str(tmp_path / "ok"))
    assert "wrote" in res.stdout
    # small_angle diverges once the heading turns (exit 3): its figures are written all the same.
    bad = run_cli("fly", "--plot", "--set", "controller.type=small_angle", "--out",
                  str(tmp_path / "diverged"), check=False)
    assert bad.returncode == 3
    for run in ("ok", "diverged"):
        for name in FIGURES:
            p = tmp_path / run / name
            assert p.exists() and p.stat().st_size > 10_000, (run, name)
            assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_compare_plot_writes_the_overlay(tmp_path):
    run_cli("compare", "--plot", "--out", str(tmp_path))
    p = tmp_path / "compare_errors.png"
    assert p.exists() and p.stat().st_size > 10_000


def test_the_example_runs(tmp_path):
    script = os.path.join(SOURCE, "examples", "design_and_fly.py")
    res = subprocess.run([sys.executable, script, str(tmp_path)], capture_output=True, text=True,
                         check=True)
    assert "ideal" in res.stdout and "paper" in res.stdout
    assert (tmp_path / "example_errors.png").stat().st_size > 10_000


def test_importing_the_figures_leaves_the_backend_alone():
    # A notebook's inline backend must survive `import flatflight.plot` (it used to force Agg).
    code = ("import matplotlib; matplotlib.use('svg'); import flatflight.plot; "
            "assert matplotlib.get_backend() == 'svg', matplotlib.get_backend()")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                       env=dict(os.environ))
    assert r.returncode == 0, r.stderr


def test_the_attitude_modes_give_the_full_feed_forward_and_the_rates_mode_closes_the_attitude():
    over = ["controller.latency_compensation_s=0", "environment.mismatch.mass_fraction=0",
            "vehicle.attitude.type=quaternion"]
    f = flatflight.FigureEight(heading="rotating")
    y = f.sample(3.0)
    full = flatflight.TrackingController(overrides=over + ["controller.output=attitude_rates"])
    out = full.step(3.0, flatflight.reference_state(y))
    assert out["mode"] == "attitude_rates"
    assert abs(np.linalg.norm(out["q_ib"]) - 1.0) < 1e-12
    assert np.linalg.norm(out["torque_b_Nm"]) > 0.0
    rates = flatflight.TrackingController(overrides=over + ["controller.output=rates"])
    # Measured rolled right of the reference: the rate command rolls left.
    r = rates.step_with_attitude(3.0, flatflight.reference_state(y),
                                 [out["roll_rad"] + 0.1, out["pitch_rad"], y["psi_rad"]])
    assert r["mode"] == "rates"
    assert r["omega_b_radps"][0] < out["omega_b_radps"][0] - 0.5
    assert np.all(r["torque_b_Nm"] == 0.0)


def test_the_maps_take_the_arrays_a_trajectory_samples():
    f = flatflight.FigureEight(heading="rotating")
    t = np.linspace(0.0, 15.0, 31)
    many = f.sample(t)
    ff = flatflight.feed_forward(many, 1.5)
    xr = flatflight.reference_state(many)
    assert ff["thrust_N"].shape == (31,) and ff["omega_b_radps"].shape == (31, 3)
    assert xr.shape == (31, 7)
    # The arrays are computed in C++ in one call: every key of every row is the one-sample map's.
    ur = flatflight.reference_input(many)
    for i in range(31):
        y = f.sample(float(t[i]))
        one = flatflight.feed_forward(y, 1.5)
        assert sorted(one) == sorted(ff)
        for k, v in one.items():
            assert np.array_equal(np.asarray(ff[k][i]), np.asarray(v)), (k, i)
        assert np.array_equal(xr[i], flatflight.reference_state(y))
        assert np.array_equal(ur[i], flatflight.reference_input(y))
    u = flatflight.reference_input(many)[:, :3]
    ta = flatflight.thrust_attitude_from_acceleration(u, many["psi_rad"], 1.5)
    np.testing.assert_allclose(ta["roll_rad"], ff["roll_rad"], atol=1e-12)
    assert list(ta["status"]) == ["ok"] * 31
    bad = dict(many)
    bad["psi_rad"] = many["psi_rad"][:5]
    with pytest.raises(flatflight.ConfigError, match="psi_rad: 5 samples"):
        flatflight.feed_forward(bad, 1.5)


def test_the_version_is_the_projects_one():
    with open(os.path.join(SOURCE, "VERSION")) as f:
        assert flatflight.__version__ == f.read().strip()


def test_config_keys_are_the_field_lists_and_each_sets_its_value():
    keys = flatflight.config_keys()
    paths = [k["path"] for k in keys]
    assert len(paths) == len(set(paths)) > 100
    reference = subprocess.run([BIN, "config", "--reference"], capture_output=True, text=True,
                               check=True).stdout
    for k in keys:
        assert f"| `{k['path']}` | {k['kind']} |" in reference
    # Every number key with a default: setting another value reaches the configuration.
    for k in keys:
        if k["kind"] != "number" or k["default"] in ("", "none") or not k["path"].startswith(
                ("controller.q_", "environment.wind.", "simulation.divergence")):
            continue
        value = float(k["default"]) * 1.5 + 0.25
        node = yaml.safe_load(flatflight.config_yaml(None, [f"{k['path']}={value}"]))
        for part in k["path"].split("."):
            node = node[part]
        assert node == value, k["path"]


def test_arguments_of_the_wrong_type_are_flatflight_errors_naming_the_call():
    # pybind11's raw TypeError / RuntimeError were what a wrong type gave (#25).
    cases = [
        (lambda: flatflight.plan_waypoints("abc"), "plan_waypoints: arguments of the wrong type"),
        (lambda: flatflight.plan_waypoints([[0, 0, -1], [1, 0]]), "plan_waypoints: arguments"),
        (lambda: flatflight.plan_waypoints([[0, 0, -1], [1, 0, -1]], segment_s="x"),
         "segment_s: List\\[float\\]"),
        (lambda: flatflight.MinSnapTrajectory([[0, 0, -1], [1, 0]]), "MinSnapTrajectory: arguments"),
        (lambda: flatflight.thrust_acceleration("a", 0, 0, 0, 1.5), "thrust_acceleration: "),
        (lambda: flatflight.check("abc"), "check: arguments of the wrong type"),
        (lambda: flatflight.feed_forward(None, 1.5), "feed_forward: y must be a dict"),
        (lambda: flatflight.TrackingController().step(0.0, None), "TrackingController.step: "),
        (lambda: flatflight.TrackingController().step("noon", [0] * 7), "t_s must be a number"),
    ]
    for call, message in cases:
        with pytest.raises(flatflight.ConfigError, match=message):
            call()
    sim = flatflight.Simulator({"scenario": "ideal"})
    sim.reset()
    with pytest.raises(flatflight.ConfigError, match="the command must be a dict .* not NoneType"):
        sim.step(None)
    # (pybind11 names the types only in a debug build: the Release message stops at "type")
    with pytest.raises(flatflight.ConfigError, match="Simulator.step: Unable to cast Python inst"):
        sim.step({"thrust_N": "a", "roll_rad": 0, "pitch_rad": 0, "yaw_rate_radps": 0})
    # A planned path's trajectory, made in C++, is still the class users check for.
    plan = flatflight.plan_waypoints([[0, 0, -1], [1, 0, -1]])
    assert isinstance(plan["trajectory"], flatflight.MinSnapTrajectory)


def test_a_partial_flat_output_is_zero_elsewhere_and_a_deep_dict_is_refused():
    # The vectorising wrapper read p_ned_m first: a dict without it raised KeyError.
    ff = flatflight.feed_forward({"a_ned_mps2": [0.0, 0.0, 0.0]}, 1.5)
    assert ff["thrust_N"] == pytest.approx(1.5 * 9.80665)
    many = flatflight.feed_forward({"a_ned_mps2": np.zeros((4, 3)), "psi_rad": np.zeros(4)}, 1.5)
    assert many["thrust_N"].shape == (4,)
    deep = cur = {}
    for _ in range(3000):
        cur["a"] = {}
        cur = cur["a"]
    with pytest.raises(flatflight.ConfigError, match="nested too deep"):
        flatflight.fly(deep)


def test_a_list_of_config_files_merges_as_repeated_config_does(tmp_path):
    a = tmp_path / "a.yaml"
    b = tmp_path / "b.yaml"
    a.write_text("scenario: ideal\ntrajectory:\n  lap_s: 12\n  alpha_m: 1\n")
    b.write_text("trajectory:\n  lap_s: 14\nsimulation:\n  duration_s: 4\n")
    log, summary = flatflight.fly([a, str(b)])
    out = tmp_path / "cli"
    run_cli("fly", "--config", str(a), "--config", str(b), "--out", str(out))
    cli = json.load(open(out / "summary.json"))
    assert summary["rms_error_m"] == cli["rms_error_m"]
    assert len(log["t_s"]) == 401  # b's 4 s at 100 Hz
    c = yaml.safe_load(flatflight.config_yaml([a, b]))
    assert (c["trajectory"]["lap_s"], c["trajectory"]["alpha_m"]) == (14, 1)
    sim = flatflight.Simulator([a, b])
    assert sim.reset()["t_s"] == 0.0
    assert flatflight.TrackingController([a, b]).step(0.0, [0] * 7)["thrust_N"] > 0
    with pytest.raises(flatflight.ConfigError, match="list must hold YAML file paths"):
        flatflight.fly([a, 3])
    # A FIFO is refused by its type, not read (Python's open() blocked on it forever).
    fifo = tmp_path / "c.fifo"
    os.mkfifo(fifo)
    with pytest.raises(flatflight.ConfigError, match="is a FIFO, not a regular file"):
        flatflight.fly(fifo)
