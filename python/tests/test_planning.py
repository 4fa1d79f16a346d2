"""Planning from Python: numpy in and out, checked against geometry and closed forms written
here, not against the C++ code's own numbers."""

import math

import numpy as np
import pytest

import flatflight

RECTANGLE = np.array([[0, 0, -1.5], [2, 0, -1.5], [2, 1, -1.5], [0, 1, -1.5], [0, 0, -1.5]], float)


def distance_to_polygon(p, corners):
    """Distance of each row of p to the closed polyline through corners."""
    best = np.full(len(p), np.inf)
    for a, b in zip(corners[:-1], corners[1:]):
        ab = b - a
        s = np.clip(((p - a) @ ab) / (ab @ ab), 0.0, 1.0)
        best = np.minimum(best, np.linalg.norm(p - (a + s[:, None] * ab), axis=1))
    return best


def test_the_rectangle_with_stops_stays_on_its_edges():
    stops = [{"stop": True}] * len(RECTANGLE)
    traj = flatflight.MinSnapTrajectory(RECTANGLE, speed_mps=0.5, constraints=stops)
    t = np.linspace(0.0, traj.period_s(), 4001)
    p = traj.sample(t)["p_ned_m"]
    assert distance_to_polygon(p, RECTANGLE).max() < 1e-9
    # Without stops the corners are passed at speed and the path bows out of the box.
    free = flatflight.MinSnapTrajectory(RECTANGLE, speed_mps=0.5)
    q = free.sample(np.linspace(0.0, free.period_s(), 4001))["p_ned_m"]
    assert distance_to_polygon(q, RECTANGLE).max() > 0.1


def test_fastest_allocation_reaches_the_speed_limit_and_no_further():
    plan = flatflight.plan_waypoints(RECTANGLE, time_allocation="fastest", max_speed_mps=1.0)
    traj = plan["trajectory"]
    v = np.linalg.norm(traj.sample(np.linspace(0.0, traj.period_s(), 20001))["v_ned_mps"], axis=1)
    assert 0.995 < v.max() <= 1.0
    assert plan["report"]["feasible"]
    assert plan["segment_s"].shape == (4,) and plan["waypoints_ned_m"].shape == (5, 3)


def test_one_segment_under_an_acceleration_limit_takes_the_septics_time():
    # The septic rest-to-rest profile peaks at a = 7.5107 d / T^2 (found numerically here).
    s = np.linspace(0.0, 1.0, 200001)
    shape_acc = 12 * 35 * s**2 - 20 * 84 * s**3 + 30 * 70 * s**4 - 42 * 20 * s**5
    peak = np.abs(shape_acc).max()
    d, a = 3.0, 1.5
    plan = flatflight.plan_waypoints(np.array([[0, 0, -1], [0, d, -1]]),
                                     time_allocation="fastest", max_accel_mps2=a)
    assert plan["segment_s"][0] == pytest.approx(1.001 * math.sqrt(peak * d / a), rel=5e-4)


def test_the_corridor_holds_at_every_sample():
    zigzag = np.array([[0, 0, -1], [2, 0, -1], [2, 2, -1], [0, 2, -1], [0, 4, -1]], float)
    plan = flatflight.plan_waypoints(zigzag, speed_mps=1.0, corridor_m=0.04)
    traj = plan["trajectory"]
    p = traj.sample(np.linspace(0.0, traj.period_s(), 20001))["p_ned_m"]
    assert distance_to_polygon(p, zigzag).max() <= 0.04
    assert plan["inserted"].sum() > 0 and (~plan["inserted"]).sum() == 5
    with pytest.raises(flatflight.ConfigError, match="corridor_m = 1e-09 m cannot be met"):
        flatflight.plan_waypoints(zigzag, corridor_m=1e-9)


def test_check_names_the_peak_and_a_fix_that_works():
    fast = flatflight.Circle(radius_m=1.0, period_s=1.0)
    r = flatflight.check(fast)
    assert not r["feasible"]
    tilt = next(q for q in r["peaks"] if q["quantity"] == "tilt")
    # Horizontal centripetal acceleration r w^2 at tilt atan(r w^2 / g), in degrees as the key.
    w = 2 * math.pi
    assert tilt["peak"] == pytest.approx(math.degrees(math.atan(w * w / 9.80665)), rel=1e-3)
    assert tilt["key"] == "vehicle.max_tilt_deg" and not tilt["within"]
    slower = flatflight.Circle(radius_m=1.0, period_s=1.0 * r["time_scale"])
    assert flatflight.check(slower)["feasible"]


def test_headings_per_waypoint_and_along_the_path():
    pts = np.array([[0, 0, -1], [1, 0, -1], [1, 1, -1]], float)
    c = [{"psi_rad": 0.0}, {"psi_rad": 3.0}, {"psi_rad": -3.0}]
    traj = flatflight.MinSnapTrajectory(pts, constraints=c, heading="waypoints")
    end = traj.sample(traj.period_s())
    assert end["psi_rad"] == pytest.approx(2 * math.pi - 3.0)  # the shorter turn through south
    along = flatflight.MinSnapTrajectory(np.array([[0, 0, -1], [0, 2, -1]]), heading="along_path")
    assert along.sample(along.period_s() / 2)["psi_rad"] == pytest.approx(math.pi / 2)  # east


def test_the_vehicle_is_given_in_the_configurations_schema():
    # vehicle= took another schema than the config's (whose keys raised "Unable to cast");
    # now the config's vehicle section, or a whole config, with its rotors checked.
    w = [[0, 0, -1], [3, 0, -1], [3, 3, -1]]

    def fastest(vehicle):
        return flatflight.plan_waypoints(w, time_allocation="fastest", vehicle=vehicle)

    hexa = fastest(None)
    rotor = {q["quantity"]: q for q in hexa["report"]["peaks"]}["rotor (fastest)"]
    assert rotor["limit"] == pytest.approx(900 - 0.1 * 800)  # the hexacopter's, less the margin
    # The racer's mass decides which rotor limit binds: light, the rotors near idle (570 rad/s
    # with the margin); heavy, near the top (2730): 2.29 s at 0.3 kg, 2.12 s at 1 kg, 3.20 s at
    # 2.5 kg measured.
    def peak(plan, quantity):
        return {q["quantity"]: q for q in plan["report"]["peaks"]}[quantity]

    light = fastest({"preset": "racer_5in", "mass_kg": 0.3})
    mid = fastest({"preset": "racer_5in", "mass_kg": 1.0})
    heavy = fastest({"preset": "racer_5in", "mass_kg": 2.5})
    assert peak(light, "rotor (slowest)")["peak"] == pytest.approx(570, rel=0.01)
    assert peak(heavy, "rotor (fastest)")["peak"] == pytest.approx(2730, rel=0.01)
    assert heavy["duration_s"] > mid["duration_s"] and light["duration_s"] > mid["duration_s"]
    whole = fastest({"vehicle": {"preset": "racer_5in", "mass_kg": 0.3}, "scenario": "ideal"})
    assert whole["duration_s"] == pytest.approx(light["duration_s"], rel=1e-12)
    with pytest.raises(flatflight.ConfigError, match="unknown key 'vehicle.min_thrust_N'"):
        fastest({"min_thrust_N": 1.0})
