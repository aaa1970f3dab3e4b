"""Whether an answer agrees with the reference: a planner's time is reported only once
it does.

A goal-distance answer is the whole field ``[y, x]`` (``inf`` where a cell is
unreachable) or the GD of some cells by ``(x, y)``; a route answer is the path of
``(x, y)`` cells from the start to the goal, whose cost is compared with the start's GD.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np

from caplan.bench.maps import Point

#: A goal-distance answer: the whole field ``[y, x]``, or the GD of some ``(x, y)`` cells.
Distances = np.ndarray | Mapping[Point, float]


class AgreementError(AssertionError):
    """caplan's answer differs from the reference: no time is reported for it."""


def check_field(field_values: np.ndarray, reference: np.ndarray, what: str) -> None:
    """Raise :class:`AgreementError` unless the two float ``[y, x]`` fields are equal:
    the same cells infinite, the others equal up to 1e-9 relative."""
    if field_values.shape != reference.shape:
        raise AgreementError(f"{what}: shape {field_values.shape} != {reference.shape}")
    finite = np.isfinite(reference)
    if not np.array_equal(finite, np.isfinite(field_values)):
        count = int((finite != np.isfinite(field_values)).sum())
        raise AgreementError(f"{what}: {count} cells differ in reachability")
    if not np.allclose(field_values[finite], reference[finite], rtol=1e-9, atol=1e-9):
        bad = np.argwhere(finite & ~np.isclose(field_values, reference, rtol=1e-9, atol=1e-9))
        y, x = bad[0]
        raise AgreementError(
            f"{what}: {len(bad)} cells differ, e.g. ({x}, {y}): "
            f"{field_values[y, x]} != {reference[y, x]}"
        )


def check_value(value: float, expected: float, what: str) -> None:
    """Raise :class:`AgreementError` unless ``value`` equals ``expected`` (1e-9 relative)."""
    if not math.isclose(value, expected, rel_tol=1e-9, abs_tol=1e-9):
        raise AgreementError(f"{what}: {value} != {expected}")


def check_distances(answer: Distances, reference: np.ndarray, start: Point, what: str) -> None:
    """Raise :class:`AgreementError` unless ``answer`` agrees with the ``reference``
    field: as a whole field, or at each cell it gives, the start among them."""
    if isinstance(answer, np.ndarray):
        check_field(answer, reference, what)
        return
    if start not in answer:
        raise AgreementError(f"{what}: no GD for the start {start}")
    for (x, y), value in answer.items():
        check_value(value, float(reference[y, x]), f"{what} GD({x}, {y})")


def path_cost(
    path: Sequence[Sequence[int]], free: np.ndarray, lateral: float, diagonal: float
) -> float:
    """The cost of a path of ``(x, y)`` cells, each step to one of the 8 neighbours of a
    free cell; :class:`AgreementError` for a step that is not one.

    Examples
    --------
    >>> path_cost([(0, 0), (1, 1), (2, 1)], np.ones((2, 3), bool), 1.0, 1.5)
    2.5
    """
    points = np.asarray(path, dtype=np.int64).reshape(-1, 2)
    if len(points) == 0:
        return math.inf
    if not free[points[:, 1], points[:, 0]].all():
        raise AgreementError("the path crosses a blocked cell")
    steps = np.abs(np.diff(points, axis=0))
    if (steps.max(axis=1, initial=1) != 1).any() if len(steps) else False:
        raise AgreementError("the path has a step that is not to a neighbour")
    diagonal_steps = int((steps.sum(axis=1) == 2).sum())
    return (len(steps) - diagonal_steps) * lateral + diagonal_steps * diagonal


def check_route(
    path: Sequence[Sequence[int]],
    free: np.ndarray,
    ends: tuple[Point, Point],
    diagonal: float,
    expected: float,
    what: str,
) -> float:
    """The cost of ``path`` (lateral steps 1, diagonal ones ``diagonal``); raise
    :class:`AgreementError` unless it runs over ``free`` cells from ``ends[0]`` to
    ``ends[1]`` at the cost ``expected``."""
    points = np.asarray(path, dtype=np.int64).reshape(-1, 2)
    if len(points) == 0 or (tuple(points[0]), tuple(points[-1])) != ends:
        raise AgreementError(f"{what}: the path does not run from {ends[0]} to {ends[1]}")
    cost = path_cost(points, free, 1.0, diagonal)
    check_value(cost, expected, f"{what} cost")
    return cost
