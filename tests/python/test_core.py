"""The boundary of ``caplan.plan``: input checks, dtypes, layouts and the result's shape."""

from __future__ import annotations

import math

import numpy as np
import pytest

import caplan

METRIC_FIELDS = (
    "distance", "cost", "length", "moves", "lateral", "diagonal", "rotations", "turning_deg"
)  # fmt: skip
PHASES = {"enlarge", "shade", "diffuse", "route"}


def grid_from(text: str) -> np.ndarray:
    """A map from ASCII rows: ``.`` free, ``W`` wall, ``#`` obstacle; indexed ``[y, x]``."""
    codes = {".": 0, "W": 1, "#": 2}
    rows = [row.strip() for row in text.strip().splitlines()]
    return np.array([[codes[cell] for cell in row] for row in rows], dtype=np.uint8)


ROOM = grid_from(
    """
    WWWWWWWWWWWWWWWWWWWW
    W..................W
    W..................W
    W..................W
    W.....##...........W
    W.....##.......#...W
    W..............#...W
    W.........######...W
    W..................W
    W..................W
    W..................W
    WWWWWWWWWWWWWWWWWWWW
    """
)
ROOM_START = (2, 2)  # (x, y)
ROOM_GOAL = (17, 9)


def assert_same_plan(actual: caplan.PlanResult, expected: caplan.PlanResult) -> None:
    if expected.route is None:
        assert actual.route is None
        assert actual.metrics is None
    else:
        assert actual.route is not None
        np.testing.assert_array_equal(actual.route, expected.route)
        for field in METRIC_FIELDS:
            assert getattr(actual.metrics, field) == getattr(expected.metrics, field), field
    np.testing.assert_array_equal(actual.goal_distance, expected.goal_distance)
    np.testing.assert_array_equal(actual.lattice, expected.lattice)
    assert actual.shading_dropped == expected.shading_dropped
    assert actual.steps == expected.steps


# --- errors -------------------------------------------------------------------------------


def test_error_classes() -> None:
    assert issubclass(caplan.CaplanError, Exception)
    for error in (caplan.InvalidMapError, caplan.EndpointError):
        assert issubclass(error, caplan.CaplanError)
        assert issubclass(error, ValueError)
    assert caplan.InvalidMapError is not caplan.EndpointError


@pytest.mark.parametrize(
    ("start", "goal", "endpoint"),
    [
        ((-1, 0), (2, 2), "start"),
        ((0, -1), (2, 2), "start"),
        ((20, 1), (2, 2), "start"),  # x == width
        ((1, 12), (2, 2), "start"),  # y == height
        ((10**12, 1), (2, 2), "start"),
        ((2, 2), (-1, -1), "goal"),
        ((2, 2), (20, 11), "goal"),
        ((2, 2), (19, 12), "goal"),
        ((2, 2), (11, 15), "goal"),  # outside as (x, y), inside if read as [y, x]
    ],
)
def test_endpoint_outside(start: tuple[int, int], goal: tuple[int, int], endpoint: str) -> None:
    with pytest.raises(caplan.EndpointError, match=endpoint):
        caplan.plan(ROOM, start=start, goal=goal)


@pytest.mark.parametrize(
    ("start", "goal", "endpoint"),
    [
        ((0, 0), (2, 2), "start"),  # wall
        ((6, 4), (2, 2), "start"),  # obstacle
        ((2, 2), (19, 4), "goal"),  # wall
        ((2, 2), (15, 5), "goal"),  # obstacle
    ],
)
@pytest.mark.parametrize("variant", caplan.VARIANTS)
def test_endpoint_blocked(
    start: tuple[int, int], goal: tuple[int, int], endpoint: str, variant: str
) -> None:
    with pytest.raises(caplan.EndpointError, match=endpoint):
        caplan.plan(ROOM, start=start, goal=goal, variant=variant)


