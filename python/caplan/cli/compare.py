"""``caplan compare``: the variants on random (start, goal) pairs, or a Moving AI
scenario file's, with the totals and their change against PATHP."""

from __future__ import annotations

import csv
import io
import math
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import click
import numpy as np
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TimeElapsedColumn
from rich.table import Table

import caplan
from caplan import output
from caplan.cli.common import (
    check_outputs,
    command,
    map_options,
    planner_options,
    robot_radius_option,
    seed_option,
    sized_options,
)
from caplan.cli.show import print_json, quantity, say, shading_warning, stderr, stdout, warn
from caplan.codes import FREE, SHADED
from caplan.compare import MAX_PAIRS, Comparison, canonical_variants, compare
from caplan.io import MapData, check_scenarios, read_movingai_scen


class LazyProgress:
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


def comparison_tables(comparison: Comparison, source: str) -> list[Table]:
    """The runs, and the totals with their change against PATHP."""
    runs = Table(title=f"{source}: runs")
    runs.add_column("run", justify="right")
    runs.add_column("start")
    runs.add_column("goal")
    optimal = any(
        "optimal_length" in result for run in comparison.runs for result in run.results.values()
    )
    heading = "dist / rot / subopt." if optimal else "dist / rot"
    for variant in comparison.variants:
        runs.add_column(f"{variant}\n{heading}", justify="right")
    for run in comparison.runs:
        cells = []
        for variant in comparison.variants:
            result = run.results[variant]
            if not result["found"]:
                cells.append("no route")
                continue
            text = f"{quantity(result['distance'])} / {result['rotations']}"
            if "suboptimality" in result:
                text += f" / {percent(result['suboptimality'])}"
            cells.append(text)
        runs.add_row(str(run.index + 1), f"{run.start}", f"{run.goal}", *cells)
    return [runs, totals_table(comparison, source)]


def totals_table(comparison: Comparison, source: str) -> Table:
    """The totals per variant over the runs every variant found a route in, their change
    against PATHP and, with a scenario's optimal lengths, the suboptimality."""
    totals = comparison.totals()
    optimal = any("suboptimality" in total for total in totals.values())
    table = Table(title=f"{source}: totals")
    columns = ["variant", "runs", "distance", "rotations", "Δ distance", "Δ rotations"]
    if optimal:  # short headings keep the table within 80 columns
        columns = [*columns[:3], "rot.", "Δ dist.", "Δ rot.", "optimal", "subopt."]
    for column in columns:
        table.add_column(column, justify="right" if column != "variant" else "left", no_wrap=True)
    if optimal:
        table.caption = "subopt.: route length in cells (√2 a diagonal) over the optimal, minus 1"
    change = comparison.change_against("PATHP")
    for variant, total in totals.items():
        delta = change[variant] if change else None
        row = [
            variant,
            quantity(total["runs"]),
            quantity(total["distance"]),
            quantity(total["rotations"]),
            f"{delta['distance']:+.1f}%" if delta else "—",
            f"{delta['rotations']:+.1f}%" if delta else "—",
        ]
        if optimal:
            row += [
                quantity(total.get("optimal_length", math.nan)),
                percent(total.get("suboptimality", math.nan)),
            ]
        table.add_row(*row)
    return table


def percent(fraction: float) -> str:
    """A fraction as a signed percentage: ``+3.2%``."""
    return f"{fraction * 100:+.1f}%" if math.isfinite(fraction) else "—"


def shading_line(comparison: Comparison) -> str | None:
    """How shading changed the runs, in one sentence."""
    effect = comparison.shading_effect()
    if not effect:
        return None
    return (
        f"shading against PATHP+D: rotations lowered in {effect['lowered']} runs, "
        f"kept in {effect['kept']}, raised in {effect['raised']}; distance "
        f"changed in {effect['distance_changed']}"
    )


def map_warnings(
    data: MapData, variants: tuple[str, ...], options: caplan.PlanOptions
) -> list[str]:
    """What to warn about a map before trusting its statistics: shading that covers
    much of the floor (the random pairs are drawn from the unshaded cells)."""
    shades = {row["name"]: row["shades"] for row in caplan.VARIANT_TABLE}
    shading = [name for name in variants if shades[name]]
    if not shading:
        return []
    lattice = caplan.preprocess(data.grid, options=options.replace(variant=shading[0]))
    shaded = int(np.count_nonzero(lattice == SHADED))
    note = shading_warning(shaded, shaded + int(np.count_nonzero(lattice == FREE)), data.walls)
    return [] if note is None else [note]


