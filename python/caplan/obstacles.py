"""Moving obstacles of a simulation (docs/model.md §9) and the JSON files that hold them.

A moving obstacle is a rectangle of cells (a door, a cart, a person) whose top-left
corner moves along waypoints in cells at a constant speed in metres per second. An
obstacle file is a JSON object with one key, ``obstacles``, a list of objects::

    {"obstacles": [
        {"size": [1, 3], "waypoints": [[11, 0], [11, 3]], "speed": 0.05,
         "delay": 10, "loop": false}
    ]}

``size`` is ``[columns, rows]``; ``waypoints`` are ``[x, y]`` corners (fractions allowed);
``speed`` is in m/s; ``delay`` (seconds standing at the first waypoint, default 0) and
``loop`` (go round again from the last waypoint to the first, default false) are
optional. Any other key is refused, so a misspelt one is never silently ignored.
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Mapping
from typing import Any

from caplan import _core
from caplan.errors import ParameterError

#: A rectangle of cells moving along waypoints; ``to_dict()`` gives its file entry.
MovingObstacle = _core.MovingObstacle

#: The keys of an obstacle entry: those it must have, then those it may have.
REQUIRED_KEYS: tuple[str, ...] = ("size", "waypoints", "speed")
OPTIONAL_KEYS: tuple[str, ...] = ("delay", "loop")

#: The most obstacles and waypoints a file may hold, and its largest size in bytes:
#: checked before anything is built.
MAX_OBSTACLES = 10_000
MAX_WAYPOINTS = 100_000
MAX_FILE_BYTES = 64 * 1024 * 1024


def _number(value: Any, what: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ParameterError(f"{what} must be a number, not {json.dumps(value)}")
    number = float(value)
    if not math.isfinite(number):
        raise ParameterError(f"{what} must be finite, not {value}")
    return number


def _size(value: Any, what: str) -> tuple[int, int]:
    valid = (
        isinstance(value, list)
        and len(value) == 2
        and all(isinstance(side, int) and not isinstance(side, bool) for side in value)
    )
    if not valid:
        raise ParameterError(
            f"{what}: size must be [columns, rows], two whole numbers, not {json.dumps(value)}"
        )
    columns, rows = value
    if not (1 <= columns <= 2**32 and 1 <= rows <= 2**32):
        raise ParameterError(f"{what}: size must be at least 1 x 1 cells, not {columns} x {rows}")
    return columns, rows


def _waypoints(value: Any, what: str) -> list[tuple[float, float]]:
    if not isinstance(value, list) or not value:
        raise ParameterError(f"{what}: waypoints must be a non-empty list of [x, y] cells")
    if len(value) > MAX_WAYPOINTS:
        raise ParameterError(
            f"{what}: {len(value):,} waypoints is over the limit of {MAX_WAYPOINTS:,}"
        )
    points = []
    for number, point in enumerate(value, 1):
        if not isinstance(point, list) or len(point) != 2:
            raise ParameterError(
                f"{what}: waypoint {number} must be [x, y], not {json.dumps(point)}"
            )
        name = f"{what}: waypoint {number}"
        points.append((_number(point[0], f"{name} x"), _number(point[1], f"{name} y")))
    return points


def obstacle_from_dict(entry: Any, what: str = "moving obstacle") -> Any:
    """The :data:`MovingObstacle` of one file entry (see the module's documentation).

    Raises
    ------
    caplan.ParameterError
        One line naming the obstacle and the key at fault.

    Examples
    --------
    >>> door = obstacle_from_dict({"size": [2, 1], "waypoints": [[0, 0], [4, 0]], "speed": 0.2})
    >>> door.size, door.waypoints, door.loop, door.delay
    ((2, 1), [(0.0, 0.0), (4.0, 0.0)], False, 0.0)
    >>> try:
    ...     obstacle_from_dict({"size": [1, 1], "waypoints": [[0, 0]], "sped": 1})
    ... except ParameterError as error:
    ...     print(error)
    moving obstacle: unknown key 'sped' (keys: size, waypoints, speed, delay, loop)
    """
    if not isinstance(entry, Mapping):
        raise ParameterError(f"{what} must be an object, not {json.dumps(entry)}")
    known = REQUIRED_KEYS + OPTIONAL_KEYS
    for key in entry:
        if key not in known:
            raise ParameterError(f"{what}: unknown key {key!r} (keys: {', '.join(known)})")
    for key in REQUIRED_KEYS:
        if key not in entry:
            raise ParameterError(f"{what} has no {key!r}")
    looping = entry.get("loop", False)
    if not isinstance(looping, bool):
        raise ParameterError(f"{what}: loop must be true or false, not {json.dumps(looping)}")
    try:
        return MovingObstacle(
            _size(entry["size"], what),
            _waypoints(entry["waypoints"], what),
            _number(entry["speed"], f"{what}: speed"),
            looping,
            _number(entry.get("delay", 0), f"{what}: delay"),
        )
    except ParameterError as error:
        # The core names it "moving obstacle 1"; the file's name and number say more.
        detail = str(error).removeprefix("moving obstacle 1")
        raise ParameterError(f"{what}{detail}") from None


def obstacles_from_data(data: Any, source: str = "obstacles") -> list[Any]:
    """The obstacles of a parsed obstacle file: ``{"obstacles": [...]}``."""
    if not isinstance(data, Mapping) or set(data) != {"obstacles"}:
        raise ParameterError(
            f'{source}: expected an object {{"obstacles": [...]}} and nothing else'
        )
    entries = data["obstacles"]
    if not isinstance(entries, list):
        raise ParameterError(f"{source}: obstacles must be a list")
    if len(entries) > MAX_OBSTACLES:
        raise ParameterError(
            f"{source}: {len(entries):,} obstacles is over the limit of {MAX_OBSTACLES:,}"
        )
    return [
        obstacle_from_dict(entry, f"{source}: moving obstacle {number}")
        for number, entry in enumerate(entries, 1)
    ]


def read_obstacles(path: str | os.PathLike[str]) -> list[Any]:
    """The moving obstacles of the JSON file at ``path``.

    Raises
    ------
    caplan.ParameterError
        A file that cannot be read, is not JSON, is too large, or holds an entry that
        is not an obstacle; one line naming the file and the fault.
    """
    source = os.fspath(path)
    try:
        with open(source, "rb") as handle:
            raw = handle.read(MAX_FILE_BYTES + 1)
    except OSError as error:
        raise ParameterError(f"{source}: cannot read the obstacles: {error.strerror}") from None
    if len(raw) > MAX_FILE_BYTES:
        raise ParameterError(
            f"{source}: over {MAX_FILE_BYTES // 2**20} MiB, too large for obstacles"
        )
    try:
        data = json.loads(raw)
    except (UnicodeDecodeError, json.JSONDecodeError) as error:
        raise ParameterError(f"{source}: not JSON ({error})") from None
    except RecursionError:
        raise ParameterError(f"{source}: not JSON (nested too deeply)") from None
    return obstacles_from_data(data, source)


def obstacles_to_data(obstacles: list[Any]) -> dict[str, Any]:
    """The file form of ``obstacles``: :func:`obstacles_from_data` reads it back."""
    return {"obstacles": [obstacle.to_dict() for obstacle in obstacles]}
