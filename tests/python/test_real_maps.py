"""Real maps on the command line: the map frame in ``plan --json`` and ``--units m``,
``--robot-radius``, simulate's clearance from the robot's body, ``--route FILE``, the
shading warnings, ``--walls auto``, ``compare --scen`` against the Moving AI optima,
``--scale`` and the numbers in the tables.

Every expected number here is computed independently of caplan: the map frame from the
ROS yaml (PyYAML) and its image (PIL), the enlargement by brute force over exact
fractions, yaws from the route's moves, regions by a breadth-first search of our own.
"""

from __future__ import annotations

import csv
import itertools
import json
import math
import re
from collections import deque
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest
import yaml
from click.testing import CliRunner
from PIL import Image

import caplan
from caplan.cli import main
from caplan.cli.show import quantity
from caplan.codes import FREE, GOAL, OBSTACLE, SHADED, START, WALL
from caplan.io import Scenario, check_scenarios, read_movingai_scen

MAPS = Path(__file__).resolve().parents[2] / "maps"

# A stretch of the turtlebot3 world's floor: a straight route (165, 200) -> (185, 200),
# and a longer one past the pillars with diagonal moves and turns.
NEAR = ((165, 200), (185, 200))
PAST_PILLARS = ((160, 182), (235, 182))


def invoke(*arguments: object) -> tuple[int, str, str]:
    """Exit code, stdout and stderr of ``caplan ARGUMENTS``."""
    result = CliRunner().invoke(main, [str(argument) for argument in arguments])
    return result.exit_code, result.stdout, result.stderr


def one_error_line(stderr: str) -> str:
    lines = stderr.strip().splitlines()
    assert len(lines) == 1, stderr
    assert lines[0].startswith("caplan: error: "), lines[0]
    return lines[0]


def warning_lines(stderr: str) -> list[str]:
    return [line for line in stderr.splitlines() if line.startswith("caplan: warning:")]


def point(cell: tuple[int, int]) -> str:
    return f"{cell[0]},{cell[1]}"


def as_json(*arguments: object, codes: tuple[int, ...] = (0,)) -> dict:
    code, out, err = invoke(*arguments, "--json")
    assert code in codes, (code, err)
    return json.loads(out)


def write_movingai(path: Path, rows: list[str]) -> Path:
    header = f"type octile\nheight {len(rows)}\nwidth {len(rows[0])}\nmap\n"
    path.write_text(header + "\n".join(rows) + "\n")
    return path


def room_rows(width: int = 30, height: int = 20) -> list[str]:
    """A room whose only blocked cells are its border: read with ``--walls none`` the
    border is one obstacle cluster, and shading fills most of the room."""
    return (
        ["@" * width] + ["@" + "." * (width - 2) + "@" for _ in range(height - 2)] + ["@" * width]
    )


def smallest_inflation(radius: str | float, cell: str | float) -> int:
    """The smallest n with (n + 1/2) x cell >= radius, exactly, by counting up."""
    r, c = Fraction(str(radius)), Fraction(str(cell))
    n = 0
    while (n + Fraction(1, 2)) * c < r:
        n += 1
    return n


class Frame:
    """A ROS map's frame read from its yaml and image, without caplan."""

    def __init__(self, yaml_path: Path) -> None:
        keys = yaml.safe_load(yaml_path.read_text())
        self.resolution = float(keys["resolution"])
        self.ox, self.oy = float(keys["origin"][0]), float(keys["origin"][1])
        with Image.open(yaml_path.parent / keys["image"]) as image:
            self.width, self.height = image.size

    def metres(self, cx: int, cy: int) -> tuple[float, float]:
        res = self.resolution
        return self.ox + (cx + 0.5) * res, self.oy + (self.height - 1 - cy + 0.5) * res

    def cell(self, x: float, y: float) -> tuple[int, int]:
        res = self.resolution
        return (
            math.floor((x - self.ox) / res),
            self.height - 1 - math.floor((y - self.oy) / res),
        )


def expected_yaws(route: list[list[int]]) -> list[float]:
    moves = [(b[0] - a[0], b[1] - a[1]) for a, b in itertools.pairwise(route)]
    headings = [math.atan2(-dy, dx) for dx, dy in moves]
    return [*headings, headings[-1]]


def same_angle(a: float, b: float) -> bool:
    return abs(math.remainder(a - b, 2 * math.pi)) < 1e-9


def regions(blocked: np.ndarray) -> list[list[tuple[int, int]]]:
    """The 8-connected regions of a boolean grid, as lists of (y, x)."""
    seen = np.zeros_like(blocked, bool)
    height, width = blocked.shape
    found = []
    for y0, x0 in zip(*np.nonzero(blocked), strict=True):
        if seen[y0, x0]:
            continue
        seen[y0, x0] = True
        queue, cells = deque([(int(y0), int(x0))]), []
        while queue:
            y, x = queue.popleft()
            cells.append((y, x))
            for dy in (-1, 0, 1):
                for dx in (-1, 0, 1):
                    ny, nx = y + dy, x + dx
                    inside = 0 <= ny < height and 0 <= nx < width
                    if inside and blocked[ny, nx] and not seen[ny, nx]:
                        seen[ny, nx] = True
                        queue.append((ny, nx))
        found.append(cells)
    return found


def shaded_share(grid: np.ndarray, inflate: int = 1) -> float:
    lattice = caplan.preprocess(grid, variant="PATHP+D+S", inflate=inflate)
    shaded = int(np.count_nonzero(lattice == SHADED))
    free = int(np.count_nonzero(lattice == FREE))
    return shaded / (shaded + free) if shaded + free else 0.0


@pytest.fixture(scope="module")
def turtlebot(sample_data: Path) -> Path:
    return sample_data / "ros" / "turtlebot3_world" / "map.yaml"


@pytest.fixture(scope="module")
def dao(sample_data: Path) -> Path:
    return sample_data / "movingai" / "dao"


@pytest.fixture(scope="module")
def arena(dao: Path) -> Path:
    return dao / "arena.map"


@pytest.fixture(scope="module")
def berlin(sample_data: Path) -> Path:
    return sample_data / "movingai" / "street" / "Berlin_0_256.map"


# 1. The map frame in plan --json --------------------------------------------------------


def test_plan_json_has_the_map_frame_options_and_warnings(turtlebot):
    start, goal = PAST_PILLARS
    data = as_json("plan", turtlebot, "--start", point(start), "--goal", point(goal))
    frame = Frame(turtlebot)
    assert data["map"]["origin"] == [frame.ox, frame.oy, 0.0]
    assert data["map"]["cell_size"] == frame.resolution
    assert (data["map"]["width"], data["map"]["height"]) == (frame.width, frame.height)
    assert data["map"]["walls"] == "border"
    assert data["options"]["inflate"] == 1
    assert data["warnings"] == []
    assert len(data["route_m"]) == len(data["route"]) > 2


