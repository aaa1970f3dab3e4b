"""The peers: one :class:`Adapter` per grid planner caplan is timed against.

An adapter names the planner, the package that installs it and the module that package
provides, and lists its :class:`Solver` s: one per task the planner can do (``"field"``,
the goal distance of every reachable cell; ``"route"``, one route between opposite
corners), each with its diagonal cost (1.5, or 1 for a planner that only has unit
costs). A solver's ``prepare`` builds the planner's input from a :class:`Query`
(untimed) and returns the call to time with the function that reads its result as the
task's answer: :data:`~caplan.bench.checks.Distances` for the field, the path of
``(x, y)`` cells from the start to the goal for the route. The tasks check every answer
the same way, so adding a peer is adding one adapter to :data:`ADAPTERS`.

Every peer is imported only when its solver is prepared: none of them is needed to
import this module.
"""

from __future__ import annotations

import importlib.metadata
import importlib.util
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from caplan.bench.checks import Distances, path_cost
from caplan.bench.maps import FREE, BenchMap, Point
from caplan.errors import ParameterError

#: What a solver can be asked: the goal-distance field, or one route.
SOLVER_TASKS = ("field", "route")
#: The diagonal costs of the benchmark (the lateral cost is 1).
DIAGONAL, UNIT_DIAGONAL = 1.5, 1.0


@dataclass(frozen=True)
class Query:
    """What a solver is asked to solve: the map (the field's goal, the route's start
    and goal) and, for the field, a reachable cell farthest from the goal, so that a
    search told to reach it settles every reachable cell."""

    bench: BenchMap
    farthest: Point | None = None


@dataclass(frozen=True)
class Prepared:
    """A solver ready to run: the call to time, and how to read its last result as the
    task's answer (untimed)."""

    run: Callable[[], Any]
    read: Callable[[Any], Any]


@dataclass(frozen=True)
class Solver:
    """One task a peer can do, under the tool name its rows carry."""

    task: str
    tool: str
    prepare: Callable[[Query], Prepared]
    diagonal: float = DIAGONAL
    note: str = ""

    def __post_init__(self) -> None:
        if self.task not in SOLVER_TASKS:
            raise ParameterError(
                f"a solver's task is one of {', '.join(SOLVER_TASKS)}, not {self.task!r}"
            )

    @property
    def unit_costs(self) -> bool:
        """Whether the peer has only unit costs (diagonal steps cost 1 as well)."""
        return self.diagonal == UNIT_DIAGONAL


@dataclass(frozen=True)
class Adapter:
    """One peer: its name, the package that installs it, the module it is imported as,
    and the tasks it can do."""

    name: str
    package: str
    module: str
    solvers: tuple[Solver, ...]

    @property
    def installed(self) -> bool:
        return importlib.util.find_spec(self.module) is not None

    @property
    def version(self) -> str | None:
        return package_version(self.package)


def package_version(package: str) -> str | None:
    """The installed version of ``package``, or ``None``."""
    try:
        return importlib.metadata.version(package)
    except importlib.metadata.PackageNotFoundError:
        return None


def _unit_cost_solver(
    task: str, tool: str, prepare: Callable[[Query], Prepared], planner: str
) -> Solver:
    """The solver of a peer that has unit costs only, checked against caplan's 1 / 1
    answer."""
    return Solver(task, tool, prepare, UNIT_DIAGONAL, f"1 / 1 costs ({planner} has no 1 / 1.5)")


# --------------------------------------------------------------------------- tcod


def _tcod_distances(grid: np.ndarray, goal: Point) -> Callable[[], np.ndarray]:
    """A call of ``tcod.path.dijkstra2d`` from ``goal`` with costs 2 / 3."""
    import tcod.path

    cost = (grid == FREE).astype(np.int32)

    def run() -> np.ndarray:
        distance = tcod.path.maxarray(grid.shape, dtype=np.int32)
        distance[goal[1], goal[0]] = 0
        tcod.path.dijkstra2d(distance, cost, 2, 3, out=distance)
        return distance

    return run


def _tcod_as_field(distance: np.ndarray) -> np.ndarray:
    unreached = distance == np.iinfo(distance.dtype).max
    return np.where(unreached, np.inf, distance / 2.0)


