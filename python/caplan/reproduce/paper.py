"""Every number the paper reports (docs/model.md §10), with the figure or section it
comes from, for the report to set beside caplan's.
"""

from __future__ import annotations

#: The long route of each environment, "crossing all the rooms": (distance,
#: rotations) per variant (paper §IV).
LONG_ROUTES: dict[str, dict[str, tuple[float, int]]] = {
    "E1": {"PATHP": (738, 158), "PATHP+D": (702, 144), "PATHP+D+S": (702, 122)},
    "E2": {"PATHP": (747, 211), "PATHP+D": (697, 150), "PATHP+D+S": (697, 132)},
    "E3": {"PATHP": (235, 54), "PATHP+D+S": (225, 38)},
}
#: The figure of each long route.
LONG_ROUTE_FIGURES: dict[str, dict[str, str]] = {
    "E1": {"PATHP": "Fig. 7(a)", "PATHP+D": "Fig. 8(a)", "PATHP+D+S": "Fig. 8(b)"},
    "E2": {"PATHP": "Fig. 7(b)", "PATHP+D": "Fig. 9(a)", "PATHP+D+S": "Fig. 9(b)"},
    "E3": {"PATHP": "Fig. 13(a)", "PATHP+D+S": "Fig. 13(b)"},
}
#: Random pairs per environment (paper §IV, Fig. 10).
PAIRS = 50
#: PATHP+D+S against PATHP over the 50 random pairs: change of total distance and of
#: total rotations, in percent (paper §IV, Fig. 11).
PAIR_CHANGE: dict[str, tuple[float, float]] = {"E1": (-4.3, -23.2), "E2": (-5.1, -25.7)}
#: "an extra reduction of 10,4% in E1 and 8,4% in E2" of rotations by the shading
#: (PATHP+D+S against PATHP+D, paper §IV); the paper does not say of what.
SHADING_EXTRA: dict[str, float] = {"E1": 10.4, "E2": 8.4}
#: The shading over the 100 runs of E1 and E2: "returned the same distance in all the
#: 100 runs", rotations "decreased" in 73 runs and "slightly increased" in 2 (§IV).
SHADING_RUNS = {"runs": 100, "lowered": 73, "raised": 2, "distance_changed": 0}
#: The e-puck's travel time on E3 in Webots, seconds: 15'05" with PATHP, 14'15" with
#: PATHP+D+S (paper §IV, Fig. 14).
TRAVEL_TIMES: dict[str, float] = {"PATHP": 905.0, "PATHP+D+S": 855.0}


def percent(value: float, base: float) -> float:
    """``100 × (value - base) / base``: the paper's "reduces x %" is ``-x``.

    Examples
    --------
    >>> round(percent(702, 738), 1), round(percent(122, 144), 1)
    (-4.9, -15.3)
    """
    return 0.0 if base == 0 else 100.0 * (value - base) / base


def minutes(seconds: float) -> str:
    """A time in minutes and seconds, as the paper writes it.

    Examples
    --------
    >>> print(minutes(905), minutes(77.76))
    15'05.0" 1'17.8"
    """
    whole, rest = divmod(round(seconds, 1), 60)
    return f"{int(whole)}'{rest:04.1f}\""
