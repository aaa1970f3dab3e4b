"""Moving AI readers: handcrafted files, every error, and the real benchmark files."""

from __future__ import annotations

import dataclasses
import io
import math
from pathlib import Path

import numpy as np
import pytest

from caplan.errors import CaplanError, InvalidMapError
from caplan.io import MOVINGAI_CODES, Scenario, read_movingai_map, read_movingai_scen

TINY_MAP = "type octile\nheight 3\nwidth 4\nmap\n.@T.\nGSWO\n....\n"
TINY_GRID = np.array([[0, 2, 2, 0], [0, 0, 2, 2], [0, 0, 0, 0]], dtype=np.uint8)

TINY_SCEN = (
    "version 1\n"
    "0\ttiny.map\t4\t3\t0\t0\t3\t2\t3.82842712\n"
    "1\ttiny.map\t4\t3\t3\t0\t0\t2\t5.00000000\n"
)


def write(tmp_path: Path, name: str, content: str | bytes) -> Path:
    path = tmp_path / name
    path.write_bytes(content.encode() if isinstance(content, str) else content)
    return path


def map_error(tmp_path: Path, content: str | bytes, name: str = "bad.map") -> str:
    """Read a malformed map and return the message of the InvalidMapError."""
    path = write(tmp_path, name, content)
    with pytest.raises(InvalidMapError) as caught:
        read_movingai_map(path)
    message = str(caught.value)
    assert name in message
    assert "\n" not in message
    return message


def scen_error(tmp_path: Path, content: str | bytes, name: str = "bad.map.scen") -> str:
    """Read a malformed scenario file and return the message of the InvalidMapError."""
    path = write(tmp_path, name, content)
    with pytest.raises(InvalidMapError) as caught:
        read_movingai_scen(path)
    message = str(caught.value)
    assert name in message
    assert "\n" not in message
    return message


# --- .map: well-formed input --------------------------------------------------------------


def test_map_codes_and_layout(tmp_path: Path) -> None:
    grid = read_movingai_map(write(tmp_path, "tiny.map", TINY_MAP))
    assert grid.dtype == np.uint8
    assert grid.shape == (3, 4)  # [y, x]: height rows of width cells
    assert grid.flags.c_contiguous
    assert grid.flags.writeable
    np.testing.assert_array_equal(grid, TINY_GRID)


@pytest.mark.parametrize(
    ("character", "code"),
    [(".", 0), ("G", 0), ("S", 0), ("@", 2), ("O", 2), ("T", 2), ("W", 2)],
)
def test_map_each_character(tmp_path: Path, character: str, code: int) -> None:
    content = f"type octile\nheight 1\nwidth 3\nmap\n.{character}.\n"
    grid = read_movingai_map(write(tmp_path, "one.map", content))
    np.testing.assert_array_equal(grid, np.array([[0, code, 0]], dtype=np.uint8))


def test_map_one_cell(tmp_path: Path) -> None:
    grid = read_movingai_map(
        write(tmp_path, "cell.map", "type octile\nheight 1\nwidth 1\nmap\n.\n")
    )
    np.testing.assert_array_equal(grid, np.zeros((1, 1), np.uint8))


def test_map_x_is_column_y_is_row(tmp_path: Path) -> None:
    content = "type octile\nheight 2\nwidth 3\nmap\n...\n..@\n"
    grid = read_movingai_map(write(tmp_path, "corner.map", content))
    x, y = 2, 1
    assert grid[y, x] == 2
    assert int(grid.sum()) == 2


@pytest.mark.parametrize(
    "content",
    [
        TINY_MAP.replace("\n", "\r\n"),
        TINY_MAP.replace("\n", "\r\n")[:-2],  # last row without CR and LF (street maps)
        TINY_MAP.replace("\n", "\r\n")[:-1],  # last row with a lone CR
        TINY_MAP[:-1],  # last row without LF
        TINY_MAP + "\n\n",
        TINY_MAP + "\n  \n\t\n",
        TINY_MAP.replace("\n", "\r\n") + "\r\n\r\n",
    ],
    ids=["crlf", "crlf-last-row-bare", "crlf-last-row-cr", "lf-last-row-bare", "blank-lines",
         "whitespace-lines", "crlf-blank-lines"],
)  # fmt: skip
def test_map_line_endings_and_trailing_lines(tmp_path: Path, content: str) -> None:
    grid = read_movingai_map(write(tmp_path, "tiny.map", content))
    np.testing.assert_array_equal(grid, TINY_GRID)


