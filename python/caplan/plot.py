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


def _draw_runs(distance_axis: Any, rotation_axis: Any, comparison: Comparison, name: str) -> None:
    """Fig. 10: distance and rotations per run, one series per variant."""
    runs = [run for run in comparison.runs if run.found_by_all]
    numbers = [run.index + 1 for run in runs]
    for variant in comparison.variants:
        style = {"color": _colour(variant), "label": variant, "markersize": 3, "linewidth": 1}
        distance_axis.plot(
            numbers, [run.results[variant]["distance"] for run in runs], "o-", **style
        )
        rotation_axis.plot(
            numbers, [run.results[variant]["rotations"] for run in runs], "o-", **style
        )
    distance_axis.set(title=f"{name}: distance per run", xlabel="run", ylabel="distance")
    rotation_axis.set(title=f"{name}: rotations per run", xlabel="run", ylabel="rotations")
    distance_axis.legend()
    rotation_axis.legend()


def _draw_totals(axis: Any, comparison: Comparison, name: str) -> None:
    """Fig. 11: total distance and rotations per variant."""
    totals = comparison.totals()
    variants = list(comparison.variants)
    positions = list(range(len(variants)))
    width = 0.38
    for offset, key, grey in ((-width / 2, "distance", "0.35"), (width / 2, "rotations", "0.75")):
        bars = axis.bar(
            [p + offset for p in positions],
            [totals[v][key] for v in variants],
            width,
            label=key,
            color=grey,
        )
        axis.bar_label(bars, fmt="%g", fontsize=7)
    axis.set_xticks(positions, variants)
    runs = totals[variants[0]]["runs"] if variants else 0
    axis.set(title=f"{name}: totals over {runs} runs")
    axis.legend()


def comparison_figure(comparisons: list[tuple[str, Comparison]]) -> Any:
    """One row per map: distance per run, rotations per run, and the totals."""
    pyplot = require_matplotlib()
    figure, axes = pyplot.subplots(
        len(comparisons), 3, figsize=(15, 4 * len(comparisons)), squeeze=False
    )
    for row, (source, comparison) in enumerate(comparisons):
        name = Path(source).name
        _draw_runs(axes[row][0], axes[row][1], comparison, name)
        _draw_totals(axes[row][2], comparison, name)
    figure.tight_layout()
    return figure


def _write(figure: Any, path: str | Path, overwrite: bool) -> None:
    target = Path(path)
    if target.exists() and not overwrite:
        raise FileExistsError(f"{target} exists; pass --overwrite to replace it")
    pyplot = require_matplotlib()
    figure.savefig(target, dpi=110)
    pyplot.close(figure)


def save_comparison_charts(
    comparisons: list[tuple[str, Comparison]], path: str | Path, *, overwrite: bool = False
) -> None:
    """Write :func:`comparison_figure` to ``path`` (PNG, SVG or PDF by its suffix)."""
    _write(comparison_figure(comparisons), path, overwrite)


def save_runs_chart(
    comparison: Comparison, name: str, path: str | Path, *, overwrite: bool = False
) -> None:
    """Write the per-run chart of one map (the paper's Fig. 10)."""
    pyplot = require_matplotlib()
    figure, (distance_axis, rotation_axis) = pyplot.subplots(1, 2, figsize=(12, 4))
    _draw_runs(distance_axis, rotation_axis, comparison, name)
    figure.tight_layout()
    _write(figure, path, overwrite)


def save_totals_chart(
    comparisons: list[tuple[str, Comparison]], path: str | Path, *, overwrite: bool = False
) -> None:
    """Write the totals of every map side by side (the paper's Fig. 11)."""
    pyplot = require_matplotlib()
    figure, axes = pyplot.subplots(
        1, len(comparisons), figsize=(5 * len(comparisons), 4), squeeze=False
    )
    for axis, (name, comparison) in zip(axes[0], comparisons, strict=True):
        _draw_totals(axis, comparison, name)
    figure.tight_layout()
    _write(figure, path, overwrite)


def save_density_chart(
    sweep: list[dict[str, Any]], path: str | Path, *, overwrite: bool = False
) -> None:
    """Write the shading's effect against the cluster density: per density, the share
    of runs whose rotations shading lowered and its extra reduction of rotations (of
    PATHP+D's), mean and spread over the maps of that density (rows of
    :func:`caplan.reproduce.experiments.density_sweep`)."""
    pyplot = require_matplotlib()
    figure, axis = pyplot.subplots(figsize=(7, 4))
    densities = [row["density"] for row in sweep]
    for key, label, marker in (
        ("lowered_percent", "runs whose rotations shading lowered, %", "o-"),
        ("extra_of_pathp_d_percent", "extra reduction of rotations (of PATHP+D's), %", "s--"),
    ):
        values = [row["spread"]["shading"][key] for row in sweep]
        axis.errorbar(
            densities,
            [v["mean"] for v in values],
            yerr=[v["std"] for v in values],
            fmt=marker,
            capsize=3,
            label=label,
        )
    axis.set(
        title="shading against the cluster density (rooms family)",
        xlabel="cluster density (share of each cluster's blocks kept)",
        ylabel="%",
    )
    axis.legend()
    figure.tight_layout()
    _write(figure, path, overwrite)
