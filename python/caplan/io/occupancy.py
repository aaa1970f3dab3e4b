"""map_server's rules from grey levels to free, occupied and unknown cells.

A level runs from 0 (black) to the image's full scale (white: 255 for 8-bit images,
65535 for 16-bit ones, 1 for float images). The planner has no class for unknown
cells, so they become obstacles, or free floor when the caller asks for it.
"""

from __future__ import annotations

import numpy as np

from caplan.codes import FREE, OBSTACLE

#: map_server's defaults: occupied above this occupancy probability...
DEFAULT_OCCUPIED_THRESH = 0.65
#: ... and free below this one.
DEFAULT_FREE_THRESH = 0.196

#: A raw map's largest known value: occupancies are percentages, above is unknown.
_RAW_KNOWN = 100


def trinary(
    levels: np.ndarray,
    full_scale: float,
    *,
    negate: bool = False,
    occupied: float = DEFAULT_OCCUPIED_THRESH,
    free: float = DEFAULT_FREE_THRESH,
    unknown: str = "blocked",
) -> np.ndarray:
    """Cells from grey levels by map_server's trinary rule.

    The occupancy is ``p = (full_scale - v) / full_scale`` (``v / full_scale`` when
    negated): occupied above ``occupied``, free below ``free``, unknown between.

    Examples
    --------
    >>> levels = np.array([[0.0, 100.0, 254.0]])
    >>> trinary(levels, 255.0).tolist(), trinary(levels, 255.0, unknown="free").tolist()
    ([[2, 2, 0]], [[2, 0, 0]])
    """
    probability = levels / full_scale if negate else (full_scale - levels) / full_scale
    grid = _unknown_cells(levels.shape, unknown)
    grid[probability > occupied] = OBSTACLE
    grid[probability < free] = FREE
    return grid


def raw(
    levels: np.ndarray,
    full_scale: float,
    *,
    occupied: float = DEFAULT_OCCUPIED_THRESH,
    free: float = DEFAULT_FREE_THRESH,
    unknown: str = "blocked",
) -> np.ndarray:
    """Cells from grey levels by map_server's raw rule.

    The 8-bit value is the occupancy in percent (levels of other scales are brought to
    0..255 first); above 100 is unknown.

    Examples
    --------
    >>> raw(np.array([[0.0, 50.0, 100.0, 255.0]]), 255.0, unknown="free").tolist()
    [[0, 0, 2, 0]]
    """
    percent = levels if full_scale == 255 else levels * (255.0 / full_scale)
    grid = _unknown_cells(levels.shape, unknown)
    known = percent <= _RAW_KNOWN
    grid[known & (percent > occupied * 100)] = OBSTACLE
    grid[known & (percent < free * 100)] = FREE
    return grid


def _unknown_cells(shape: tuple[int, ...], unknown: str) -> np.ndarray:
    return np.full(shape, OBSTACLE if unknown == "blocked" else FREE, np.uint8)