@pytest.mark.parametrize(
    "header",
    [
        "type octile\nheight 3\nwidth 4\nmap\n",
        "type octile\nwidth 4\nheight 3\nmap\n",
        "TYPE Octile\nHEIGHT 3\nWIDTH 4\nMAP\n",
        "type  octile \nheight\t3\nwidth 4  \nmap \n",
    ],
    ids=["file-order", "width-first", "upper-case", "extra-spaces"],
)
def test_map_header_forms(tmp_path: Path, header: str) -> None:
    grid = read_movingai_map(write(tmp_path, "tiny.map", header + ".@T.\nGSWO\n....\n"))
    np.testing.assert_array_equal(grid, TINY_GRID)


def test_map_path_kinds(tmp_path: Path) -> None:
    path = write(tmp_path, "tiny.map", TINY_MAP)
    for source in (path, str(path)):
        np.testing.assert_array_equal(read_movingai_map(source), TINY_GRID)
    np.testing.assert_array_equal(read_movingai_map(io.StringIO(TINY_MAP)), TINY_GRID)
    np.testing.assert_array_equal(read_movingai_map(io.BytesIO(TINY_MAP.encode())), TINY_GRID)
    with path.open("rb") as binary:
        np.testing.assert_array_equal(read_movingai_map(binary), TINY_GRID)
    with path.open(encoding="ascii") as text:
        np.testing.assert_array_equal(read_movingai_map(text), TINY_GRID)


def test_map_large_is_vectorised(tmp_path: Path) -> None:
    rng = np.random.default_rng(7)
    characters = np.array(list(".GS@OTW"))
    cells = rng.integers(0, len(characters), size=(300, 200))
    rows = "\n".join("".join(row) for row in characters[cells])
    grid = read_movingai_map(
        write(tmp_path, "big.map", f"type octile\nheight 300\nwidth 200\nmap\n{rows}\n")
    )
    np.testing.assert_array_equal(grid, np.where(cells < 3, 0, 2).astype(np.uint8))


# --- .map: every error --------------------------------------------------------------------


def test_map_missing_file_stays_file_not_found(tmp_path: Path) -> None:
    with pytest.raises(FileNotFoundError):
        read_movingai_map(tmp_path / "absent.map")
    with pytest.raises(FileNotFoundError):
        read_movingai_map(str(tmp_path / "absent.map"))


def test_map_error_classes(tmp_path: Path) -> None:
    path = write(tmp_path, "bad.map", "")
    with pytest.raises(InvalidMapError) as caught:
        read_movingai_map(path)
    assert isinstance(caught.value, CaplanError)
    assert isinstance(caught.value, ValueError)


def test_map_not_a_path() -> None:
    with pytest.raises(TypeError):
        read_movingai_map(42)  # type: ignore[arg-type]


@pytest.mark.parametrize(
    ("content", "expected"),
    [
        ("", "empty"),
        ("\n\n", "empty"),
        ("height 3\nwidth 4\nmap\n....\n....\n....\n", "'type'"),
        ("type octile\nwidth 4\nmap\n....\n....\n....\n", "'height'"),
        ("type octile\nheight 3\nmap\n....\n....\n....\n", "'width'"),
        ("type octile\nheight 3\nwidth 4\n....\n....\n....\n", "header line"),
        ("type octile\nheight 3\nwidth 4\n", "'map'"),
        ("type tile\nheight 3\nwidth 4\nmap\n....\n....\n....\n", "'tile'"),
        ("type octile\nheight three\nwidth 4\nmap\n....\n....\n....\n", "'three'"),
        ("type octile\nheight 0\nwidth 4\nmap\n", "height"),
        ("type octile\nheight -3\nwidth 4\nmap\n", "'-3'"),
        ("type octile\nheight 3\nwidth 4.0\nmap\n....\n....\n....\n", "'4.0'"),
        ("type octile\nheight 3 4\nwidth 4\nmap\n....\n....\n....\n", "line 2"),
        ("type octile\ndepth 3\nheight 3\nwidth 4\nmap\n....\n....\n....\n", "'depth 3'"),
        ("type octile\nheight 3\nheight 3\nwidth 4\nmap\n....\n....\n....\n", "duplicate"),
        ("map\n....\n", "'type'"),
        (b"type octile\nheight 3\xff\nwidth 4\nmap\n....\n....\n....\n", "line 2"),
    ],
    ids=["empty", "only-blank-lines", "no-type", "no-height", "no-width", "no-map-line",
         "header-only", "bad-type", "height-not-number", "height-zero", "height-negative",
         "width-float", "height-two-values", "unknown-keyword", "duplicate-keyword",
         "map-first", "non-ascii-header"],
)  # fmt: skip
def test_map_bad_header(tmp_path: Path, content: str | bytes, expected: str) -> None:
    assert expected in map_error(tmp_path, content)


