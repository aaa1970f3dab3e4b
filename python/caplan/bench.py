"""``caplan bench``: caplan against the grid planners users would otherwise pick.

Seeded maps, the same map for every planner in one process, a warm-up call, then
timed calls (``time.perf_counter``; the garbage collector is off while timing)
reported as median, min and max: at least ``--runs`` calls and, for fast ones, as many
more as fill ``--min-time`` seconds, so that a burst of load on a shared machine moves
the median of a millisecond call no more than that of a second-long one. A planner's
time is reported only once its answer agrees with the reference; the whole
goal-distance field is compared with ``tcod.path.dijkstra2d`` (cardinal 2, diagonal 3,
halved) when tcod is installed.

What the peak memory columns measure, for one extra (untimed) call:

- ``peak_mb``: how much the resident set grew during the call, native allocations
  included. On Linux the peak is reset through ``/proc/self/clear_refs`` and read as
  ``VmHWM`` from ``/proc/self/status``; elsewhere it is the growth of
  ``resource.getrusage`` ``ru_maxrss``, which misses what fits under an earlier peak.
- ``traced_mb``: the peak of the Python-side allocations (``tracemalloc``; numpy arrays
  included, memory that Rust or C libraries allocate themselves not).

This module returns rows of data; only the :func:`bench` command prints. Points are
``(x, y)``, arrays ``[y, x]``.
"""

from __future__ import annotations

import contextlib
import ctypes
import gc
import importlib
import importlib.metadata
import importlib.util
import itertools
import json
import math
import os
import platform
import resource
import statistics
import subprocess
import sys
import tempfile
import time
import tracemalloc
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import click
import numpy as np

import caplan
from caplan import _core

#: Room map sizes of a full run (cells per side).
DEFAULT_SIZES = (100, 512, 1024, 2048, 4096)
#: Side of the map with random blocked cells, and its density.
RANDOM_SIZE = 1024
RANDOM_DENSITY = 0.2
#: The peers, by the name of the package that installs each.
PEERS = ("tcod", "scipy", "scikit-image", "pyastar2d", "w9-pathfinding")
#: The module each peer package provides.
PEER_MODULES = {
    "tcod": "tcod",
    "scipy": "scipy",
    "scikit-image": "skimage",
    "pyastar2d": "pyastar2d",
    "w9-pathfinding": "w9_pathfinding",
}
TASKS = ("field", "route", "ecr", "paper")
TASK_TITLES = {
    "field": "1. goal-distance field (exact, K_L 1, K_D 1.5, every reachable cell)",
    "route": "2. one route, opposite corners (caplan: PATHP+D, inflate 1, stop_at_start)",
    "ecr": "3. PATHP+D+S pipeline (what ECR costs)",
    "paper": "4. the paper's workload (50 pairs x 3 variants, 100 x 100)",
}
#: The paper's workload (SPEC §8): pairs on a 100 × 100 room map, every variant.
PAPER_SIZE = 100
PAPER_PAIRS = 50

FREE, WALL, OBSTACLE = 0, 1, 2


class AgreementError(AssertionError):
    """caplan's answer differs from the reference: no time is reported for it."""


# --------------------------------------------------------------------------- maps


def room_map(size: int, seed: int = 0) -> np.ndarray:
    """A seeded room map ``[y, x]``: outer walls, rooms of 16 to 48 cells behind 1-cell
    walls with a 3-cell door in every wall segment, and rectangular obstacles of 1 to 8
    cells a side inside the rooms, at least 3 cells from their walls (so one step of
    enlargement closes no door).

    Examples
    --------
    >>> grid = room_map(100, seed=1)
    >>> grid.shape, grid.dtype, int(grid[0, 0]), int(grid[50, 0])
    ((100, 100), dtype('uint8'), 1, 1)
    """
    if size < 8:
        raise ValueError(f"a room map needs at least 8 cells a side, not {size}")
    rng = np.random.default_rng(seed)
    grid = np.zeros((size, size), np.uint8)
    grid[0, :] = grid[-1, :] = grid[:, 0] = grid[:, -1] = WALL

    def wall_lines() -> list[int]:
        lines, position = [], 0
        while True:
            position += int(rng.integers(16, 49))
            if position >= size - 16:
                return lines
            lines.append(position)

    columns, rows = wall_lines(), wall_lines()
    for x in columns:
        grid[1:-1, x] = WALL
    for y in rows:
        grid[y, 1:-1] = WALL
    x_bounds = [0, *columns, size - 1]
    y_bounds = [0, *rows, size - 1]
    # A door in each wall segment between two crossings.
    for x in columns:
        for top, bottom in itertools.pairwise(y_bounds):
            door = int(rng.integers(top + 2, bottom - 4))
            grid[door : door + 3, x] = FREE
    for y in rows:
        for left, right in itertools.pairwise(x_bounds):
            door = int(rng.integers(left + 2, right - 4))
            grid[y, door : door + 3] = FREE
    # Obstacles: about 4% of each room's inner area.
    for left, right in itertools.pairwise(x_bounds):
        for top, bottom in itertools.pairwise(y_bounds):
            inner_width, inner_height = right - left - 7, bottom - top - 7
            if inner_width < 3 or inner_height < 3:
                continue
            for _ in range(int(rng.poisson(0.04 * inner_width * inner_height / 9))):
                width = int(rng.integers(1, min(8, inner_width) + 1))
                height = int(rng.integers(1, min(8, inner_height) + 1))
                x0 = int(rng.integers(left + 4, left + 4 + inner_width - width + 1))
                y0 = int(rng.integers(top + 4, top + 4 + inner_height - height + 1))
                grid[y0 : y0 + height, x0 : x0 + width] = OBSTACLE
    return grid