def test_route_m_is_every_cell_centre_in_the_yaml_frame(ros_map):
    """Any ROS map: a route between two far cells, each cell's centre by hand."""
    grid = caplan.load_map(ros_map).grid
    lattice = caplan.preprocess(grid, variant="PATHP+D", inflate=1)
    ys, xs = np.nonzero(lattice == FREE)
    options = caplan.PlanOptions("PATHP+D", inflate=1)
    # Of a few free cells, the one reaching the most others; the goal the farthest.
    fields = {}
    for index in np.linspace(0, len(xs) - 1, 9).astype(int):
        cell = (int(xs[index]), int(ys[index]))
        fields[cell] = caplan.goal_distance(grid, cell, options=options)
    start = max(fields, key=lambda cell: int(np.isfinite(fields[cell]).sum()))
    field = np.where(np.isfinite(fields[start]), fields[start], -1.0)
    gy, gx = np.unravel_index(int(np.argmax(field)), field.shape)
    arguments = ("--start", point(start), "--goal", f"{gx},{gy}", "--variant", "d")
    data = as_json("plan", ros_map, *arguments)
    frame = Frame(ros_map)
    assert data["found"] and len(data["route"]) >= 2
    assert len(data["route_m"]) == len(data["route"])
    for (cx, cy), (x, y) in zip(data["route"], data["route_m"], strict=True):
        ex, ey = frame.metres(cx, cy)
        assert x == pytest.approx(ex, abs=1e-9) and y == pytest.approx(ey, abs=1e-9)


def test_route_m_follows_the_yamls_origin(turtlebot, tmp_path):
    """The same image under another origin (with a yaw, carried but not applied)."""
    image = tmp_path / "world.pgm"
    image.write_bytes((turtlebot.parent / "map.pgm").read_bytes())
    moved = tmp_path / "moved.yaml"
    moved.write_text(
        "image: world.pgm\nresolution: 0.05\norigin: [1.5, -2.25, 0.3]\n"
        "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n"
    )
    start, goal = PAST_PILLARS
    ends = ("--start", point(start), "--goal", point(goal))
    data = as_json("plan", moved, *ends)
    original = as_json("plan", turtlebot, *ends)
    assert data["map"]["origin"] == [1.5, -2.25, 0.3]
    assert data["route"] == original["route"]
    frame = Frame(moved)
    for (cx, cy), (x, y), (x0, y0) in zip(
        data["route"], data["route_m"], original["route_m"], strict=True
    ):
        ex, ey = frame.metres(cx, cy)
        assert x == pytest.approx(ex, abs=1e-9) and y == pytest.approx(ey, abs=1e-9)
        assert x - x0 == pytest.approx(11.5) and y - y0 == pytest.approx(7.75)
    # --units m reads points in the moved frame.
    sx, sy = frame.metres(*start)
    gx, gy = frame.metres(*goal)
    by_metres = as_json(
        "plan", moved, "--units", "m", "--start", f"{sx},{sy}", "--goal", f"{gx},{gy}"
    )
    assert by_metres["start"] == list(start) and by_metres["goal"] == list(goal)


def test_no_route_gives_no_route_m_and_writes_no_route(turtlebot, tmp_path):
    start, goal = NEAR
    route = tmp_path / "route.csv"
    code, out, err = invoke(
        "plan", turtlebot, "--start", point(start), "--goal", point(goal),
        "--robot-radius", "1.0", "--route", route, "--json",
    )  # fmt: skip
    assert code == 1
    data = json.loads(out)
    assert data["options"]["inflate"] == 20 and data["found"] is False
    assert "route_m" in data and data["route_m"] is None
    assert not route.exists() and "wrote" not in err


def test_route_m_with_the_origin_at_zero(tmp_path):
    """E3 has a cell size but no origin: (0, 0, 0), cell centres from the bottom-left."""
    data = as_json("plan", MAPS / "E3.png")
    height, size = data["map"]["height"], data["map"]["cell_size"]
    assert data["map"]["origin"] == [0.0, 0.0, 0.0] and size == 0.07
    for (cx, cy), (x, y) in zip(data["route"], data["route_m"], strict=True):
        assert x == pytest.approx((cx + 0.5) * size) and y == pytest.approx(
            (height - cy - 0.5) * size
        )


def test_no_route_m_without_a_cell_size(arena):
    data = as_json("plan", arena, "--start", "19,26", "--goal", "44,30")
    assert "route_m" not in data
    assert data["map"]["cell_size"] is None and data["map"]["origin"] == [0.0, 0.0, 0.0]
    assert data["warnings"] == [] and data["found"]


# 2. --units m -----------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("start_m", "goal_m"),
    [((-1.73, -0.81), (-0.73, -0.81)), ((-2.0, -0.86), (1.71, -0.02))],
)
def test_metres_pick_the_cell_holding_the_point(turtlebot, start_m, goal_m):
    frame = Frame(turtlebot)
    data = as_json(
        "plan", turtlebot, "--units", "m",
        "--start", f"{start_m[0]},{start_m[1]}", "--goal", f"{goal_m[0]},{goal_m[1]}",
    )  # fmt: skip
    assert tuple(data["start"]) == frame.cell(*start_m)
    assert tuple(data["goal"]) == frame.cell(*goal_m)
    # The chosen cell's centre is within half a cell of the point asked for.
    for cell, asked in ((data["start"], start_m), (data["goal"], goal_m)):
        centre = frame.metres(*cell)
        assert abs(centre[0] - asked[0]) <= frame.resolution / 2 + 1e-12
        assert abs(centre[1] - asked[1]) <= frame.resolution / 2 + 1e-12


def test_metres_and_cells_give_the_same_plan(turtlebot):
    start, goal = NEAR
    frame = Frame(turtlebot)
    in_cells = as_json("plan", turtlebot, "--start", point(start), "--goal", point(goal))
    sx, sy = frame.metres(*start)
    gx, gy = frame.metres(*goal)
    in_metres = as_json(
        "plan", turtlebot, "--units", "m", "--start", f"{sx},{sy}", "--goal", f"{gx},{gy}"
    )
    assert in_metres["route"] == in_cells["route"]


