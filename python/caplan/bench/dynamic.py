"""The dynamic task: a robot walks its route on a room map while blocks appear and
vanish near it, and each event (the change and the new route) is timed for
:class:`caplan.Planner`, :class:`caplan.DStarLite` and :func:`caplan.plan` from scratch.

The stream of events is seeded and the same for every planner: every
:data:`EVENT_MOVES` moves, a square block of 1 × 1 to :data:`MAX_BLOCK` × :data:`MAX_BLOCK`
cells appears within :data:`EVENT_RADIUS` cells of the robot (on free map cells, never
the robot's nor the goal's), or one that appeared vanishes. The robot walks the route
planned after the last event; at the goal it starts again from its first cell. Every
planner's route cost is checked equal to the from-scratch plan's at every event before
any time is reported.
"""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

import caplan
from caplan.bench.checks import AgreementError
from caplan.bench.maps import FREE, OBSTACLE, BenchMap, Point
from caplan.bench.report import Row
from caplan.bench.timing import Repeats, Timing

#: Events of a stream.
EVENTS = 200
#: Moves the robot walks between two events.
EVENT_MOVES = 5
#: How far from the robot a block appears (cells, Chebyshev).
EVENT_RADIUS = 20
#: The largest block side.
MAX_BLOCK = 7


@dataclass(frozen=True)
class Event:
    """One change: ``cells`` (an ``(N, 2)`` array of ``(x, y)``) set to ``value``, then
    a route from ``start``, the robot's cell; ``cost`` is the route's cost (``None``
    without a route)."""

    start: Point
    cells: np.ndarray
    value: int
    cost: float | None
    #: Whether the robot stood on a cell the goal-only lattice blocks (an obstacle
    #: came close), so the planner pinned it for the plan.
    pinned: bool = False


def _walk(route: np.ndarray | None, moves: int) -> Point | None:
    """The cell ``moves`` moves along ``route``, or ``None`` once at its end."""
    if route is None:
        return None
    if len(route) <= moves:
        return None
    x, y = route[moves]
    return int(x), int(y)


def event_stream(bench: BenchMap, seed: int, count: int = EVENTS) -> list[Event]:
    """The seeded events on ``bench``'s room map, the robot going from its route
    start to its target; the costs are those of a :class:`caplan.Planner`, which the
    timed runs check against :func:`caplan.plan` from scratch."""
    rng = np.random.default_rng(seed)
    grid = bench.grid.copy()
    goal, home = bench.target, bench.start
    planner = caplan.Planner(grid, goal, inflate=bench.inflate)
    robot = home
    route = planner.route(robot).route
    present: list[np.ndarray] = []
    covered = np.zeros(grid.shape, np.int32)
    events = []
    height, width = grid.shape
    while len(events) < count:
        walked = _walk(route, EVENT_MOVES)
        if walked is None and route is not None:
            walked = home
        robot = walked if walked is not None else robot
        if present and rng.random() < 0.5:
            cells = present.pop(int(rng.integers(len(present))))
            covered[cells[:, 1], cells[:, 0]] -= 1
            # Cells another present block covers stay blocked.
            cells = cells[covered[cells[:, 1], cells[:, 0]] == 0]
            value = FREE
        else:
            side = int(rng.integers(1, MAX_BLOCK + 1))
            x0 = robot[0] + int(rng.integers(-EVENT_RADIUS, EVENT_RADIUS - side + 2))
            y0 = robot[1] + int(rng.integers(-EVENT_RADIUS, EVENT_RADIUS - side + 2))
            xs, ys = np.meshgrid(
                np.arange(max(x0, 0), min(x0 + side, width)),
                np.arange(max(y0, 0), min(y0 + side, height)),
            )
            cells = np.stack([xs.ravel(), ys.ravel()], axis=1)
            keep = bench.grid[cells[:, 1], cells[:, 0]] == FREE
            for point in (robot, goal):
                keep &= ~((cells[:, 0] == point[0]) & (cells[:, 1] == point[1]))
            cells = cells[keep]
            if len(cells) == 0:
                continue
            present.append(cells)
            covered[cells[:, 1], cells[:, 0]] += 1
            value = OBSTACLE
        planner.set_cells(cells, value)
        grid[cells[:, 1], cells[:, 0]] = value
        found = planner.route(robot)
        cost = None if found.metrics is None else found.metrics.cost
        pinned = "pinned" in planner.last_update["plan"]["reason"]
        events.append(Event(robot, cells.astype(np.int64), value, cost, pinned))
        route = found.route
    return events


