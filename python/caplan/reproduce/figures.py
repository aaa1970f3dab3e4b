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


def detail_crop(env: Environment, comparison: Comparison, margin: int = 3) -> Any:
    """Like the paper's Fig. 12: the three routes of the run where they differ most,
    cropped to where they part and drawn large; ``None`` when no run differs."""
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
    cells = np.array(sorted(differing))
    height, width = env.grid.shape
    x0, y0 = np.maximum(cells.min(axis=0) - margin, 0)
    x1, y1 = np.minimum(cells.max(axis=0) + margin, [width - 1, height - 1])
    lattice = caplan.plan(env.grid, run.start, run.goal, "PATHP+D+S").lattice
    crop = lattice[y0 : y1 + 1, x0 : x1 + 1]
    routes = {}
    for variant in VARIANTS:
        route = run.results[variant]["route"]
        inside = (route >= [x0, y0]).all(axis=1) & (route <= [x1, y1]).all(axis=1)
        routes[variant] = (route[inside] - np.array([x0, y0])).astype(np.int32)
    scale = max(4, min(24, 600 // max(crop.shape)))
    return render.render_overlay(crop, routes, scale=scale)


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
