"""What every command shares: the consoles, one-line errors, the options that read a
map and those of the planner, and the helpers that turn them into library calls.

Data goes to stdout; diagnostics and progress go to stderr. Exit codes: 0 success, 1
no route (``plan``) or a run that missed, 2 bad input.
"""

from __future__ import annotations

import functools
import inspect
import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any, TypeVar

import click

import caplan
from caplan import output, render
from caplan.cli.show import warn
from caplan.errors import CaplanError
from caplan.io import DEFAULT_MAX_CELLS, MapData, load_map
from caplan.routes import route_format

F = TypeVar("F", bound=Callable[..., Any])


class BadInput(click.ClickException):
    """Bad input: one line on stderr and exit code 2."""

    exit_code = 2

    def show(self, file: Any = None) -> None:
        click.echo(f"caplan: error: {self.format_message()}", err=True)


def one_line(error: BaseException) -> str:
    """The first line of an error's message (its type when it has none)."""
    text = str(error)
    return text.splitlines()[0] if text else type(error).__name__


def guard(command: F) -> F:
    """Turn the errors that bad input can cause into one line and exit code 2. Anything
    else is a bug and is left to the group, which reports it as one."""

    @functools.wraps(command)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        try:
            return command(*args, **kwargs)
        except FileNotFoundError as error:
            raise BadInput(f"no such file: {error.filename or error}") from None
        except BrokenPipeError:
            raise
        except (CaplanError, OSError) as error:
            raise BadInput(one_line(error)) from None

    return wrapper  # type: ignore[return-value]


def command(name: str | None = None) -> Callable[[F], click.Command]:
    """A click command whose bad input is one line and exit code 2 (:func:`guard`)."""

    def make(function: F) -> click.Command:
        return click.command(name=name)(guard(function))

    return make


def option_group(
    *decorators: Callable[[F], F], into: str, build: Callable[..., Any]
) -> Callable[[F], F]:
    """Click options whose values the command receives as one argument ``into``:
    ``build`` called with them (by their parameter names) makes it."""

    def apply(function: F) -> F:
        @functools.wraps(function)
        def wrapper(*args: Any, **kwargs: Any) -> Any:
            names = inspect.signature(build).parameters
            values = {name: kwargs.pop(name) for name in names if name in kwargs}
            kwargs[into] = build(**values)
            return function(*args, **kwargs)

        for decorator in reversed(decorators):
            wrapper = decorator(wrapper)
        return wrapper  # type: ignore[return-value]

    return apply


def options(*decorators: Callable[[F], F]) -> Callable[[F], F]:
    """The decorators applied in the order written."""

    def apply(function: F) -> F:
        for decorator in reversed(decorators):
            function = decorator(function)
        return function

    return apply


def _pair(value: str, number: Callable[[str], Any]) -> tuple[Any, Any]:
    """``X,Y`` as two numbers of ``number`` (``ValueError`` for anything else)."""
    parts = value.replace(" ", "").split(",")
    if len(parts) != 2:
        raise ValueError
    return number(parts[0]), number(parts[1])


def parse_point(value: str | None, name: str) -> tuple[int, int] | None:
    """``X,Y`` as a pair of ints, ``None`` for ``None``."""
    if value is None:
        return None
    try:
        return _pair(value, int)
    except ValueError:
        raise BadInput(f"{name} must be X,Y with integer X and Y, not {value!r}") from None


def _finite(text: str) -> float:
    number = float(text)
    if not math.isfinite(number):
        raise ValueError
    return number


def parse_metres(value: str | None, name: str) -> tuple[float, float] | None:
    """``X,Y`` as a pair of finite floats, ``None`` for ``None``."""
    if value is None:
        return None
    try:
        return _pair(value, _finite)
    except ValueError:
        raise BadInput(f"{name} must be X,Y in metres, finite numbers, not {value!r}") from None


def check_outputs(
    paths: list[Path | None],
    overwrite: bool,
    *,
    pictures: tuple[Path | None, ...] = (),
    animations: tuple[Path | None, ...] = (),
    routes: tuple[Path | None, ...] = (),
) -> None:
    """Refuse, before any work, outputs that exist (without ``--overwrite``), one path
    given for two outputs, pictures whose suffix names no format caplan writes,
    animations not named ``.gif`` and route files of no format caplan writes."""
    try:
        output.check_new([path for path in paths if path is not None], overwrite=overwrite)
    except FileExistsError as error:
        raise BadInput(one_line(error)) from None
    for picture in pictures:
        if picture is not None:
            render.picture_format(picture)
    for animation in animations:
        if animation is not None and animation.suffix.lower() != ".gif":
            raise BadInput(f"an animation is written as a GIF: {animation} must end in .gif")
    for route in routes:
        if route is not None:
            route_format(route)