@pytest.mark.parametrize("outside", ["9.3,0", "0,-10.01", "-10.2,-5", "0,9.25", "1000,1000"])
def test_a_point_outside_the_map_names_its_extent_and_writes_nothing(turtlebot, tmp_path, outside):
    frame = Frame(turtlebot)
    route, picture = tmp_path / "route.csv", tmp_path / "route.png"
    code, out, err = invoke(
        "plan", turtlebot, "--units", "m", "--start", outside, "--goal", "-0.73,-0.81",
        "--route", route, "-o", picture,
    )  # fmt: skip
    assert code == 2
    line = one_error_line(err)
    assert outside in line and "outside" in line
    right = frame.ox + frame.width * frame.resolution
    top = frame.oy + frame.height * frame.resolution
    assert f"x {frame.ox:g} to {right:g} m" in line
    assert f"y {frame.oy:g} to {top:g} m" in line
    assert not route.exists() and not picture.exists()
    assert out == ""


@pytest.mark.parametrize("value", ["nan,0", "0,nan", "inf,0", "a,b", "1", "1,2,3", "-inf,-inf"])
def test_metres_must_be_two_finite_numbers(turtlebot, value):
    code, _, err = invoke("plan", turtlebot, "--units", "m", "--start", value, "--goal", "0,0")
    assert code == 2
    assert "--start" in one_error_line(err)


@pytest.mark.parametrize("far", ["1e308,0", "-1e308,0", "0,1e308"])
def test_a_point_far_outside_the_map_is_one_line(turtlebot, far):
    code, _, err = invoke("plan", turtlebot, "--units", "m", f"--start={far}", "--goal=-0.73,-0.81")
    assert code == 2, err
    assert "outside the map" in one_error_line(err)


def test_a_point_far_outside_but_representable_is_one_line(turtlebot):
    code, _, err = invoke("plan", turtlebot, "--units", "m", "--start=1e300,0", "--goal=0,0")
    assert code == 2 and "outside the map" in one_error_line(err)


@pytest.mark.parametrize("kind", ["png", "ascii", "movingai"])
def test_metres_need_a_cell_size(tmp_path, arena, kind):
    if kind == "png":
        path = MAPS / "demo.png"
    elif kind == "ascii":
        path = tmp_path / "room.txt"
        path.write_text("S....\n.....\n....G\n")
    else:
        path = arena
    route = tmp_path / "r.csv"
    code, _, err = invoke(
        "plan", path, "--units", "m", "--start", "0.1,0.1", "--goal", "0.2,0.2", "--route", route
    )
    assert code == 2
    assert "cell size" in one_error_line(err)
    assert not route.exists()


# 3. --robot-radius --------------------------------------------------------------------------


RADII = ["0.001", "0.025", "0.0251", "0.05", "0.075", "0.0751", "0.15", "0.175", "0.3", "0.325"]


@pytest.mark.parametrize("cell", ["0.05", "0.07", "0.1", "0.03", "0.025", "0.2"])
def test_inflation_for_is_the_smallest_clear_step(cell):
    for radius in [*RADII, "0.0355", "0.5", "1.05", "2.5"]:
        expected = smallest_inflation(radius, cell)
        assert caplan.api.inflation_for(float(radius), float(cell)) == expected, (radius, cell)


@pytest.mark.parametrize(
    "bad", [0, 0.0, -0.1, -1e-300, math.nan, math.inf, -math.inf, "wide", None]
)
def test_inflation_for_refuses_bad_values(bad):
    with pytest.raises(caplan.ParameterError):
        caplan.api.inflation_for(bad, 0.05)
    with pytest.raises(caplan.ParameterError):
        caplan.api.inflation_for(0.1, bad)


@pytest.mark.parametrize("radius", ["0.025", "0.0251", "0.075", "0.0751", "0.15", "0.175"])
def test_plan_robot_radius_sets_inflate(turtlebot, radius):
    start, goal = NEAR
    data = as_json(
        "plan", turtlebot, "--start", point(start), "--goal", point(goal),
        "--robot-radius", radius, codes=(0, 1),
    )  # fmt: skip
    assert data["options"]["inflate"] == smallest_inflation(radius, "0.05")


def test_compare_and_simulate_robot_radius_set_inflate(turtlebot):
    start, goal = NEAR
    compared = as_json("compare", turtlebot, "--pairs", 2, "--robot-radius", "0.075")
    assert compared["options"]["inflate"] == 1 == smallest_inflation("0.075", "0.05")
    simulated = as_json(
        "simulate", turtlebot, "--start", point(start), "--goal", point(goal),
        "--noise", "none", "--robot-radius", "0.151",
    )  # fmt: skip
    assert simulated["options"]["inflate"] == 3 == smallest_inflation("0.151", "0.05")
    assert simulated["warnings"] == []  # the e-puck's 71 mm fits in 0.151 m


@pytest.mark.parametrize("command", ["plan", "compare", "simulate"])
def test_robot_radius_with_inflate_is_refused(turtlebot, command):
    start, goal = NEAR
    ends = [] if command == "compare" else ["--start", point(start), "--goal", point(goal)]
    code, out, err = invoke(command, turtlebot, *ends, "--robot-radius", "0.1", "--inflate", "2")
    assert code == 2 and out == ""
    line = one_error_line(err)
    assert "--robot-radius" in line and "--inflate" in line


@pytest.mark.parametrize("command", ["plan", "compare", "simulate"])
@pytest.mark.parametrize("radius", ["0", "-0.1", "nan", "inf", "-inf"])
def test_robot_radius_must_be_positive_and_finite(turtlebot, command, radius):
    start, goal = NEAR
    ends = [] if command == "compare" else ["--start", point(start), "--goal", point(goal)]
    code, out, err = invoke(command, turtlebot, *ends, f"--robot-radius={radius}")
    assert code == 2 and out == ""
    assert "radius" in one_error_line(err)


@pytest.mark.parametrize("radius", ["1e300", "1e308"])
def test_a_huge_robot_radius_is_one_short_line_about_the_radius(turtlebot, radius):
    start, goal = NEAR
    code, _, err = invoke(
        "plan", turtlebot, "--start", point(start), "--goal", point(goal), "--robot-radius", radius
    )
    assert code == 2, err
    line = one_error_line(err)
    assert "radius" in line and len(line) < 300, line


@pytest.mark.parametrize(("radius", "cell"), [(1e308, 0.05), (1e300, 1e-300), (0.1, 1e-320)])
def test_inflation_for_of_an_overflowing_ratio_is_a_parameter_error(radius, cell):
    with pytest.raises(caplan.ParameterError):
        caplan.api.inflation_for(radius, cell)


