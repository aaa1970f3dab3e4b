"""The Python API: :func:`plan` normalises its inputs and calls the Rust core.

Points are ``(x, y)``: x the column, y the row, origin at the top-left cell, as in map
images and Moving AI files. Arrays are indexed ``[y, x]``.
"""

from __future__ import annotations

import operator
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from caplan import _core
from caplan.errors import InvalidMapError

PlanResult = _core.PlanResult
Metrics = _core.Metrics

#: The canonical variant names, in the paper's order.
VARIANTS: tuple[str, ...] = tuple(_core.variants())


def as_grid(grid: Any) -> np.ndarray:
    """Return ``grid`` as a C-contiguous uint8 ``[y, x]`` array of map codes.

    Any integer or bool array is accepted; the values must be 0 (free), 1 (wall) or
    2 (obstacle).

    Raises
    ------
    TypeError
        If the array does not hold integers.
    InvalidMapError
        If it is not 2-D, is empty, or holds another value.

    Examples
    --------
    >>> as_grid([[0, 1], [2, 0]]).dtype
    dtype('uint8')
    """
    array = np.asarray(grid)
    if array.dtype.kind not in "biu":
        raise TypeError(f"grid must hold integers (0 free, 1 wall, 2 obstacle), not {array.dtype}")
    if array.ndim != 2:
        raise InvalidMapError(f"the map must be 2-D [y, x], not {array.ndim}-D")
    if array.size == 0:
        raise InvalidMapError(f"the map is empty (shape {array.shape})")
    if array.dtype != np.uint8:
        bad = (array < 0) | (array > 2)
        if bad.any():
            y, x = np.argwhere(bad)[0]
            raise InvalidMapError(
                f"cell ({x}, {y}) holds {array[y, x]}; a map cell must be 0 (free), "
                "1 (wall) or 2 (obstacle)"
            )
    return np.ascontiguousarray(array, dtype=np.uint8)


def as_point(name: str, value: Any) -> tuple[int, int]:
    """Return ``value`` as an ``(x, y)`` pair of ints; ``TypeError`` when it is not one.

    Examples
    --------
    >>> as_point("start", (np.int64(3), 4))
    (3, 4)
    """
    if isinstance(value, (str, bytes)) or not isinstance(value, (Sequence, np.ndarray)):
        raise TypeError(f"{name} must be an (x, y) pair of integers, not {value!r}")
    if len(value) != 2:
        raise TypeError(f"{name} must be an (x, y) pair of integers, not {value!r}")
    try:
        return operator.index(value[0]), operator.index(value[1])
    except TypeError:
        raise TypeError(f"{name} must be an (x, y) pair of integers, not {value!r}") from None


def _steps(inflate: int) -> int:
    steps = operator.index(inflate)
    if steps < 0:
        raise ValueError(f"inflate must be 0 or more steps, not {inflate}")
    return steps


def _cell_size(cell_size: float | None) -> float:
    size = 1.0 if cell_size is None else float(cell_size)
    if not (size > 0 and np.isfinite(size)):
        raise ValueError(f"cell_size must be a positive number of metres, not {cell_size!r}")
    return size


def _variant(variant: Any) -> str:
    if not isinstance(variant, str):
        raise TypeError(f"variant must be a string, not {variant!r}")
    return variant


def _cost(name: str, value: float | None) -> float | None:
    if value is None:
        return None
    cost = float(value)
    if not (cost > 0 and np.isfinite(cost)):
        raise ValueError(f"{name} must be a positive finite cost, not {value!r}")
    return cost


def plan(
    grid: Any,
    start: Sequence[int],
    goal: Sequence[int],
    variant: str = "PATHP+D+S",
    *,
    inflate: int = 1,
    kl: float | None = None,
    kd: float | None = None,
    corner_cutting: bool = True,
    literal: bool = False,
    cell_size: float | None = None,
    stop_at_start: bool = False,
) -> PlanResult:
    """Plan a route on ``grid`` from ``start`` to ``goal`` with one variant of the model.

    Parameters
    ----------
    grid
        2-D integer array ``[y, x]``: 0 free, 1 wall, 2 obstacle.
    start, goal
        ``(x, y)`` cells: x the column, y the row, origin top-left.
    variant
        ``"PATHP"``, ``"PATHP+D"`` or ``"PATHP+D+S"`` (aliases ``pathp``, ``d``, ``ds``,
        ``pathp+d``, ``pathp+d+s``).
    inflate
        Enlargement steps (phase 1).
    kl, kd
        Lateral and diagonal costs; ``None`` means the variant's own (1/1 for PATHP,
        1/1.5 otherwise).
    corner_cutting
        Whether a diagonal move may pass between two blocked orthogonal cells.
    literal
        The paper's literal ring-by-ring diffusion instead of the exact one.
    cell_size
        Metres per cell; ``metrics.length`` is then in metres (in cells when ``None``).
    stop_at_start
        Exact mode: only what the route needs. The diffusion stops once the start has
        its GD, and with costs of a small integer ratio (the variants' own) it first
        tries A*-like bounds, leaving out the cells no route within the bound can use.
        The route and metrics are the same; ``goal_distance`` then holds the exact GD of
        the cells it reached, and ``inf`` or more than their GD elsewhere.

    Returns
    -------
    PlanResult
        ``route`` ((N, 2) int32 ``(x, y)``, or ``None`` when there is no route),
        ``metrics``, ``goal_distance``, ``lattice``, ``shading_dropped``, ``steps``,
        ``timings``.

    Raises
    ------
    EndpointError
        A start or goal outside the grid or on a wall or obstacle.
    InvalidMapError
        A grid that is not 2-D, empty, or holds values other than 0/1/2.
    TypeError
        A grid that does not hold integers, or points that are not integer pairs.
    ValueError
        An unknown variant (the message names the valid ones) or a bad parameter.

    Examples
    --------
    >>> import numpy as np, caplan
    >>> grid = np.zeros((5, 7), np.uint8)
    >>> grid[1:4, 3] = 2
    >>> p = caplan.plan(grid, start=(0, 2), goal=(6, 2), variant="PATHP+D", inflate=0)
    >>> p.route.tolist()
    [[0, 2], [1, 1], [2, 0], [3, 0], [4, 1], [5, 2], [6, 2]]
    >>> p.metrics.distance, p.metrics.rotations
    (8.0, 3)
    """
    return _core.plan(
        as_grid(grid),
        as_point("start", start),
        as_point("goal", goal),
        _variant(variant),
        inflate=_steps(inflate),
        kl=_cost("kl", kl),
        kd=_cost("kd", kd),
        corner_cutting=bool(corner_cutting),
        literal=bool(literal),
        cell_size=_cell_size(cell_size),
        stop_at_start=bool(stop_at_start),
    )


