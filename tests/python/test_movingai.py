"""External ground truth: the published optimal lengths of the Moving AI benchmarks.

With K_L / K_D = 1 / sqrt(2), no enlargement and no corner cutting (the Moving AI
rules), the exact goal distance of PATHP+D is the optimal octile length, so the
cost of every planned route must reproduce the length published with the scenario.
"""

from __future__ import annotations

import math
import random
import time
import zlib
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import pytest

import caplan
from caplan.io import Scenario, read_movingai_map, read_movingai_scen

RELATIVE_TOLERANCE = 1e-6
#: Scenarios checked per map in the default run, spread over the buckets.
SAMPLE_SIZE = 9
SAMPLE_SEED = 20240611


def plan_scenario(grid: np.ndarray, scenario: Scenario) -> caplan.PlanResult:
    return caplan.plan(
        grid,
        start=scenario.start,
        goal=scenario.goal,
        variant="PATHP+D",
        inflate=0,
        kd=math.sqrt(2),
        corner_cutting=False,
    )


def check_scenario(grid: np.ndarray, scenario: Scenario, number: int) -> str | None:
    """Plan one scenario; return a description of what is wrong, or None."""
    plan = plan_scenario(grid, scenario)
    label = (
        f"scenario #{number} (bucket {scenario.bucket}, start {scenario.start}, "
        f"goal {scenario.goal}, optimal {scenario.optimal_length})"
    )
    if plan.route is None or plan.metrics is None:
        return f"{label}: no route"
    cost = plan.metrics.cost
    if not math.isclose(cost, scenario.optimal_length, rel_tol=RELATIVE_TOLERANCE, abs_tol=1e-9):
        return f"{label}: cost {cost!r}"
    problem = route_problem(grid, plan.route, scenario)
    return f"{label}: {problem}" if problem else None


def route_problem(grid: np.ndarray, route: np.ndarray, scenario: Scenario) -> str | None:
    """Check a route against the Moving AI movement rules, vectorised."""
    if route.dtype != np.int32 or route.ndim != 2 or route.shape[1] != 2:
        return f"route has dtype {route.dtype} and shape {route.shape}"
    if tuple(route[0]) != scenario.start or tuple(route[-1]) != scenario.goal:
        return f"route runs from {tuple(route[0])} to {tuple(route[-1])}"
    x, y = route[:, 0].astype(np.int64), route[:, 1].astype(np.int64)
    if (grid[y, x] != 0).any():
        return "route crosses a blocked cell"
    dx, dy = np.diff(x), np.diff(y)
    if ((np.abs(dx) > 1) | (np.abs(dy) > 1) | ((dx == 0) & (dy == 0))).any():
        return "route is not 8-connected"
    diagonal = (dx != 0) & (dy != 0)
    beside_x = grid[y[:-1], x[:-1] + dx]
    beside_y = grid[y[:-1] + dy, x[:-1]]
    if (diagonal & ((beside_x != 0) | (beside_y != 0))).any():
        return "route cuts a corner"
    return None


def spread_sample(scenarios: Sequence[Scenario], size: int, seed: int) -> list[int]:
    """Indices of `size` scenarios spread evenly over the buckets, seeded."""
    generator = random.Random(seed)
    by_bucket: dict[int, list[int]] = {}
    for index, scenario in enumerate(scenarios):
        by_bucket.setdefault(scenario.bucket, []).append(index)
    buckets = sorted(by_bucket)
    picks = np.linspace(0, len(buckets) - 1, num=min(size, len(buckets))).round().astype(int)
    return sorted(generator.choice(by_bucket[buckets[pick]]) for pick in picks)


def load(map_path: Path) -> tuple[np.ndarray, list[Scenario]]:
    grid = read_movingai_map(map_path)
    scenarios = read_movingai_scen(map_path.with_name(map_path.name + ".scen"))
    assert scenarios, f"{map_path} has no scenarios"
    height, width = grid.shape
    for scenario in scenarios:
        assert (scenario.width, scenario.height) == (width, height)
    return grid, scenarios


def test_sample_spreads_over_buckets() -> None:
    scenarios = [
        Scenario(bucket, "m.map", 4, 4, (0, 0), (1, 1), 1.0)
        for bucket in range(40)
        for _ in range(10)
    ]
    picks = spread_sample(scenarios, SAMPLE_SIZE, seed=1)
    assert len(picks) == SAMPLE_SIZE
    buckets = [scenarios[index].bucket for index in picks]
    assert buckets[0] == 0
    assert buckets[-1] == 39
    assert len(set(buckets)) == SAMPLE_SIZE
    assert picks == spread_sample(scenarios, SAMPLE_SIZE, seed=1)


def test_sample(movingai_map: Path) -> None:
    grid, scenarios = load(movingai_map)
    name = f"{movingai_map.parent.name}/{movingai_map.name}"
    seed = SAMPLE_SEED ^ zlib.crc32(name.encode())
    picks = spread_sample(scenarios, SAMPLE_SIZE, seed)
    assert len(picks) >= min(SAMPLE_SIZE, len({s.bucket for s in scenarios}))
    problems = [check_scenario(grid, scenarios[index], index + 1) for index in picks]
    failed = [problem for problem in problems if problem]
    assert not failed, f"{name}: {len(failed)}/{len(picks)} wrong:\n" + "\n".join(failed)


#: Scenarios planned per call of the parallel batch planner in the slow run.
BATCH = 64


def check_batch(grid: np.ndarray, scenarios: Sequence[Scenario], first: int) -> list[str]:
    """Plan scenarios in parallel in the core (the diffusion stops once the start has
    its GD, which leaves the route unchanged) and describe what is wrong."""
    options = caplan.PlanOptions(
        "PATHP+D", inflate=0, kd=math.sqrt(2), corner_cutting=False, diffusion="stop-at-start"
    )
    pairs = [(scenario.start, scenario.goal) for scenario in scenarios]
    plans = caplan._core.plan_many(grid, pairs, ["PATHP+D"], options)
    problems = []
    for offset, (scenario, plan) in enumerate(zip(scenarios, plans, strict=True)):
        label = f"scenario #{first + offset + 1} (optimal {scenario.optimal_length})"
        if plan["metrics"] is None:
            problems.append(f"{label}: no route")
            continue
        cost = plan["metrics"].cost
        if not math.isclose(
            cost, scenario.optimal_length, rel_tol=RELATIVE_TOLERANCE, abs_tol=1e-9
        ):
            problems.append(f"{label}: cost {cost!r}")
        problem = route_problem(grid, plan["route"], scenario)
        if problem:
            problems.append(f"{label}: {problem}")
    return problems


@pytest.mark.slow
def test_every_scenario(full_movingai_map: Path) -> None:
    grid, scenarios = load(full_movingai_map)
    clock = time.perf_counter()
    failed = []
    for first in range(0, len(scenarios), BATCH):
        failed.extend(check_batch(grid, scenarios[first : first + BATCH], first))
    seconds = time.perf_counter() - clock
    summary = f"{full_movingai_map}: {len(failed)}/{len(scenarios)} wrong in {seconds:.1f} s"
    assert not failed, summary + ":\n" + "\n".join(failed[:20])
