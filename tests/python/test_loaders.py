"""``caplan.load_map``: palette and greyscale images, ROS map_server maps, ASCII maps,
the walls option, the reader table and the errors."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PIL import Image, PngImagePlugin

import caplan
from caplan.io import PALETTE, load_map
from caplan.io.loader import READERS
from caplan.io.mapdata import MapData

MAPS = Path(__file__).resolve().parents[2] / "maps"


def save_rgb(path: Path, pixels: np.ndarray, **info: str) -> Path:
    text = PngImagePlugin.PngInfo()
    for key, value in info.items():
        text.add_text(key, value)
    Image.fromarray(pixels.astype(np.uint8), "RGB").save(path, pnginfo=text)
    return path


class TestPalette:
    def test_classes_start_goal_and_cell_size(self, tmp_path):
        pixels = np.full((3, 4, 3), 255)
        pixels[0, 0] = PALETTE["wall"]
        pixels[1, 1] = PALETTE["obstacle"]
        pixels[2, 0] = PALETTE["start"]
        pixels[0, 3] = PALETTE["goal"]
        data = load_map(save_rgb(tmp_path / "m.png", pixels, cell_size="0.07"))
        assert data.grid.tolist() == [[1, 0, 0, 0], [0, 2, 0, 0], [0, 0, 0, 0]]
        assert (data.start, data.goal, data.cell_size) == ((0, 2), (3, 0), 0.07)
        assert data.format == "palette"

    def test_near_colours_are_classified_to_the_nearest(self, tmp_path):
        pixels = np.full((2, 3, 3), 250)
        pixels[0, 0] = (20, 140, 25)  # a slightly off green is still a wall
        pixels[1, 2] = (30, 30, 30)  # dark grey is an obstacle
        data = load_map(save_rgb(tmp_path / "m.png", pixels))
        assert data.grid.tolist() == [[1, 0, 0], [0, 0, 2]]

    def test_far_colours_are_an_error_naming_pixels(self, tmp_path):
        pixels = np.full((2, 3, 3), 255)
        pixels[1, 2] = (255, 0, 0)
        pixels[0, 1] = (128, 128, 200)
        with pytest.raises(caplan.InvalidMapError, match=r"2 pixel\(s\).*\(1, 0\).*\(2, 1\)"):
            load_map(save_rgb(tmp_path / "m.png", pixels))

    def test_two_goals_are_an_error(self, tmp_path):
        pixels = np.full((2, 3, 3), 255)
        pixels[0, 0] = pixels[1, 1] = PALETTE["goal"]
        with pytest.raises(caplan.InvalidMapError, match="2 goal pixels"):
            load_map(save_rgb(tmp_path / "m.png", pixels))

    def test_transparent_pixels_are_free(self, tmp_path):
        pixels = np.zeros((2, 2, 4), np.uint8)
        pixels[0, 0] = (0, 0, 0, 255)
        path = tmp_path / "alpha.png"
        Image.fromarray(pixels, "RGBA").save(path)
        assert load_map(path).grid.tolist() == [[2, 0], [0, 0]]

    def test_bmp_files_load_too(self, tmp_path):
        pixels = np.full((2, 2, 3), 255, np.uint8)
        pixels[1, 1] = PALETTE["obstacle"]
        path = tmp_path / "m.bmp"
        Image.fromarray(pixels, "RGB").save(path)
        assert load_map(path).grid.tolist() == [[0, 0], [0, 2]]

    def test_bad_cell_size(self, tmp_path):
        pixels = np.full((2, 2, 3), 255)
        with pytest.raises(caplan.InvalidMapError, match="cell_size"):
            load_map(save_rgb(tmp_path / "m.png", pixels, cell_size="-1"))


class TestGreyscale:
    def test_map_server_thresholds(self, tmp_path):
        levels = np.array([[0, 80, 100, 205, 210, 254]], np.uint8)
        path = tmp_path / "grey.png"
        Image.fromarray(levels, "L").save(path)
        # p = (255 - v) / 255: occupied above 0.65, free below 0.196, unknown between.
        assert load_map(path, walls="none").grid.tolist() == [[2, 2, 2, 2, 0, 0]]
        assert load_map(path, walls="none", unknown="free").grid.tolist() == [[2, 2, 0, 0, 0, 0]]
        assert load_map(path).format == "greyscale"

    def test_dark_16_bit_png_is_occupied(self, tmp_path):
        path = tmp_path / "dark.png"
        Image.fromarray(np.full((2, 3), 1000, np.uint16)).save(path)
        with Image.open(path) as image:
            assert image.mode in ("I;16", "I")  # pillow's 16-bit grey, by version
        data = load_map(path, walls="none")
        assert data.format == "greyscale"
        assert (data.grid == 2).all()  # 1000 / 65535 is nearly black

    def test_dark_16_bit_pgm_is_occupied(self, tmp_path):
        path = tmp_path / "dark.pgm"
        Image.fromarray(np.full((2, 3), 1000, np.uint16)).save(path)
        assert (load_map(path, walls="none").grid == 2).all()
        # A light 16-bit level above 255 is free.
        Image.fromarray(np.full((2, 3), 65000, np.uint16)).save(path)
        assert (load_map(path, walls="none").grid == 0).all()

    def test_16_bit_pgm_with_another_maximum_value(self, tmp_path):
        # Pillow rescales a PGM's levels to 0..65535: 1000 of 1023 is light.
        path = tmp_path / "ten_bits.pgm"
        levels = np.array([[0, 1000, 1023]], ">u2")
        path.write_bytes(b"P5\n3 1\n1023\n" + levels.tobytes())
        assert load_map(path, walls="none").grid.tolist() == [[2, 0, 0]]

    def test_8_bit_levels_unchanged(self, tmp_path):
        path = tmp_path / "dark.png"
        Image.fromarray(np.array([[3, 100, 250]], np.uint8), "L").save(path)
        assert load_map(path, walls="none").grid.tolist() == [[2, 2, 0]]
        pgm = tmp_path / "dark.pgm"
        Image.fromarray(np.array([[3, 100, 250]], np.uint8), "L").save(pgm)
        assert load_map(pgm, walls="none").grid.tolist() == [[2, 2, 0]]

    def test_float_tiff_is_fractions_clipped(self, tmp_path):
        path = tmp_path / "float.tif"
        shades = np.array([[0.0, 0.5, 1.5, -1.0, 0.9, 0.1]], np.float32)
        Image.fromarray(shades, "F").save(path)
        # p = 1 - shade, shades clipped to [0, 1]: 0 and -1 black, 1.5 white.
        assert load_map(path, walls="none").grid.tolist() == [[2, 2, 0, 2, 0, 2]]
        assert load_map(path, walls="none", unknown="free").grid.tolist() == [[2, 0, 0, 2, 0, 2]]

    def test_32_bit_integer_image_is_refused(self, tmp_path):
        path = tmp_path / "deep.tif"
        Image.fromarray(np.full((2, 2), 7, np.int32)).save(path)
        with pytest.raises(caplan.InvalidMapError, match=r"deep\.tif: a 32-bit integer") as caught:
            load_map(path)
        assert "\n" not in str(caught.value)

    def test_dark_16_bit_ros_image_is_occupied(self, tmp_path):
        Image.fromarray(np.array([[1000, 65000]], np.uint16)).save(tmp_path / "deep.pgm")
        path = tmp_path / "deep.yaml"
        path.write_text("image: deep.pgm\nresolution: 0.1\n")
        assert load_map(path, walls="none").grid.tolist() == [[2, 0]]


def write_ros(folder: Path, levels: np.ndarray, yaml: str) -> Path:
    Image.fromarray(levels.astype(np.uint8), "L").save(folder / "map.pgm")
    path = folder / "map.yaml"
    path.write_text(yaml)
    return path


#: folder/yaml: ((width, height), resolution, origin) as listed in SOURCES.md.
ROS_MAPS = {
    "turtlebot3_world/map.yaml": ((384, 384), 0.05, (-10.0, -10.0, 0.0)),
    "nav2_tb3_sandbox/tb3_sandbox.yaml": ((384, 384), 0.05, (-10.0, -10.0, 0.0)),
    "nav2_depot/depot.yaml": ((604, 307), 0.05, (0.0, 0.0, 0.0)),
    "nav2_warehouse/warehouse.yaml": ((1006, 1674), 0.03, (-15.1, -25.0, 0.0)),
    "willow_garage/willow-2010-02-18-0.10.yaml": ((566, 608), 0.1, (0.0, 0.0, 0.0)),
}


class TestRos:
    def test_trinary_negate_and_resolution(self, tmp_path):
        levels = np.array([[0, 205, 254]])
        plain = write_ros(
            tmp_path,
            levels,
            "image: map.pgm\nresolution: 0.05\norigin: [-1.5, 2, 0.0]\nnegate: 0\n"
            "occupied_thresh: 0.65\nfree_thresh: 0.196\n",
        )
        data = load_map(plain, walls="none")
        assert data.grid.tolist() == [[2, 2, 0]]
        assert (data.cell_size, data.origin, data.format) == (0.05, (-1.5, 2.0, 0.0), "ros")
        negated = write_ros(
            tmp_path, levels, "image: map.pgm\nresolution: 0.05\nnegate: 1  # white occupied\n"
        )
        assert load_map(negated, walls="none").grid.tolist() == [[0, 2, 2]]

    def test_raw_mode(self, tmp_path):
        levels = np.array([[0, 50, 100, 255]])
        path = write_ros(tmp_path, levels, "image: map.pgm\nresolution: 1\nmode: raw\n")
        assert load_map(path, walls="none", unknown="free").grid.tolist() == [[0, 0, 2, 0]]

    def test_missing_image_and_keys(self, tmp_path):
        path = tmp_path / "map.yaml"
        path.write_text("image: nowhere.pgm\nresolution: 0.05\n")
        with pytest.raises(FileNotFoundError):
            load_map(path)
        path.write_text("resolution: 0.05\n")
        with pytest.raises(caplan.InvalidMapError, match="image"):
            load_map(path)
        path.write_text("image: [\nthis is not yaml\n")
        with pytest.raises(caplan.InvalidMapError, match=r"map\.yaml: not valid YAML \(line"):
            load_map(path)

    def test_yaml_with_byte_order_mark_and_hash_in_name(self, tmp_path):
        Image.fromarray(np.array([[0, 254]], np.uint8), "L").save(tmp_path / "ros#1.pgm")
        path = tmp_path / "map.yaml"
        path.write_bytes(b"\xef\xbb\xbfimage: ros#1.pgm  # a comment\nresolution: 5e-2\n")
        keys = caplan.io.read_ros_yaml(path)
        assert (keys["image"], keys["resolution"]) == ("ros#1.pgm", 0.05)
        assert load_map(path, walls="none").grid.tolist() == [[2, 0]]

    def test_read_ros_yaml_fills_the_defaults(self, tmp_path):
        path = tmp_path / "map.yaml"
        path.write_text("image: map.pgm\nresolution: 1\nnegate: true\nmode: Raw\nextra: [1]\n")
        assert caplan.io.read_ros_yaml(path) == {
            "image": "map.pgm",
            "resolution": 1.0,
            "origin": (0.0, 0.0, 0.0),
            "negate": True,
            "occupied_thresh": 0.65,
            "free_thresh": 0.196,
            "mode": "raw",
        }

    def test_absolute_image_path(self, tmp_path):
        image = tmp_path / "images" / "scan.pgm"
        image.parent.mkdir()
        Image.fromarray(np.array([[0, 254]], np.uint8), "L").save(image)
        folder = tmp_path / "maps"
        folder.mkdir()
        path = folder / "map.yaml"
        path.write_text(f"image: {image}\nresolution: 0.5\n")
        assert load_map(path, walls="none").grid.tolist() == [[2, 0]]

    @pytest.mark.parametrize(
        ("yaml", "key"),
        [
            ("- image: map.pgm\n", "mapping"),
            ("", "empty"),
            ("image: ''\nresolution: 1\n", "image"),
            ("image: [a.pgm]\nresolution: 1\n", "image"),
            ("image: map.pgm\nresolution: 0\n", "resolution"),
            ("image: map.pgm\nresolution: -0.05\n", "resolution"),
            ("image: map.pgm\nresolution: .inf\n", "resolution"),
            ("image: map.pgm\nresolution: fine\n", "resolution"),
            ("image: map.pgm\nresolution: true\n", "resolution"),
            ("image: map.pgm\nresolution: 1\noccupied_thresh: .nan\n", "occupied_thresh"),
            ("image: map.pgm\nresolution: 1\nfree_thresh: nan\n", "free_thresh"),
            ("image: map.pgm\nresolution: 1\noccupied_thresh: 1.5\n", "occupied_thresh"),
            ("image: map.pgm\nresolution: 1\nfree_thresh: -0.1\n", "free_thresh"),
            ("image: map.pgm\nresolution: 1\nfree_thresh: 0.7\n", "free_thresh"),
            ("image: map.pgm\nresolution: 1\norigin: [1.0]\n", "origin"),
            ("image: map.pgm\nresolution: 1\norigin: [1, 2, 3, 4]\n", "origin"),
            ("image: map.pgm\nresolution: 1\norigin: [1, .nan, 0]\n", "origin"),
            ("image: map.pgm\nresolution: 1\norigin: 0\n", "origin"),
            ("image: map.pgm\nresolution: 1\nnegate: 2\n", "negate"),
            ("image: map.pgm\nresolution: 1\nnegate: maybe\n", "negate"),
            ("image: map.pgm\nresolution: 1\nmode: shades\n", "mode"),
            ("image: map.pgm\nresolution: 1\nmode: [raw]\n", "mode"),
            ("image: map.pgm\nresolution: 1\n  origin: [0, 0, 0]\n", "YAML"),
            ("image: map.pgm\nresolution: 1\n\tmode: raw\n", "YAML"),
            (b"image: map.pgm\nresolution: 1\nmode: \xff\n", "YAML"),
        ],
    )
    def test_yaml_rules(self, tmp_path, yaml, key):
        Image.fromarray(np.array([[0, 254]], np.uint8), "L").save(tmp_path / "map.pgm")
        path = tmp_path / "bad.yaml"
        path.write_bytes(yaml.encode() if isinstance(yaml, str) else yaml)
        with pytest.raises(caplan.InvalidMapError) as caught:
            load_map(path)
        message = str(caught.value)
        assert message.startswith(f"{path}: ")
        assert key in message
        assert "\n" not in message

    def test_real_ros_maps(self, ros_map):
        name = f"{ros_map.parent.name}/{ros_map.name}"
        assert name in ROS_MAPS, f"{ros_map} is not in SOURCES.md"
        size, resolution, origin = ROS_MAPS[name]
        path = ros_map
        data = load_map(path, walls="none")
        assert data.grid.shape == (size[1], size[0])
        assert (data.cell_size, data.origin) == (resolution, origin)
        with Image.open(next(path.parent.glob("*.pgm"))) as image:
            levels = np.asarray(image.convert("L"), dtype=np.float64)
        keys = caplan.io.read_ros_yaml(path)
        probability = (255 - levels) / 255
        free = probability < keys["free_thresh"]
        assert ((data.grid == 0) == free).all()
        assert set(np.unique(data.grid)) <= {0, 2}
        with_unknown_free = load_map(path, walls="none", unknown="free")
        occupied = probability > keys["occupied_thresh"]
        assert ((with_unknown_free.grid == 2) == occupied).all()


class TestAscii:
    def test_every_character(self, tmp_path):
        path = tmp_path / "m.txt"
        path.write_text("W.#\r\nS.G\r\n\n")
        data = load_map(path)
        assert data.grid.tolist() == [[1, 0, 2], [0, 0, 0]]
        assert (data.start, data.goal) == ((0, 1), (2, 1))

    def test_errors(self, tmp_path):
        path = tmp_path / "m.txt"
        path.write_text("..\n...\n")
        with pytest.raises(caplan.InvalidMapError, match="row 2 has 3"):
            load_map(path)
        path.write_text("..\n.x\n")
        with pytest.raises(caplan.InvalidMapError, match=r"row 2, column 2.*'x'"):
            load_map(path)
        path.write_text("SS\n..\n")
        with pytest.raises(caplan.InvalidMapError, match="2 start"):
            load_map(path)


class TestBorderWalls:
    def test_regions_touching_the_border_become_walls(self, tmp_path):
        path = tmp_path / "scan.map"
        path.write_text(
            "type octile\nheight 5\nwidth 6\nmap\n@@@@@@\n@....@\n@.@@.@\n@.....\n@@@@@@\n"
        )
        assert (load_map(path, walls="none").grid == 1).sum() == 0
        walls = load_map(path, walls="border").grid
        assert walls[0].tolist() == [1] * 6
        assert walls[2, 2:4].tolist() == [2, 2]  # the inner block stays an obstacle
        assert walls[3, 5] == 0

    def test_auto_is_the_default_and_recorded(self, tmp_path):
        path = tmp_path / "scan.map"
        path.write_text("type octile\nheight 3\nwidth 4\nmap\n@@@@\n@..@\n@@@@\n")
        data = load_map(path)
        assert data.walls == "border"
        assert (data.grid != 0).sum() == (data.grid == 1).sum() == 10

    def test_maps_with_a_wall_class_keep_theirs(self, tmp_path):
        text = tmp_path / "room.txt"
        text.write_text("#W#\n.#.\n")
        pixels = np.full((2, 3, 3), 255)
        pixels[0] = PALETTE["obstacle"]
        pixels[0, 1] = PALETTE["wall"]
        image = save_rgb(tmp_path / "room.png", pixels)
        for path in (text, image):
            for walls in ("auto", "border", "none"):
                data = load_map(path, walls=walls)
                assert data.walls == "map"
                assert data.grid.tolist() == [[2, 1, 2], [0, 2 if path == text else 0, 0]]

    def test_bad_choice(self, tmp_path):
        path = tmp_path / "m.txt"
        path.write_text("..\n")
        with pytest.raises(ValueError, match="walls must be 'auto', 'border' or 'none'"):
            load_map(path, walls="inner")

    def test_real_scan_gets_walls_and_obstacles(self, sample_data):
        path = sample_data / "ros" / "turtlebot3_world" / "map.yaml"
        data = load_map(path)
        assert data.walls == "border"
        assert (data.grid == 1).any() and (data.grid == 2).any()
        np.testing.assert_array_equal(data.grid, load_map(path, walls="border").grid)
        plain = load_map(path, walls="none")
        assert plain.walls == "none"
        np.testing.assert_array_equal(data.grid == 0, plain.grid == 0)


class TestErrors:
    def test_missing_file_and_folder(self, tmp_path):
        with pytest.raises(FileNotFoundError):
            load_map(tmp_path / "none.png")
        with pytest.raises(caplan.InvalidMapError, match="folder"):
            load_map(tmp_path)

    def test_unknown_suffix(self, tmp_path):
        path = tmp_path / "m.xyz"
        path.write_text("")
        with pytest.raises(caplan.InvalidMapError, match="unknown map format"):
            load_map(path)

    def test_unknown_suffix_names_the_known_ones(self, tmp_path):
        path = tmp_path / "m.xyz"
        path.write_text("")
        with pytest.raises(caplan.InvalidMapError) as caught:
            load_map(path)
        for suffix in (".png", ".yaml", ".map", ".txt"):
            assert suffix in str(caught.value)

    @pytest.mark.parametrize(
        ("option", "value", "expected"),
        [
            ("unknown", "maybe", "unknown must be"),
            ("tolerance", float("nan"), "tolerance must be"),
            ("tolerance", -1.0, "tolerance must be"),
            ("tolerance", "80", "tolerance must be"),
            ("max_cells", 0, "max_cells must be"),
            ("max_cells", 2.5, "max_cells must be"),
            ("max_cells", True, "max_cells must be"),
        ],
    )
    def test_bad_options(self, tmp_path, option, value, expected):
        path = tmp_path / "m.txt"
        path.write_text("..\n")
        with pytest.raises(ValueError, match=expected):
            load_map(path, **{option: value})

    def test_cell_limit(self, tmp_path):
        pixels = np.full((10, 10, 3), 255)
        with pytest.raises(caplan.InvalidMapError, match="over the limit"):
            load_map(save_rgb(tmp_path / "m.png", pixels), max_cells=99)

    def test_not_an_image(self, tmp_path):
        path = tmp_path / "m.png"
        path.write_bytes(b"\x89PNG but not really")
        with pytest.raises(caplan.InvalidMapError, match=r"m\.png"):
            load_map(path)


def test_bundled_maps_load_with_their_endpoints():
    for name in ("demo", "cluster", "E1", "E2", "E3"):
        data = load_map(MAPS / f"{name}.png")
        assert data.start is not None and data.goal is not None
        assert caplan.plan(data.grid, data.start, data.goal).found


def test_a_new_format_needs_only_a_reader_in_the_table(tmp_path, monkeypatch):
    def read_ones(source, options):
        return MapData(np.ones((2, 2), np.uint8), source=source, format="ones")

    monkeypatch.setitem(READERS, ".ones", read_ones)
    path = tmp_path / "m.ONES"
    path.write_text("")
    data = load_map(path, walls="none")
    assert (data.format, data.grid.tolist()) == ("ones", [[1, 1], [1, 1]])


def test_every_suffix_has_a_reader():
    assert all(suffix.startswith(".") and suffix == suffix.lower() for suffix in READERS)
    assert {".png", ".pgm", ".yaml", ".yml", ".map", ".txt"} <= set(READERS)
