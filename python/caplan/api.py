"""The Python API: :func:`plan` and its kin normalise their inputs and call the Rust core.

Every function that plans takes the same options, one :class:`PlanOptions` value
(``variant``, ``inflate``, ``kl``, ``kd``, ``corner_cutting``, ``diffusion``; see
``docs/model.md`` §4 and §6), given whole as ``options=`` or field by field as keywords
(``inflate=0``), or both (the keywords replace fields of ``options``).

Points are ``(x, y)``: x the column, y the row, origin at the top-left cell, as in map
images and Moving AI files. Arrays are indexed ``[y, x]``.
"""

from __future__ import annotations

import math
import operator
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from caplan import _core
from caplan.errors import InvalidMapError, ParameterError

PlanOptions = _core.PlanOptions
PlanResult = _core.PlanResult
Metrics = _core.Metrics

#: Each variant's definition, in the paper's order: ``name``, ``aliases``,
#: ``lateral_cost``, ``diagonal_cost``, ``shades``, ``merges_walls``.
VARIANT_TABLE: tuple[dict[str, Any], ...] = tuple(_core.variant_table())

#: The canonical variant names, in the paper's order.
VARIANTS: tuple[str, ...] = tuple(row["name"] for row in VARIANT_TABLE)

#: The diffusion modes (docs/model.md §4).
DIFFUSIONS: tuple[str, ...] = ("exact", "stop-at-start", "literal")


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
    """Return ``value`` as an ``(x, y)`` pair of Python ints; ``TypeError`` when it is
    not one. Whether it lies in the map is the core's to say (any int, however large).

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


def plan_options(options: PlanOptions | None = None, /, **fields: Any) -> PlanOptions:
    """``options`` (default: ``PlanOptions()``) with ``fields`` replaced.

    Raises
    ------
    TypeError
        ``options`` is not a :class:`PlanOptions`, or a field name is unknown.
    ParameterError
        A field out of its range (an unknown variant, a cost that is not positive and
        finite, a negative ``inflate``, …).

    Examples
    --------
    >>> plan_options(inflate=0).inflate
    0
    >>> plan_options(PlanOptions("pathp"), kd=1.5).diagonal_cost
    1.5
    """
    if options is None:
        options = PlanOptions()
    elif not isinstance(options, PlanOptions):
        raise TypeError(f"options must be a caplan.PlanOptions, not {options!r}")
    return options.replace(**fields) if fields else options


#: The most enlargement steps a plan takes (``inflate``).
MAX_INFLATE = 2**32 - 1


def inflation_for(robot_radius: float, cell_size: float) -> int:
    """The fewest enlargement steps that keep a round robot of ``robot_radius`` metres,
    centred in a free cell, clear of every blocked cell: the smallest ``n`` with
    ``(n + 0.5) · cell_size ≥ robot_radius`` (docs/model.md §2: after ``n`` steps a free
    cell is at least ``n`` cells from a blocked one).

    Raises
    ------
    ParameterError
        A radius or cell size that is not a positive finite number of metres.

    Examples
    --------
    >>> inflation_for(0.3, 0.05), inflation_for(0.025, 0.05), inflation_for(0.0355, 0.07)
    (6, 0, 1)
    """
    for name, value in (("robot radius", robot_radius), ("cell size", cell_size)):
        try:
            number = float(value)
        except (TypeError, ValueError):
            number = math.nan
        if not (number > 0 and math.isfinite(number)):
            raise ParameterError(
                f"the {name} must be a positive finite number of metres, not {value!r}"
            )
    cells = robot_radius / cell_size
    if not cells - 0.5 <= MAX_INFLATE:
        raise ParameterError(
            f"a robot radius of {robot_radius:g} m is {cells:.3g} cells of {cell_size:g} m: "
            f"more than the {MAX_INFLATE:,} enlargement steps there can be"
        )
    steps = max(0, math.ceil(cells - 0.5 - 1e-9))
    while (steps + 0.5) * cell_size < robot_radius * (1 - 1e-12):
        steps += 1
    return steps


def with_robot_radius(
    robot_radius: float | None, cell_size: float | None, fields: dict[str, Any]
) -> dict[str, Any]:
    """``fields`` (plan options by name) with the ``inflate`` of a robot radius, when one
    is given (:func:`inflation_for`)."""
    if robot_radius is None:
        return fields
    if "inflate" in fields:
        raise ParameterError("give robot_radius or inflate, not both")
    if cell_size is None:
        raise ParameterError("robot_radius needs the map's cell size (cell_size=)")
    return {**fields, "inflate": inflation_for(robot_radius, cell_size)}


def _variant_option(variant: str | None) -> dict[str, str]:
    """``{"variant": variant}`` when one is given."""
    if variant is None:
        return {}
    if not isinstance(variant, str):
        raise TypeError(f"variant must be a string, not {variant!r}")
    return {"variant": variant}


def plan(
    grid: Any,
    start: Sequence[int],
    goal: Sequence[int],
    variant: str | None = None,
    *,
    options: PlanOptions | None = None,
    cell_size: float | None = None,
    robot_radius: float | None = None,
    **fields: Any,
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
        ``pathp+d``, ``pathp+d+s``); ``None`` for that of ``options`` (default
        PATHP+D+S).
    options, **fields
        The plan's :class:`PlanOptions`, and fields of it to replace: ``inflate``
        (enlargement steps, default 1), ``kl`` and ``kd`` (costs, ``None`` for the
        variant's: 1/1 for PATHP, 1/1.5 otherwise), ``corner_cutting`` (default
        ``True``), ``diffusion`` (``"exact"``; ``"stop-at-start"`` computes only what the
        route needs, so the route and metrics are the same and ``goal_distance`` holds
        the exact GD of the cells reached and ``inf`` or more elsewhere; ``"literal"``
        the paper's ring-by-ring wording).
    cell_size
        Metres per cell; ``metrics.length`` is then in metres (in cells when ``None``).
    robot_radius
        Metres: sets ``inflate`` to :func:`inflation_for` the radius and the cell size
        (which it needs; giving ``inflate`` too is an error).

    Returns
    -------
    PlanResult
        ``route`` ((N, 2) int32 ``(x, y)``, or ``None`` when there is no route),
        ``metrics``, ``goal_distance``, ``lattice``, ``shading_dropped``, ``steps``,
        ``timings``; ``to_dict()`` gives it JSON-ready.

    Raises
    ------
    EndpointError
        A start or goal outside the grid or on a wall or obstacle.
    InvalidMapError
        A grid that is not 2-D, empty, or holds values other than 0/1/2.
    ParameterError
        An unknown variant (the message names the valid ones) or an option out of range.
    TypeError
        A grid that does not hold integers, points that are not integer pairs, or an
        unknown option.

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
    fields = with_robot_radius(robot_radius, cell_size, fields)
    chosen = plan_options(options, **_variant_option(variant), **fields)
    return _core.plan(
        as_grid(grid), as_point("start", start), as_point("goal", goal), chosen, cell_size
    )


def astar(
    grid: Any,
    start: Sequence[int],
    goal: Sequence[int],
    *,
    options: PlanOptions | None = None,
    cell_size: float | None = None,
    robot_radius: float | None = None,
    **fields: Any,
) -> PlanResult:
    """Plan with an optimal 8-connected A* instead of the CA model, for comparison.

    Same lattice as PATHP+D (``inflate`` enlargement steps, walls and obstacles
    distinct, no shading) and the costs of the options (the variant's unless ``kl`` or
    ``kd`` are given). The heuristic never overestimates for any positive costs, so the
    route is optimal. The search runs from the goal, so ``goal_distance`` holds the
    exact goal distance of the cells it closed (``inf`` elsewhere); ``steps["diffuse"]``
    counts the cells expanded. ``variant`` is ``"A*"``.

    Examples
    --------
    >>> import numpy as np, caplan
    >>> grid = np.zeros((10, 10), np.uint8)
    >>> a = caplan.astar(grid, (0, 0), (9, 5), inflate=0)
    >>> a.metrics.cost == caplan.plan(grid, (0, 0), (9, 5), "PATHP+D", inflate=0).metrics.cost
    True
    """
    chosen = plan_options(options, **with_robot_radius(robot_radius, cell_size, fields))
    return _core.astar(
        as_grid(grid), as_point("start", start), as_point("goal", goal), chosen, cell_size
    )


@dataclass(frozen=True)
class Trace:
    """A plan with the frames of its phases, for animations.

    ``frames`` is uint8 ``[frame, y, x]``: the cell codes of docs/model.md §1, plus 8
    (GD set by a lateral update in this frame), 9 (by a diagonal update), 10 (GD set
    earlier), 11 (route).
    """

    result: PlanResult
    frames: np.ndarray
    labels: tuple[str, ...]


def trace(
    grid: Any,
    start: Sequence[int],
    goal: Sequence[int],
    variant: str | None = None,
    *,
    max_frames: int = 300,
    options: PlanOptions | None = None,
    cell_size: float | None = None,
    **fields: Any,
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
    chosen = plan_options(options, **_variant_option(variant), **fields)
    result, frames, labels = _core.trace(
        as_grid(grid),
        as_point("start", start),
        as_point("goal", goal),
        chosen,
        cell_size,
        max(8, operator.index(max_frames)),
    )
    return Trace(result, frames, tuple(labels))


def goal_distance(
    grid: Any,
    goal: Sequence[int],
    *,
    options: PlanOptions | None = None,
    **fields: Any,
) -> np.ndarray:
    """Return the goal-distance field alone, without planning a route.

    Useful to plan many starts to one goal: the route from any start descends this
    field. It is the field on the lattice of the options' variant after phases 1 and 2
    with only the goal written in, with the options' costs. Without ``options`` the
    defaults are those of PATHP+D on the map as it is: ``PlanOptions("PATHP+D",
    inflate=0)`` (walls and obstacles distinct, costs 1/1.5, no enlargement, no
    shading). Literal diffusion here spreads over every reachable cell.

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
    base = PlanOptions("PATHP+D", inflate=0) if options is None else options
    chosen = plan_options(base, **fields)
    return _core.goal_distance(as_grid(grid), as_point("goal", goal), chosen)