@pytest.mark.parametrize("command", ["plan", "compare"])
def test_robot_radius_needs_a_cell_size(arena, command):
    ends = ["--pairs", 2] if command == "compare" else ["--start", "19,26", "--goal", "44,30"]
    code, out, err = invoke(command, arena, *ends, "--robot-radius", "0.1")
    assert code == 2 and out == ""
    assert "cell size" in one_error_line(err)


@pytest.mark.parametrize("command", ["plan", "compare"])
def test_robot_radius_error_names_only_options_the_command_has(arena, command):
    ends = ["--pairs", 2] if command == "compare" else ["--start", "19,26", "--goal", "44,30"]
    _, _, err = invoke(command, arena, *ends, "--robot-radius", "0.1")
    named = set(re.findall(r"--[a-z][a-z-]*", one_error_line(err)))
    accepted = {option for parameter in main.commands[command].params for option in parameter.opts}
    assert named <= accepted, named - accepted


def test_simulate_robot_radius_uses_the_default_cell_without_one(arena):
    from caplan.simulate import DEFAULT_CELL_SIZE

    data = as_json(
        "simulate", arena, "--start", "19,26", "--goal", "19,29", "--noise", "none",
        "--robot-radius", "0.2", codes=(0, 1),
    )  # fmt: skip
    assert data["map"]["cell_size"] == DEFAULT_CELL_SIZE
    assert data["options"]["inflate"] == smallest_inflation("0.2", DEFAULT_CELL_SIZE)


def test_api_robot_radius(turtlebot):
    data = caplan.load_map(turtlebot)
    start, goal = PAST_PILLARS
    sized = caplan.plan(data.grid, start, goal, robot_radius=0.15, cell_size=0.05)
    steps = caplan.plan(data.grid, start, goal, inflate=3, cell_size=0.05)
    default = caplan.plan(data.grid, start, goal, cell_size=0.05)
    assert sized.enlarged_cells == steps.enlarged_cells != default.enlarged_cells
    assert sized.to_dict()["route"] == steps.to_dict()["route"]
    with pytest.raises(caplan.ParameterError):
        caplan.plan(data.grid, start, goal, robot_radius=0.15, inflate=3, cell_size=0.05)
    with pytest.raises(caplan.ParameterError):
        caplan.plan(data.grid, start, goal, robot_radius=0.15)
    for bad in (0.0, -0.15, math.nan, math.inf):
        with pytest.raises(caplan.ParameterError):
            caplan.plan(data.grid, start, goal, robot_radius=bad, cell_size=0.05)


def test_api_compare_robot_radius(turtlebot):
    grid = caplan.load_map(turtlebot).grid
    pair = [NEAR]
    result = caplan.compare.compare(grid, pairs=pair, robot_radius=0.175, cell_size=0.05)
    assert result.options["inflate"] == 3 == smallest_inflation("0.175", "0.05")
    with pytest.raises(caplan.ParameterError):
        caplan.compare.compare(grid, pairs=pair, robot_radius=0.1)
    with pytest.raises(caplan.ParameterError):
        caplan.compare.compare(grid, pairs=pair, robot_radius=0.1, inflate=1, cell_size=0.05)
    with pytest.raises(caplan.ParameterError):
        caplan.compare.compare(grid, pairs=pair, robot_radius=-1.0, cell_size=0.05)


def test_api_with_robot_radius():
    fields = {"variant": "PATHP"}
    assert caplan.api.with_robot_radius(None, None, fields) is fields
    assert caplan.api.with_robot_radius(0.075, 0.05, fields) == {"variant": "PATHP", "inflate": 1}
    with pytest.raises(caplan.ParameterError):
        caplan.api.with_robot_radius(0.075, 0.05, {"inflate": 0})
    with pytest.raises(caplan.ParameterError):
        caplan.api.with_robot_radius(0.075, None, {})


# 4. simulate's clearance from the robot's body -----------------------------------------------


@pytest.mark.parametrize("diameter", ["0.3", "0.071", "0.2", "0.35"])
def test_simulate_inflates_for_the_robots_body(turtlebot, diameter):
    start, goal = NEAR
    code, out, err = invoke(
        "simulate", turtlebot, "--start", point(start), "--goal", point(goal),
        "--diameter", diameter, "--noise", "none", "--runs", 1, "--json",
    )  # fmt: skip
    assert code in (0, 1), err
    data = json.loads(out)
    radius = Fraction(diameter) / 2
    assert data["options"]["inflate"] == smallest_inflation(str(float(radius)), "0.05")
    assert data["warnings"] == [] and warning_lines(err) == []


def test_simulate_warns_when_inflate_is_too_small_for_the_body(turtlebot):
    start, goal = NEAR
    arguments = [
        "simulate", turtlebot, "--start", point(start), "--goal", point(goal),
        "--diameter", "0.3", "--inflate", "1", "--noise", "none", "--runs", 1,
    ]  # fmt: skip
    code, out, err = invoke(*arguments, "--json")
    assert code == 0, err
    data = json.loads(out)
    assert data["options"]["inflate"] == 1
    assert len(data["warnings"]) == 1 and "0.3" in data["warnings"][0]
    (line,) = warning_lines(err)
    assert line == f"caplan: warning: {data['warnings'][0]}"
    assert "--inflate 3" in line  # the step that would clear a 0.15 m radius
    _, out, err = invoke(*arguments)
    assert len(warning_lines(err)) == 1
    assert "caplan: warning" not in out


def test_simulate_warns_when_robot_radius_is_smaller_than_the_body(turtlebot):
    start, goal = NEAR
    data = as_json(
        "simulate", turtlebot, "--start", point(start), "--goal", point(goal),
        "--robot-radius", "0.01", "--noise", "none",
    )  # fmt: skip
    assert data["options"]["inflate"] == 0
    (note,) = data["warnings"]
    assert "0.071" in note and "--inflate 1" in note  # the e-puck's body needs one step


def test_simulate_takes_metres(turtlebot):
    frame = Frame(turtlebot)
    data = as_json(
        "simulate", turtlebot, "--units", "m", "--start=-1.73,-0.81", "--goal=-0.73,-0.81",
        "--noise", "none",
    )  # fmt: skip
    assert tuple(data["start"]) == frame.cell(-1.73, -0.81) == NEAR[0]
    assert tuple(data["goal"]) == frame.cell(-0.73, -0.81) == NEAR[1]


def test_simulate_with_enough_inflate_does_not_warn(turtlebot):
    start, goal = NEAR
    _, out, err = invoke(
        "simulate", turtlebot, "--start", point(start), "--goal", point(goal),
        "--diameter", "0.3", "--inflate", "3", "--noise", "none", "--json",
    )  # fmt: skip
    assert json.loads(out)["warnings"] == [] and warning_lines(err) == []


