"""Readers for map formats, behind one entry point :func:`load_map`.

Palette and greyscale images, ROS map_server maps (``map.yaml`` and its image),
ASCII text maps, and the Moving AI grid benchmarks (Sturtevant, "Benchmarks for
Grid-Based Pathfinding", 2012): ``.map`` files become SPEC §1 grids and ``.scen``
files become lists of :class:`Scenario`.

Grids are ``uint8`` arrays indexed ``[y, x]``; points are ``(x, y)`` tuples,
x the column and y the row, origin at the top-left cell, exactly like the
columns of a ``.scen`` file.
"""

from __future__ import annotations

import math
import os
import warnings
from dataclasses import dataclass, replace
from typing import IO

import numpy as np
from PIL import Image, UnidentifiedImageError

from caplan import _core
from caplan.errors import InvalidMapError

__all__ = [
    "PALETTE",
    "MapData",
    "Scenario",
    "load_map",
    "read_movingai_map",
    "read_movingai_scen",
    "read_ros_yaml",
]

PathOrFile = str | os.PathLike[str] | IO[str] | IO[bytes]

FREE = 0
OBSTACLE = 2
_INVALID = 255

#: Moving AI terrain characters and the SPEC §1 code each one becomes.
#: ``S`` (swamp) is passable at normal cost; ``T`` (trees) and ``W`` (water)
#: block, as in the published optimal lengths.
MOVINGAI_CODES = {
    ".": FREE,
    "G": FREE,
    "S": FREE,
    "@": OBSTACLE,
    "O": OBSTACLE,
    "T": OBSTACLE,
    "W": OBSTACLE,
}

_LOOKUP = np.full(256, _INVALID, dtype=np.uint8)
for _char, _code in MOVINGAI_CODES.items():
    _LOOKUP[ord(_char)] = _code
del _char, _code

_HEADER_KEYWORDS = ("type", "height", "width")
_SCEN_FIELDS = 9
_SCEN_VERSIONS = ("1", "1.0")


@dataclass(frozen=True, slots=True)
class Scenario:
    """One line of a Moving AI ``.scen`` file.

    Attributes
    ----------
    bucket : int
        Difficulty bucket (roughly the optimal length divided by 4).
    map_name : str
        The map file the scenario refers to, as written in the file.
    width, height : int
        Size of that map in cells.
    start, goal : tuple of int
        ``(x, y)`` points: x the column, y the row, origin top-left.
    optimal_length : float
        Published optimal length: 8-connected, 1 per lateral and
        ``sqrt(2)`` per diagonal move, no corner cutting.
    """

    bucket: int
    map_name: str
    width: int
    height: int
    start: tuple[int, int]
    goal: tuple[int, int]
    optimal_length: float


def read_movingai_map(path: PathOrFile) -> np.ndarray:
    """Read a Moving AI ``.map`` file into a SPEC §1 grid.

    Passable terrain (``.``, ``G``, ``S``) becomes 0 (free); blocked terrain
    (``@``, ``O``, ``T``, ``W``) becomes 2 (obstacle). LF and CRLF line
    endings, a last row without a line ending and trailing blank lines are
    accepted.

    Parameters
    ----------
    path : str, os.PathLike or file object
        The file to read. A file object opened in text or binary mode (or an
        ``io.StringIO``/``io.BytesIO``) is read from its current position.

    Returns
    -------
    numpy.ndarray
        ``uint8`` array of shape ``(height, width)``, indexed ``[y, x]``.

    Raises
    ------
    caplan.InvalidMapError
        If the header is missing or invalid, the number of rows or the length
        of a row does not match the header, or a cell holds an unknown
        character (the message names its row and column).
    FileNotFoundError
        If the file does not exist.

    Examples
    --------
    >>> import io
    >>> text = "type octile\\nheight 2\\nwidth 4\\nmap\\n.@T.\\nGSW.\\n"
    >>> read_movingai_map(io.StringIO(text))
    array([[0, 2, 2, 0],
           [0, 0, 2, 0]], dtype=uint8)

    A path works the same way:

    >>> import pathlib, tempfile
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     map_path = pathlib.Path(folder, "tiny.map")
    ...     _ = map_path.write_bytes(text.encode())
    ...     grid = read_movingai_map(map_path)
    >>> grid.shape, grid.dtype
    ((2, 4), dtype('uint8'))
    """
    data, name = _read_bytes(path)
    header, rows, first_row_line = _split_header(data, name)
    height, width = header["height"], header["width"]

    while rows and not rows[-1].strip():
        rows.pop()
    for row_index, row in enumerate(rows[:height]):
        if len(row) != width:
            raise InvalidMapError(
                f"{name}: row {row_index} (line {first_row_line + row_index}) has "
                f"{len(row)} characters, expected {width} (width {width})"
            )
    if len(rows) != height:
        raise InvalidMapError(
            f"{name}: expected {height} map rows after 'map' (height {height}), found {len(rows)}"
        )

    characters = np.frombuffer(b"".join(rows), dtype=np.uint8).reshape(height, width)
    grid = _LOOKUP[characters]
    bad = np.flatnonzero(grid == _INVALID)
    if bad.size:
        row_index, column = divmod(int(bad[0]), width)
        character = _describe_byte(int(characters[row_index, column]))
        raise InvalidMapError(
            f"{name}: unknown character {character} at row {row_index}, column "
            f"{column} (line {first_row_line + row_index}); expected one of "
            f"{''.join(MOVINGAI_CODES)}"
        )
    return grid


