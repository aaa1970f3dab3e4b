"""ROS map_server maps: a ``map.yaml`` and the occupancy image it names.

The yaml is read with PyYAML's safe loader and checked by map_server's rules (ROS 1
map_server and Nav2's map_io): ``image`` and ``resolution`` are required; ``origin``,
``negate``, ``occupied_thresh``, ``free_thresh`` and ``mode`` take map_server's
defaults. The image is read by the same rules as any map image, so its size is checked
before it is decoded and its grey scale follows its bit depth.
"""

from __future__ import annotations

import contextlib
import math
import os
from typing import Any

import yaml

from caplan.errors import InvalidMapError
from caplan.io.images import grey_levels, open_image
from caplan.io.mapdata import NO_ORIGIN, MapData
from caplan.io.occupancy import DEFAULT_FREE_THRESH, DEFAULT_OCCUPIED_THRESH, raw, trinary
from caplan.io.options import ReadOptions

#: map_server's modes: ``scale`` keeps in-between occupancies as costs, which this
#: planner does not have, so they count as unknown there as in ``trinary``.
MODES = ("trinary", "scale", "raw")

_REQUIRED = ("image", "resolution")


def read_ros_yaml(path: str | os.PathLike[str]) -> dict[str, Any]:
    """Read and check the keys of a ROS map_server ``map.yaml``.

    Returns
    -------
    dict
        ``image`` (str, as written: relative to the yaml's folder unless absolute),
        ``resolution`` (float, metres per cell), ``origin`` (``(x, y, yaw)`` floats),
        ``negate`` (bool), ``occupied_thresh`` and ``free_thresh`` (floats) and
        ``mode`` (``"trinary"``, ``"scale"`` or ``"raw"``), defaults filled in. Other
        keys are ignored.

    Raises
    ------
    caplan.InvalidMapError
        One line naming the file and the key: not YAML, not a mapping, a required key
        missing, or a value outside map_server's rules (``resolution`` a finite positive
        number; thresholds finite in [0, 1], ``free_thresh`` <= ``occupied_thresh``;
        ``origin`` three finite numbers; ``negate`` 0 or 1; ``mode`` one of
        :data:`MODES`).
    FileNotFoundError
        The yaml does not exist.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> file = pathlib.Path(tempfile.mkdtemp()) / "map.yaml"
    >>> _ = file.write_text("image: map.pgm\\nresolution: 0.05\\norigin: [-10, -10.5, 0]\\n")
    >>> keys = read_ros_yaml(file)
    >>> keys["origin"], keys["mode"], keys["free_thresh"]
    ((-10.0, -10.5, 0.0), 'trinary', 0.196)
    """
    source = os.fspath(path)
    document = _parse(source)
    if document is None:
        raise InvalidMapError(f"{source}: the map yaml is empty (it needs image and resolution)")
    if not isinstance(document, dict):
        raise InvalidMapError(
            f"{source}: the map yaml must be a mapping of keys (image: ..., resolution: ...), "
            f"not a {type(document).__name__}"
        )
    for key in _REQUIRED:
        if key not in document:
            raise InvalidMapError(f"{source}: the map yaml has no {key!r}")
    image = document["image"]
    if not isinstance(image, str) or not image.strip():
        raise InvalidMapError(f"{source}: image must be a non-empty file name, not {image!r}")
    resolution = _number(source, "resolution", document["resolution"])
    if not resolution > 0:
        raise InvalidMapError(
            f"{source}: resolution must be a finite positive number, not {resolution!r}"
        )
    occupied = _threshold(source, "occupied_thresh", document, DEFAULT_OCCUPIED_THRESH)
    free = _threshold(source, "free_thresh", document, DEFAULT_FREE_THRESH)
    if free > occupied:
        raise InvalidMapError(
            f"{source}: free_thresh {free!r} is above occupied_thresh {occupied!r}"
        )
    return {
        "image": image,
        "resolution": resolution,
        "origin": _origin(source, document.get("origin", NO_ORIGIN)),
        "negate": _negate(source, document.get("negate", 0)),
        "occupied_thresh": occupied,
        "free_thresh": free,
        "mode": _mode(source, document.get("mode", "trinary")),
    }


def read_ros(source: str, options: ReadOptions) -> MapData:
    """Read a map_server map (see :func:`caplan.load_map`)."""
    keys = read_ros_yaml(source)
    image_path = os.path.join(os.path.dirname(source), keys["image"])
    if not os.path.exists(image_path):
        raise FileNotFoundError(2, "No such file or directory", image_path)
    if os.path.isdir(image_path):
        raise InvalidMapError(f"{source}: image {keys['image']!r} is a folder, not an image")
    with open_image(image_path, options.max_cells) as image:
        levels, full_scale = grey_levels(image, image_path)
    occupied, free, unknown = keys["occupied_thresh"], keys["free_thresh"], options.unknown
    if keys["mode"] == "raw":
        grid = raw(levels, full_scale, occupied=occupied, free=free, unknown=unknown)
    else:
        grid = trinary(
            levels, full_scale, negate=keys["negate"], occupied=occupied, free=free, unknown=unknown
        )
    return MapData(
        grid, cell_size=keys["resolution"], source=source, format="ros", origin=keys["origin"]
    )


def _parse(source: str) -> object:
    """The yaml document; a syntax error is one line naming where it is."""
    with open(source, "rb") as file:
        try:
            return yaml.safe_load(file)
        except yaml.MarkedYAMLError as error:
            mark = error.problem_mark or error.context_mark
            where = f" (line {mark.line + 1}, column {mark.column + 1})" if mark else ""
            problem = " ".join(str(error.problem or error.context).split())
            raise InvalidMapError(f"{source}: not valid YAML{where}: {problem}") from None
        except yaml.YAMLError as error:
            first = str(error).splitlines()[0] if str(error) else type(error).__name__
            raise InvalidMapError(f"{source}: not valid YAML: {first}") from None


def _number(source: str, key: str, value: object) -> float:
    number = _finite(value)
    if number is None:
        raise InvalidMapError(f"{source}: {key} must be a finite number, not {value!r}")
    return number


def _finite(value: object) -> float | None:
    """A finite number, or None; strings too, since YAML 1.1 reads ``5e-2`` as one."""
    if isinstance(value, bool) or not isinstance(value, (int, float, str)):
        return None
    number = math.nan
    with contextlib.suppress(ValueError, OverflowError):
        number = float(value)
    return number if math.isfinite(number) else None


def _threshold(source: str, key: str, document: dict[str, Any], default: float) -> float:
    value = _number(source, key, document.get(key, default))
    if not 0 <= value <= 1:
        raise InvalidMapError(f"{source}: {key} must lie in [0, 1], not {value!r}")
    return value


def _origin(source: str, value: object) -> tuple[float, float, float]:
    if isinstance(value, (list, tuple)) and len(value) == 3:
        x, y, yaw = (_finite(item) for item in value)
        if x is not None and y is not None and yaw is not None:
            return x, y, yaw
    raise InvalidMapError(
        f"{source}: origin must be a list of three finite numbers [x, y, yaw], not {value!r}"
    )


def _negate(source: str, value: object) -> bool:
    if isinstance(value, bool) or value in (0, 1):
        return bool(value)
    raise InvalidMapError(f"{source}: negate must be 0 or 1, not {value!r}")


def _mode(source: str, value: object) -> str:
    mode = value.lower() if isinstance(value, str) else value
    if mode not in MODES:
        raise InvalidMapError(f"{source}: mode must be trinary, scale or raw, not {value!r}")
    return str(mode)
