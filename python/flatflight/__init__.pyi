# Type stubs of the flatflight package (the C++ module and its Python wrappers). Frames and
# units: docs/notation.md (NED, FRD, ZYX Euler angles, SI units in every name). A test
# (python/tests/test_stubs.py) checks that every public name of the package is here with the
# parameters it takes, and nothing else.

from typing import Any, Callable, Iterable, Mapping, Optional, Sequence, Union, overload

import numpy as np
import numpy.typing as npt

__version__: str

Array = npt.NDArray[np.float64]
ArrayLike = Union[Sequence[float], Array]
#: A configuration: a dict of sections, the path of a YAML file, a list of paths, or None.
ConfigLike = Union[None, str, Mapping[str, Any], Sequence[str]]
#: The flat output at a time: p_ned_m, v_ned_mps, a_ned_mps2, j_ned_mps3, s_ned_mps4 (3-vectors
#: or (N, 3) arrays), psi_rad, psi_rate_radps, psi_accel_radps2 (numbers or (N,) arrays).
FlatOutputDict = dict[str, Any]

class Error(Exception): ...
class ConfigError(Error): ...
class InfeasibleTrajectoryError(Error): ...
class LqrError(Error): ...

class Trajectory:
    @overload
    def sample(self, t_s: float) -> FlatOutputDict: ...
    @overload
    def sample(self, t_s: Array) -> FlatOutputDict: ...
    def period_s(self) -> float: ...

class FigureEight(Trajectory):
    def __init__(
        self,
        alpha_m: float = 1.0,
        beta_m: float = 0.75,
        gamma_m: float = 0.5,
        eta_m: float = 1.0,
        lap_s: float = 15.0,
        heading: str = "constant",
        psi0_rad: float = 0.0,
        heading_rate_radps: float = 0.0,
    ) -> None: ...
    def omega_radps(self) -> float: ...

class Circle(Trajectory):
    def __init__(
        self,
        center_ned_m: ArrayLike = ...,
        radius_m: float = 1.0,
        period_s: float = 10.0,
        heading: str = "constant",
        psi0_rad: float = 0.0,
        heading_rate_radps: float = 0.0,
    ) -> None: ...

class Hover(Trajectory):
    def __init__(
        self,
        p_ned_m: ArrayLike = ...,
        heading: str = "constant",
        psi0_rad: float = 0.0,
        heading_rate_radps: float = 0.0,
    ) -> None: ...

class MinSnapTrajectory(Trajectory):
    def __init__(
        self,
        waypoints_ned_m: Union[Array, Sequence[Sequence[float]]],
        segment_s: Sequence[float] = ...,
        speed_mps: float = 0.5,
        heading: str = "constant",
        psi0_rad: float = 0.0,
        heading_rate_radps: float = 0.0,
        constraints: Optional[Sequence[Optional[Mapping[str, Any]]]] = None,
        heading_min_speed_mps: float = 0.1,
    ) -> None: ...
    def knot_times_s(self) -> list[float]: ...
    def segment_s(self) -> list[float]: ...
    def snap_cost(self) -> float: ...
    def snap_cost_gradient(self) -> list[float]: ...

def check(
    trajectory: Trajectory,
    t0_s: float = 0.0,
    t1_s: Optional[float] = None,
    dt_s: float = 0.01,
    vehicle: ConfigLike = None,
    max_speed_mps: float = ...,
    max_accel_mps2: float = ...,
    max_body_rate_radps: float = ...,
) -> dict[str, Any]: ...
def config_keys() -> list[dict[str, str]]: ...
def lqr(A: Array, B: Array, Q: Array, R: Array) -> dict[str, Array]: ...
def plan_waypoints(
    waypoints_ned_m: Union[Array, Sequence[Sequence[float]]],
    constraints: Optional[Sequence[Optional[Mapping[str, Any]]]] = None,
    segment_s: Sequence[float] = ...,
    speed_mps: float = 0.5,
    heading: str = "constant",
    psi0_rad: float = 0.0,
    heading_min_speed_mps: float = 0.1,
    time_allocation: Optional[str] = None,
    time_weight: float = 1.0,
    max_speed_mps: float = ...,
    max_accel_mps2: float = ...,
    max_body_rate_radps: float = ...,
    corridor_m: float = ...,
    vehicle: ConfigLike = None,
) -> dict[str, Any]: ...
def thrust_acceleration(
    thrust_N: float, roll_rad: float, pitch_rad: float, psi_rad: float, mass_kg: float
) -> Array: ...
def wrap_angle(angle_rad: float) -> float: ...
def yaw_rate_command(
    psi_rate_radps: float, roll_rad: float, pitch_rad: float, pitch_rate_radps: float
) -> float: ...
def feed_forward(y: FlatOutputDict, *args: Any, **kwargs: Any) -> dict[str, Any]: ...
def reference_state(y: FlatOutputDict, *args: Any, **kwargs: Any) -> Array: ...
def reference_input(y: FlatOutputDict, *args: Any, **kwargs: Any) -> Array: ...
def thrust_attitude_from_acceleration(
    u_p_mps2: ArrayLike, psi_rad: Union[float, Array], mass_kg: float
) -> dict[str, Any]: ...
def config_yaml(config: ConfigLike = None, overrides: Iterable[str] = ()) -> str: ...
def design_gains(config: ConfigLike = None, overrides: Iterable[str] = ()) -> dict[str, Any]: ...

class TrackingController:
    def __init__(
        self,
        config: ConfigLike = None,
        overrides: Iterable[str] = (),
        trajectory: Optional[Any] = None,
    ) -> None: ...
    def step(self, t_s: float, x: ArrayLike) -> dict[str, Any]: ...
    def step_with_attitude(
        self, t_s: float, x: ArrayLike, attitude_rad: ArrayLike
    ) -> dict[str, Any]: ...
    def reset(self) -> None: ...

class Simulator:
    def __init__(
        self,
        config: ConfigLike = None,
        overrides: Iterable[str] = (),
        trajectory: Optional[Any] = None,
        duration_s: Optional[float] = None,
    ) -> None: ...
    def reset(self) -> dict[str, Any]: ...
    def step(self, command: Mapping[str, Any]) -> dict[str, Any]: ...
    def result(self) -> tuple[dict[str, Array], dict[str, Any]]: ...

def fly(
    config: ConfigLike = None,
    overrides: Iterable[str] = (),
    trajectory: Optional[Any] = None,
    duration_s: Optional[float] = None,
    controller: Optional[Callable[[float, Array, Array], Mapping[str, Any]]] = None,
) -> tuple[dict[str, Array], dict[str, Any]]: ...
