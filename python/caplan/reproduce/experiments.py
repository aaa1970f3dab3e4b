"""The paper's experiments, and the ones that explain where caplan differs from it.

Every function computes and returns JSON-ready numbers; none writes or prints. The
experiments: the long route of each environment (paper Fig. 7-9, 13), random pairs
with their totals and shading counts (Fig. 10, 11), the same on seeded families of
maps and over a sweep of the cluster density, real maps, exact against literal
diffusion, an optimal A*, the e-puck's travel times on E3 (Fig. 14), and the range of
rotations PATHP's tie rule leaves open (:mod:`caplan.reproduce.ties`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

import caplan
from caplan.compare import Comparison, compare
from caplan.environments import FAMILIES, Environment, rooms
from caplan.reproduce.paper import percent
from caplan.reproduce.ties import rotation_range
from caplan.simulate import simulate, spread

VARIANTS = caplan.VARIANTS
#: The bundled environments whose long route is planned, and those with random pairs.
LONG_ROUTE_MAPS = ("E1", "E2", "E3", "E1-open", "E2-open")
PAIR_MAPS = ("E1", "E2", "E1-open", "E2-open")
#: The cluster densities of the sweep (the share of each cluster's blocks kept).
DENSITIES = (0.0, 0.2, 0.4, 0.6, 0.8, 1.0)
#: Noisy e-puck runs per variant on E3.
NAVIGATION_RUNS = 20


def _metrics_row(result: caplan.PlanResult) -> dict[str, Any]:
    metrics = result.metrics
    if metrics is None:
        return {"found": False}
    return {"found": True, **metrics.to_dict(), "shading_dropped": result.shading_dropped}


def long_route(env: Environment) -> tuple[dict[str, Any], dict[str, Any]]:
    """Every variant's route from the map's start to its goal: per variant the metrics
    and the range of rotations any tie rule allows (``tie_range``); and the plans
    themselves, for the pictures."""
    rows, plans = {}, {}
    for variant in VARIANTS:
        result = caplan.plan(env.grid, env.start, env.goal, variant, cell_size=env.cell_size)
        plans[variant] = result
        rows[variant] = _metrics_row(result)
        if result.route is not None:
            rows[variant]["tie_range"] = rotation_range(env.grid, env.start, env.goal, variant)
    return rows, plans


def _change(totals: dict[str, dict[str, float]], variant: str, base: str) -> dict[str, float]:
    return {
        key: percent(totals[variant][key], totals[base][key]) for key in ("distance", "rotations")
    }


def pair_summary(comparison: Comparison) -> dict[str, Any]:
    """The figures of one map's random pairs: totals; changes of PATHP+D and PATHP+D+S
    against PATHP and of PATHP+D+S against PATHP+D; the shading counts (rotations
    lowered, kept, raised; distance changed) and their shares; the shading's "extra
    reduction" in both readings; and the share of runs whose rotations shading
    lowered in each third of the runs ordered by PATHP+D's distance."""
    totals = comparison.totals()
    effect = comparison.shading_effect() or {}
    runs = max(1, sum(effect.get(key, 0) for key in ("lowered", "kept", "raised")))
    plain, shaded, base = (totals[v]["rotations"] for v in ("PATHP+D", "PATHP+D+S", "PATHP"))
    return {
        "runs": totals["PATHP"]["runs"],
        "totals": totals,
        "pathp_d_vs_pathp": _change(totals, "PATHP+D", "PATHP"),
        "pathp_d_s_vs_pathp": _change(totals, "PATHP+D+S", "PATHP"),
        "shading": {
            **effect,
            "lowered_percent": 100.0 * effect.get("lowered", 0) / runs,
            "raised_percent": 100.0 * effect.get("raised", 0) / runs,
            # "an extra reduction of 10,4 %": of PATHP+D's rotations, or in points of
            # PATHP's; the paper does not say which.
            "extra_of_pathp_d_percent": 100.0 * (plain - shaded) / plain if plain else 0.0,
            "extra_points_of_pathp": 100.0 * (plain - shaded) / base if base else 0.0,
        },
        "lowered_by_length": lowered_by_length([comparison]),
    }


