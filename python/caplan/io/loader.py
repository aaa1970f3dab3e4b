"""One entry point for every map format: :func:`load_map` picks the reader by suffix.

A new format needs a reader module with a function ``(source, ReadOptions) -> MapData``
and its suffixes in :data:`READERS`.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from dataclasses import replace

from caplan import _core
from caplan.api import AUTO_SHADED_SHARE
from caplan.errors import InvalidMapError, ParameterError
from caplan.io.ascii import read_ascii
from caplan.io.images import IMAGE_SUFFIXES, read_image
from caplan.io.limits import DEFAULT_MAX_CELLS
from caplan.io.mapdata import MapData
from caplan.io.movingai import read_movingai
from caplan.io.options import DEFAULT_TOLERANCE, ReadOptions
from caplan.io.ros import read_ros

Reader = Callable[[str, ReadOptions], MapData]

#: The reader of each file suffix (lower case).
READERS: dict[str, Reader] = {
    **dict.fromkeys(IMAGE_SUFFIXES, read_image),
    ".yaml": read_ros,
    ".yml": read_ros,
    ".map": read_movingai,
    **dict.fromkeys((".txt", ".ascii", ".asc"), read_ascii),
}

#: The choices of ``load_map(walls=...)``.
WALL_CHOICES = ("auto", "border", "none")


def load_map(
    path: str | os.PathLike[str],
    *,
    walls: str = "auto",
    unknown: str = "blocked",
    tolerance: float = DEFAULT_TOLERANCE,
    max_cells: int = DEFAULT_MAX_CELLS,
) -> MapData:
    """Load a map file of any supported format, chosen by its suffix.

    Parameters
    ----------
    path
        A palette or greyscale image (PNG, BMP, PGM, …), a ROS map_server ``.yaml``,
        a Moving AI ``.map`` or an ASCII text map (``.txt``: ``.`` free, ``#``
        obstacle, ``W`` wall, ``S`` start, ``G`` goal).
    walls
        Palette images and ASCII maps have a wall class and keep it whatever this
        says. For the formats without one (ROS, Moving AI, greyscale images):
        ``"border"`` turns the blocked regions (8-connected) touching the map's border
        into walls and leaves the rest obstacles, so ECR shades only internal
        obstacles; ``"auto"`` (the default) does the same and then, while PATHP+D+S
        with one enlargement step would still shade more than
        :data:`caplan.api.AUTO_SHADED_SHARE` of the free cells, makes the largest internal regions
        walls too (those of more than ``T`` cells, for the largest ``T`` that keeps
        the shading within the share: a building's inner walls, not its furniture);
        ``"none"`` keeps every blocked cell an obstacle. :attr:`MapData.walls` says
        what was applied (docs/model.md §11).
    unknown
        ROS and greyscale maps: ``"blocked"`` or ``"free"`` for unknown cells.
    tolerance
        Palette images: the largest RGB distance from a palette colour.
    max_cells
        Refuse maps with more cells, checked from the file's header (or size) before
        its cells are read.

    Raises
    ------
    FileNotFoundError
        The file (or a ROS map's image) does not exist.
    InvalidMapError
        Unknown format, malformed content, unknown colours, several starts or goals,
        an empty map or one over ``max_cells``.
    ParameterError
        A bad ``walls``, ``unknown``, ``tolerance`` or ``max_cells``.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> folder = pathlib.Path(tempfile.mkdtemp())
    >>> _ = (folder / "room.txt").write_text("W.G\\nS.#\\n")
    >>> data = load_map(folder / "room.txt")
    >>> data.grid.tolist(), data.start, data.goal, data.walls
    ([[1, 0, 0], [0, 0, 2]], (0, 1), (2, 0), 'map')

    A Moving AI map has no walls of its own; the blocked cells touching its border
    become walls, the inner block stays an obstacle:

    >>> rows = "@@@@@\\n@...@\\n@.@.@\\n@...@\\n@@@@@\\n"
    >>> _ = (folder / "hall.map").write_text("type octile\\nheight 5\\nwidth 5\\nmap\\n" + rows)
    >>> data = load_map(folder / "hall.map")
    >>> data.grid[1:4].tolist(), data.walls
    ([[1, 0, 0, 0, 1], [1, 0, 2, 0, 1], [1, 0, 0, 0, 1]], 'border')
    >>> load_map(folder / "hall.map", walls="none").grid[0].tolist()
    [2, 2, 2, 2, 2]
    """
    if walls not in WALL_CHOICES:
        raise ParameterError(f"walls must be 'auto', 'border' or 'none', not {walls!r}")
    options = ReadOptions(unknown=unknown, tolerance=tolerance, max_cells=max_cells)
    source = os.fspath(path)
    if os.path.isdir(source):
        raise InvalidMapError(f"{source}: is a folder, not a map file")
    if not os.path.exists(source):
        raise FileNotFoundError(2, "No such file or directory", source)
    suffix = os.path.splitext(source)[1].lower()
    reader = READERS.get(suffix)
    if reader is None:
        raise InvalidMapError(
            f"{source}: unknown map format {suffix or '(no suffix)'!r}; known suffixes: "
            f"{' '.join(sorted(READERS))}"
        )
    data = reader(source, options)
    if walls == "border" and data.walls != "map":
        data = replace(data, grid=_core.border_walls(data.grid), walls="border")
    elif walls == "auto" and data.walls != "map":
        grid, largest, _ = _core.auto_walls(data.grid, inflate=1, share=AUTO_SHADED_SHARE)
        rule = "border" if largest is None else f"border and internal regions over {largest} cells"
        data = replace(data, grid=grid, walls=rule)
    return data