def random_map(size: int, density: float = RANDOM_DENSITY, seed: int = 0) -> np.ndarray:
    """A seeded map ``[y, x]`` whose cells are obstacles with probability ``density``.

    Examples
    --------
    >>> grid = random_map(200, 0.2, seed=3)
    >>> round(float((grid == 2).mean()), 1)
    0.2
    """
    rng = np.random.default_rng(seed)
    return np.where(rng.random((size, size)) < density, OBSTACLE, FREE).astype(np.uint8)


def _nearest(mask: np.ndarray, x: float, y: float) -> tuple[int, int]:
    """The ``(x, y)`` of the true cell of ``mask`` nearest to ``(x, y)``."""
    ys, xs = np.nonzero(mask)
    if len(xs) == 0:
        raise ValueError("the map has no free cell")
    best = int(np.argmin((xs - x) ** 2 + (ys - y) ** 2))
    return int(xs[best]), int(ys[best])


@dataclass(frozen=True)
class BenchMap:
    """A map of the benchmark: the goal of the field task, the route task's start and
    goal in opposite corners, and the enlargement steps caplan plans that route with
    (1 on room maps; 0 on random maps, where one step closes almost every passage)."""

    name: str
    grid: np.ndarray = field(repr=False)
    goal: tuple[int, int]
    start: tuple[int, int]
    target: tuple[int, int]
    inflate: int = 1

    @property
    def size(self) -> int:
        return int(self.grid.shape[0])


def bench_map(name: str, grid: np.ndarray, inflate: int = 1) -> BenchMap:
    """A :class:`BenchMap` of ``grid``: the field's goal is the free cell nearest the
    centre, the route goes between the cells nearest two opposite corners that are
    free after ``inflate`` enlargement steps."""
    height, width = grid.shape
    free = _core.preprocess(grid, "PATHP+D", inflate=inflate) == 0
    return BenchMap(
        name=name,
        grid=grid,
        goal=_nearest(grid == FREE, width / 2, height / 2),
        start=_nearest(free, 0, 0),
        target=_nearest(free, width - 1, height - 1),
        inflate=inflate,
    )


def bench_maps(sizes: Sequence[int], seed: int = 0) -> list[BenchMap]:
    """The room map of each size (seeded by ``seed`` and the size), and the
    1024 × 1024 map with 20% random obstacles when 1024 is among the sizes."""
    maps = [
        bench_map(f"rooms-{size}", room_map(size, seed=seed * 100_003 + size)) for size in sizes
    ]
    if RANDOM_SIZE in sizes:
        grid = random_map(RANDOM_SIZE, RANDOM_DENSITY, seed=seed * 100_003 + 7)
        maps.append(bench_map(f"random20-{RANDOM_SIZE}", grid, inflate=0))
    return maps


# --------------------------------------------------------------------------- timing


@dataclass(frozen=True)
class Timing:
    """Seconds of the timed runs, and the memory of one more call."""

    runs: tuple[float, ...]
    peak_mb: float | None = None
    traced_mb: float | None = None

    @property
    def median(self) -> float:
        return statistics.median(self.runs)

    @property
    def min(self) -> float:
        return min(self.runs)

    @property
    def max(self) -> float:
        return max(self.runs)


@dataclass(frozen=True)
class Repeats:
    """How often each planner is timed: at least ``runs`` calls, and more until the
    timed calls add up to ``min_seconds`` (at most ``max_runs`` calls)."""

    runs: int = 5
    min_seconds: float = 0.0
    max_runs: int = 1000

    @classmethod
    def of(cls, runs: int | Repeats) -> Repeats:
        """``runs`` as repeats: a bare count times exactly that many calls."""
        return runs if isinstance(runs, Repeats) else cls(runs=runs)


def time_calls(call: Callable[[], Any], runs: int | Repeats, warmup: int = 1) -> tuple[Any, Timing]:
    """Call ``call`` ``warmup`` times, then time it as ``runs`` says with the garbage
    collector off; returns the last result and the timing (memory not measured)."""
    repeats = Repeats.of(runs)
    result = None
    for _ in range(warmup):
        result = call()
    times: list[float] = []
    timed = 0.0
    collecting = gc.isenabled()
    gc.collect()
    gc.disable()
    try:
        while len(times) < max(1, repeats.runs) or (
            timed < repeats.min_seconds and len(times) < repeats.max_runs
        ):
            clock = time.perf_counter()
            result = call()
            times.append(time.perf_counter() - clock)
            timed += times[-1]
    finally:
        if collecting:
            gc.enable()
    return result, Timing(tuple(times))


