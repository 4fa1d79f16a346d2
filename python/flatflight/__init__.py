"""flatflight: differential-flatness trajectory tracking for multirotors.

Frames and units follow docs/notation.md: NED inertial frame, FRD body frame, ZYX Euler angles,
SI units in every name (``_m``, ``_mps``, ``_rad``, ``_radps``, ``_N``, ``_s``).

A configuration is a dict with the sections of the YAML file (vehicle, trajectory, controller,
scenario, environment, simulation), a path to a YAML file, a list of paths merged in order (as
repeated ``--config`` merge them: later keys win), or None for the defaults (the paper's
experiment); ``overrides`` are ``"section.key=value"`` strings as for ``--set``.
"""

import functools
import json
import os
import re
from collections.abc import Mapping

import numpy as np

from ._flatflight import (  # noqa: F401
    Circle,
    ConfigError,
    Error,
    FigureEight,
    Hover,
    InfeasibleTrajectoryError,
    LqrError,
    MinSnapTrajectory,
    Trajectory,
    __version__,
    check,
    config_keys,
    lqr,
    plan_waypoints,
    thrust_acceleration,
    wrap_angle,
    yaw_rate_command,
)
from . import _flatflight

# pybind11's words for an argument it cannot convert: a TypeError from its dispatcher, or a
# RuntimeError from a cast inside a binding (a dict's value of the wrong type).
_ARGUMENT_ERRORS = ("incompatible function arguments", "incompatible constructor arguments",
                    "Unable to cast Python instance")


def _user_errors(fn, name=None):
    """fn, with pybind11's raw errors for arguments of the wrong type raised as ConfigError
    naming the function, what it takes and what it was given."""
    name = name or fn.__name__

    @functools.wraps(fn)
    def f(*args, **kwargs):
        try:
            return fn(*args, **kwargs)
        except (TypeError, RuntimeError) as e:
            text = str(e)
            if not any(m in text for m in _ARGUMENT_ERRORS):
                raise
            text = re.sub(r"^\S+: incompatible \w+ arguments\. The following argument types "
                          r"are supported:\s*1\. ", "arguments of the wrong type: it takes ",
                          " ".join(text.split()))
            raise ConfigError(f"{name}: {text.replace(' Invoked with:', '; given:')}") from None
    return f


for _name in ("check", "lqr", "plan_waypoints", "thrust_acceleration", "wrap_angle",
              "yaw_rate_command"):
    globals()[_name] = _user_errors(getattr(_flatflight, _name))


# The constructors too, in place (a planned path's trajectory, made in C++, is the same class).
for _cls in (Circle, FigureEight, Hover, MinSnapTrajectory):
    _cls.__init__ = _user_errors(_cls.__init__, _cls.__name__)


def _flat_output(y, name):
    if not isinstance(y, Mapping):
        raise ConfigError(f"{name}: y must be a dict of the flat output (p_ned_m, v_ned_mps, ..., "
                          f"psi_rad, ...), not {type(y).__name__}")


def _samples(y):
    """How many samples the flat output y holds when it holds arrays of them (as
    ``Trajectory.sample`` of an array of times returns), else None (one sample)."""
    # Samples: a vector as (N, 3), or a heading as (N,); a missing key is zero.
    first = next((k for k, v in y.items()
                  if np.ndim(v) == 2 or (k.startswith("psi") and np.ndim(v) == 1)), None)
    if first is None:
        return None
    n = np.shape(y[first])[0]
    for k, v in y.items():
        if np.ndim(v) >= 1 and np.shape(v)[0] != n:
            raise ConfigError(f"{k}: {np.shape(v)[0]} samples, but {first} has {n}")
    return n


def _vectorised(one, many):
    one, many = _user_errors(one), _user_errors(many, one.__name__)

    def f(y, *args, **kwargs):
        _flat_output(y, one.__name__)
        n = _samples(y)
        if n is None:
            return one(y, *args, **kwargs)
        return many(y, n, *args, **kwargs)  # the N samples in C++, in one call
    f.__doc__ = (one.__doc__ or "") + (
        "\n\nAlso takes the arrays of Trajectory.sample(array of times): (N, 3) vectors and (N,)"
        " scalars; then every result is an array with N rows.")
    f.__name__ = one.__name__
    return f


feed_forward = _vectorised(_flatflight.feed_forward, _flatflight._feed_forward_many)
reference_state = _vectorised(_flatflight.reference_state, _flatflight._reference_state_many)
reference_input = _vectorised(_flatflight.reference_input, _flatflight._reference_input_many)


