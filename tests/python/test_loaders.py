"""``caplan.load_map``: palette and greyscale images, ROS map_server maps, ASCII maps,
the border-wall option and the errors."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PIL import Image, PngImagePlugin

import caplan
from caplan.io import PALETTE, load_map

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


def write_ros(folder: Path, levels: np.ndarray, yaml: str) -> Path:
    Image.fromarray(levels.astype(np.uint8), "L").save(folder / "map.pgm")
    path = folder / "map.yaml"
    path.write_text(yaml)
    return path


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
        with pytest.raises(caplan.InvalidMapError):
            load_map(path)

    @pytest.mark.parametrize(
        ("folder", "yaml", "size", "resolution"),
        [
            ("turtlebot3_world", "map.yaml", (384, 384), 0.05),
            ("nav2_tb3_sandbox", "tb3_sandbox.yaml", (384, 384), 0.05),
            ("nav2_depot", "depot.yaml", (604, 307), 0.05),
            ("nav2_warehouse", "warehouse.yaml", (1006, 1674), 0.03),
            ("willow_garage", "willow-2010-02-18-0.10.yaml", (566, 608), 0.1),
        ],
    )
    def test_shared_ros_maps(self, shared_data, folder, yaml, size, resolution):
        path = shared_data / "ros" / folder / yaml
        data = load_map(path, walls="none")
        assert data.grid.shape == (size[1], size[0])
        assert data.cell_size == resolution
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

    def test_shared_scan_with_border_walls_plans(self, shared_data):
        data = load_map(shared_data / "ros" / "turtlebot3_world" / "map.yaml", walls="border")
        assert (data.grid == 1).any() and (data.grid == 2).any()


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