def _status_kib(key: str) -> int | None:
    try:
        with open("/proc/self/status", encoding="ascii") as status:
            for line in status:
                if line.startswith(key + ":"):
                    return int(line.split()[1])
    except OSError:
        return None
    return None


def _release_free_memory() -> None:
    """Give freed heap memory back to the system (glibc), so growth is measurable."""
    gc.collect()
    with contextlib.suppress(OSError, AttributeError):
        ctypes.CDLL(None).malloc_trim(0)


def measure_memory(call: Callable[[], Any]) -> tuple[float | None, float | None]:
    """``(peak_mb, traced_mb)`` of one call of ``call`` (see the module docstring)."""
    _release_free_memory()
    resident = _status_kib("VmRSS")
    reset = False
    if resident is not None:
        try:
            with open("/proc/self/clear_refs", "w", encoding="ascii") as refs:
                refs.write("5")
            reset = True
        except OSError:
            reset = False
    before = resident if reset else resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    tracemalloc.start()
    try:
        result = call()
        _, traced = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    after = _status_kib("VmHWM") if reset else resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    del result
    peak = None if after is None or before is None else max(0, after - before) / 1024
    return peak, traced / 2**20


def _timed(call: Callable[[], Any], runs: int | Repeats, memory: bool) -> tuple[Any, Timing]:
    result, timing = time_calls(call, runs)
    if memory:
        peak, traced = measure_memory(call)
        timing = Timing(timing.runs, peak, traced)
    return result, timing


# --------------------------------------------------------------------------- checks


def check_field(field_values: np.ndarray, reference: np.ndarray, what: str) -> None:
    """Raise :class:`AgreementError` unless the two float ``[y, x]`` fields are equal:
    the same cells infinite, the others equal up to 1e-9 relative."""
    if field_values.shape != reference.shape:
        raise AgreementError(f"{what}: shape {field_values.shape} != {reference.shape}")
    finite = np.isfinite(reference)
    if not np.array_equal(finite, np.isfinite(field_values)):
        count = int((finite != np.isfinite(field_values)).sum())
        raise AgreementError(f"{what}: {count} cells differ in reachability")
    if not np.allclose(field_values[finite], reference[finite], rtol=1e-9, atol=1e-9):
        bad = np.argwhere(finite & ~np.isclose(field_values, reference, rtol=1e-9, atol=1e-9))
        y, x = bad[0]
        raise AgreementError(
            f"{what}: {len(bad)} cells differ, e.g. ({x}, {y}): "
            f"{field_values[y, x]} != {reference[y, x]}"
        )


def check_value(value: float, expected: float, what: str) -> None:
    """Raise :class:`AgreementError` unless ``value`` equals ``expected`` (1e-9 relative)."""
    if not math.isclose(value, expected, rel_tol=1e-9, abs_tol=1e-9):
        raise AgreementError(f"{what}: {value} != {expected}")


def path_cost(
    path: Sequence[Sequence[int]], free: np.ndarray, lateral: float, diagonal: float
) -> float:
    """The cost of a path of ``(x, y)`` cells, each step to one of the 8 neighbours of a
    free cell; :class:`AgreementError` for a step that is not one."""
    points = np.asarray(path, dtype=np.int64).reshape(-1, 2)
    if len(points) == 0:
        return math.inf
    if not free[points[:, 1], points[:, 0]].all():
        raise AgreementError("the path crosses a blocked cell")
    steps = np.abs(np.diff(points, axis=0))
    if (steps.max(axis=1, initial=1) != 1).any() if len(steps) else False:
        raise AgreementError("the path has a step that is not to a neighbour")
    diagonal_steps = int((steps.sum(axis=1) == 2).sum())
    return (len(steps) - diagonal_steps) * lateral + diagonal_steps * diagonal


# --------------------------------------------------------------------------- planners


def installed_peers(wanted: Sequence[str] = PEERS) -> tuple[list[str], list[str]]:
    """``(installed, missing)`` among the ``wanted`` peer packages."""
    installed, missing = [], []
    for name in wanted:
        found = importlib.util.find_spec(PEER_MODULES[name]) is not None
        (installed if found else missing).append(name)
    return installed, missing


def _version(package: str) -> str | None:
    try:
        return importlib.metadata.version(package)
    except importlib.metadata.PackageNotFoundError:
        return None


def _tcod_field(grid: np.ndarray, goal: tuple[int, int]) -> Callable[[], np.ndarray]:
    import tcod.path

    cost = (grid == FREE).astype(np.int32)

    def run() -> np.ndarray:
        distance = tcod.path.maxarray(grid.shape, dtype=np.int32)
        distance[goal[1], goal[0]] = 0
        tcod.path.dijkstra2d(distance, cost, 2, 3, out=distance)
        return distance

    return run


def tcod_reference(grid: np.ndarray, goal: tuple[int, int]) -> np.ndarray:
    """The 1 / 1.5 goal-distance field from ``tcod.path.dijkstra2d`` (2 / 3, halved)."""
    return _tcod_as_field(_tcod_field(grid, goal)())


def _tcod_as_field(distance: np.ndarray) -> np.ndarray:
    unreached = distance == np.iinfo(distance.dtype).max
    return np.where(unreached, np.inf, distance / 2.0)


