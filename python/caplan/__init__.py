"""caplan: path planning for mobile robots with cellular automata.

The planner of Nametala, Martins and Oliveira (PATHP, PATHP+D, PATHP+D+S) on a Rust
core with bitboard kernels. Points are ``(x, y)``; arrays are indexed ``[y, x]``.
"""

from caplan import io
from caplan._core import __version__
from caplan.api import (
    DIFFUSIONS,
    VARIANT_TABLE,
    VARIANTS,
    Metrics,
    PlanOptions,
    PlanResult,
    Trace,
    astar,
    auto_walls,
    border_walls,
    canonical_variant,
    goal_distance,
    phase_lattice,
    plan,
    plan_options,
    preprocess,
    trace,
)
from caplan.dynamic import DStarLite, Planner, RouteResult
from caplan.errors import CaplanError, EndpointError, InvalidMapError, ParameterError
from caplan.io import MapData, load_map

__all__ = [
    "DIFFUSIONS",
    "VARIANTS",
    "VARIANT_TABLE",
    "CaplanError",
    "DStarLite",
    "EndpointError",
    "InvalidMapError",
    "MapData",
    "Metrics",
    "ParameterError",
    "PlanOptions",
    "PlanResult",
    "Planner",
    "RouteResult",
    "Trace",
    "__version__",
    "astar",
    "auto_walls",
    "border_walls",
    "canonical_variant",
    "goal_distance",
    "io",
    "load_map",
    "phase_lattice",
    "plan",
    "plan_options",
    "preprocess",
    "trace",
]
