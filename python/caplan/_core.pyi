"""Type stubs of the compiled core. Points are (x, y); arrays are indexed [y, x]."""

from typing import Any, final

import numpy as np
import numpy.typing as npt
from typing_extensions import Self, disjoint_base

__all__ = [
    "MAX_PEOPLE",
    "CaplanError",
    "Contact",
    "Controller",
    "DStarLite",
    "DynamicMap",
    "EndpointError",
    "Fix",
    "InvalidMapError",
    "Metrics",
    "MovingObstacle",
    "Navigator",
    "Noise",
    "ParameterError",
    "PlanOptions",
    "PlanResult",
    "Planner",
    "Robot",
    "RoutePlan",
    "RouteResult",
    "Run",
    "SimulationOptions",
    "Summary",
    "__version__",
    "astar",
    "auto_walls",
    "border_walls",
    "canonical_variant",
    "goal_distance",
    "noise_models",
    "plan",
    "plan_many",
    "preprocess",
    "simulate",
    "solid_boxes",
    "trace",
    "variant_table",
]

__version__: str
MAX_PEOPLE: int

class CaplanError(ValueError): ...
class InvalidMapError(CaplanError): ...
class EndpointError(CaplanError): ...
class ParameterError(CaplanError): ...

_Point = tuple[int, int]
_Grid = npt.NDArray[np.uint8]

@final
class PlanOptions:
    def __new__(
        cls,
        variant: str = "PATHP+D+S",
        *,
        inflate: int | None = None,
        kl: float | None = None,
        kd: float | None = None,
        corner_cutting: bool = True,
        diffusion: str = "exact",
    ) -> PlanOptions: ...
    variant: str
    inflate: int
    kl: float | None
    kd: float | None
    corner_cutting: bool
    diffusion: str
    lateral_cost: float
    diagonal_cost: float
    def replace(self, **changes: Any) -> PlanOptions: ...
    def to_dict(self) -> dict[str, Any]: ...

@final
class Metrics:
    distance: float
    cost: float
    length: float
    moves: int
    lateral: int
    diagonal: int
    rotations: int
    turning_deg: float
    def to_dict(self) -> dict[str, float | int]: ...

@final
class PlanResult:
    variant: str
    start: _Point
    goal: _Point
    found: bool
    route: npt.NDArray[np.int32] | None
    metrics: Metrics | None
    goal_distance: npt.NDArray[np.float64]
    lattice: npt.NDArray[np.uint8]
    shading_dropped: bool
    steps: dict[str, int]
    timings: dict[str, float]
    enlarged_cells: int
    shaded_cells: int
    def to_dict(self) -> dict[str, Any]: ...

def plan(
    grid: _Grid, start: _Point, goal: _Point, options: PlanOptions, cell_size: float | None = None
) -> PlanResult: ...

@final
class RouteResult:
    start: _Point
    found: bool
    route: npt.NDArray[np.int32] | None
    metrics: Metrics | None
    shading_dropped: bool
    def to_dict(self) -> dict[str, Any]: ...

@disjoint_base
class DynamicMap:
    def set_cells(self, cells: npt.NDArray[np.int64], value: int) -> None: ...
    def update(self, grid: _Grid) -> None: ...
    def route(self, start: _Point) -> RouteResult: ...
    @property
    def grid(self) -> npt.NDArray[np.uint8]: ...
    @property
    def lattice(self) -> npt.NDArray[np.uint8]: ...

class Planner(DynamicMap):
    def __new__(
        cls, grid: _Grid, goal: _Point, options: PlanOptions, cell_size: float | None = None
    ) -> Self: ...
    def plan(self, start: _Point) -> PlanResult: ...
    goal: _Point
    @property
    def options(self) -> PlanOptions: ...
    @property
    def goal_distance(self) -> npt.NDArray[np.float64]: ...
    @property
    def last_update(self) -> dict[str, Any]: ...
    @property
    def nbytes(self) -> int: ...

