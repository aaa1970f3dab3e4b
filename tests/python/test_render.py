"""Pictures: read pixels back from the images that ``caplan.render`` draws.

Points are ``(x, y)``; arrays are indexed ``[y, x]``.
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from caplan import render
from caplan.render import (
    DISTANCE_COLOURS,
    FALLBACK_ROUTE_COLOURS,
    FRAME_COLOURS,
    NO_DISTANCE_COLOUR,
    ROUTE_COLOURS,
    STATE_COLOURS,
)
from caplan.render.canvas import layout

MAPS = Path(__file__).resolve().parents[2] / "maps"
START, GOAL = (1, 6), (10, 1)

# Below the obstacle, then diagonally up to the goal.
LOW_ROUTE = np.array([*[(x, 6) for x in range(1, 8)], (8, 5), (9, 4), (10, 3), (10, 2), (10, 1)])
# Up first, then along the top row to the goal.
HIGH_ROUTE = np.array([(1, 6), (2, 5), (3, 4), (4, 3), (4, 2), *[(x, 1) for x in range(4, 11)]])


def make_lattice() -> np.ndarray:
    """A 12 x 8 lattice: walls around, an obstacle with a virtual ring, start and goal."""
    lattice = np.zeros((8, 12), np.uint8)
    lattice[0, :] = lattice[-1, :] = lattice[:, 0] = lattice[:, -1] = 1
    lattice[3:6, 6:8] = 4
    lattice[4, 7] = 2
    lattice[3, 9] = 3
    lattice[5, 3] = 7
    lattice[START[1], START[0]] = 5
    lattice[GOAL[1], GOAL[0]] = 6
    return lattice


def pixels(image: Image.Image) -> np.ndarray:
    assert image.mode == "RGB"
    return np.asarray(image)


def centre(image: Image.Image, x: int, y: int, scale: int) -> tuple[int, ...]:
    """The colour of the centre pixel of cell ``(x, y)``."""
    return tuple(int(v) for v in pixels(image)[y * scale + scale // 2, x * scale + scale // 2])


def colour_array(colours: dict[int, tuple[int, int, int]] | object, codes: np.ndarray):
    table = np.array([colours[code] for code in range(len(colours))], np.uint8)
    return table[codes]


# Colours ---------------------------------------------------------------------------


def test_colour_tables_cover_every_code_and_are_distinct():
    assert sorted(STATE_COLOURS) == list(range(8))
    assert sorted(FRAME_COLOURS) == list(range(12))
    assert all(FRAME_COLOURS[code] == STATE_COLOURS[code] for code in range(8))
    assert len(set(FRAME_COLOURS.values())) == 12
    assert set(ROUTE_COLOURS) == {"PATHP", "PATHP+D", "PATHP+D+S"}
    routes = [*ROUTE_COLOURS.values(), *FALLBACK_ROUTE_COLOURS]
    assert len(set(routes)) == len(routes)
    for table in (STATE_COLOURS, FRAME_COLOURS, ROUTE_COLOURS):
        for colour in table.values():
            assert len(colour) == 3 and all(0 <= v <= 255 for v in colour)


def test_paper_colours():
    assert STATE_COLOURS[0] == (255, 255, 255)
    assert STATE_COLOURS[2] == (0, 0, 0)
    assert ROUTE_COLOURS["PATHP+D+S"] == (0, 0, 0)
    red, green, blue = ROUTE_COLOURS["PATHP+D"]
    assert red > 150 and green < 80 and blue < 80
    red, green, blue = ROUTE_COLOURS["PATHP"]
    assert blue > 200 and red < 100
    red, green, blue = STATE_COLOURS[1]
    assert green > 100 and red < 50 and blue < 50
    red, green, blue = STATE_COLOURS[5]
    assert red > 200 and green > 180 and blue < 60


def test_colour_tables_are_read_only():
    with pytest.raises(TypeError):
        STATE_COLOURS[0] = (1, 2, 3)  # type: ignore[index]


# cell_scale ------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("width", "height", "expected"),
    [(1, 1, 16), (100, 100, 8), (80, 60, 10), (50, 400, 2), (800, 10, 1), (4096, 4096, 1)],
)
def test_cell_scale(width, height, expected):
    assert render.cell_scale(width, height) == expected


def test_cell_scale_options():
    assert render.cell_scale(10, 10, target=50) == 5
    assert render.cell_scale(1, 1, max_scale=4) == 4
    assert render.cell_scale(10_000, 3, target=100) == 1
    for bad in ({"width": 0, "height": 3}, {"width": 3, "height": 3, "target": 0}):
        with pytest.raises(ValueError):
            render.cell_scale(**bad)


def test_a_huge_map_is_sampled_down_to_the_target():
    lattice = np.zeros((4096, 4096), np.uint8)
    lattice[:, 2048:] = 2
    image = render.render_lattice(lattice)
    assert max(image.size) <= 800
    assert image.size == (800, 800)
    assert image.getpixel((100, 400)) == STATE_COLOURS[0]
    assert image.getpixel((700, 400)) == STATE_COLOURS[2]


def test_a_long_thin_map_keeps_its_shape_when_sampled():
    image = render.render_lattice(np.zeros((10, 2000), np.uint8))
    assert image.size == (800, 4)


# render_lattice --------------------------------------------------------------------


@pytest.mark.parametrize("scale", [1, 2, 3, 8])
def test_render_lattice_colours_every_cell(scale):
    lattice = np.arange(96, dtype=np.uint8).reshape(8, 12) % 12
    image = render.render_lattice(lattice, scale=scale)
    assert image.size == (12 * scale, 8 * scale)
    expected = np.repeat(np.repeat(colour_array(FRAME_COLOURS, lattice), scale, 0), scale, 1)
    assert np.array_equal(pixels(image), expected)


def test_render_lattice_default_scale():
    image = render.render_lattice(make_lattice())
    assert image.size == (12 * 16, 8 * 16)
    assert centre(image, 0, 0, 16) == STATE_COLOURS[1]
    assert centre(image, 7, 4, 16) == STATE_COLOURS[2]


def test_render_lattice_accepts_other_integer_types():
    lattice = make_lattice()
    wide = render.render_lattice(lattice.astype(np.int64), scale=2)
    assert np.array_equal(pixels(wide), pixels(render.render_lattice(lattice, scale=2)))
    assert (
        render.render_lattice(np.ones((2, 2), bool), scale=1).getpixel((0, 0)) == (STATE_COLOURS[1])
    )


@pytest.mark.parametrize(
    ("lattice", "error"),
    [
        (np.full((2, 2), 12, np.uint8), ValueError),
        (np.full((2, 2), -1, np.int16), ValueError),
        (np.zeros((2, 2)), TypeError),
        (np.zeros(4, np.uint8), ValueError),
        (np.zeros((0, 3), np.uint8), ValueError),
    ],
)
def test_render_lattice_rejects_bad_input(lattice, error):
    with pytest.raises(error):
        render.render_lattice(lattice)


def test_bad_code_message_names_the_cell():
    lattice = np.zeros((3, 4), np.uint8)
    lattice[2, 1] = 40
    with pytest.raises(ValueError, match=r"cell \(1, 2\) holds 40"):
        render.render_lattice(lattice)


@pytest.mark.parametrize(("scale", "error"), [(0, ValueError), (2.5, TypeError)])
def test_render_lattice_rejects_bad_scale(scale, error):
    with pytest.raises(error):
        render.render_lattice(make_lattice(), scale=scale)


# render_overlay --------------------------------------------------------------------


@pytest.mark.parametrize("scale", [3, 4, 7, 16])
def test_overlay_colours_route_start_goal_and_map(scale):
    lattice = make_lattice()
    image = render.render_overlay(lattice, {"PATHP+D": LOW_ROUTE}, scale=scale, labels=False)
    assert image.size == (12 * scale, 8 * scale)
    assert centre(image, *START, scale) == STATE_COLOURS[5]
    assert centre(image, *GOAL, scale) == STATE_COLOURS[6]
    for x, y in LOW_ROUTE[1:-1].tolist():
        assert centre(image, x, y, scale) == ROUTE_COLOURS["PATHP+D"], (x, y)
    assert centre(image, 7, 4, scale) == STATE_COLOURS[2]
    assert centre(image, 0, 3, scale) == STATE_COLOURS[1]
    assert centre(image, 9, 3, scale) == STATE_COLOURS[3]
    assert centre(image, 3, 5, scale) == STATE_COLOURS[7]
    assert centre(image, 6, 3, scale) == STATE_COLOURS[4]
    assert centre(image, 2, 2, scale) == STATE_COLOURS[0]


@pytest.mark.parametrize("scale", [1, 2])
def test_overlay_colours_the_route_cells_at_small_scales(scale):
    lattice = make_lattice()
    image = render.render_overlay(lattice, {"PATHP": LOW_ROUTE}, scale=scale, labels=False)
    # The start and goal markers cover a few pixels around their cells.
    far = [
        (x, y)
        for x, y in LOW_ROUTE.tolist()
        if min(max(abs(x - ex), abs(y - ey)) for ex, ey in (START, GOAL)) * scale > 2
    ]
    assert len(far) >= 5
    for x, y in far:
        assert centre(image, x, y, scale) == ROUTE_COLOURS["PATHP"], (x, y)
    assert centre(image, *START, scale) == STATE_COLOURS[5]
    assert centre(image, *GOAL, scale) == STATE_COLOURS[6]
    assert centre(image, 7, 4, scale) == STATE_COLOURS[2]


def test_overlay_without_routes_is_the_lattice_with_markers():
    lattice = make_lattice()
    image = render.render_overlay(lattice, {}, scale=5, labels=False)
    assert np.array_equal(pixels(image), pixels(render.render_lattice(lattice, scale=5)))


def test_overlay_shows_several_routes_each_in_its_colour():
    lattice = make_lattice()
    third = np.array([[1, 6], [1, 5], [1, 4], [1, 3], [1, 2], [2, 1], [3, 1], [4, 1]])
    routes = {"PATHP": HIGH_ROUTE, "PATHP+D": LOW_ROUTE, "A*": third}
    scale = 9
    image = render.render_overlay(lattice, routes, scale=scale, labels=False)
    fallback = FALLBACK_ROUTE_COLOURS[0]
    assert centre(image, 3, 4, scale) == ROUTE_COLOURS["PATHP"]
    assert centre(image, 7, 1, scale) == ROUTE_COLOURS["PATHP"]
    assert centre(image, 5, 6, scale) == ROUTE_COLOURS["PATHP+D"]
    assert centre(image, 9, 4, scale) == ROUTE_COLOURS["PATHP+D"]
    assert centre(image, 1, 4, scale) == fallback
    # Where routes share cells, the earlier ones show as a rim around the last one.
    block = pixels(image)[1 * scale : 2 * scale, 4 * scale : 5 * scale].reshape(-1, 3)
    present = {tuple(int(v) for v in colour) for colour in block}
    assert {ROUTE_COLOURS["PATHP"], fallback} <= present
    assert centre(image, 4, 1, scale) == fallback
    assert centre(image, *START, scale) == STATE_COLOURS[5]
    assert centre(image, *GOAL, scale) == STATE_COLOURS[6]


def test_overlay_skips_missing_routes_and_matches_names_without_case():
    lattice = make_lattice()
    image = render.render_overlay(
        lattice, {"PATHP": None, "pathp+d+s": LOW_ROUTE, "empty": np.empty((0, 2), int)}, scale=5
    )
    assert centre(image, 5, 6, 5) == ROUTE_COLOURS["PATHP+D+S"]
    colours = {tuple(int(v) for v in c) for c in pixels(image).reshape(-1, 3)}
    assert ROUTE_COLOURS["PATHP"] not in colours
    assert FALLBACK_ROUTE_COLOURS[0] not in colours


def test_unknown_route_names_get_distinct_fallback_colours():
    lattice = make_lattice()
    routes = {"A*": LOW_ROUTE, "theta*": HIGH_ROUTE}
    image = render.render_overlay(lattice, routes, scale=5, labels=False)
    assert centre(image, 5, 6, 5) == FALLBACK_ROUTE_COLOURS[0]
    assert centre(image, 7, 1, 5) == FALLBACK_ROUTE_COLOURS[1]


def test_overlay_on_a_bare_map_marks_the_route_ends():
    grid = np.zeros((8, 12), np.uint8)
    grid[4, 7] = 2
    image = render.render_overlay(grid, {"PATHP+D": LOW_ROUTE}, scale=6, labels=False)
    assert centre(image, *START, 6) == STATE_COLOURS[5]
    assert centre(image, *GOAL, 6) == STATE_COLOURS[6]


def test_legend_adds_a_margin_below_the_map():
    lattice = make_lattice()
    routes = {"PATHP": HIGH_ROUTE, "PATHP+D": LOW_ROUTE}
    bare = render.render_overlay(lattice, routes, scale=4, labels=False)
    labelled = render.render_overlay(lattice, routes, scale=4)
    assert bare.size == (48, 32)
    assert labelled.height > bare.height and labelled.width >= bare.width
    assert np.array_equal(pixels(labelled)[:32, :48], pixels(bare))
    margin = pixels(labelled)[32:].reshape(-1, 3)
    present = {tuple(int(v) for v in colour) for colour in margin}
    expected = {
        ROUTE_COLOURS["PATHP"],
        ROUTE_COLOURS["PATHP+D"],
        STATE_COLOURS[5],
        STATE_COLOURS[6],
    }
    assert expected <= present
    # Text is drawn in the margin: some dark pixels besides the swatches.
    assert (margin.sum(axis=1) < 200).any()


def test_a_wide_legend_widens_a_narrow_map():
    lattice = np.array([[5, 6]], np.uint8)
    route = np.array([[0, 0], [1, 0]])
    image = render.render_overlay(lattice, {"a long route name": route}, scale=3)
    assert image.width > 6
    assert image.getpixel((1, 1)) == STATE_COLOURS[5]


@pytest.mark.parametrize(
    ("route", "error"),
    [
        (np.array([[0, 0], [12, 0]]), ValueError),
        (np.array([[0, -1]]), ValueError),
        (np.array([0, 1, 2]), ValueError),
        (np.array([[0.5, 1.0]]), TypeError),
    ],
)
def test_overlay_rejects_bad_routes(route, error):
    with pytest.raises(error):
        render.render_overlay(make_lattice(), {"PATHP": route})


def test_overlay_of_a_1024_map_is_fast():
    size = 1024
    lattice = np.zeros((size, size), np.uint8)
    lattice[::64, :] = 1
    lattice[:, ::64] = 2
    lattice[1, 1], lattice[size - 2, size - 2] = 5, 6
    steps = np.arange(1, size - 1)
    route = np.concatenate(
        [
            np.stack([steps, np.ones_like(steps)], 1),
            np.stack([np.full_like(steps, size - 2), steps], 1),
        ]
    )
    routes = {"PATHP": route, "PATHP+D": route[::-1], "PATHP+D+S": np.stack([steps, steps], 1)}
    render.render_overlay(lattice, routes)  # warm up
    for scale in (None, 1):
        began = time.perf_counter()
        image = render.render_overlay(lattice, routes, scale=scale)
        assert time.perf_counter() - began < 1.0
        assert image.width == (800 if scale is None else size)


# Maps larger than the picture -----------------------------------------------------


def nearest_cells(cells: int, pixels: int) -> np.ndarray:
    """The cells that sampling at the pixel centres would show."""
    return ((2 * np.arange(pixels) + 1) * cells) // (2 * pixels)


def test_a_one_cell_wall_stays_visible_when_the_map_is_drawn_smaller():
    lattice = np.zeros((2000, 2000), np.uint8)
    lattice[:, 1000] = 1
    lattice[1000, :1000] = 2
    assert 1000 not in nearest_cells(2000, 800)  # sampling would drop both
    rgb = pixels(render.render_lattice(lattice))
    assert rgb.shape == (800, 800, 3)
    walls = (rgb == STATE_COLOURS[1]).all(axis=-1)
    obstacles = (rgb == STATE_COLOURS[2]).all(axis=-1)
    assert np.array_equal(np.flatnonzero(walls.all(axis=0)), [400])
    assert np.array_equal(np.flatnonzero(obstacles[:, :400].all(axis=1)), [400])
    assert (walls | obstacles).sum() == 800 + 400
    assert (rgb[~(walls | obstacles)] == STATE_COLOURS[0]).all()


def test_the_most_important_cell_under_a_pixel_shows():
    lattice = np.zeros((1600, 1600), np.uint8)  # 2 x 2 cells a pixel
    lattice[0, 1], lattice[1, 0], lattice[1, 1] = 7, 3, 1  # wall over virtual, shaded
    lattice[0, 3] = 7  # shaded over free
    lattice[0, 4], lattice[1, 5] = 4, 7  # virtual obstacle over shaded
    lattice[0, 6], lattice[1, 7] = 2, 5  # the start over an obstacle
    image = render.render_lattice(lattice)
    shown = [image.getpixel((x, 0)) for x in range(5)]
    assert shown == [STATE_COLOURS[code] for code in (1, 7, 4, 5, 0)]
    assert sorted(render.DRAW_PRIORITY) == list(range(12))


def test_a_thin_route_in_a_frame_stays_continuous_when_drawn_smaller():
    frames = np.zeros((2, 2000, 2000), np.uint8)
    frames[1, 1000, 100:1900] = 11
    frames[1, 900:1100, 1200] = 1  # a wall across the route: the route wins
    assert 1000 not in nearest_cells(2000, 800)
    first, second = render.render_frames(frames)
    assert (pixels(first) == STATE_COLOURS[0]).all()
    route = (pixels(second) == FRAME_COLOURS[11]).all(axis=-1)
    assert np.array_equal(np.flatnonzero(route.any(axis=1)), [400])
    assert route[400, 40:760].all() and route.sum() == 720


def test_a_thin_wall_stays_visible_on_a_heat_map_drawn_smaller():
    lattice = np.zeros((2000, 2000), np.uint8)
    lattice[:, 1000] = 1
    field = np.tile(np.arange(2000.0), (2000, 1))
    field[:, 1000] = np.inf
    with_states = pixels(render.render_distance(field, lattice))[:800]
    assert (with_states[:, 400] == STATE_COLOURS[1]).all()
    assert tuple(with_states[0, 0]) == DISTANCE_COLOURS[0]  # the lowest GD of its block
    bare = pixels(render.render_distance(field))[:800]
    assert (bare[:, 400] == NO_DISTANCE_COLOUR).all()
    assert not (bare[:, 401:] == NO_DISTANCE_COLOUR).all(axis=-1).any()


def test_a_route_over_a_map_drawn_smaller_is_one_line():
    lattice = np.zeros((2000, 2000), np.uint8)
    route = np.stack([np.arange(100, 1900), np.full(1800, 1000)], axis=1)
    image = render.render_overlay(lattice, {"PATHP+D": route}, labels=False)
    red = (pixels(image) == ROUTE_COLOURS["PATHP+D"]).all(axis=-1)
    columns = np.flatnonzero(red.any(axis=0))
    assert np.array_equal(columns, np.arange(columns[0], columns[-1] + 1))
    assert columns[0] <= 48 and columns[-1] >= 752


# Size limits -----------------------------------------------------------------------


def test_picture_sizes_are_bounded_before_anything_is_drawn():
    lattice = np.zeros((4096, 4096), np.uint8)
    began = time.perf_counter()
    with pytest.raises(ValueError) as raised:
        render.render_lattice(lattice, scale=100_000)
    assert str(raised.value) == (
        "a 4096 x 4096 map at scale 100000 is 1.7e+17 pixels, over the limit of "
        "100,000,000; use a smaller --scale"
    )
    with pytest.raises(ValueError, match="over the limit of 100,000,000; use a smaller --scale"):
        render.render_overlay(lattice, {}, scale=2_500)
    with pytest.raises(ValueError, match="over the limit of 100,000,000"):
        render.render_distance(np.zeros((100, 100)), scale=101)
    assert time.perf_counter() - began < 1.0
    assert render.MAX_PICTURE_PIXELS == 100_000_000
    assert layout(100, 100, 100).pixel_width == 10_000  # at the limit: allowed
    with pytest.raises(ValueError, match="is 100,020,001 pixels, over the limit"):
        layout(10_001, 10_001, 1)


def test_animation_sizes_are_bounded_before_anything_is_drawn():
    frames = np.zeros((63, 500, 500), np.uint8)  # 63 x 4000² pixels: just over 10⁹
    with pytest.raises(ValueError) as raised:
        render.render_frames(frames, scale=8)
    assert str(raised.value) == (
        "63 frames of a 500 x 500 map at scale 8 are 1,008,000,000 pixels, over the limit of "
        "1,000,000,000; use a smaller --scale or fewer frames"
    )
    assert render.MAX_ANIMATION_PIXELS == 1_000_000_000
    assert len(render.render_frames(frames[:2], scale=8)) == 2


def test_simulated_run_pictures_are_bounded():
    from caplan.simulate import simulate

    grid = np.zeros((6, 10), np.uint8)
    run = simulate(grid, (1, 2), (8, 2), noise="none")
    with pytest.raises(ValueError, match="over the limit of 100,000,000; use a smaller --scale"):
        render.render_trajectory(grid, run, scale=2_000)
    with pytest.raises(ValueError, match="1,000,000,000; use a smaller --scale or fewer frames"):
        render.render_animation(grid, run, frames=20, scale=1_200)


def test_the_render_command_refuses_a_huge_scale_in_one_line(tmp_path):
    from click.testing import CliRunner

    from caplan.cli import main

    output = tmp_path / "huge.png"
    arguments = ["render", str(MAPS / "E1.png"), "-o", str(output), "--scale", "100000"]
    result = CliRunner().invoke(main, arguments)
    assert result.exit_code == 2, result.output
    assert result.output.strip().splitlines() == [
        "caplan: error: a 100 x 100 map at scale 100000 is 1e+14 pixels, over the limit of "
        "100,000,000; use a smaller --scale"
    ]
    assert not output.exists()


# render_distance -------------------------------------------------------------------


def make_field(lattice: np.ndarray) -> np.ndarray:
    """Chebyshev distance to the goal on traversable cells, inf elsewhere."""
    rows, columns = np.indices(lattice.shape)
    field = np.maximum(abs(columns - GOAL[0]), abs(rows - GOAL[1])).astype(np.float64)
    field[~np.isin(lattice, (0, 5, 6))] = np.inf
    return field


def test_distance_lowest_colour_at_the_goal_and_state_colours_on_blocked_cells():
    lattice = make_lattice()
    image = render.render_distance(make_field(lattice), lattice, scale=5)
    assert image.width >= 60 and image.height > 40  # the colour bar's margin
    assert centre(image, *GOAL, 5) == DISTANCE_COLOURS[0]
    assert centre(image, 1, 6, 5) == DISTANCE_COLOURS[-1]  # the farthest cell
    assert centre(image, 7, 4, 5) == STATE_COLOURS[2]
    assert centre(image, 0, 0, 5) == STATE_COLOURS[1]
    assert centre(image, 6, 3, 5) == STATE_COLOURS[4]
    assert centre(image, 9, 3, 5) == STATE_COLOURS[3]
    middle = centre(image, 5, 1, 5)
    assert middle not in (DISTANCE_COLOURS[0], DISTANCE_COLOURS[-1])


def test_distance_without_lattice_draws_no_gd_in_dark_grey():
    lattice = make_lattice()
    image = render.render_distance(make_field(lattice), scale=5)
    assert centre(image, 7, 4, 5) == NO_DISTANCE_COLOUR
    assert centre(image, 0, 0, 5) == NO_DISTANCE_COLOUR
    assert centre(image, *GOAL, 5) == DISTANCE_COLOURS[0]


def test_distance_colour_bar_runs_from_lowest_to_highest():
    lattice = make_lattice()
    image = render.render_distance(make_field(lattice), lattice, scale=5)
    margin = pixels(image)[40:]
    present = {tuple(int(v) for v in colour) for colour in margin.reshape(-1, 3)}
    assert {DISTANCE_COLOURS[0], DISTANCE_COLOURS[-1]} <= present
    # Both tick labels are written: dark text below the bar at both ends.
    text = margin[-14:]
    width = image.width
    assert (text[:, : width // 3].sum(axis=2) < 200).any()
    assert (text[:, -width // 3 :].sum(axis=2) < 200).any()


def test_distance_handles_fields_without_any_gd_and_flat_fields():
    empty = render.render_distance(np.full((3, 4), np.inf), scale=4)
    assert empty.getpixel((1, 1)) == NO_DISTANCE_COLOUR
    flat = render.render_distance(np.zeros((3, 4)), scale=4)
    assert flat.getpixel((1, 1)) == DISTANCE_COLOURS[0]


def test_distance_rejects_a_lattice_of_another_shape():
    with pytest.raises(ValueError, match="shape"):
        render.render_distance(np.zeros((3, 4)), np.zeros((4, 3), np.uint8))
    with pytest.raises(ValueError):
        render.render_distance(np.zeros(5))


def test_distance_of_a_huge_field_is_sampled_down():
    field = np.tile(np.arange(2000, dtype=np.float64), (1000, 1))
    image = render.render_distance(field)
    assert image.size[0] == 800 and image.height > 400
    corner = np.array(image.getpixel((0, 0)), int)
    assert np.abs(corner - DISTANCE_COLOURS[0]).max() <= 2


# render_frames and save_gif ---------------------------------------------------------


def make_frames() -> np.ndarray:
    """A goal-distance wave over a 10 x 6 room: five frames, the last two identical."""
    frames = np.zeros((5, 6, 10), np.uint8)
    frames[:, 0, :] = frames[:, -1, :] = frames[:, :, 0] = frames[:, :, -1] = 1
    frames[:, 2:4, 4] = 2
    frames[:, 2, 8] = 6
    frames[1, 1:4, 7:9] = 8
    frames[1, 1, 7] = 9
    frames[2, 1:4, 7:9] = 10
    frames[2, 1:5, 5:7] = 8
    frames[3:, 1:5, 1:9] = 10
    frames[3:, 2:4, 4] = 2
    frames[3:, 3, 2:8] = 11
    frames[:, 2, 8] = 6
    frames[:, 3, 1] = 5
    return frames


def test_render_frames_one_image_per_frame():
    frames = make_frames()
    images = render.render_frames(frames, scale=4)
    assert len(images) == 5
    for image, codes in zip(images, frames, strict=True):
        assert image.size == (40, 24)
        expected = np.repeat(np.repeat(colour_array(FRAME_COLOURS, codes), 4, 0), 4, 1)
        assert np.array_equal(pixels(image), expected)


def test_render_frames_labels_go_in_a_margin_above():
    frames = make_frames()
    labels = [f"diffuse {step}" for step in range(5)]
    images = render.render_frames(frames, labels, scale=4)
    bare = render.render_frames(frames, scale=4)
    assert len({image.size for image in images}) == 1
    for image, plain in zip(images, bare, strict=True):
        margin = image.height - plain.height
        assert margin > 0
        assert np.array_equal(pixels(image)[margin:, : plain.width], pixels(plain))
        assert (pixels(image)[:margin].sum(axis=2) < 200).any()


def test_render_frames_checks_its_input():
    frames = make_frames()
    with pytest.raises(ValueError, match="labels"):
        render.render_frames(frames, ["only one"])
    with pytest.raises(ValueError):
        render.render_frames(frames[0])
    with pytest.raises(ValueError, match="frame 2"):
        bad = frames.copy()
        bad[2, 1, 1] = 12
        render.render_frames(bad)
    assert render.render_frames(np.zeros((0, 3, 3), np.uint8)) == []


def read_gif(path) -> list[np.ndarray]:
    with Image.open(path) as gif:
        frames = []
        for index in range(gif.n_frames):
            gif.seek(index)
            frames.append(np.asarray(gif.convert("RGB")))
        return frames


def test_save_gif_keeps_one_frame_per_image_even_when_frames_repeat(tmp_path):
    images = render.render_frames(make_frames(), scale=4)
    images = [images[0], images[0], *images, images[-1], images[-1]]
    path = tmp_path / "run.gif"
    render.save_gif(images, path)
    with Image.open(path) as gif:
        assert gif.n_frames == len(images) == 9
        assert gif.info.get("loop") == 0
        assert gif.info.get("duration") == 80
    for read, image in zip(read_gif(path), images, strict=True):
        assert np.array_equal(read, pixels(image))


def test_save_gif_with_many_colours(tmp_path):
    field = np.add.outer(np.arange(30.0), np.arange(40.0))
    images = [render.render_distance(field, scale=3)] * 3
    path = tmp_path / "heat.gif"
    render.save_gif(images, path, duration_ms=200)
    with Image.open(path) as gif:
        assert gif.n_frames == 3
        assert gif.info.get("duration") == 200


def test_save_gif_single_image(tmp_path):
    path = tmp_path / "one.gif"
    render.save_gif([render.render_lattice(make_lattice(), scale=2)], path)
    with Image.open(path) as gif:
        assert gif.n_frames == 1


def test_save_gif_refuses_to_overwrite(tmp_path):
    images = render.render_frames(make_frames(), scale=2)
    path = tmp_path / "run.gif"
    path.write_bytes(b"keep me")
    with pytest.raises(FileExistsError, match=r"run\.gif") as raised:
        render.save_gif(images, path)
    assert "\n" not in str(raised.value)
    assert path.read_bytes() == b"keep me"
    render.save_gif(images, path, overwrite=True)
    with Image.open(path) as gif:
        assert gif.n_frames == len(images)


def test_save_gif_checks_its_input(tmp_path):
    with pytest.raises(ValueError):
        render.save_gif([], tmp_path / "none.gif")
    small, large = Image.new("RGB", (2, 2)), Image.new("RGB", (3, 3))
    with pytest.raises(ValueError, match="size"):
        render.save_gif([small, large], tmp_path / "sizes.gif")
    with pytest.raises(ValueError, match="duration"):
        render.save_gif([small], tmp_path / "fast.gif", duration_ms=0)
    assert not list(tmp_path.iterdir())


# save_png --------------------------------------------------------------------------


def test_save_png_round_trip_and_overwrite_rule(tmp_path):
    image = render.render_overlay(make_lattice(), {"PATHP+D": LOW_ROUTE}, scale=4)
    path = tmp_path / "overlay.png"
    render.save_png(image, path)
    with Image.open(path) as read:
        assert np.array_equal(np.asarray(read.convert("RGB")), pixels(image))
    with pytest.raises(FileExistsError, match=r"overlay\.png"):
        render.save_png(image, path)
    render.save_png(render.render_lattice(make_lattice(), scale=1), str(path), overwrite=True)
    with Image.open(path) as read:
        assert read.size == (12, 8)


# With the planner ------------------------------------------------------------------


def test_pictures_of_a_plan(capsys):
    caplan = pytest.importorskip("caplan")
    grid = np.zeros((20, 30), np.uint8)
    grid[0, :] = grid[-1, :] = grid[:, 0] = grid[:, -1] = 1
    grid[4:16, 14:17] = 2
    start, goal = (3, 10), (26, 10)
    result = caplan.plan(grid, start=start, goal=goal, variant="PATHP+D")
    route = result.route
    assert route is not None

    scale = render.cell_scale(30, 20)
    image = render.render_overlay(result.lattice, {"PATHP+D": route}, labels=False)
    assert image.size == (30 * scale, 20 * scale)
    assert centre(image, *start, scale) == STATE_COLOURS[5]
    assert centre(image, *goal, scale) == STATE_COLOURS[6]
    for x, y in route[1:-1].tolist():
        assert centre(image, x, y, scale) == ROUTE_COLOURS["PATHP+D"]
    assert centre(image, 15, 10, scale) == STATE_COLOURS[2]

    heat = render.render_distance(result.goal_distance, result.lattice)
    assert centre(heat, *goal, scale) == DISTANCE_COLOURS[0]
    assert centre(heat, 15, 10, scale) == STATE_COLOURS[2]
    assert centre(heat, 0, 0, scale) == STATE_COLOURS[1]
    assert capsys.readouterr() == ("", "")
