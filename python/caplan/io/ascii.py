"""ASCII text maps: one character a cell, one line a row.

``.`` free, ``#`` obstacle, ``W`` wall, ``S`` start, ``G`` goal; LF or CRLF line ends,
trailing blank lines ignored.
"""

from __future__ import annotations

import os

import numpy as np

from caplan.codes import FREE, GOAL, OBSTACLE, START, WALL
from caplan.errors import InvalidMapError
from caplan.io.limits import check_cells, check_text_bytes
from caplan.io.mapdata import MapData
from caplan.io.markers import take_endpoints
from caplan.io.options import ReadOptions

#: The characters of an ASCII map and the code each one becomes.
ASCII_CODES = {".": FREE, "#": OBSTACLE, "W": WALL, "S": START, "G": GOAL}

_INVALID = 255
#: Code of every code point below 128; the others are invalid.
_LOOKUP = np.full(128, _INVALID, np.uint8)
_LOOKUP[[ord(char) for char in ASCII_CODES]] = list(ASCII_CODES.values())


def read_ascii(source: str, options: ReadOptions) -> MapData:
    """Read an ASCII map (see :func:`caplan.load_map`).

    The file's size is checked against ``options.max_cells`` before it is read, and
    the rows' size before the grid is built.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "room.txt"
    >>> _ = path.write_text("W.G\\nS.#\\n")
    >>> data = read_ascii(str(path), ReadOptions())
    >>> data.grid.tolist(), data.start, data.goal, data.walls
    ([[1, 0, 0], [0, 0, 2]], (0, 1), (2, 0), 'map')
    """
    check_text_bytes(source, os.path.getsize(source), options.max_cells)
    with open(source, encoding="utf-8", errors="replace") as handle:
        lines = [line.rstrip("\r\n") for line in handle]
    while lines and not lines[-1].strip():
        lines.pop()
    if not lines:
        raise InvalidMapError(f"{source}: the map is empty")
    width = len(lines[0])
    for number, line in enumerate(lines, start=1):
        if len(line) != width:
            raise InvalidMapError(
                f"{source}: row {number} has {len(line)} characters, row 1 has {width}"
            )
    check_cells(source, width, len(lines), options.max_cells)
    points = np.frombuffer("".join(lines).encode("utf-32-le"), dtype="<u4")
    points = points.reshape(len(lines), width)
    grid = np.where(points < len(_LOOKUP), _LOOKUP[np.minimum(points, len(_LOOKUP) - 1)], _INVALID)
    grid = grid.astype(np.uint8)
    bad = grid == _INVALID
    if bad.any():
        y, x = (int(v[0]) for v in np.nonzero(bad))
        raise InvalidMapError(
            f"{source}: row {y + 1}, column {x + 1}: unknown character {chr(points[y, x])!r} "
            "(use . free, # obstacle, W wall, S start, G goal)"
        )
    start, goal = take_endpoints(grid, source, ("S", "G"), "cells")
    return MapData(grid, start, goal, None, source, "ascii", walls="map")