def test_endpoint_on_enlarged_cell_is_fine() -> None:
    # (5, 4) is next to an obstacle: the start is written before enlargement, so it stays.
    plan = caplan.plan(ROOM, start=(5, 4), goal=ROOM_GOAL, inflate=1)
    assert plan.lattice[4, 5] == 5
    assert plan.lattice[ROOM_GOAL[1], ROOM_GOAL[0]] == 6
    assert plan.route is not None


@pytest.mark.parametrize(
    "grid",
    [
        np.zeros(5, np.uint8),
        np.zeros((2, 2, 2), np.uint8),
        np.array(0, np.uint8),
    ],
    ids=["1-d", "3-d", "0-d"],
)
def test_grid_not_2d(grid: np.ndarray) -> None:
    with pytest.raises(caplan.InvalidMapError):
        caplan.plan(grid, start=(0, 0), goal=(0, 0))


@pytest.mark.parametrize("shape", [(0, 0), (0, 5), (5, 0)])
def test_grid_empty(shape: tuple[int, int]) -> None:
    with pytest.raises(caplan.InvalidMapError):
        caplan.plan(np.zeros(shape, np.uint8), start=(0, 0), goal=(0, 0))


@pytest.mark.parametrize(
    ("dtype", "value"),
    [
        (np.uint8, 3),
        (np.uint8, 7),
        (np.uint8, 255),
        (np.int8, -1),
        (np.int16, -1),
        (np.int64, -1),
        (np.int64, -256),  # -256 is 0 modulo 256
        (np.int16, 257),  # 257 is 1 modulo 256
        (np.int32, 258),  # 258 is 2 modulo 256
        (np.int64, 256),  # 256 is 0 modulo 256
        (np.uint16, 513),
        (np.uint64, 2**63),
        (np.int64, 2**40),
    ],
)
def test_grid_bad_value(dtype: type, value: int) -> None:
    grid = np.zeros((3, 4), dtype)
    grid[1, 2] = value
    with pytest.raises(caplan.InvalidMapError):
        caplan.plan(grid, start=(0, 0), goal=(3, 2))


def test_grid_bad_value_names_the_cell() -> None:
    grid = np.zeros((3, 4), np.uint8)
    grid[1, 2] = 9
    with pytest.raises(caplan.InvalidMapError, match="9"):
        caplan.plan(grid, start=(0, 0), goal=(3, 2))


@pytest.mark.parametrize(
    "dtype", [np.float16, np.float32, np.float64, np.complex64, np.complex128, object]
)
def test_grid_wrong_dtype(dtype: type) -> None:
    grid = np.zeros((3, 4), dtype)
    with pytest.raises(TypeError):
        caplan.plan(grid, start=(0, 0), goal=(3, 2))


def test_unknown_variant_names_the_valid_ones() -> None:
    with pytest.raises(ValueError, match="fast") as caught:
        caplan.plan(ROOM, start=ROOM_START, goal=ROOM_GOAL, variant="fast")
    message = str(caught.value)
    for variant in caplan.VARIANTS:
        assert variant in message


@pytest.mark.parametrize("variant", ["", "PATHP+S", "pathp+", "d+s"])
def test_unknown_variant_is_value_error(variant: str) -> None:
    with pytest.raises(ValueError, match="PATHP\\+D\\+S"):
        caplan.plan(ROOM, start=ROOM_START, goal=ROOM_GOAL, variant=variant)


@pytest.mark.parametrize(("kl", "kd"), [(0.0, 1.5), (1.0, -1.0), (math.nan, 1.5), (1.0, math.inf)])
def test_bad_costs_are_value_errors(kl: float, kd: float) -> None:
    with pytest.raises(ValueError):
        caplan.plan(ROOM, start=ROOM_START, goal=ROOM_GOAL, kl=kl, kd=kd)


# --- dtypes and layouts -------------------------------------------------------------------