class DStarLite(DynamicMap):
    def __new__(
        cls, grid: _Grid, goal: _Point, options: PlanOptions, cell_size: float | None = None
    ) -> Self: ...
    @property
    def goal(self) -> _Point: ...
    @property
    def last_update(self) -> dict[str, Any]: ...
    @property
    def nbytes(self) -> int: ...

def trace(
    grid: _Grid,
    start: _Point,
    goal: _Point,
    options: PlanOptions,
    cell_size: float | None = None,
    max_frames: int = 300,
) -> tuple[PlanResult, npt.NDArray[np.uint8], list[str]]: ...
def astar(
    grid: _Grid, start: _Point, goal: _Point, options: PlanOptions, cell_size: float | None = None
) -> PlanResult: ...
def plan_many(
    grid: _Grid,
    pairs: list[tuple[_Point, _Point]],
    variants: list[str],
    options: PlanOptions,
    cell_size: float | None = None,
) -> list[dict[str, Any]]: ...
def preprocess(grid: _Grid, options: PlanOptions) -> npt.NDArray[np.uint8]: ...
def goal_distance(grid: _Grid, goal: _Point, options: PlanOptions) -> npt.NDArray[np.float64]: ...
def border_walls(grid: _Grid) -> npt.NDArray[np.uint8]: ...
def auto_walls(
    grid: _Grid, *, inflate: int = 1, share: float = 0.1
) -> tuple[npt.NDArray[np.uint8], int | None, float]: ...
def variant_table() -> list[dict[str, Any]]: ...
def canonical_variant(name: str) -> str: ...

@final
class Robot:
    def __new__(
        cls,
        *,
        wheel_radius: float = ...,
        axle: float = ...,
        encoder_steps: int = ...,
        max_wheel_speed: float = ...,
        diameter: float = ...,
    ) -> Robot: ...
    wheel_radius: float
    axle: float
    encoder_steps: int
    max_wheel_speed: float
    diameter: float
    max_speed: float
    def replace(self, **changes: Any) -> Robot: ...
    def to_dict(self) -> dict[str, Any]: ...

@final
class Noise:
    def __new__(
        cls,
        *,
        slip: float = ...,
        wheel_radius: float = ...,
        axle: float = ...,
        camera_position: float = ...,
        camera_heading_deg: float = ...,
    ) -> Noise: ...
    @staticmethod
    def preset(name: str) -> Noise: ...
    slip: float
    wheel_radius: float
    axle: float
    camera_position: float
    camera_heading_deg: float
    def replace(self, **changes: Any) -> Noise: ...
    def to_dict(self) -> dict[str, Any]: ...

@final
class Controller:
    def __new__(
        cls,
        *,
        replan_every: int = ...,
        drive_speed: float = ...,
        turn_speed: float = ...,
        control_period: float = ...,
        turn_threshold_deg: float = ...,
        turn_tolerance_deg: float = ...,
        position_tolerance: float = ...,
        lateral_tolerance: float = ...,
        steer_time: float = ...,
        steer_distance: float = ...,
    ) -> Controller: ...
    replan_every: int
    drive_speed: float
    turn_speed: float
    control_period: float
    turn_threshold_deg: float
    turn_tolerance_deg: float
    position_tolerance: float
    lateral_tolerance: float
    steer_time: float
    steer_distance: float
    def replace(self, **changes: Any) -> Controller: ...
    def to_dict(self) -> dict[str, Any]: ...

@final
class SimulationOptions:
    def __new__(
        cls,
        *,
        plan: PlanOptions | None = None,
        robot: Robot | None = None,
        noise: Noise | None = None,
        controller: Controller | None = None,
        contact: str = "slide",
        max_time: float = 1800.0,
        route: list[_Point] | None = None,
        heading_deg: float | None = None,
        slips: list[tuple[float, float, float, float]] = ...,
        obstacles: list[MovingObstacle] = ...,
        people: int = 0,
        wait_interval: float = 0.5,
        blocked_timeout: float = 30.0,
    ) -> SimulationOptions: ...
    plan: PlanOptions
    robot: Robot
    noise: Noise
    controller: Controller
    contact: str
    max_time: float

