"""Readers for map formats, behind one entry point :func:`load_map`.

Palette and greyscale images (:mod:`caplan.io.images`), ROS map_server maps
(:mod:`caplan.io.ros`), Moving AI grid benchmarks (:mod:`caplan.io.movingai`:
``.map`` files become grids of docs/model.md §1 codes and ``.scen`` files lists of
:class:`Scenario`) and ASCII text maps (:mod:`caplan.io.ascii`). :func:`load_map` picks
the reader by the file's suffix (:data:`caplan.io.loader.READERS`).

Grids are ``uint8`` arrays indexed ``[y, x]``; points are ``(x, y)`` tuples,
x the column and y the row, origin at the top-left cell, exactly like the
columns of a ``.scen`` file.
"""

from caplan.codes import FREE, GOAL, OBSTACLE, START, WALL
from caplan.io.images import PALETTE
from caplan.io.limits import DEFAULT_MAX_CELLS
from caplan.io.loader import load_map
from caplan.io.mapdata import MapData
from caplan.io.movingai import (
    MOVINGAI_CODES,
    PathOrFile,
    Scenario,
    check_scenarios,
    read_movingai_map,
    read_movingai_scen,
)
from caplan.io.options import DEFAULT_TOLERANCE
from caplan.io.ros import read_ros_yaml

__all__ = [
    "DEFAULT_MAX_CELLS",
    "DEFAULT_TOLERANCE",
    "FREE",
    "GOAL",
    "MOVINGAI_CODES",
    "OBSTACLE",
    "PALETTE",
    "START",
    "WALL",
    "MapData",
    "PathOrFile",
    "Scenario",
    "check_scenarios",
    "load_map",
    "read_movingai_map",
    "read_movingai_scen",
    "read_ros_yaml",
]