@pytest.mark.parametrize(
    "dtype",
    [np.int8, np.int16, np.int32, np.int64, np.uint16, np.uint32, np.uint64, np.intp],
)
@pytest.mark.parametrize("variant", caplan.VARIANTS)
def test_integer_dtypes_match_uint8(dtype: type, variant: str) -> None:
    expected = caplan.plan(ROOM, start=ROOM_START, goal=ROOM_GOAL, variant=variant)
    actual = caplan.plan(ROOM.astype(dtype), start=ROOM_START, goal=ROOM_GOAL, variant=variant)
    assert_same_plan(actual, expected)


def test_bool_grid_matches_uint8() -> None:
    walls = ROOM == 1
    expected = caplan.plan(walls.astype(np.uint8), start=ROOM_START, goal=ROOM_GOAL)
    actual = caplan.plan(walls, start=ROOM_START, goal=ROOM_GOAL)
    assert_same_plan(actual, expected)
    assert actual.route is not None


def test_grid_is_not_modified() -> None:
    grid = ROOM.copy()
    caplan.plan(grid, start=ROOM_START, goal=ROOM_GOAL, variant="PATHP+D+S")
    np.testing.assert_array_equal(grid, ROOM)


def test_read_only_grid() -> None:
    grid = ROOM.copy()
    grid.flags.writeable = False
    expected = caplan.plan(ROOM, start=ROOM_START, goal=ROOM_GOAL)
    assert_same_plan(caplan.plan(grid, start=ROOM_START, goal=ROOM_GOAL), expected)


BIG = np.pad(ROOM, ((3, 5), (2, 7)), constant_values=0)


@pytest.mark.parametrize(
    "view",
    [
        lambda grid: grid[::2, ::3],
        lambda grid: grid[1::2, :],
        lambda grid: grid[:, ::2],
        lambda grid: grid[::-1, ::-1],
        lambda grid: grid.T,
        lambda grid: np.asfortranarray(grid),
        lambda grid: grid[2:-3, 1:-4],
        lambda grid: np.broadcast_to(grid[:1], (6, grid.shape[1])),
        lambda grid: grid.astype(np.int32).T[::2],
    ],
    ids=["step-2-3", "odd-rows", "step-columns", "reversed", "transpose", "fortran", "window",
         "broadcast", "int32-transpose"],
)  # fmt: skip
def test_non_contiguous_matches_copy(view) -> None:
    grid = view(BIG)
    copy = np.ascontiguousarray(grid)
    free = np.argwhere(copy == 0)
    start = (int(free[0][1]), int(free[0][0]))
    goal = (int(free[-1][1]), int(free[-1][0]))
    for variant in caplan.VARIANTS:
        expected = caplan.plan(copy, start=start, goal=goal, variant=variant)
        actual = caplan.plan(grid, start=start, goal=goal, variant=variant)
        assert_same_plan(actual, expected)


def test_numpy_integer_points() -> None:
    expected = caplan.plan(ROOM, start=ROOM_START, goal=ROOM_GOAL)
    start = tuple(np.int64(value) for value in ROOM_START)
    goal = tuple(np.int32(value) for value in ROOM_GOAL)
    assert_same_plan(caplan.plan(ROOM, start=start, goal=goal), expected)


# --- special cases ------------------------------------------------------------------------


@pytest.mark.parametrize("variant", caplan.VARIANTS)
@pytest.mark.parametrize("literal", [False, True])
def test_one_cell_map(variant: str, literal: bool) -> None:
    plan = caplan.plan(
        np.zeros((1, 1), np.uint8),
        start=(0, 0),
        goal=(0, 0),
        variant=variant,
        diffusion="literal" if literal else "exact",
    )
    assert plan.route is not None
    np.testing.assert_array_equal(plan.route, np.array([[0, 0]], np.int32))
    assert_zero_metrics(plan.metrics)
    np.testing.assert_array_equal(plan.goal_distance, np.zeros((1, 1)))
    assert plan.lattice.shape == (1, 1)
    assert plan.lattice[0, 0] in (5, 6)
    assert plan.shading_dropped is False


def assert_zero_metrics(metrics: object) -> None:
    assert metrics is not None
    for field in METRIC_FIELDS:
        assert getattr(metrics, field) == 0, field