HEADER = "type octile\nheight 3\nwidth 4\nmap\n"


@pytest.mark.parametrize(
    ("rows", "expected"),
    [
        ("....\n....\n", "found 2"),
        ("", "found 0"),
        ("....\n....\n....\n....\n", "found 4"),
        ("....\n...\n....\n", "row 1"),
        ("....\n....\n.....\n", "row 2"),
        ("....\n\n....\n....\n", "row 1"),
        ("....\r\n.... \r\n....\r\n", "row 1"),
    ],
    ids=["too-few-rows", "no-rows", "too-many-rows", "short-row", "long-row", "blank-row",
         "trailing-space"],
)  # fmt: skip
def test_map_bad_rows(tmp_path: Path, rows: str, expected: str) -> None:
    assert expected in map_error(tmp_path, HEADER + rows)


def test_map_row_length_message(tmp_path: Path) -> None:
    message = map_error(tmp_path, HEADER + "....\n...\n....\n")
    assert "row 1" in message
    assert "line 6" in message
    assert "3 characters" in message
    assert "expected 4" in message


@pytest.mark.parametrize(
    ("rows", "character", "row", "column"),
    [
        ("....\n..X.\n....\n", "'X'", 1, 2),
        ("x...\n....\n....\n", "'x'", 0, 0),
        ("....\n....\n...#\n", "'#'", 2, 3),
        ("....\n.\t..\n....\n", "tab", 1, 1),
        ("....\n....\n. ..\n", "space", 2, 1),
        ("..0.\n..1.\n....\n", "'0'", 0, 2),
    ],
)
def test_map_unknown_character(
    tmp_path: Path, rows: str, character: str, row: int, column: int
) -> None:
    message = map_error(tmp_path, HEADER + rows)
    assert character in message
    assert f"row {row}, column {column}" in message
    assert f"line {5 + row}" in message


def test_map_unknown_character_first_in_reading_order(tmp_path: Path) -> None:
    message = map_error(tmp_path, HEADER + "....\n..?.\nZ...\n")
    assert "'?'" in message
    assert "row 1, column 2" in message


def test_map_non_ascii_byte(tmp_path: Path) -> None:
    message = map_error(tmp_path, HEADER.encode() + b"....\n.\xb7..\n....\n")
    assert "0xb7" in message
    assert "row 1, column 1" in message


def test_map_error_names_stream() -> None:
    with pytest.raises(InvalidMapError, match="stream"):
        read_movingai_map(io.StringIO("type octile\n"))


# --- .scen: well-formed input -------------------------------------------------------------


def test_scen_fields(tmp_path: Path) -> None:
    scenarios = read_movingai_scen(write(tmp_path, "tiny.map.scen", TINY_SCEN))
    assert scenarios == [
        Scenario(0, "tiny.map", 4, 3, (0, 0), (3, 2), 3.82842712),
        Scenario(1, "tiny.map", 4, 3, (3, 0), (0, 2), 5.0),
    ]
    first = scenarios[0]
    assert type(first.bucket) is int
    assert type(first.width) is int
    assert type(first.height) is int
    assert type(first.optimal_length) is float
    assert all(type(value) is int for value in (*first.start, *first.goal))
    assert first.start == (0, 0)  # (x, y) exactly as the file's columns


def test_scen_is_frozen_and_hashable() -> None:
    scenario = Scenario(0, "a.map", 2, 2, (0, 0), (1, 1), math.sqrt(2))
    with pytest.raises(dataclasses.FrozenInstanceError):
        scenario.bucket = 1  # type: ignore[misc]
    assert hash(scenario) == hash(Scenario(0, "a.map", 2, 2, (0, 0), (1, 1), math.sqrt(2)))
    assert [field.name for field in dataclasses.fields(Scenario)] == [
        "bucket", "map_name", "width", "height", "start", "goal", "optimal_length"
    ]  # fmt: skip


@pytest.mark.parametrize(
    "content",
    [
        TINY_SCEN,
        TINY_SCEN.replace("\n", "\r\n"),
        TINY_SCEN.replace("\n", "\r\n")[:-2],
        TINY_SCEN.removeprefix("version 1\n"),
        TINY_SCEN.replace("version 1", "version 1.0"),
        TINY_SCEN + "\n\n",
        TINY_SCEN.replace("\n", "\r\n") + "\r\n",
    ],
    ids=["lf", "crlf", "crlf-no-final-newline", "no-version", "version-1.0", "blank-lines",
         "crlf-blank-line"],
)  # fmt: skip
def test_scen_forms(tmp_path: Path, content: str) -> None:
    scenarios = read_movingai_scen(write(tmp_path, "tiny.map.scen", content))
    assert [(s.start, s.goal) for s in scenarios] == [((0, 0), (3, 2)), ((3, 0), (0, 2))]


