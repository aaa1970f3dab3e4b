"""The bundled environments and the seeded families of maps.

The bundled ones (``maps/`` holds them as palette PNGs, written by
``maps/draw_maps.py``): ``E1``, ``E2``, ``E3`` and ``cluster`` drawn after the paper's
description (:mod:`caplan.environments.paper`), ``E1-open``, ``E2-open`` (the earlier
layouts) and ``demo`` (:mod:`caplan.environments.open_layouts`). The families
(:mod:`caplan.environments.family`): :func:`rooms` (clusters of separate small
obstacles, their density a parameter) and :func:`open_rooms` (large solid shapes
beside open lanes).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from caplan.environments.canvas import Environment, as_environment
from caplan.environments.family import CLUSTER_DENSITY, open_rooms, rooms
from caplan.environments.open_layouts import demo, environment_e1_open, environment_e2_open
from caplan.environments.paper import (
    E3_CELL_SIZE,
    cluster,
    environment_e1,
    environment_e2,
    environment_e3,
)
from caplan.errors import ParameterError

#: Every bundled drawing by name, as ``maps/<name>.png``.
DRAWINGS: dict[str, Callable[[], np.ndarray]] = {
    "demo": demo,
    "cluster": cluster,
    "E1": environment_e1,
    "E2": environment_e2,
    "E3": environment_e3,
    "E1-open": environment_e1_open,
    "E2-open": environment_e2_open,
}
#: Cell sizes in metres of the drawings that have one.
CELL_SIZES = {"E3": E3_CELL_SIZE}
#: The seeded families by name: ``FAMILIES[name](seed)`` is one map.
FAMILIES: dict[str, Callable[[int], Environment]] = {"clusters": rooms, "open": open_rooms}


def environment(name: str) -> Environment:
    """The bundled environment ``name`` (one of :data:`DRAWINGS`).

    Examples
    --------
    >>> e3 = environment("E3")
    >>> e3.grid.shape, e3.cell_size, e3.start
    ((45, 70), 0.07, (3, 2))
    """
    if name not in DRAWINGS:
        raise ParameterError(f"unknown environment {name!r}; known: {', '.join(DRAWINGS)}")
    return as_environment(name, DRAWINGS[name](), CELL_SIZES.get(name))


__all__ = [
    "CELL_SIZES",
    "CLUSTER_DENSITY",
    "DRAWINGS",
    "E3_CELL_SIZE",
    "FAMILIES",
    "Environment",
    "environment",
    "open_rooms",
    "rooms",
]