def _scipy_graph(free: np.ndarray) -> Any:
    """The 8-neighbour graph of the free cells, costs 1 and 1.5, as a CSR matrix."""
    from scipy.sparse import coo_matrix

    height, width = free.shape
    index = np.arange(height * width).reshape(height, width)
    sources, targets, weights = [], [], []
    for dy, dx, cost in ((0, 1, 1.0), (1, 0, 1.0), (1, 1, 1.5), (1, -1, 1.5)):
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


@dataclass
class Row:
    """One planner on one map in one task."""

    task: str
    map: str
    size: int
    tool: str
    timing: Timing | None = None
    agrees: bool | None = None
    note: str = ""
    extra: dict[str, float] = field(default_factory=dict)

    def as_dict(self) -> dict[str, Any]:
        row: dict[str, Any] = {
            "task": self.task,
            "map": self.map,
            "size": self.size,
            "tool": self.tool,
        }
        if self.timing is not None:
            row.update(
                median_s=self.timing.median,
                min_s=self.timing.min,
                max_s=self.timing.max,
                runs=len(self.timing.runs),
                peak_mb=self.timing.peak_mb,
                traced_mb=self.timing.traced_mb,
            )
        row.update(agrees=self.agrees, note=self.note, **self.extra)
        return row


def _peer_row(
    task: str,
    bench: BenchMap,
    tool: str,
    run: Callable[[], Any],
    check: Callable[[Any], None],
    runs: int | Repeats,
    memory: bool,
) -> Row:
    """Time a peer; a peer whose answer disagrees (or fails) gets no time."""
    row = Row(task, bench.name, bench.size, tool)
    try:
        result, timing = _timed(run, runs, memory)
        check(result)
    except AgreementError as error:
        row.agrees, row.note = False, f"disagrees: {error}"
        return row
    except Exception as error:  # a peer's own failure is reported, not raised
        row.agrees, row.note = False, f"failed: {type(error).__name__}: {error}"
        return row
    row.timing, row.agrees = timing, True
    return row


def field_rows(
    bench: BenchMap, peers: Sequence[str], runs: int | Repeats, memory: bool = True
) -> list[Row]:
    """Task 1: the exact 1 / 1.5 goal-distance field of every reachable cell."""
    grid, goal, start = bench.grid, bench.goal, bench.start
    free = grid == FREE
    reference = tcod_reference(grid, goal) if "tcod" in peers else None
    rows = []
    field_values, timing = _timed(lambda: caplan.goal_distance(grid, goal=goal), runs, memory)
    row = Row("field", bench.name, bench.size, "caplan", timing)
    if reference is not None:
        check_field(field_values, reference, f"caplan field on {bench.name}")
        row.agrees, row.note = True, "whole field = tcod.dijkstra2d"
    else:
        row.note = "unchecked: the reference (tcod) was not run"
    rows.append(row)
    reference = field_values if reference is None else reference
    at_start = float(reference[start[1], start[0]])

    if "tcod" in peers:
        import tcod.path

        rows.append(
            _peer_row(
                "field",
                bench,
                "tcod.dijkstra2d",
                _tcod_field(grid, goal),
                lambda distance: check_field(_tcod_as_field(distance), reference, "tcod"),
                runs,
                memory,
            )
        )
        legacy = tcod.path.Dijkstra(np.ascontiguousarray(free.T, dtype=np.int8), diagonal=1.5)

        def legacy_check(_: Any) -> None:
            steps = legacy.get_path(*start)
            check_value(
                path_cost([goal, *steps], free, 1.0, 1.5), at_start, "tcod.Dijkstra GD(start)"
            )

        rows.append(
            _peer_row(
                "field",
                bench,
                "tcod.Dijkstra",
                lambda: legacy.set_goal(*goal),
                legacy_check,
                runs,
                memory,
            )
        )
    if "scipy" in peers:
        from scipy.sparse import csgraph

        graph = _scipy_graph(free)
        node = goal[1] * grid.shape[1] + goal[0]
        rows.append(
            _peer_row(
                "field",
                bench,
                "scipy.dijkstra",
                lambda: csgraph.dijkstra(graph, directed=True, indices=node),
                lambda values: check_field(values.reshape(grid.shape), reference, "scipy"),
                runs,
                memory,
            )
        )
    if "scikit-image" in peers:
        from skimage.graph import MCP

        costs = np.where(free, 1.0, np.inf)
        unit = caplan.goal_distance(grid, goal=goal, kd=1.0)

        def mcp() -> np.ndarray:
            cumulative, _ = MCP(costs, fully_connected=True).find_costs([(goal[1], goal[0])])
            return cumulative

        # MCP has no 1 / 1.5 costs: its fastest form costs 1 per step into a cell, so its
        # field (start cell's cost included) is checked against caplan's 1 / 1 field.
        rows.append(
            _peer_row(
                "field",
                bench,
                "skimage.MCP",
                mcp,
                lambda values: check_field(values - 1.0, unit, "skimage.MCP (1 / 1 costs)"),
                runs,
                memory,
            )
        )
        rows[-1].note = rows[-1].note or "1 / 1 costs (MCP has no 1 / 1.5)"
    if "w9-pathfinding" in peers:
        from w9_pathfinding.envs import DiagonalMovement, Grid
        from w9_pathfinding.pf import ResumableDijkstra

        environment = Grid(
            np.where(free, 1.0, -1.0),
            diagonal_movement=DiagonalMovement.always,
            diagonal_movement_cost_multiplier=1.5,
        )
        reachable = np.where(np.isfinite(reference), reference, -1.0)
        far_y, far_x = np.unravel_index(int(np.argmax(reachable)), grid.shape)
        farthest = (int(far_x), int(far_y))

        def w9_field() -> Any:
            # Asking for the farthest cell settles every reachable one.
            search = ResumableDijkstra(environment, goal)
            search.distance(farthest)
            return search

        def w9_check(search: Any) -> None:
            check_value(search.distance(start), at_start, "w9 GD(start)")
            check_value(
                search.distance(farthest), float(reference[far_y, far_x]), "w9 GD(farthest)"
            )

        rows.append(_peer_row("field", bench, "w9.Dijkstra", w9_field, w9_check, runs, memory))
    return rows


