"""Charts of comparison runs like the paper's Fig. 10 (distance and rotations per run,
one series per variant) and Fig. 11 (totals). Needs matplotlib: ``pip install
'caplan[plot]'``.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from caplan.compare import Comparison
from caplan.errors import CaplanError
from caplan.render import ROUTE_COLOURS

INSTALL_HINT = "--plot needs matplotlib: pip install 'caplan[plot]'"


def require_matplotlib() -> Any:
    """Return ``matplotlib.pyplot`` with a file-only backend, or raise a one-line
    :class:`CaplanError` saying how to install it."""
    try:
        import matplotlib
    except ImportError:
        raise CaplanError(INSTALL_HINT) from None
    matplotlib.use("Agg")
    import matplotlib.pyplot as pyplot

    return pyplot


def _colour(variant: str) -> tuple[float, float, float]:
    red, green, blue = ROUTE_COLOURS.get(variant, (128, 0, 128))
    return red / 255, green / 255, blue / 255


def comparison_figure(comparisons: list[tuple[str, Comparison]]) -> Any:
    """One row per map: distance per run, rotations per run, and the totals."""
    pyplot = require_matplotlib()
    figure, axes = pyplot.subplots(
        len(comparisons), 3, figsize=(15, 4 * len(comparisons)), squeeze=False
    )
    for row, (source, comparison) in enumerate(comparisons):
        distance_axis, rotation_axis, total_axis = axes[row]
        runs = [run for run in comparison.runs if run.found_by_all]
        numbers = [run.index + 1 for run in runs]
        for variant in comparison.variants:
            colour = _colour(variant)
            distance_axis.plot(
                numbers, [run.results[variant]["distance"] for run in runs], "o-",
                color=colour, label=variant, markersize=3, linewidth=1,
            )  # fmt: skip
            rotation_axis.plot(
                numbers, [run.results[variant]["rotations"] for run in runs], "o-",
                color=colour, label=variant, markersize=3, linewidth=1,
            )  # fmt: skip
        name = Path(source).name
        distance_axis.set(title=f"{name}: distance per run", xlabel="run", ylabel="distance")
        rotation_axis.set(title=f"{name}: rotations per run", xlabel="run", ylabel="rotations")
        distance_axis.legend()
        rotation_axis.legend()
        totals = comparison.totals()
        variants = list(comparison.variants)
        positions = range(len(variants))
        width = 0.38
        total_axis.bar(
            [p - width / 2 for p in positions],
            [totals[v]["distance"] for v in variants],
            width,
            label="distance",
            color="0.35",
        )
        total_axis.bar(
            [p + width / 2 for p in positions],
            [totals[v]["rotations"] for v in variants],
            width,
            label="rotations",
            color="0.75",
        )
        total_axis.set_xticks(list(positions), variants)
        total_axis.set(title=f"{name}: totals over {len(runs)} runs")
        total_axis.legend()
    figure.tight_layout()
    return figure


def save_comparison_charts(
    comparisons: list[tuple[str, Comparison]], path: str | Path, *, overwrite: bool = False
) -> None:
    """Write :func:`comparison_figure` to ``path`` (PNG, SVG or PDF by its suffix)."""
    target = Path(path)
    if target.exists() and not overwrite:
        raise FileExistsError(f"{target} exists; pass --overwrite to replace it")
    pyplot = require_matplotlib()
    figure = comparison_figure(comparisons)
    figure.savefig(target, dpi=110)
    pyplot.close(figure)