def thrust_attitude_from_acceleration(u_p_mps2, psi_rad, mass_kg):
    """Inverse map f_p^-1 (eqs. 18-22): the thrust and attitude that give the thrust
    acceleration u_p_mps2 [m/s^2, NED] at heading psi_rad [rad] for a vehicle of mass_kg [kg].

    Returns a dict: thrust_N, roll_rad, pitch_rad and status ("ok", or the singularity met:
    free fall, roll at +-90 deg). u_p_mps2 a 3-vector, or an (N, 3) array with psi_rad a number
    or an (N,) array: then each value is an array of N."""
    u = np.asarray(u_p_mps2, dtype=float)
    if u.ndim == 1:
        return _user_errors(_flatflight.thrust_attitude_from_acceleration)(u, float(psi_rad),
                                                                          mass_kg)
    psi = np.ascontiguousarray(np.broadcast_to(np.asarray(psi_rad, dtype=float), (u.shape[0],)))
    return _user_errors(_flatflight._thrust_attitude_many, "thrust_attitude_from_acceleration")(
        u, psi, mass_kg)

__all__ = [
    "Circle", "ConfigError", "Error", "FigureEight", "Hover", "InfeasibleTrajectoryError",
    "LqrError", "MinSnapTrajectory", "Simulator", "Trajectory", "TrackingController", "check",
    "config_keys", "config_yaml",
    "design_gains", "feed_forward", "fly", "lqr", "plan_waypoints", "reference_input", "reference_state",
    "thrust_acceleration", "thrust_attitude_from_acceleration", "wrap_angle", "yaw_rate_command",
    "__version__",
]


def _yaml_text(config):
    """YAML text of a config given as None, a dict, a path to a YAML file, or a list of paths
    merged in order as the command line's repeated --config merges them."""
    if config is None:
        return ""
    if isinstance(config, (list, tuple)):
        if not all(isinstance(p, (str, os.PathLike)) for p in config):
            raise ConfigError("config: a list must hold YAML file paths only, merged in order")
        return _flatflight._merged_config_text([os.fspath(p) for p in config])
    if isinstance(config, dict):
        try:
            return json.dumps(config, allow_nan=False)  # JSON is YAML
        except (TypeError, ValueError) as e:
            raise ConfigError(f"config: {e} (values must be numbers, text, lists or dicts)") from None
        except RecursionError:
            raise ConfigError("config: nested too deep (a configuration's sections are a few "
                              "levels deep)") from None
    if isinstance(config, (str, os.PathLike)):
        # Read as --config reads it: a FIFO, a device or a directory refused by its type (open()
        # here would block on a FIFO), more than 1 MiB refused before it is loaded.
        return _flatflight._merged_config_text([os.fspath(config)])
    raise ConfigError("config must be None, a dict, a YAML file path or a list of them, not "
                      f"{type(config).__name__}")


def _overrides(overrides):
    if isinstance(overrides, str) or not all(isinstance(o, str) for o in overrides):
        raise ConfigError("overrides must be a list of 'section.key=value' strings")
    return list(overrides)


def config_yaml(config=None, overrides=()):
    """The effective configuration, every value explicit, as YAML text."""
    return _flatflight._config_yaml(_yaml_text(config), _overrides(overrides))


def design_gains(config=None, overrides=()):
    """The paper's 11-state LQR (eqs. 32-35) for the configured weights.

    Returns a dict: K (4 x 11, u~ = -K z), S (11 x 11 Riccati solution),
    closed_loop_eigenvalues [1/s] and relative_residual.
    """
    return _flatflight._design_gains(_yaml_text(config), _overrides(overrides))


def _time(t_s):
    try:
        return float(t_s)
    except (TypeError, ValueError):
        raise ConfigError(f"t_s must be a number [s], not {t_s!r:.40}") from None


class TrackingController:
    """The configured position controller (flatness by default) with its trajectory.

    ``step(t_s, x)`` takes the time [s] and the measured 7-state x = (pn, pe, pd [m],
    vn, ve, vd [m/s], psi [rad]) and returns a dict with thrust_N, roll_rad, pitch_rad,
    yaw_rate_radps, the command's mode, q_ib (w, x, y, z), omega_b_radps and torque_b_Nm
    (``controller.output``), x_ref, error, u_ref, u, flags and saturated.
    ``step_with_attitude(t_s, x, attitude_rad)`` also passes the measured roll, pitch and yaw
    [rad], which the ``rates`` mode closes. ``trajectory``: track this one instead of the
    configured one (a flatflight trajectory or an object with ``sample(t_s)``, as for ``fly``).
    """

    def __init__(self, config=None, overrides=(), trajectory=None):
        self._c = _flatflight._Controller(_yaml_text(config), _overrides(overrides), trajectory)
        # Wrapped once, not at every step of a user's loop.
        self._step = _user_errors(self._c.step, "TrackingController.step")
        self._step_with_attitude = _user_errors(self._c.step_with_attitude,
                                                "TrackingController.step_with_attitude")

    def step(self, t_s, x):
        return self._step(_time(t_s), x)

    def step_with_attitude(self, t_s, x, attitude_rad):
        return self._step_with_attitude(_time(t_s), x, attitude_rad)

    def reset(self):
        self._c.reset()


