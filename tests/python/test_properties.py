"""Properties on small random maps, against an independent pure-Python Dijkstra."""

from __future__ import annotations

import heapq
import math
from itertools import pairwise

import hypothesis.extra.numpy as hnp
import numpy as np
import pytest
from hypothesis import example, given
from hypothesis import strategies as st

import caplan

TRAVERSABLE = (0, 5, 6)  # free, start, goal (docs/model.md §1)
SHADED = 7
COSTS = [(1.0, 1.5), (1.0, 1.0), (1.0, math.sqrt(2))]
COST_IDS = ["1-1.5", "1-1", "1-sqrt2"]
#: Moore neighbourhood as (dx, dy), sorted: NW, W, SW, N, S, NE, E, SE (docs/model.md §5 tie order).
MOVES = sorted((dx, dy) for dx in (-1, 0, 1) for dy in (-1, 0, 1) if (dx, dy) != (0, 0))
HEADINGS = {(1, 0): 0, (1, -1): 1, (0, -1): 2, (-1, -1): 3, (-1, 0): 4, (-1, 1): 5, (0, 1): 6,
            (1, 1): 7}  # fmt: skip
#: A map indexed [y, x] with (x, y) start and goal.
Scene = tuple[np.ndarray, tuple[int, int], tuple[int, int]]


