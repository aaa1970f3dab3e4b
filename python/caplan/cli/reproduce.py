"""``caplan reproduce``: the paper's experiments, caplan's numbers beside the paper's,
and the experiments that explain where they differ, written as a report."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import click
from rich.table import Table

import caplan
from caplan.cli.common import F, check_outputs, command, seed_option
from caplan.cli.compare import comparison_tables
from caplan.cli.show import say, stderr, stdout
from caplan.compare import MAX_PAIRS
from caplan.reproduce import DEFAULT_MAPS, output_names, reproduce
from caplan.reproduce.checks import paper_lines
from caplan.reproduce.paper import LONG_ROUTES

#: The most seeded maps of each family (``--maps``).
MAX_MAPS = 100


def _count(name: str, default: int, most: int, help_text: str) -> Callable[[F], F]:
    """An option holding a count from 1 to ``most``."""
    return click.option(
        name, type=click.IntRange(1, most), default=default, show_default=True, help=help_text
    )


@command(name="reproduce")
@click.option(
    "--out",
    type=click.Path(path_type=Path, file_okay=False),
    default=Path("reproduction"),
    show_default=True,
    help="Folder for report.md, report.json and their pictures (other files there are left alone).",
)
@_count("--pairs", 50, MAX_PAIRS, "Random pairs per map (docs/model.md §8).")
@seed_option("Seed of the random pairs.")
@_count("--maps", DEFAULT_MAPS, MAX_MAPS, "Seeded maps of each family and density of the sweep.")
@click.option(
    "--real",
    "real",
    multiple=True,
    type=click.Path(exists=True, dir_okay=False),
    help="A real map for the report's real-maps section (repeatable; default: the "
    "repository's sample ROS and Moving AI maps, when run from it).",
)
@click.option("--overwrite", is_flag=True, help="Replace an existing report in --out.")
def reproduce_command(
    out: Path, pairs: int, seed: int, maps: int, real: tuple[str, ...], overwrite: bool
) -> None:
    """Rerun the paper's experiments and write OUT/report.md and OUT/report.json.

    The long route of E1, E2, E3 with every variant, random pairs with their totals
    and the shading's effect, each number the paper gives beside caplan's with a
    verdict, and the evidence for where they differ: the open and cluster maps, MAPS
    seeded maps of each family, a sweep of the cluster density, the route's length,
    real maps, the tie rule of PATHP, the e-puck on E3, literal diffusion and A*.
    """
    check_outputs([out / name for name in output_names()], overwrite)
    with stderr.status("planning the experiments") as status:
        result = reproduce(
            out, pairs=pairs, seed=seed, maps=maps, real=list(real) or None,
            overwrite=overwrite, progress=lambda step: status.update(f"planning: {step}"),
        )  # fmt: skip
    routes = Table(title="long routes: distance / rotations (paper in brackets)")
    routes.add_column("environment")
    for variant in caplan.VARIANTS:
        routes.add_column(variant, justify="right")
    for name, rows in result.long_routes.items():
        cells = []
        for variant in caplan.VARIANTS:
            row, paper = rows[variant], LONG_ROUTES.get(name, {}).get(variant)
            ours = f"{row['distance']:g} / {row['rotations']}" if row["found"] else "no route"
            cells.append(ours + (f" ({paper[0]} / {paper[1]})" if paper else ""))
        routes.add_row(name, *cells)
    stdout.print(routes)
    for name in ("E1", "E2"):
        stdout.print(comparison_tables(result.comparisons[name], name)[1])
    lines = Table(title="the paper's numbers beside caplan's")
    for column in ("#", "the paper", "paper", "caplan", "verdict"):
        lines.add_column(column)
    for index, line in enumerate(paper_lines(result), 1):
        lines.add_row(str(index), line["claim"], line["paper"], line["caplan"], line["verdict"])
    stdout.print(lines)
    for note in result.notes:
        say(note)
    say(f"wrote {out / 'report.md'}, {out / 'report.json'} and {len(result.figures)} pictures")
