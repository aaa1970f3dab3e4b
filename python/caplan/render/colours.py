"""The colours of caplan's pictures: cell codes, routes, trajectories and the heat map.

Colours follow the paper: free white, wall green, obstacle black, virtual wall light
green, virtual obstacle dark grey, shaded light grey, start yellow, goal blue.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from types import MappingProxyType

import numpy as np

RGB = tuple[int, int, int]

#: Colour of each cell state (docs/model.md §1 codes).
STATE_COLOURS: Mapping[int, RGB] = MappingProxyType(
    {
        0: (255, 255, 255),  # free: white
        1: (0, 128, 0),  # wall: green
        2: (0, 0, 0),  # obstacle: black
        3: (150, 225, 150),  # virtual wall: light green
        4: (96, 96, 96),  # virtual obstacle: dark grey
        5: (255, 220, 0),  # start: yellow
        6: (0, 0, 255),  # goal: blue
        7: (200, 200, 200),  # shaded: light grey
    }
)

#: Colour of the route of each variant (the paper's Fig. 12).
ROUTE_COLOURS: Mapping[str, RGB] = MappingProxyType(
    {
        "PATHP": (30, 144, 255),  # blue
        "PATHP+D": (220, 20, 20),  # red
        "PATHP+D+S": (0, 0, 0),  # black
    }
)

#: Colours given, in order, to routes whose name is not in :data:`ROUTE_COLOURS`.
FALLBACK_ROUTE_COLOURS: tuple[RGB, ...] = (
    (255, 0, 255),  # magenta
    (255, 140, 0),  # orange
    (0, 170, 170),  # teal
    (140, 80, 20),  # brown
    (130, 60, 200),  # purple
    (120, 170, 0),  # olive
)

#: Colour of each code of an animation frame: the cell states 0..7 and four more codes.
FRAME_COLOURS: Mapping[int, RGB] = MappingProxyType(
    {
        **STATE_COLOURS,
        8: (255, 140, 0),  # GD set by a lateral update (GDLS) in this step: orange
        9: (150, 60, 210),  # GD set by a diagonal update (GDDS) in this step: purple
        10: (200, 222, 250),  # GD set before this step: pale blue
        11: (220, 20, 20),  # route cell: red
    }
)

#: The codes from the least to the most important. Where a picture has less than one
#: pixel per cell, a pixel shows the most important code of the cells it covers, so
#: thin walls, wave fronts and routes stay visible: endpoints and route cells over walls
#: and obstacles, over the wave front, over virtual walls and obstacles, over cells
#: with a GD, over shaded cells, over free ones.
DRAW_PRIORITY: tuple[int, ...] = (0, 7, 10, 3, 4, 8, 9, 1, 2, 11, 5, 6)

#: Control colours of the goal-distance heat map (viridis-like), lowest distance first.
DISTANCE_COLOURS: tuple[RGB, ...] = (
    (68, 1, 84),
    (71, 44, 122),
    (59, 81, 139),
    (44, 113, 142),
    (33, 145, 140),
    (39, 173, 129),
    (92, 200, 99),
    (170, 220, 50),
    (253, 231, 37),
)

#: Colour of a cell without goal distance when the heat map has no lattice.
NO_DISTANCE_COLOUR: RGB = (64, 64, 64)

#: Colours of what a simulated run draws over the map.
TRAJECTORY_COLOURS: Mapping[str, RGB] = MappingProxyType(
    {
        "driven": (255, 140, 0),  # the true path of the robot's centre: orange
        "other runs": (255, 200, 150),  # the true paths of further runs: light orange
        "odometry": (0, 170, 170),  # what the odometry believed: teal
        "replanned": (150, 60, 210),  # routes planned after the first: purple
        "fix": (150, 60, 210),  # camera fixes: purple dots
        "contact": (220, 20, 20),  # contacts with walls and obstacles: red rings
        "robot": (255, 140, 0),  # the robot's body (a ring) at the end or the frame's time
        "moving obstacle": (90, 90, 200),  # doors, carts and people where they stand: blue
        "moving path": (170, 170, 230),  # where the moving obstacles go: light blue
    }
)

#: The largest cell code a picture draws.
MAX_CODE = max(FRAME_COLOURS)

#: ``CODE_RGB[code]`` is the colour of a cell code, as a uint8 array.
CODE_RGB = np.array([FRAME_COLOURS[code] for code in range(MAX_CODE + 1)], dtype=np.uint8)

#: ``CODE_RANK[code]`` is the code's place in :data:`DRAW_PRIORITY`.
CODE_RANK = np.argsort(np.array(DRAW_PRIORITY)).astype(np.uint8)


def route_colours(names: Sequence[str]) -> list[RGB]:
    """The colour of each named route.

    A variant's name (in any case) gets its colour in :data:`ROUTE_COLOURS`; the other
    names get the :data:`FALLBACK_ROUTE_COLOURS` in turn, the same name the same colour.

    Examples
    --------
    >>> route_colours(["pathp", "A*", "theta*", "A*"])
    [(30, 144, 255), (255, 0, 255), (255, 140, 0), (255, 0, 255)]
    """
    known = {variant.upper(): colour for variant, colour in ROUTE_COLOURS.items()}
    others: dict[str, RGB] = {}
    colours = []
    for name in names:
        colour = known.get(name.upper())
        if colour is None:
            if name not in others:
                others[name] = FALLBACK_ROUTE_COLOURS[len(others) % len(FALLBACK_ROUTE_COLOURS)]
            colour = others[name]
        colours.append(colour)
    return colours


def heat(fraction: np.ndarray) -> np.ndarray:
    """RGB colours of the heat map at ``fraction`` (0 = lowest distance, 1 = highest).

    Examples
    --------
    >>> heat(np.array([0.0, 1.0])).tolist() == [list(DISTANCE_COLOURS[0]),
    ...                                          list(DISTANCE_COLOURS[-1])]
    True
    """
    stops = np.linspace(0.0, 1.0, len(DISTANCE_COLOURS))
    table = np.asarray(DISTANCE_COLOURS, dtype=np.float64)
    channels = [np.interp(fraction, stops, table[:, channel]) for channel in range(3)]
    return np.rint(np.stack(channels, axis=-1)).astype(np.uint8)
