"""Dynamic maps: a :class:`Planner` that keeps its lattice and goal distance as map cells
change, and :class:`DStarLite` beside it.

Both are the core's classes; this module normalises their inputs the way :func:`caplan.plan`
does (any integer grid, ``(x, y)`` points, the plan options whole or as keywords).
Points are ``(x, y)``; arrays are indexed ``[y, x]``.
"""

from __future__ import annotations

import operator
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from caplan import _core
from caplan.api import PlanOptions, PlanResult, _variant_option, as_grid, as_point, plan_options
from caplan.errors import InvalidMapError

if TYPE_CHECKING:
    from typing_extensions import Self

RouteResult = _core.RouteResult


def as_cells(cells: Any) -> np.ndarray:
    """Return ``cells`` as an int64 ``(N, 2)`` array of ``(x, y)``; one pair is one cell.

    Whether they lie in the map is the core's to say.

    Examples
    --------
    >>> as_cells([(1, 2), (3, 4)]).tolist()
    [[1, 2], [3, 4]]
    >>> as_cells((5, 6)).shape
    (1, 2)
    """
    array = np.asarray(cells)
    if array.size == 0:
        return np.zeros((0, 2), np.int64)
    if array.dtype.kind not in "iu":
        raise TypeError(f"cells must be (x, y) pairs of integers, not {array.dtype} values")
    if array.ndim == 1 and array.shape == (2,):
        array = array.reshape(1, 2)
    if array.ndim != 2 or array.shape[1] != 2:
        raise TypeError(f"cells must be an (N, 2) array of (x, y), not shape {array.shape}")
    if array.dtype == np.uint64 and (array > np.iinfo(np.int64).max).any():
        # Far outside any map; the core names the cell.
        array = np.minimum(array, np.iinfo(np.int64).max)
    return np.ascontiguousarray(array, dtype=np.int64)


def as_value(value: Any) -> int:
    """Return ``value`` as a map code: 0 (free), 1 (wall) or 2 (obstacle).

    Examples
    --------
    >>> as_value(np.uint8(2))
    2
    """
    try:
        code = operator.index(value)
    except TypeError:
        raise TypeError(f"value must be an integer map code, not {value!r}") from None
    if code not in (0, 1, 2):
        raise InvalidMapError(
            f"value {code} is not a map code; a map cell must be 0 (free), 1 (wall) or 2 (obstacle)"
        )
    return code


def _options(
    variant: str | None, options: PlanOptions | None, fields: dict[str, Any]
) -> PlanOptions:
    return plan_options(options, **_variant_option(variant), **fields)


class _Dynamic:
    """What both classes take, normalised before the core checks it: the map, the goal
    and the plan options when made (as :func:`caplan.plan` takes them), and the changes.
    """

    grid: np.ndarray

    def __new__(
        cls,
        grid: Any,
        goal: Sequence[int],
        variant: str | None = None,
        *,
        options: PlanOptions | None = None,
        cell_size: float | None = None,
        **fields: Any,
    ) -> Self:
        chosen = _options(variant, options, fields)
        made: Self = super().__new__(  # type: ignore[misc, call-arg]
            cls, as_grid(grid), as_point("goal", goal), chosen, cell_size
        )
        return made

    def set_cells(self, cells: Any, value: int) -> None:
        """Set the map cells ``cells`` (an ``(N, 2)`` array of ``(x, y)``) to ``value``.

        Raises
        ------
        ParameterError
            A cell outside the map.
        InvalidMapError
            A value other than 0, 1 or 2.
        EndpointError
            A change that would block the goal.

        Nothing is changed when a change is refused.
        """
        super().set_cells(as_cells(cells), as_value(value))  # type: ignore[misc]

    def update(self, grid: Any) -> None:
        """Replace the map by ``grid``, of the same shape; only the differences apply.

        Raises
        ------
        InvalidMapError
            Another shape, or a value other than 0, 1 or 2.
        EndpointError
            A map whose goal cell is blocked.
        """
        cells = as_grid(grid)
        if cells.shape != self.grid.shape:
            raise InvalidMapError(
                f"the new grid has shape {cells.shape} ([y, x]); the map has {self.grid.shape}"
            )
        super().update(cells)  # type: ignore[misc]