# 5. --route FILE ---------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def ros_route(turtlebot, tmp_path_factory):
    """The route past the pillars written as CSV, JSON and YAML, and the plan's JSON."""
    folder = tmp_path_factory.mktemp("routes")
    start, goal = PAST_PILLARS
    files = {suffix: folder / f"route{suffix}" for suffix in (".csv", ".json", ".yaml")}
    plans = []
    for path in files.values():
        plans.append(
            as_json(
                "plan", turtlebot, "--start", point(start), "--goal", point(goal), "--route", path
            )
        )
    assert all(plan["route"] == plans[0]["route"] for plan in plans)
    return plans[0], files, Frame(turtlebot)


def test_route_csv_columns_cells_metres_and_yaws(ros_route):
    plan, files, frame = ros_route
    with files[".csv"].open(newline="") as handle:
        reader = csv.DictReader(handle)
        rows = list(reader)
    assert reader.fieldnames == ["x_m", "y_m", "yaw", "cx", "cy"]
    route = plan["route"]
    assert len(rows) == len(route)
    yaws = expected_yaws(route)
    assert len({round(yaw, 6) for yaw in yaws}) >= 3  # the route turns
    for row, (cx, cy), yaw in zip(rows, route, yaws, strict=True):
        assert (int(row["cx"]), int(row["cy"])) == (cx, cy)
        x, y = frame.metres(cx, cy)
        assert float(row["x_m"]) == pytest.approx(x, abs=1e-9)
        assert float(row["y_m"]) == pytest.approx(y, abs=1e-9)
        assert same_angle(float(row["yaw"]), yaw)


def test_route_json_has_the_poses_and_the_frame(ros_route):
    plan, files, frame = ros_route
    document = json.loads(files[".json"].read_text())
    assert document["frame_id"] == "map"
    assert document["cell_size"] == frame.resolution
    assert document["origin"][:2] == [frame.ox, frame.oy]
    with files[".csv"].open(newline="") as handle:
        rows = list(csv.DictReader(handle))
    assert len(document["poses"]) == len(rows) == len(plan["route"])
    for pose, row in zip(document["poses"], rows, strict=True):
        assert set(pose) == {"x_m", "y_m", "yaw", "cx", "cy"}
        for key in ("x_m", "y_m", "yaw"):
            assert pose[key] == pytest.approx(float(row[key]), abs=1e-12)
        assert (pose["cx"], pose["cy"]) == (int(row["cx"]), int(row["cy"]))


def test_route_yaml_is_a_nav_path(ros_route):
    plan, files, frame = ros_route
    document = yaml.safe_load(files[".yaml"].read_text())
    assert document["header"]["frame_id"] == "map"
    poses = document["poses"]
    route = plan["route"]
    assert len(poses) == len(route)
    for stamped, (cx, cy), yaw in zip(poses, route, expected_yaws(route), strict=True):
        position, q = stamped["pose"]["position"], stamped["pose"]["orientation"]
        x, y = frame.metres(cx, cy)
        assert position["x"] == pytest.approx(x, abs=1e-9)
        assert position["y"] == pytest.approx(y, abs=1e-9)
        norm = math.sqrt(q["x"] ** 2 + q["y"] ** 2 + q["z"] ** 2 + q["w"] ** 2)
        assert norm == pytest.approx(1.0, abs=1e-12)
        assert q["x"] == q["y"] == 0.0
        assert same_angle(2 * math.atan2(q["z"], q["w"]), yaw)


def test_route_without_a_cell_size_is_cells(arena, tmp_path):
    route_csv, route_yaml = tmp_path / "r.csv", tmp_path / "r.yaml"
    data = as_json("plan", arena, "--start", "19,26", "--goal", "44,30", "--route", route_csv)
    as_json("plan", arena, "--start", "19,26", "--goal", "44,30", "--route", route_yaml)
    with route_csv.open(newline="") as handle:
        reader = csv.DictReader(handle)
        rows = list(reader)
    assert reader.fieldnames == ["cx", "cy", "yaw"]
    assert [[int(row["cx"]), int(row["cy"])] for row in rows] == data["route"]
    for row, yaw in zip(rows, expected_yaws(data["route"]), strict=True):
        assert same_angle(float(row["yaw"]), yaw)
    document = yaml.safe_load(route_yaml.read_text())
    positions = [
        (p["pose"]["position"]["x"], p["pose"]["position"]["y"]) for p in document["poses"]
    ]
    assert positions == [tuple(cell) for cell in data["route"]]


def test_route_suffixes_ignore_case_and_yml_is_yaml(turtlebot, tmp_path):
    start, goal = NEAR
    ends = ("--start", point(start), "--goal", point(goal))
    upper, yml = tmp_path / "ROUTE.CSV", tmp_path / "route.yml"
    for path in (upper, yml):
        code, _, err = invoke("plan", turtlebot, *ends, "--route", path)
        assert code == 0, err
        assert f"wrote route {path}" in err
    assert upper.read_text().splitlines()[0] == "x_m,y_m,yaw,cx,cy"
    document = yaml.safe_load(yml.read_text())
    assert document["header"]["frame_id"] == "map" and len(document["poses"]) == 21


def test_a_one_cell_route_has_one_pose(turtlebot, tmp_path):
    route = tmp_path / "route.csv"
    start, _ = NEAR
    code, _, err = invoke(
        "plan", turtlebot, "--start", point(start), "--goal", point(start), "--route", route
    )
    assert code == 0, err
    with route.open(newline="") as handle:
        (row,) = list(csv.DictReader(handle))
    x, y = Frame(turtlebot).metres(*start)
    assert float(row["x_m"]) == pytest.approx(x) and float(row["y_m"]) == pytest.approx(y)
    assert float(row["yaw"]) == 0.0


@pytest.mark.parametrize("name", ["route.txt", "route", "route.csv.bak", "route.xml"])
def test_route_of_an_unknown_suffix_is_refused_before_planning(
    turtlebot, tmp_path, monkeypatch, name
):
    def no_planning(*_arguments, **_options):
        raise AssertionError("planned before the route's suffix was checked")

    monkeypatch.setattr(caplan, "plan", no_planning)
    monkeypatch.setattr(caplan, "trace", no_planning)
    route = tmp_path / name
    start, goal = NEAR
    code, out, err = invoke(
        "plan", turtlebot, "--start", point(start), "--goal", point(goal), "--route", route
    )
    assert code == 2 and out == ""
    assert "route" in one_error_line(err)
    assert not route.exists()
    # Checked before the map is even read.
    code, _, err = invoke("plan", tmp_path / "no-such-map.yaml", "--route", route)
    assert code == 2 and "no such file" not in one_error_line(err)


