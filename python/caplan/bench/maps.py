"""The benchmark's seeded maps: room maps of any size and maps of random obstacles,
and :class:`BenchMap`, a map with the cells every task plans between.

Points are ``(x, y)``, arrays ``[y, x]``; cells are 0 free, 1 wall, 2 obstacle.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from caplan.api import preprocess
from caplan.errors import ParameterError

#: Room map sizes of a full run (cells per side).
DEFAULT_SIZES = (100, 512, 1024, 2048, 4096)
#: Side of the map with random blocked cells, and its density.
RANDOM_SIZE = 1024
RANDOM_DENSITY = 0.2
#: The smallest room map (cells a side): the outer walls and one room.
MIN_SIZE = 8

FREE, WALL, OBSTACLE = 0, 1, 2

#: An ``(x, y)`` cell.
Point = tuple[int, int]


def map_seed(seed: int, size: int) -> int:
    """The seed of the room map of ``size`` in a run seeded with ``seed``."""
    return seed * 100_003 + size


def room_map(size: int, seed: int = 0) -> np.ndarray:
    """A seeded room map ``[y, x]``: outer walls, rooms of 16 to 48 cells behind 1-cell
    walls with a 3-cell door in every wall segment, and rectangular obstacles of 1 to 8
    cells a side inside the rooms, at least 3 cells from their walls (so one step of
    enlargement closes no door).

    Examples
    --------
    >>> grid = room_map(100, seed=1)
    >>> grid.shape, grid.dtype, int(grid[0, 0]), int(grid[50, 0])
    ((100, 100), dtype('uint8'), 1, 1)
    """
    if size < MIN_SIZE:
        raise ParameterError(f"a room map needs at least {MIN_SIZE} cells a side, not {size}")
    rng = np.random.default_rng(seed)
    grid = np.zeros((size, size), np.uint8)
    grid[0, :] = grid[-1, :] = grid[:, 0] = grid[:, -1] = WALL

    def wall_lines() -> list[int]:
        lines, position = [], 0
        while True:
            position += int(rng.integers(16, 49))
            if position >= size - 16:
                return lines
            lines.append(position)

    columns, rows = wall_lines(), wall_lines()
    for x in columns:
        grid[1:-1, x] = WALL
    for y in rows:
        grid[y, 1:-1] = WALL
    x_bounds = [0, *columns, size - 1]
    y_bounds = [0, *rows, size - 1]
    # A door in each wall segment between two crossings.
    for x in columns:
        for top, bottom in itertools.pairwise(y_bounds):
            door = int(rng.integers(top + 2, bottom - 4))
            grid[door : door + 3, x] = FREE
    for y in rows:
        for left, right in itertools.pairwise(x_bounds):
            door = int(rng.integers(left + 2, right - 4))
            grid[y, door : door + 3] = FREE
    # Obstacles: about 4% of each room's inner area.
    for left, right in itertools.pairwise(x_bounds):
        for top, bottom in itertools.pairwise(y_bounds):
            inner_width, inner_height = right - left - 7, bottom - top - 7
            if inner_width < 3 or inner_height < 3:
                continue
            for _ in range(int(rng.poisson(0.04 * inner_width * inner_height / 9))):
                width = int(rng.integers(1, min(8, inner_width) + 1))
                height = int(rng.integers(1, min(8, inner_height) + 1))
                x0 = int(rng.integers(left + 4, left + 4 + inner_width - width + 1))
                y0 = int(rng.integers(top + 4, top + 4 + inner_height - height + 1))
                grid[y0 : y0 + height, x0 : x0 + width] = OBSTACLE
    return grid


def random_map(size: int, density: float = RANDOM_DENSITY, seed: int = 0) -> np.ndarray:
    """A seeded map ``[y, x]`` whose cells are obstacles with probability ``density``.

    Examples
    --------
    >>> grid = random_map(200, 0.2, seed=3)
    >>> round(float((grid == 2).mean()), 1)
    0.2
    """
    rng = np.random.default_rng(seed)
    return np.where(rng.random((size, size)) < density, OBSTACLE, FREE).astype(np.uint8)


def _nearest(mask: np.ndarray, x: float, y: float) -> Point:
    """The ``(x, y)`` of the true cell of ``mask`` nearest to ``(x, y)``."""
    ys, xs = np.nonzero(mask)
    if len(xs) == 0:
        raise ParameterError("the map has no free cell")
    best = int(np.argmin((xs - x) ** 2 + (ys - y) ** 2))
    return int(xs[best]), int(ys[best])


@dataclass(frozen=True)
class BenchMap:
    """A map of the benchmark: the goal of the field task, the route task's start and
    goal in opposite corners, and the enlargement steps caplan plans that route with
    (1 on room maps; 0 on random maps, where one step closes almost every passage)."""

    name: str
    grid: np.ndarray = field(repr=False)
    goal: Point
    start: Point
    target: Point
    inflate: int = 1

    @property
    def size(self) -> int:
        return int(self.grid.shape[0])

    @property
    def free(self) -> np.ndarray:
        """``[y, x]`` true where the map (not enlarged) is free."""
        return self.grid == FREE


def bench_map(name: str, grid: np.ndarray, inflate: int = 1) -> BenchMap:
    """A :class:`BenchMap` of ``grid``: the field's goal is the free cell nearest the
    centre, the route goes between the cells nearest two opposite corners that are
    free after ``inflate`` enlargement steps.

    Examples
    --------
    >>> bench = bench_map("rooms", room_map(64, seed=2))
    >>> bench.size, bench.inflate, bool(bench.free[bench.goal[1], bench.goal[0]])
    (64, 1, True)
    """
    height, width = grid.shape
    free = preprocess(grid, variant="PATHP+D", inflate=inflate) == 0
    return BenchMap(
        name=name,
        grid=grid,
        goal=_nearest(grid == FREE, width / 2, height / 2),
        start=_nearest(free, 0, 0),
        target=_nearest(free, width - 1, height - 1),
        inflate=inflate,
    )


def bench_maps(sizes: Sequence[int], seed: int = 0) -> list[BenchMap]:
    """The room map of each size (seeded by ``seed`` and the size), and the
    1024 × 1024 map with 20% random obstacles when 1024 is among the sizes."""
    maps = [bench_map(f"rooms-{size}", room_map(size, seed=map_seed(seed, size))) for size in sizes]
    if RANDOM_SIZE in sizes:
        grid = random_map(RANDOM_SIZE, RANDOM_DENSITY, seed=seed * 100_003 + 7)
        maps.append(bench_map(f"random20-{RANDOM_SIZE}", grid, inflate=0))
    return maps
