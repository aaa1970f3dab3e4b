"""Dynamic maps: ``caplan.Planner`` equals ``caplan.plan`` on the current map after any
sequence of changes, ``caplan.DStarLite`` finds routes of the same cost, and bad
changes are refused with one clear error, leaving the planner as it was."""

from __future__ import annotations

import contextlib
import re
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import caplan

#: Widths at and around the 64-cell words, and small ones.
WIDTHS = [63, 64, 65, 127, 129, *range(1, 21)]


@st.composite
def options(draw: st.DrawFn) -> caplan.PlanOptions:
    """Every variant, 0 to 2 enlargement steps, both corner rules, mostly exact
    diffusion, the variant's costs or others with and without a wave clock."""
    variant = draw(st.sampled_from(["PATHP", "PATHP+D", "PATHP+D+S", "PATHP+D+S"]))
    costs = draw(st.sampled_from([(None, None)] * 4 + [(1.0, 1.0), (1.0, 2.0), (1.0, 2**0.5)]))
    diffusion = draw(st.sampled_from(["exact"] * 6 + ["stop-at-start", "literal"]))
    return caplan.PlanOptions(
        variant,
        inflate=draw(st.sampled_from([0, 0, 1, 1, 2])),
        kl=costs[0],
        kd=costs[1],
        corner_cutting=draw(st.booleans()),
        diffusion=diffusion,
    )


