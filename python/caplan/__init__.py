"""caplan: path planning for mobile robots with cellular automata.

The planner of Nametala, Martins and Oliveira (PATHP, PATHP+D, PATHP+D+S) on a Rust
core with bitboard kernels. Points are ``(x, y)``; arrays are indexed ``[y, x]``.
"""

from caplan import io
from caplan._core import __version__
from caplan.api import VARIANTS, Metrics, PlanResult, Trace, astar, goal_distance, plan, trace
from caplan.errors import CaplanError, ConvergenceError, EndpointError, InvalidMapError
from caplan.io import MapData, load_map

__all__ = [
    "VARIANTS",
    "CaplanError",
    "ConvergenceError",
    "EndpointError",
    "InvalidMapError",
    "MapData",
    "Metrics",
    "PlanResult",
    "Trace",
    "__version__",
    "astar",
    "goal_distance",
    "io",
    "load_map",
    "plan",
    "trace",
]
