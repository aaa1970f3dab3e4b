"""The bundled environments and the seeded families: how they are drawn, and the
targets E1 and E2 are drawn to meet (bands and directions, never exact numbers), with
the default seed of the random pairs and two others."""

from __future__ import annotations

import numpy as np
import pytest

import caplan
from caplan.compare import compare
from caplan.environments import (
    DRAWINGS,
    FAMILIES,
    environment,
    open_rooms,
    rooms,
)
from caplan.environments.canvas import long_rooms
from caplan.environments.clusters import CLUSTERS, FIGURE_4, SOLIDS
from caplan.environments.family import random_cluster
from caplan.reproduce.experiments import pair_summary

SEEDS = (0, 1, 2)
PAIRS = 50
BLOCKING = (2, 4, 7)  # obstacle, virtual obstacle, shaded


def regions(mask: np.ndarray) -> int:
    """The number of 8-connected regions of ``mask`` (labels spread to the smallest
    neighbour's until nothing changes)."""
    height, width = mask.shape
    labels = np.where(mask, np.arange(mask.size).reshape(mask.shape), mask.size)
    while True:
        padded = np.pad(labels, 1, constant_values=mask.size)
        spread = labels.copy()
        for dy in (-1, 0, 1):
            for dx in (-1, 0, 1):
                spread = np.minimum(
                    spread, padded[1 + dy : 1 + dy + height, 1 + dx : 1 + dx + width]
                )
        spread = np.where(mask, spread, mask.size)
        if (spread == labels).all():
            return len(np.unique(labels[mask]))
        labels = spread


def blocks(mask: np.ndarray) -> int:
    """The number of maximal rectangles of a mask made of separate rectangles: their
    top-left cells."""
    up = np.pad(mask, ((1, 0), (0, 0)))[:-1]
    left = np.pad(mask, ((0, 0), (1, 0)))[:, :-1]
    return int((mask & ~up & ~left).sum())


def on_free_floor(mask: np.ndarray) -> np.ndarray:
    grid = np.zeros((mask.shape[0] + 8, mask.shape[1] + 8), np.uint8)
    grid[4:-4, 4:-4] = np.where(mask, 2, 0)
    return grid


# How the maps are drawn -------------------------------------------------------------


@pytest.mark.parametrize("name", list(CLUSTERS))
def test_a_cluster_is_separate_obstacles_that_enlargement_joins(name):
    mask = CLUSTERS[name]
    assert regions(mask) == blocks(mask) >= 7  # no two obstacles touch, even at a corner
    lattice = caplan.preprocess(on_free_floor(mask), variant="PATHP+D+S")
    assert regions(np.isin(lattice, BLOCKING)) == 1
    assert (lattice == 7).any()  # and its outline has notches for ECR to shade


@pytest.mark.parametrize("name", list(SOLIDS))
def test_a_solid_shape_is_one_obstacle_whose_bay_is_shaded(name):
    mask = SOLIDS[name]
    assert regions(mask) == 1
    lattice = caplan.preprocess(on_free_floor(mask), variant="PATHP+D+S")
    assert (lattice == 7).sum() >= 6


def test_the_figure_4_cluster_becomes_one_compact_region_in_seven_steps():
    assert regions(FIGURE_4) == 3
    env = environment("cluster")
    assert regions(env.grid == 2) == 3
    result = caplan.plan(env.grid, env.start, env.goal)
    assert result.steps["shade"] == 7
    region = np.isin(result.lattice, BLOCKING)
    assert regions(region) == 1
    # Compact: between the two bars the shade fills every row of the bay.
    ys, xs = np.nonzero(env.grid == 2)
    bay = result.lattice[ys.min() : ys.max() - 2, xs.min() + 3 : xs.max() - 2]
    assert (bay == 7).all()


def test_long_rooms_are_joined_at_alternating_ends():
    layout = long_rooms(30, 21, 3, door=3)
    assert layout.tops == (1, 8, 14) and layout.bottoms == (6, 12, 19)
    first, second = layout.cells[7], layout.cells[13]
    assert (first[26:29] == 0).all() and (first[1:26] == 1).all()
    assert (second[1:4] == 0).all() and (second[4:29] == 1).all()
    assert layout.far_end() == "right"


def _rooms_of(name: str) -> list[tuple[int, int, int, int]]:
    """The rooms of a bundled map as boxes ``(x0, y0, x1, y1)``, long side first."""
    if name == "E1":
        layout = long_rooms(100, 100, 5)
        return [(1, t, 98, b) for t, b in zip(layout.tops, layout.bottoms, strict=True)]
    if name == "E2":
        layout = long_rooms(51, 100, 5)
        west = [(1, t, 49, b) for t, b in zip(layout.tops, layout.bottoms, strict=True)]
        layout = long_rooms(50, 100, 5)
        east = [(51, 99 - b, 98, 99 - t) for t, b in zip(layout.tops, layout.bottoms, strict=True)]
        return west + east
    layout = long_rooms(45, 70, 4)  # E3: the rooms stand upright
    return [(t, 1, b, 43) for t, b in zip(layout.tops, layout.bottoms, strict=True)]


