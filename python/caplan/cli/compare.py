"""``caplan compare``: the variants on random (start, goal) pairs, or a Moving AI
scenario file's, with the totals and their change against PATHP."""

from __future__ import annotations

import csv
import io
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import click
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TimeElapsedColumn
from rich.table import Table

import caplan
from caplan import output
from caplan.cli.common import (
    check_outputs,
    command,
    map_options,
    planner_options,
    print_json,
    say,
    seed_option,
    stderr,
    stdout,
)
from caplan.compare import MAX_PAIRS, Comparison, canonical_variants, compare
from caplan.io import MapData, read_movingai_scen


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


def csv_text(comparisons: list[tuple[str, Comparison]]) -> str:
    """Every run of every map as CSV."""
    buffer = io.StringIO()
    rows = [
        {"map": source, **row} for source, comparison in comparisons for row in comparison.rows()
    ]
    writer = csv.DictWriter(buffer, fieldnames=list(rows[0]) if rows else ["map"])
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
    scenario_pairs = None
    if scen is not None:
        scenarios = read_movingai_scen(scen)
        scenario_pairs = [(s.start, s.goal) for s in scenarios][: pairs or len(scenarios)]
    comparisons: list[tuple[str, Comparison]] = []
    for map_file in map_files:
        data = read_map(map_file)
        wanted = scenario_pairs if scenario_pairs is not None else (pairs or 50)
        total = len(wanted) if isinstance(wanted, list) else wanted
        bar = LazyProgress(total, f"{Path(map_file).name}")
        try:
            comparison = compare(
                data.grid,
                pairs=wanted,
                seed=seed,
                variants=names,
                options=options,
                cell_size=data.cell_size,
                progress=bar.advance,
            )
        finally:
            bar.close()
        comparisons.append((str(map_file), comparison))
    if as_json:
        report = [{"map": source, **comparison.to_dict()} for source, comparison in comparisons]
        print_json(report if len(report) > 1 else report[0])
    else:
        for source, comparison in comparisons:
            for table in comparison_tables(comparison, source):
                stdout.print(table)
            line = shading_line(comparison)
            if line:
                stdout.print(line)
    if csv_path is not None:
        output.write_text(csv_path, csv_text(comparisons), overwrite=overwrite)
        say(f"wrote {csv_path}")
    if plot is not None:
        from caplan import plot as plotting

        plotting.save_comparison_charts(comparisons, plot, overwrite=overwrite)
        say(f"wrote {plot}")
