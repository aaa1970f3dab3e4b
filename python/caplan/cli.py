"""The ``caplan`` command: plan, compare and render on map files.

The only module that prints. Data goes to stdout; diagnostics and progress go to
stderr. Exit codes: 0 success, 1 no route (``plan``), 2 bad input.
"""

from __future__ import annotations

import csv
import functools
import io as _stdio
import json
import math
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import click
import numpy as np
from rich.console import Console
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TimeElapsedColumn
from rich.table import Table

import caplan
from caplan import _core, render
from caplan.compare import Comparison, canonical_variants, compare
from caplan.errors import CaplanError
from caplan.io import MapData, load_map, read_movingai_scen

stdout = Console(highlight=False)
stderr = Console(stderr=True, highlight=False)

#: Default cap on map cells (``--max-cells``): 64 Mi cells, a 8192 x 8192 map.
DEFAULT_MAX_CELLS = 64 * 1024 * 1024


class BadInput(click.ClickException):
    """Bad input: one line on stderr and exit code 2."""

    exit_code = 2

    def show(self, file: Any = None) -> None:
        click.echo(f"caplan: error: {self.format_message()}", err=True)


def _guard(command: Callable[..., Any]) -> Callable[..., Any]:
    """Turn the errors bad input can cause into one line and exit code 2."""

    @functools.wraps(command)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        try:
            return command(*args, **kwargs)
        except (click.ClickException, click.exceptions.Exit, click.Abort):
            raise
        except FileNotFoundError as error:
            raise BadInput(f"no such file: {error.filename or error}") from None
        except (CaplanError, ValueError, TypeError, OSError) as error:
            raise BadInput(str(error).splitlines()[0] if str(error) else repr(error)) from None

    return wrapper


def _point(value: str | None, name: str) -> tuple[int, int] | None:
    if value is None:
        return None
    parts = value.replace(" ", "").split(",")
    try:
        if len(parts) != 2:
            raise ValueError
        return int(parts[0]), int(parts[1])
    except ValueError:
        raise BadInput(f"{name} must be X,Y with integer X and Y, not {value!r}") from None


def _check_outputs(paths: list[Path | None], overwrite: bool) -> None:
    for path in paths:
        if path is not None and path.exists() and not overwrite:
            raise BadInput(f"{path} exists; pass --overwrite to replace it")