def tcod_reference(grid: np.ndarray, goal: Point) -> np.ndarray:
    """The 1 / 1.5 goal-distance field from ``tcod.path.dijkstra2d`` (2 / 3, halved)."""
    return _tcod_as_field(_tcod_distances(grid, goal)())


def _dijkstra2d(query: Query) -> Prepared:
    return Prepared(_tcod_distances(query.bench.grid, query.bench.goal), _tcod_as_field)


TCOD_DIJKSTRA2D = Adapter(
    "tcod dijkstra2d", "tcod", "tcod", (Solver("field", "tcod.dijkstra2d", _dijkstra2d),)
)


def _tcod_walkable(bench: BenchMap) -> np.ndarray:
    """The free cells as libtcod's path classes take them: ``[x, y]`` int8."""
    return np.ascontiguousarray(bench.free.T, dtype=np.int8)


def _tcod_dijkstra(query: Query) -> Prepared:
    import tcod.path

    bench = query.bench
    legacy = tcod.path.Dijkstra(_tcod_walkable(bench), diagonal=DIAGONAL)

    def read(_: Any) -> Distances:
        steps = legacy.get_path(*bench.start)
        return {bench.start: path_cost([bench.goal, *steps], bench.free, 1.0, DIAGONAL)}

    return Prepared(lambda: legacy.set_goal(*bench.goal), read)


def _tcod_astar(query: Query) -> Prepared:
    import tcod.path

    bench = query.bench
    astar = tcod.path.AStar(_tcod_walkable(bench), diagonal=DIAGONAL)
    return Prepared(
        lambda: astar.get_path(*bench.start, *bench.target),
        lambda steps: [bench.start, *steps],  # the path leaves out its first cell
    )


TCOD_PATHS = Adapter(
    "tcod Dijkstra / A*",
    "tcod",
    "tcod",
    (Solver("field", "tcod.Dijkstra", _tcod_dijkstra), Solver("route", "tcod.AStar", _tcod_astar)),
)


# --------------------------------------------------------------------------- scipy


def _scipy_graph(free: np.ndarray) -> Any:
    """The 8-neighbour graph of the free cells, costs 1 and 1.5, as a CSR matrix."""
    from scipy.sparse import coo_matrix

    height, width = free.shape
    index = np.arange(height * width).reshape(height, width)
    sources, targets, weights = [], [], []
    for dy, dx, cost in ((0, 1, 1.0), (1, 0, 1.0), (1, 1, DIAGONAL), (1, -1, DIAGONAL)):
        here = free[: height - dy, max(0, -dx) : width - max(0, dx)]
        there = free[dy:, max(0, dx) : width - max(0, -dx) or None]
        both = here & there
        sources.append(index[: height - dy, max(0, -dx) : width - max(0, dx)][both])
        targets.append(index[dy:, max(0, dx) : width - max(0, -dx) or None][both])
        weights.append(np.full(int(both.sum()), cost))
    rows, columns = np.concatenate(sources), np.concatenate(targets)
    data = np.concatenate(weights)
    matrix = coo_matrix(
        (
            np.concatenate([data, data]),
            (np.concatenate([rows, columns]), np.concatenate([columns, rows])),
        ),
        shape=(height * width, height * width),
    )
    return matrix.tocsr()


def _scipy_dijkstra(query: Query) -> Prepared:
    from scipy.sparse import csgraph

    bench = query.bench
    graph = _scipy_graph(bench.free)
    node = bench.goal[1] * bench.grid.shape[1] + bench.goal[0]
    return Prepared(
        lambda: csgraph.dijkstra(graph, directed=True, indices=node),
        lambda values: values.reshape(bench.grid.shape),
    )


SCIPY_DIJKSTRA = Adapter(
    "scipy", "scipy", "scipy", (Solver("field", "scipy.dijkstra", _scipy_dijkstra),)
)


# --------------------------------------------------------------------------- scikit-image


