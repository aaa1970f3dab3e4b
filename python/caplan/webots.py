"""Export a map to Webots: a world with the map's walls and obstacles and an e-puck at
the start, and a controller that plans with caplan and drives as ``caplan simulate``.

:func:`export_webots` writes into a directory laid out as a Webots project::

    DIR/worlds/NAME.wbt                       the world
    DIR/controllers/caplan_epuck/caplan_epuck.py    the e-puck's controller
    DIR/controllers/caplan_epuck/caplan_epuck.json  its map and options
    DIR/README.md                              how to run it

The world (format ``R2023b``) has a floor the map's size, every wall and obstacle cell
merged into few static boxes (:func:`caplan._core.solid_boxes`, walls green and
obstacles black as in the paper's pictures), and an e-puck at the start cell's centre,
facing the route's first move, with ``supervisor TRUE`` so that its controller can
locate itself (the paper's overhead camera). The controller
(:mod:`caplan.webots_controller`) needs caplan installed in the Python that Webots uses.

Frames: the arena is centred on the world's origin with z up (Webots' ENU convention).
A map pose ``(x, y, θ)`` (metres from the map's top-left corner, y along the rows, θ
from +x towards +y) is the world pose ``(x - W/2, H/2 - y, -θ)`` for a map of
``W`` x ``H`` metres.

These files were checked against a stand-in of Webots' ``controller`` module that
integrates the same kinematics; they have not been opened in Webots itself.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from caplan import _core, output
from caplan.api import PlanOptions, as_grid, as_point, plan, plan_options
from caplan.errors import ParameterError
from caplan.simulate import DEFAULT_CELL_SIZE, Controller, Robot, cell_size_or_default

#: Webots release whose world format and PROTO files the world uses.
WEBOTS_RELEASE = "R2023b"
#: Name of the controller (its folder and file under ``controllers/``).
CONTROLLER_NAME = "caplan_epuck"
#: Height of the wall and obstacle boxes, metres.
BOX_HEIGHT = 0.1
#: Basic time step of the world, milliseconds (the controller steps a multiple of it).
BASIC_TIME_STEP_MS = 16

_PROTOS = (
    "objects/backgrounds/protos/TexturedBackground.proto",
    "objects/backgrounds/protos/TexturedBackgroundLight.proto",
    "objects/floors/protos/RectangleArena.proto",
    "robots/gctronic/e-puck/protos/E-puck.proto",
)
_COLOURS = {1: (0.0, 0.5, 0.0), 2: (0.0, 0.0, 0.0)}  # wall green, obstacle black
_KINDS = {1: "wall", 2: "obstacle"}


@dataclass(frozen=True)
class WebotsExport:
    """The files written by :func:`export_webots`."""

    world: Path
    controller: Path
    config: Path
    readme: Path


def world_pose(
    x: float, y: float, theta: float, arena: tuple[float, float]
) -> tuple[float, float, float]:
    """The Webots pose ``(x, y, yaw)`` of a map pose, in an arena of ``arena`` metres.

    Examples
    --------
    >>> world_pose(0.0, 0.0, 0.0, (2.0, 1.0))  # the map's top-left corner
    (-1.0, 0.5, -0.0)
    """
    width, height = arena
    return x - width / 2, height / 2 - y, -theta


def map_pose(
    x: float, y: float, yaw: float, arena: tuple[float, float]
) -> tuple[float, float, float]:
    """The map pose ``(x, y, θ)`` of a Webots pose; the inverse of :func:`world_pose`.

    Examples
    --------
    >>> world_pose(0.25, 0.125, 0.5, (2.0, 1.0))
    (-0.75, 0.375, -0.5)
    >>> map_pose(-0.75, 0.375, -0.5, (2.0, 1.0))
    (0.25, 0.125, 0.5)
    """
    width, height = arena
    return x + width / 2, height / 2 - y, -yaw


def _number(value: float) -> str:
    text = f"{value:.9f}".rstrip("0").rstrip(".")
    return "0" if text in ("-0", "") else text


def world_text(
    grid: Any,
    start: tuple[int, int],
    heading: float,
    *,
    cell_size: float = DEFAULT_CELL_SIZE,
    title: str = "caplan",
    info: tuple[str, ...] = (),
) -> str:
    """The ``.wbt`` text of a map: arena, wall and obstacle boxes, an e-puck at ``start``.

    Parameters
    ----------
    grid
        2-D integer array ``[y, x]``: 0 free, 1 wall, 2 obstacle.
    start
        ``(x, y)`` cell of the e-puck.
    heading
        Its heading in the map frame, radians from +x towards +y.
    cell_size
        Metres per cell.
    title, info
        The world's title and info lines.

    Examples
    --------
    >>> import numpy as np
    >>> grid = np.zeros((3, 4), np.uint8)
    >>> grid[0, :] = 1
    >>> text = world_text(grid, (1, 2), 0.0, cell_size=0.1)
    >>> text.splitlines()[0], text.count("Solid {"), "floorSize 0.4 0.3" in text
    ('#VRML_SIM R2023b utf8', 1, True)
    """
    cells = as_grid(grid)
    height, width = cells.shape
    arena = (width * cell_size, height * cell_size)
    lines = [f"#VRML_SIM {WEBOTS_RELEASE} utf8", ""]
    base = f"https://raw.githubusercontent.com/cyberbotics/webots/{WEBOTS_RELEASE}/projects"
    lines += [f'EXTERNPROTO "{base}/{proto}"' for proto in _PROTOS]
    quoted = " ".join(json.dumps(line) for line in info)
    lines += [
        "",
        "WorldInfo {",
        f"  info [ {quoted} ]" if info else "  info [ ]",
        f"  title {json.dumps(title)}",
        f"  basicTimeStep {BASIC_TIME_STEP_MS}",
        "}",
        "Viewpoint {",
        "  orientation -0.5773502691896258 0.5773502691896258 0.5773502691896258 2.0944",
        f"  position 0 0 {_number(1.2 * max(arena) + 0.5)}",
        "}",
        "TexturedBackground {",
        "}",
        "TexturedBackgroundLight {",
        "}",
        "RectangleArena {",
        f"  floorSize {_number(arena[0])} {_number(arena[1])}",
        f"  floorTileSize {_number(2 * cell_size)} {_number(2 * cell_size)}",
        "  wallHeight 0.05",
        "}",
    ]
    boxes = _core.solid_boxes(cells)
    for index, (x0, y0, x1, y1, code) in enumerate(boxes.tolist()):
        centre_x, centre_y, _ = world_pose(
            (x0 + x1 + 1) / 2 * cell_size, (y0 + y1 + 1) / 2 * cell_size, 0.0, arena
        )
        size_x, size_y = (x1 - x0 + 1) * cell_size, (y1 - y0 + 1) * cell_size
        red, green, blue = _COLOURS[code]
        name = f"{_KINDS[code]} {index}"
        lines += [
            "Solid {",
            f"  translation {_number(centre_x)} {_number(centre_y)} {_number(BOX_HEIGHT / 2)}",
            "  children [",
            "    Shape {",
            "      appearance PBRAppearance {",
            f"        baseColor {_number(red)} {_number(green)} {_number(blue)}",
            "        roughness 1",
            "        metalness 0",
            "      }",
            f"      geometry DEF BOX{index} Box {{",
            f"        size {_number(size_x)} {_number(size_y)} {_number(BOX_HEIGHT)}",
            "      }",
            "    }",
            "  ]",
            f"  name {json.dumps(name)}",
            f"  boundingObject USE BOX{index}",
            "}",
        ]
    x, y = (start[0] + 0.5) * cell_size, (start[1] + 0.5) * cell_size
    robot_x, robot_y, yaw = world_pose(x, y, heading, arena)
    lines += [
        "E-puck {",
        f"  translation {_number(robot_x)} {_number(robot_y)} 0",
        f"  rotation 0 0 1 {_number(yaw)}",
        f'  controller "{CONTROLLER_NAME}"',
        "  supervisor TRUE",
        "}",
        "",
    ]
    return "\n".join(lines)


def controller_config(
    grid: Any,
    start: tuple[int, int],
    goal: tuple[int, int],
    options: PlanOptions,
    *,
    cell_size: float,
    robot: Any,
    controller: Any,
    source: str = "",
) -> dict[str, Any]:
    """The controller's JSON configuration: the map (rows of digits), the endpoints, the
    planner's options, the robot, the controller and the arena's size."""
    cells = as_grid(grid)
    height, width = cells.shape
    digits = (cells + ord("0")).astype(np.uint8)
    return {
        "format": "caplan-webots-1",
        "map": source,
        "grid": [row.tobytes().decode("ascii") for row in digits],
        "start": list(start),
        "goal": list(goal),
        "variant": options.variant,
        "cell_size": cell_size,
        "options": options.to_dict(),
        "robot": robot.to_dict(),
        "controller": controller.to_dict(),
        "arena": [width * cell_size, height * cell_size],
    }


_README = """# caplan in Webots