@pytest.mark.parametrize("variant", caplan.VARIANTS)
def test_start_equals_goal(variant: str) -> None:
    plan = caplan.plan(ROOM, start=(5, 4), goal=(5, 4), variant=variant)
    assert plan.route is not None
    np.testing.assert_array_equal(plan.route, np.array([[5, 4]], np.int32))
    assert plan.route.dtype == np.int32
    assert plan.route.shape == (1, 2)
    assert_zero_metrics(plan.metrics)
    assert plan.goal_distance[4, 5] == 0.0


@pytest.mark.parametrize("variant", caplan.VARIANTS)
@pytest.mark.parametrize("literal", [False, True])
def test_no_route_is_a_result(variant: str, literal: bool) -> None:
    grid = grid_from(
        """
        ........
        ...WWW..
        ...W.W..
        ...WWW..
        """
    )
    diffusion = "literal" if literal else "exact"
    plan = caplan.plan(grid, start=(0, 0), goal=(4, 2), variant=variant, diffusion=diffusion)
    assert plan.route is None
    assert plan.metrics is None
    assert plan.goal_distance[0, 0] == math.inf
    assert plan.goal_distance[2, 4] == 0.0
    assert plan.lattice[0, 0] == 5
    assert plan.lattice[2, 4] == 6


def test_no_route_across_a_wall_line() -> None:
    grid = np.zeros((5, 9), np.uint8)
    grid[:, 4] = 2
    plan = caplan.plan(grid, start=(0, 2), goal=(8, 2), inflate=0)
    assert plan.route is None
    assert plan.metrics is None
    assert np.isinf(plan.goal_distance[:, :5]).all()
    assert np.isfinite(plan.goal_distance[:, 5:]).all()


def test_shading_dropped() -> None:
    # ECR closes the gap next to the goal at (5, 1); PATHP+D still reaches it (docs/model.md §3).
    grid = grid_from(
        """
        #....#.
        ....#..
        .#.##..
        ####...
        ...##..
        ..#....
        """
    )
    shaded = caplan.plan(grid, start=(0, 4), goal=(5, 1), variant="PATHP+D+S", inflate=0)
    plain = caplan.plan(grid, start=(0, 4), goal=(5, 1), variant="PATHP+D", inflate=0)
    assert shaded.shading_dropped is True
    assert plain.shading_dropped is False
    assert shaded.route is not None
    np.testing.assert_array_equal(shaded.route, plain.route)
    np.testing.assert_array_equal(shaded.lattice, plain.lattice)


# --- variants -----------------------------------------------------------------------------


def test_variants() -> None:
    assert caplan.VARIANTS == ("PATHP", "PATHP+D", "PATHP+D+S")
    assert type(caplan.VARIANTS) is tuple


@pytest.mark.parametrize(
    ("alias", "variant"),
    [
        ("pathp", "PATHP"),
        ("d", "PATHP+D"),
        ("pathp+d", "PATHP+D"),
        ("ds", "PATHP+D+S"),
        ("pathp+d+s", "PATHP+D+S"),
        ("PATHP", "PATHP"),
        ("PATHP+D", "PATHP+D"),
        ("PATHP+D+S", "PATHP+D+S"),
    ],
)
def test_variant_aliases(alias: str, variant: str) -> None:
    expected = caplan.plan(ROOM, start=ROOM_START, goal=ROOM_GOAL, variant=variant)
    actual = caplan.plan(ROOM, start=ROOM_START, goal=ROOM_GOAL, variant=alias)
    assert_same_plan(actual, expected)


def test_variants_differ_in_costs() -> None:
    grid = np.zeros((4, 6), np.uint8)
    pathp = caplan.plan(grid, start=(0, 0), goal=(5, 3), variant="PATHP", inflate=0)
    pathp_d = caplan.plan(grid, start=(0, 0), goal=(5, 3), variant="PATHP+D", inflate=0)
    assert pathp.metrics.cost == 5.0  # 1 / 1: max(dx, dy)
    assert pathp_d.metrics.cost == 2.0 + 1.5 * 3  # 1 / 1.5: 2 lateral, 3 diagonal
    override = caplan.plan(
        grid, start=(0, 0), goal=(5, 3), variant="PATHP", kl=1, kd=1.5, inflate=0
    )
    assert override.metrics.cost == pathp_d.metrics.cost


