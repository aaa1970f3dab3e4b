"""Drawing primitives of the bundled and generated environments: a walled room, boxes
of cells, cluster stamps, the long rooms joined by doors at alternating ends, and the
:class:`Environment` a drawing becomes.

Lattices are uint8 ``[y, x]`` with the map codes of docs/model.md §1 (0 free, 1 wall,
2 obstacle) plus 5 start and 6 goal while drawing. Boxes are ``(x0, y0, x1, y1)``,
inclusive.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from caplan.codes import FREE, GOAL, OBSTACLE, START, WALL

Box = tuple[int, int, int, int]

#: Door width in cells: 5, so that a door stays 3 cells wide after one enlargement step.
DOOR = 5


@dataclass(frozen=True)
class Environment:
    """A map: the map codes (0/1/2), its start and goal ``(x, y)``, and its cell size
    in metres (``None`` when the map is in cells)."""

    name: str
    grid: np.ndarray
    start: tuple[int, int]
    goal: tuple[int, int]
    cell_size: float | None = None


def blank(width: int, height: int) -> np.ndarray:
    """A room of ``width`` × ``height`` cells with a one-cell wall border.

    Examples
    --------
    >>> blank(4, 3)
    array([[1, 1, 1, 1],
           [1, 0, 0, 1],
           [1, 1, 1, 1]], dtype=uint8)
    """
    cells = np.zeros((height, width), np.uint8)
    cells[0, :] = cells[-1, :] = cells[:, 0] = cells[:, -1] = WALL
    return cells


def fill(cells: np.ndarray, state: int, *boxes: Box) -> None:
    """Set every cell of the inclusive boxes ``(x0, y0, x1, y1)`` to ``state``."""
    for x0, y0, x1, y1 in boxes:
        cells[y0 : y1 + 1, x0 : x1 + 1] = state


def parse_stamp(drawing: str) -> np.ndarray:
    """A boolean ``[y, x]`` mask from rows of ``#`` (obstacle) and ``.`` (free).

    Examples
    --------
    >>> parse_stamp('''
    ... #.#
    ... ...
    ... ''').astype(int)
    array([[1, 0, 1],
           [0, 0, 0]])
    """
    rows = drawing.strip("\n").splitlines()
    if len({len(row) for row in rows}) != 1 or set("".join(rows)) - {"#", "."}:
        raise ValueError("a stamp is rows of equal length of '#' and '.'")
    return np.array([[char == "#" for char in row] for row in rows], bool)


def turned(mask: np.ndarray, quarter_turns: int = 0, mirrored: bool = False) -> np.ndarray:
    """``mask`` mirrored left to right (first, if asked) and turned by quarter turns
    (anticlockwise on the screen)."""
    return np.rot90(mask[:, ::-1] if mirrored else mask, quarter_turns)


def stamp(cells: np.ndarray, mask: np.ndarray, x: int, y: int) -> None:
    """Make the cells of ``mask`` obstacles, its top-left cell at ``(x, y)``."""
    height, width = mask.shape
    window = cells[y : y + height, x : x + width]
    if window.shape != mask.shape:
        raise ValueError(f"a {width} × {height} stamp at ({x}, {y}) leaves the map")
    window[mask] = OBSTACLE


@dataclass(frozen=True)
class LongRooms:
    """Long rooms stacked from top to bottom, each joined to the next by a door at
    alternating ends (right end first), so that a route from the first room to the
    last crosses every room along its whole length: ``walls[i]`` is the row of the
    wall below room ``i``; room ``i`` spans rows ``tops[i]`` to ``bottoms[i]``."""

    cells: np.ndarray
    tops: tuple[int, ...]
    bottoms: tuple[int, ...]

    @property
    def rooms(self) -> int:
        """The number of rooms."""
        return len(self.tops)

    def far_end(self) -> str:
        """Which end of the last room is away from its door: ``"left"`` or ``"right"``."""
        return "left" if self.rooms % 2 == 0 else "right"


def long_rooms(width: int, height: int, rooms: int, door: int = DOOR) -> LongRooms:
    """``rooms`` long rooms of (nearly) equal height in a ``width`` × ``height`` map,
    joined by ``door``-wide doors at alternating ends, right end first.

    Examples
    --------
    >>> layout = long_rooms(12, 9, 2, door=2)
    >>> layout.tops, layout.bottoms, layout.far_end()
    ((1, 5), (3, 7), 'left')
    >>> print("\\n".join("".join(".#"[c] for c in row) for row in layout.cells[3:6]))
    #..........#
    #########..#
    #..........#
    """
    cells = blank(width, height)
    walls = [round(i * (height - 1) / rooms) for i in range(rooms + 1)]
    for index, row in enumerate(walls[1:-1]):
        cells[row, :] = WALL
        if index % 2 == 0:
            cells[row, width - 1 - door : width - 1] = FREE
        else:
            cells[row, 1 : 1 + door] = FREE
    tops = tuple(row + 1 for row in walls[:-1])
    bottoms = tuple(row - 1 for row in walls[1:])
    return LongRooms(cells, tops, bottoms)


def as_environment(name: str, cells: np.ndarray, cell_size: float | None = None) -> Environment:
    """The :class:`Environment` of a drawing holding one start (5) and one goal (6)."""
    starts, goals = np.argwhere(cells == START), np.argwhere(cells == GOAL)
    if len(starts) != 1 or len(goals) != 1:
        raise ValueError(f"{name}: a drawing holds one start and one goal")
    (sy, sx), (gy, gx) = starts[0], goals[0]
    grid = np.where((cells == START) | (cells == GOAL), FREE, cells).astype(np.uint8)
    return Environment(name, grid, (int(sx), int(sy)), (int(gx), int(gy)), cell_size)


#: Cells between a room's wall and a cluster set against it: enlargement closes them
#: (OE from the cluster, WE from the wall), so no lane remains behind the cluster.
WALL_GAP = 2


def slalom(
    cells: np.ndarray,
    top: int,
    bottom: int,
    slots: list[tuple[int, np.ndarray]],
    *,
    upper_first: bool = True,
) -> None:
    """Stamp ``(x, mask)`` slots along a long room between rows ``top`` and
    ``bottom``, alternately against its upper and lower wall (a lower one turned by a
    half turn, so that every cluster shows the passage the same face), each
    :data:`WALL_GAP` cells from the wall: a route along the room must weave past every
    cluster on its open side."""
    for index, (x, mask) in enumerate(slots):
        upper = (index % 2 == 0) == upper_first
        placed = mask if upper else turned(mask, 2)
        y = top + WALL_GAP if upper else bottom - WALL_GAP - placed.shape[0] + 1
        stamp(cells, placed, x, y)
