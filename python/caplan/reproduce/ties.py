"""How much a route's rotations depend on the tie rule of the route phase.

The route phase (docs/model.md §5) steps to a neighbour on a cheapest path with the
lowest GD; only when several share that GD does a tie rule choose (the Euclidean
distance to the goal, then a fixed order). :func:`rotation_range` gives the fewest and
the most rotations over **every** route those candidates allow, that is, over every
possible tie rule, including ones that remember the heading. With PATHP's unit costs
every candidate has the same GD, so the range shows how far another tie rule could
move PATHP's count; with PATHP+D's costs a lateral and a diagonal candidate never tie
(§11.10), so its range is (nearly) one number.

The range is a dynamic programme over (cell, heading) states in decreasing order of
GD: one numpy step per GD level, over the cells of that level.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

import caplan

#: The eight moves as ``(dx, dy)``.
MOVES = ((-1, -1), (-1, 0), (-1, 1), (0, -1), (0, 1), (1, -1), (1, 0), (1, 1))
#: GDs count as equal within this relative tolerance, as in the route phase (§5).
TOLERANCE = 1e-9


def _allowed_moves(field: np.ndarray, lateral: float, diagonal: float) -> np.ndarray:
    """``[move, y, x]``: whether the route phase may step from a cell by that move (a
    cheapest-path neighbour with the lowest GD among them)."""
    height, width = field.shape
    padded = np.pad(field, 1, constant_values=np.inf)
    neighbour = np.stack(
        [padded[1 + dy : 1 + dy + height, 1 + dx : 1 + dx + width] for dx, dy in MOVES]
    )
    costs = np.array([diagonal if dx and dy else lateral for dx, dy in MOVES])[:, None, None]
    slack = TOLERANCE * np.maximum(1.0, np.abs(field))
    with np.errstate(invalid="ignore"):
        candidate = np.isfinite(neighbour) & (np.abs(field - costs - neighbour) <= slack)
    lowest = np.where(candidate, neighbour, np.inf).min(axis=0)
    with np.errstate(invalid="ignore"):
        return candidate & (np.abs(neighbour - lowest) <= slack)


def rotation_range(
    grid: Any, start: Sequence[int], goal: Sequence[int], variant: str
) -> tuple[int, int] | None:
    """The fewest and most rotations (docs/model.md §7) over every route the route
    phase of ``variant`` allows from ``start`` to ``goal``, whatever the tie rule;
    ``None`` when there is no route. The route caplan plans lies in the range.

    Examples
    --------
    >>> import numpy as np
    >>> grid = np.zeros((6, 9), np.uint8)
    >>> rotation_range(grid, (1, 1), (7, 4), "PATHP")   # a staircase or one bend
    (1, 5)
    >>> rotation_range(grid, (1, 1), (7, 4), "PATHP+D")
    (1, 1)
    """
    row = next(r for r in caplan.VARIANT_TABLE if r["name"] == caplan.canonical_variant(variant))
    result = caplan.plan(grid, start, goal, row["name"])
    if result.route is None:
        return None
    field = result.goal_distance
    width = field.shape[1]
    allowed = _allowed_moves(field, row["lateral_cost"], row["diagonal_cost"]).reshape(8, -1)
    offsets = np.array([dy * width + dx for dx, dy in MOVES])
    flat = field.ravel()
    # fewest[m, c] / most[m, c]: rotations of the best / worst way to reach c whose last
    # move is m; the start has no heading, so its first move costs nothing.
    fewest = np.full((8, flat.size), np.inf)
    most = np.full((8, flat.size), -np.inf)
    origin = int(start[1]) * width + int(start[0])
    target = int(goal[1]) * width + int(goal[0])
    if origin == target:
        return 0, 0
    for move in np.nonzero(allowed[:, origin])[0]:
        fewest[move, origin + offsets[move]] = most[move, origin + offsets[move]] = 0
    reached = np.isfinite(fewest).any(axis=0)
    below = np.isfinite(flat) & (flat < flat[origin])
    for level in np.unique(flat[below])[::-1]:
        cells = np.nonzero(reached & (flat == level))[0]
        low, high = fewest[:, cells], most[:, cells]
        for move in range(8):
            leaving = allowed[move, cells]
            if not leaving.any():
                continue
            # Keep the heading (no rotation) or turn from another one (one rotation).
            turned = np.delete(np.arange(8), move)
            best = np.minimum(low[move], low[turned].min(axis=0) + 1)[leaving]
            worst = np.maximum(high[move], high[turned].max(axis=0) + 1)[leaving]
            targets = cells[leaving] + offsets[move]
            np.minimum.at(fewest[move], targets, best)
            np.maximum.at(most[move], targets, worst)
            reached[targets] = True
    return int(fewest[:, target].min()), int(most[:, target].max())