@pytest.mark.parametrize("name", ["E1", "E2", "E3"])
def test_the_long_route_runs_along_every_room(name):
    env = environment(name)
    route = caplan.plan(env.grid, env.start, env.goal, "PATHP").route
    for x0, y0, x1, y1 in _rooms_of(name):
        inside = route[
            (route[:, 0] >= x0) & (route[:, 0] <= x1) & (route[:, 1] >= y0) & (route[:, 1] <= y1)
        ]
        long_axis, length = (0, x1 - x0) if x1 - x0 > y1 - y0 else (1, y1 - y0)
        assert len(inside) and np.ptp(inside[:, long_axis]) >= 0.8 * length, (x0, y0)


def test_every_bundled_environment_has_a_route():
    for name in DRAWINGS:
        env = environment(name)
        for variant in caplan.VARIANTS:
            assert caplan.plan(env.grid, env.start, env.goal, variant).route is not None


def test_the_families_are_seeded_and_density_thins_the_clusters():
    assert (rooms(4).grid == rooms(4).grid).all()
    assert not (rooms(4).grid == rooms(5).grid).all()
    counts = [int((rooms(2, density=d).grid == 2).sum()) for d in (0.0, 0.3, 0.6, 1.0)]
    assert counts[0] == 0 and counts == sorted(counts) and len(set(counts)) == 4
    for family in FAMILIES.values():
        env = family(7)
        assert env.grid.shape == (100, 100)
        assert caplan.plan(env.grid, env.start, env.goal).route is not None


def test_a_generated_cluster_is_separate_blocks_joined_when_whole():
    rng = np.random.default_rng(11)
    for _ in range(20):
        mask = random_cluster(rng, 1.0)
        assert regions(mask) == blocks(mask)
        lattice = caplan.preprocess(on_free_floor(mask), variant="PATHP+D+S")
        assert regions(np.isin(lattice, BLOCKING)) == 1
    assert not random_cluster(rng, 0.0).any()


@pytest.mark.parametrize(
    ("arguments", "match"),
    [({"seed": -1}, "seed"), ({"seed": 1.5}, "seed"), ({"density": 1.5}, "density")],
)
def test_bad_family_arguments_are_refused(arguments, match):
    with pytest.raises(caplan.ParameterError, match=match):
        rooms(**arguments)
    if "seed" in arguments:
        with pytest.raises(caplan.ParameterError, match=match):
            open_rooms(arguments["seed"])


# The targets ------------------------------------------------------------------------


@pytest.fixture(scope="module")
def summaries():
    return {
        (name, seed): pair_summary(compare(environment(name).grid, pairs=PAIRS, seed=seed))
        for name in ("E1", "E2", "E1-open", "E2-open")
        for seed in SEEDS
    }


@pytest.mark.parametrize("seed", SEEDS)
@pytest.mark.parametrize("name", ["E1", "E2"])
def test_shading_lowers_rotations_in_most_runs_and_never_changes_distance(summaries, name, seed):
    shading = summaries[name, seed]["shading"]
    assert shading["lowered_percent"] >= 55
    assert shading["raised_percent"] <= 3
    assert shading["distance_changed"] == 0
    assert 5 <= shading["extra_of_pathp_d_percent"] <= 20


@pytest.mark.parametrize("seed", SEEDS)
@pytest.mark.parametrize("name", ["E1", "E2"])
def test_pathp_d_s_against_pathp_is_within_the_bands(summaries, name, seed):
    change = summaries[name, seed]["pathp_d_s_vs_pathp"]
    assert -7 <= change["distance"] <= -3
    assert -35 <= change["rotations"] <= -20


@pytest.mark.parametrize("seed", SEEDS)
@pytest.mark.parametrize("name", ["E1-open", "E2-open"])
def test_the_open_layouts_give_shading_little_to_do(summaries, name, seed):
    assert summaries[name, seed]["shading"]["lowered_percent"] <= 10
    clustered = summaries[name.removesuffix("-open"), seed]["shading"]["lowered_percent"]
    assert clustered > 5 * max(summaries[name, seed]["shading"]["lowered_percent"], 1)


@pytest.mark.parametrize("name", ["E1", "E2"])
def test_the_long_route_is_long_winding_and_shading_cuts_its_rotations(name):
    env = environment(name)
    metrics = {v: caplan.plan(env.grid, env.start, env.goal, v).metrics for v in caplan.VARIANTS}
    first, plain, shaded = metrics["PATHP"], metrics["PATHP+D"], metrics["PATHP+D+S"]
    assert first.distance >= 600
    assert first.rotations / first.distance >= 0.15
    assert shaded.rotations <= 0.9 * first.rotations
    assert shaded.distance == plain.distance < first.distance
    assert shaded.rotations < plain.rotations < first.rotations


def test_e3_follows_the_paper_s_direction():
    env = environment("E3")
    assert env.grid.shape == (45, 70) and env.cell_size == 0.07
    first, shaded = (
        caplan.plan(env.grid, env.start, env.goal, v).metrics for v in ("PATHP", "PATHP+D+S")
    )
    # The paper: 235 / 54 against 225 / 38.
    assert -8 <= 100 * (shaded.distance / first.distance - 1) <= -2
    assert shaded.rotations <= 0.8 * first.rotations


def test_the_shading_effect_rises_with_the_cluster_density():
    lowered = []
    for density in (0.0, 0.4, 1.0):
        shares = [
            pair_summary(compare(rooms(index, density=density).grid, pairs=PAIRS))["shading"][
                "lowered_percent"
            ]
            for index in range(2)
        ]
        lowered.append(np.mean(shares))
    assert lowered[0] == 0 and lowered[0] < lowered[1] < lowered[2]
    assert lowered[2] >= 55
