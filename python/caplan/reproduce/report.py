"""``report.md`` and ``report.json``: caplan's numbers beside the paper's, line by line.

Every number in the report comes from the run; the paper's are quoted from
:mod:`caplan.reproduce.paper`, each with its figure or section, and judged by
:mod:`caplan.reproduce.checks`. Every picture the run wrote is shown or linked.
"""

from __future__ import annotations

from typing import Any

from caplan.reproduce import paper
from caplan.reproduce.checks import (
    RULE,
    header,
    mean_sd,
    number,
    paper_lines,
    signed_percent,
    table_row,
    targets,
)
from caplan.reproduce.experiments import finite
from caplan.reproduce.paper import percent


def _summary_row(name: str, summary: dict[str, Any]) -> str:
    shading = summary["shading"]
    return table_row(
        name,
        summary["runs"],
        signed_percent(summary["pathp_d_vs_pathp"]["rotations"]),
        signed_percent(summary["pathp_d_s_vs_pathp"]["distance"]),
        signed_percent(summary["pathp_d_s_vs_pathp"]["rotations"]),
        f"{shading['lowered_percent']:.0f}%",
        f"{shading['raised_percent']:.0f}%",
        shading["distance_changed"],
        f"{shading['extra_of_pathp_d_percent']:.1f}%",
        f"{shading['extra_points_of_pathp']:.1f}",
    )


def _spread_row(name: str, spread: dict[str, Any]) -> str:
    shading = spread["shading"]
    return table_row(
        name,
        mean_sd(spread["runs"], 0),
        mean_sd(spread["pathp_d_vs_pathp"]["rotations"]) + "%",
        mean_sd(spread["pathp_d_s_vs_pathp"]["distance"]) + "%",
        mean_sd(spread["pathp_d_s_vs_pathp"]["rotations"]) + "%",
        mean_sd(shading["lowered_percent"], 0) + "%",
        mean_sd(shading["raised_percent"], 0) + "%",
        mean_sd(shading["distance_changed"]),
        mean_sd(shading["extra_of_pathp_d_percent"]) + "%",
        mean_sd(shading["extra_points_of_pathp"]),
    )


SUMMARY_HEADER = (
    "map",
    "runs",
    "Δ rotations PATHP+D vs PATHP",
    "Δ distance PATHP+D+S vs PATHP",
    "Δ rotations PATHP+D+S vs PATHP",
    "shading lowered",
    "raised",
    "distance changed",
    "extra (of PATHP+D)",
    "extra (points of PATHP)",
)


def _section(title: str, *paragraphs: str) -> list[str]:
    """A heading and its paragraphs, each followed by a blank line."""
    return [line for text in (title, *paragraphs) for line in (text, "")]


def _figure(reproduction: Any, key: str, caption: str) -> list[str]:
    name = reproduction.figures.get(key)
    return [f"![{caption}]({name})", ""] if name else []


def _section_lines(reproduction: Any) -> list[str]:
    lines = ["## 1. The paper's numbers, line by line", "", RULE, ""]
    lines += header("#", "the paper", "where", "paper", "caplan", "verdict")
    checked = paper_lines(reproduction)
    for index, line in enumerate(checked, 1):
        lines.append(
            table_row(
                index, line["claim"], line["where"], line["paper"], line["caplan"], line["verdict"]
            )
        )
    counts = {
        v: sum(line["verdict"] == v for line in checked)
        for v in ("agrees", "direction only", "differs")
    }
    lines += [
        "",
        f"Verdicts over the {len(checked)} lines: agrees {counts['agrees']}, direction "
        f"only {counts['direction only']}, differs {counts['differs']}. Why, in §5 and §6.",
        "",
    ]
    return lines


def _targets_lines(reproduction: Any) -> list[str]:
    lines = _section(
        "## 2. The targets for the bundled maps",
        "The bands the bundled E1 and E2 are drawn to meet with any seed (the "
        f"paper's values sit inside them); here with seed {reproduction.seed}.",
    )
    lines += header("map", "target", "caplan", "met")
    for row in targets(reproduction):
        lines.append(
            table_row(
                row["map"], row["target"], f"{row['value']:.3g}", "yes" if row["met"] else "**no**"
            )
        )
    return [*lines, ""]


