"""Seeded families of maps like E1, so that no conclusion rests on one drawn map.

:func:`rooms` draws long rooms joined by doors at alternating ends (as E1) whose
clusters of separate small obstacles are generated: each cluster fills a 10 × 10
slot against a long wall with separate blocks one cell apart (so one enlargement step
joins them, docs/model.md §2), of which a share ``density`` is kept
(:func:`random_cluster`). :func:`open_rooms` draws the same rooms with a few large
solid shapes (a bar, an L, a U or a T) in the middle of the rooms, beside open lanes,
as ``E1-open``.
"""

from __future__ import annotations

import operator

import numpy as np

from caplan.codes import GOAL, START
from caplan.environments.canvas import (
    Environment,
    LongRooms,
    as_environment,
    long_rooms,
    slalom,
    stamp,
    turned,
)
from caplan.environments.clusters import SOLIDS
from caplan.errors import ParameterError

#: The share of a cluster pattern's blocks kept by default: all of them.
CLUSTER_DENSITY = 1.0
#: A cluster's slot, cells a side.
SLOT = 10
#: The rooms a map of either family may have.
ROOM_COUNTS = (4, 5, 6)


def _check(seed: int, density: float) -> int:
    try:
        seed = operator.index(seed)
    except TypeError:
        raise ParameterError(f"seed must be an integer, not {seed!r}") from None
    if seed < 0:
        raise ParameterError(f"seed must be at least 0, not {seed}")
    if not 0 <= density <= 1:
        raise ParameterError(f"density must be between 0 and 1, not {density!r}")
    return seed


def random_cluster(rng: np.random.Generator, density: float, size: int = SLOT) -> np.ndarray:
    """A ``size`` × ``size`` mask of separate small blocks, ``density`` of a full
    pattern's blocks.

    The slot is cut into bands 2 or 3 cells high with one free row between them, each
    band into blocks 1 to 4 cells wide and 1 to the band's height high, flush with the
    band's top or bottom, with one free column between them (as the drawn clusters
    are): no two blocks touch, the outline is ragged, and the full pattern, which
    covers about a third of the slot, is one region after one enlargement step. A
    random ``density`` of the blocks is kept, so a sparse cluster is a scatter of
    blocks that enlargement no longer joins.

    Examples
    --------
    >>> rng = np.random.default_rng(0)
    >>> full, half = random_cluster(rng, 1.0), random_cluster(rng, 0.5)
    >>> full.shape, bool(half.sum() < full.sum())
    ((10, 10), True)
    >>> int(random_cluster(rng, 0.0).sum())
    0
    """
    blocks: list[tuple[int, int, int, int]] = []
    top = 0
    while top < size:
        band = int(rng.integers(2, 4))
        left = int(rng.integers(0, 2))
        while left < size:
            width, height = int(rng.integers(1, 5)), int(rng.integers(1, band + 1))
            # Flush with the band's top or bottom, so the cluster's outline is ragged.
            y0 = top if rng.random() < 0.5 else top + band - height
            blocks.append((left, y0, min(left + width, size), min(y0 + height, size)))
            left += width + 1
        top += band + 1
    mask = np.zeros((size, size), bool)
    for index in rng.permutation(len(blocks))[: round(density * len(blocks))]:
        x0, y0, x1, y1 = blocks[index]
        mask[y0:y1, x0:x1] = True
    return mask


def _layout(rng: np.random.Generator) -> tuple[LongRooms, list[int]]:
    """The rooms and the left edges of the slots along each (16 cells apart)."""
    layout = long_rooms(100, 100, int(rng.choice(ROOM_COUNTS)))
    first = int(rng.integers(12, 17))
    return layout, list(range(first, 100 - SLOT - 10, 16))


def _with_endpoints(name: str, layout: LongRooms) -> Environment:
    """The map with its start in the first room's free corner and its goal at the far
    end of the last room."""
    cells = layout.cells
    cells[3, 3] = START
    cells[layout.bottoms[-1] - 2, 3 if layout.far_end() == "left" else 96] = GOAL
    return as_environment(name, cells)


def rooms(seed: int = 0, *, density: float = CLUSTER_DENSITY) -> Environment:
    """A 100 × 100 map of long rooms (4 to 6, joined by doors at alternating ends)
    with generated clusters of separate small obstacles alternately against their
    long walls, as E1; the route from the start (top left) to the goal (the far end
    of the last room) crosses every room.

    Parameters
    ----------
    seed
        Seeds everything drawn: the number of rooms, where the clusters stand and
        their blocks.
    density
        The share of each cluster's blocks kept (:func:`random_cluster`), from 0
        (empty rooms) to 1 (the full pattern).

    Examples
    --------
    >>> env = rooms(3, density=0.6)
    >>> env.grid.shape, env.start
    ((100, 100), (3, 3))
    >>> bool((rooms(3, density=0.6).grid == env.grid).all())
    True
    """
    seed = _check(seed, density)
    rng = np.random.default_rng(seed)
    layout, places = _layout(rng)
    for index in range(layout.rooms):
        slots = [(place, random_cluster(rng, density)) for place in places]
        top, bottom = layout.tops[index], layout.bottoms[index]
        slalom(layout.cells, top, bottom, slots, upper_first=index % 2 == 0)
    return _with_endpoints(f"rooms-{seed}-{density:g}", layout)


def open_rooms(seed: int = 0) -> Environment:
    """The same rooms as :func:`rooms` with a few solid shapes (a bar, an L, a U or a
    T, turned at random) in the middle of each room, at every other slot's place,
    leaving a lane along both long walls, as ``E1-open``.

    Examples
    --------
    >>> env = open_rooms(1)
    >>> env.grid.shape, int(env.grid.max())
    ((100, 100), 2)
    """
    seed = _check(seed, CLUSTER_DENSITY)
    rng = np.random.default_rng(seed)
    layout, places = _layout(rng)
    shapes = [*SOLIDS.values(), np.ones((SLOT, 3), bool)]
    for index in range(layout.rooms):
        top, bottom = layout.tops[index], layout.bottoms[index]
        for place in places[index % 2 :: 2]:  # every other slot: a few shapes per room
            shape = turned(shapes[int(rng.integers(len(shapes)))], int(rng.integers(4)))
            shape = shape[: bottom - top - 7]  # a lane of at least 3 cells on each side
            y = (top + bottom + 1 - shape.shape[0]) // 2 + int(rng.integers(-1, 2))
            stamp(layout.cells, shape, place, y)
    return _with_endpoints(f"open-rooms-{seed}", layout)