@st.composite
def scenes(draw: st.DrawFn) -> Scene:
    """A map of 1-20 x 1-20 cells with walls and obstacles, and free start and goal."""
    # sampled_from draws sizes evenly (integers() favours tiny maps).
    height = draw(st.sampled_from(range(1, 21)))
    width = draw(st.sampled_from(range(1, 21)))
    free_share = draw(st.sampled_from([1, 2, 4, 8, 30]))
    blocked = draw(st.sampled_from([[1, 2], [2], [1]]))  # obstacles alone get shaded most
    cells = st.sampled_from([0] * free_share + blocked)
    # No fill value: every cell is drawn on its own, not one value for most of the map.
    grid = draw(hnp.arrays(np.uint8, (height, width), elements=cells, fill=st.nothing()))
    start_index = draw(st.sampled_from(range(height * width)))
    goal_index = draw(st.sampled_from(range(height * width)))
    start = (start_index % width, start_index // width)
    goal = (goal_index % width, goal_index // width)
    grid[start[1], start[0]] = 0
    grid[goal[1], goal[0]] = 0
    return grid, start, goal


#: A map where concave-region shading closes the goal's pocket, so the planner has to
#: drop it (docs/model.md §3): always tried besides the generated maps.
DROPPED_SHADING: Scene = (
    np.array(
        [
            [2, 0, 0, 0, 0, 2, 0],
            [0, 0, 0, 0, 2, 0, 0],
            [0, 2, 0, 2, 2, 0, 0],
            [2, 2, 2, 2, 0, 0, 0],
            [0, 0, 0, 2, 2, 0, 0],
            [0, 0, 2, 0, 0, 0, 0],
        ],
        dtype=np.uint8,
    ),
    (0, 4),
    (5, 1),
)


def allowed(
    traversable: np.ndarray, x: int, y: int, dx: int, dy: int, corner_cutting: bool
) -> bool:
    """Whether the move from (x, y) by (dx, dy) stays on traversable cells."""
    height, width = traversable.shape
    nx, ny = x + dx, y + dy
    if not (0 <= nx < width and 0 <= ny < height) or not traversable[ny, nx]:
        return False
    if dx and dy and not corner_cutting:
        # Both orthogonal cells the move passes must be traversable (outside is wall).
        return bool(traversable[y, nx] and traversable[ny, x])
    return True


def dijkstra(
    traversable: np.ndarray, goal: tuple[int, int], kl: float, kd: float, corner_cutting: bool
) -> np.ndarray:
    """Cheapest cost from every cell to the goal; inf where there is none."""
    height, width = traversable.shape
    cost = [[math.inf] * width for _ in range(height)]
    cost[goal[1]][goal[0]] = 0.0
    queue = [(0.0, goal[0], goal[1])]
    while queue:
        value, x, y = heapq.heappop(queue)
        if value > cost[y][x]:
            continue
        for dx, dy in MOVES:
            if not allowed(traversable, x, y, dx, dy, corner_cutting):
                continue
            candidate = value + (kd if dx and dy else kl)
            if candidate < cost[y + dy][x + dx]:
                cost[y + dy][x + dx] = candidate
                heapq.heappush(queue, (candidate, x + dx, y + dy))
    return np.array(cost, dtype=np.float64).reshape(height, width)


def reference_route(
    traversable: np.ndarray,
    distance: np.ndarray,
    start: tuple[int, int],
    goal: tuple[int, int],
    kl: float,
    kd: float,
    corner_cutting: bool,
) -> list[tuple[int, int]]:
    """docs/model.md §5 descent, exact mode: cheapest-path neighbours, lowest GD, nearest, order."""
    route = [start]
    x, y = start
    while (x, y) != goal:
        candidates = []
        for order, (dx, dy) in enumerate(MOVES):
            if not allowed(traversable, x, y, dx, dy, corner_cutting):
                continue
            value = distance[y + dy, x + dx]
            if value + (kd if dx and dy else kl) == distance[y, x]:
                squared = (x + dx - goal[0]) ** 2 + (y + dy - goal[1]) ** 2
                candidates.append((value, squared, order, x + dx, y + dy))
        assert candidates, f"no descent from {(x, y)}"
        _, _, _, x, y = min(candidates)
        route.append((x, y))
        assert len(route) <= distance.size
    return route


def check_route(
    plan: caplan.PlanResult,
    traversable: np.ndarray,
    start: tuple[int, int],
    goal: tuple[int, int],
    kl: float,
    kd: float,
    corner_cutting: bool,
) -> float:
    """Check a route's shape, moves and metrics; return its cost under K_L / K_D."""
    route = plan.route
    assert route is not None
    assert route.dtype == np.int32
    assert route.ndim == 2
    assert route.shape[1] == 2
    assert tuple(route[0].tolist()) == start
    assert tuple(route[-1].tolist()) == goal
    points = [tuple(point) for point in route.tolist()]
    for x, y in points:
        assert traversable[y, x], f"route crosses {(x, y)}, state {plan.lattice[y, x]}"
    moves = [(bx - ax, by - ay) for (ax, ay), (bx, by) in pairwise(points)]
    for (x, y), (dx, dy) in zip(points[:-1], moves, strict=True):
        assert max(abs(dx), abs(dy)) == 1, "route is not 8-connected"
        assert allowed(traversable, x, y, dx, dy, corner_cutting), f"move {(dx, dy)} at {(x, y)}"
    cost = sum(kd if dx and dy else kl for dx, dy in moves)

    metrics = plan.metrics
    assert metrics is not None
    diagonal = sum(1 for dx, dy in moves if dx and dy)
    assert metrics.moves == len(route) - 1
    assert metrics.lateral + metrics.diagonal == metrics.moves
    assert metrics.diagonal == diagonal
    assert metrics.distance == metrics.lateral + 1.5 * metrics.diagonal
    assert metrics.length == pytest.approx(metrics.lateral + math.sqrt(2) * metrics.diagonal)
    assert metrics.cost == pytest.approx(cost, rel=1e-12)

    headings = [HEADINGS[move] for move in moves]
    changes = [min((b - a) % 8, (a - b) % 8) for a, b in pairwise(headings)]
    assert metrics.rotations == sum(1 for change in changes if change)
    assert metrics.turning_deg == pytest.approx(45.0 * sum(changes))
    return cost


def plan_scene(
    scene: Scene, variant: str, kl: float, kd: float, corner_cutting: bool, literal: bool = False
) -> caplan.PlanResult:
    grid, start, goal = scene
    return caplan.plan(
        grid,
        start=start,
        goal=goal,
        variant=variant,
        inflate=0,
        kl=kl,
        kd=kd,
        corner_cutting=corner_cutting,
        diffusion="literal" if literal else "exact",
    )


@pytest.mark.parametrize(("kl", "kd"), COSTS, ids=COST_IDS)
@pytest.mark.parametrize("corner_cutting", [True, False], ids=["cut", "no-cut"])
@pytest.mark.parametrize("variant", caplan.VARIANTS)
@given(scene=scenes())
@example(scene=DROPPED_SHADING)
def test_exact_matches_dijkstra(
    scene: Scene,
    variant: str,
    corner_cutting: bool,
    kl: float,
    kd: float,
) -> None:
    grid, start, goal = scene
    plan = plan_scene(scene, variant, kl, kd, corner_cutting)
    lattice = plan.lattice
    assert lattice.shape == grid.shape
    if start != goal:
        assert lattice[start[1], start[0]] == 5
        assert lattice[goal[1], goal[0]] == 6
    else:
        assert lattice[start[1], start[0]] in (5, 6)
    traversable = np.isin(lattice, TRAVERSABLE)
    if variant == "PATHP+D+S" and not plan.shading_dropped:
        # Only free cells may become shaded; nothing else changes without enlargement.
        assert not (traversable & (grid != 0)).any()
        assert (lattice[(grid == 0) & ~traversable] == SHADED).all()
    else:
        np.testing.assert_array_equal(traversable, grid == 0)
        assert not (lattice == SHADED).any()
    if variant == "PATHP":
        assert not (lattice == 1).any(), "PATHP merges walls into obstacles"

    expected = dijkstra(traversable, goal, kl, kd, corner_cutting)
    distance = plan.goal_distance
    assert distance.dtype == np.float64
    assert distance.shape == grid.shape
    if kd == math.sqrt(2):
        np.testing.assert_allclose(distance, expected, rtol=1e-12, atol=0)
    else:
        np.testing.assert_array_equal(distance, expected)

    if math.isinf(expected[start[1], start[0]]):
        assert plan.route is None
        assert plan.metrics is None
        return
    cost = check_route(plan, traversable, start, goal, kl, kd, corner_cutting)
    assert cost == pytest.approx(distance[start[1], start[0]], rel=1e-12)
    values = [distance[y, x] for x, y in plan.route.tolist()]
    assert all(a > b for a, b in pairwise(values)), "GD must fall along the route"
    if kd != math.sqrt(2):
        expected_route = reference_route(traversable, distance, start, goal, kl, kd, corner_cutting)
        assert [tuple(point) for point in plan.route.tolist()] == expected_route


@pytest.mark.parametrize("corner_cutting", [True, False], ids=["cut", "no-cut"])
@given(scene=scenes())
@example(scene=DROPPED_SHADING)
def test_shading_keeps_reachability(scene: Scene, corner_cutting: bool) -> None:
    plain = plan_scene(scene, "PATHP+D", 1.0, 1.5, corner_cutting)
    shaded = plan_scene(scene, "PATHP+D+S", 1.0, 1.5, corner_cutting)
    assert (plain.route is None) == (shaded.route is None)
    assert plain.shading_dropped is False
    if scene is DROPPED_SHADING and corner_cutting:
        assert shaded.shading_dropped is True  # without corner cutting there is no route
    if shaded.shading_dropped:
        np.testing.assert_array_equal(shaded.lattice, plain.lattice)
        np.testing.assert_array_equal(shaded.route, plain.route)


@pytest.mark.parametrize(("kl", "kd"), COSTS, ids=COST_IDS)
@pytest.mark.parametrize("corner_cutting", [True, False], ids=["cut", "no-cut"])
@given(scene=scenes())
def test_literal_routes_are_valid(
    scene: Scene,
    corner_cutting: bool,
    kl: float,
    kd: float,
) -> None:
    grid, start, goal = scene
    plan = plan_scene(scene, "PATHP+D", kl, kd, corner_cutting, literal=True)
    traversable = np.isin(plan.lattice, TRAVERSABLE)
    np.testing.assert_array_equal(traversable, grid == 0)
    exact = dijkstra(traversable, goal, kl, kd, corner_cutting)
    distance = plan.goal_distance
    assert distance[goal[1], goal[0]] == 0.0
    assert np.isinf(distance[np.isinf(exact)]).all(), "a GD where no path exists"
    known = np.isfinite(distance)
    # Every literal value is the cost of some path, so never below the exact one.
    assert (distance[known] >= exact[known] - 1e-9).all()
    if math.isinf(exact[start[1], start[0]]):
        assert plan.route is None
        assert plan.metrics is None
        return
    cost = check_route(plan, traversable, start, goal, kl, kd, corner_cutting)
    assert cost >= exact[start[1], start[0]] - 1e-9
    values = [distance[y, x] for x, y in plan.route.tolist()]
    assert all(a > b for a, b in pairwise(values)), "GD must fall along the route"