def _long_routes_lines(reproduction: Any) -> list[str]:
    lines = _section(
        "## 3. The long routes (Fig. 7, 8, 9, 13)",
        "Each map's own start and goal, placed so that the route crosses every room. "
        "In brackets the paper's, on its own maps.",
    )
    lines += header(
        "map", "variant", "distance", "rotations", "turning", "length", "paper distance / rotations"
    )
    for name, rows in reproduction.long_routes.items():
        for variant, row in rows.items():
            theirs = paper.LONG_ROUTES.get(name, {}).get(variant)
            quoted = f"{number(theirs[0])} / {theirs[1]}" if theirs else "—"
            if not row["found"]:
                lines.append(table_row(name, variant, "no route", "", "", "", quoted))
                continue
            unit = " m" if name == "E3" else ""
            lines.append(
                table_row(
                    name,
                    variant,
                    number(row["distance"]),
                    row["rotations"],
                    f"{row['turning_deg']:g}°",
                    f"{row['length']:.1f}{unit}",
                    quoted,
                )
            )
    lines.append("")
    for name in reproduction.long_routes:
        lines += _figure(
            reproduction, f"{name} all", f"{name}: PATHP blue, PATHP+D red, PATHP+D+S black"
        )
    for name in ("E1", "E2", "E3"):
        pictures = [
            f"[{v}]({reproduction.figures[f'{name} {v}']})"
            for v in paper.LONG_ROUTE_FIGURES["E1"]
            if f"{name} {v}" in reproduction.figures
        ]
        if pictures:
            lines.append(f"- {name} one variant a picture: " + ", ".join(pictures))
    return [*lines, ""]


def _pairs_lines(reproduction: Any) -> list[str]:
    lines = _section(
        "## 4. Random pairs (Fig. 10, 11) and the shading (§IV)",
        f"{reproduction.pairs} pairs a map, seed {reproduction.seed}, drawn from the "
        "cells free after every variant's preprocessing (docs/model.md §8).",
    )
    lines += header(
        "map",
        "variant",
        "total distance",
        "total rotations",
        "Δ distance",
        "Δ rotations",
        "paper Δ distance",
        "paper Δ rotations",
    )
    for name in ("E1", "E2"):
        summary = reproduction.pair_summaries[name]
        for variant, total in summary["totals"].items():
            key = {"PATHP+D": "pathp_d_vs_pathp", "PATHP+D+S": "pathp_d_s_vs_pathp"}.get(variant)
            change = summary[key] if key else {"distance": 0.0, "rotations": 0.0}
            theirs = paper.PAIR_CHANGE[name] if variant == "PATHP+D+S" else None
            lines.append(
                table_row(
                    name,
                    variant,
                    number(total["distance"]),
                    number(total["rotations"]),
                    signed_percent(change["distance"]),
                    signed_percent(change["rotations"]),
                    signed_percent(theirs[0]) if theirs else "—",
                    signed_percent(theirs[1]) if theirs else "—",
                )
            )
    lines += [
        "",
        'The shading, PATHP+D+S against PATHP+D, run by run; its "extra '
        "reduction\" read both ways: of PATHP+D's total rotations, and in points of "
        "PATHP's (the paper gives 10.4 % for E1 and 8.4 % for E2 and does not say "
        "which):",
        "",
    ]
    lines += header(
        "map",
        "lowered",
        "kept",
        "raised",
        "distance changed",
        "extra (of PATHP+D)",
        "extra (points of PATHP)",
        "paper extra",
    )
    for name in ("E1", "E2"):
        s = reproduction.pair_summaries[name]["shading"]
        lines.append(
            table_row(
                name,
                s["lowered"],
                s["kept"],
                s["raised"],
                s["distance_changed"],
                f"{s['extra_of_pathp_d_percent']:.1f}%",
                f"{s['extra_points_of_pathp']:.1f}",
                f"{paper.SHADING_EXTRA[name]}%",
            )
        )
    lines.append("")
    for name in ("E1", "E2"):
        lines += _figure(reproduction, f"{name} runs", f"{name}: every run (as Fig. 10)")
    lines += _figure(reproduction, "totals", "Totals over the random pairs (as Fig. 11)")
    for name in ("E1", "E2"):
        lines += _figure(
            reproduction,
            f"{name} detail",
            f"{name}: where the three routes of one run part (as Fig. 12)",
        )
    return lines


