"""The cell limit of ``caplan.load_map``: checked from each format's header or file size
before anything is decoded, one line naming the limit, for every format."""

from __future__ import annotations

import re
import struct
import warnings
import zlib
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

import caplan
from caplan.io import DEFAULT_MAX_CELLS, load_map, read_movingai_map


def png_chunk(kind: bytes, data: bytes) -> bytes:
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))


def header_only_png(path: Path, width: int, height: int) -> Path:
    """A PNG whose header says ``width`` x ``height`` 8-bit grey pixels, with (almost)
    no pixel data: pillow opens it without decoding anything."""
    header = struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0)
    content = (
        b"\x89PNG\r\n\x1a\n"
        + png_chunk(b"IHDR", header)
        + png_chunk(b"IDAT", zlib.compress(b"\x00" * 4))
        + png_chunk(b"IEND", b"")
    )
    path.write_bytes(content)
    return path


def limit_error(path: Path, **options: object) -> str:
    """Load a map that must be refused; check the message is one line, and return it."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # pillow's bomb warning must not fire either
        with pytest.raises(caplan.InvalidMapError) as caught:
            load_map(path, **options)
    message = str(caught.value)
    assert "\n" not in message
    return message


def over_limit(source: Path, width: int, height: int, limit: int) -> str:
    return (
        f"{source}: {width} x {height} = {width * height} cells is over the limit "
        f"of {limit} (--max-cells)"
    )


class TestImages:
    def test_bomb_png_is_refused_from_its_header(self, tmp_path):
        path = header_only_png(tmp_path / "bomb.png", 30000, 30000)
        assert path.stat().st_size < 100
        assert limit_error(path) == over_limit(path, 30000, 30000, DEFAULT_MAX_CELLS)

    def test_bomb_png_with_a_large_limit_is_unreadable_not_a_bomb(self, tmp_path):
        path = header_only_png(tmp_path / "bomb.png", 30000, 30000)
        message = limit_error(path, max_cells=10**9)
        assert message.startswith(f"{path}: unreadable image")

    @pytest.mark.parametrize("pixels", [100_000_000, 150_000_000])
    def test_pillow_warning_range_is_silent(self, tmp_path, pixels):
        # Between 89 M and 179 M pixels pillow warns, twice, unless its check is off.
        path = header_only_png(tmp_path / "big.png", pixels // 10_000, 10_000)
        assert limit_error(path) == over_limit(path, pixels // 10_000, 10_000, DEFAULT_MAX_CELLS)
        assert "unreadable image" in limit_error(path, max_cells=pixels)

    def test_bomb_through_a_ros_yaml(self, tmp_path):
        image = header_only_png(tmp_path / "bomb.png", 30000, 30000)
        path = tmp_path / "map.yaml"
        path.write_text("image: bomb.png\nresolution: 0.05\n")
        assert limit_error(path) == over_limit(image, 30000, 30000, DEFAULT_MAX_CELLS)
        assert limit_error(path, max_cells=10**9).startswith(f"{image}: unreadable image")

    def test_pillow_setting_is_restored(self, tmp_path):
        before = Image.MAX_IMAGE_PIXELS
        assert before is not None  # pillow's default guard is on for other code
        limit_error(header_only_png(tmp_path / "bomb.png", 30000, 30000))
        assert before == Image.MAX_IMAGE_PIXELS
        path = tmp_path / "small.png"
        Image.fromarray(np.zeros((2, 2), np.uint8), "L").save(path)
        load_map(path)
        assert before == Image.MAX_IMAGE_PIXELS

    def test_a_map_at_the_limit_loads(self, tmp_path):
        path = tmp_path / "grey.png"
        Image.fromarray(np.full((10, 10), 254, np.uint8), "L").save(path)
        assert load_map(path, max_cells=100).grid.shape == (10, 10)
        assert limit_error(path, max_cells=99) == over_limit(path, 10, 10, 99)


class TestMovingAi:
    def test_header_is_checked_before_the_rows(self, tmp_path):
        path = tmp_path / "huge.map"
        path.write_text("type octile\nheight 30000\nwidth 30000\nmap\n")
        assert limit_error(path) == over_limit(path, 30000, 30000, DEFAULT_MAX_CELLS)
        path.write_text("type octile\nheight 20\nwidth 30\nmap\n")
        with pytest.raises(caplan.InvalidMapError, match=re.escape(over_limit(path, 30, 20, 599))):
            read_movingai_map(path, max_cells=599)

    def test_more_data_than_the_header_allows(self, tmp_path):
        path = tmp_path / "long.map"
        path.write_bytes(b"type octile\nheight 1\nwidth 2\nmap\n" + b"..\n" * 100_000)
        message = limit_error(path)
        assert "too many for 1 rows of 2 cells" in message

    def test_a_map_at_the_limit_loads(self, tmp_path):
        path = tmp_path / "room.map"
        path.write_text("type octile\nheight 2\nwidth 3\nmap\n...\n...\n")
        assert load_map(path, max_cells=6).grid.shape == (2, 3)
        assert limit_error(path, max_cells=5) == over_limit(path, 3, 2, 5)


class TestAscii:
    def test_rows_are_checked_before_the_grid(self, tmp_path):
        path = tmp_path / "room.txt"
        path.write_text(("." * 10 + "\n") * 10)
        assert load_map(path, max_cells=100).grid.shape == (10, 10)
        assert limit_error(path, max_cells=99) == over_limit(path, 10, 10, 99)

    def test_file_size_is_checked_before_reading(self, tmp_path):
        path = tmp_path / "huge.txt"
        with path.open("wb") as file:
            file.truncate(3 * 1000 + 64 * 1024 + 1)  # sparse: nothing is written
        message = limit_error(path, max_cells=1000)
        assert message == (
            f"{path}: {path.stat().st_size} bytes is more than a map of at most 1000 cells "
            "takes (--max-cells)"
        )