def test_default_variant_is_pathp_d_s() -> None:
    expected = caplan.plan(ROOM, start=ROOM_START, goal=ROOM_GOAL, variant="PATHP+D+S")
    assert_same_plan(caplan.plan(ROOM, start=ROOM_START, goal=ROOM_GOAL), expected)


# --- the result ---------------------------------------------------------------------------


@pytest.mark.parametrize("variant", caplan.VARIANTS)
def test_result_arrays(variant: str) -> None:
    plan = caplan.plan(ROOM, start=ROOM_START, goal=ROOM_GOAL, variant=variant)
    height, width = ROOM.shape

    route = plan.route
    assert isinstance(route, np.ndarray)
    assert route.dtype == np.int32
    assert route.ndim == 2
    assert route.shape[1] == 2
    assert tuple(route[0]) == ROOM_START  # (x, y), start first
    assert tuple(route[-1]) == ROOM_GOAL  # goal last
    assert len(route) == plan.metrics.moves + 1

    distance = plan.goal_distance
    assert isinstance(distance, np.ndarray)
    assert distance.dtype == np.float64
    assert distance.shape == (height, width)  # [y, x]
    assert distance[ROOM_GOAL[1], ROOM_GOAL[0]] == 0.0
    assert np.isinf(distance[ROOM == 1]).all()
    assert np.isinf(distance[ROOM == 2]).all()
    assert (distance[np.isfinite(distance)] >= 0).all()

    lattice = plan.lattice
    assert isinstance(lattice, np.ndarray)
    assert lattice.dtype == np.uint8
    assert lattice.shape == (height, width)
    assert lattice.max() <= 7
    assert lattice[ROOM_START[1], ROOM_START[0]] == 5
    assert lattice[ROOM_GOAL[1], ROOM_GOAL[0]] == 6
    assert np.count_nonzero(lattice == 5) == 1
    assert np.count_nonzero(lattice == 6) == 1
    blocked = ~np.isin(lattice, (0, 5, 6))
    assert np.isinf(distance[blocked]).all(), "only traversable cells get a GD"

    assert type(plan.shading_dropped) is bool


def test_result_arrays_are_independent() -> None:
    first = caplan.plan(ROOM, start=ROOM_START, goal=ROOM_GOAL)
    second = caplan.plan(ROOM, start=ROOM_START, goal=ROOM_GOAL)
    first.route[:] = 0
    first.goal_distance[:] = 0
    first.lattice[:] = 0
    assert tuple(second.route[0]) == ROOM_START
    assert second.lattice[ROOM_START[1], ROOM_START[0]] == 5


def test_lattice_codes_inflate() -> None:
    # PATHP+D keeps walls and obstacles apart: walls grow virtual walls (3), obstacles
    # virtual obstacles (4); PATHP grows both as virtual obstacles.
    plan = caplan.plan(ROOM, start=ROOM_START, goal=ROOM_GOAL, variant="PATHP+D", inflate=1)
    assert plan.lattice[1, 10] == 3  # next to the top wall
    assert plan.lattice[3, 6] == 4  # next to an obstacle
    assert plan.lattice[0, 0] == 1
    assert plan.lattice[4, 6] == 2
    assert plan.lattice[2, 2] == 5
    assert plan.lattice[9, 17] == 6
    assert set(np.unique(plan.lattice).tolist()) == {0, 1, 2, 3, 4, 5, 6}
    merged = caplan.plan(ROOM, start=ROOM_START, goal=ROOM_GOAL, variant="PATHP", inflate=1)
    assert not np.isin(merged.lattice, (1, 3)).any()
    assert merged.lattice[1, 10] == 4
    assert merged.lattice[0, 0] == 2