def test_scen_empty(tmp_path: Path) -> None:
    assert read_movingai_scen(write(tmp_path, "empty.map.scen", "")) == []
    assert read_movingai_scen(write(tmp_path, "header.map.scen", "version 1\n")) == []


def test_scen_map_name_with_space(tmp_path: Path) -> None:
    content = "version 1\n3\tmy map.map\t10\t10\t1\t2\t3\t4\t2.82842712\n"
    [scenario] = read_movingai_scen(write(tmp_path, "space.map.scen", content))
    assert scenario.map_name == "my map.map"
    assert scenario.bucket == 3
    assert scenario.start == (1, 2)
    assert scenario.goal == (3, 4)


def test_scen_path_kinds(tmp_path: Path) -> None:
    path = write(tmp_path, "tiny.map.scen", TINY_SCEN)
    expected = read_movingai_scen(path)
    assert read_movingai_scen(str(path)) == expected
    assert read_movingai_scen(io.StringIO(TINY_SCEN)) == expected
    assert read_movingai_scen(io.BytesIO(TINY_SCEN.encode())) == expected


# --- .scen: every error -------------------------------------------------------------------


def test_scen_missing_file_stays_file_not_found(tmp_path: Path) -> None:
    with pytest.raises(FileNotFoundError):
        read_movingai_scen(tmp_path / "absent.map.scen")


LINE = "0\ttiny.map\t4\t3\t0\t0\t3\t2\t3.82842712"


@pytest.mark.parametrize(
    ("line", "expected"),
    [
        ("0\ttiny.map\t4\t3\t0\t0\t3\t2", "found 8"),
        (LINE + "\t7", "found 10"),
        ("x" + LINE[1:], "bucket"),
        (LINE.replace("\t4\t", "\tfour\t", 1), "width"),
        (LINE.replace("\t3\t0\t", "\t3\t-1\t", 1), "start x"),
        (LINE.replace("\t3\t2\t", "\t3\t2.5\t", 1), "goal y"),
        (LINE.replace("3.82842712", "long"), "optimal length"),
        (LINE.replace("3.82842712", "nan"), "optimal length"),
        (LINE.replace("3.82842712", "inf"), "optimal length"),
        (LINE.replace("3.82842712", "-1.0"), "optimal length"),
        (LINE.replace("\t3\t2\t", "\t4\t2\t", 1), "outside"),
        (LINE.replace("\t0\t0\t", "\t0\t3\t", 1), "outside"),
        (LINE.replace("\t4\t3\t", "\t0\t3\t", 1), "size"),
        (LINE.replace("tiny.map", ""), "map name"),
        ("version 1", "found 2"),
    ],
    ids=["too-few-fields", "too-many-fields", "bucket-not-int", "width-not-int",
         "negative-start", "goal-float", "length-word", "length-nan", "length-inf",
         "length-negative", "goal-outside", "start-outside", "zero-width", "empty-map-name",
         "second-version-line"],
)  # fmt: skip
def test_scen_bad_line(tmp_path: Path, line: str, expected: str) -> None:
    message = scen_error(tmp_path, f"version 1\n{LINE}\n\n{line}\n{LINE}\n")
    assert "line 4" in message
    assert expected in message


@pytest.mark.parametrize("header", ["version 2", "version", "version 1 2", "Version one"])
def test_scen_bad_version(tmp_path: Path, header: str) -> None:
    message = scen_error(tmp_path, f"{header}\n{LINE}\n")
    assert "line 1" in message
    assert "version" in message


def test_scen_bad_line_with_crlf(tmp_path: Path) -> None:
    content = f"version 1\r\n{LINE}\r\n{LINE[:-3]}\tx\r\n"
    assert "line 3" in scen_error(tmp_path, content)


def test_scen_not_utf8(tmp_path: Path) -> None:
    content = f"version 1\n{LINE}\n".encode() + b"0\t\xff.map\t4\t3\t0\t0\t3\t2\t1.0\n"
    message = scen_error(tmp_path, content)
    assert "line 3" in message


def test_scen_error_classes(tmp_path: Path) -> None:
    with pytest.raises(InvalidMapError) as caught:
        read_movingai_scen(write(tmp_path, "bad.map.scen", "version 1\nnonsense\n"))
    assert isinstance(caught.value, CaplanError)
    assert isinstance(caught.value, ValueError)