def lowered_by_length(comparisons: Sequence[Comparison]) -> list[dict[str, float]]:
    """The runs of ``comparisons`` pooled and cut into thirds by PATHP+D's distance
    (shortest first): per third, its distance range, runs and the share of runs whose
    rotations the shading lowered and raised."""
    rows = [
        (
            run.results["PATHP+D"]["distance"],
            run.results["PATHP+D+S"]["rotations"] - run.results["PATHP+D"]["rotations"],
        )
        for comparison in comparisons
        for run in comparison.runs
        if run.found_by_all
    ]
    rows.sort()
    thirds = []
    for part in np.array_split(np.arange(len(rows)), 3):
        chosen = [rows[i] for i in part]
        if not chosen:
            continue
        gaps = np.array([gap for _, gap in chosen])
        thirds.append(
            {
                "shortest": float(chosen[0][0]),
                "longest": float(chosen[-1][0]),
                "runs": len(chosen),
                "lowered_percent": 100.0 * float((gaps < 0).mean()),
                "raised_percent": 100.0 * float((gaps > 0).mean()),
            }
        )
    return thirds


def mean_and_spread(summaries: Sequence[dict[str, Any]]) -> dict[str, Any]:
    """Every number of the summaries (nested dicts of the same shape) as
    ``{"mean", "std", "min", "max"}`` over them (std of the population).

    Examples
    --------
    >>> spread = mean_and_spread([{"a": 1.0, "b": {"c": 2}}, {"a": 3.0, "b": {"c": 2}}])
    >>> spread["a"]
    {'mean': 2.0, 'std': 1.0, 'min': 1.0, 'max': 3.0}
    >>> spread["b"]["c"]["std"]
    0.0
    """
    first = summaries[0]
    out: dict[str, Any] = {}
    for key, value in first.items():
        if isinstance(value, dict):
            out[key] = mean_and_spread([summary[key] for summary in summaries])
        elif isinstance(value, (int, float)) and not isinstance(value, bool):
            values = np.array([summary[key] for summary in summaries], float)
            out[key] = {
                "mean": float(values.mean()),
                "std": float(values.std()),
                "min": float(values.min()),
                "max": float(values.max()),
            }
    return out


def map_figures(env: Environment, pairs: int, seed: int) -> tuple[dict[str, Any], Comparison]:
    """One map's random-pair summary (:func:`pair_summary`) and its long route's
    figures: distance and rotations per variant, rotations per unit of distance of
    PATHP, and PATHP+D+S's change of rotations against PATHP."""
    comparison = compare(env.grid, pairs=pairs, seed=seed)
    summary = pair_summary(comparison)
    route: dict[str, Any] = {}
    for variant in VARIANTS:
        metrics = caplan.plan(env.grid, env.start, env.goal, variant).metrics
        if metrics is not None:
            route[variant] = {"distance": metrics.distance, "rotations": metrics.rotations}
    if len(route) == len(VARIANTS):
        first, last = route["PATHP"], route["PATHP+D+S"]
        route["pathp_rotations_per_distance"] = first["rotations"] / first["distance"]
        route["rotations_change_percent"] = percent(last["rotations"], first["rotations"])
    summary["long_route"] = route
    return summary, comparison


def families(maps: int, pairs: int, seed: int) -> dict[str, dict[str, Any]]:
    """The random-pair experiment on the maps of seeds ``0 … maps - 1`` of each family
    (:data:`caplan.environments.FAMILIES`): per family, every map's figures and their
    mean and spread."""
    out = {}
    for name, family in FAMILIES.items():
        summaries = [map_figures(family(index), pairs, seed)[0] for index in range(maps)]
        out[name] = {"maps": summaries, "spread": mean_and_spread(summaries)}
    return out


def density_sweep(
    maps: int, pairs: int, seed: int, densities: Sequence[float] = DENSITIES
) -> list[dict[str, Any]]:
    """The shading's effect on :func:`caplan.environments.rooms` maps as the cluster
    density grows: per density, the mean and spread over ``maps`` maps."""
    rows = []
    for density in densities:
        summaries = [
            map_figures(rooms(index, density=density), pairs, seed)[0] for index in range(maps)
        ]
        rows.append({"density": density, "spread": mean_and_spread(summaries)})
    return rows


def real_maps(paths: Sequence[str | Path], pairs: int, seed: int) -> dict[str, dict[str, Any]]:
    """The random-pair experiment on real maps (read with the default reading: walls
    from the border, docs/model.md §11.14)."""
    out = {}
    for path in paths:
        data = caplan.load_map(path)
        comparison = compare(data.grid, pairs=pairs, seed=seed, cell_size=data.cell_size)
        out[str(path)] = {
            "width": int(data.grid.shape[1]),
            "height": int(data.grid.shape[0]),
            **pair_summary(comparison),
        }
    return out