#: The largest seed: numpy's generators take any non-negative int, the simulation's
#: a 64-bit one.
MAX_SEED = 2**64 - 1


def seed_option(help_text: str) -> Callable[[F], F]:
    """``--seed``: a whole number from 0 to :data:`MAX_SEED`, checked when parsed."""
    return click.option(
        "--seed",
        type=click.IntRange(0, MAX_SEED),
        default=0,
        show_default=True,
        help=help_text,
    )


def _reader(walls: str, unknown: str, max_cells: int) -> Callable[[str], MapData]:
    """What reads a map with the reading options."""
    return functools.partial(load_map, walls=walls, unknown=unknown, max_cells=max_cells)


#: The options that read a map; the command receives ``read_map(path) -> MapData``.
map_options = option_group(
    click.option(
        "--walls",
        type=click.Choice(["auto", "border", "none"]),
        default="auto",
        show_default=True,
        help="Maps without a wall class (ROS, Moving AI, greyscale): 'border' makes the "
        "blocked regions that touch the map's border walls, so ECR shades only internal "
        "obstacles; 'auto' also makes the largest internal regions walls while shading "
        "would cover over 10% of the floor; 'none' keeps every blocked cell an obstacle. "
        "Palette and ASCII maps keep their own classes (docs/model.md §11).",
    ),
    click.option(
        "--unknown",
        type=click.Choice(["blocked", "free"]),
        default="blocked",
        show_default=True,
        help="ROS maps: how unknown cells count.",
    ),
    click.option(
        "--max-cells",
        type=click.IntRange(min=1),
        default=DEFAULT_MAX_CELLS,
        show_default=True,
        help="Refuse maps with more cells than this.",
    ),
    into="read_map",
    build=_reader,
)


def _plan_options(
    inflate: int,
    kl: float | None,
    kd: float | None,
    no_corner_cutting: bool,
    literal: bool,
    variant: str = "PATHP+D+S",
) -> caplan.PlanOptions:
    """The :class:`caplan.PlanOptions` of the planner options (``--variant`` too, when
    the command has it)."""
    return caplan.PlanOptions(
        variant,
        inflate=inflate,
        kl=kl,
        kd=kd,
        corner_cutting=not no_corner_cutting,
        diffusion="literal" if literal else "exact",
    )


#: The options of the planner (and ``--variant`` when the command has it); the command
#: receives ``options``, a :class:`caplan.PlanOptions`.
planner_options = option_group(
    click.option(
        "--inflate",
        type=click.IntRange(min=0),
        default=1,
        show_default=True,
        help="Enlargement steps (phase 1, rules OE/WE, docs/model.md §2).",
    ),
    click.option("--kl", type=float, default=None, help="Lateral cost (default: variant's)."),
    click.option("--kd", type=float, default=None, help="Diagonal cost (default: variant's)."),
    click.option(
        "--no-corner-cutting",
        is_flag=True,
        help="Forbid diagonal moves past a blocked orthogonal cell (Moving AI rule).",
    ),
    click.option(
        "--literal",
        is_flag=True,
        help="The paper's literal ring-by-ring diffusion instead of the exact one "
        "(docs/model.md §4).",
    ),
    into="options",
    build=_plan_options,
)


def variant_option(help_text: str = "") -> Callable[[F], F]:
    """``--variant``, one of the variants or an alias."""
    return click.option(
        "--variant",
        default="PATHP+D+S",
        show_default=True,
        help=help_text
        or f"One of {', '.join(caplan.VARIANTS)} (or an alias: pathp, d, ds; docs/model.md §6).",
    )


@dataclass(frozen=True)
class Endpoints:
    """The start and goal asked for, resolved on the map once it is loaded."""

    start: str | None
    goal: str | None
    units: str = "cells"

    def resolve(self, data: MapData) -> tuple[tuple[int, int], tuple[int, int]]:
        """The cells asked for (metres in the map frame with ``--units m``: the cell
        holding each point), else the map's own start and goal."""
        return endpoints(data, self.start, self.goal, self.units)


#: ``--start``, ``--goal`` and ``--units``; the command receives ``where``, the
#: :class:`Endpoints`.
endpoint_options = option_group(
    click.option(
        "--start", help="Start X,Y: a cell, or metres with --units m (default: the map's start)."
    ),
    click.option(
        "--goal", help="Goal X,Y: a cell, or metres with --units m (default: the map's goal)."
    ),
    click.option(
        "--units",
        type=click.Choice(["cells", "m"]),
        default="cells",
        show_default=True,
        help="--start and --goal as cells (X the column, Y the row from the top) or as "
        "metres in the map frame (x right, y up, from the map's origin: a ROS map's).",
    ),
    into="where",
    build=Endpoints,
)