def _planner(grid: np.ndarray, goal: Point, inflate: int, call: str) -> Callable[[Event], Any]:
    """A :class:`caplan.Planner` answering each event with its ``call`` (``route`` or
    ``plan``)."""
    planner = caplan.Planner(grid, goal, inflate=inflate)
    answer = getattr(planner, call)

    def event(step: Event) -> float | None:
        planner.set_cells(step.cells, step.value)
        metrics = answer(step.start).metrics
        return None if metrics is None else metrics.cost

    return event


def _d_star_lite(grid: np.ndarray, goal: Point, inflate: int, start: Point) -> Callable:
    search = caplan.DStarLite(grid, goal, inflate=inflate)
    # The first search runs before the stream, as a robot's planner would at start-up.
    search.route(start)

    def event(step: Event) -> float | None:
        search.set_cells(step.cells, step.value)
        metrics = search.route(step.start).metrics
        return None if metrics is None else metrics.cost

    return event


def _from_scratch(grid: np.ndarray, goal: Point, inflate: int) -> Callable[[Event], Any]:
    current = grid.copy()

    def event(step: Event) -> float | None:
        current[step.cells[:, 1], step.cells[:, 0]] = step.value
        metrics = caplan.plan(current, step.start, goal, inflate=inflate).metrics
        return None if metrics is None else metrics.cost

    return event


#: The planners timed: tool name, how it is made, and a note for the report.
PLANNERS: tuple[tuple[str, str, str], ...] = (
    ("Planner.route", "route", "caplan.Planner: set_cells, then route (route and metrics)"),
    ("Planner.plan", "plan", "caplan.Planner: set_cells, then plan (a PlanResult, field copied)"),
    ("D* Lite", "dstar", "caplan.DStarLite: set_cells, then route"),
    ("from scratch", "scratch", "caplan.plan on the changed map"),
)


def _make(kind: str, bench: BenchMap) -> Callable[[Event], float | None]:
    grid, goal, inflate = bench.grid, bench.target, bench.inflate
    if kind in ("route", "plan"):
        return _planner(grid, goal, inflate, kind)
    if kind == "dstar":
        return _d_star_lite(grid, goal, inflate, bench.start)
    return _from_scratch(grid, goal, inflate)


def _replay(kind: str, bench: BenchMap, events: Sequence[Event]) -> list[float]:
    """Seconds of each event for one planner, its costs checked at every event."""
    event = _make(kind, bench)
    seconds = []
    for index, step in enumerate(events):
        clock = time.perf_counter()
        cost = event(step)
        seconds.append(time.perf_counter() - clock)
        same = cost == step.cost or (
            cost is not None and step.cost is not None and abs(cost - step.cost) <= 1e-9 * cost
        )
        if not same:
            raise AgreementError(
                f"{kind} on {bench.name}, event {index}: route cost {cost}, expected {step.cost}"
            )
    return seconds


def dynamic_rows(
    bench: BenchMap, seed: int, runs: int | Repeats, events: int = EVENTS
) -> list[Row]:
    """The dynamic task on ``bench``: one row per planner, its time per event (the
    median over ``runs`` replays of each event, then the median, mean, extremes and
    90th percentile over the events), after every cost agreed."""
    repeats = Repeats.of(runs).runs
    stream = event_stream(bench, seed, events)
    per_event: dict[str, list[float]] = {}
    for _, kind, _ in PLANNERS:
        replays = [_replay(kind, bench, stream) for _ in range(max(1, repeats))]
        per_event[kind] = [statistics.median(times) for times in zip(*replays, strict=True)]
    grid_field_bytes = 8 * bench.grid.size
    planner = caplan.Planner(bench.grid, bench.target, inflate=bench.inflate)
    scratch = statistics.median(per_event["scratch"])
    dstar = statistics.median(per_event["dstar"])
    dstar_mean = statistics.fmean(per_event["dstar"])
    rows = []
    counts = {
        "events": len(stream),
        "appeared": sum(step.value == OBSTACLE for step in stream),
        "no_route": sum(step.cost is None for step in stream),
        "start_pinned": sum(step.pinned for step in stream),
    }
    for tool, kind, note in PLANNERS:
        times = per_event[kind]
        median = statistics.median(times)
        extra = {
            **counts,
            "p90_s": float(np.percentile(times, 90)),
            "mean_s": statistics.fmean(times),
            "times_faster_than_scratch": scratch / median,
            "times_faster_than_d_star_lite": dstar / median,
            # A stream's total time: D* Lite's rare long repairs weigh here.
            "mean_times_faster_than_d_star_lite": dstar_mean / statistics.fmean(times),
        }
        if kind in ("route", "plan"):
            extra["memory_over_field"] = planner.nbytes / grid_field_bytes
        rows.append(
            Row(
                "dynamic",
                bench.name,
                bench.size,
                tool,
                Timing(tuple(times)),
                agrees=True,
                note=f"{note}; every route's cost = caplan.plan's",
                extra=extra,
            )
        )
    return rows