def read_movingai_scen(path: PathOrFile) -> list[Scenario]:
    """Read a Moving AI ``.scen`` scenario file.

    The optional first line is ``version 1``. Every other non-blank line holds
    nine tab-separated fields: bucket, map name, map width, map height,
    start x, start y, goal x, goal y and optimal length. CRLF line endings are
    accepted.

    Parameters
    ----------
    path : str, os.PathLike or file object
        The file to read. A file object opened in text or binary mode (or an
        ``io.StringIO``/``io.BytesIO``) is read from its current position.

    Returns
    -------
    list of Scenario
        The scenarios in file order. Points are ``(x, y)``: x the column,
        y the row, exactly like the file's columns.

    Raises
    ------
    caplan.InvalidMapError
        If the version is not 1 or a line is malformed (the message names
        the line number).
    FileNotFoundError
        If the file does not exist.

    Examples
    --------
    >>> import io
    >>> text = "version 1\\n0\\tarena.map\\t49\\t49\\t19\\t26\\t19\\t29\\t3.00000000\\n"
    >>> [scenario] = read_movingai_scen(io.StringIO(text))
    >>> scenario.start, scenario.goal, scenario.optimal_length
    ((19, 26), (19, 29), 3.0)
    >>> scenario.map_name, scenario.width, scenario.height
    ('arena.map', 49, 49)
    """
    data, name = _read_bytes(path)
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as error:
        line_number = data.count(b"\n", 0, error.start) + 1
        raise InvalidMapError(f"{name}: line {line_number}: not valid UTF-8 text") from None

    scenarios: list[Scenario] = []
    first_content = True
    for line_number, raw_line in enumerate(text.split("\n"), start=1):
        line = raw_line.rstrip("\r")
        if not line.strip():
            continue
        if first_content:
            first_content = False
            words = line.split()
            if words[0].lower() == "version":
                if len(words) != 2 or words[1] not in _SCEN_VERSIONS:
                    raise InvalidMapError(
                        f"{name}: line {line_number}: unsupported scenario header "
                        f"{line.strip()!r}, expected 'version 1'"
                    )
                continue
        scenarios.append(_parse_scenario(line, line_number, name))
    return scenarios


def _read_bytes(path: PathOrFile) -> tuple[bytes, str]:
    """Return the content of a path or file object and a name for messages."""
    if hasattr(path, "read"):
        content = path.read()  # type: ignore[union-attr]
        name = str(getattr(path, "name", "<stream>"))
        if isinstance(content, str):
            content = content.encode("utf-8")
        return bytes(content), name
    try:
        file_name = os.fspath(path)  # type: ignore[arg-type]
    except TypeError:
        raise TypeError(
            f"expected a path (str or os.PathLike) or a file object, got {type(path).__name__}"
        ) from None
    with open(file_name, "rb") as file:
        return file.read(), os.fsdecode(file_name)