- `worlds/{world}`: the map `{source}`, {width} x {height} cells of {cell} m. Its walls
  and obstacles are static boxes; an e-puck stands at the start cell {start}, facing the
  route's first move.
- `controllers/{name}/{name}.py`: the e-puck's controller. It plans from {start} to
  the goal {goal} with caplan ({variant}) and drives the route with its wheel encoders
  only: rotate in place to the next cell's heading, then drive to its centre. Every
  {every} moves it locates itself (the robot is a Supervisor, standing in for an
  overhead camera) and plans again from its actual cell. At the end it writes
  `controllers/{name}/caplan_result.json`.
- `controllers/{name}/{name}.json`: the map and the options the controller reads.

To run: install caplan in the Python that Webots runs controllers with (Webots'
preferences, "Python command"), open `worlds/{world}` in Webots {release} or later,
and start the simulation.

These files were generated by `caplan export-webots` and checked against a stand-in of
Webots' `controller` module that integrates the same kinematics; they have not been
opened in Webots itself.
"""


def export_webots(
    grid: Any,
    start: tuple[int, int],
    goal: tuple[int, int],
    directory: str | Path,
    *,
    options: PlanOptions | None = None,
    cell_size: float | None = None,
    robot: Any = None,
    controller: Any = None,
    name: str = "caplan",
    source: str = "",
    overwrite: bool = False,
    **fields: Any,
) -> WebotsExport:
    """Write a Webots world and the e-puck's controller for a map into ``directory``.

    Parameters
    ----------
    grid
        2-D integer array ``[y, x]``: 0 free, 1 wall, 2 obstacle.
    start, goal
        ``(x, y)`` cells.
    directory
        The project directory to write into (created if needed).
    options, **fields, cell_size, robot, controller
        As for :func:`caplan.simulate.simulate`; the controller's control period must be
        a whole multiple of the world's 16 ms basic time step.
    name
        The world's file name (without ``.wbt``) and title.
    source
        Where the map came from, for the README and the world's info.
    overwrite
        Replace files that exist. The four files are written in a staging folder and
        moved into place only when all were written; without ``overwrite``, any of them
        existing refuses the whole export before anything is written.

    Returns
    -------
    WebotsExport
        The paths written.

    Raises
    ------
    FileExistsError
        If a file to write exists and ``overwrite`` is false (nothing is written then).
    EndpointError, InvalidMapError, ParameterError
        As for :func:`caplan.plan`, and for a control period that is not a multiple of
        the basic time step.
    """
    cells = as_grid(grid)
    start_point, goal_point = as_point("start", start), as_point("goal", goal)
    size = cell_size_or_default(cell_size)
    robot = Robot() if robot is None else robot
    controller = Controller() if controller is None else controller
    step_ms = controller.control_period * 1000
    if abs(step_ms - round(step_ms)) > 1e-6 or round(step_ms) % BASIC_TIME_STEP_MS:
        raise ParameterError(
            f"the control period must be a multiple of {BASIC_TIME_STEP_MS} ms for Webots, "
            f"not {step_ms:g} ms"
        )
    for text in (name, source):
        try:
            text.encode("utf-8")
        except UnicodeEncodeError:
            raise ParameterError(f"{text!r} is not UTF-8 text: rename the map") from None
    if not name or any(character in name for character in '/\\:"'):
        raise ParameterError(f"name must be a plain file name, not {name!r}")
    chosen = plan_options(options, **fields)
    result = plan(cells, start_point, goal_point, options=chosen, cell_size=size)
    heading = 0.0
    if result.route is not None and len(result.route) > 1:
        (x0, y0), (x1, y1) = result.route[:2].tolist()
        heading = math.atan2(y1 - y0, x1 - x0)
    root = Path(directory)
    folder = Path("controllers") / CONTROLLER_NAME
    names = {
        "world": Path("worlds") / f"{name}.wbt",
        "controller": folder / f"{CONTROLLER_NAME}.py",
        "config": folder / f"{CONTROLLER_NAME}.json",
        "readme": Path("README.md"),
    }
    config = controller_config(
        cells,
        start_point,
        goal_point,
        chosen,
        cell_size=size,
        robot=robot,
        controller=controller,
        source=source,
    )
    info = (
        f"caplan: {source or 'map'}, {cells.shape[1]} x {cells.shape[0]} cells of {size:g} m",
        f"{config['variant']} from {start_point} to {goal_point}, "
        f"replanning every {controller.replan_every} moves",
    )
    readme = _README.format(
        world=names["world"].name,
        source=source or "given",
        width=cells.shape[1],
        height=cells.shape[0],
        cell=f"{size:g}",
        start=start_point,
        goal=goal_point,
        name=CONTROLLER_NAME,
        variant=config["variant"],
        every=controller.replan_every,
        release=WEBOTS_RELEASE,
    )
    template = resources.files("caplan").joinpath("webots_controller.py")
    with output.staged_folder(root, names.values(), overwrite=overwrite) as staging:
        for relative in names.values():
            (staging / relative).parent.mkdir(parents=True, exist_ok=True)
        world = world_text(cells, start_point, heading, cell_size=size, title=name, info=info)
        (staging / names["world"]).write_text(world, encoding="utf-8")
        (staging / names["controller"]).write_bytes(template.read_bytes())
        (staging / names["config"]).write_text(json.dumps(config, indent=1), encoding="utf-8")
        (staging / names["readme"]).write_text(readme, encoding="utf-8")
    return WebotsExport(**{key: root / relative for key, relative in names.items()})
