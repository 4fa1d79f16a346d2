"""The Python module against values computed here, independently of the C++ code: analytic
cases, finite differences and the physics of signs and frames (NED, FRD, ZYX)."""

import math

import numpy as np
import pytest

import flatflight

G = 9.80665


def test_velocity_acceleration_jerk_snap_are_the_derivatives_of_position():
    # Central differences of each sampled quantity against the next derivative.
    for traj in (flatflight.FigureEight(heading="rotating"),
                 flatflight.MinSnapTrajectory([[0, 0, -1], [1, 0.5, -1.5], [2, 0, -1]],
                                              segment_s=[2.0, 2.5])):
        h = 1e-4
        for t in (0.7, 1.9, 3.1):
            lo, hi, mid = traj.sample(t - h), traj.sample(t + h), traj.sample(t)
            for q, dq in (("p_ned_m", "v_ned_mps"), ("v_ned_mps", "a_ned_mps2"),
                          ("a_ned_mps2", "j_ned_mps3"), ("j_ned_mps3", "s_ned_mps4")):
                fd = (np.asarray(hi[q]) - np.asarray(lo[q])) / (2 * h)
                np.testing.assert_allclose(fd, mid[dq], atol=2e-5 * (1 + np.abs(mid[dq]).max()))
            assert (hi["psi_rad"] - lo["psi_rad"]) / (2 * h) == pytest.approx(
                mid["psi_rate_radps"], abs=1e-7)


def test_two_waypoints_give_the_rest_to_rest_septic():
    # The one-segment minimum-snap path is p0 + (p1 - p0)(35 s^4 - 84 s^5 + 70 s^6 - 20 s^7).
    p0, p1, T = np.array([0.0, 0.0, -1.0]), np.array([2.0, -1.0, -2.0]), 4.0
    traj = flatflight.MinSnapTrajectory([p0.tolist(), p1.tolist()], segment_s=[T])
    for t in (0.3, 1.7, 2.0, 3.9):
        s = t / T
        blend = 35 * s**4 - 84 * s**5 + 70 * s**6 - 20 * s**7
        np.testing.assert_allclose(traj.sample(t)["p_ned_m"], p0 + (p1 - p0) * blend, atol=1e-12)


def test_tilting_towards_the_acceleration_in_ned_and_frd():
    m = 1.5
    # Hover: thrust m g, level.
    hover = flatflight.thrust_attitude_from_acceleration([0.0, 0.0, -G], 0.0, m)
    assert hover["thrust_N"] == pytest.approx(m * G, rel=1e-15)
    assert hover["roll_rad"] == pytest.approx(0.0, abs=1e-15)
    assert hover["pitch_rad"] == pytest.approx(0.0, abs=1e-15)
    # Accelerating north at a: nose down (negative pitch) by atan(a / g), thrust m sqrt(a^2 + g^2).
    a = 3.0
    north = flatflight.thrust_attitude_from_acceleration([a, 0.0, -G], 0.0, m)
    assert north["pitch_rad"] == pytest.approx(-math.atan2(a, G), abs=1e-14)
    assert north["roll_rad"] == pytest.approx(0.0, abs=1e-14)
    assert north["thrust_N"] == pytest.approx(m * math.hypot(a, G), rel=1e-14)
    # Accelerating east: right side down (positive roll) by atan(a / g).
    east = flatflight.thrust_attitude_from_acceleration([0.0, a, -G], 0.0, m)
    assert east["roll_rad"] == pytest.approx(math.atan2(a, G), abs=1e-14)
    # Facing east (psi = 90 deg), accelerating east is forward: nose down, no roll.
    facing_east = flatflight.thrust_attitude_from_acceleration([0.0, a, -G], math.pi / 2, m)
    assert facing_east["pitch_rad"] == pytest.approx(-math.atan2(a, G), abs=1e-14)
    assert facing_east["roll_rad"] == pytest.approx(0.0, abs=1e-14)
    # Eq. (15) the other way round: the thrust of that attitude points along the acceleration.
    u = flatflight.thrust_acceleration(facing_east["thrust_N"], facing_east["roll_rad"],
                                       facing_east["pitch_rad"], math.pi / 2, m)
    np.testing.assert_allclose(u, [0.0, a, -G], atol=1e-13)


