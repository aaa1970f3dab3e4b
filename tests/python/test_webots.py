"""The Webots export: the world file, and the controller run against a stand-in of
Webots' ``controller`` module (``webots_standin/controller.py``) that integrates the
e-puck's kinematics in Webots' frame. Webots itself is not run."""

from __future__ import annotations

import importlib.util
import json
import math
import re
import sys
from pathlib import Path
from types import ModuleType

import numpy as np
import pytest
from click.testing import CliRunner

import caplan
from caplan import _core
from caplan.cli import main
from caplan.simulate import Controller, Robot, simulate
from caplan.webots import (
    BASIC_TIME_STEP_MS,
    CONTROLLER_NAME,
    export_webots,
    map_pose,
    world_pose,
    world_text,
)

MAPS = Path(__file__).resolve().parents[2] / "maps"
STANDIN = Path(__file__).resolve().parent / "webots_standin"
NUMBER = r"(-?[0-9.]+(?:e-?[0-9]+)?)"


@pytest.fixture(scope="module")
def demo() -> caplan.MapData:
    return caplan.load_map(MAPS / "demo.png")


@pytest.fixture
def standin(monkeypatch: pytest.MonkeyPatch) -> ModuleType:
    """The stand-in ``controller`` module, importable as Webots' own."""
    monkeypatch.syspath_prepend(str(STANDIN))
    monkeypatch.delitem(sys.modules, "controller", raising=False)
    import controller

    yield controller
    sys.modules.pop("controller", None)


def parse_boxes(text: str) -> list[tuple[float, float, float, float, str]]:
    """``(centre x, centre y, size x, size y, name)`` of every Solid box in a world."""
    pattern = re.compile(
        r"Solid \{\s*translation "
        + NUMBER
        + " "
        + NUMBER
        + r" \S+.*?size "
        + NUMBER
        + " "
        + NUMBER
        + r" \S+.*?name \"([^\"]+)\"",
        re.S,
    )
    return [
        (float(x), float(y), float(sx), float(sy), name)
        for x, y, sx, sy, name in pattern.findall(text)
    ]


def parse_epuck(text: str) -> tuple[float, float, float]:
    block = text[text.index("E-puck {") :]
    x, y = (float(v) for v in re.search(r"translation " + NUMBER + " " + NUMBER, block).groups())
    yaw = float(re.search(r"rotation 0 0 1 " + NUMBER, block).group(1))
    return x, y, yaw


def test_map_and_world_poses_are_inverse() -> None:
    arena = (4.9, 3.15)
    for pose in [(0.245, 0.315, 0.0), (4.5, 3.0, 1.0), (2.0, 0.1, -2.5)]:
        back = map_pose(*world_pose(*pose, arena), arena)
        assert back == pytest.approx(pose)
    # The map's y grows downwards, the world's y upwards; θ turns the other way.
    assert world_pose(0.0, 0.0, math.pi / 2, arena) == pytest.approx((-2.45, 1.575, -math.pi / 2))


def test_the_world_holds_the_map(demo: caplan.MapData) -> None:
    size = 0.07
    text = world_text(demo.grid, demo.start, 0.3, cell_size=size, title="demo")
    lines = text.splitlines()
    assert lines[0] == "#VRML_SIM R2023b utf8"
    assert sum(line.startswith("EXTERNPROTO") for line in lines) == 4
    assert "E-puck.proto" in text and f"basicTimeStep {BASIC_TIME_STEP_MS}" in text
    height, width = demo.grid.shape
    assert f"floorSize {width * size:g} {height * size:g}" in text
    boxes = parse_boxes(text)
    assert len(boxes) == len(_core.solid_boxes(demo.grid)) > 0
    # Rasterise the boxes back onto the grid: exactly the wall and obstacle cells.
    covered = np.zeros(demo.grid.shape, np.uint8)
    arena = (width * size, height * size)
    for x, y, size_x, size_y, name in boxes:
        left, top, _ = map_pose(x - size_x / 2, y + size_y / 2, 0.0, arena)
        x0, y0 = round(left / size), round(top / size)
        x1, y1 = x0 + round(size_x / size), y0 + round(size_y / size)
        code = 1 if name.startswith("wall") else 2
        assert (demo.grid[y0:y1, x0:x1] == code).all(), name
        covered[y0:y1, x0:x1] += 1
    np.testing.assert_array_equal(covered, (demo.grid > 0).astype(np.uint8))
    x, y, yaw = parse_epuck(text)
    expected = world_pose(*((np.array(demo.start) + 0.5) * size), 0.3, arena)
    assert (x, y, yaw) == pytest.approx(expected, abs=1e-6)
    assert 'controller "caplan_epuck"' in text and "supervisor TRUE" in text


