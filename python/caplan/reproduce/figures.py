"""The report's pictures: every long route over its lattice (the paper's Fig. 7-9,
13), where the three routes of one run part (Fig. 12), the runs and totals charts
(Fig. 10, 11), the density sweep, and one map of each seeded family.

Pictures go into the staging folder of :func:`caplan.reproduce.reproduce`; charts
need matplotlib and are left out, with a note in the report, without it.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

import caplan
from caplan import plot, render
from caplan.compare import Comparison
from caplan.environments import FAMILIES, Environment, environment
from caplan.errors import CaplanError

VARIANTS = caplan.VARIANTS
#: Cells a side of the detail pictures (as the paper's Fig. 12).
DETAIL = 26
#: The long routes drawn one variant a picture (the others only all together).
ONE_A_PICTURE = ("E1", "E2", "E3")

#: Every picture by key, and its file name.
FIGURE_NAMES: dict[str, str] = {
    **{f"{name} {v}": f"{name}_{v}.png" for name in ONE_A_PICTURE for v in VARIANTS},
    **{f"{name} all": f"{name}_all.png" for name in ("E1", "E2", "E3", "E1-open", "E2-open")},
    **{f"{name} detail": f"{name}_detail.png" for name in ("E1", "E2")},
    **{f"{name} runs": f"{name}_runs.png" for name in ("E1", "E2")},
    "totals": "totals.png",
    "density": "density.png",
    **{f"{family} map": f"{family}_map.png" for family in FAMILIES},
}


def _save(image: Any, folder: Path, reproduction: Any, key: str) -> None:
    render.save_png(image, folder / FIGURE_NAMES[key], overwrite=True)
    reproduction.figures[key] = FIGURE_NAMES[key]


def detail_crop(env: Environment, comparison: Comparison, window: int = DETAIL) -> Any:
    """Like the paper's Fig. 12: a ``window`` × ``window`` part of the run whose three
    routes differ most, where they differ most, drawn large (PATHP blue, PATHP+D red,
    PATHP+D+S black, no legend); ``None`` when no run differs."""
    best = None
    for run in comparison.runs:
        routes = [run.results[v]["route"] for v in VARIANTS]
        if any(route is None for route in routes):
            continue
        sets = [{tuple(cell) for cell in route.tolist()} for route in routes]
        differing = (sets[0] | sets[1] | sets[2]) - (sets[0] & sets[1] & sets[2])
        if best is None or len(differing) > len(best[1]):
            best = (run, differing)
    if best is None or not best[1]:
        return None
    run, differing = best
    height, width = env.grid.shape
    size = min(window, width, height)
    counts = np.zeros((height + 1, width + 1))
    cells = np.array(sorted(differing))
    np.add.at(counts, (cells[:, 1] + 1, cells[:, 0] + 1), 1)
    summed = counts.cumsum(axis=0).cumsum(axis=1)  # differing cells above and left
    inside = summed[size:, size:] - summed[:-size, size:] - summed[size:, :-size]
    inside += summed[:-size, :-size]
    y0, x0 = np.unravel_index(int(np.argmax(inside)), inside.shape)
    # Drawn whole and cut out, so the routes stay whole lines through the window.
    lattice = caplan.plan(env.grid, run.start, run.goal, "PATHP+D+S").lattice
    routes = {variant: run.results[variant]["route"] for variant in VARIANTS}
    scale = max(4, 600 // size)
    image = render.render_overlay(lattice, routes, scale=scale, labels=False)
    return image.crop((x0 * scale, y0 * scale, (x0 + size) * scale, (y0 + size) * scale))


def _family_map(family: str) -> Any:
    """The seed-0 map of a family with its three long routes."""
    env = FAMILIES[family](0)
    plans = {v: caplan.plan(env.grid, env.start, env.goal, v) for v in VARIANTS}
    return render.render_overlay(
        plans["PATHP+D+S"].lattice, {v: plan.route for v, plan in plans.items()}
    )


def draw(reproduction: Any, folder: Path) -> None:
    """Write every picture of ``reproduction`` (a :class:`caplan.reproduce.Reproduction`)
    into ``folder`` and record it in ``reproduction.figures``."""
    for name, plans in reproduction.plans.items():
        if name in ONE_A_PICTURE:
            for variant, result in plans.items():
                image = render.render_overlay(result.lattice, {variant: result.route})
                _save(image, folder, reproduction, f"{name} {variant}")
        routes = {variant: result.route for variant, result in plans.items()}
        image = render.render_overlay(plans["PATHP+D+S"].lattice, routes)
        _save(image, folder, reproduction, f"{name} all")
    for name in ("E1", "E2"):
        detail = detail_crop(environment(name), reproduction.comparisons[name])
        if detail is not None:
            _save(detail, folder, reproduction, f"{name} detail")
    for family in FAMILIES:
        _save(_family_map(family), folder, reproduction, f"{family} map")
    _charts(reproduction, folder)


def _charts(reproduction: Any, folder: Path) -> None:
    try:
        plot.require_matplotlib()
    except CaplanError as error:
        reproduction.notes.append(f"Charts not drawn: {error}.")
        return
    for name in ("E1", "E2"):
        key = f"{name} runs"
        plot.save_runs_chart(reproduction.comparisons[name], name, folder / FIGURE_NAMES[key])
        reproduction.figures[key] = FIGURE_NAMES[key]
    paper_maps = [(name, reproduction.comparisons[name]) for name in ("E1", "E2")]
    plot.save_totals_chart(paper_maps, folder / FIGURE_NAMES["totals"])
    reproduction.figures["totals"] = FIGURE_NAMES["totals"]
    plot.save_density_chart(reproduction.sweep, folder / FIGURE_NAMES["density"])
    reproduction.figures["density"] = FIGURE_NAMES["density"]