def route_rows(
    bench: BenchMap, peers: Sequence[str], runs: int | Repeats, memory: bool = True
) -> list[Row]:
    """Task 2: one route between opposite corners. caplan runs its whole PATHP+D
    pipeline (the map's enlargement steps, diffusion bounded and stopped at the start,
    route, metrics); the peers plan on the map without enlargement."""
    grid, start, target, inflate = bench.grid, bench.start, bench.target, bench.inflate
    free = grid == FREE

    def plan() -> Any:
        return caplan.plan(grid, start, target, "PATHP+D", inflate=inflate, stop_at_start=True)

    result, timing = _timed(plan, runs, memory)
    row = Row("route", bench.name, bench.size, "caplan PATHP+D", timing)
    if result.route is None:
        raise AgreementError(f"caplan found no route on {bench.name}")
    enlarged_free = np.isin(result.lattice, (0, 5, 6))
    cost = path_cost(result.route, enlarged_free, 1.0, 1.5)
    check_value(cost, result.metrics.cost, "caplan route cost")
    if "tcod" in peers:
        # The cheapest cost on the enlarged lattice, from an independent Dijkstra.
        enlarged = np.where(enlarged_free, FREE, OBSTACLE).astype(np.uint8)
        expected = float(tcod_reference(enlarged, target)[start[1], start[0]])
        check_value(cost, expected, "caplan GD(start) against tcod on the enlarged map")
        row.agrees, row.note = True, "cost = tcod.dijkstra2d on the enlarged map"
    else:
        row.note = "unchecked: the reference (tcod) was not run"
    row.extra = {f"{phase}_s": seconds for phase, seconds in result.timings.items()}
    rows = [row]
    exact = caplan.goal_distance(grid, goal=target)[start[1], start[0]]
    unit = caplan.goal_distance(grid, goal=target, kd=1.0)[start[1], start[0]]
    if "pyastar2d" in peers:
        import pyastar2d

        weights = np.where(free, 1.0, np.inf).astype(np.float32)

        def pyastar_check(path: Any) -> None:
            # pyastar2d costs 1 per step, diagonals included: compared with 1 / 1 costs.
            points = np.asarray(path)[:, ::-1]
            check_value(path_cost(points, free, 1.0, 1.0), float(unit), "pyastar2d cost (1 / 1)")

        rows.append(
            _peer_row(
                "route",
                bench,
                "pyastar2d",
                lambda: pyastar2d.astar_path(weights, start[::-1], target[::-1], True),
                pyastar_check,
                runs,
                memory,
            )
        )
        rows[-1].note = rows[-1].note or "1 / 1 costs (pyastar2d has no 1 / 1.5)"
    if "tcod" in peers:
        import tcod.path

        astar = tcod.path.AStar(np.ascontiguousarray(free.T, dtype=np.int8), diagonal=1.5)
        rows.append(
            _peer_row(
                "route",
                bench,
                "tcod.AStar",
                lambda: astar.get_path(*start, *target),
                lambda steps: check_value(
                    path_cost([start, *steps], free, 1.0, 1.5), float(exact), "tcod.AStar cost"
                ),
                runs,
                memory,
            )
        )
    if "w9-pathfinding" in peers:
        from w9_pathfinding.envs import DiagonalMovement, Grid
        from w9_pathfinding.pf import AStar

        environment = Grid(
            np.where(free, 1.0, -1.0),
            diagonal_movement=DiagonalMovement.always,
            diagonal_movement_cost_multiplier=1.5,
        )
        search = AStar(environment)
        rows.append(
            _peer_row(
                "route",
                bench,
                "w9.AStar",
                lambda: search.find_path(start, target),
                lambda path: check_value(path_cost(path, free, 1.0, 1.5), float(exact), "w9 cost"),
                runs,
                memory,
            )
        )
    return rows