def _split_header(data: bytes, name: str) -> tuple[dict[str, int], list[bytes], int]:
    """Parse the header; return it, the raw grid rows and the first row's line number."""
    lines = data.split(b"\n")
    header: dict[str, int] = {}
    for line_index, raw_line in enumerate(lines):
        line_number = line_index + 1
        line = raw_line.rstrip(b"\r")
        try:
            words = line.decode("ascii").split()
        except UnicodeDecodeError:
            raise InvalidMapError(
                f"{name}: line {line_number}: invalid header line {_describe_line(line)}"
            ) from None
        if not words:
            continue
        keyword = words[0].lower()
        if keyword == "map" and len(words) == 1:
            missing = [word for word in _HEADER_KEYWORDS if word not in header]
            if missing:
                raise InvalidMapError(
                    f"{name}: line {line_number}: header is missing "
                    f"{' and '.join(repr(word) for word in missing)} before 'map'"
                )
            rows = [row.rstrip(b"\r") for row in lines[line_index + 1 :]]
            return header, rows, line_number + 1
        if keyword not in _HEADER_KEYWORDS or len(words) != 2:
            raise InvalidMapError(
                f"{name}: line {line_number}: invalid header line "
                f"{_describe_line(line)}, expected {_next_expected(header)}"
            )
        if keyword in header:
            raise InvalidMapError(f"{name}: line {line_number}: duplicate {keyword!r} in header")
        value = words[1]
        if keyword == "type":
            if value.lower() != "octile":
                raise InvalidMapError(
                    f"{name}: line {line_number}: unsupported map type {value!r}, expected 'octile'"
                )
            header[keyword] = 0
            continue
        if not value.isdigit() or int(value) <= 0:
            raise InvalidMapError(
                f"{name}: line {line_number}: {keyword} must be a positive integer, got {value!r}"
            )
        header[keyword] = int(value)
    if not data.strip():
        raise InvalidMapError(f"{name}: empty file, expected a Moving AI header 'type octile'")
    raise InvalidMapError(
        f"{name}: header ends without the line 'map' (expected {_next_expected(header)})"
    )


def _next_expected(header: dict[str, int]) -> str:
    for keyword in _HEADER_KEYWORDS:
        if keyword not in header:
            return "'type octile'" if keyword == "type" else f"'{keyword} N'"
    return "'map'"


def _parse_scenario(line: str, line_number: int, name: str) -> Scenario:
    fields = line.split("\t") if "\t" in line else line.split()
    fields = [field.strip() for field in fields]
    if len(fields) != _SCEN_FIELDS:
        raise InvalidMapError(
            f"{name}: line {line_number}: expected {_SCEN_FIELDS} tab-separated fields "
            f"(bucket, map, width, height, start x, start y, goal x, goal y, optimal "
            f"length), found {len(fields)}"
        )
    labels = ("bucket", "map", "width", "height", "start x", "start y", "goal x", "goal y")
    numbers: list[int] = []
    for label, field in zip(labels, fields[:8], strict=True):
        if label == "map":
            continue
        if not field.isascii() or not field.isdigit():
            raise InvalidMapError(
                f"{name}: line {line_number}: {label} must be a non-negative integer, got {field!r}"
            )
        numbers.append(int(field))
    bucket, width, height, start_x, start_y, goal_x, goal_y = numbers
    map_name = fields[1]
    if not map_name:
        raise InvalidMapError(f"{name}: line {line_number}: empty map name")
    if width == 0 or height == 0:
        raise InvalidMapError(
            f"{name}: line {line_number}: map size must be positive, got {width} x {height}"
        )
    for label, (x, y) in (("start", (start_x, start_y)), ("goal", (goal_x, goal_y))):
        if x >= width or y >= height:
            raise InvalidMapError(
                f"{name}: line {line_number}: {label} ({x}, {y}) lies outside the "
                f"{width} x {height} map"
            )
    try:
        optimal_length = float(fields[8])
    except ValueError:
        optimal_length = math.nan
    if not math.isfinite(optimal_length) or optimal_length < 0:
        raise InvalidMapError(
            f"{name}: line {line_number}: optimal length must be a non-negative number, "
            f"got {fields[8]!r}"
        )
    return Scenario(
        bucket=bucket,
        map_name=map_name,
        width=width,
        height=height,
        start=(start_x, start_y),
        goal=(goal_x, goal_y),
        optimal_length=optimal_length,
    )


