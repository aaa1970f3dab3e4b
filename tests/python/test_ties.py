"""The range of rotations a route's tie rule leaves open, against every route listed
one by one on small maps."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import caplan
from caplan.environments import environment
from caplan.reproduce.ties import rotation_range

COSTS = {"PATHP": (1.0, 1.0), "PATHP+D": (1.0, 1.5), "PATHP+D+S": (1.0, 1.5)}


def every_route(field: np.ndarray, start, goal, lateral: float, diagonal: float):
    """Each route the route phase may take (docs/model.md §5), as its list of moves,
    found by following every candidate with the lowest GD from the start."""
    height, width = field.shape

    def steps(x, y):
        found = []
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                nx, ny = x + dx, y + dy
                if (dx, dy) == (0, 0) or not (0 <= nx < width and 0 <= ny < height):
                    continue
                cost = diagonal if dx and dy else lateral
                if math.isfinite(field[ny, nx]) and math.isclose(
                    field[y, x] - cost, field[ny, nx], rel_tol=1e-9, abs_tol=1e-9
                ):
                    found.append((field[ny, nx], dx, dy))
        lowest = min((gd for gd, _, _ in found), default=None)
        return [(dx, dy) for gd, dx, dy in found if math.isclose(gd, lowest, abs_tol=1e-9)]

    def walk(x, y):
        if (x, y) == tuple(goal):
            yield []
            return
        for dx, dy in steps(x, y):
            for rest in walk(x + dx, y + dy):
                yield [(dx, dy), *rest]

    yield from walk(*start)


def rotations(moves) -> int:
    return sum(a != b for a, b in itertools.pairwise(moves))


def brute_range(grid, start, goal, variant):
    field = caplan.plan(grid, start, goal, variant).goal_distance
    counts = [rotations(moves) for moves in every_route(field, start, goal, *COSTS[variant])]
    return min(counts), max(counts)


@settings(max_examples=40)
@given(
    st.integers(5, 8),
    st.integers(5, 8),
    st.lists(st.tuples(st.integers(0, 7), st.integers(0, 7)), max_size=5),
    st.sampled_from(sorted(COSTS)),
)
def test_the_range_is_that_of_every_route(width, height, blocked, variant):
    grid = np.zeros((height, width), np.uint8)
    for x, y in blocked:
        if x < width and y < height:
            grid[y, x] = 2
    start, goal = (0, 0), (width - 1, height - 1)
    grid[0, 0] = grid[height - 1, width - 1] = 0
    planned = caplan.plan(grid, start, goal, variant)
    if planned.route is None:
        assert rotation_range(grid, start, goal, variant) is None
        return
    low, high = rotation_range(grid, start, goal, variant)
    assert (low, high) == brute_range(grid, start, goal, variant)
    assert low <= planned.metrics.rotations <= high


def test_a_start_on_the_goal_has_no_rotation():
    assert rotation_range(np.zeros((3, 3), np.uint8), (1, 1), (1, 1), "PATHP") == (0, 0)


@pytest.mark.parametrize("name", ["E1", "E2"])
def test_no_tie_rule_changes_pathp_d_but_pathp_s_spans_a_wide_range(name):
    env = environment(name)
    counts = {
        v: caplan.plan(env.grid, env.start, env.goal, v).metrics.rotations for v in caplan.VARIANTS
    }
    for variant in ("PATHP+D", "PATHP+D+S"):
        assert rotation_range(env.grid, env.start, env.goal, variant) == (counts[variant],) * 2
    low, high = rotation_range(env.grid, env.start, env.goal, "PATHP")
    assert low < counts["PATHP+D"] < counts["PATHP"] < high
    assert high > 3 * counts["PATHP"]