def preprocess(grid: Any, *, options: PlanOptions | None = None, **fields: Any) -> np.ndarray:
    """Return the lattice of phases 1 and 2 of the options' variant, without start or
    goal: uint8 ``[y, x]`` codes of docs/model.md §1. Its free cells (0) are those a
    route may use whatever the endpoints.

    Examples
    --------
    >>> import numpy as np, caplan
    >>> grid = np.zeros((3, 3), np.uint8)
    >>> grid[1, 1] = 2
    >>> caplan.preprocess(grid, variant="PATHP+D").tolist()
    [[4, 4, 4], [4, 2, 4], [4, 4, 4]]
    """
    return _core.preprocess(as_grid(grid), plan_options(options, **fields))


#: The stages :func:`phase_lattice` shows.
PHASES: tuple[str, ...] = ("map", "enlarged", "shaded")


def phase_lattice(
    grid: Any,
    phase: str,
    *,
    start: Sequence[int] | None = None,
    goal: Sequence[int] | None = None,
    options: PlanOptions | None = None,
    **fields: Any,
) -> np.ndarray:
    """The lattice of ``grid`` at a stage of preprocessing, uint8 ``[y, x]`` codes of
    docs/model.md §1: ``"map"`` as loaded, ``"enlarged"`` after phase 1 (of PATHP+D, or
    PATHP's for that variant), ``"shaded"`` after phase 2 of the options' variant. With
    both endpoints it is the lattice the planner really uses (they are never enlarged or
    shaded, and shading that encloses one is dropped); endpoints inside the map are
    marked (5 start, 6 goal).

    Examples
    --------
    >>> import numpy as np
    >>> grid = np.zeros((3, 4), np.uint8)
    >>> phase_lattice(grid, "enlarged", start=(1, 1), goal=(2, 1), inflate=1).tolist()
    [[3, 3, 3, 3], [3, 5, 6, 3], [3, 3, 3, 3]]
    """
    if phase not in PHASES:
        raise ParameterError(f"phase must be one of {', '.join(PHASES)}, not {phase!r}")
    cells = as_grid(grid)
    chosen = plan_options(options, **fields)
    if phase == "enlarged" and chosen.variant != "PATHP":
        chosen = chosen.replace(variant="PATHP+D")
    if phase != "map" and start is not None and goal is not None:
        return plan(cells, start, goal, options=chosen).lattice.copy()
    lattice = cells.copy() if phase == "map" else _core.preprocess(cells, chosen)
    height, width = lattice.shape
    for point, code in ((start, 5), (goal, 6)):
        if point is not None:
            x, y = as_point("endpoint", point)
            if 0 <= x < width and 0 <= y < height:
                lattice[y, x] = code
    return lattice