def tie_rule_totals(env: Environment, comparison: Comparison) -> dict[str, float]:
    """Over a map's random pairs: PATHP's total rotations with caplan's tie rule, and
    the fewest and most any tie rule allows; PATHP+D's total, for the drop."""
    fewest = most = 0
    for run in comparison.runs:
        low, high = rotation_range(env.grid, run.start, run.goal, "PATHP") or (0, 0)
        fewest += low
        most += high
    totals = comparison.totals()
    return {
        "pathp": totals["PATHP"]["rotations"],
        "pathp_fewest": float(fewest),
        "pathp_most": float(most),
        "pathp_d": totals["PATHP+D"]["rotations"],
    }


def exact_against_literal(env: Environment, comparison: Comparison) -> dict[str, Any]:
    """Replan every pair with the paper's literal diffusion (PATHP+D) and count where
    and by how much it differs from the exact one; also the share of cells whose
    literal GD exceeds the exact GD."""
    differ = longer = 0
    distance_gap: list[float] = []
    rotation_gap: list[int] = []
    overestimated = valued = 0
    for run in comparison.runs:
        exact = run.results["PATHP+D"]
        literal = caplan.plan(env.grid, run.start, run.goal, "PATHP+D", diffusion="literal")
        exact_field = caplan.plan(env.grid, run.start, run.goal, "PATHP+D").goal_distance
        has = np.isfinite(literal.goal_distance)
        valued += int(has.sum())
        overestimated += int((literal.goal_distance[has] > exact_field[has] + 1e-9).sum())
        metrics = literal.metrics
        if metrics is None:
            continue
        gap = metrics.distance - exact["distance"]
        if gap != 0 or metrics.rotations != exact["rotations"]:
            differ += 1
        longer += gap > 0
        distance_gap.append(gap)
        rotation_gap.append(metrics.rotations - exact["rotations"])
    return {
        "runs": len(comparison.runs),
        "differ": differ,
        "longer": longer,
        "max_distance_gap": max(distance_gap, default=0.0),
        "total_distance_gap": float(sum(distance_gap)),
        "total_rotation_gap": int(sum(rotation_gap)),
        "overestimated_cells_percent": 100.0 * overestimated / max(valued, 1),
    }


def against_astar(env: Environment, comparison: Comparison) -> dict[str, Any]:
    """Plan every pair with the optimal A* (same lattice and costs as PATHP+D)."""
    distance = rotations = 0.0
    cost_equal = 0
    for run in comparison.runs:
        found = caplan.astar(env.grid, run.start, run.goal)
        if found.metrics is None:
            continue
        distance += found.metrics.distance
        rotations += found.metrics.rotations
        cost_equal += abs(found.metrics.cost - run.results["PATHP+D"]["cost"]) < 1e-9
    return {
        "runs": len(comparison.runs),
        "distance": distance,
        "rotations": rotations,
        "cost_equal_to_pathp_d": cost_equal,
    }


def navigation(env: Environment, runs: int = NAVIGATION_RUNS) -> dict[str, Any]:
    """The e-puck driving E3's long route with PATHP and PATHP+D+S (docs/model.md §9):
    the ideal robot's travel time, and the mean and spread over ``runs`` seeds with the
    medium error model, with how many reached the goal and how many touched anything."""
    out: dict[str, Any] = {}
    for variant in ("PATHP", "PATHP+D+S"):
        ideal = simulate(
            env.grid, env.start, env.goal, variant, cell_size=env.cell_size, noise="none"
        )
        noisy = simulate(env.grid, env.start, env.goal, variant, cell_size=env.cell_size, runs=runs)
        summary = spread(noisy)
        out[variant] = {
            "ideal_time": ideal.summary.travel_time,
            "ideal_reached": ideal.reached,
            "runs": runs,
            "reached": summary["reached"],
            "with_contact": sum(run.summary.contacts > 0 for run in noisy),
            "time": summary["travel_time"],
        }
    return out


def finite(value: Any) -> Any:
    """``value`` with every non-finite float replaced by ``None`` (JSON has no
    infinity)."""
    if isinstance(value, dict):
        return {key: finite(item) for key, item in value.items()}
    if isinstance(value, (list, tuple)):
        return [finite(item) for item in value]
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value