def test_existing_route_needs_overwrite(turtlebot, tmp_path):
    start, goal = NEAR
    route = tmp_path / "route.csv"
    route.write_text("precious\n")
    ends = ("--start", point(start), "--goal", point(goal))
    code, out, err = invoke("plan", turtlebot, *ends, "--route", route)
    assert code == 2 and out == ""
    assert "--overwrite" in one_error_line(err)
    assert route.read_text() == "precious\n"
    code, _, err = invoke("plan", turtlebot, *ends, "--route", route, "--overwrite")
    assert code == 0, err
    with route.open(newline="") as handle:
        rows = list(csv.DictReader(handle))
    assert len(rows) == 21 and rows[0]["cx"] == "165" and rows[-1]["cx"] == "185"


# 6. Shading warnings -------------------------------------------------------------------------


@pytest.fixture
def room(tmp_path) -> Path:
    return write_movingai(tmp_path / "room.map", room_rows())


def test_plan_warns_when_shading_covers_much_of_the_floor(room):
    ends = ("--start", "3,3", "--goal", "26,16")
    code, out, err = invoke("plan", room, *ends, "--walls", "none")
    assert code == 0
    (line,) = warning_lines(err)
    assert "--walls" in line
    share = re.search(r"(\d+)%", line)
    assert share is not None
    # The share by hand, from the lattice the planner used.
    grid = caplan.load_map(room, walls="none").grid
    lattice = caplan.plan(grid, (3, 3), (26, 16)).lattice
    shaded = np.count_nonzero(lattice == SHADED)
    free = np.count_nonzero(np.isin(lattice, (FREE, START, GOAL, SHADED)))
    assert shaded / free > 0.10
    assert f"{shaded / free:.0%}" in line
    assert "caplan: warning" not in out
    data = as_json("plan", room, *ends, "--walls", "none")
    assert len(data["warnings"]) == 1 and data["warnings"][0] in line
    assert data["map"]["walls"] == "none"


@pytest.mark.parametrize("walls", [None, "auto", "border"])
def test_plan_does_not_warn_when_the_walls_are_told_apart(room, walls):
    option = [] if walls is None else ["--walls", walls]
    code, _, err = invoke("plan", room, "--start", "3,3", "--goal", "26,16", *option)
    assert code == 0 and warning_lines(err) == []
    data = as_json("plan", room, "--start", "3,3", "--goal", "26,16", *option)
    assert data["warnings"] == [] and data["shaded_cells"] == 0


def test_plan_warns_on_a_real_map_read_without_walls(arena):
    ends = ("--start", "19,26", "--goal", "44,30")
    data = as_json("plan", arena, *ends, "--walls", "none")
    assert len(data["warnings"]) == 1 and "--walls" in data["warnings"][0]
    assert as_json("plan", arena, *ends)["warnings"] == []


def test_compare_warns_per_map(arena, tmp_path):
    hall = write_movingai(tmp_path / "hall.map", ["." * 20] * 12)  # nothing to shade
    report = as_json("compare", arena, hall, "--pairs", 3, "--walls", "none")
    assert isinstance(report, list) and len(report) == 2
    warned, clear = report
    assert warned["map"] == str(arena) and clear["map"] == str(hall)
    assert len(warned["warnings"]) == 1 and "--walls" in warned["warnings"][0]
    assert re.search(r"\d+%", warned["warnings"][0])
    assert clear["warnings"] == []
    code, _, err = invoke("compare", arena, hall, "--pairs", 3, "--walls", "none")
    assert code == 0
    (line,) = warning_lines(err)
    assert "arena.map" in line and "hall.map" not in line
    default = as_json("compare", arena, hall, "--pairs", 3)
    assert [report["warnings"] for report in default] == [[], []]


# 7. --walls auto -----------------------------------------------------------------------------


def test_auto_walls_keep_shading_within_a_tenth_ros(ros_map):
    assert shaded_share(caplan.load_map(ros_map).grid) <= 0.10


def test_auto_walls_keep_shading_within_a_tenth_movingai(movingai_map):
    assert shaded_share(caplan.load_map(movingai_map).grid) <= 0.10


@pytest.mark.parametrize("kind", ["ros", "movingai"])
def test_auto_walls_only_add_walls_to_border_walls(sample_data, full_data, kind):
    folder = (full_data if full_data and (full_data / kind).is_dir() else sample_data) / kind
    paths = sorted(folder.glob("*/*.yaml" if kind == "ros" else "*/*.map"))
    assert paths
    for path in paths:
        raw = caplan.load_map(path, walls="none").grid
        border = caplan.border_walls(raw)
        auto = caplan.auto_walls(raw)
        assert np.array_equal(auto > 0, raw > 0), path  # the same cells blocked
        assert np.all(auto[border == WALL] == WALL), path  # border walls stay walls
        assert np.array_equal(auto, caplan.load_map(path).grid), path  # what walls=auto reads


def test_auto_walls_on_berlin_wall_the_large_regions_only(berlin):
    """Berlin's border walls leave shading over a tenth; auto walls the internal regions
    over the size it reports, and no smaller ones."""
    raw = caplan.load_map(berlin, walls="none").grid
    border = caplan.border_walls(raw)
    assert shaded_share(border) > 0.10
    data = caplan.load_map(berlin)
    match = re.fullmatch(r"border and internal regions over (\d+) cells", data.walls)
    assert match is not None, data.walls
    threshold = int(match.group(1))
    auto = data.grid
    internal = regions(border == OBSTACLE)
    assert internal
    walled = 0
    for cells in internal:
        codes = {int(auto[y, x]) for y, x in cells}
        assert codes == ({WALL} if len(cells) > threshold else {OBSTACLE}), len(cells)
        walled += len(cells) > threshold
    assert walled >= 1
    assert shaded_share(auto) <= 0.10


def u_room() -> np.ndarray:
    """A 12 x 16 floor with a U of 16 obstacle cells open at the top."""
    grid = np.zeros((12, 16), np.uint8)
    grid[3:9, 5] = grid[3:9, 10] = OBSTACLE
    grid[8, 5:11] = OBSTACLE
    return grid