def test_lqr_of_the_double_integrator_is_the_closed_form():
    # x'' = u, cost q1 x^2 + q2 x'^2 + r u^2: K = (sqrt(q1/r), sqrt(q2/r + 2 sqrt(q1/r))).
    q1, q2, r = 4.0, 3.0, 0.5
    res = flatflight.lqr(np.array([[0.0, 1.0], [0.0, 0.0]]), np.array([[0.0], [1.0]]),
                         np.diag([q1, q2]), np.array([[r]]))
    k1 = math.sqrt(q1 / r)
    np.testing.assert_allclose(np.asarray(res["K"]).ravel(),
                               [k1, math.sqrt(q2 / r + 2 * k1)], rtol=1e-12)


def test_a_heavier_vehicle_sags_and_the_integrator_removes_it():
    # Hover in scenario ideal, the vehicle 5% heavier than the controller believes.
    base = {"scenario": "ideal", "trajectory": {"type": "hover", "position_ned_m": [0, 0, -1]},
            "simulation": {"duration_s": 20, "metrics_start_s": 15},
            "environment": {"mismatch": {"mass_fraction": -0.05}}}
    with_integrator, _ = flatflight.fly(base)
    no_integrator, _ = flatflight.fly(
        {**base, "controller": {"integrator_limit_position": [0, 0, 0]}})
    k_down = np.asarray(flatflight.design_gains()["K"])[2, 2]
    expected = G * (1 / 0.95 - 1) / k_down  # m_t g = m_b (g + k e): below the reference
    sag = no_integrator["error"][-1, 2]
    assert sag == pytest.approx(expected, rel=0.02) and sag > 0.05
    assert abs(with_integrator["error"][-1, 2]) < 1e-3


def test_bad_python_values_are_config_errors():
    with pytest.raises(flatflight.ConfigError, match="vehicle.mass_kg = 'null'"):
        flatflight.fly({"vehicle": {"mass_kg": None}})
    with pytest.raises(flatflight.ConfigError, match="values must be numbers"):
        flatflight.fly({"vehicle": {"mass_kg": float("nan")}})
    with pytest.raises(flatflight.ConfigError, match="values must be numbers"):
        flatflight.fly({"vehicle": {"mass_kg": object()}})
    with pytest.raises(flatflight.ConfigError, match="keys must be plain words"):
        flatflight.config_yaml(None, ["vehicle={[a]: 1}"])
    with pytest.raises(flatflight.ConfigError, match="list of 'section.key=value'"):
        flatflight.fly(None, "vehicle.mass_kg=2")


def test_waypoint_constraints_from_python():
    # A stop rests at the waypoint; a hold waits there; a given velocity is met.
    pts = [[0, 0, -1], [1, 0, -1], [1, 1, -1], [0, 1, -1]]
    traj = flatflight.MinSnapTrajectory(
        pts, segment_s=[2.0, 2.0, 2.0],
        constraints=[None, {"stop": True, "hold_s": 1.0}, {"velocity_ned_mps": [-0.3, 0.2, 0]}, None])
    assert traj.period_s() == pytest.approx(7.0)
    for t in (2.0, 2.5, 3.0):
        y = traj.sample(t)
        np.testing.assert_allclose(y["p_ned_m"], pts[1], atol=1e-9)
        np.testing.assert_allclose(y["v_ned_mps"], 0.0, atol=1e-9)
    np.testing.assert_allclose(traj.sample(5.0)["v_ned_mps"], [-0.3, 0.2, 0.0], atol=1e-9)
    with pytest.raises(flatflight.ConfigError, match="unknown key 'halt'"):
        flatflight.MinSnapTrajectory(pts, segment_s=[2.0] * 3, constraints=[None, {"halt": 1}, None, None])
