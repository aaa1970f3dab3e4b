"""``caplan plan`` (one route on a map, its metrics, pictures) and ``caplan variants``."""

from __future__ import annotations

import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

import click
import numpy as np
from rich.table import Table

import caplan
from caplan import render
from caplan.cli.common import (
    Endpoints,
    check_outputs,
    command,
    map_options,
    map_summary,
    picture_outputs,
    robot_radius_option,
    route_inputs,
    scale_option,
    sized_options,
    warn_unapplied_yaw,
)
from caplan.cli.show import print_json, quantity, say, shading_warning, stdout, warn
from caplan.codes import FREE, GOAL, SHADED, START
from caplan.io import MapData
from caplan.routes import route_metres, write_route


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
        unit = "m" if data.cell_size else "cells"
        table.add_row("distance", quantity(metrics.distance))
        table.add_row("cost", quantity(metrics.cost))
        table.add_row("length", quantity(metrics.length, unit))
        moves = f"{quantity(metrics.lateral)} lateral, {quantity(metrics.diagonal)} diagonal"
        table.add_row("moves", f"{quantity(metrics.moves)} ({moves})")
        table.add_row("rotations", quantity(metrics.rotations))
        table.add_row("turning", f"{quantity(metrics.turning_deg)}°")
    else:
        table.add_row("route", "none: the start has no goal distance")
    table.add_row(
        "cells enlarged / shaded",
        f"{quantity(result.enlarged_cells)} / {quantity(result.shaded_cells)}",
    )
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
        milliseconds = quantity(result.timings[phase] * 1e3, "ms")
        table.add_row(phase, quantity(result.steps[phase]), milliseconds)
    return table


def plan_warnings(result: caplan.PlanResult, walls: str) -> list[str]:
    """What to warn about a plan: shading over much of the floor."""
    lattice = result.lattice
    shaded = int(np.count_nonzero(lattice == SHADED))
    free = int(np.count_nonzero(np.isin(lattice, (FREE, START, GOAL, SHADED))))
    note = shading_warning(shaded, free, walls)
    return [] if note is None else [note]


def plan_report(
    result: caplan.PlanResult,
    data: MapData,
    options: caplan.PlanOptions,
    warnings: list[str],
) -> dict[str, Any]:
    """The JSON report of ``caplan plan --json``: the map and its frame, the options,
    the plan (with ``route_m``, the route's cell centres in metres in the map frame,
    when the map has a cell size) and the warnings."""
    report = {"map": map_summary(data), "options": options.to_dict(), **result.to_dict()}
    if data.cell_size is not None:
        report["route_m"] = None if result.route is None else route_metres(result.route, data)
    report["warnings"] = warnings
    return report


@command()
@route_inputs
@robot_radius_option
@click.option(
    "--route",
    "route_path",
    type=click.Path(path_type=Path),
    help="Write the route: .csv (x_m, y_m, yaw, cx, cy), .json (the same poses) or .yaml "
    "(a nav_msgs/Path in frame_id map); cells only when the map has no cell size.",
)
@picture_outputs(
    "Write an overlay picture (PNG, JPEG, …: the format its suffix names).",
    "Write an animated GIF of the phases: enlargement, ECR steps, diffusion, route.",
)
@scale_option
@map_options
def plan(
    map_file: str,
    where: Endpoints,
    options: caplan.PlanOptions,
    robot_radius: float | None,
    route_path: Path | None,
    as_json: bool,
    output: Path | None,
    animate: Path | None,
    overwrite: bool,
    scale: int | None,
    read_map: Callable[[str], MapData],
) -> None:
    """Plan a route on MAP and print its metrics.

    MAP is a palette or greyscale image, a ROS map_server .yaml, a Moving AI .map or an
    ASCII text map. Exit code 0 with a route, 1 without one, 2 for bad input.
    """
    check_outputs(
        [output, animate, route_path],
        overwrite,
        pictures=(output,),
        animations=(animate,),
        routes=(route_path,),
    )
    data = read_map(map_file)
    start_point, goal_point = where.resolve(data)
    options = sized_options(options, robot_radius, data.cell_size)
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
        images = render.render_frames(traced.frames, list(traced.labels), scale=scale)
        render.save_gif(images, animate, overwrite=overwrite)
    else:
        result = caplan.plan(
            data.grid, start_point, goal_point, options=options, cell_size=data.cell_size
        )
    if output is not None:
        picture = render.render_overlay(result.lattice, {result.variant: result.route}, scale=scale)
        render.save_picture(picture, output, overwrite=overwrite)
    if route_path is not None and result.route is not None:
        if where.units != "m" and data.cell_size is not None:
            warn_unapplied_yaw(data)
        write_route(route_path, result.route, data, overwrite=overwrite)
    warnings = plan_warnings(result, data.walls)
    if as_json:
        print_json(plan_report(result, data, options, warnings))
    else:
        stdout.print(metrics_table(result, data))
        stdout.print(phases_table(result))
    for note in warnings:
        warn(note)
    written = ((output, "overlay"), (animate, "animation"), (route_path, "route"))
    for path, what in written:
        if path is not None and (what != "route" or result.route is not None):
            say(f"wrote {what} {path}")
    sys.exit(0 if result.found else 1)