def _evidence_lines(reproduction: Any) -> list[str]:
    lines = _section(
        "## 5. Why: the maps decide the shading's effect",
        "The route phase takes, at every step, the neighbour on a cheapest path with "
        "the lowest GD; with costs 1 / 1.5 that neighbour is unique at almost every "
        "step of a PATHP+D or PATHP+D+S route (docs/model.md §11.10, and §6 below), "
        "so shading changes a route only by removing cells from the field. It pays "
        "where routes hug the ragged outline of a cluster of separate small "
        "obstacles, which enlargement joins and ECR fills to a smooth hull (Fig. 2, "
        "4); it has little to do beside a few large solid shapes with open lanes.",
        "### 5.1 Clusters against open lanes",
    )
    lines += header(*SUMMARY_HEADER)
    for name, summary in reproduction.pair_summaries.items():
        lines.append(_summary_row(name, summary))
    for family, result in reproduction.families.items():
        lines.append(
            _spread_row(
                f"{family} family, {len(result['maps'])} maps (mean ± sd)", result["spread"]
            )
        )
    lines += [
        "",
        "E1-open and E2-open are the earlier drawings of E1 and E2; the "
        "`clusters` family is `caplan.environments.rooms(seed)` (long rooms with "
        "generated clusters, as E1), the `open` family `open_rooms(seed)` (the same "
        f"rooms with a few solid shapes beside open lanes), seeds 0 to "
        f"{reproduction.maps - 1}.",
        "",
    ]
    for family in reproduction.families:
        lines += _figure(reproduction, f"{family} map", f"The {family} family, seed 0")
    lines += [
        "### 5.2 The cluster density",
        "",
        "`rooms(seed, density=d)` keeps a share d of each cluster's blocks: at 0 the "
        "rooms are empty, at 1 the clusters are whole.",
        "",
    ]
    lines += header(
        "density",
        "shading lowered",
        "raised",
        "extra (of PATHP+D)",
        "Δ rotations PATHP+D+S vs PATHP",
    )
    for row in reproduction.sweep:
        s = row["spread"]
        lines.append(
            table_row(
                number(row["density"]),
                mean_sd(s["shading"]["lowered_percent"], 0) + "%",
                mean_sd(s["shading"]["raised_percent"], 0) + "%",
                mean_sd(s["shading"]["extra_of_pathp_d_percent"]) + "%",
                mean_sd(s["pathp_d_s_vs_pathp"]["rotations"]) + "%",
            )
        )
    lines.append("")
    lines += _figure(reproduction, "density", "The shading's effect against the density")
    lines += [
        "### 5.3 The route's length",
        "",
        "The runs of E1 and E2 pooled, in thirds by PATHP+D's distance: long routes "
        "pass more clusters.",
        "",
    ]
    lines += header("third", "distance", "runs", "shading lowered", "raised")
    for index, third in enumerate(reproduction.lengths, 1):
        lines.append(
            table_row(
                index,
                f"{number(third['shortest'])} – {number(third['longest'])}",
                third["runs"],
                f"{third['lowered_percent']:.0f}%",
                f"{third['raised_percent']:.0f}%",
            )
        )
    lines += ["", "### 5.4 Real maps", ""]
    if reproduction.real:
        lines += [
            "Read with walls from the border (docs/model.md §11.14), "
            f"{reproduction.pairs} random pairs, seed {reproduction.seed}:",
            "",
        ]
        lines += header(*SUMMARY_HEADER)
        for path, summary in reproduction.real.items():
            lines.append(
                _summary_row(f"`{path}` ({summary['width']} × {summary['height']})", summary)
            )
    else:
        lines.append("No real map was given.")
    return [*lines, ""]


