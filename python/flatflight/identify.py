"""Identify a vehicle from a flight log: the lag of its attitude loop, for
``controller.tilt_lead_s``, and (``aerodynamics_from_log``) its drag, thrust scale and thrust
lag, the fit of ``flatflight identify`` (identification/aerodynamics_fit.h).

The paper's interface sends roll and pitch angles; the vehicle reaches them late. The lead that
makes up for it is the delay L that best explains the flown angles by the commanded ones,
``actual(t) ~ commanded(t - L)``, found by least squares over L on a fine grid (linear
interpolation between log rows). Any flight with some attitude motion will do: a figure eight,
a step of the roll command, a log from a real vehicle with the same column names as
``flatflight fly``'s ``log.csv`` (``t_s``, ``roll_cmd_rad``, ``roll_rad``, ``pitch_cmd_rad``,
``pitch_rad``).

Usage: ``python3 -m flatflight.identify out/fly/log.csv [MASS_KG]`` prints L and the ``--set``
that uses it; given the mass the controller believed, also the aerodynamics and their keys.
"""

import sys

import numpy as np


def attitude_lag_s(t_s, commanded_rad, actual_rad, max_lag_s=0.5, step_s=0.001):
    """The delay L in [0, max_lag_s] that minimises sum (actual(t) - commanded(t - L))^2 [s].

    t_s, commanded_rad, actual_rad: 1-D arrays of one length (or (N, k) arrays of several
    axes fitted together). Raises ValueError when the commands do not move (no lag to see).
    """
    t = np.asarray(t_s, dtype=float)
    c = np.asarray(commanded_rad, dtype=float).reshape(len(t), -1)
    a = np.asarray(actual_rad, dtype=float).reshape(len(t), -1)
    if len(t) < 10 or not np.all(np.diff(t) > 0):
        raise ValueError("t_s: need at least 10 strictly increasing times")
    if not (np.all(np.isfinite(c)) and np.all(np.isfinite(a))):
        raise ValueError("commanded_rad, actual_rad: values must be finite")
    if np.max(np.ptp(c, axis=0)) < 1e-4:
        raise ValueError("commanded_rad: the command barely moves (< 1e-4 rad); no lag to identify")
    lags = np.arange(0.0, max_lag_s + step_s / 2, step_s)
    keep = t >= t[0] + max_lag_s  # rows whose delayed command lies inside the log
    cost = []
    for lag in lags:
        shifted = np.column_stack([np.interp(t[keep] - lag, t, c[:, k]) for k in range(c.shape[1])])
        cost.append(np.sum((a[keep] - shifted) ** 2))
    return float(lags[int(np.argmin(cost))])


def attitude_lag_from_log(log, max_lag_s=0.5):
    """attitude_lag_s over roll and pitch of a log: the dict ``flatflight.fly`` returns or the
    path of a ``log.csv``."""
    if isinstance(log, dict):
        t, cmd, att = log["t_s"], log["command"][:, 1:3], log["attitude_rad"][:, 0:2]
    else:
        rows = np.genfromtxt(log, delimiter=",", names=True)
        t = rows["t_s"]
        cmd = np.column_stack([rows["roll_cmd_rad"], rows["pitch_cmd_rad"]])
        att = np.column_stack([rows["roll_rad"], rows["pitch_rad"]])
    return attitude_lag_s(t, cmd, att, max_lag_s=max_lag_s)


def aerodynamics_from_log(log, mass_kg):
    """The drag, thrust scale and lags of a log (the dict ``flatflight.fly`` returns or the path
    of a ``log.csv``) flown by a controller that believed the mass ``mass_kg``: a dict with
    ``thrust_scale``, ``rotor_drag_b_per_s`` (3), ``quadratic_per_m``, ``thrust_lag_s``,
    ``attitude_lag_s``, the residuals and ``keys`` (the ``--set`` arguments). Raises
    flatflight.Error for a log that does not excite what is fitted."""
    from . import _flatflight

    if isinstance(log, dict):
        t, v, att = log["t_s"], log["x"][:, 3:6], log["attitude_rad"]
        thrust, angles = log["command"][:, 0], log["command"][:, 1:3]
    else:
        rows = np.genfromtxt(log, delimiter=",", names=True)
        t = rows["t_s"]
        v = np.column_stack([rows["vn_mps"], rows["ve_mps"], rows["vd_mps"]])
        att = np.column_stack([rows["roll_rad"], rows["pitch_rad"], rows["psi_rad"]])
        thrust = rows["thrust_cmd_N"]
        angles = np.column_stack([rows["roll_cmd_rad"], rows["pitch_cmd_rad"]])
    return _flatflight._fit_aerodynamics(t, v, att, thrust, angles, float(mass_kg))


def aerodynamics_from_px4(prefix, mass_kg, max_thrust_N, curve_factor=0.0):
    """The same fit from a PX4 log's topics exported by pyulog's ``ulog2csv`` (``prefix`` as in
    ``PREFIX_vehicle_local_position_0.csv``): the thrust setpoint in newtons by the largest
    thrust ``max_thrust_N`` and PX4's thrust curve factor (THR_MDL_FAC), as
    ``flatflight identify PREFIX --px4`` reads them."""
    from . import _flatflight

    c = _flatflight._read_px4_topics(str(prefix), float(max_thrust_N), float(curve_factor))
    v = np.column_stack([c["vn_mps"], c["ve_mps"], c["vd_mps"]])
    att = np.column_stack([c["roll_rad"], c["pitch_rad"], c["psi_rad"]])
    angles = (np.column_stack([c["roll_cmd_rad"], c["pitch_cmd_rad"]]) if "roll_cmd_rad" in c
              else np.zeros((0, 2)))
    return _flatflight._fit_aerodynamics(c["t_s"], v, att, c["thrust_cmd_N"], angles,
                                         float(mass_kg))


def main(argv):
    if len(argv) not in (2, 3):
        print("usage: python3 -m flatflight.identify LOG.csv [MASS_KG]", file=sys.stderr)
        return 2
    try:
        lag = attitude_lag_from_log(argv[1])
        fit = aerodynamics_from_log(argv[1], float(argv[2])) if len(argv) == 3 else None
    except (OSError, ValueError) as e:
        print(f"flatflight.identify: error: {e}", file=sys.stderr)
        return 1
    print(f"attitude lag {lag:.3f} s: --set controller.tilt_lead_s={lag:.3f}")
    if fit is not None:
        print("the aerodynamics: " + " ".join("--set " + k for k in fit["keys"]))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