def test_auto_walls_make_an_internal_u_a_wall_only_for_a_small_share():
    grid = u_room()
    share = shaded_share(grid, inflate=0)
    assert 0.02 < share < 0.9  # the U shades some of the floor
    kept = caplan.auto_walls(grid, inflate=0, share=share + 0.01)
    assert np.array_equal(kept, grid)
    walled = caplan.auto_walls(grid, inflate=0, share=share - 0.01)
    assert np.array_equal(walled == WALL, grid == OBSTACLE)
    assert shaded_share(walled, inflate=0) == 0.0
    # A straight bar shades nothing: however small the share, it stays an obstacle.
    bar = np.zeros((12, 16), np.uint8)
    bar[6, 3:12] = OBSTACLE
    assert shaded_share(bar, inflate=0) == 0.0
    assert np.array_equal(caplan.auto_walls(bar, inflate=0, share=0.0), bar)


@pytest.mark.parametrize("share", [-0.01, 1.01, math.nan, 2.0])
def test_auto_walls_share_is_a_fraction(share):
    with pytest.raises(caplan.ParameterError):
        caplan.auto_walls(u_room(), share=share)


@pytest.mark.parametrize("inflate", [-1, 2**64])
def test_auto_walls_inflate_is_checked_like_plans(inflate):
    with pytest.raises(caplan.ParameterError, match="inflate"):
        caplan.plan(u_room(), (0, 0), (15, 11), inflate=inflate)
    with pytest.raises(caplan.ParameterError, match="inflate"):
        caplan.auto_walls(u_room(), inflate=inflate)


@pytest.mark.parametrize("share", [0.0, 1.0])
def test_auto_walls_share_bounds_are_allowed(share):
    walled = caplan.auto_walls(u_room(), inflate=0, share=share)
    assert np.array_equal(walled > 0, u_room() > 0)
    assert np.any(walled == WALL) == (share == 0.0)


# 8. compare --scen -----------------------------------------------------------------------


def test_scen_of_another_map_is_one_line_naming_both(dao, arena):
    code, out, err = invoke("compare", arena, "--scen", dao / "den312d.map.scen")
    assert code == 2 and out == ""
    line = one_error_line(err)
    assert "den312d.map (65 x 81)" in line and "arena.map (49 x 49)" in line


def test_scen_of_the_right_name_but_wrong_size(arena, tmp_path):
    scen = tmp_path / "arena.map.scen"
    scen.write_text("version 1\n0\tarena.map\t50\t49\t19\t26\t19\t29\t3.0\n")
    code, out, err = invoke("compare", arena, "--scen", scen)
    assert code == 2 and out == ""
    line = one_error_line(err)
    assert "50 x 49" in line and "49 x 49" in line


def test_every_map_is_checked_before_any_is_planned(dao, arena, tmp_path):
    table = tmp_path / "runs.csv"
    code, out, err = invoke(
        "compare", arena, dao / "den312d.map", "--scen", dao / "arena.map.scen", "--csv", table
    )
    assert code == 2 and out == "" and not table.exists()
    assert "den312d.map" in one_error_line(err)


@pytest.fixture(scope="module")
def arena_optimal(dao, arena):
    """compare --scen on arena as Moving AI plans: no enlargement, no corner cutting."""
    return as_json(
        "compare", arena, "--scen", dao / "arena.map.scen", "--inflate", 0, "--no-corner-cutting"
    )


def test_suboptimality_is_the_length_in_cells_over_the_optimal(arena_optimal, dao):
    scenarios = read_movingai_scen(dao / "arena.map.scen")
    runs = arena_optimal["runs"]
    assert len(runs) == len(scenarios)
    for run, scenario in zip(runs, scenarios, strict=True):
        assert tuple(run["start"]) == scenario.start and tuple(run["goal"]) == scenario.goal
        for result in run["results"].values():
            assert result["found"]
            cells = result["lateral"] + math.sqrt(2) * result["diagonal"]
            assert result["optimal_length"] == pytest.approx(scenario.optimal_length)
            assert result["suboptimality"] == pytest.approx(
                cells / scenario.optimal_length - 1, abs=1e-12
            )
    for variant, total in arena_optimal["totals"].items():
        rows = [run["results"][variant] for run in runs]
        cells = sum(row["lateral"] + math.sqrt(2) * row["diagonal"] for row in rows)
        optimal = sum(row["optimal_length"] for row in rows)
        assert total["suboptimality"] == pytest.approx(cells / optimal - 1, abs=1e-9)


def test_pathp_d_is_never_shorter_than_the_moving_ai_optimum(arena_optimal):
    for run in arena_optimal["runs"]:
        assert run["results"]["PATHP+D"]["suboptimality"] >= -1e-9, run
    assert arena_optimal["totals"]["PATHP+D"]["suboptimality"] >= -1e-9
    # PATHP's 1/1 costs take diagonals freely: longer than optimal overall.
    assert arena_optimal["totals"]["PATHP"]["suboptimality"] > 1e-3


def test_summary_prints_the_totals_not_the_runs(dao, arena):
    arguments = ("compare", arena, "--scen", dao / "arena.map.scen", "--pairs", 10)
    code, full, _ = invoke(*arguments)
    assert code == 0 and ": runs" in full and ": totals" in full
    code, summary, _ = invoke(*arguments, "--summary")
    assert code == 0
    assert ": totals" in summary and ": runs" not in summary
    assert "subopt." in summary and "PATHP+D+S" in summary
    assert len(summary.splitlines()) < len(full.splitlines())


def test_csv_rows_with_and_without_routes(dao, arena, tmp_path):
    """A scenario file whose first pair has no route (default enlargement) still writes
    every row, the metric columns empty where there is no route."""
    scenarios = read_movingai_scen(dao / "arena.map.scen")
    grid = caplan.load_map(arena).grid
    found = caplan.compare.compare(grid, pairs=[(s.start, s.goal) for s in scenarios])
    missing = [run.index for run in found.runs if not any(r["found"] for r in run.results.values())]
    complete = [run.index for run in found.runs if run.found_by_all]
    assert missing and len(complete) >= 2
    lines = (dao / "arena.map.scen").read_text().splitlines()
    chosen = [missing[0], complete[0], complete[1]]
    scen = tmp_path / "arena.map.scen"
    scen.write_text("\n".join([lines[0], *(lines[1 + index] for index in chosen)]) + "\n")
    table = tmp_path / "runs.csv"
    code, _, err = invoke("compare", arena, "--scen", scen, "--csv", table)
    assert code == 0, err
    with table.open(newline="") as handle:
        reader = csv.DictReader(handle)
        rows = list(reader)
    columns = reader.fieldnames
    assert "length_cells" in columns and "length_m" not in columns
    for column in ("distance", "rotations", "optimal_length", "suboptimality", "found"):
        assert column in columns
    assert len(rows) == 3 * 3
    for row in rows[:3]:  # the pair without a route, in each variant
        assert row["found"] == "False" and row["distance"] == "" and row["length_cells"] == ""
    for row in rows[3:]:
        assert row["found"] == "True"
        assert float(row["length_cells"]) == pytest.approx(
            int(row["lateral"]) + math.sqrt(2) * int(row["diagonal"])
        )
        assert float(row["suboptimality"]) == pytest.approx(
            float(row["length_cells"]) / float(row["optimal_length"]) - 1
        )


