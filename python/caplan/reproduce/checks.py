"""Each number the paper gives set beside caplan's with a verdict, and the targets the
bundled maps are drawn to meet: the report's first two tables, as data.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from caplan.reproduce import paper
from caplan.reproduce.paper import percent

#: The targets the bundled E1 and E2 are drawn to meet (the report's §2; maps/README.md).
TARGETS = {
    "lowered_percent": 55.0,
    "raised_percent": 3.0,
    "distance": (-7.0, -3.0),
    "rotations": (-35.0, -20.0),
    "long_distance": 600.0,
    "long_rotations_per_distance": 0.15,
    "long_rotations_change": -10.0,
}
RULE = (
    "**agrees**: the same direction as the paper's and within half the paper's value of "
    "it (at least 2 points); **direction only**: the same direction, further off; "
    "**differs**: the other direction, or not 0 where the paper has 0."
)


def verdict(paper_value: float, ours: float, *, signed: bool = True) -> str:
    """The verdict on one line: ``agrees``, ``direction only`` or ``differs`` (see
    :data:`RULE`); ``signed=False`` for shares, which have no direction.

    Examples
    --------
    >>> verdict(-4.3, -5.1), verdict(-8.9, -15.6), verdict(-4.3, 1.0), verdict(0, 0)
    ('agrees', 'direction only', 'differs', 'agrees')
    """
    if paper_value == 0:
        return "agrees" if ours == 0 else "differs"
    close = abs(ours - paper_value) <= max(2.0, abs(paper_value) / 2)
    if not signed:
        return "agrees" if close else "differs"
    if ours == 0 or (ours < 0) != (paper_value < 0):
        return "differs"
    return "agrees" if close else "direction only"


def number(value: float) -> str:
    """A number in its shortest form."""
    return f"{value:g}"


def signed_percent(value: float) -> str:
    """A change in percent, with its sign."""
    return f"{value:+.1f}%"


def table_row(*cells: object) -> str:
    """One markdown table row."""
    return "| " + " | ".join(str(cell) for cell in cells) + " |"


def header(*names: str) -> list[str]:
    """A markdown table header and its rule."""
    return [table_row(*names), table_row(*["---"] * len(names))]


def mean_sd(value: dict[str, float], digits: int = 1) -> str:
    """A mean and spread as ``mean ± sd``."""
    return f"{value['mean']:.{digits}f} ± {value['std']:.{digits}f}"


def _line(
    claim: str,
    where: str,
    paper_text: str,
    ours_text: str,
    paper_value: float,
    ours: float,
    signed: bool = True,
) -> dict[str, Any]:
    return {
        "claim": claim,
        "where": where,
        "paper": paper_text,
        "caplan": ours_text,
        "paper_value": paper_value,
        "caplan_value": ours,
        "verdict": verdict(paper_value, ours, signed=signed),
    }


def _transition_line(
    claim: str,
    where: str,
    theirs: tuple[float, float],
    ours: tuple[float, float],
    show: Callable[[float], str] = number,
) -> dict[str, Any]:
    """A line on a change from a first value to a second, the paper's and caplan's."""

    def text(pair: tuple[float, float]) -> str:
        return f"{show(pair[0])} → {show(pair[1])} ({signed_percent(percent(pair[1], pair[0]))})"

    return _line(
        claim,
        where,
        text(theirs),
        text(ours),
        percent(theirs[1], theirs[0]),
        percent(ours[1], ours[0]),
    )


def _long_route_lines(reproduction: Any, name: str) -> list[dict[str, Any]]:
    rows, theirs = reproduction.long_routes[name], paper.LONG_ROUTES[name]
    figures = paper.LONG_ROUTE_FIGURES[name]
    if not all(row["found"] for row in rows.values()):
        return []
    lines = []
    steps = (
        [("PATHP", "PATHP+D+S")]
        if name == "E3"
        else [("PATHP", "PATHP+D"), ("PATHP+D", "PATHP+D+S")]
    )
    for base, variant in steps:
        where = f"{figures[base]}, {figures[variant]}"
        for index, key in enumerate(("distance", "rotations")):
            claim = f"{name}, long route: {variant} against {base}, {key}"
            quoted = (theirs[base][index], theirs[variant][index])
            lines.append(
                _transition_line(claim, where, quoted, (rows[base][key], rows[variant][key]))
            )
    return lines


def paper_lines(reproduction: Any) -> list[dict[str, Any]]:
    """Every number the paper gives, beside caplan's, with a verdict each."""
    lines = []
    for name in ("E1", "E2", "E3"):
        lines += _long_route_lines(reproduction, name)
    for name in ("E1", "E2"):
        change = reproduction.pair_summaries[name]["pathp_d_s_vs_pathp"]
        for index, key in enumerate(("distance", "rotations")):
            theirs = paper.PAIR_CHANGE[name][index]
            lines.append(
                _line(
                    f"{name}, {reproduction.pairs} random pairs: PATHP+D+S against PATHP, "
                    f"total {key}",
                    "§IV, Fig. 11",
                    signed_percent(theirs),
                    signed_percent(change[key]),
                    theirs,
                    change[key],
                )
            )
    shading = [reproduction.pair_summaries[name]["shading"] for name in ("E1", "E2")]
    runs = sum(s["lowered"] + s["kept"] + s["raised"] for s in shading)
    counted = {
        key: sum(s[key] for s in shading) for key in ("lowered", "raised", "distance_changed")
    }
    total = paper.SHADING_RUNS["runs"]
    for key, claim in (
        (
            "distance_changed",
            'shading changed the distance ("the same distance in all the 100 runs")',
        ),
        ("lowered", 'shading lowered the rotations ("in 73 runs decreased")'),
        ("raised", 'shading raised the rotations ("in just 2 runs ... slightly increased")'),
    ):
        theirs = paper.SHADING_RUNS[key]
        ours = 100.0 * counted[key] / max(runs, 1)
        lines.append(
            _line(
                f"E1 + E2: {claim}",
                "§IV",
                f"{theirs} of {total} runs",
                f"{counted[key]} of {runs} runs",
                100.0 * theirs / total,
                ours,
                signed=False,
            )
        )
    for name, shade in zip(("E1", "E2"), shading, strict=True):
        theirs = paper.SHADING_EXTRA[name]
        for key, reading in (
            ("extra_of_pathp_d_percent", "of PATHP+D's rotations"),
            ("extra_points_of_pathp", "in points of PATHP's rotations"),
        ):
            lines.append(
                _line(
                    f"{name}: shading's extra reduction of rotations, read as {reading}",
                    "§IV",
                    f"{theirs}%",
                    f"{shade[key]:.1f}%",
                    theirs,
                    shade[key],
                )
            )
    lines += _navigation_lines(reproduction)
    return lines