@st.composite
def sequences(draw: st.DrawFn, changes: int = 6) -> tuple:
    """A map of obstacle blocks and walls, a goal, options, block changes and starts."""
    width = draw(st.sampled_from(WIDTHS))
    height = draw(st.sampled_from(range(1, 17)))
    grid = np.zeros((height, width), np.uint8)
    for _ in range(draw(st.integers(0, max(1, width * height // 30)))):
        x, y = draw(st.integers(0, width - 1)), draw(st.integers(0, height - 1))
        w, h = draw(st.integers(1, 6)), draw(st.integers(1, 3))
        if draw(st.booleans()):
            w, h = h, w
        grid[y : y + h, x : x + w] = draw(st.sampled_from([2, 2, 2, 1]))
    goal = (draw(st.integers(0, width - 1)), draw(st.integers(0, height - 1)))
    grid[goal[1], goal[0]] = 0
    blocks = [
        (
            draw(st.integers(0, width - 1)),
            draw(st.integers(0, height - 1)),
            draw(st.integers(1, 7)),
            draw(st.integers(1, 7)),
            draw(st.sampled_from([0, 0, 1, 2, 2, 2])),
        )
        for _ in range(draw(st.integers(1, changes)))
    ]
    starts = [
        (draw(st.integers(0, width - 1)), draw(st.integers(0, height - 1)))
        for _ in range(draw(st.integers(1, 3)))
    ]
    return grid, goal, draw(options()), blocks, starts


def nearest_free(grid: np.ndarray, point: tuple[int, int]) -> tuple[int, int] | None:
    """The free map cell nearest ``point`` (Chebyshev distance, then row, then column)."""
    free = np.argwhere(grid == 0)
    if len(free) == 0:
        return None
    distance = np.maximum(np.abs(free[:, 1] - point[0]), np.abs(free[:, 0] - point[1]))
    y, x = free[np.lexsort((free[:, 1], free[:, 0], distance))[0]]
    return int(x), int(y)


def block_cells(grid: np.ndarray, block: tuple) -> np.ndarray:
    """The ``(x, y)`` cells of a block ``(x, y, width, height, value)`` inside the map."""
    x, y, w, h, _ = block
    height, width = grid.shape
    ys, xs = np.mgrid[y : min(y + h, height), x : min(x + w, width)]
    return np.stack([xs.ravel(), ys.ravel()], axis=1)


def assert_same_plan(kept: caplan.PlanResult, whole: caplan.PlanResult) -> None:
    """The invariant: route, metrics, goal distance to the bit, lattice, shading and
    steps alike."""
    if whole.route is None:
        assert kept.route is None
    else:
        assert kept.route is not None
        assert np.array_equal(kept.route, whole.route)
    assert (kept.metrics and kept.metrics.to_dict()) == (whole.metrics and whole.metrics.to_dict())
    assert np.array_equal(kept.goal_distance.view(np.uint64), whole.goal_distance.view(np.uint64))
    assert np.array_equal(kept.lattice, whole.lattice)
    assert kept.shading_dropped == whole.shading_dropped
    assert kept.steps == whole.steps
    assert (kept.enlarged_cells, kept.shaded_cells) == (whole.enlarged_cells, whole.shaded_cells)


@settings(max_examples=600)
@given(sequences())
def test_planner_equals_plan_after_every_change(case: tuple) -> None:
    grid, goal, chosen, blocks, starts = case
    grid = grid.copy()
    planner = caplan.Planner(grid, goal, options=chosen)
    for step in range(len(blocks) + 1):
        if step:
            block = blocks[step - 1]
            cells, value = block_cells(grid, block), block[4]
            blocks_goal = value != 0 and any(tuple(cell) == goal for cell in cells.tolist())
            if blocks_goal:
                with pytest.raises(caplan.EndpointError):
                    planner.set_cells(cells, value)
            else:
                planner.set_cells(cells, value)
                grid[cells[:, 1], cells[:, 0]] = value
        assert np.array_equal(planner.grid, grid)
        for point in starts:
            start = nearest_free(grid, point)
            if start is None:
                continue
            whole = caplan.plan(grid, start, goal, options=chosen)
            assert_same_plan(planner.plan(start), whole)
            route = planner.route(start)
            assert (route.metrics and route.metrics.to_dict()) == (
                whole.metrics and whole.metrics.to_dict()
            )


@settings(max_examples=300)
@given(sequences())
def test_d_star_lite_costs_equal_the_planners(case: tuple) -> None:
    grid, goal, chosen, blocks, starts = case
    chosen = chosen.replace(diffusion="exact")
    grid = grid.copy()
    search = caplan.DStarLite(grid, goal, options=chosen)
    planner = caplan.Planner(grid, goal, options=chosen)
    for block in blocks:
        cells, value = block_cells(grid, block), block[4]
        if value != 0 and any(tuple(cell) == goal for cell in cells.tolist()):
            continue
        search.set_cells(cells, value)
        planner.set_cells(cells, value)
        grid[cells[:, 1], cells[:, 0]] = value
        for point in starts:
            start = nearest_free(grid, point)
            if start is None:
                continue
            found, planned = search.route(start), planner.plan(start)
            assert found.found == planned.found
            assert found.shading_dropped == planned.shading_dropped
            if planned.metrics is not None:
                assert found.metrics is not None
                assert found.metrics.cost == pytest.approx(planned.metrics.cost, rel=1e-9)
                assert found.route[0].tolist() == list(start)
                assert found.route[-1].tolist() == list(goal)


def test_a_closing_door_is_repaired_locally() -> None:
    # A room of 10 x 10 cells in a corner of a 60 x 60 floor, its door at x = 4..6.
    grid = np.zeros((60, 60), np.uint8)
    grid[12, :13] = grid[:13, 12] = 1
    grid[12, 4:7] = 0
    planner = caplan.Planner(grid, goal=(40, 40))
    before = planner.plan((5, 5))
    planner.set_cells([(4, 12), (5, 12), (6, 12)], 1)
    update = planner.last_update
    assert update["change"] == "set_cells"
    assert update["cells_changed"] == 3
    assert update["enlarge"]["method"] == "local"
    assert update["diffuse"]["method"] == "local"
    assert 0 < update["diffuse"]["raised"] < 150
    after = planner.plan((5, 5))
    assert before.found and not after.found
    assert planner.last_update["plan"]["source"] == "kept"
    grid[12, 4:7] = 1
    assert_same_plan(after, caplan.plan(grid, (5, 5), (40, 40)))
    assert planner.nbytes < 3 * 8 * grid.size


def test_cutting_off_most_of_the_map_runs_the_full_wave() -> None:
    grid = np.zeros((20, 40), np.uint8)
    grid[:, 20] = 1
    grid[8:11, 20] = 0
    planner = caplan.Planner(grid, goal=(35, 9))
    planner.set_cells([(20, 8), (20, 9), (20, 10)], 1)
    assert planner.last_update["diffuse"]["method"] == "whole"
    grid[8:11, 20] = 1
    assert_same_plan(planner.plan((3, 9)), caplan.plan(grid, (3, 9), (35, 9)))


def test_moving_the_goal_gives_a_new_field() -> None:
    grid = np.zeros((10, 15), np.uint8)
    grid[2:8, 7] = 2
    planner = caplan.Planner(grid, goal=(13, 5), variant="PATHP+D")
    planner.goal = (np.int64(1), 1)
    assert planner.goal == (1, 1)
    assert planner.last_update["change"] == "goal"
    assert_same_plan(planner.plan((13, 8)), caplan.plan(grid, (13, 8), (1, 1), "PATHP+D"))
    assert np.array_equal(
        planner.goal_distance, caplan.plan(grid, (13, 8), (1, 1), "PATHP+D").goal_distance
    )


def test_update_applies_only_the_differences() -> None:
    grid = np.zeros((12, 30), np.uint8)
    planner = caplan.Planner(grid, goal=(28, 6), variant="PATHP+D")
    changed = grid.copy()
    changed[3:9, 14] = 2
    planner.update(changed.astype(np.int64))
    assert planner.last_update["change"] == "update"
    assert planner.last_update["cells_changed"] == 6
    assert np.array_equal(planner.grid, changed)
    assert_same_plan(planner.plan((1, 6)), caplan.plan(changed, (1, 6), (28, 6), "PATHP+D"))


def test_starts_the_goal_only_lattice_blocks_are_pinned_for_the_plan() -> None:
    grid = np.zeros((9, 12), np.uint8)
    grid[4, 5] = 2
    planner = caplan.Planner(grid, goal=(10, 4))
    # (4, 4) is enlarged in the goal-only lattice; the start keeps it free.
    assert planner.lattice[4, 4] == 4
    assert_same_plan(planner.plan((4, 4)), caplan.plan(grid, (4, 4), (10, 4)))
    assert planner.last_update["plan"]["source"] == "kept"
    assert "pinned" in planner.last_update["plan"]["reason"]
    route = planner.route((4, 4))
    assert route.metrics.to_dict() == caplan.plan(grid, (4, 4), (10, 4)).metrics.to_dict()
    # Only for the plan: the kept lattice and field are the goal-only ones again.
    assert planner.lattice[4, 4] == 4
    assert np.array_equal(planner.goal_distance, caplan.goal_distance(grid, (10, 4), inflate=1))


@pytest.mark.parametrize("diffusion", ["literal", "stop-at-start"])
def test_start_dependent_diffusions_say_so(diffusion: str) -> None:
    grid = np.zeros((8, 10), np.uint8)
    planner = caplan.Planner(grid, goal=(8, 4), diffusion=diffusion)
    planner.set_cells([(4, 4)], 2)
    assert planner.last_update["diffuse"]["method"] == "deferred"
    grid[4, 4] = 2
    assert_same_plan(planner.plan((1, 1)), caplan.plan(grid, (1, 1), (8, 4), diffusion=diffusion))
    assert planner.last_update["plan"]["source"] == "diffused"


def _state(planner: caplan.Planner) -> tuple:
    result = planner.plan((1, 1))
    return (
        planner.grid.tobytes(),
        planner.lattice.tobytes(),
        planner.goal_distance.tobytes(),
        planner.goal,
        result.route.tobytes(),
    )


@pytest.mark.parametrize(
    ("change", "error", "message"),
    [
        (lambda p: p.set_cells([(2, 2), (10, 0)], 2), caplan.ParameterError, "outside the 10 x 6"),
        (lambda p: p.set_cells([(-1, 0)], 2), caplan.ParameterError, "cell (-1, 0) is outside"),
        (lambda p: p.set_cells([(2, 2)], 3), caplan.InvalidMapError, "must be 0 (free)"),
        (lambda p: p.set_cells([(2, 2)], -1), caplan.InvalidMapError, "value -1"),
        (lambda p: p.set_cells([(8, 3)], 1), caplan.EndpointError, "goal (8, 3) is on a wall"),
        (lambda p: p.update(np.zeros((6, 11), np.uint8)), caplan.InvalidMapError, "shape"),
        (lambda p: p.update(np.full((6, 10), 3)), caplan.InvalidMapError, "holds 3"),
        (
            lambda p: p.update(np.where(np.arange(60).reshape(6, 10) == 38, 2, 0)),
            caplan.EndpointError,
            "goal (8, 3) is on an obstacle",
        ),
        (lambda p: setattr(p, "goal", (12, 0)), caplan.EndpointError, "outside the 10 x 6"),
        (lambda p: p.set_cells([(1.5, 2)], 2), TypeError, "integers"),
        (lambda p: p.set_cells([(1, 2, 3)], 2), TypeError, "(N, 2)"),
        (lambda p: p.plan((20, 1)), caplan.EndpointError, "start (20, 1) is outside"),
    ],
)
def test_bad_changes_are_refused_and_change_nothing(change, error, message: str) -> None:
    grid = np.zeros((6, 10), np.uint8)
    grid[1:5, 4] = 2
    grid[0, 0] = 0
    planner = caplan.Planner(grid, goal=(8, 3), variant="PATHP+D", inflate=0)
    before = _state(planner)
    with pytest.raises(error, match=None) as raised:
        change(planner)
    assert message in str(raised.value)
    assert "\n" not in str(raised.value)
    assert _state(planner) == before
    # The same for D* Lite, where it has the call.
    search = caplan.DStarLite(grid, goal=(8, 3), variant="PATHP+D", inflate=0)
    first = search.route((1, 1)).route.tolist()
    with contextlib.suppress(caplan.CaplanError, TypeError, AttributeError):
        change(search)
    assert np.array_equal(search.grid, grid)
    assert search.route((1, 1)).route.tolist() == first


def test_a_goal_on_a_blocked_cell_is_refused() -> None:
    grid = np.zeros((4, 4), np.uint8)
    grid[1, 1] = 1
    for make in (caplan.Planner, caplan.DStarLite):
        with pytest.raises(caplan.EndpointError, match="goal"):
            make(grid, goal=(1, 1))
        with pytest.raises(caplan.ParameterError, match="unknown variant"):
            make(grid, goal=(0, 0), variant="fast")
        with pytest.raises(TypeError):
            make(grid, goal=(0, 0), speed=2)


def test_the_readme_door_example_prints_what_the_readme_shows(
    capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    root = Path(__file__).resolve().parents[2]
    readme = (root / "README.md").read_text()
    section = readme[readme.index("## Dynamic maps") :]
    code, shown = re.findall(r"```python\n(.*?)```\n\n```\n(.*?)```", section, re.S)[0]
    monkeypatch.chdir(root)
    exec(compile(code, "README.md", "exec"), {})
    assert capsys.readouterr().out == shown