def _ties_lines(reproduction: Any) -> list[str]:
    lines = _section(
        "## 6. Still open: the PATHP → PATHP+D drop of rotations",
        "On the paper's long E1 route PATHP+D has 9 % fewer rotations than PATHP "
        "(158 → 144), on E2 29 % (211 → 150). With unit costs every neighbour a "
        "PATHP route may step to has the same GD, so PATHP's count is its tie rule's: "
        "caplan's takes the neighbour nearest the goal (Euclidean), the paper names no "
        "rule for PATHP. Below, the fewest and the most rotations any tie rule could "
        "give (every route the candidates allow, `caplan.reproduce.ties`), against "
        "PATHP+D's count, which no tie rule changes (its fewest and most are equal).",
    )
    lines += header(
        "long route",
        "PATHP (Euclidean)",
        "PATHP, fewest – most",
        "PATHP+D",
        "PATHP+D fewest – most",
        "drop (Euclidean)",
        "paper drop",
        "PATHP for the paper's drop",
    )
    for name, rows in reproduction.long_routes.items():
        first, second = rows["PATHP"], rows["PATHP+D"]
        if not (first["found"] and second["found"]):
            continue
        theirs = paper.LONG_ROUTES.get(name, {})
        drop = percent(second["rotations"], first["rotations"])
        if "PATHP+D" in theirs:
            paper_drop = percent(theirs["PATHP+D"][1], theirs["PATHP"][1])
            needed = second["rotations"] / (1 + paper_drop / 100)
            low, high = first["tie_range"]
            inside = "inside" if low <= needed <= high else "outside"
            quoted, wanted = signed_percent(paper_drop), f"{needed:.0f} ({inside} the range)"
        else:
            quoted = wanted = "—"
        lines.append(
            table_row(
                name,
                first["rotations"],
                "{} – {}".format(*first["tie_range"]),
                second["rotations"],
                "{} – {}".format(*second["tie_range"]),
                signed_percent(drop),
                quoted,
                wanted,
            )
        )
    lines += ["", "Over the random pairs (totals):", ""]
    lines += header(
        "map",
        "PATHP (Euclidean)",
        "PATHP, fewest – most",
        "PATHP+D",
        "drop (Euclidean)",
        "drop, fewest – most",
    )
    for name, row in reproduction.ties.items():
        lines.append(
            table_row(
                name,
                number(row["pathp"]),
                f"{number(row['pathp_fewest'])} – {number(row['pathp_most'])}",
                number(row["pathp_d"]),
                signed_percent(percent(row["pathp_d"], row["pathp"])),
                f"{signed_percent(percent(row['pathp_d'], row['pathp_most']))} to "
                f"{signed_percent(percent(row['pathp_d'], row['pathp_fewest']))}",
            )
        )
    return [*lines, "", *_ties_findings(reproduction), ""]


def _ties_findings(reproduction: Any) -> list[str]:
    """What the tie-rule tables show, from their numbers."""
    found, directions = [], set()
    for name in ("E1", "E2"):
        rows, theirs = reproduction.long_routes[name], paper.LONG_ROUTES[name]
        first, second = rows["PATHP"], rows["PATHP+D"]
        if not (first["found"] and second["found"]):
            continue
        needed = second["rotations"] / (theirs["PATHP+D"][1] / theirs["PATHP"][1])
        low, high = first["tie_range"]
        direction = "fewer" if needed < first["rotations"] else "more"
        directions.add(direction)
        found.append(
            f"- {name}: the paper's drop would need a PATHP route with {needed:.0f} "
            f"rotations, {direction} than the Euclidean rule's {first['rotations']} and "
            f"{'inside' if low <= needed <= high else 'outside'} the {low} to {high} that "
            "some tie rule gives."
        )
    if len(directions) == 1:
        verdict = (
            f"A tie rule that makes {directions.pop()} rotations than the Euclidean one "
            "would bring caplan's drops to the paper's on both maps"
        )
    else:
        verdict = (
            "On one map the paper's drop needs a PATHP that turns less than caplan's, on "
            "the other one that turns more, so no rule that merely turns more or less "
            "than the Euclidean one explains both"
        )
    return [
        "What this shows: PATHP's count is set by its tie rule, over a range much wider "
        "than the gap to PATHP+D, while PATHP+D's is set by the map alone; the drop also "
        "depends on the map (compare E1 with E1-open).",
        "",
        *found,
        "",
        f"{verdict}. Which rule the paper's PATHP used stays open: the paper says only "
        'that the earlier models choose "one neighbor of the last chosen cell that '
        'decrements 1", and that its own model breaks ties by the Euclidean distance to '
        "the goal.",
    ]