def test_csv_of_a_map_with_a_cell_size_has_length_in_metres(turtlebot, tmp_path):
    table = tmp_path / "runs.csv"
    code, _, err = invoke("compare", turtlebot, "--pairs", 3, "--csv", table)
    assert code == 0, err
    with table.open(newline="") as handle:
        reader = csv.DictReader(handle)
        rows = list(reader)
    assert "length_m" in reader.fieldnames and "length_cells" not in reader.fieldnames
    assert len(rows) == 9
    for row in rows:
        cells = int(row["lateral"]) + math.sqrt(2) * int(row["diagonal"])
        assert float(row["length_m"]) == pytest.approx(cells * 0.05)


def test_check_scenarios_api():
    s = Scenario(0, "maps/dao/Arena.map", 49, 49, (1, 1), (2, 2), 1.0)
    check_scenarios([s], "arena.map", 49, 49)  # folders and case do not matter
    check_scenarios([s], "other/ARENA.MAP", 49, 49)
    check_scenarios([], "anything.map", 1, 1)
    with pytest.raises(caplan.InvalidMapError, match=r"Arena\.map \(49 x 49\).*den312d\.map"):
        check_scenarios([s], "den312d.map", 65, 81, source="x.scen")
    with pytest.raises(caplan.InvalidMapError, match=r"49 x 49.*49 x 50"):
        check_scenarios([s], "arena.map", 49, 50)
    later = Scenario(1, "arena.map", 48, 49, (1, 1), (2, 2), 1.0)
    with pytest.raises(caplan.InvalidMapError, match="48 x 49"):
        check_scenarios([s, later], "arena.map", 49, 49)


# 9. --scale ------------------------------------------------------------------------------------


def picture_size(path: Path) -> tuple[int, int]:
    with Image.open(path) as image:
        return image.size


def test_plan_pictures_grow_with_scale(arena, tmp_path):
    sizes = {}
    for scale in (1, 3, 5):
        picture, animation = tmp_path / f"p{scale}.png", tmp_path / f"a{scale}.gif"
        code, _, err = invoke(
            "plan", arena, "--start", "19,26", "--goal", "44,30",
            "--scale", scale, "-o", picture, "--animate", animation,
        )  # fmt: skip
        assert code == 0, err
        sizes[scale] = (picture_size(picture), picture_size(animation))
        with Image.open(animation) as gif:
            assert gif.n_frames > 5
    for kind in (0, 1):
        (w1, h1), (w3, h3), (w5, h5) = (sizes[scale][kind] for scale in (1, 3, 5))
        assert w1 < w3 < w5 and h1 < h3 < h5
        assert w3 >= 49 * 3 and w5 >= 49 * 5


def test_simulate_picture_grows_with_scale(arena, tmp_path):
    sizes = []
    for scale in (2, 10):  # the caption keeps the picture at least about 400 wide
        picture = tmp_path / f"s{scale}.png"
        code, _, err = invoke(
            "simulate", arena, "--start", "19,26", "--goal", "19,29", "--noise", "none",
            "--scale", scale, "-o", picture,
        )  # fmt: skip
        assert code == 0, err
        sizes.append(picture_size(picture))
    (w2, h2), (w10, h10) = sizes
    assert w2 < w10 and h2 < h10 and w10 >= 49 * 10 and h10 >= 49 * 10


# 10. Numbers in tables ------------------------------------------------------------------------


def test_plan_table_separates_thousands(berlin):
    ends = ("--start", "9,25", "--goal", "245,251")
    data = as_json("plan", berlin, *ends)
    assert data["enlarged_cells"] > 999 and data["shaded_cells"] > 999
    code, out, _ = invoke("plan", berlin, *ends)
    assert code == 0
    assert f"{data['enlarged_cells']:,} / {data['shaded_cells']:,}" in out
    assert re.search(r"\d,\d{3}", out)
    assert "e+" not in out and "e-0" not in out


def test_compare_and_simulate_tables_have_no_exponents(berlin, dao, turtlebot):
    code, out, _ = invoke(
        "compare", berlin, "--scen", berlin.with_suffix(".map.scen"), "--pairs", 150
    )
    assert code == 0
    assert re.search(r"\d{1,3},\d{3}", out)  # the totals run into thousands
    assert "e+" not in out
    start, goal = NEAR
    ends = ("--start", point(start), "--goal", point(goal), "--noise", "none")
    for runs in (1, 3):
        code, out, _ = invoke("simulate", turtlebot, *ends, "--runs", runs)
        assert code == 0 and "e+" not in out and "e-" not in out


def test_compare_totals_fit_80_columns_without_cutting_numbers(berlin, monkeypatch):
    from caplan.cli import show

    monkeypatch.setattr(show.stdout, "_width", 80)
    code, out, _ = invoke("compare", berlin, "--scen", berlin.with_suffix(".map.scen"), "--summary")
    assert code == 0
    assert "…" not in out, out


@pytest.mark.parametrize(
    ("value", "unit", "text"),
    [
        (3364730.0, "", "3,364,730"),
        (1234.0, "", "1,234"),
        (-1234567.0, "", "-1,234,567"),
        (999.0, "", "999"),
        (1234.5678, "", "1,234.57"),
        (3.86, "m", "3.86 m"),
        (486.5, "", "486.5"),
        (0.0012345, "m", "0.00123 m"),
        (0.5, "ms", "0.5 ms"),
        (2.0, "ms", "2 ms"),
        (0.0, "", "0"),
        (math.inf, "", "∞"),
        (-math.inf, "m", "-∞ m"),
        (math.nan, "", "—"),
    ],
)
def test_quantity_examples(value, unit, text):
    assert quantity(value, unit) == text


def test_quantity_never_writes_an_exponent_for_large_numbers():
    for exponent in range(0, 300, 7):
        for mantissa in (1.0, 1.5, 9.87654321):
            text = quantity(mantissa * 10.0**exponent)
            assert "e" not in text, text
            assert float(text.replace(",", "")) == pytest.approx(
                mantissa * 10.0**exponent, rel=1e-2
            )
