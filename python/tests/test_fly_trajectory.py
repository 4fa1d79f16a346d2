"""Flying trajectories given from Python: planned ones and a user's own object."""

import math

import numpy as np
import pytest

import flatflight


class NorthAndBack:
    """p_n = A (1 - cos(w t)) at 1.5 m altitude: its derivatives written out here."""

    def __init__(self, amplitude_m=1.0, w_radps=0.8):
        self.A, self.w = amplitude_m, w_radps
        self.period_s = 2 * math.pi / w_radps

    def sample(self, t_s):
        A, w = self.A, self.w
        c, s = math.cos(w * t_s), math.sin(w * t_s)
        return {
            "p_ned_m": [A * (1 - c), 0.0, -1.5],
            "v_ned_mps": [A * w * s, 0.0, 0.0],
            "a_ned_mps2": [A * w * w * c, 0.0, 0.0],
            "j_ned_mps3": [-A * w**3 * s, 0.0, 0.0],
            "s_ned_mps4": [-A * w**4 * c, 0.0, 0.0],
            "psi_rad": 0.0,
        }


def test_a_python_trajectory_is_flown_and_logged_as_given():
    traj = NorthAndBack()
    log, summary = flatflight.fly({"scenario": "ideal"}, trajectory=traj)
    t = log["t_s"]
    assert t[-1] == pytest.approx(2 * traj.period_s, abs=0.02)  # two periods by default
    ref_n = np.array([traj.sample(float(ti))["p_ned_m"][0] for ti in t])
    assert np.abs(log["x_ref"][:, 0] - ref_n).max() < 1e-12
    assert np.abs(log["x_ref"][:, 2] + 1.5).max() < 1e-12
    assert summary["max_abs_error_m"]["3d"] < 1.3 * 0.0123  # measured, the paper's method
    assert not summary["diverged"]


def test_a_planned_trajectory_flies_as_planned():
    rect = np.array([[0, 0, -1.5], [2, 0, -1.5], [2, 1, -1.5], [0, 1, -1.5], [0, 0, -1.5]], float)
    plan = flatflight.plan_waypoints(rect, constraints=[{"stop": True}] * 5,
                                     time_allocation="fastest", max_speed_mps=1.0,
                                     max_accel_mps2=1.5)
    log, summary = flatflight.fly(None, trajectory=plan["trajectory"])
    assert log["t_s"][-1] == pytest.approx(plan["duration_s"] + 5.0, abs=0.02)
    # Counted whole, as a configured path is: 0.107 m measured in scenario paper, nearly all of
    # it the start's sag while the integrator learns the 5% heavier plant; the hover after the
    # path apart.
    assert summary["metrics_start_s"] == 0.0
    assert summary["metrics_end_s"] == pytest.approx(plan["duration_s"])
    assert summary["max_abs_error_m"]["3d"] < 0.12
    assert summary["after_metrics_end"]["samples"] == 500
    assert summary["after_metrics_end"]["max_abs_error_m"]["3d"] < 0.02
    # The same path through the configuration gives the same flight.
    log2, summary2 = flatflight.fly(None, [
        "trajectory.type=waypoints",
        "trajectory.waypoints_ned_m=[" + ", ".join(
            "{position_ned_m: [%g, %g, %g], stop: true}" % tuple(p) for p in rect) + "]",
        "trajectory.time_allocation=fastest", "trajectory.max_speed_mps=1.0",
        "trajectory.max_accel_mps2=1.5"])
    assert np.array_equal(log["x"], log2["x"])
    assert summary2["rms_error_m"] == summary["rms_error_m"]


def test_a_bad_trajectory_object_is_refused_clearly():
    with pytest.raises(flatflight.ConfigError, match="object with sample"):
        flatflight.fly(None, trajectory=42)

    class Broken:
        def sample(self, t_s):
            return [0, 0, 0]

    with pytest.raises(flatflight.ConfigError, match="must return a dict"):
        flatflight.fly(None, trajectory=Broken(), duration_s=1.0)
    with pytest.raises(flatflight.ConfigError, match="duration_s is for a given trajectory"):
        flatflight.fly(None, duration_s=3.0)


class PaperEight:
    """The paper's figure eight, eq. (29), written out here with its derivatives: pn = a cos(w t
    / 2), pe = b sin(w t), pd = -c sin(w t) - eta, psi = (w / 2) t (the rotating heading); one
    lap is one period of pn, 4 pi / w."""

    def __init__(self, lap_s=15.0, a=1.0, b=0.75, c=0.5, eta=1.0):
        self.w, self.a, self.b, self.c, self.eta = 4 * math.pi / lap_s, a, b, c, eta
        self.period_s = lap_s

    def sample(self, t):
        w, h = self.w, self.w / 2
        ch, sh, cw, sw = math.cos(h * t), math.sin(h * t), math.cos(w * t), math.sin(w * t)
        a, b, c = self.a, self.b, self.c
        # d^k/dt^k of cos(h t) and sin(w t), k = 0..4.
        cos_d = [ch, -h * sh, -h**2 * ch, h**3 * sh, h**4 * ch]
        sin_d = [sw, w * cw, -w**2 * sw, -w**3 * cw, w**4 * sw]
        p = [[a * cos_d[k], b * sin_d[k], -c * sin_d[k]] for k in range(5)]
        p[0][2] -= self.eta
        return {"p_ned_m": p[0], "v_ned_mps": p[1], "a_ned_mps2": p[2], "j_ned_mps3": p[3],
                "s_ned_mps4": p[4], "psi_rad": h * t, "psi_rate_radps": h}


def test_a_python_trajectory_with_a_python_controller_flies_as_the_cpp_ones():
    # The paper's flight in C++ (configured figure eight, rotating heading, configured
    # controller) against the same definitions from Python: the trajectory sampled in Python,
    # the controller stepped from a Python callable (tracking that Python trajectory).
    over = ["simulation.duration_s=8", "simulation.metrics_start_s=2"]
    cpp_log, cpp_summary = flatflight.fly(None, over)
    eight = PaperEight()
    c = flatflight.TrackingController(None, over, trajectory=eight)
    log, summary = flatflight.fly(None, over, trajectory=eight, duration_s=8.0,
                                  controller=lambda t, x, att: c.step_with_attitude(t, x, att))
    assert log["t_s"].shape == cpp_log["t_s"].shape
    for key in ("x", "x_ref", "command", "error"):
        np.testing.assert_allclose(log[key], cpp_log[key], rtol=0, atol=1e-12, err_msg=key)
    assert summary["rms_error_m"]["3d"] == pytest.approx(cpp_summary["rms_error_m"]["3d"],
                                                         abs=1e-12)
    # And it is a real flight: measured 0.0491 m largest error from 2 s on (the start transient
    # of this short flight included).
    assert summary["max_abs_error_m"]["3d"] < 1.3 * 0.0491