def ecr_rows(
    bench: BenchMap, peers: Sequence[str], runs: int | Repeats, memory: bool = True
) -> list[Row]:
    """Task 3: the whole PATHP+D+S pipeline on the route of task 2, and what ECR costs
    next to the field of task 1."""
    grid, start, target, inflate = bench.grid, bench.start, bench.target, bench.inflate

    def plan() -> Any:
        return caplan.plan(grid, start, target, "PATHP+D+S", inflate=inflate, stop_at_start=True)

    result, timing = _timed(plan, runs, memory)
    if result.route is None:
        raise AgreementError(f"caplan PATHP+D+S found no route on {bench.name}")
    lattice_free = np.isin(result.lattice, (0, 5, 6))
    cost = path_cost(result.route, lattice_free, 1.0, 1.5)
    check_value(cost, result.metrics.cost, "caplan PATHP+D+S route cost")
    row = Row("ecr", bench.name, bench.size, "caplan PATHP+D+S", timing)
    if "tcod" in peers:
        shaded = np.where(lattice_free, FREE, OBSTACLE).astype(np.uint8)
        expected = float(tcod_reference(shaded, target)[start[1], start[0]])
        check_value(cost, expected, "caplan PATHP+D+S GD(start) against tcod")
        row.agrees = True
    plain = caplan.plan(grid, start, target, "PATHP+D", inflate=inflate)
    change = result.metrics.distance - plain.metrics.distance
    # The shading alone, as the core timed it in plans repeated as the field is below.
    shades: list[float] = []

    def shade() -> None:
        timings = caplan.plan(grid, start, target, "PATHP+D+S", inflate=inflate).timings
        shades.append(timings["shade"])

    time_calls(shade, runs, warmup=0)
    _, field_timing = time_calls(lambda: caplan.goal_distance(grid, goal=bench.goal), runs)
    shade_median = statistics.median(shades)
    row.note = (
        f"ECR {_ms(shade_median)} ms against the field's {_ms(field_timing.median)} ms; "
        f"{result.shaded_cells} cells shaded in {result.steps['shade']} steps; "
        f"distance {change:+g} against PATHP+D"
        + ("; shading dropped" if result.shading_dropped else "")
    )
    row.extra = {
        "shade_s": shade_median,
        "field_s": field_timing.median,
        **{f"{phase}_s": seconds for phase, seconds in result.timings.items() if phase != "shade"},
    }
    return [row]


def _paper_pairs(grid: np.ndarray, seed: int) -> list[tuple[tuple[int, int], tuple[int, int]]]:
    """The pairs ``caplan compare`` draws (SPEC §8) on ``grid``."""
    from caplan.compare import compare

    return [(run.start, run.goal) for run in compare(grid, pairs=PAPER_PAIRS, seed=seed).runs]


def paper_rows(seed: int, runs: int | Repeats) -> list[Row]:
    """Task 4: the paper's workload, 50 pairs × 3 variants on a 100 × 100 room map: in
    the core (one ``plan_many`` call), and ``caplan compare`` as a command, start-up
    of the interpreter included."""
    grid = room_map(PAPER_SIZE, seed=seed * 100_003 + PAPER_SIZE)
    name = f"rooms-{PAPER_SIZE}"
    pairs = _paper_pairs(grid, seed)
    variants = list(caplan.VARIANTS)

    def core() -> Any:
        return _core.plan_many(
            grid,
            pairs,
            variants,
            inflate=1,
            kl=None,
            kd=None,
            corner_cutting=True,
            literal=False,
            cell_size=1.0,
            stop_at_start=True,  # as `caplan compare` plans: the summaries keep no field
        )

    plans, timing = time_calls(core, runs)
    if not all(plan["found"] for plan in plans):
        raise AgreementError("a pair of the paper's workload has no route")
    rows = [
        Row(
            "paper",
            name,
            PAPER_SIZE,
            "caplan core",
            timing,
            agrees=True,
            note=f"{len(pairs)} pairs x {len(variants)} variants, one plan_many call",
        )
    ]
    text = "\n".join("".join(".W#"[code] for code in row) for row in grid)
    with tempfile.TemporaryDirectory() as folder:
        path = os.path.join(folder, "rooms.txt")
        with open(path, "w", encoding="utf-8") as handle:
            handle.write(text + "\n")
        command = [sys.executable, "-m", "caplan", "compare", path, "--pairs", str(PAPER_PAIRS)]
        command += ["--seed", str(seed), "--json"]

        def cli() -> subprocess.CompletedProcess[bytes]:
            return subprocess.run(command, capture_output=True, check=True)

        completed, cli_timing = time_calls(cli, runs)
    output = json.loads(completed.stdout)
    rows.append(
        Row(
            "paper",
            name,
            PAPER_SIZE,
            "caplan compare (command)",
            cli_timing,
            agrees=True,
            note=f"wall time of `caplan compare MAP --pairs {PAPER_PAIRS}`, start-up included",
        )
    )
    if not isinstance(output, dict):
        raise AgreementError("caplan compare --json printed no object")
    return rows