def _skimage_mcp(query: Query) -> Prepared:
    from skimage.graph import MCP

    bench = query.bench
    costs = np.where(bench.free, 1.0, np.inf)

    def run() -> np.ndarray:
        cumulative, _ = MCP(costs, fully_connected=True).find_costs([bench.goal[::-1]])
        return cumulative

    # MCP's fastest form costs 1 per step into a cell, the goal cell's own cost included.
    return Prepared(run, lambda cumulative: cumulative - 1.0)


SKIMAGE_MCP = Adapter(
    "scikit-image MCP",
    "scikit-image",
    "skimage",
    (_unit_cost_solver("field", "skimage.MCP", _skimage_mcp, "MCP"),),
)


# --------------------------------------------------------------------------- pyastar2d


def _pyastar2d(query: Query) -> Prepared:
    import pyastar2d

    bench = query.bench
    weights = np.where(bench.free, 1.0, np.inf).astype(np.float32)
    return Prepared(
        lambda: pyastar2d.astar_path(weights, bench.start[::-1], bench.target[::-1], True),
        lambda path: np.asarray(path)[:, ::-1],  # (y, x) rows
    )


PYASTAR2D = Adapter(
    "pyastar2d",
    "pyastar2d",
    "pyastar2d",
    (_unit_cost_solver("route", "pyastar2d", _pyastar2d, "pyastar2d"),),
)


# --------------------------------------------------------------------------- w9-pathfinding


def _w9_grid(bench: BenchMap) -> Any:
    from w9_pathfinding.envs import DiagonalMovement, Grid

    return Grid(
        np.where(bench.free, 1.0, -1.0),
        diagonal_movement=DiagonalMovement.always,
        diagonal_movement_cost_multiplier=DIAGONAL,
    )


def _w9_dijkstra(query: Query) -> Prepared:
    from w9_pathfinding.pf import ResumableDijkstra

    bench, farthest = query.bench, query.farthest
    if farthest is None:
        raise ParameterError("a field query names its farthest cell")
    environment = _w9_grid(bench)

    def run() -> Any:
        # Asking for the farthest cell settles every reachable one.
        search = ResumableDijkstra(environment, bench.goal)
        search.distance(farthest)
        return search

    def read(search: Any) -> Distances:
        return {cell: search.distance(cell) for cell in (bench.start, farthest)}

    return Prepared(run, read)


def _w9_astar(query: Query) -> Prepared:
    from w9_pathfinding.pf import AStar

    bench = query.bench
    search = AStar(_w9_grid(bench))
    return Prepared(lambda: search.find_path(bench.start, bench.target), lambda path: path)


W9_PATHFINDING = Adapter(
    "w9-pathfinding",
    "w9-pathfinding",
    "w9_pathfinding",
    (Solver("field", "w9.Dijkstra", _w9_dijkstra), Solver("route", "w9.AStar", _w9_astar)),
)


#: Every peer, in the order of their rows.
ADAPTERS: tuple[Adapter, ...] = (
    TCOD_DIJKSTRA2D,
    TCOD_PATHS,
    SCIPY_DIJKSTRA,
    SKIMAGE_MCP,
    PYASTAR2D,
    W9_PATHFINDING,
)


def peer_packages(adapters: Sequence[Adapter] = ADAPTERS) -> tuple[str, ...]:
    """The packages of ``adapters``, each once, in their order."""
    return tuple(dict.fromkeys(adapter.package for adapter in adapters))


#: The peers, by the name of the package that installs each.
PEERS = peer_packages()


def installed_peers(
    wanted: Sequence[str] = PEERS, adapters: Sequence[Adapter] = ADAPTERS
) -> tuple[list[str], list[str]]:
    """``(installed, missing)`` among the ``wanted`` peer packages."""
    installed, missing = [], []
    for name in wanted:
        found = all(adapter.installed for adapter in adapters if adapter.package == name)
        (installed if found else missing).append(name)
    return installed, missing


def solvers(
    task: str, packages: Sequence[str], adapters: Sequence[Adapter] = ADAPTERS
) -> list[Solver]:
    """The solvers of ``task`` among the adapters of ``packages``, in adapter order."""
    return [
        solver
        for adapter in adapters
        if adapter.package in packages
        for solver in adapter.solvers
        if solver.task == task
    ]