class Simulator:
    """One simulated flight of a configuration, stepped at the control rate by your own loop.

    ``reset()`` starts the flight on the reference and returns the first measurement, a dict
    with t_s, x (the motion-capture 7-state of the scenario, with its noise and latency),
    attitude_rad (roll, pitch, yaw), mixer_saturated and done. ``step(command)`` flies the
    command for one control period and returns the next measurement; the command is a dict
    as ``TrackingController.step`` returns (its x_ref and flags go into the log) or written by
    hand with thrust_N, roll_rad, pitch_rad, yaw_rate_radps (or mode, q_ib, omega_b_radps,
    torque_b_Nm for the quaternion attitude loop). ``result()`` returns (log, summary) as
    ``fly`` does. Driven by the configured TrackingController it reproduces ``fly`` exactly.
    ``trajectory`` and ``duration_s``: start on and log against this trajectory instead of the
    configured one, as for ``fly``.
    """

    def __init__(self, config=None, overrides=(), trajectory=None, duration_s=None):
        self._s = _flatflight._Simulator(_yaml_text(config), _overrides(overrides), trajectory,
                                         duration_s)
        self._step = _user_errors(self._s.step, "Simulator.step")

    def reset(self):
        return self._s.reset()

    def step(self, command):
        if not isinstance(command, Mapping):
            raise ConfigError("Simulator.step: the command must be a dict (thrust_N, roll_rad, "
                              f"pitch_rad, yaw_rate_radps, ...), not {type(command).__name__}")
        return self._step(dict(command))

    def result(self):
        log, summary = self._s.result()
        return log, json.loads(summary)


def fly(config=None, overrides=(), trajectory=None, duration_s=None, controller=None):
    """Flies one simulated flight.

    Returns (log, summary): log is a dict of numpy arrays sampled at the control rate
    (t_s (N,); x_ref, x (N, 7); attitude_rad (N, 3) as roll, pitch, yaw; omega_b_radps (N, 3);
    command (N, 4) as thrust_N, roll_rad, pitch_rad, yaw_rate_radps; rotor_speed_radps
    (N, rotors); error (N, 4) as north, east, down [m], heading [rad]; flags (N,)), and summary
    is the dict written to summary.json.

    ``trajectory``: fly this instead of the configured trajectory: any flatflight trajectory
    (a planned ``plan_waypoints(...)["trajectory"]`` included) or a Python object with
    ``sample(t_s)`` returning a dict of p_ned_m, v_ned_mps, a_ned_mps2, j_ned_mps3, s_ned_mps4
    [m, s], psi_rad, psi_rate_radps, psi_accel_radps2 (missing keys are zero) and optionally
    ``period_s``. ``duration_s`` defaults to a planned path once plus 5 s (its errors counted over
    the path, the hover after it apart: the summary's after_metrics_end), two periods of a
    periodic one, else 30 s.

    ``controller``: fly this Python controller instead of the configured one, a callable
    ``controller(t_s, x, attitude_rad)`` of the time [s], the measured 7-state and the measured
    roll, pitch, yaw [rad] returning a command dict as for ``Simulator.step`` (thrust_N,
    roll_rad, pitch_rad, yaw_rate_radps, ...). It flies the given (or configured) trajectory:
    the log's reference and errors are the trajectory's unless the command carries x_ref.
    """
    if controller is not None:
        if not callable(controller):
            raise ConfigError("controller must be callable as controller(t_s, x, attitude_rad)")
        if trajectory is None and duration_s is not None:
            raise ConfigError("duration_s is for a given trajectory; use the override "
                              "'simulation.duration_s=...' for the configured one")
        sim = Simulator(config, overrides, trajectory, duration_s)
        m = sim.reset()
        while not m["done"]:
            command = controller(m["t_s"], m["x"], m["attitude_rad"])
            if not isinstance(command, dict):
                raise ConfigError("controller must return a dict (thrust_N, roll_rad, ...), got "
                                  f"{type(command).__name__}")
            m = sim.step(command)
        return sim.result()
    if trajectory is None:
        if duration_s is not None:
            raise ConfigError("duration_s is for a given trajectory; use the override "
                              "'simulation.duration_s=...' for the configured one")
        log, summary = _flatflight._fly(_yaml_text(config), _overrides(overrides))
    else:
        log, summary = _flatflight._fly_trajectory(_yaml_text(config), _overrides(overrides),
                                                   trajectory, duration_s)
    return log, json.loads(summary)
