"""``caplan reproduce``: the paper's experiments on E1, E2 and E3 and their report."""

from __future__ import annotations

from pathlib import Path

import click
from rich.table import Table

import caplan
from caplan.cli.common import check_outputs, command, seed_option
from caplan.cli.compare import comparison_tables
from caplan.cli.show import say, stderr, stdout


@command(name="reproduce")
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
@seed_option("Seed of the random pairs.")
@click.option("--overwrite", is_flag=True, help="Replace an existing report in --out.")
def reproduce_command(out: Path, pairs: int, seed: int, overwrite: bool) -> None:
    """Rerun the paper's experiments on E1, E2, E3 and write OUT/report.md.

    The long route of each environment with every variant, random pairs on E1 and E2
    with their totals against the paper's, exact against literal diffusion, and an
    optimal A*, with pictures like the paper's figures.
    """
    from caplan.reproduce import PAPER_LONG_ROUTES, PAPER_PAIR_CHANGE, reproduce

    check_outputs([out / "report.md"], overwrite)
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
        for table in comparison_tables(comparison, name)[1:]:
            stdout.print(table)
        paper_distance, paper_rotations = PAPER_PAIR_CHANGE[name]
        stdout.print(
            f"paper, PATHP+D+S against PATHP on {name}: {paper_distance:+.1f}% distance, "
            f"{paper_rotations:+.1f}% rotations"
        )
    for note in result.notes:
        say(note)
    say(f"wrote {out / 'report.md'} and {len(result.figures)} pictures")
