"""Routes as files for other software: CSV, JSON, and a YAML shaped like ROS's
``nav_msgs/Path``.

Each pose is a route cell: its centre in the map frame (metres, x right and y up, as
ROS has it: :meth:`caplan.MapData.to_metres`) and its yaw, the heading of the move
that leaves it (the last cell keeps the last move's), in radians counter-clockwise
from +x. A map without a cell size gives cells only.
"""

from __future__ import annotations

import csv
import io
import json
import math
import os
from collections.abc import Callable
from typing import Any

import numpy as np
import yaml

from caplan import output
from caplan.errors import ParameterError
from caplan.io import MapData

#: The suffixes a route can be written as.
ROUTE_SUFFIXES: tuple[str, ...] = (".csv", ".json", ".yaml", ".yml")


def route_format(path: str | os.PathLike[str]) -> str:
    """The suffix of a route file, checked: one of :data:`ROUTE_SUFFIXES`.

    Examples
    --------
    >>> route_format("out/route.CSV")
    '.csv'
    """
    suffix = os.path.splitext(os.fspath(path))[1].lower()
    if suffix not in ROUTE_SUFFIXES:
        raise ParameterError(
            f"cannot write a route as {suffix or '(no suffix)'!r} ({os.fspath(path)}); "
            f"use {', '.join(ROUTE_SUFFIXES)}"
        )
    return suffix


def yaws(route: np.ndarray) -> np.ndarray:
    """The heading of the move leaving each cell of an ``(N, 2)`` route of ``(x, y)``
    cells, radians from +x towards +y of the map frame (rows count down, so a move to
    a lower row is a positive yaw); the last cell keeps the last move's, a one-cell
    route has 0.

    Examples
    --------
    >>> yaws(np.array([[0, 0], [1, 0], [1, -1]])).round(4).tolist()
    [0.0, 1.5708, 1.5708]
    """
    cells = np.asarray(route, dtype=np.float64)
    if len(cells) < 2:
        return np.zeros(len(cells))
    moves = np.diff(cells, axis=0)
    # + 0.0 makes the heading of a move along +x 0.0, not -0.0.
    headings = np.arctan2(-moves[:, 1], moves[:, 0]) + 0.0
    return np.append(headings, headings[-1])


def route_metres(route: np.ndarray, data: MapData) -> list[list[float]]:
    """The centres of the route's cells in the map frame (:meth:`MapData.to_metres`),
    rounded to the nanometre, which drops the binary noise of products like 20.5 x 0.05."""
    return np.round(data.to_metres(route), 9).tolist()


def route_poses(route: np.ndarray, data: MapData) -> list[dict[str, Any]]:
    """One pose per route cell: ``cx``, ``cy`` (the cell), ``yaw`` and, when the map has
    a cell size, ``x_m``, ``y_m`` (its centre in the map frame).

    Examples
    --------
    >>> data = MapData(np.zeros((3, 3), np.uint8), cell_size=0.5, origin=(1.0, 2.0, 0.0))
    >>> route_poses(np.array([[0, 2], [1, 1]]), data)[0]
    {'x_m': 1.25, 'y_m': 2.25, 'yaw': 0.7853981633974483, 'cx': 0, 'cy': 2}
    """
    cells = np.asarray(route)
    headings = yaws(cells).tolist()
    metres = route_metres(cells, data) if data.cell_size is not None else None
    poses = []
    for index, (cx, cy) in enumerate(cells.tolist()):
        pose: dict[str, Any] = {}
        if metres is not None:
            pose["x_m"], pose["y_m"] = metres[index]
        pose.update({"yaw": headings[index], "cx": cx, "cy": cy})
        poses.append(pose)
    return poses


def _csv(poses: list[dict[str, Any]], _data: MapData) -> str:
    buffer = io.StringIO()
    columns = list(poses[0]) if poses else ["cx", "cy", "yaw"]
    if "x_m" not in columns:
        columns = ["cx", "cy", "yaw"]
    writer = csv.DictWriter(buffer, fieldnames=columns, lineterminator="\n")
    writer.writeheader()
    writer.writerows({key: pose[key] for key in columns} for pose in poses)
    return buffer.getvalue()


def _json(poses: list[dict[str, Any]], data: MapData) -> str:
    frame = {"frame_id": "map", "cell_size": data.cell_size, "origin": list(data.origin)}
    return json.dumps({**frame, "poses": poses}, indent=1) + "\n"


def _nav_path(poses: list[dict[str, Any]], data: MapData) -> str:
    """A ``nav_msgs/Path``: its header and one ``geometry_msgs/PoseStamped`` a cell,
    positions in metres (in cells without a cell size), orientations as quaternions."""
    stamped = []
    for pose in poses:
        x = pose.get("x_m", pose["cx"])
        y = pose.get("y_m", pose["cy"])
        half = pose["yaw"] / 2
        stamped.append(
            {
                "header": {"frame_id": "map"},
                "pose": {
                    "position": {"x": x, "y": y, "z": 0.0},
                    "orientation": {"x": 0.0, "y": 0.0, "z": math.sin(half), "w": math.cos(half)},
                },
            }
        )
    document = {"header": {"frame_id": "map"}, "poses": stamped}
    if data.cell_size is None:
        document["header"]["units"] = "cells"
    return yaml.safe_dump(document, sort_keys=False)


_WRITERS: dict[str, Callable[[list[dict[str, Any]], MapData], str]] = {
    ".csv": _csv,
    ".json": _json,
    ".yaml": _nav_path,
    ".yml": _nav_path,
}


def write_route(
    path: str | os.PathLike[str], route: np.ndarray, data: MapData, *, overwrite: bool = False
) -> None:
    """Write ``route`` (an ``(N, 2)`` array of ``(x, y)`` cells of ``data``'s map) to
    ``path`` in the format its suffix names: ``.csv`` (columns ``x_m, y_m, yaw, cx,
    cy``; ``cx, cy, yaw`` without a cell size), ``.json`` (the same poses as objects,
    with the frame) or ``.yaml``/``.yml`` (a ``nav_msgs/Path`` in ``frame_id: map``).
    Written atomically; an existing file needs ``overwrite``."""
    writer = _WRITERS[route_format(path)]
    output.write_text(path, writer(route_poses(route, data), data), overwrite=overwrite)
