"""E1, E2, E3 and the shading cluster, drawn after the paper's description (its own
maps are not available; ``maps/README.md`` says which sentences and figures each
follows).

E1 and E2 are 100 × 100 cells with "several rooms with walls, narrow doors and some
internal obstacles", and a start and goal placed so that the route "transverse[s] all
the rooms" (paper §IV). Their internal obstacles are mostly clusters of separate small
obstacles, which enlargement joins into one region and ECR then shades into a compact
one (Fig. 2 and Fig. 4), plus a few larger concave shapes. Each room is long, and its
clusters stand alternately against its two long walls (:func:`~caplan.environments.
canvas.slalom`), so a route along it passes every cluster on its open side. E3 is the
e-puck arena: 70 × 45 cells of 7 cm (paper §IV, Fig. 13).

Each function returns a uint8 ``[y, x]`` drawing with docs/model.md §1 codes (0 free,
1 wall, 2 obstacle) and 5 start, 6 goal.
"""

from __future__ import annotations

import numpy as np

from caplan.codes import FREE, GOAL, START, WALL
from caplan.environments.canvas import DOOR, blank, long_rooms, slalom, stamp, turned
from caplan.environments.clusters import CLUSTERS, FIGURE_4, SOLIDS

#: E3's cells are 7 cm squares (the paper's e-puck arena).
E3_CELL_SIZE = 0.07


def _slots(names: str, places: tuple[int, ...], mirrored: bool) -> list[tuple[int, np.ndarray]]:
    """The stamps named by letters (clusters ``A``–``F``, solids ``L``, ``U``, ``T``) at
    ``places`` along a room, mirrored in every other room so the rooms do not repeat."""
    stamps = {**CLUSTERS, **SOLIDS}
    return [
        (place, turned(stamps[name], mirrored=mirrored))
        for place, name in zip(places, names, strict=True)
    ]


def cluster() -> np.ndarray:
    """24 × 18: three separate obstacles (two upright bars and one below between them,
    one cell apart diagonally) that enlargement joins and ECR shades into one compact
    region in 7 steps, as in the paper's Fig. 2 and Fig. 4."""
    cells = blank(24, 18)
    stamp(cells, FIGURE_4, 7, 5)
    cells[15, 2] = START
    cells[2, 21] = GOAL
    return cells


#: Where E1's clusters stand along each room (left edges, 16 cells apart).
E1_PLACES = (14, 30, 46, 62, 78)
#: E1's rooms, top to bottom: the stamps of each, left to right.
E1_ROOMS = ("ABCDE", "FAUCD", "EFABC", "DLFAB", "CDEFT")


def environment_e1() -> np.ndarray:
    """E1, 100 × 100: five long rooms stacked, joined by 5-cell doors at alternating
    ends, the middle one split by a wall with a door; the route from the start (top
    left) to the goal (bottom right) crosses every room along its length. Each room
    holds five clusters (or larger concave shapes, an L, a U and a T), alternately
    against its upper and lower wall."""
    layout = long_rooms(100, 100, 5)
    cells = layout.cells
    for index, names in enumerate(E1_ROOMS):
        slots = _slots(names, E1_PLACES, mirrored=index % 2 == 1)
        slalom(cells, layout.tops[index], layout.bottoms[index], slots, upper_first=index % 2 == 0)
    # The middle room becomes two, joined by a door where the route crosses it.
    top, bottom = layout.tops[2], layout.bottoms[2]
    cells[top : bottom + 1, 58] = WALL
    middle = (top + bottom) // 2 - DOOR // 2
    cells[middle : middle + DOOR, 58] = FREE
    cells[3, 3] = START
    cells[96, 96] = GOAL
    return cells


#: Where E2's clusters stand along each room (left edges).
E2_PLACES = (9, 25)
#: E2's rooms in the order the route crosses them: down the west wing, up the east one.
E2_ROOMS = ("DF", "BE", "AU", "CF", "BA", "EC", "LD", "FB", "TA", "CE")


def environment_e2() -> np.ndarray:
    """E2, 100 × 100: two wings of five long rooms, side by side; the route from the
    start (top left) goes down the west wing, through the door between the two bottom
    rooms, and up the east wing to the goal (top right), along every room. Each room
    holds two clusters (or larger concave shapes), one against each long wall."""
    cells = blank(100, 100)
    west, east = long_rooms(51, 100, 5), long_rooms(50, 100, 5)
    cells[:, :51] = west.cells
    cells[:, 50:] = east.cells[::-1]  # the east wing's first room is at the bottom
    bottom = west.bottoms[-1]
    cells[bottom - DOOR + 1 : bottom + 1, 50] = FREE
    climbing = cells[::-1, 50:]  # the east wing seen from the bottom: rooms in route order
    for index, names in enumerate(E2_ROOMS):
        wing, view = (west, cells[:, :51]) if index < 5 else (east, climbing)
        room = index % 5
        slots = _slots(names, E2_PLACES, mirrored=room % 2 == 1)
        slalom(view, wing.tops[room], wing.bottoms[room], slots, upper_first=room % 2 == 0)
    cells[3, 3] = START
    cells[3, 96] = GOAL
    return cells


#: Where E3's clusters stand along each room (top edges).
E3_PLACES = (5, 18, 31)
#: E3's rooms, left to right.
E3_ROOMS = ("ABC", "DEF", "BUA", "ECD")


def environment_e3() -> np.ndarray:
    """E3, 70 × 45 cells of 7 cm: four long rooms side by side, joined at alternating
    ends, so the route from the start (top left) goes down, up, down and up again to
    the goal (top right), passing three clusters in each room."""
    layout = long_rooms(45, 70, 4)  # drawn with the rooms as rows, then turned upright
    for index, names in enumerate(E3_ROOMS):
        slots = _slots(names, E3_PLACES, mirrored=index % 2 == 1)
        slalom(
            layout.cells, layout.tops[index], layout.bottoms[index], slots,
            upper_first=index % 2 == 0,
        )  # fmt: skip
    cells = np.ascontiguousarray(layout.cells.T)
    cells[2, 3] = START
    cells[2, 66] = GOAL
    return cells
