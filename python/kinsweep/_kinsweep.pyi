"""Type stubs of the compiled module kinsweep._kinsweep (re-exported by kinsweep)."""

from os import PathLike
from typing import Any, Callable, Optional, Sequence, Tuple, TypedDict, Union

import numpy as np
import numpy.typing as npt

_Path = Union[str, PathLike[str]]
_Vec3 = npt.NDArray[np.float64]
_Points = npt.NDArray[np.float64]
_ArrayLike = npt.ArrayLike

class Error(ValueError):
    """Invalid input; the message names the file, joint or key."""

class PairEntry(TypedDict):
    a: str
    b: str
    frame: str
    distance: float
    witness_a: _Vec3
    witness_b: _Vec3
    direction: _Vec3
    status: str
    lower_bound_only: bool
    subdivision_boxes: int
    subdivision_depth: int

class BodyShape(TypedDict):
    name: str
    link: str
    radius: float
    points: _Points

class DistanceDict(TypedDict):
    distance: float
    witness_a: _Vec3
    witness_b: _Vec3
    direction: _Vec3
    status: str
    core_distance: float
    lower_bound: float
    iterations: int

class Model:
    @property
    def name(self) -> str: ...
    @property
    def root(self) -> str: ...
    @property
    def frames(self) -> list[str]: ...
    @property
    def links(self) -> list[str]: ...
    @property
    def joints(self) -> list[str]: ...
    @property
    def inputs(self) -> list[Tuple[str, str]]: ...
    @property
    def limits(self) -> dict[str, Tuple[float, float]]: ...
    @property
    def bodies(self) -> list[str]: ...
    @property
    def pairs(self) -> list[Tuple[str, str, str]]: ...
    @property
    def safety_distance(self) -> float: ...
    def body(self, name: str) -> BodyShape: ...

class CycleResult:
    @property
    def verdict(self) -> str: ...
    @property
    def stop(self) -> bool: ...
    @property
    def error(self) -> Optional[str]: ...
    @property
    def min_distance(self) -> float: ...
    @property
    def closest_pair(self) -> Optional[int]: ...
    @property
    def closest(self) -> Optional[PairEntry]: ...
    @property
    def pairs_converged(self) -> int: ...
    @property
    def pairs_bounded(self) -> int: ...
    @property
    def pairs_subdivided(self) -> int: ...
    @property
    def subdivision_boxes(self) -> int: ...
    @property
    def pairs(self) -> list[PairEntry]: ...
    @property
    def distances(self) -> npt.NDArray[np.float64]: ...
    @property
    def cloud_pairs(self) -> list[CloudPairEntry]: ...
    @property
    def cloud_min_distance(self) -> float: ...
    @property
    def tracked_pairs(self) -> list[dict[str, Any]]: ...
    @property
    def tracked_min_distance(self) -> float: ...

class CloudPairEntry(TypedDict):
    body: str
    frame: str
    distance: float
    lower_bound_only: bool
    witness_body: _Points
    witness_cloud: _Points
    inflation: float

class Monitor:
    def __init__(self, model: Model, max_points_per_volume: int = 64) -> None: ...
    @property
    def model(self) -> Model: ...
    def set_state(self, state: dict[str, Any]) -> None: ...
    def set_arrays(
        self,
        names: Sequence[str],
        positions: Optional[_ArrayLike] = None,
        velocities: Optional[_ArrayLike] = None,
        intervals: Optional[_ArrayLike] = None,
        keep_others: bool = False,
    ) -> None: ...
    def cycle(
        self,
        state: Optional[dict[str, Any]] = None,
        *,
        budget_us: float = 0.0,
        max_refinements: int = -1,
        refine_below: float = ...,
        subdivide: int = 0,
        subdivide_cycle: int = 32,
        now: Optional[float] = None,
    ) -> CycleResult: ...
    def speed_scale(
        self,
        state: Optional[dict[str, Any]] = None,
        *,
        max_cycles: int = 8,
        tolerance: float = 0.015625,
        budget_us: float = 0.0,
        cycle_budget_us: float = 0.0,
        max_refinements: int = -1,
        refine_below: float = ...,
        subdivide: int = 0,
        subdivide_cycle: int = 32,
    ) -> dict[str, Any]: ...
    def reset_speed_scale(self) -> None: ...
    def distance_jacobians(
        self,
        state: Optional[dict[str, Any]] = None,
        *,
        q: Optional[npt.NDArray[np.float64]] = None,
        refined: bool = False,
        refine_below: float = ...,
    ) -> dict[str, Any]: ...
    def swept_distance_jacobians(self, *, refine_below: float = ...) -> dict[str, Any]: ...
    def set_point_cloud(
        self,
        points: npt.NDArray[np.float64],
        *,
        frame: Optional[str] = None,
        pose: Optional[_ArrayLike] = None,
        point_radius: float = 0.01,
        speed: float = 0.0,
        resolution: float = 0.02,
        capture_time: Optional[float] = None,
        age: Optional[float] = None,
        self_filter: bool = True,
        self_padding: float = 0.02,
        horizon: Optional[float] = None,
        max_age: float = ...,
    ) -> None: ...
    def clear_point_cloud(self) -> None: ...
    def set_tracked_objects(
        self,
        objects: list[dict[str, Any]],
        *,
        capture_time: Optional[float] = None,
        age: Optional[float] = None,
        horizon: Optional[float] = None,
        max_age: float = ...,
    ) -> None: ...
    def clear_tracked_objects(self) -> None: ...
    def point_cloud_info(self) -> dict[str, Any]: ...
    def volumes(self, body: Union[str, int]) -> list[Tuple[str, float, _Points]]: ...
    def volume(self, body: Union[str, int], frame: Optional[str] = None) -> Tuple[float, _Points]: ...
    def sweep_json(self) -> dict[str, Any]: ...

def load_model(
    path: _Path,
    srdf: Optional[_Path] = None,
    revolute_op: Optional[str] = None,
    vehicle_op: Optional[str] = None,
    joint_ops: Optional[dict[str, str]] = None,
    safety_distance: Optional[float] = None,
    package_paths: Optional[dict[str, _Path]] = None,
) -> Model: ...
def braking_interval(
    q: float,
    v: float,
    latency: float = 0.0,
    deceleration: float = 1.0,
    safety_factor: float = 1.0,
    position_uncertainty: float = 0.0,
    velocity_uncertainty: float = 0.0,
    limits: Optional[Tuple[float, float]] = None,
    latency_acceleration: float = 0.0,
) -> Tuple[float, float]: ...
def vehicle_braking_intervals(
    v: float,
    omega: float,
    latency: float = 0.0,
    linear_deceleration: float = 1.0,
    angular_deceleration: float = 1.0,
    safety_factor: float = 1.0,
    linear_velocity_uncertainty: float = 0.0,
    angular_velocity_uncertainty: float = 0.0,
    latency_linear_acceleration: float = 0.0,
    latency_angular_acceleration: float = 0.0,
    with_deviation: bool = False,
) -> Tuple[Any, ...]: ...
def fit_ssch(vertices: _ArrayLike, max_points: int = 12, method: str = "greedy") -> dict[str, Any]: ...
def ssch_distance(
    points_a: _ArrayLike, radius_a: float, points_b: _ArrayLike, radius_b: float
) -> DistanceDict: ...
def generate_collision_matrix(
    model: Model, samples: int = 10000, seed: int = 1, progress: Optional[Callable[[int, int], None]] = None
) -> dict[str, Any]: ...
def write_srdf(path: _Path, robot_name: str, disabled: list[tuple[str, str, str]]) -> None: ...
