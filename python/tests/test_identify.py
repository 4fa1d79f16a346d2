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
