"""A loaded map: its grid, the endpoints it marks, its cell size and its frame."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from caplan.errors import ParameterError

#: The frame of a map that gives none: its bottom-left corner at (0, 0), no yaw.
NO_ORIGIN = (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class MapData:
    """A loaded map.

    Attributes
    ----------
    grid : numpy.ndarray
        uint8 ``[y, x]`` with docs/model.md §1 codes 0 free, 1 wall, 2 obstacle.
    start, goal : tuple of int or None
        ``(x, y)`` cells given by the map itself (palette pixels, ASCII ``S``/``G``).
    cell_size : float or None
        Metres per cell (ROS ``resolution``, a PNG ``cell_size`` text chunk).
    source : str
        The file the map came from.
    format : str
        ``palette``, ``greyscale``, ``ros``, ``movingai`` or ``ascii``.
    origin : tuple of float
        ``(x, y, yaw)``: the map frame's coordinates (metres) of the bottom-left corner
        of the map and its yaw (radians), as ROS's ``origin`` gives them;
        ``(0.0, 0.0, 0.0)`` for formats that have none.
    walls : str
        Where the walls came from: ``"map"`` (the format's own wall class: palette,
        ASCII), ``"border"`` (the blocked regions touching the border), ``"border and
        internal regions over N cells"`` (``walls="auto"``, see
        :func:`caplan.load_map`) or ``"none"`` (every blocked cell an obstacle).

    Notes
    -----
    The map frame is ROS's: x to the right, y up, in metres. Like Nav2's map_server,
    the origin's yaw is carried but not applied: :meth:`to_cell` and :meth:`to_metres`
    treat the map as unrotated.
    """

    grid: np.ndarray
    start: tuple[int, int] | None = None
    goal: tuple[int, int] | None = None
    cell_size: float | None = None
    source: str = ""
    format: str = ""
    origin: tuple[float, float, float] = NO_ORIGIN
    walls: str = "none"

    def to_cell(self, x_m: float, y_m: float) -> tuple[int, int]:
        """The ``(x, y)`` cell holding a point of the map frame.

        ``x = floor((x_m - origin_x) / cell_size)`` and
        ``y = height - 1 - floor((y_m - origin_y) / cell_size)`` (rows count down from
        the top, the map frame's y goes up). The cell may lie outside the map: the
        planner then reports it as a bad endpoint. The yaw is not applied.

        Parameters
        ----------
        x_m, y_m : float
            The point in metres.

        Raises
        ------
        ValueError
            The map has no cell size, or a coordinate is not a finite number.

        Examples
        --------
        >>> import numpy as np
        >>> data = MapData(np.zeros((4, 5), np.uint8), cell_size=0.5, origin=(-1.0, 2.0, 0.0))
        >>> data.to_cell(-1.0, 2.0)  # the bottom-left corner
        (0, 3)
        >>> data.to_cell(1.4, 3.9)
        (4, 0)
        >>> data.to_cell(1.5, 2.0)  # just right of the map
        (5, 3)
        """
        size = self._size()
        origin_x, origin_y = self.origin[0], self.origin[1]
        point = []
        for name, value in (("x_m", x_m), ("y_m", y_m)):
            try:
                number = float(value)
            except (TypeError, ValueError):
                raise ParameterError(f"{name} must be a number of metres, not {value!r}") from None
            if not math.isfinite(number):
                raise ParameterError(f"{name} must be a finite number of metres, not {value!r}")
            point.append(number)
        # A point far enough away overflows to an infinite quotient: it is as far
        # outside as 2^62 cells are, which keeps it outside without a huge integer.
        far = float(2**62)
        cells = [
            math.floor(max(-far, min(far, (number - origin) / size)))
            for number, origin in zip(point, (origin_x, origin_y), strict=True)
        ]
        return cells[0], self.grid.shape[0] - 1 - cells[1]

    def to_metres(self, cells: npt.ArrayLike) -> np.ndarray:
        """The centres of ``(x, y)`` cells in the map frame, in metres.

        ``x_m = origin_x + (x + 0.5) * cell_size`` and
        ``y_m = origin_y + (height - 1 - y + 0.5) * cell_size``; the yaw is not applied.

        Parameters
        ----------
        cells : array_like
            ``(N, 2)`` ``(x, y)`` cells, such as a plan's ``route``.

        Returns
        -------
        numpy.ndarray
            ``(N, 2)`` float64 ``(x_m, y_m)``.

        Raises
        ------
        ValueError
            The map has no cell size, or ``cells`` is not an ``(N, 2)`` array of finite
            numbers.

        Examples
        --------
        >>> import numpy as np
        >>> data = MapData(np.zeros((4, 5), np.uint8), cell_size=0.5, origin=(-1.0, 2.0, 0.0))
        >>> data.to_metres([(0, 3), (4, 0)])
        array([[-0.75,  2.25],
               [ 1.25,  3.75]])
        >>> data.to_cell(*data.to_metres([(4, 0)])[0])
        (4, 0)
        """
        size = self._size()
        points = np.asarray(cells)
        if points.ndim != 2 or points.shape[1] != 2:
            raise ParameterError(
                f"cells must be an (N, 2) array of (x, y), not shape {points.shape}"
            )
        if points.dtype.kind not in "iuf":
            raise ParameterError(f"cells must hold numbers, not {points.dtype}")
        points = points.astype(np.float64)
        if not np.isfinite(points).all():
            raise ParameterError("cells must be finite numbers")
        metres = np.empty_like(points)
        metres[:, 0] = self.origin[0] + (points[:, 0] + 0.5) * size
        metres[:, 1] = self.origin[1] + (self.grid.shape[0] - 0.5 - points[:, 1]) * size
        return metres

    def _size(self) -> float:
        if self.cell_size is None:
            where = f"{self.source}: " if self.source else ""
            raise ParameterError(f"{where}the map has no cell size")
        return self.cell_size
