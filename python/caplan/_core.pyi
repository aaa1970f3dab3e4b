"""Type stubs of the compiled core. Points are (x, y); arrays are indexed [y, x]."""

import numpy as np
import numpy.typing as npt

__version__: str

class CaplanError(ValueError): ...
class InvalidMapError(CaplanError): ...
class EndpointError(CaplanError): ...
class ConvergenceError(CaplanError): ...

class Metrics:
    @property
    def distance(self) -> float: ...
    @property
    def cost(self) -> float: ...
    @property
    def length(self) -> float: ...
    @property
    @property
    def moves(self) -> int: ...
    @property
    def lateral(self) -> int: ...
    @property
    def diagonal(self) -> int: ...
    @property
    @property
    def rotations(self) -> int: ...
    @property
    def turning_deg(self) -> float: ...
    def to_dict(self) -> dict[str, float | int]: ...

class PlanResult:
    @property
    def variant(self) -> str: ...
    @property
    def start(self) -> tuple[int, int]: ...
    @property
    def goal(self) -> tuple[int, int]: ...
    @property
    def found(self) -> bool: ...
    @property
    def route(self) -> npt.NDArray[np.int32] | None: ...
    @property
    def metrics(self) -> Metrics | None: ...
    @property
    def goal_distance(self) -> npt.NDArray[np.float64]: ...
    @property
    def lattice(self) -> npt.NDArray[np.uint8]: ...
    @property
    def shading_dropped(self) -> bool: ...
    @property
    def steps(self) -> dict[str, int]: ...
    @property
    def timings(self) -> dict[str, float]: ...
    @property
    def enlarged_cells(self) -> int: ...
    @property
    def shaded_cells(self) -> int: ...

def plan(
    grid: npt.NDArray[np.uint8],
    start: tuple[int, int],
    goal: tuple[int, int],
    variant: str,
    *,
    inflate: int,
    kl: float | None,
    kd: float | None,
    corner_cutting: bool,
    literal: bool,
    cell_size: float,
    stop_at_start: bool,
) -> PlanResult: ...
def variants() -> list[str]: ...
def variant_table() -> list[dict[str, object]]: ...
def canonical_variant(name: str) -> str: ...
def plan_many(
    grid: npt.NDArray[np.uint8],
    pairs: list[tuple[tuple[int, int], tuple[int, int]]],
    variants: list[str],
    *,
    inflate: int,
    kl: float | None,
    kd: float | None,
    corner_cutting: bool,
    literal: bool,
    cell_size: float,
    stop_at_start: bool = False,
) -> list[dict[str, object]]: ...
def preprocess(
    grid: npt.NDArray[np.uint8], variant: str, *, inflate: int
) -> npt.NDArray[np.uint8]: ...
def goal_distance(
    grid: npt.NDArray[np.uint8],
    goal: tuple[int, int],
    *,
    kl: float,
    kd: float,
    inflate: int,
    corner_cutting: bool,
    literal: bool,
) -> npt.NDArray[np.float64]: ...
def trace(
    grid: npt.NDArray[np.uint8],
    start: tuple[int, int],
    goal: tuple[int, int],
    variant: str,
    *,
    inflate: int,
    kl: float | None,
    kd: float | None,
    corner_cutting: bool,
    literal: bool,
    cell_size: float,
    max_frames: int,
) -> tuple[PlanResult, npt.NDArray[np.uint8], list[str]]: ...
def border_walls(grid: npt.NDArray[np.uint8]) -> npt.NDArray[np.uint8]: ...
def astar(
    grid: npt.NDArray[np.uint8],
    start: tuple[int, int],
    goal: tuple[int, int],
    *,
    inflate: int,
    kl: float | None,
    kd: float | None,
    corner_cutting: bool,
    cell_size: float,
) -> PlanResult: ...
def navigation_defaults() -> dict[str, dict[str, float]]: ...
def simulate(
    grid: npt.NDArray[np.uint8],
    start: tuple[int, int],
    goal: tuple[int, int],
    variant: str,
    *,
    inflate: int,
    kl: float | None,
    kd: float | None,
    corner_cutting: bool,
    literal: bool,
    cell_size: float,
    robot: dict[str, float],
    noise: dict[str, float],
    controller: dict[str, float],
    contact: str,
    seeds: list[int],
    max_time: float,
    route: list[tuple[int, int]] | None,
    heading: float | None,
    slips: list[tuple[float, float, float, float]],
) -> list[dict[str, object]]: ...
def solid_boxes(grid: npt.NDArray[np.uint8]) -> npt.NDArray[np.int32]: ...

class Navigator:
    def __init__(
        self,
        grid: npt.NDArray[np.uint8],
        start: tuple[int, int],
        goal: tuple[int, int],
        variant: str,
        *,
        inflate: int,
        kl: float | None,
        kd: float | None,
        corner_cutting: bool,
        literal: bool,
        cell_size: float,
        robot: dict[str, float],
        controller: dict[str, float],
        route: list[tuple[int, int]] | None,
        heading: float | None,
    ) -> None: ...
    def encoders(self, left: float, right: float) -> None: ...
    def next_action(self) -> str: ...
    def fix(self, x: float, y: float, theta: float, time: float) -> None: ...
    def locate(self, x: float, y: float, theta: float) -> None: ...
    @property
    def wheels(self) -> tuple[float, float]: ...
    @property
    def phase(self) -> int: ...
    @property
    def estimate(self) -> tuple[float, float, float]: ...
    @property
    def route(self) -> npt.NDArray[np.int32]: ...
    @property
    def moves(self) -> int: ...
    @property
    def plans(self) -> int: ...
    @property
    def rotations(self) -> int: ...
    @property
    def finish(self) -> str | None: ...
