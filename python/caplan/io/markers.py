"""The start and goal a map marks in its own cells (palette pixels, ASCII letters)."""

from __future__ import annotations

import numpy as np

from caplan.codes import FREE, GOAL, START
from caplan.errors import InvalidMapError

Cell = tuple[int, int]


def take_endpoints(
    codes: np.ndarray, source: str, marks: tuple[str, str], unit: str
) -> tuple[Cell | None, Cell | None]:
    """Find the START and GOAL cells of ``codes`` and make them free, in place.

    Parameters
    ----------
    codes
        uint8 ``[y, x]`` cell codes, START and GOAL included.
    source
        The file, for messages.
    marks
        How the map marks the start and the goal (``("yellow", "blue")``), for messages.
    unit
        What a cell of the file is (``"pixels"``, ``"cells"``), for messages.

    Returns
    -------
    tuple
        The ``(x, y)`` start and goal, each None when the map marks none.

    Raises
    ------
    caplan.InvalidMapError
        The map marks more than one start or goal.

    Examples
    --------
    >>> codes = np.array([[5, 0], [2, 0]], np.uint8)
    >>> take_endpoints(codes, "m.txt", ("S", "G"), "cells"), codes.tolist()
    (((0, 0), None), [[0, 0], [2, 0]])
    """
    start = _single(codes == START, source, f"start {unit} ({marks[0]})")
    goal = _single(codes == GOAL, source, f"goal {unit} ({marks[1]})")
    codes[(codes == START) | (codes == GOAL)] = FREE
    return start, goal


def _single(mask: np.ndarray, source: str, what: str) -> Cell | None:
    ys, xs = np.nonzero(mask)
    if len(ys) > 1:
        shown = ", ".join(f"({x}, {y})" for y, x in zip(ys[:5], xs[:5], strict=True))
        raise InvalidMapError(f"{source}: {len(ys)} {what} at {shown}; a map has at most one")
    return (int(xs[0]), int(ys[0])) if len(ys) else None
