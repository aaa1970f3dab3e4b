"""What every command shares: the consoles, one-line errors, the options that read a
map and those of the planner, and the helpers that turn them into library calls.

Data goes to stdout; diagnostics and progress go to stderr. Exit codes: 0 success, 1
no route (``plan``) or a run that missed, 2 bad input.
"""

from __future__ import annotations

import functools
import inspect
import json
import math
from collections.abc import Callable
from pathlib import Path
from typing import Any, TypeVar

import click
import numpy as np
from rich.console import Console

import caplan
from caplan import output, render
from caplan.errors import CaplanError
from caplan.io import DEFAULT_MAX_CELLS, MapData, load_map


class _Console(Console):
    """rich's console, without markup (what is printed is shown as it is: a map called
    ``route[final].png`` keeps its brackets), and leaving a closed pipe to the command
    group (rich would exit 1 itself)."""

    def __init__(self, **options: Any) -> None:
        super().__init__(highlight=False, markup=False, **options)

    def on_broken_pipe(self) -> None:
        raise BrokenPipeError


stdout = _Console()
stderr = _Console(stderr=True)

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


def finite(data: Any) -> Any:
    """``data`` with every infinite or NaN float replaced by ``None`` (JSON has no
    infinity), lists and dicts walked through; numpy scalars become Python numbers."""
    if isinstance(data, dict):
        return {key: finite(value) for key, value in data.items()}
    if isinstance(data, (list, tuple)):
        return [finite(value) for value in data]
    if isinstance(data, np.generic):
        data = data.item()
    if isinstance(data, float) and not math.isfinite(data):
        return None
    return data


def print_json(data: Any, indent: int | None = None) -> None:
    """``data`` as strict JSON on stdout (non-finite numbers as ``null``)."""
    click.echo(json.dumps(finite(data), indent=indent, allow_nan=False))


def say(message: str) -> None:
    """A diagnostic on stderr."""
    stderr.print(message)


def options(*decorators: Callable[[F], F]) -> Callable[[F], F]:
    """The decorators applied in the order written."""

    def apply(function: F) -> F:
        for decorator in reversed(decorators):
            function = decorator(function)
        return function

    return apply


def parse_point(value: str | None, name: str) -> tuple[int, int] | None:
    """``X,Y`` as a pair of ints, ``None`` for ``None``."""
    if value is None:
        return None
    parts = value.replace(" ", "").split(",")
    try:
        if len(parts) != 2:
            raise ValueError
        return int(parts[0]), int(parts[1])
    except ValueError:
        raise BadInput(f"{name} must be X,Y with integer X and Y, not {value!r}") from None


def check_outputs(
    paths: list[Path | None],
    overwrite: bool,
    *,
    pictures: tuple[Path | None, ...] = (),
    animations: tuple[Path | None, ...] = (),
) -> None:
    """Refuse, before any work, outputs that exist (without ``--overwrite``), one path
    given for two outputs, pictures whose suffix names no format caplan writes and
    animations not named ``.gif``."""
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
        help="Maps without a wall class (ROS, Moving AI, greyscale): 'auto' (or 'border') "
        "makes the blocked regions that touch the map's border walls, so ECR shades only "
        "internal obstacles; 'none' keeps every blocked cell an obstacle. Palette and "
        "ASCII maps keep their own classes (docs/model.md §11).",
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


endpoint_options = options(
    click.option("--start", help="Start cell X,Y (default: the map's start)."),
    click.option("--goal", help="Goal cell X,Y (default: the map's goal)."),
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


def endpoints(
    data: MapData, start: str | None, goal: str | None
) -> tuple[tuple[int, int], tuple[int, int]]:
    """The start and goal given, else the map's own."""
    start_point = parse_point(start, "--start") or data.start
    goal_point = parse_point(goal, "--goal") or data.goal
    if start_point is None:
        raise BadInput(f"{data.source}: the map has no start; pass --start X,Y")
    if goal_point is None:
        raise BadInput(f"{data.source}: the map has no goal; pass --goal X,Y")
    return start_point, goal_point


def map_summary(data: MapData, cell_size: float | None = None) -> dict[str, Any]:
    """The map's part of a JSON report."""
    return {
        "source": str(data.source),
        "width": int(data.grid.shape[1]),
        "height": int(data.grid.shape[0]),
        "cell_size": data.cell_size if cell_size is None else cell_size,
    }
