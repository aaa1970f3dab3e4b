"""``caplan plan`` (one route on a map, its metrics, pictures) and ``caplan variants``."""

from __future__ import annotations

import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

from rich.table import Table

import caplan
from caplan import render
from caplan.cli.common import (
    check_outputs,
    command,
    endpoints,
    map_options,
    map_summary,
    picture_outputs,
    print_json,
    route_inputs,
    say,
    stdout,
)
from caplan.io import MapData


@command()
def variants() -> None:
    """List the variants, their aliases and costs (docs/model.md §6)."""
    table = Table(title="variants")
    for column in ("variant", "aliases", "K_L / K_D", "walls and obstacles", "ECR"):
        table.add_column(column)
    for row in caplan.VARIANT_TABLE:
        table.add_row(
            row["name"],
            ", ".join(row["aliases"]),
            f"{row['lateral_cost']:g} / {row['diagonal_cost']:g}",
            "one state" if row["merges_walls"] else "distinct",
            "yes" if row["shades"] else "no",
        )
    stdout.print(table)


def metrics_table(result: caplan.PlanResult, data: MapData) -> Table:
    """The route's metrics and what the phases changed."""
    table = Table(title=f"{result.variant}  {result.start} -> {result.goal}")
    table.add_column("metric")
    table.add_column("value", justify="right")
    metrics = result.metrics
    if metrics is not None:
        unit = " m" if data.cell_size else " cells"
        table.add_row("distance", f"{metrics.distance:g}")
        table.add_row("cost", f"{metrics.cost:g}")
        table.add_row("length", f"{metrics.length:.3f}{unit}")
        table.add_row(
            "moves", f"{metrics.moves} ({metrics.lateral} lateral, {metrics.diagonal} diagonal)"
        )
        table.add_row("rotations", str(metrics.rotations))
        table.add_row("turning", f"{metrics.turning_deg:g}°")
    else:
        table.add_row("route", "none: the start has no goal distance")
    table.add_row("cells enlarged / shaded", f"{result.enlarged_cells} / {result.shaded_cells}")
    if result.shading_dropped:
        table.add_row("shading", "dropped: it enclosed the start or goal")
    return table


def phases_table(result: caplan.PlanResult) -> Table:
    """CA steps and time of each phase."""
    table = Table(title="phases")
    table.add_column("phase")
    table.add_column("CA steps", justify="right")
    table.add_column("time", justify="right")
    for phase in ("enlarge", "shade", "diffuse", "route"):
        table.add_row(phase, str(result.steps[phase]), f"{result.timings[phase] * 1e3:.3f} ms")
    return table


def plan_report(result: caplan.PlanResult, data: MapData) -> dict[str, Any]:
    """The JSON report of ``caplan plan --json``."""
    return {"map": map_summary(data), **result.to_dict()}


@command()
@route_inputs
@picture_outputs(
    "Write an overlay picture (PNG, JPEG, …: the format its suffix names).",
    "Write an animated GIF of the phases: enlargement, ECR steps, diffusion, route.",
)
@map_options
def plan(
    map_file: str,
    start: str | None,
    goal: str | None,
    options: caplan.PlanOptions,
    as_json: bool,
    output: Path | None,
    animate: Path | None,
    overwrite: bool,
    read_map: Callable[[str], MapData],
) -> None:
    """Plan a route on MAP and print its metrics.

    MAP is a palette or greyscale image, a ROS map_server .yaml, a Moving AI .map or an
    ASCII text map. Exit code 0 with a route, 1 without one, 2 for bad input.
    """
    check_outputs([output, animate], overwrite, pictures=(output,), animations=(animate,))
    data = read_map(map_file)
    start_point, goal_point = endpoints(data, start, goal)
    if animate is not None:
        max_frames = int(max(8, min(300, 2e8 // data.grid.size)))
        traced = caplan.trace(
            data.grid,
            start_point,
            goal_point,
            options=options,
            cell_size=data.cell_size,
            max_frames=max_frames,
        )
        result = traced.result
        images = render.render_frames(traced.frames, list(traced.labels))
        render.save_gif(images, animate, overwrite=overwrite)
    else:
        result = caplan.plan(
            data.grid, start_point, goal_point, options=options, cell_size=data.cell_size
        )
    if output is not None:
        picture = render.render_overlay(result.lattice, {result.variant: result.route})
        render.save_picture(picture, output, overwrite=overwrite)
    if as_json:
        print_json(plan_report(result, data))
    else:
        stdout.print(metrics_table(result, data))
        stdout.print(phases_table(result))
    for path, what in ((output, "overlay"), (animate, "animation")):
        if path is not None:
            say(f"wrote {what} {path}")
    sys.exit(0 if result.found else 1)