#: ``--robot-radius``: the enlargement from the robot's size and the map's cell size.
robot_radius_option = click.option(
    "--robot-radius",
    type=float,
    default=None,
    help="The robot's radius in metres: sets --inflate to the fewest steps that keep it "
    "clear of every blocked cell, (n + 0.5) x cell size >= radius (needs a cell size).",
)


def sized_options(
    options: caplan.PlanOptions, robot_radius: float | None, cell_size: float | None
) -> caplan.PlanOptions:
    """``options`` with the inflation of ``--robot-radius`` when given; giving
    ``--inflate`` too is an error."""
    if robot_radius is None:
        return options
    source = click.get_current_context().get_parameter_source("inflate")
    if source is click.core.ParameterSource.COMMANDLINE:
        raise BadInput("give --robot-radius or --inflate, not both")
    if cell_size is None:
        raise BadInput(
            "--robot-radius needs the map's cell size: a ROS map has one, a PNG may carry "
            "a cell_size text chunk"
        )
    return options.replace(inflate=caplan.api.inflation_for(robot_radius, cell_size))


#: ``--scale``: pixels per cell of the pictures.
scale_option = click.option(
    "--scale",
    type=click.IntRange(min=1),
    default=None,
    help="Pixels per cell of the pictures (default: about 800 pixels across; a map drawn "
    "smaller than a pixel a cell keeps its walls and routes).",
)


#: The map and the route's endpoints and planner: what every command that plans a
#: route takes first (``MAP``, ``--start``, ``--goal``, ``--variant``, the planner
#: options).
route_inputs = options(
    click.argument("map_file", metavar="MAP"),
    endpoint_options,
    variant_option(),
    planner_options,
)


def picture_outputs(output_help: str, animate_help: str) -> Callable[[F], F]:
    """``--json``, ``-o`` (a picture), ``--animate`` (a GIF) and ``--overwrite``."""
    return options(
        click.option(
            "--json", "as_json", is_flag=True, help="Print one JSON object instead of tables."
        ),
        click.option("-o", "--output", type=click.Path(path_type=Path), help=output_help),
        click.option("--animate", type=click.Path(path_type=Path), help=animate_help),
        click.option("--overwrite", is_flag=True, help="Replace output files that exist."),
    )


def cell_of_metres(data: MapData, value: str | None, name: str) -> tuple[int, int] | None:
    """The cell holding the point ``X,Y`` metres of the map frame; a point outside the
    map is an error naming the map's extent."""
    point = parse_metres(value, name)
    if point is None:
        return None
    x, y = data.to_cell(*point)
    height, width = data.grid.shape
    if not (0 <= x < width and 0 <= y < height):
        assert data.cell_size is not None
        (left, bottom), (right, top) = data.to_metres([[0, height - 1], [width - 1, 0]])
        half = data.cell_size / 2
        raise BadInput(
            f"{name} {value} m is outside the map, which spans x {left - half:g} to "
            f"{right + half:g} m and y {bottom - half:g} to {top + half:g} m"
        )
    return x, y


def warn_unapplied_yaw(data: MapData) -> None:
    """Warn that a map origin's yaw is not applied to metres (most of ROS ignores it too)."""
    yaw = data.origin[2]
    if yaw != 0:
        warn(
            f"{data.source}: the origin's yaw ({yaw:g} rad) is not applied: metres run "
            "along the map's columns and rows, as most ROS tools read them"
        )


def endpoints(
    data: MapData, start: str | None, goal: str | None, units: str = "cells"
) -> tuple[tuple[int, int], tuple[int, int]]:
    """The start and goal given (cells, or metres in the map frame with ``units="m"``:
    the cell holding the point), else the map's own."""
    if units == "m":
        if data.cell_size is None:
            raise BadInput(f"{data.source}: the map has no cell size; --units m needs one")
        warn_unapplied_yaw(data)
        start_point, goal_point = (
            cell_of_metres(data, value, name)
            for value, name in ((start, "--start"), (goal, "--goal"))
        )
    else:
        start_point = parse_point(start, "--start")
        goal_point = parse_point(goal, "--goal")
    start_point = start_point or data.start
    goal_point = goal_point or data.goal
    if start_point is None:
        raise BadInput(f"{data.source}: the map has no start; pass --start X,Y")
    if goal_point is None:
        raise BadInput(f"{data.source}: the map has no goal; pass --goal X,Y")
    return start_point, goal_point


def map_summary(data: MapData, cell_size: float | None = None) -> dict[str, Any]:
    """The map's part of a JSON report: its file, size, cell size, the origin of its
    frame (``[x, y, yaw]``, ROS's; ``[0, 0, 0]`` where the format has none) and where
    its walls came from."""
    return {
        "source": str(data.source),
        "width": int(data.grid.shape[1]),
        "height": int(data.grid.shape[0]),
        "cell_size": data.cell_size if cell_size is None else cell_size,
        "origin": list(data.origin),
        "walls": data.walls,
    }