@final
class Summary:
    travel_time: float
    turning_time: float
    driving_time: float
    rotations: int
    turning_deg: float
    distance: float
    moves: int
    plans: int
    deviation_mean: float
    deviation_max: float
    final_error: float
    drift_final: float
    drift_max: float
    heading_drift_final: float
    heading_drift_max: float
    contacts: int
    first_contact: float | None
    contact_time: float
    mover_contacts: int
    mover_contact_time: float
    waiting_time: float
    planned_length: float
    def to_dict(self) -> dict[str, Any]: ...

@final
class RoutePlan:
    time: float
    moves: int
    cell: _Point
    route: npt.NDArray[np.int32]
    shading_dropped: bool
    def to_dict(self) -> dict[str, Any]: ...

@final
class Fix:
    time: float
    pose: tuple[float, float, float]
    measured: tuple[float, float, float]
    cell: _Point
    def to_dict(self) -> dict[str, Any]: ...

@final
class Contact:
    time: float
    position: tuple[float, float]
    cell: _Point
    mover: int | None
    def to_dict(self) -> dict[str, Any]: ...

@final
class MovingObstacle:
    def __new__(
        cls,
        size: tuple[int, int],
        waypoints: list[tuple[float, float]],
        speed: float,
        loop: bool = False,
        delay: float = 0.0,
    ) -> MovingObstacle: ...
    size: tuple[int, int]
    waypoints: list[tuple[float, float]]
    speed: float
    loop: bool
    delay: float
    def to_dict(self) -> dict[str, Any]: ...

@final
class Run:
    outcome: str
    reached: bool
    seed: int
    variant: str
    start: _Point
    goal: _Point
    cell_size: float
    summary: Summary
    planned: Metrics | None
    times: npt.NDArray[np.float64]
    poses: npt.NDArray[np.float64]
    odometry: npt.NDArray[np.float64]
    wheel_speeds: npt.NDArray[np.float64]
    phases: npt.NDArray[np.uint8]
    touching: npt.NDArray[np.bool_]
    plans: tuple[RoutePlan, ...]
    fixes: tuple[Fix, ...]
    contacts: tuple[Contact, ...]
    wheels: dict[str, float]
    robot: Robot
    noise: Noise
    controller: Controller
    route: npt.NDArray[np.int32] | None
    movers: tuple[MovingObstacle, ...]
    def movers_at(self, times: list[float]) -> npt.NDArray[np.float64]: ...
    def to_dict(self, *, trajectory: bool = False) -> dict[str, Any]: ...

def simulate(
    grid: _Grid,
    start: _Point,
    goal: _Point,
    options: SimulationOptions,
    *,
    cell_size: float,
    seeds: list[int],
) -> list[Run]: ...
def solid_boxes(grid: _Grid) -> npt.NDArray[np.int32]: ...
def noise_models() -> list[str]: ...

@final
class Navigator:
    def __new__(
        cls,
        grid: _Grid,
        start: _Point,
        goal: _Point,
        options: SimulationOptions,
        *,
        cell_size: float,
    ) -> Navigator: ...
    def encoders(self, left: float, right: float) -> None: ...
    def next_action(self) -> str: ...
    def fix(self, x: float, y: float, theta: float, time: float) -> None: ...
    def locate(self, x: float, y: float, theta: float) -> None: ...
    wheels: tuple[float, float]
    phase: int
    estimate: tuple[float, float, float]
    route: npt.NDArray[np.int32]
    moves: int
    plans: int
    rotations: int
    finish: str | None