def _rest_lines(reproduction: Any) -> list[str]:
    lines = ["## 7. The e-puck on E3 (Fig. 14)", ""]
    nav = reproduction.navigation
    if nav:
        lines += header(
            "variant",
            "ideal robot",
            f"medium noise, {nav['PATHP']['runs']} seeds (mean ± sd)",
            "reached",
            "runs with a contact",
            "paper",
        )
        for variant, row in nav.items():
            lines.append(
                table_row(
                    variant,
                    paper.minutes(row["ideal_time"]),
                    f"{row['time']['mean']:.1f} ± {row['time']['std']:.1f} s",
                    f"{row['reached']} of {row['runs']}",
                    row["with_contact"],
                    paper.minutes(paper.TRAVEL_TIMES[variant]),
                )
            )
        lines += [
            "",
            "caplan's e-puck drives at its top wheel speed and never pauses; the "
            "paper gives neither its controller's speeds nor its pauses, so only the "
            "change between the variants compares.",
            "",
        ]
    lines += ["## 8. Exact against literal diffusion, and an optimal A*", ""]
    lines += header(
        "map",
        "runs",
        "routes that differ",
        "longer with literal",
        "total distance gap",
        "cells overestimated",
        "A* cost = PATHP+D's",
        "A* rotations",
        "PATHP+D rotations",
    )
    for name, row in reproduction.literal.items():
        astar = reproduction.astar[name]
        totals = reproduction.pair_summaries[name]["totals"]
        lines.append(
            table_row(
                name,
                row["runs"],
                row["differ"],
                row["longer"],
                number(row["total_distance_gap"]),
                f"{row['overestimated_cells_percent']:.1f}%",
                f"{astar['cost_equal_to_pathp_d']} of {astar['runs']}",
                number(astar["rotations"]),
                number(totals["PATHP+D"]["rotations"]),
            )
        )
    lines += [""] + [f"- {note}" for note in reproduction.notes]
    return lines


def report_markdown(reproduction: Any) -> str:
    """The whole report (every picture it wrote is shown or linked)."""
    lines = [
        "# caplan: the paper's experiments, rerun",
        "",
        f"`caplan reproduce --pairs {reproduction.pairs} --seed {reproduction.seed} "
        f"--maps {reproduction.maps}`. The paper's maps are not available: E1, E2 "
        "(100 × 100) and E3 (70 × 45 cells of 7 cm) are drawn after its description "
        "(`maps/README.md`), so absolute numbers differ from the paper's and the changes "
        "between variants compare. Paper values are quoted with their figure or section.",
        "",
        *_section_lines(reproduction),
        *_targets_lines(reproduction),
        *_long_routes_lines(reproduction),
        *_pairs_lines(reproduction),
        *_evidence_lines(reproduction),
        *_ties_lines(reproduction),
        *_rest_lines(reproduction),
    ]
    return "\n".join(lines).rstrip() + "\n"


def report_json(reproduction: Any) -> dict[str, Any]:
    """Every figure of the report, for scripts (non-finite numbers as ``null``)."""
    return finite(
        {
            "settings": {
                "pairs": reproduction.pairs,
                "seed": reproduction.seed,
                "maps": reproduction.maps,
            },
            "paper": {
                "long_routes": paper.LONG_ROUTES,
                "pair_change_percent": paper.PAIR_CHANGE,
                "shading_extra_percent": paper.SHADING_EXTRA,
                "shading_runs": paper.SHADING_RUNS,
                "travel_times_s": paper.TRAVEL_TIMES,
            },
            "lines": paper_lines(reproduction),
            "targets": targets(reproduction),
            "long_routes": reproduction.long_routes,
            "random_pairs": reproduction.pair_summaries,
            "lowered_by_length": reproduction.lengths,
            "families": reproduction.families,
            "density_sweep": reproduction.sweep,
            "real_maps": reproduction.real,
            "tie_rule": reproduction.ties,
            "navigation": reproduction.navigation,
            "literal": reproduction.literal,
            "astar": reproduction.astar,
            "figures": reproduction.figures,
            "notes": reproduction.notes,
        }
    )