def run_controller(controller_file: Path, config: Path) -> dict:
    spec = importlib.util.spec_from_file_location("exported_caplan_epuck", controller_file)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.main(config)


def clearance(trace: np.ndarray, boxes: list, radius: float) -> float:
    """The smallest distance from the robot's centre to any box, less its radius."""
    nearest = np.inf
    for x, y, size_x, size_y, _ in boxes:
        dx = np.maximum(np.abs(trace[:, 1] - x) - size_x / 2, 0)
        dy = np.maximum(np.abs(trace[:, 2] - y) - size_y / 2, 0)
        nearest = min(nearest, float(np.hypot(dx, dy).min()))
    return nearest - radius


@pytest.mark.parametrize("variant", ["PATHP", "PATHP+D+S"])
def test_the_controller_drives_the_standin_to_the_goal(
    tmp_path: Path, standin: ModuleType, demo: caplan.MapData, variant: str
) -> None:
    paths = export_webots(
        demo.grid, demo.start, demo.goal, tmp_path, variant=variant, cell_size=0.07, name="demo"
    )
    world = paths.world.read_text()
    x, y, yaw = parse_epuck(world)
    standin.configure(x=x, y=y, yaw=yaw, max_time=600.0)
    result = run_controller(paths.controller, paths.config)
    assert result["finish"] == "at goal"
    assert result["final_error"] < 0.001
    # The same navigator and kinematics as `caplan simulate` without noise: the same
    # moves, rotations and plans, and the same time to within five control steps (a
    # pose a micrometre off can end a move a step earlier or later within its 0.25 mm
    # tolerance).
    run = simulate(demo.grid, demo.start, demo.goal, variant, cell_size=0.07, noise="none")
    assert result["moves"] == run.summary.moves
    assert result["rotations"] == run.summary.rotations
    assert result["plans"] == run.summary.plans
    assert result["travel_time"] == pytest.approx(run.summary.travel_time, abs=5 * 0.032)
    trace = np.array(standin.TRACE)
    assert clearance(trace, parse_boxes(world), Robot().diameter / 2) > 0.02
    written = json.loads(paths.config.with_name("caplan_result.json").read_text())
    assert written["finish"] == "at goal"


def test_the_controller_stops_when_webots_stops(
    tmp_path: Path, standin: ModuleType, demo: caplan.MapData
) -> None:
    paths = export_webots(demo.grid, demo.start, demo.goal, tmp_path, cell_size=0.07)
    x, y, yaw = parse_epuck(paths.world.read_text())
    standin.configure(x=x, y=y, yaw=yaw, max_time=2.0)
    result = run_controller(paths.controller, paths.config)
    assert result["finish"] == "stopped by Webots"
    assert result["travel_time"] <= 2.1


def test_the_export_refuses_to_overwrite(tmp_path: Path, demo: caplan.MapData) -> None:
    paths = export_webots(demo.grid, demo.start, demo.goal, tmp_path)
    assert paths.controller.name == f"{CONTROLLER_NAME}.py"
    assert "have not been\nopened in Webots itself" in paths.readme.read_text()
    with pytest.raises(FileExistsError):
        export_webots(demo.grid, demo.start, demo.goal, tmp_path)
    export_webots(demo.grid, demo.start, demo.goal, tmp_path, overwrite=True)
    with pytest.raises(ValueError, match="multiple of 16 ms"):
        export_webots(
            demo.grid,
            demo.start,
            demo.goal,
            tmp_path / "other",
            controller=Controller(control_period=0.02),
        )


def test_cli_export_webots(tmp_path: Path) -> None:
    out = tmp_path / "project"
    arguments = ["export-webots", str(MAPS / "E3.png"), "--variant", "pathp", "-o", str(out)]
    result = CliRunner().invoke(main, arguments)
    assert result.exit_code == 0, result.output
    config = json.loads(
        (out / "controllers" / CONTROLLER_NAME / f"{CONTROLLER_NAME}.json").read_text()
    )
    assert config["variant"] == "PATHP" and config["cell_size"] == pytest.approx(0.07)
    assert len(config["grid"]) == 45 and len(config["grid"][0]) == 70
    assert (out / "worlds" / "E3.wbt").exists()
    again = CliRunner().invoke(main, arguments)
    assert again.exit_code == 2 and "--overwrite" in again.output
    assert len(again.output.strip().splitlines()) == 1
