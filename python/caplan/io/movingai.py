"""The Moving AI grid benchmarks (Sturtevant, "Benchmarks for Grid-Based Pathfinding",
2012): ``.map`` files become grids of docs/model.md §1 codes and ``.scen`` files lists of
:class:`Scenario`.

Points are ``(x, y)`` tuples, x the column and y the row, origin at the top-left cell,
exactly like the columns of a ``.scen`` file; grids are indexed ``[y, x]``.
"""

from __future__ import annotations

import math
import os
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from io import BytesIO
from typing import IO

import numpy as np

from caplan.codes import FREE, OBSTACLE
from caplan.errors import InvalidMapError
from caplan.io.limits import DEFAULT_MAX_CELLS, check_cells, text_byte_limit
from caplan.io.mapdata import MapData
from caplan.io.options import ReadOptions

PathOrFile = str | os.PathLike[str] | IO[str] | IO[bytes]

_INVALID = 255

#: Moving AI terrain characters and the docs/model.md §1 code each one becomes.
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
#: Longest header line read at once (a valid one is a few bytes).
_HEADER_LINE_LIMIT = 4096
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


def read_movingai_map(path: PathOrFile, *, max_cells: int = DEFAULT_MAX_CELLS) -> np.ndarray:
    """Read a Moving AI ``.map`` file into a grid of docs/model.md §1 codes.

    Passable terrain (``.``, ``G``, ``S``) becomes 0 (free); blocked terrain
    (``@``, ``O``, ``T``, ``W``) becomes 2 (obstacle). LF and CRLF line
    endings, a last row without a line ending and trailing blank lines are
    accepted.

    Parameters
    ----------
    path : str, os.PathLike or file object
        The file to read. A file object opened in text or binary mode (or an
        ``io.StringIO``/``io.BytesIO``) is read from its current position.
    max_cells : int
        Refuse a map whose header gives more cells, before its rows are read.

    Returns
    -------
    numpy.ndarray
        ``uint8`` array of shape ``(height, width)``, indexed ``[y, x]``.

    Raises
    ------
    caplan.InvalidMapError
        If the header is missing or invalid, gives more than ``max_cells`` cells,
        the number of rows or the length of a row does not match the header, or a
        cell holds an unknown character (the message names its row and column).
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
    with _binary_stream(path) as (stream, name):
        header, first_row_line = _read_header(stream, name)
        height, width = header["height"], header["width"]
        check_cells(name, width, height, max_cells)
        limit = text_byte_limit(width * height)
        body = stream.read(limit + 1)
    if len(body) > limit:
        raise InvalidMapError(
            f"{name}: more than {limit} bytes after 'map', too many for {height} rows "
            f"of {width} cells"
        )
    rows = [row.rstrip(b"\r") for row in body.split(b"\n")]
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
        The file, or a text or binary file object read from its current position,
        as for :func:`read_movingai_map`.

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
        If there is no such file.

    Examples
    --------
    >>> from io import StringIO
    >>> text = "version 1\\n0\\tarena.map\\t49\\t49\\t19\\t26\\t19\\t29\\t3.00000000\\n"
    >>> [scenario] = read_movingai_scen(StringIO(text))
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


def check_scenarios(
    scenarios: list[Scenario],
    map_name: str,
    width: int,
    height: int,
    *,
    source: str = "the scenarios",
) -> None:
    """Refuse scenarios written for another map: each names its map file and gives its
    size, which must be ``map_name`` (compared without folders, ignoring case) and
    ``width`` x ``height``.

    Raises
    ------
    caplan.InvalidMapError
        For the first scenario that does not match, naming both maps.

    Examples
    --------
    >>> s = Scenario(0, "maps/arena.map", 49, 49, (1, 1), (2, 2), 1.0)
    >>> check_scenarios([s], "arena.map", 49, 49)
    >>> check_scenarios([s], "den312d.map", 65, 81, source="arena.scen")
    Traceback (most recent call last):
    ...
    caplan.InvalidMapError: arena.scen is for arena.map (49 x 49), not den312d.map (65 x 81)
    """
    wanted = os.path.basename(map_name.replace("\\", "/")).lower()
    for scenario in scenarios:
        named = os.path.basename(scenario.map_name.replace("\\", "/"))
        if named.lower() != wanted or (scenario.width, scenario.height) != (width, height):
            raise InvalidMapError(
                f"{source} is for {named} ({scenario.width} x {scenario.height}), "
                f"not {os.path.basename(map_name)} ({width} x {height})"
            )


def read_movingai(source: str, options: ReadOptions) -> MapData:
    """Read a ``.map`` file as a map (see :func:`caplan.load_map`)."""
    grid = read_movingai_map(source, max_cells=options.max_cells)
    return MapData(grid, source=source, format="movingai")


@contextmanager
def _binary_stream(path: PathOrFile) -> Iterator[tuple[IO[bytes], str]]:
    """A binary stream of a path or file object, and a name for messages."""
    if hasattr(path, "read"):
        name = str(getattr(path, "name", "<stream>"))
        if isinstance(path.read(0), str):  # type: ignore[union-attr]
            yield BytesIO(path.read().encode("utf-8")), name  # type: ignore[union-attr]
        else:
            yield path, name  # type: ignore[misc]
        return
    try:
        file_name = os.fspath(path)  # type: ignore[arg-type]
    except TypeError:
        raise TypeError(
            f"expected a path (str or os.PathLike) or a file object, got {type(path).__name__}"
        ) from None
    with open(file_name, "rb") as file:
        yield file, os.fsdecode(file_name)


def _read_bytes(path: PathOrFile) -> tuple[bytes, str]:
    """Return the content of a path or file object and a name for messages."""
    with _binary_stream(path) as (stream, name):
        return bytes(stream.read()), name


def _read_header(stream: IO[bytes], name: str) -> tuple[dict[str, int], int]:
    """Read the header up to its ``map`` line; return it and the first row's line number."""
    header: dict[str, int] = {}
    line_number = 0
    blank = True
    while raw_line := stream.readline(_HEADER_LINE_LIMIT):
        line_number += 1
        line = raw_line.removesuffix(b"\n").rstrip(b"\r")
        blank = blank and not line.strip()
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
            return header, line_number + 1
        _header_entry(header, keyword, words, line, line_number, name)
    if blank:
        raise InvalidMapError(f"{name}: empty file, expected a Moving AI header 'type octile'")
    raise InvalidMapError(
        f"{name}: header ends without the line 'map' (expected {_next_expected(header)})"
    )


def _header_entry(
    header: dict[str, int],
    keyword: str,
    words: list[str],
    line: bytes,
    line_number: int,
    name: str,
) -> None:
    """Check one ``keyword value`` line of the header and add it to ``header``."""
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
        return
    if not value.isdigit() or int(value) <= 0:
        raise InvalidMapError(
            f"{name}: line {line_number}: {keyword} must be a positive integer, got {value!r}"
        )
    header[keyword] = int(value)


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