class Planner(_Dynamic, _core.Planner):
    """A planner for one goal on a map that changes.

    It keeps the lattice of phases 1 and 2 and the goal distance, and repairs them
    around the changed cells (docs/model.md §2–§4): enlargement within ``inflate``
    cells, ECR in a region grown until its result is exact, the goal distance by a
    raise and a lower wave in the exact wave's ticks (the full wave when more than an
    eighth of the cells would be raised). ``plan(start)`` equals
    ``caplan.plan(planner.grid, start, planner.goal, options)`` on the current map:
    route, metrics, goal distance (bit for bit), lattice and ``shading_dropped``.

    Parameters
    ----------
    grid
        2-D integer array ``[y, x]``: 0 free, 1 wall, 2 obstacle.
    goal
        ``(x, y)`` of the goal, a free cell.
    variant, options, **fields
        The plan options, as :func:`caplan.plan` takes them.
    cell_size
        Metres per cell; route lengths are then in metres.

    Attributes
    ----------
    grid, lattice, goal_distance
        Copies of the current map, of the lattice after phases 1 and 2 (goal, no
        start) and of its goal distance.
    goal
        The goal; setting it repairs the lattice and diffuses a new field.
    last_update
        What the last change did, per phase (``method``: ``local``, ``whole``,
        ``unchanged`` or ``deferred``; ``cells``; ``seconds``), and how the last plan
        got its field (``plan["source"]``: ``kept``, ``diffused`` or ``whole``, with
        the ``reason``).
    nbytes
        Bytes of the map, lattice and field kept.

    Examples
    --------
    >>> import numpy as np, caplan
    >>> grid = np.zeros((40, 60), np.uint8)
    >>> planner = caplan.Planner(grid, goal=(50, 20), variant="PATHP+D")
    >>> planner.set_cells([(30, y) for y in range(17, 24)], 2)
    >>> grid[17:24, 30] = 2
    >>> kept, whole = planner.plan((5, 20)), caplan.plan(grid, (5, 20), (50, 20), "PATHP+D")
    >>> kept.metrics.cost == whole.metrics.cost
    True
    >>> np.array_equal(kept.goal_distance, whole.goal_distance)
    True
    >>> planner.last_update["diffuse"]["method"]
    'local'
    """

    def plan(self, start: Sequence[int]) -> PlanResult:
        """The plan from ``start``, as :func:`caplan.plan` returns it on the current map."""
        return super().plan(as_point("start", start))

    def route(self, start: Sequence[int]) -> RouteResult:
        """The route from ``start`` and its metrics, as :meth:`plan` gives them, without
        copying the field and the lattice."""
        return super().route(as_point("start", start))


class DStarLite(_Dynamic, _core.DStarLite):
    """D* Lite (Koenig and Likhachev, 2002) on the :class:`Planner`'s lattice.

    The lattice of the variant after phases 1 and 2 with the start and the goal written
    in before them, the same costs and corner rule; the search runs from the goal and
    is repaired as cells change and the robot moves. Its route costs equal the
    planner's GD(start). ``last_update`` holds the cells the last route expanded.

    Examples
    --------
    >>> import numpy as np, caplan
    >>> grid = np.zeros((12, 20), np.uint8)
    >>> search = caplan.DStarLite(grid, goal=(18, 6), variant="PATHP+D")
    >>> search.route((1, 6)).metrics.cost
    17.0
    >>> search.set_cells([(9, y) for y in range(3, 11)], 2)
    >>> search.route((1, 6)).metrics.cost == caplan.plan(
    ...     search.grid, (1, 6), (18, 6), "PATHP+D").metrics.cost
    True
    """

    def route(self, start: Sequence[int]) -> RouteResult:
        """The route from ``start`` (the robot's cell) and its metrics."""
        return super().route(as_point("start", start))