# --- the real Moving AI files (sizes and counts from the data's SOURCES.md) ---------------

#: file: (width, height, scenarios) as listed in SOURCES.md, for every map of the full set.
MOVINGAI_FILES = {
    "bg512/AR0011SR.map": (512, 512, 2180),
    "dao/arena.map": (49, 49, 130),
    "dao/brc202d.map": (530, 481, 2550),
    "dao/den312d.map": (65, 81, 290),
    "dao/den520d.map": (256, 257, 870),
    "dao/lak303d.map": (194, 194, 1040),
    "maze/maze512-1-0.map": (512, 512, 12120),
    "maze/maze512-32-0.map": (512, 512, 6170),
    "random/random512-10-0.map": (512, 512, 1780),
    "random/random512-40-0.map": (512, 512, 3170),
    "room/32room_000.map": (512, 512, 2130),
    "room/8room_000.map": (512, 512, 2140),
    "sc1/AcrosstheCape.map": (768, 768, 3150),
    "street/Berlin_0_256.map": (256, 256, 930),
    "street/Berlin_1_1024.map": (1024, 1024, 3920),
    "wc3maps512/dustwallowkeys.map": (512, 512, 1690),
    "wc3maps512/plaguelands.map": (512, 512, 1600),
}


def name_of(map_path: Path) -> str:
    """The map's name as SOURCES.md lists it: family/file."""
    return f"{map_path.parent.name}/{map_path.name}"


def grid_characters(map_path: Path, shape: tuple[int, int]) -> np.ndarray:
    """The raw grid characters of a Moving AI file (its header has four lines)."""
    rows = [row.rstrip(b"\r") for row in map_path.read_bytes().split(b"\n")[4:] if row.strip()]
    return np.frombuffer(b"".join(rows), dtype=np.uint8).reshape(shape)


def test_real_files(movingai_map: Path) -> None:
    assert name_of(movingai_map) in MOVINGAI_FILES, f"{movingai_map} is not in SOURCES.md"
    width, height, count = MOVINGAI_FILES[name_of(movingai_map)]
    grid = read_movingai_map(movingai_map)
    assert grid.shape == (height, width)
    assert grid.dtype == np.uint8
    assert set(np.unique(grid).tolist()) <= {0, 2}

    raw = movingai_map.read_bytes()
    body = raw.split(b"map", 1)[1]
    passable = sum(body.count(character) for character in (b".", b"G", b"S"))
    assert int(np.count_nonzero(grid == 0)) == passable

    scenarios = read_movingai_scen(movingai_map.with_name(movingai_map.name + ".scen"))
    assert len(scenarios) == count
    assert {scenario.map_name for scenario in scenarios} == {movingai_map.name}
    assert {(scenario.width, scenario.height) for scenario in scenarios} == {(width, height)}
    starts = np.array([scenario.start for scenario in scenarios])
    goals = np.array([scenario.goal for scenario in scenarios])
    assert (grid[starts[:, 1], starts[:, 0]] == 0).all(), "a start lies on a blocked cell"
    assert (grid[goals[:, 1], goals[:, 0]] == 0).all(), "a goal lies on a blocked cell"
    assert all(scenario.optimal_length >= 0 for scenario in scenarios)
    buckets = [scenario.bucket for scenario in scenarios]
    assert buckets == sorted(buckets)


def test_real_line_endings(movingai_map: Path, tmp_path: Path) -> None:
    """Street maps are CRLF files whose last row has no CR (SOURCES.md), the others LF;
    both read the same as the file with LF line ends."""
    raw = movingai_map.read_bytes()
    street = movingai_map.parent.name == "street"
    assert (b"\r\n" in raw) == street
    if street:
        assert not raw.endswith(b"\r\n")
    converted = write(tmp_path, "lf.map", raw.replace(b"\r\n", b"\n") + b"\n")
    np.testing.assert_array_equal(read_movingai_map(movingai_map), read_movingai_map(converted))


def test_real_terrain(movingai_map: Path) -> None:
    """The maps hold `.` with `@` or `T`; only the wc3maps512 maps hold `S` and `W`, and
    no map `G` or `O` (SOURCES.md); each becomes its code."""
    grid = read_movingai_map(movingai_map)
    characters = grid_characters(movingai_map, grid.shape)
    present = {chr(value) for value in np.unique(characters)}
    assert "." in present and present & {"@", "T"}
    assert present <= {".", "@", "T", "S", "W"}
    assert ({"S", "W"} <= present) == (movingai_map.parent.name == "wc3maps512")
    for character in present:
        cells = characters == ord(character)
        assert (grid[cells] == MOVINGAI_CODES[character]).all(), character
