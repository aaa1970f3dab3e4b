"""``caplan render``: the lattice of a map after a phase, or its goal distance as a
heat map."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import click
import numpy as np

import caplan
from caplan import render
from caplan.cli.common import (
    BadInput,
    check_outputs,
    command,
    map_options,
    parse_point,
    planner_options,
    variant_option,
)
from caplan.cli.show import say
from caplan.io import MapData


@command(name="render")
@click.argument("map_file", metavar="MAP")
@click.option(
    "-o",
    "--output",
    type=click.Path(path_type=Path),
    required=True,
    help="Picture to write (PNG, JPEG, WebP, …: the format its suffix names).",
)
@click.option(
    "--phase",
    type=click.Choice(["map", "enlarged", "shaded", "distance"]),
    default="shaded",
    show_default=True,
    help="The lattice as loaded, after enlargement, after shading, or the goal "
    "distance as a heat map.",
)
@variant_option("Variant whose preprocessing to show.")
@click.option("--goal", help="Goal cell X,Y for --phase distance (default: the map's goal).")
@planner_options
@click.option("--scale", type=click.IntRange(min=1), default=None, help="Pixels per cell.")
@click.option("--overwrite", is_flag=True, help="Replace the output file if it exists.")
@map_options
def render_command(
    map_file: str,
    output: Path,
    phase: str,
    goal: str | None,
    options: caplan.PlanOptions,
    scale: int | None,
    overwrite: bool,
    read_map: Callable[[str], MapData],
) -> None:
    """Draw the lattice of MAP after a phase, or its goal distance as a heat map."""
    check_outputs([output], overwrite, pictures=(output,))
    data = read_map(map_file)
    if phase == "distance":
        goal_point = parse_point(goal, "--goal") or data.goal
        if goal_point is None:
            raise BadInput(f"{data.source}: the map has no goal; pass --goal X,Y")
        # The field and the picture on the same lattice: the variant's, shading included.
        field = caplan.goal_distance(data.grid, goal_point, options=options)
        lattice = caplan.preprocess(data.grid, options=options)
        picture = render.render_distance(field, lattice, scale=scale)
        finite = field[np.isfinite(field)]
        say(f"goal distance from 0 to {finite.max() if finite.size else float('inf'):g}")
    else:
        lattice = caplan.phase_lattice(
            data.grid, phase, start=data.start, goal=data.goal, options=options
        )
        picture = render.render_lattice(lattice, scale=scale)
    render.save_picture(picture, output, overwrite=overwrite)
    say(f"wrote {output}")