def test_obstacle_enlargement_wins_over_walls() -> None:
    grid = grid_from(
        """
        WWWWW
        W.#.W
        W...W
        WWWWW
        """
    )
    plan = caplan.plan(grid, start=(3, 2), goal=(1, 2), variant="PATHP+D", inflate=1)
    assert plan.lattice[1, 1] == 4
    assert plan.lattice[1, 3] == 4
    assert plan.lattice[2, 2] == 4


def test_goal_distance_orientation() -> None:
    # Open 3 x 5 map: GD is the octile distance with K_L / K_D = 1 / 1.5.
    grid = np.zeros((3, 5), np.uint8)
    goal = (4, 0)
    plan = caplan.plan(grid, start=(0, 2), goal=goal, variant="PATHP+D", inflate=0)
    rows, columns = np.indices(grid.shape)
    dx, dy = np.abs(columns - goal[0]), np.abs(rows - goal[1])
    expected = np.maximum(dx, dy) - np.minimum(dx, dy) + 1.5 * np.minimum(dx, dy)
    np.testing.assert_array_equal(plan.goal_distance, expected)
    assert plan.metrics.cost == expected[2, 0]


@pytest.mark.parametrize("variant", caplan.VARIANTS)
def test_steps_and_timings(variant: str) -> None:
    plan = caplan.plan(ROOM, start=ROOM_START, goal=ROOM_GOAL, variant=variant)
    assert isinstance(plan.steps, dict)
    assert isinstance(plan.timings, dict)
    assert set(plan.steps) == PHASES
    assert set(plan.timings) == PHASES
    for phase in PHASES:
        assert isinstance(plan.steps[phase], int)
        assert plan.steps[phase] >= 0
        assert isinstance(plan.timings[phase], float)
        assert plan.timings[phase] >= 0.0
    assert plan.steps["route"] == plan.metrics.moves
    assert plan.steps["enlarge"] >= 1
    assert plan.steps["diffuse"] >= 1


def test_steps_without_enlargement_or_shading() -> None:
    plan = caplan.plan(ROOM, start=ROOM_START, goal=ROOM_GOAL, variant="PATHP+D", inflate=0)
    assert plan.steps["enlarge"] == 0
    assert plan.steps["shade"] == 0


@pytest.mark.parametrize("variant", caplan.VARIANTS)
def test_metrics(variant: str) -> None:
    plan = caplan.plan(ROOM, start=ROOM_START, goal=ROOM_GOAL, variant=variant)
    metrics = plan.metrics
    route = plan.route.astype(np.int64)
    moves = np.diff(route, axis=0)
    diagonal = int(np.count_nonzero((moves != 0).all(axis=1)))
    assert metrics.moves == len(route) - 1
    assert metrics.diagonal == diagonal
    assert metrics.lateral == metrics.moves - diagonal
    assert metrics.distance == metrics.lateral + 1.5 * metrics.diagonal
    assert metrics.length == pytest.approx(metrics.lateral + math.sqrt(2) * metrics.diagonal)
    start = plan.goal_distance[ROOM_START[1], ROOM_START[0]]
    assert metrics.cost == pytest.approx(start, rel=1e-12)
    assert metrics.rotations <= max(metrics.moves - 1, 0)
    assert metrics.turning_deg >= 45 * metrics.rotations
    with pytest.raises(AttributeError):
        metrics.moves = 0  # frozen


def test_literal_route_costs_at_least_exact() -> None:
    exact = caplan.plan(ROOM, start=ROOM_START, goal=ROOM_GOAL, variant="PATHP+D")
    literal = caplan.plan(
        ROOM, start=ROOM_START, goal=ROOM_GOAL, variant="PATHP+D", diffusion="literal"
    )
    assert literal.route is not None
    assert tuple(literal.route[0]) == ROOM_START
    assert tuple(literal.route[-1]) == ROOM_GOAL
    assert literal.metrics.cost >= exact.metrics.cost
