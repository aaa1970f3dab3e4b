"""What a reader is told besides the file: the settings of :func:`caplan.load_map`."""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass

from caplan.errors import ParameterError
from caplan.io.limits import DEFAULT_MAX_CELLS

#: Default largest RGB distance from a palette colour a pixel may have.
DEFAULT_TOLERANCE = 80.0

#: How unknown cells of an occupancy map (ROS, greyscale) count.
UNKNOWN_CHOICES = ("blocked", "free")


@dataclass(frozen=True)
class ReadOptions:
    """The settings every map reader takes; each uses those its format needs.

    Attributes
    ----------
    unknown : str
        ``"blocked"`` or ``"free"``: unknown cells of ROS and greyscale maps.
    tolerance : float
        Palette images: the largest RGB distance from a palette colour.
    max_cells : int
        Refuse maps with more cells, before reading their cells.

    Raises
    ------
    ValueError
        A setting out of its range.

    Examples
    --------
    >>> ReadOptions(unknown="free").max_cells
    67108864
    >>> ReadOptions(max_cells=0)
    Traceback (most recent call last):
    ...
    caplan.ParameterError: max_cells must be a positive integer, not 0
    """

    unknown: str = "blocked"
    tolerance: float = DEFAULT_TOLERANCE
    max_cells: int = DEFAULT_MAX_CELLS

    def __post_init__(self) -> None:
        if self.unknown not in UNKNOWN_CHOICES:
            raise ParameterError(f"unknown must be 'blocked' or 'free', not {self.unknown!r}")
        tolerance = self.tolerance
        if isinstance(tolerance, bool) or not isinstance(tolerance, numbers.Real):
            raise ParameterError(f"tolerance must be a number, not {tolerance!r}")
        if not (math.isfinite(tolerance) and tolerance >= 0):
            raise ParameterError(f"tolerance must be a finite number >= 0, not {tolerance!r}")
        max_cells = self.max_cells
        integral = isinstance(max_cells, numbers.Integral) and not isinstance(max_cells, bool)
        if not integral or max_cells < 1:
            raise ParameterError(f"max_cells must be a positive integer, not {max_cells!r}")