def fastest_peer_ratios(rows: Sequence[Row]) -> list[dict[str, Any]]:
    """Per task and map, caplan's median against the fastest peer's: how many times
    faster caplan is (above 1) or slower (below 1)."""
    summary = []
    keys = sorted(
        {(row.task, row.map, row.size) for row in rows},
        key=lambda k: (TASKS.index(k[0]), k[2], k[1]),
    )
    for task, name, size in keys:
        group = [row for row in rows if (row.task, row.map) == (task, name) and row.timing]
        ours = [row for row in group if row.tool.startswith("caplan")]
        theirs = [row for row in group if not row.tool.startswith("caplan")]
        if not ours or not theirs:
            continue
        fastest = min(theirs, key=lambda row: row.timing.median)  # type: ignore[union-attr]
        for row in ours:
            summary.append(
                {
                    "task": task,
                    "map": name,
                    "size": size,
                    "tool": row.tool,
                    "median_s": row.timing.median,  # type: ignore[union-attr]
                    "fastest_peer": fastest.tool,
                    "fastest_peer_s": fastest.timing.median,  # type: ignore[union-attr]
                    "ratio": fastest.timing.median / row.timing.median,  # type: ignore[union-attr]
                }
            )
    return summary


def time_per_cell_exponent(
    rows: Sequence[Row], task: str = "field", tool: str = "caplan"
) -> float | None:
    """The exponent ``k`` of the least-squares fit ``time ∝ cells^k`` over the room
    maps of 512² and up (1 means time per cell flat)."""
    points = [
        (row.size**2, row.timing.median)
        for row in rows
        if row.task == task
        and row.tool == tool
        and row.timing
        and row.map.startswith("rooms-")
        and row.size >= 512
    ]
    if len(points) < 2:
        return None
    cells, seconds = np.log([p[0] for p in points]), np.log([p[1] for p in points])
    return float(np.polyfit(cells, seconds, 1)[0])


def machine() -> dict[str, Any]:
    """What the benchmark ran on."""
    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as info:
            for line in info:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    memory = None
    with contextlib.suppress(ValueError, OSError, AttributeError):
        memory = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES") / 2**30
    return {
        "cpu": cpu,
        "cores": os.cpu_count(),
        "memory_gib": None if memory is None else round(memory, 1),
        "system": f"{platform.system()} {platform.release()}",
        "python": platform.python_version(),
        "numpy": np.__version__,
        "caplan": caplan.__version__,
        "peers": {name: _version(name) for name in PEERS},
    }


@dataclass
class Report:
    """Everything a run measured."""

    settings: dict[str, Any]
    installed: list[str]
    missing: list[str]
    rows: list[Row]

    def as_dict(self) -> dict[str, Any]:
        return {
            "machine": machine(),
            "settings": self.settings,
            "peers": {"installed": self.installed, "missing": self.missing},
            "results": [row.as_dict() for row in self.rows],
            "ratios": fastest_peer_ratios(self.rows),
            "field_time_exponent": time_per_cell_exponent(self.rows),
        }


def run_bench(
    sizes: Sequence[int] = DEFAULT_SIZES,
    peers: Sequence[str] = PEERS,
    runs: int | Repeats = 5,
    seed: int = 0,
    tasks: Sequence[str] = TASKS,
    memory: bool = True,
    progress: Callable[[str], None] | None = None,
) -> Report:
    """Run the tasks on the maps with the installed ``peers`` (the missing ones are
    listed in the report, not errors); ``runs`` says how often each is timed."""
    repeats = Repeats.of(runs)
    unknown = [name for name in peers if name not in PEERS]
    if unknown:
        raise ValueError(f"unknown peers {unknown}; the peers are {', '.join(PEERS)}")
    installed, missing = installed_peers(peers)
    rows: list[Row] = []
    say = progress or (lambda _: None)
    maps = bench_maps(sizes, seed) if set(tasks) - {"paper"} else []
    for bench in maps:
        if "field" in tasks:
            say(f"field {bench.name}")
            rows += field_rows(bench, installed, repeats, memory)
        if "route" in tasks:
            say(f"route {bench.name}")
            rows += route_rows(bench, installed, repeats, memory)
        if "ecr" in tasks:
            say(f"ecr {bench.name}")
            rows += ecr_rows(bench, installed, repeats, memory)
    if "paper" in tasks:
        say("paper workload")
        rows += paper_rows(seed, repeats)
    settings = {
        "sizes": list(sizes),
        "runs": repeats.runs,
        "min_seconds": repeats.min_seconds,
        "seed": seed,
        "tasks": list(tasks),
        "peers": list(peers),
    }
    return Report(settings, installed, missing, rows)


# --------------------------------------------------------------------------- command


def _names(value: str, valid: Sequence[str], what: str) -> list[str]:
    if value.strip().lower() == "none":
        return []
    names = [name.strip() for name in value.split(",") if name.strip()]
    bad = [name for name in names if name not in valid]
    if bad:
        raise click.BadParameter(f"unknown {what} {', '.join(bad)}; choose from {', '.join(valid)}")
    return names


def _sizes(value: str) -> list[int]:
    try:
        sizes = [int(part) for part in value.split(",") if part.strip()]
    except ValueError:
        raise click.BadParameter(f"sizes must be comma-separated integers, not {value!r}") from None
    if not sizes or min(sizes) < 8:
        raise click.BadParameter("each size must be at least 8 cells")
    return sizes