def border_walls(grid: Any) -> np.ndarray:
    """Return ``grid`` with the blocked regions that touch its border as walls (1) and
    the other blocked cells as obstacles (2): how maps without a wall class tell them
    apart (docs/model.md §11).

    Examples
    --------
    >>> border_walls([[2, 0, 0], [0, 0, 0], [0, 2, 0]]).tolist()
    [[1, 0, 0], [0, 0, 0], [0, 1, 0]]
    """
    return _core.border_walls(as_grid(grid))


#: ``auto_walls`` (and ``walls="auto"``) makes internal regions walls, the largest
#: first, until PATHP+D+S with one enlargement step shades at most this share of the
#: free cells.
AUTO_SHADED_SHARE = 0.10


def auto_walls(grid: Any, *, inflate: int = 1, share: float = AUTO_SHADED_SHARE) -> np.ndarray:
    """Return ``grid`` with walls told from obstacles as ``walls="auto"`` does
    (docs/model.md §11): :func:`border_walls`, then, while PATHP+D+S with ``inflate``
    enlargement steps would shade more than ``share`` of the free cells, the internal
    blocked regions of more than ``T`` cells walls too, for the largest ``T`` that keeps
    the shading within ``share``.

    Examples
    --------
    >>> import numpy as np
    >>> u = np.zeros((6, 9), np.uint8)
    >>> u[1:5, 2] = u[1:5, 6] = u[4, 2:7] = 2  # a U of 11 cells shading 9 of 43
    >>> kept = auto_walls(u, inflate=0, share=0.5)  # 21 % is within a half
    >>> walled = auto_walls(u, inflate=0, share=0.1)  # over a tenth: the U is a wall
    >>> int((kept == 2).sum()), int((walled == 1).sum())
    (11, 11)
    """
    if not (0.0 <= share <= 1.0):
        raise ParameterError(f"share must be from 0 to 1, not {share!r}")
    steps = plan_options(inflate=inflate).inflate  # checked as a plan's
    cells, _, _ = _core.auto_walls(as_grid(grid), inflate=steps, share=share)
    return cells


def canonical_variant(name: str) -> str:
    """The canonical name of a variant name or alias (``ParameterError`` for others).

    Examples
    --------
    >>> canonical_variant("ds")
    'PATHP+D+S'
    """
    return _core.canonical_variant(name)