def map_options(command: Callable[..., Any]) -> Callable[..., Any]:
    """The options every command takes to read a map."""
    options = [
        click.option(
            "--walls",
            type=click.Choice(["none", "border"]),
            default="none",
            show_default=True,
            help="For formats without a wall class: 'border' makes the blocked regions "
            "that touch the map's border walls (ECR then shades only internal "
            "obstacles); 'none' keeps every blocked cell an obstacle.",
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
    ]
    for option in reversed(options):
        command = option(command)
    return command


def _load(path: str, walls: str, unknown: str, max_cells: int) -> MapData:
    return load_map(path, walls=walls, unknown=unknown, max_cells=max_cells)


def planner_options(command: Callable[..., Any]) -> Callable[..., Any]:
    """The options of the model shared by the commands that plan."""
    options = [
        click.option(
            "--inflate",
            type=click.IntRange(min=0),
            default=1,
            show_default=True,
            help="Enlargement steps (phase 1, rules OE/WE).",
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
            help="The paper's literal ring-by-ring diffusion instead of the exact one.",
        ),
    ]
    for option in reversed(options):
        command = option(command)
    return command


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(caplan.__version__, prog_name="caplan")
def main() -> None:
    """Path planning for mobile robots with cellular automata.

    The planner of Nametala, Martins and Oliveira: PATHP, PATHP+D and PATHP+D+S.
    Points are X,Y: X the column, Y the row, origin at the top-left cell of the map.
    """


@main.command()
def variants() -> None:
    """List the variants, their aliases and costs."""
    table = Table(title="variants")
    for column in ("variant", "aliases", "K_L / K_D", "walls and obstacles", "ECR"):
        table.add_column(column)
    for row in _core.variant_table():
        table.add_row(
            row["name"],
            ", ".join(row["aliases"]),
            f"{row['lateral_cost']:g} / {row['diagonal_cost']:g}",
            "one state" if row["merges_walls"] else "distinct",
            "yes" if row["shades"] else "no",
        )
    stdout.print(table)


def _endpoints(
    data: MapData, start: str | None, goal: str | None
) -> tuple[tuple[int, int], tuple[int, int]]:
    start_point = _point(start, "--start") or data.start
    goal_point = _point(goal, "--goal") or data.goal
    if start_point is None:
        raise BadInput(f"{data.source}: the map has no start; pass --start X,Y")
    if goal_point is None:
        raise BadInput(f"{data.source}: the map has no goal; pass --goal X,Y")
    return start_point, goal_point


def _metrics_table(result: caplan.PlanResult, data: MapData) -> Table:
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


def _phases_table(result: caplan.PlanResult) -> Table:
    table = Table(title="phases")
    table.add_column("phase")
    table.add_column("CA steps", justify="right")
    table.add_column("time", justify="right")
    for phase in ("enlarge", "shade", "diffuse", "route"):
        table.add_row(phase, str(result.steps[phase]), f"{result.timings[phase] * 1e3:.3f} ms")
    return table


def _plan_json(result: caplan.PlanResult, data: MapData) -> dict[str, Any]:
    return {
        "map": {
            "source": str(data.source),
            "width": int(data.grid.shape[1]),
            "height": int(data.grid.shape[0]),
            "cell_size": data.cell_size,
        },
        "variant": result.variant,
        "start": list(result.start),
        "goal": list(result.goal),
        "found": result.found,
        "route": None if result.route is None else result.route.tolist(),
        "metrics": None if result.metrics is None else result.metrics.to_dict(),
        "steps": dict(result.steps),
        "timings": dict(result.timings),
        "enlarged_cells": result.enlarged_cells,
        "shaded_cells": result.shaded_cells,
        "shading_dropped": result.shading_dropped,
    }


@main.command()
@click.argument("map_file", metavar="MAP")
@click.option("--start", help="Start cell X,Y (default: the map's start).")
@click.option("--goal", help="Goal cell X,Y (default: the map's goal).")
@click.option(
    "--variant",
    default="PATHP+D+S",
    show_default=True,
    help=f"One of {', '.join(caplan.VARIANTS)} (or an alias: pathp, d, ds).",
)
@planner_options
@click.option("--json", "as_json", is_flag=True, help="Print one JSON object instead of tables.")
@click.option("-o", "--output", type=click.Path(path_type=Path), help="Write an overlay PNG.")
@click.option(
    "--animate",
    type=click.Path(path_type=Path),
    help="Write an animated GIF of the phases: enlargement, ECR steps, diffusion, route.",
)
@click.option("--overwrite", is_flag=True, help="Replace output files that exist.")
@map_options
@_guard
def plan(
    map_file: str,
    start: str | None,
    goal: str | None,
    variant: str,
    inflate: int,
    kl: float | None,
    kd: float | None,
    no_corner_cutting: bool,
    literal: bool,
    as_json: bool,
    output: Path | None,
    animate: Path | None,
    overwrite: bool,
    walls: str,
    unknown: str,
    max_cells: int,
) -> None:
    """Plan a route on MAP and print its metrics.

    MAP is a palette or greyscale image, a ROS map_server .yaml, a Moving AI .map or an
    ASCII text map. Exit code 0 with a route, 1 without one, 2 for bad input.
    """
    _check_outputs([output, animate], overwrite)
    variant_name = _core.canonical_variant(variant)
    data = _load(map_file, walls, unknown, max_cells)
    start_point, goal_point = _endpoints(data, start, goal)
    arguments = {
        "inflate": inflate,
        "kl": kl,
        "kd": kd,
        "corner_cutting": not no_corner_cutting,
        "literal": literal,
        "cell_size": data.cell_size,
    }
    if animate is not None:
        max_frames = int(max(8, min(300, 2e8 // data.grid.size)))
        traced = caplan.trace(
            data.grid, start_point, goal_point, variant_name, max_frames=max_frames, **arguments
        )
        result = traced.result
        images = render.render_frames(traced.frames, list(traced.labels))
        render.save_gif(images, animate, overwrite=overwrite)
    else:
        result = caplan.plan(data.grid, start_point, goal_point, variant_name, **arguments)
    if output is not None:
        picture = render.render_overlay(result.lattice, {result.variant: result.route})
        render.save_png(picture, output, overwrite=overwrite)
    if as_json:
        click.echo(json.dumps(_plan_json(result, data)))
    else:
        stdout.print(_metrics_table(result, data))
        stdout.print(_phases_table(result))
    for path, what in ((output, "overlay"), (animate, "animation")):
        if path is not None:
            stderr.print(f"wrote {what} {path}")
    sys.exit(0 if result.found else 1)


class _LazyProgress:
    """A progress bar on stderr that appears only once a run lasts longer than a moment."""

    def __init__(self, total: int, description: str, delay: float = 0.5) -> None:
        self.total, self.description, self.delay = total, description, delay
        self.started = time.perf_counter()
        self.done = 0
        self.progress: Progress | None = None
        self.task: Any = None

    def advance(self, count: int) -> None:
        self.done += count
        if self.progress is None and time.perf_counter() - self.started > self.delay:
            self.progress = Progress(
                "[progress.description]{task.description}",
                BarColumn(),
                MofNCompleteColumn(),
                TimeElapsedColumn(),
                console=stderr,
                transient=True,
            )
            self.progress.start()
            self.task = self.progress.add_task(self.description, total=self.total)
        if self.progress is not None:
            self.progress.update(self.task, completed=self.done)

    def close(self) -> None:
        if self.progress is not None:
            self.progress.stop()


def _comparison_tables(comparison: Comparison, source: str) -> list[Table]:
    runs = Table(title=f"{source}: runs")
    runs.add_column("run", justify="right")
    runs.add_column("start")
    runs.add_column("goal")
    for variant in comparison.variants:
        runs.add_column(f"{variant}\ndist / rot", justify="right")
    for run in comparison.runs:
        cells = []
        for variant in comparison.variants:
            result = run.results[variant]
            cells.append(
                f"{result['distance']:g} / {result['rotations']}" if result["found"] else "no route"
            )
        runs.add_row(str(run.index + 1), f"{run.start}", f"{run.goal}", *cells)
    totals = Table(title=f"{source}: totals")
    for column in ("variant", "runs", "distance", "rotations", "Δ distance", "Δ rotations"):
        totals.add_column(column, justify="right" if column != "variant" else "left")
    change = comparison.change_against("PATHP")
    for variant, total in comparison.totals().items():
        delta = change[variant] if change else None
        totals.add_row(
            variant,
            str(total["runs"]),
            f"{total['distance']:g}",
            f"{total['rotations']:g}",
            f"{delta['distance']:+.1f}%" if delta else "—",
            f"{delta['rotations']:+.1f}%" if delta else "—",
        )
    return [runs, totals]


def _comparison_json(comparison: Comparison, source: str) -> dict[str, Any]:
    return {
        "map": source,
        "variants": list(comparison.variants),
        "options": comparison.options,
        "runs": [
            {
                "run": run.index,
                "start": list(run.start),
                "goal": list(run.goal),
                "results": {
                    variant: {
                        **{key: value for key, value in result.items() if key != "route"},
                        "route": None if result["route"] is None else result["route"].tolist(),
                    }
                    for variant, result in run.results.items()
                },
            }
            for run in comparison.runs
        ],
        "totals": comparison.totals(),
        "change_against_pathp_percent": comparison.change_against("PATHP"),
        "shading_effect": comparison.shading_effect(),
    }


@main.command(name="compare")
@click.argument("map_files", metavar="MAP...", nargs=-1, required=True)
@click.option(
    "--pairs",
    type=click.IntRange(min=1),
    default=None,
    help="Random (start, goal) pairs per map [default: 50; with --scen, every scenario].",
)
@click.option("--seed", type=int, default=0, show_default=True, help="Seed of the random pairs.")
@click.option(
    "--variants",
    "variant_list",
    default=",".join(caplan.VARIANTS),
    show_default=True,
    help="Comma-separated variants to compare.",
)
@click.option(
    "--scen",
    type=click.Path(path_type=Path),
    help="Moving AI scenario file: its (start, goal) pairs instead of random ones.",
)
@planner_options
@click.option("--csv", "csv_path", type=click.Path(path_type=Path), help="Write every run as CSV.")
@click.option("--json", "as_json", is_flag=True, help="Print JSON instead of tables.")
@click.option(
    "--plot",
    type=click.Path(path_type=Path),
    help="Write charts like the paper's Fig. 10 and 11 (needs caplan[plot]).",
)
@click.option("--overwrite", is_flag=True, help="Replace output files that exist.")
@map_options
@_guard
def compare_command(
    map_files: tuple[str, ...],
    pairs: int | None,
    seed: int,
    variant_list: str,
    scen: Path | None,
    inflate: int,
    kl: float | None,
    kd: float | None,
    no_corner_cutting: bool,
    literal: bool,
    csv_path: Path | None,
    as_json: bool,
    plot: Path | None,
    overwrite: bool,
    walls: str,
    unknown: str,
    max_cells: int,
) -> None:
    """Compare the variants on random (start, goal) pairs of each MAP (SPEC §8).

    Prints each run's distance and rotations, the totals per variant and their change
    against PATHP in percent, as the paper reports them.
    """
    _check_outputs([csv_path, plot], overwrite)
    names = canonical_variants([name for name in variant_list.split(",") if name.strip()])
    if plot is not None:
        from caplan import plot as plotting

        plotting.require_matplotlib()
    scenario_pairs = None
    if scen is not None:
        scenarios = read_movingai_scen(scen)
        scenario_pairs = [(s.start, s.goal) for s in scenarios][: pairs or len(scenarios)]
    report: list[dict[str, Any]] = []
    comparisons: list[tuple[str, Comparison]] = []
    for map_file in map_files:
        data = _load(map_file, walls, unknown, max_cells)
        wanted = scenario_pairs if scenario_pairs is not None else (pairs or 50)
        total = len(wanted) if isinstance(wanted, list) else wanted
        bar = _LazyProgress(total, f"{Path(map_file).name}")
        try:
            comparison = compare(
                data.grid,
                pairs=wanted,
                seed=seed,
                variants=names,
                inflate=inflate,
                kl=kl,
                kd=kd,
                corner_cutting=not no_corner_cutting,
                literal=literal,
                cell_size=data.cell_size,
                progress=bar.advance,
            )
        finally:
            bar.close()
        comparisons.append((str(map_file), comparison))
        report.append(_comparison_json(comparison, str(map_file)))
    if as_json:
        click.echo(json.dumps(report if len(report) > 1 else report[0]))
    else:
        for source, comparison in comparisons:
            for table in _comparison_tables(comparison, source):
                stdout.print(table)
            effect = comparison.shading_effect()
            if effect:
                stdout.print(
                    f"shading against PATHP+D: rotations lowered in {effect['lowered']} runs, "
                    f"kept in {effect['kept']}, raised in {effect['raised']}; distance "
                    f"changed in {effect['distance_changed']}"
                )
    if csv_path is not None:
        buffer = _stdio.StringIO()
        rows = [
            {"map": source, **row}
            for source, comparison in comparisons
            for row in comparison.rows()
        ]
        writer = csv.DictWriter(buffer, fieldnames=list(rows[0]) if rows else ["map"])
        writer.writeheader()
        writer.writerows(rows)
        csv_path.write_text(buffer.getvalue())
        stderr.print(f"wrote {csv_path}")
    if plot is not None:
        from caplan import plot as plotting

        plotting.save_comparison_charts(comparisons, plot, overwrite=overwrite)
        stderr.print(f"wrote {plot}")


@main.command(name="render")
@click.argument("map_file", metavar="MAP")
@click.option(
    "-o", "--output", type=click.Path(path_type=Path), required=True, help="PNG to write."
)
@click.option(
    "--phase",
    type=click.Choice(["map", "enlarged", "shaded", "distance"]),
    default="shaded",
    show_default=True,
    help="The lattice as loaded, after enlargement, after shading, or the goal "
    "distance as a heat map.",
)
@click.option(
    "--variant",
    default="PATHP+D+S",
    show_default=True,
    help="Variant whose preprocessing to show.",
)
@click.option("--goal", help="Goal cell X,Y for --phase distance (default: the map's goal).")
@planner_options
@click.option("--scale", type=click.IntRange(min=1), default=None, help="Pixels per cell.")
@click.option("--overwrite", is_flag=True, help="Replace the output file if it exists.")
@map_options
@_guard
def render_command(
    map_file: str,
    output: Path,
    phase: str,
    variant: str,
    goal: str | None,
    inflate: int,
    kl: float | None,
    kd: float | None,
    no_corner_cutting: bool,
    literal: bool,
    scale: int | None,
    overwrite: bool,
    walls: str,
    unknown: str,
    max_cells: int,
) -> None:
    """Draw the lattice of MAP after a phase, or its goal distance as a heat map."""
    _check_outputs([output], overwrite)
    variant_name = _core.canonical_variant(variant)
    data = _load(map_file, walls, unknown, max_cells)
    if phase == "distance":
        goal_point = _point(goal, "--goal") or data.goal
        if goal_point is None:
            raise BadInput(f"{data.source}: the map has no goal; pass --goal X,Y")
        costs = next(row for row in _core.variant_table() if row["name"] == variant_name)
        lateral = costs["lateral_cost"] if kl is None else kl
        diagonal = costs["diagonal_cost"] if kd is None else kd
        field = caplan.goal_distance(
            data.grid,
            goal_point,
            kl=lateral,
            kd=diagonal,
            inflate=inflate,
            corner_cutting=not no_corner_cutting,
            literal=literal,
        )
        lattice = _core.preprocess(caplan.api.as_grid(data.grid), "PATHP+D", inflate=inflate)
        picture = render.render_distance(field, lattice, scale=scale)
        finite = field[np.isfinite(field)]
        stderr.print(f"goal distance from 0 to {finite.max() if finite.size else math.inf:g}")
    else:
        grid = caplan.api.as_grid(data.grid)
        shown_variant = variant_name if phase == "shaded" or variant_name == "PATHP" else "PATHP+D"
        if phase != "map" and data.start is not None and data.goal is not None:
            # With endpoints, show the lattice the planner really uses (they are never
            # enlarged or shaded).
            lattice = caplan.plan(
                grid, data.start, data.goal, shown_variant, inflate=inflate
            ).lattice.copy()
        else:
            lattice = (
                grid.copy()
                if phase == "map"
                else _core.preprocess(grid, shown_variant, inflate=inflate)
            )
            height, width = lattice.shape
            for point, code in ((data.start, 5), (data.goal, 6)):
                if point is not None and 0 <= point[0] < width and 0 <= point[1] < height:
                    lattice[point[1], point[0]] = code
        picture = render.render_lattice(lattice, scale=scale)
    render.save_png(picture, output, overwrite=overwrite)
    stderr.print(f"wrote {output}")


@main.command(name="reproduce")
@click.option(
    "--out",
    type=click.Path(path_type=Path, file_okay=False),
    default=Path("reproduction"),
    show_default=True,
    help="Folder for report.md and its pictures.",
)
@click.option(
    "--pairs", type=click.IntRange(min=1), default=50, show_default=True, help="Random pairs."
)
@click.option("--seed", type=int, default=0, show_default=True, help="Seed of the random pairs.")
@click.option("--overwrite", is_flag=True, help="Replace an existing report in --out.")
@_guard
def reproduce_command(out: Path, pairs: int, seed: int, overwrite: bool) -> None:
    """Rerun the paper's experiments on E1, E2, E3 and write OUT/report.md.

    The long route of each environment with every variant, random pairs on E1 and E2
    with their totals against the paper's, exact against literal diffusion, and an
    optimal A*, with pictures like the paper's figures.
    """
    from caplan.reproduce import PAPER_LONG_ROUTES, PAPER_PAIR_CHANGE, reproduce

    _check_outputs([out / "report.md"], overwrite)
    with stderr.status("planning the experiments"):
        result = reproduce(out, pairs=pairs, seed=seed)
    routes = Table(title="long routes: distance / rotations (paper in brackets)")
    routes.add_column("environment")
    for variant in caplan.VARIANTS:
        routes.add_column(variant, justify="right")
    for name, rows in result.long_routes.items():
        cells = []
        for variant in caplan.VARIANTS:
            row, paper = rows[variant], PAPER_LONG_ROUTES[name].get(variant)
            ours = f"{row['distance']:g} / {row['rotations']}" if row["found"] else "no route"
            cells.append(ours + (f" ({paper[0]} / {paper[1]})" if paper else ""))
        routes.add_row(name, *cells)
    stdout.print(routes)
    for name, comparison in result.comparisons.items():
        for table in _comparison_tables(comparison, name)[1:]:
            stdout.print(table)
        paper_distance, paper_rotations = PAPER_PAIR_CHANGE[name]
        stdout.print(
            f"paper, PATHP+D+S against PATHP on {name}: {paper_distance:+.1f}% distance, "
            f"{paper_rotations:+.1f}% rotations"
        )
    for note in result.notes:
        stderr.print(note)
    stderr.print(f"wrote {out / 'report.md'} and {len(result.figures)} pictures")


# The navigation commands (simulate, export-webots) register themselves on `main`.
import caplan.navigation_cli  # noqa: E402
from caplan.bench_cli import bench  # noqa: E402

main.add_command(bench)

if __name__ == "__main__":  # pragma: no cover
    main()