def astar(
    grid: Any,
    start: Sequence[int],
    goal: Sequence[int],
    *,
    inflate: int = 1,
    kl: float = 1.0,
    kd: float = 1.5,
    corner_cutting: bool = True,
    cell_size: float | None = None,
) -> PlanResult:
    """Plan with an optimal 8-connected A* instead of the CA model, for comparison.

    Same lattice as PATHP+D (``inflate`` enlargement steps, walls and obstacles
    distinct, no shading) and the same costs; the heuristic is the octile distance with
    those costs (consistent, so the route is optimal). The search runs from the goal,
    so ``goal_distance`` holds the exact goal distance of the cells it closed (``inf``
    elsewhere); ``steps["diffuse"]`` counts the cells expanded. ``variant`` is ``"A*"``.

    Examples
    --------
    >>> import numpy as np, caplan
    >>> grid = np.zeros((10, 10), np.uint8)
    >>> a = caplan.astar(grid, (0, 0), (9, 5), inflate=0)
    >>> a.metrics.cost == caplan.plan(grid, (0, 0), (9, 5), "PATHP+D", inflate=0).metrics.cost
    True
    """
    return _core.astar(
        as_grid(grid),
        as_point("start", start),
        as_point("goal", goal),
        inflate=_steps(inflate),
        kl=_cost("kl", kl),
        kd=_cost("kd", kd),
        corner_cutting=bool(corner_cutting),
        cell_size=_cell_size(cell_size),
    )


@dataclass(frozen=True)
class Trace:
    """A plan with the frames of its phases, for animations.

    ``frames`` is uint8 ``[frame, y, x]``: SPEC §1 states, plus 8 (GD set by a lateral
    update in this frame), 9 (by a diagonal update), 10 (GD set earlier), 11 (route).
    """

    result: PlanResult
    frames: np.ndarray
    labels: tuple[str, ...]


def trace(
    grid: Any,
    start: Sequence[int],
    goal: Sequence[int],
    variant: str = "PATHP+D+S",
    *,
    inflate: int = 1,
    kl: float | None = None,
    kd: float | None = None,
    corner_cutting: bool = True,
    literal: bool = False,
    cell_size: float | None = None,
    max_frames: int = 300,
) -> Trace:
    """Plan like :func:`plan` and record frames: the map, each enlargement and ECR step,
    the diffusion wave and the route being built (steps are grouped past ``max_frames``).

    Examples
    --------
    >>> import numpy as np, caplan
    >>> t = caplan.trace(np.zeros((4, 6), np.uint8), (0, 0), (5, 3), "PATHP+D", inflate=0)
    >>> t.labels[0], t.frames.shape[1:]
    ('map', (4, 6))
    """
    result, frames, labels = _core.trace(
        as_grid(grid),
        as_point("start", start),
        as_point("goal", goal),
        _variant(variant),
        inflate=_steps(inflate),
        kl=_cost("kl", kl),
        kd=_cost("kd", kd),
        corner_cutting=bool(corner_cutting),
        literal=bool(literal),
        cell_size=_cell_size(cell_size),
        max_frames=max(8, operator.index(max_frames)),
    )
    return Trace(result, frames, tuple(labels))


def goal_distance(
    grid: Any,
    goal: Sequence[int],
    *,
    kl: float = 1.0,
    kd: float = 1.5,
    inflate: int = 0,
    corner_cutting: bool = True,
    literal: bool = False,
) -> np.ndarray:
    """Return the goal-distance field alone, without planning a route.

    Useful to plan many starts to one goal: the route from any start descends this
    field. Walls and obstacles are distinct and nothing is shaded (as PATHP+D).

    Parameters
    ----------
    grid
        2-D integer array ``[y, x]``: 0 free, 1 wall, 2 obstacle.
    goal
        ``(x, y)`` of the goal.
    kl, kd
        Lateral and diagonal costs.
    inflate
        Enlargement steps applied first.
    corner_cutting, literal
        As for :func:`plan`; literal mode here spreads over every reachable cell.

    Returns
    -------
    numpy.ndarray
        float64 ``[y, x]``, ``inf`` where a cell has no GD.

    Examples
    --------
    >>> import numpy as np, caplan
    >>> caplan.goal_distance(np.zeros((2, 3), np.uint8), goal=(0, 0))
    array([[0. , 1. , 2. ],
           [1. , 1.5, 2.5]])
    """
    return _core.goal_distance(
        as_grid(grid),
        as_point("goal", goal),
        kl=_cost("kl", kl),
        kd=_cost("kd", kd),
        inflate=_steps(inflate),
        corner_cutting=bool(corner_cutting),
        literal=bool(literal),
    )