def _describe_byte(value: int) -> str:
    if 0x21 <= value <= 0x7E:
        return repr(chr(value))
    names = {0x20: "space", 0x09: "tab", 0x0D: "carriage return"}
    return names.get(value, f"byte 0x{value:02x}")


def _describe_line(line: bytes) -> str:
    text = line.decode("ascii", errors="backslashreplace")
    if len(text) > 40:
        text = text[:37] + "..."
    return repr(text)


# --- Every map format behind one entry point -----------------------------------------

WALL = 1
START = 5
GOAL = 6

#: The paper's colours of a palette map (RGB): each pixel takes the nearest one.
PALETTE = {
    "free": (255, 255, 255),
    "wall": (0, 128, 0),
    "obstacle": (0, 0, 0),
    "start": (255, 220, 0),
    "goal": (0, 0, 255),
}
_PALETTE_CODES = {"free": FREE, "wall": WALL, "obstacle": OBSTACLE, "start": START, "goal": GOAL}

#: Default largest RGB distance from a palette colour a pixel may have.
DEFAULT_TOLERANCE = 80.0

#: Default cap on the cells of a map (a 8192 x 8192 map).
DEFAULT_MAX_CELLS = 64 * 1024 * 1024

_IMAGE_SUFFIXES = {
    ".png", ".bmp", ".gif", ".tif", ".tiff", ".jpg", ".jpeg", ".pgm", ".ppm", ".pnm",
    ".pbm", ".webp",
}  # fmt: skip
_ASCII_SUFFIXES = {".txt", ".ascii", ".asc"}
_ASCII_CODES = {".": FREE, "#": OBSTACLE, "W": WALL, "S": START, "G": GOAL}


@dataclass(frozen=True)
class MapData:
    """A loaded map.

    Attributes
    ----------
    grid : numpy.ndarray
        uint8 ``[y, x]`` with SPEC §1 codes 0 free, 1 wall, 2 obstacle.
    start, goal : tuple of int or None
        ``(x, y)`` cells given by the map itself (palette pixels, ASCII ``S``/``G``).
    cell_size : float or None
        Metres per cell (ROS ``resolution``, a PNG ``cell_size`` text chunk).
    source : str
        The file the map came from.
    format : str
        ``palette``, ``greyscale``, ``ros``, ``movingai`` or ``ascii``.
    origin : tuple of float or None
        ROS: the map's origin ``(x, y, yaw)`` in metres.
    """

    grid: np.ndarray
    start: tuple[int, int] | None = None
    goal: tuple[int, int] | None = None
    cell_size: float | None = None
    source: str = ""
    format: str = ""
    origin: tuple[float, ...] | None = None