def _ms(seconds: float | None) -> str:
    return "" if seconds is None else f"{seconds * 1e3:,.2f}"


@click.command(name="bench")
@click.option(
    "--sizes",
    default=",".join(map(str, DEFAULT_SIZES)),
    show_default=True,
    help="Room map sizes (cells a side), comma-separated; 1024 adds the 20% random map.",
)
@click.option(
    "--peers",
    default=",".join(PEERS),
    show_default=True,
    help="Peers to time, comma-separated, or 'none'; those not installed are listed and skipped.",
)
@click.option(
    "--tasks", default=",".join(TASKS), show_default=True, help="Tasks to run, comma-separated."
)
@click.option(
    "--runs",
    type=click.IntRange(min=1),
    default=5,
    show_default=True,
    help="Timed runs per planner at least (after one warm-up).",
)
@click.option(
    "--min-time",
    type=click.FloatRange(min=0.0),
    default=1.0,
    show_default=True,
    help="Seconds of timed calls per planner at least: fast calls run more often "
    f"(at most {Repeats.max_runs} times).",
)
@click.option("--seed", type=int, default=0, show_default=True, help="Seed of the maps and pairs.")
@click.option(
    "--no-memory",
    is_flag=True,
    help="Skip the peak memory measurement (one call less per planner).",
)
@click.option("--json", "as_json", is_flag=True, help="Print JSON instead of tables.")
def bench(
    sizes: str,
    peers: str,
    tasks: str,
    runs: int,
    min_time: float,
    seed: int,
    no_memory: bool,
    as_json: bool,
) -> None:
    """Time caplan and the installed peer planners on the same seeded maps.

    Tasks: the exact goal-distance field (K_L 1, K_D 1.5), one route between opposite
    corners, the PATHP+D+S pipeline (what ECR costs) and the paper's workload (50 pairs
    x 3 variants on a 100 x 100 room map). Times are medians of at least --runs calls
    and --min-time seconds after a warm-up, reported only when the answers agree; the
    ratio is the fastest peer's median over caplan's. Install the peers with
    `pip install caplan[bench]`.
    """
    from rich.console import Console
    from rich.table import Table

    chosen_sizes = _sizes(sizes)
    chosen_peers = _names(peers, PEERS, "peers")
    chosen_tasks = _names(tasks, TASKS, "tasks")
    stderr = Console(stderr=True, highlight=False)
    missing = installed_peers(chosen_peers)[1]
    if missing:
        stderr.print(f"not installed, skipped: {', '.join(missing)} (pip install caplan[bench])")
    report = run_bench(
        chosen_sizes,
        chosen_peers,
        Repeats(runs=runs, min_seconds=min_time),
        seed,
        chosen_tasks,
        memory=not no_memory,
        progress=lambda what: stderr.print(f"[dim]{what}[/dim]"),
    )
    data = report.as_dict()
    if as_json:
        click.echo(json.dumps(data, indent=2))
        return
    stdout = Console(highlight=False)
    for task in chosen_tasks:
        rows = [row for row in report.rows if row.task == task]
        if not rows:
            continue
        table = Table(title=TASK_TITLES[task])
        for column in ("map", "tool", "median ms", "min-max ms", "peak MB", "agrees"):
            table.add_column(column, justify="right" if " " in column else "left")
        notes = []
        for row in rows:
            timing = row.timing
            spread = "" if timing is None else f"{_ms(timing.min)}-{_ms(timing.max)}"
            peak = "" if timing is None or timing.peak_mb is None else f"{timing.peak_mb:,.1f}"
            mark = {True: "yes", False: "NO", None: "-"}[row.agrees]
            if row.note:
                notes.append(f"{row.map} {row.tool}: {row.note}")
            median = _ms(timing.median if timing else None)
            table.add_row(row.map, row.tool, median, spread, peak, mark)
        stdout.print(table)
        for note in dict.fromkeys(notes):
            stdout.print(f"  [dim]{note}[/dim]")
    ratios = data["ratios"]
    if ratios:
        table = Table(title="caplan against the fastest peer (x faster)")
        for column in ("task", "map", "caplan ms", "fastest peer", "peer ms", "ratio"):
            table.add_column(column)
        for entry in ratios:
            table.add_row(
                entry["task"],
                entry["map"],
                _ms(entry["median_s"]),
                entry["fastest_peer"],
                _ms(entry["fastest_peer_s"]),
                f"{entry['ratio']:.1f}",
            )
        stdout.print(table)
    if data["field_time_exponent"] is not None:
        stdout.print(
            f"field time ~ cells^{data['field_time_exponent']:.2f} (room maps of 512² and up)"
        )


__all__ = [
    "PEERS",
    "TASKS",
    "AgreementError",
    "BenchMap",
    "Repeats",
    "Report",
    "Row",
    "Timing",
    "bench",
    "bench_map",
    "bench_maps",
    "check_field",
    "check_value",
    "ecr_rows",
    "fastest_peer_ratios",
    "field_rows",
    "installed_peers",
    "measure_memory",
    "paper_rows",
    "path_cost",
    "random_map",
    "room_map",
    "route_rows",
    "run_bench",
    "time_calls",
    "time_per_cell_exponent",
]
