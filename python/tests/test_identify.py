"""The lag identification finds the simulated attitude loop's lag, and the lead it gives helps."""

import flatflight
import numpy as np
import pytest
from flatflight.identify import attitude_lag_from_log, attitude_lag_s


def test_a_pure_delay_is_found_to_the_grid_step():
    t = np.arange(0.0, 10.0, 0.01)
    cmd = 0.1 * np.sin(1.3 * t) + 0.05 * np.sin(3.1 * t)
    delayed = np.interp(t - 0.137, t, cmd)
    assert attitude_lag_s(t, cmd, delayed) == pytest.approx(0.137, abs=0.0015)


def test_the_euler_cascades_lag_is_identified_and_the_lead_it_gives_removes_most_error():
    # Scenario ideal through the paper's interface: the Euler cascade's low-frequency lag is
    # 1 / k_a = 0.130 s; the pure delay that best explains the figure eight's angles is shorter.
    # Measured: identified 0.106 s; with it as the lead the largest error falls from 0.0108 m
    # to 0.0027 m.
    log, summary = flatflight.fly({"scenario": "ideal"})
    lag = attitude_lag_from_log(log)
    assert lag == pytest.approx(0.106, abs=0.01)
    _, led = flatflight.fly({"scenario": "ideal"}, [f"controller.tilt_lead_s={lag}"])
    assert summary["max_abs_error_m"]["3d"] == pytest.approx(0.0108, rel=0.2)
    assert led["max_abs_error_m"]["3d"] < 1.3 * 0.0027


def test_a_log_without_attitude_motion_is_refused():
    t = np.arange(0.0, 5.0, 0.01)
    with pytest.raises(ValueError, match="barely moves"):
        attitude_lag_s(t, np.zeros_like(t), np.zeros_like(t))


# The racer in the linear drag (0.15 / 0.12 / 0.05 N/(m/s) on 0.8 kg, CdA 0.01 m^2), 10% heavier
# than believed, 20 ms motors, 30 s of a figure eight with height changes.
RACER_IN_DRAG = [
    "vehicle.preset=racer_5in", "vehicle.attitude.type=quaternion", "scenario=ideal",
    "controller.output=attitude_rates", "controller.thrust_lead_s=0.025",
    "trajectory.type=figure_eight", "trajectory.alpha_m=4", "trajectory.beta_m=4",
    "trajectory.gamma_m=1.5", "trajectory.lap_s=8", "simulation.duration_s=30",
    "environment.drag.enabled=true", "environment.drag.rotor_drag_b_Nspm=[0.15, 0.12, 0.05]",
    "environment.drag.body_cda_m2=0.01", "environment.mismatch.mass_fraction=-0.0909091"]


def test_the_aerodynamics_of_a_flown_log_are_recovered_and_bad_logs_refused():
    # The fit the CLI prints (tests/identification holds it within 3%).
    log, _ = flatflight.fly(None, RACER_IN_DRAG)
    fit = flatflight.identify.aerodynamics_from_log(log, 0.8 / 1.1)
    assert fit["rotor_drag_b_per_s"] == pytest.approx([0.15 / 0.8, 0.12 / 0.8, 0.05 / 0.8], rel=0.03)
    assert fit["thrust_scale"] == pytest.approx(1 / 1.1, rel=0.01)
    assert fit["thrust_lag_s"] == pytest.approx(0.02, abs=0.0021)
    assert "vehicle.mass_kg=0.8" in fit["keys"]
    hover, _ = flatflight.fly(None, ["trajectory.type=hover", "simulation.duration_s=5"])
    with pytest.raises(flatflight.Error, match="does not excite"):
        flatflight.identify.aerodynamics_from_log(hover, 1.5)


def write_px4_topics(log, prefix, max_thrust_N):
    """The log as ulog2csv writes a PX4 log's topics: us from boot, the attitude stamped 3 ms
    after the position, the thrust setpoint normalised (up is -z)."""
    us = np.round(log["t_s"] * 1e6).astype(np.int64) + 2_000_000

    def quat(r, p, y):
        cr, sr, cp, sp = np.cos(r / 2), np.sin(r / 2), np.cos(p / 2), np.sin(p / 2)
        cy, sy = np.cos(y / 2), np.sin(y / 2)
        return np.column_stack([cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy,
                                cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy])

    att, cmd = log["attitude_rad"], log["command"]
    tables = {
        "vehicle_local_position": ("timestamp,vx,vy,vz", np.column_stack([us, log["x"][:, 3:6]])),
        "vehicle_attitude": ("timestamp,q[0],q[1],q[2],q[3]",
                             np.column_stack([us + 3000, quat(att[:, 0], att[:, 1], att[:, 2])])),
        "vehicle_thrust_setpoint": ("timestamp,xyz[0],xyz[1],xyz[2]",
                                    np.column_stack([us, 0 * us, 0 * us, -cmd[:, 0] / max_thrust_N])),
        "vehicle_attitude_setpoint": ("timestamp,q_d[0],q_d[1],q_d[2],q_d[3]",
                                      np.column_stack([us, quat(cmd[:, 1], cmd[:, 2], att[:, 2])])),
    }
    for topic, (header, rows) in tables.items():
        np.savetxt(f"{prefix}_{topic}_0.csv", rows, delimiter=",", header=header, comments="",
                   fmt="%.10g")


def test_a_px4_logs_topics_fit_as_the_log_does(tmp_path):
    log, _ = flatflight.fly(None, RACER_IN_DRAG)
    write_px4_topics(log, str(tmp_path / "log_3"), 40.0)
    direct = flatflight.identify.aerodynamics_from_log(log, 0.8 / 1.1)
    px4 = flatflight.identify.aerodynamics_from_px4(tmp_path / "log_3", 0.8 / 1.1, 40.0)
    # Measured 2.4-3.0% apart per axis: the attitude, interpolated between samples
    # 10 ms apart onto the position's times, turns the velocity into the body a little late.
    assert px4["rotor_drag_b_per_s"] == pytest.approx(direct["rotor_drag_b_per_s"], rel=0.05)
    assert px4["thrust_scale"] == pytest.approx(direct["thrust_scale"], rel=0.005)
    assert px4["thrust_lag_s"] == pytest.approx(direct["thrust_lag_s"], abs=0.0021)
    with pytest.raises(flatflight.Error, match="nope_vehicle_local_position_0.csv"):
        flatflight.identify.aerodynamics_from_px4(tmp_path / "nope", 1.0, 40.0)