def _navigation_lines(reproduction: Any) -> list[dict[str, Any]]:
    times, theirs = reproduction.navigation, paper.TRAVEL_TIMES
    if not times:
        return []
    quoted = (theirs["PATHP"], theirs["PATHP+D+S"])
    lines = []
    for label, key in (("ideal e-puck", "ideal_time"), ("e-puck, medium noise, mean", "time")):
        before, after = (times[v][key] for v in ("PATHP", "PATHP+D+S"))
        if isinstance(before, dict):
            before, after = before["mean"], after["mean"]
        claim = f"E3: travel time, PATHP+D+S against PATHP ({label})"
        lines.append(
            _transition_line(claim, "§IV, Fig. 14", quoted, (before, after), paper.minutes)
        )
    return lines


def targets(reproduction: Any) -> list[dict[str, Any]]:
    """The targets the bundled E1 and E2 are drawn to meet, each with caplan's value and
    whether it is met."""
    out = []
    for name in ("E1", "E2"):
        summary = reproduction.pair_summaries[name]
        shading, change = summary["shading"], summary["pathp_d_s_vs_pathp"]
        route = summary["long_route"]
        low, high = TARGETS["distance"]
        rlow, rhigh = TARGETS["rotations"]
        rows = [
            (
                "shading lowers rotations in ≥ 55 % of runs",
                shading["lowered_percent"],
                shading["lowered_percent"] >= TARGETS["lowered_percent"],
            ),
            (
                "shading raises them in ≤ 3 %",
                shading["raised_percent"],
                shading["raised_percent"] <= TARGETS["raised_percent"],
            ),
            (
                "shading never changes the distance (runs)",
                shading["distance_changed"],
                shading["distance_changed"] == 0,
            ),
            (
                "PATHP+D+S against PATHP, distance -3 … -7 %",
                change["distance"],
                low <= change["distance"] <= high,
            ),
            (
                "PATHP+D+S against PATHP, rotations -20 … -35 %",
                change["rotations"],
                rlow <= change["rotations"] <= rhigh,
            ),
            (
                "long route: PATHP distance ≥ 600",
                route["PATHP"]["distance"],
                route["PATHP"]["distance"] >= TARGETS["long_distance"],
            ),
            (
                "long route: PATHP rotations per unit of distance ≥ 0.15",
                route["pathp_rotations_per_distance"],
                route["pathp_rotations_per_distance"] >= TARGETS["long_rotations_per_distance"],
            ),
            (
                "long route: PATHP+D+S ≥ 10 % fewer rotations than PATHP",
                route["rotations_change_percent"],
                route["rotations_change_percent"] <= TARGETS["long_rotations_change"],
            ),
        ]
        out += [{"map": name, "target": t, "value": v, "met": bool(m)} for t, v, m in rows]
    return out