def csv_text(comparisons: list[tuple[str, Comparison]]) -> str:
    """Every run of every map as CSV."""
    buffer = io.StringIO()
    rows = [
        {"map": source, **row} for source, comparison in comparisons for row in comparison.rows()
    ]
    # Rows without a route lack the metrics: the columns are every row's, in order.
    columns = list(dict.fromkeys(key for row in rows for key in row)) or ["map"]
    writer = csv.DictWriter(buffer, fieldnames=columns)
    writer.writeheader()
    writer.writerows(rows)
    return buffer.getvalue()


@command(name="compare")
@click.argument("map_files", metavar="MAP...", nargs=-1, required=True)
@click.option(
    "--pairs",
    type=click.IntRange(1, MAX_PAIRS),
    default=None,
    help="Random (start, goal) pairs per map [default: 50; with --scen, every scenario].",
)
@seed_option("Seed of the random pairs.")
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
@click.option("--summary", is_flag=True, help="Print only the totals, not a table row per run.")
@robot_radius_option
@click.option("--overwrite", is_flag=True, help="Replace output files that exist.")
@map_options
def compare_command(
    map_files: tuple[str, ...],
    pairs: int | None,
    seed: int,
    variant_list: str,
    scen: Path | None,
    options: caplan.PlanOptions,
    csv_path: Path | None,
    as_json: bool,
    plot: Path | None,
    summary: bool,
    robot_radius: float | None,
    overwrite: bool,
    read_map: Callable[[str], MapData],
) -> None:
    """Compare the variants on random (start, goal) pairs of each MAP (docs/model.md §8).

    Prints each run's distance and rotations, the totals per variant and their change
    against PATHP in percent, as the paper reports them.
    """
    check_outputs([csv_path, plot], overwrite, pictures=(plot,))
    names = canonical_variants([name for name in variant_list.split(",") if name.strip()])
    if plot is not None:
        from caplan import plot as plotting

        plotting.require_matplotlib()
    scenarios = None if scen is None else read_movingai_scen(scen)[:pairs]
    maps = [(map_file, read_map(map_file)) for map_file in map_files]
    # Every map is checked before the first is planned: a bad one costs no time.
    for map_file, data in maps:
        if scenarios is not None:
            height, width = data.grid.shape
            check_scenarios(scenarios, Path(map_file).name, width, height, source=str(scen))
        sized_options(options, robot_radius, data.cell_size)
    comparisons: list[tuple[str, Comparison]] = []
    warnings: list[list[str]] = []
    for map_file, data in maps:
        chosen = sized_options(options, robot_radius, data.cell_size)
        if scenarios is not None:
            wanted: Any = [(s.start, s.goal) for s in scenarios]
            optimal: list[float] | None = [s.optimal_length for s in scenarios]
        else:
            wanted, optimal = pairs or 50, None
        bar = LazyProgress(len(wanted) if optimal else wanted, f"{Path(map_file).name}")
        try:
            comparison = compare(
                data.grid,
                pairs=wanted,
                seed=seed,
                variants=names,
                options=chosen,
                cell_size=data.cell_size,
                optimal_lengths=optimal,
                progress=bar.advance,
            )
        finally:
            bar.close()
        comparisons.append((str(map_file), comparison))
        warnings.append(map_warnings(data, names, chosen))
    if as_json:
        report = [
            {"map": source, **comparison.to_dict(), "warnings": notes}
            for (source, comparison), notes in zip(comparisons, warnings, strict=True)
        ]
        print_json(report if len(report) > 1 else report[0])
    else:
        for (source, comparison), notes in zip(comparisons, warnings, strict=True):
            tables = comparison_tables(comparison, source)
            for table in tables[-1:] if summary else tables:
                stdout.print(table)
            line = shading_line(comparison)
            if line:
                stdout.print(line)
            for note in notes:
                warn(f"{Path(source).name}: {note}")
    if csv_path is not None:
        output.write_text(csv_path, csv_text(comparisons), overwrite=overwrite)
        say(f"wrote {csv_path}")
    if plot is not None:
        from caplan import plot as plotting

        plotting.save_comparison_charts(comparisons, plot, overwrite=overwrite)
        say(f"wrote {plot}")
