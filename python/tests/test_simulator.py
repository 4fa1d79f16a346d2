"""The stepping API: a loop of one's own around flatflight.Simulator."""

import flatflight
import numpy as np
import pytest


@pytest.mark.parametrize("overrides", [
    [],  # the paper's experiment (noise, latency, the latency prediction)
    ["scenario=ideal", "vehicle.attitude.type=quaternion", "controller.output=rates"],
])
def test_stepping_with_the_configured_controller_reproduces_fly_exactly(overrides):
    over = ["simulation.duration_s=6", "simulation.metrics_start_s=1"] + overrides
    ref_log, ref_summary = flatflight.fly(None, over)
    sim = flatflight.Simulator(None, over)
    ctrl = flatflight.TrackingController(None, over)
    m = sim.reset()
    steps = 0
    while not m["done"]:
        m = sim.step(ctrl.step_with_attitude(m["t_s"], m["x"], m["attitude_rad"]))
        steps += 1
    log, summary = sim.result()
    assert steps == len(ref_log["t_s"])
    for key in ("x", "command", "error", "rotor_speed_radps", "flags"):
        np.testing.assert_array_equal(log[key], ref_log[key])
    assert summary["rms_error_m"] == ref_summary["rms_error_m"]


def test_a_hand_written_command_flies_and_bad_commands_are_refused():
    # Hover at the start of the figure eight: level, thrust = weight; the vehicle holds
    # roughly still for a second.
    sim = flatflight.Simulator(None, ["scenario=ideal", "trajectory.type=hover",
                                      "simulation.duration_s=1"])
    m = sim.reset()
    x0 = np.array(m["x"])
    while not m["done"]:
        m = sim.step({"thrust_N": 1.5 * 9.80665, "roll_rad": 0.0, "pitch_rad": 0.0,
                      "yaw_rate_radps": 0.0})
    assert np.linalg.norm(np.array(m["x"])[:3] - x0[:3]) < 1e-3
    with pytest.raises(flatflight.ConfigError, match="flight is over"):
        sim.step({"thrust_N": 1.0})
    sim.reset()
    with pytest.raises(flatflight.ConfigError, match="NaN"):
        sim.step({"thrust_N": float("nan")})
    with pytest.raises(flatflight.ConfigError, match="needs thrust_N"):
        sim.step({"roll_rad": 0.1})
    with pytest.raises(flatflight.ConfigError, match="mode = 'torque'"):
        sim.step({"thrust_N": 14.7, "mode": "torque"})


def test_a_python_controller_flies_as_the_cpp_one_it_wraps_and_a_pd_hover_holds():
    over = ["simulation.duration_s=5", "simulation.metrics_start_s=1"]
    cpp_log, cpp_summary = flatflight.fly(None, over)
    c = flatflight.TrackingController(None, over)
    log, summary = flatflight.fly(None, over, controller=lambda t, x, a: c.step_with_attitude(t, x, a))
    np.testing.assert_allclose(log["x"], cpp_log["x"], rtol=0, atol=1e-12)
    assert summary["rms_error_m"]["3d"] == pytest.approx(cpp_summary["rms_error_m"]["3d"], abs=1e-12)

    # A PD position controller written here: hover at 1 m, small-angle map at zero heading.
    m, g = 1.5, 9.80665

    def pd(t, x, att):
        e = np.array(x[:3]) - np.array([0.0, 0.0, -1.0])
        a = -4.0 * e - 3.0 * np.array(x[3:6])  # desired acceleration, NED
        return {"thrust_N": m * (g - a[2]), "roll_rad": a[1] / g, "pitch_rad": -a[0] / g,
                "yaw_rate_radps": -x[6]}
    log, summary = flatflight.fly(None, ["scenario=ideal", "trajectory.type=hover",
                                         "trajectory.position_ned_m=[0.3, -0.2, -1]",
                                         "simulation.duration_s=8"], controller=pd)
    # Started at (0.3, -0.2), it settles at the origin (its own set point, not the reference).
    assert np.linalg.norm(log["x"][-1, :3] - np.array([0.0, 0.0, -1.0])) < 0.01
    with pytest.raises(flatflight.ConfigError, match="must return a dict"):
        flatflight.fly(None, ["simulation.duration_s=1"], controller=lambda t, x, a: 3.0)
