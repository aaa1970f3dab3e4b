"""Rerun the paper's experiments on the bundled environments E1, E2, E3 and write a
report that sets caplan's numbers beside the paper's.

Every number in the report comes from the run; the paper's are quoted as the paper's
(docs/model.md §10). This module computes and writes files; the command line prints.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

import caplan
from caplan import render
from caplan.compare import Comparison, compare
from caplan.environments import Environment, environment

#: The paper's long route of each environment: (distance, rotations) per variant.
PAPER_LONG_ROUTES: dict[str, dict[str, tuple[float, int]]] = {
    "E1": {"PATHP": (738, 158), "PATHP+D": (702, 144), "PATHP+D+S": (702, 122)},
    "E2": {"PATHP": (747, 211), "PATHP+D": (697, 150), "PATHP+D+S": (697, 132)},
    "E3": {"PATHP": (235, 54), "PATHP+D+S": (225, 38)},
}
#: The paper's change of PATHP+D+S against PATHP over 50 random pairs, in percent.
PAPER_PAIR_CHANGE = {"E1": (-4.3, -23.2), "E2": (-5.1, -25.7)}
PAPER_SHADING = (
    "shading never changed the distance (100 runs), lowered the rotations in 73 runs "
    "and raised them in 2"
)
VARIANTS = caplan.VARIANTS


@dataclass
class Reproduction:
    """What one run measured, and the files it wrote (relative to ``out``)."""

    out: Path
    pairs: int
    seed: int
    long_routes: dict[str, dict[str, dict[str, Any]]] = field(default_factory=dict)
    comparisons: dict[str, Comparison] = field(default_factory=dict)
    literal: dict[str, dict[str, Any]] = field(default_factory=dict)
    astar: dict[str, dict[str, Any]] = field(default_factory=dict)
    figures: dict[str, str] = field(default_factory=dict)
    notes: list[str] = field(default_factory=list)


def _metrics_row(result: caplan.PlanResult) -> dict[str, Any]:
    metrics = result.metrics
    if metrics is None:
        return {"found": False}
    return {"found": True, **metrics.to_dict(), "shading_dropped": result.shading_dropped}


def _save(image: Any, reproduction: Reproduction, name: str, key: str) -> None:
    render.save_png(image, reproduction.out / name, overwrite=True)
    reproduction.figures[key] = name


def long_routes(reproduction: Reproduction) -> None:
    """Table 1 and Figs. 7-9, 13: the long route of each environment, every variant."""
    for name in ("E1", "E2", "E3"):
        env = environment(name)
        rows: dict[str, dict[str, Any]] = {}
        routes: dict[str, np.ndarray | None] = {}
        lattice = None
        for variant in VARIANTS:
            result = caplan.plan(env.grid, env.start, env.goal, variant, cell_size=env.cell_size)
            rows[variant] = _metrics_row(result)
            routes[variant] = result.route
            if variant == "PATHP+D+S":
                lattice = result.lattice
            image = render.render_overlay(result.lattice, {variant: result.route})
            _save(image, reproduction, f"{name}_{variant}.png", f"{name} {variant}")
        reproduction.long_routes[name] = rows
        if lattice is not None:
            image = render.render_overlay(lattice, routes)
            _save(image, reproduction, f"{name}_all.png", f"{name} all")


def random_pairs(reproduction: Reproduction) -> None:
    """Table 2, Figs. 10-12: random pairs on E1 and E2, plus literal diffusion and A*."""
    for name in ("E1", "E2"):
        env = environment(name)
        comparison = compare(env.grid, pairs=reproduction.pairs, seed=reproduction.seed)
        reproduction.comparisons[name] = comparison
        reproduction.literal[name] = exact_against_literal(env, comparison)
        reproduction.astar[name] = against_astar(env, comparison)
        detail = detail_crop(env, comparison)
        if detail is not None:
            _save(detail, reproduction, f"{name}_detail.png", f"{name} detail")
    try:
        from caplan import plot
    except ImportError:  # pragma: no cover - plot imports only the standard library
        plot = None
    try:
        if plot is not None:
            plot.require_matplotlib()
    except caplan.CaplanError as error:
        reproduction.notes.append(f"Charts not drawn: {error}.")
        return
    for name, comparison in reproduction.comparisons.items():
        path = reproduction.out / f"{name}_runs.png"
        plot.save_runs_chart(comparison, name, path, overwrite=True)
        reproduction.figures[f"{name} runs"] = path.name
    path = reproduction.out / "totals.png"
    plot.save_totals_chart(list(reproduction.comparisons.items()), path, overwrite=True)
    reproduction.figures["totals"] = path.name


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


def detail_crop(env: Environment, comparison: Comparison, margin: int = 3) -> Any:
    """Like the paper's Fig. 12: the three routes of the run where they differ most,
    cropped to where they part and drawn large."""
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
    xs = [x for x, _ in differing]
    ys = [y for _, y in differing]
    height, width = env.grid.shape
    x0, x1 = max(0, min(xs) - margin), min(width - 1, max(xs) + margin)
    y0, y1 = max(0, min(ys) - margin), min(height - 1, max(ys) + margin)
    lattice = caplan.plan(env.grid, run.start, run.goal, "PATHP+D+S").lattice
    crop = lattice[y0 : y1 + 1, x0 : x1 + 1]
    routes = {}
    for variant in VARIANTS:
        route = run.results[variant]["route"]
        inside = (
            (route[:, 0] >= x0) & (route[:, 0] <= x1) & (route[:, 1] >= y0) & (route[:, 1] <= y1)
        )
        routes[variant] = (route[inside] - np.array([x0, y0], np.int32)).astype(np.int32)
    scale = max(4, min(24, 600 // max(crop.shape)))
    return render.render_overlay(crop, routes, scale=scale)


def _fmt(value: float) -> str:
    return f"{value:g}"


def _row(*cells: object) -> str:
    """One markdown table row."""
    return "| " + " | ".join(str(cell) for cell in cells) + " |"


def _header(*names: str) -> list[str]:
    """A markdown table header and its rule."""
    return [_row(*names), _row(*["---"] * len(names))]


def report_markdown(reproduction: Reproduction) -> str:
    """The report: every table with caplan's numbers beside the paper's."""
    lines = [
        "# caplan: the paper's experiments, rerun",
        "",
        f"Random pairs per environment: {reproduction.pairs}, seed {reproduction.seed}. "
        "Maps: the bundled E1, E2 (100 × 100) and E3 (70 × 45, 7 cm cells), designed "
        "after the paper's description (its maps are not available), so the absolute "
        "numbers cannot match; the comparison is between variants. Paper values are "
        "quoted from the paper.",
        "",
        "## 1. The long route of each environment",
        "",
        *_header(
            "environment", "variant", "distance", "rotations", "paper distance", "paper rotations"
        ),
    ]
    for name, rows in reproduction.long_routes.items():
        for variant, row in rows.items():
            paper = PAPER_LONG_ROUTES[name].get(variant)
            ours = (_fmt(row["distance"]), str(row["rotations"])) if row["found"] else ("—", "—")
            theirs = (str(paper[0]), str(paper[1])) if paper else ("—", "—")
            lines.append(
                f"| {name} | {variant} | {ours[0]} | {ours[1]} | {theirs[0]} | {theirs[1]} |"
            )
    e3 = reproduction.long_routes.get("E3", {}).get("PATHP+D+S", {})
    if e3.get("found"):
        lines += ["", f"E3's PATHP+D+S route is {e3['length']:.2f} m long (7 cm cells)."]
    lines += [""]
    for name in reproduction.long_routes:
        figure = reproduction.figures.get(f"{name} all")
        if figure:
            lines.append(f"![{name}: PATHP blue, PATHP+D red, PATHP+D+S black]({figure})")
    lines += ["", "## 2. Random pairs", ""]
    lines += _header(
        "environment", "variant", "total distance", "total rotations", "Δ distance",
        "Δ rotations", "paper Δ distance", "paper Δ rotations",
    )  # fmt: skip
    for name, comparison in reproduction.comparisons.items():
        totals = comparison.totals()
        change = comparison.change_against("PATHP") or {}
        for variant in comparison.variants:
            delta = change.get(variant, {"distance": 0.0, "rotations": 0.0})
            paper = PAPER_PAIR_CHANGE[name] if variant == "PATHP+D+S" else None
            theirs = (f"{paper[0]:+.1f}%", f"{paper[1]:+.1f}%") if paper else ("—", "—")
            lines.append(
                _row(
                    name,
                    variant,
                    _fmt(totals[variant]["distance"]),
                    _fmt(totals[variant]["rotations"]),
                    f"{delta['distance']:+.1f}%",
                    f"{delta['rotations']:+.1f}%",
                    *theirs,
                )
            )
    lines += ["", "Shading (PATHP+D+S against PATHP+D), in caplan's runs:", ""]
    lines += [
        "| environment | rotations lowered | kept | raised | distance changed |",
        "|---|---|---|---|---|",
    ]
    for name, comparison in reproduction.comparisons.items():
        effect = comparison.shading_effect() or {}
        counts = [effect.get(key, 0) for key in ("lowered", "kept", "raised", "distance_changed")]
        lines.append(_row(name, *counts))
    lines += ["", f"The paper reports that {PAPER_SHADING}.", ""]
    lines += verdicts(reproduction)
    for key in [k for k in reproduction.figures if k.endswith(" runs")] + ["totals"]:
        if key in reproduction.figures:
            lines.append(f"![{key}]({reproduction.figures[key]})")
    for name in reproduction.comparisons:
        figure = reproduction.figures.get(f"{name} detail")
        if figure:
            lines.append(f"![{name}: where the three routes of one run part]({figure})")
    lines += ["", "## 3. Exact against literal diffusion (PATHP+D)", ""]
    lines += _header(
        "environment", "runs", "routes that differ", "longer with literal",
        "largest distance gap", "total distance gap", "total rotation gap",
        "cells overestimated",
    )  # fmt: skip
    for name, row in reproduction.literal.items():
        lines.append(
            _row(
                name,
                row["runs"],
                row["differ"],
                row["longer"],
                _fmt(row["max_distance_gap"]),
                _fmt(row["total_distance_gap"]),
                f"{row['total_rotation_gap']:+d}",
                f"{row['overestimated_cells_percent']:.1f}%",
            )
        )
    lines += ["", "## 4. Against an optimal A* (same lattice and costs as PATHP+D)", ""]
    lines += _header("environment", "planner", "total distance", "total rotations")
    for name, row in reproduction.astar.items():
        totals = reproduction.comparisons[name].totals()
        for variant in ("PATHP+D", "PATHP+D+S"):
            total = totals[variant]
            lines.append(_row(name, variant, _fmt(total["distance"]), _fmt(total["rotations"])))
        lines.append(_row(name, "A*", _fmt(row["distance"]), _fmt(row["rotations"])))
    lines += [""]
    for name, row in reproduction.astar.items():
        lines.append(
            f"- {name}: A* found a route of the same cost as PATHP+D in "
            f"{row['cost_equal_to_pathp_d']} of {row['runs']} runs (both are optimal for the "
            "costs 1 / 1.5; they differ only in how ties between equal-cost routes are "
            "broken, which is what the rotations show)."
        )
    lines += [""] + [f"- {note}" for note in reproduction.notes]
    return "\n".join(lines).rstrip() + "\n"


def verdicts(reproduction: Reproduction) -> list[str]:
    """Plain statements of where caplan agrees with the paper and where it does not."""
    lines = []
    for name, comparison in reproduction.comparisons.items():
        change = (comparison.change_against("PATHP") or {}).get("PATHP+D+S")
        effect = comparison.shading_effect() or {}
        if change is None:
            continue
        paper_distance, paper_rotations = PAPER_PAIR_CHANGE[name]
        agree_distance = change["distance"] < 0
        agree_rotations = change["rotations"] < 0
        lines.append(
            f"- {name}: PATHP+D+S {'shortens' if agree_distance else 'does not shorten'} the "
            f"routes against PATHP ({change['distance']:+.1f}%, paper {paper_distance:+.1f}%) and "
            f"{'reduces' if agree_rotations else 'does not reduce'} the rotations "
            f"({change['rotations']:+.1f}%, paper {paper_rotations:+.1f}%)."
        )
        runs = sum(effect.get(key, 0) for key in ("lowered", "kept", "raised"))
        if runs:
            lowered_share = effect.get("lowered", 0) / runs
            lines.append(
                f"- {name}: shading lowered the rotations in {effect.get('lowered', 0)} of {runs} "
                f"runs (paper: 73 of 100), raised them in {effect.get('raised', 0)} (paper: 2) "
                f"and changed the distance in {effect.get('distance_changed', 0)} (paper: 0)"
                + (
                    ". This does not reproduce the paper's claim: in caplan's runs the gain "
                    "over PATHP comes almost entirely from the diagonal costs (PATHP+D), and "
                    "shading adds little, most likely because the Euclidean tie-break of the "
                    "route already steers the route of an exact field past the concave regions."
                    if lowered_share < 0.5
                    else "."
                )
            )
    if lines:
        lines = ["Where caplan agrees with the paper and where it does not:", "", *lines, ""]
    return lines


def reproduce(out: str | Path, *, pairs: int = 50, seed: int = 0) -> Reproduction:
    """Run every experiment and write ``out/report.md`` with its pictures."""
    target = Path(out)
    target.mkdir(parents=True, exist_ok=True)
    reproduction = Reproduction(target, pairs, seed)
    long_routes(reproduction)
    random_pairs(reproduction)
    (target / "report.md").write_text(report_markdown(reproduction))
    return reproduction