def load_map(
    path: str | os.PathLike[str],
    *,
    walls: str = "none",
    unknown: str = "blocked",
    tolerance: float = DEFAULT_TOLERANCE,
    max_cells: int = DEFAULT_MAX_CELLS,
) -> MapData:
    """Load a map file of any supported format, chosen by its suffix.

    Parameters
    ----------
    path
        A palette or greyscale image (PNG, BMP, PGM, …), a ROS map_server ``.yaml``,
        a Moving AI ``.map`` or an ASCII text map (``.txt``: ``.`` free, ``#``
        obstacle, ``W`` wall, ``S`` start, ``G`` goal).
    walls
        For formats without a wall class (greyscale, ROS, Moving AI): ``"border"``
        turns the blocked regions touching the map's border into walls, so ECR shades
        only internal obstacles; ``"none"`` keeps every blocked cell an obstacle.
    unknown
        ROS and greyscale maps: ``"blocked"`` or ``"free"`` for unknown cells.
    tolerance
        Palette images: the largest RGB distance from a palette colour.
    max_cells
        Refuse maps with more cells.

    Raises
    ------
    FileNotFoundError
        The file (or a ROS map's image) does not exist.
    InvalidMapError
        Unknown format, malformed content, unknown colours, several starts or goals,
        an empty map or one over ``max_cells``.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> folder = pathlib.Path(tempfile.mkdtemp())
    >>> _ = (folder / "room.txt").write_text("W.G\\nS.#\\n")
    >>> data = load_map(folder / "room.txt")
    >>> data.grid.tolist(), data.start, data.goal
    ([[1, 0, 0], [0, 0, 2]], (0, 1), (2, 0))
    """
    if walls not in ("none", "border"):
        raise ValueError(f"walls must be 'none' or 'border', not {walls!r}")
    if unknown not in ("blocked", "free"):
        raise ValueError(f"unknown must be 'blocked' or 'free', not {unknown!r}")
    source = os.fspath(path)
    if os.path.isdir(source):
        raise InvalidMapError(f"{source}: is a folder, not a map file")
    if not os.path.exists(source):
        raise FileNotFoundError(2, "No such file or directory", source)
    suffix = os.path.splitext(source)[1].lower()
    if suffix in (".yaml", ".yml"):
        data = _load_ros(source, unknown, max_cells)
    elif suffix == ".map":
        data = MapData(read_movingai_map(source), source=source, format="movingai")
    elif suffix in _ASCII_SUFFIXES:
        data = _load_ascii(source)
    elif suffix in _IMAGE_SUFFIXES:
        data = _load_image(source, unknown, tolerance, max_cells)
    else:
        raise InvalidMapError(
            f"{source}: unknown map format {suffix or '(no suffix)'!r}; use an image "
            "(.png, .bmp, .pgm, …), a ROS .yaml, a Moving AI .map or an ASCII .txt"
        )
    height, width = data.grid.shape
    _check_size(source, width, height, max_cells)
    if walls == "border" and data.format != "palette" and data.format != "ascii":
        data = replace(data, grid=_core.border_walls(data.grid))
    return data


def _check_size(source: str, width: int, height: int, max_cells: int) -> None:
    if width * height == 0:
        raise InvalidMapError(f"{source}: the map is empty")
    if width * height > max_cells:
        raise InvalidMapError(
            f"{source}: {width} x {height} = {width * height} cells is over the limit "
            f"of {max_cells} (--max-cells)"
        )


def _open_image(source: str, max_cells: int) -> Image.Image:
    try:
        image = Image.open(source)
    except UnidentifiedImageError:
        raise InvalidMapError(f"{source}: not an image the reader knows") from None
    try:
        _check_size(source, image.width, image.height, max_cells)
        with warnings.catch_warnings():
            # The cell limit above is the guard against huge images.
            warnings.simplefilter("ignore", Image.DecompressionBombWarning)
            image.load()
    except (OSError, SyntaxError) as error:
        image.close()
        raise InvalidMapError(f"{source}: unreadable image ({error})") from None
    except BaseException:
        image.close()
        raise
    return image


def _load_image(source: str, unknown: str, tolerance: float, max_cells: int) -> MapData:
    image = _open_image(source, max_cells)
    cell_size = _cell_size_of(image, source)
    if image.mode in ("1", "L", "LA", "I", "I;16", "I;16B", "F"):
        grid = _occupancy(
            _grey_levels(image), negate=False, occupied=0.65, free=0.196,
            unknown=unknown,
        )  # fmt: skip
        return MapData(grid, cell_size=cell_size, source=source, format="greyscale")
    grid, start, goal = _classify_palette(image, source, tolerance)
    return MapData(grid, start, goal, cell_size, source, "palette")


def _cell_size_of(image: Image.Image, source: str) -> float | None:
    text = image.info.get("cell_size")
    if text is None:
        return None
    try:
        size = float(text)
    except ValueError:
        size = math.nan
    if not (size > 0 and math.isfinite(size)):
        raise InvalidMapError(f"{source}: cell_size {text!r} is not a positive number of metres")
    return size


def _grey_levels(image: Image.Image) -> np.ndarray:
    """Grey levels 0..255 (map_server averages the channels of a colour image)."""
    if image.mode in ("I", "I;16", "I;16B", "F"):
        values = np.asarray(image, dtype=np.float64)
        top = 65535.0 if values.max(initial=0) > 255 else 255.0
        return np.clip(values * (255.0 / top), 0, 255)
    if image.mode in ("1", "L"):
        return np.asarray(image.convert("L"), dtype=np.float64)
    if image.mode == "LA":
        return np.asarray(image, dtype=np.float64)[..., 0]
    rgb = np.asarray(image.convert("RGB"), dtype=np.float64)
    return rgb.mean(axis=2)


def _occupancy(
    levels: np.ndarray, *, negate: bool, occupied: float, free: float, unknown: str
) -> np.ndarray:
    """map_server's trinary rule: p = (255 - v) / 255 (v / 255 when negated);
    occupied above ``occupied``, free below ``free``, unknown between."""
    probability = levels / 255.0 if negate else (255.0 - levels) / 255.0
    grid = np.full(levels.shape, OBSTACLE if unknown == "blocked" else FREE, np.uint8)
    grid[probability > occupied] = OBSTACLE
    grid[probability < free] = FREE
    return grid


def _classify_palette(
    image: Image.Image, source: str, tolerance: float
) -> tuple[np.ndarray, tuple[int, int] | None, tuple[int, int] | None]:
    if image.mode in ("RGBA", "LA", "PA") or (image.mode == "P" and "transparency" in image.info):
        # Transparent pixels count as free floor.
        rgba = image.convert("RGBA")
        background = Image.new("RGBA", rgba.size, (255, 255, 255, 255))
        image = Image.alpha_composite(background, rgba)
    pixels = np.asarray(image.convert("RGB"), dtype=np.int32)
    names = list(PALETTE)
    colours = np.array([PALETTE[name] for name in names], dtype=np.int32)
    height, width = pixels.shape[:2]
    nearest = np.empty((height, width), np.uint8)
    distance = np.empty((height, width), np.float64)
    rows = max(1, 4_000_000 // max(width, 1))  # bound the temporary (rows, W, 5) array
    for top in range(0, height, rows):
        block = pixels[top : top + rows, :, None, :] - colours[None, None, :, :]
        squared = (block * block).sum(axis=3)
        nearest[top : top + rows] = squared.argmin(axis=2)
        distance[top : top + rows] = np.sqrt(squared.min(axis=2))
    far = distance > tolerance
    if far.any():
        ys, xs = np.nonzero(far)
        shown = ", ".join(
            f"({x}, {y}) {tuple(int(c) for c in pixels[y, x])}"
            for y, x in zip(ys[:5], xs[:5], strict=True)
        )
        raise InvalidMapError(
            f"{source}: {len(ys)} pixel(s) match no palette colour within {tolerance:g} "
            f"(white free, black obstacle, green wall, yellow start, blue goal): {shown}"
        )
    codes = np.array([_PALETTE_CODES[name] for name in names], np.uint8)[nearest]
    start = _single(codes == START, source, "start", "yellow")
    goal = _single(codes == GOAL, source, "goal", "blue")
    codes[(codes == START) | (codes == GOAL)] = FREE
    return codes, start, goal


def _single(mask: np.ndarray, source: str, what: str, colour: str) -> tuple[int, int] | None:
    ys, xs = np.nonzero(mask)
    if len(ys) > 1:
        shown = ", ".join(f"({x}, {y})" for y, x in zip(ys[:5], xs[:5], strict=True))
        raise InvalidMapError(
            f"{source}: {len(ys)} {what} pixels ({colour}) at {shown}; a map has at most one"
        )
    return (int(xs[0]), int(ys[0])) if len(ys) else None


def _load_ascii(source: str) -> MapData:
    with open(source, encoding="utf-8", errors="replace") as handle:
        lines = [line.rstrip("\r\n") for line in handle]
    while lines and not lines[-1].strip():
        lines.pop()
    if not lines:
        raise InvalidMapError(f"{source}: the map is empty")
    width = len(lines[0])
    for number, line in enumerate(lines, start=1):
        if len(line) != width:
            raise InvalidMapError(
                f"{source}: row {number} has {len(line)} characters, row 1 has {width}"
            )
    raw = np.frombuffer("".join(lines).encode("utf-32-le"), dtype="<u4").reshape(len(lines), width)
    lookup = {ord(char): code for char, code in _ASCII_CODES.items()}
    grid = np.full(raw.shape, _INVALID, np.uint8)
    for char, code in lookup.items():
        grid[raw == char] = code
    bad = grid == _INVALID
    if bad.any():
        y, x = (int(v[0]) for v in np.nonzero(bad))
        raise InvalidMapError(
            f"{source}: row {y + 1}, column {x + 1}: unknown character {chr(raw[y, x])!r} "
            "(use . free, # obstacle, W wall, S start, G goal)"
        )
    start = _single(grid == START, source, "start", "S")
    goal = _single(grid == GOAL, source, "goal", "G")
    grid[(grid == START) | (grid == GOAL)] = FREE
    return MapData(grid, start, goal, None, source, "ascii")


def _parse_yaml_value(text: str) -> object:
    text = text.strip()
    if text.startswith("[") and text.endswith("]"):
        return [_parse_yaml_value(part) for part in text[1:-1].split(",") if part.strip()]
    if len(text) >= 2 and text[0] == text[-1] and text[0] in "'\"":
        return text[1:-1]
    try:
        return int(text)
    except ValueError:
        pass
    try:
        return float(text)
    except ValueError:
        return text


def read_ros_yaml(path: str | os.PathLike[str]) -> dict[str, object]:
    """The keys of a ROS map_server ``map.yaml`` (flat ``key: value`` lines, lists in
    brackets, comments).

    Examples
    --------
    >>> import pathlib, tempfile
    >>> file = pathlib.Path(tempfile.mkdtemp()) / "map.yaml"
    >>> _ = file.write_text("image: map.pgm\\nresolution: 0.05\\norigin: [-10, -10.5, 0]\\n")
    >>> read_ros_yaml(file)["origin"]
    [-10, -10.5, 0]
    """
    source = os.fspath(path)
    keys: dict[str, object] = {}
    with open(source, encoding="utf-8", errors="replace") as handle:
        for number, line in enumerate(handle, start=1):
            content = line.split("#", 1)[0].strip()
            if not content:
                continue
            key, separator, value = content.partition(":")
            if not separator or not key.strip():
                raise InvalidMapError(f"{source}: line {number} is not 'key: value': {content!r}")
            keys[key.strip()] = _parse_yaml_value(value)
    return keys


def _load_ros(source: str, unknown: str, max_cells: int) -> MapData:
    keys = read_ros_yaml(source)
    for key in ("image", "resolution"):
        if key not in keys:
            raise InvalidMapError(f"{source}: the map yaml has no {key!r}")
    image_path = os.path.join(os.path.dirname(source), str(keys["image"]))
    if not os.path.exists(image_path):
        raise FileNotFoundError(2, "No such file or directory", image_path)

    def number(key: str, default: float) -> float:
        value = keys.get(key, default)
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise InvalidMapError(f"{source}: {key} must be a number, not {value!r}")
        return float(value)

    resolution = number("resolution", 0.0)
    if not resolution > 0:
        raise InvalidMapError(f"{source}: resolution must be positive, not {resolution}")
    occupied = number("occupied_thresh", 0.65)
    free = number("free_thresh", 0.196)
    negate = bool(number("negate", 0))
    mode = str(keys.get("mode", "trinary")).lower()
    if mode not in ("trinary", "scale", "raw"):
        raise InvalidMapError(f"{source}: unknown mode {mode!r} (trinary, scale or raw)")
    origin_value = keys.get("origin", [0.0, 0.0, 0.0])
    if not isinstance(origin_value, list) or not all(
        isinstance(v, (int, float)) for v in origin_value
    ):
        raise InvalidMapError(f"{source}: origin must be a list [x, y, yaw], not {origin_value!r}")
    image = _open_image(image_path, max_cells)
    levels = _grey_levels(image)
    if mode == "raw":
        # Raw: the pixel is the occupancy in percent; above 100 is unknown.
        grid = np.full(levels.shape, OBSTACLE if unknown == "blocked" else FREE, np.uint8)
        known = levels <= 100
        grid[known & (levels > occupied * 100)] = OBSTACLE
        grid[known & (levels < free * 100)] = FREE
    else:
        # Scale mode keeps in-between occupancies as costs; this planner has no costs,
        # so they count as unknown, like trinary mode's.
        grid = _occupancy(levels, negate=negate, occupied=occupied, free=free, unknown=unknown)
    return MapData(
        grid,
        cell_size=resolution,
        source=source,
        format="ros",
        origin=tuple(float(v) for v in origin_value),
    )
