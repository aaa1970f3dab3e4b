"""``MapData``'s map frame: ``origin`` as ``(x, y, yaw)``, ``to_cell`` and ``to_metres``."""

from __future__ import annotations

import math

import numpy as np
import pytest

import caplan
from caplan.io import MapData, load_map


def ros_like(height: int = 4, width: int = 6, size: float = 0.25) -> MapData:
    return MapData(np.zeros((height, width), np.uint8), cell_size=size, origin=(-1.0, 3.0, 0.5))


class TestOrigin:
    def test_formats_without_one_give_zeros(self, tmp_path):
        text = tmp_path / "m.txt"
        text.write_text("..\n")
        grid = tmp_path / "m.map"
        grid.write_text("type octile\nheight 1\nwidth 2\nmap\n..\n")
        for path in (text, grid):
            assert load_map(path).origin == (0.0, 0.0, 0.0)

    def test_ros_origin_is_three_floats(self, sample_data):
        data = load_map(sample_data / "ros" / "turtlebot3_world" / "map.yaml")
        assert data.origin == (-10.0, -10.0, 0.0)
        assert all(type(value) is float for value in data.origin)


class TestToCell:
    def test_rows_count_down_while_y_goes_up(self):
        data = ros_like()
        assert data.to_cell(-1.0, 3.0) == (0, 3)  # the bottom-left corner
        assert data.to_cell(-1.0 + 6 * 0.25 - 1e-9, 3.0 + 4 * 0.25 - 1e-9) == (5, 0)
        assert data.to_cell(-0.76, 3.26) == (0, 2)

    def test_points_outside_give_cells_outside(self):
        data = ros_like()
        assert data.to_cell(-1.01, 2.99) == (-1, 4)
        assert data.to_cell(0.5, 4.0) == (6, -1)

    def test_outside_cell_is_the_planners_endpoint_error(self):
        data = ros_like()
        with pytest.raises(caplan.EndpointError):
            caplan.plan(data.grid, data.to_cell(-2.0, 3.1), data.to_cell(0.0, 3.1))

    def test_yaw_is_not_applied(self):
        turned = MapData(np.zeros((4, 6), np.uint8), cell_size=0.25, origin=(-1.0, 3.0, 1.2))
        assert turned.to_cell(0.1, 3.6) == ros_like().to_cell(0.1, 3.6)

    @pytest.mark.parametrize(("x", "y"), [(math.nan, 0.0), (0.0, math.inf), ("a", 0.0)])
    def test_bad_points(self, x, y):
        with pytest.raises(ValueError, match=r"finite number|number of metres"):
            ros_like().to_cell(x, y)

    def test_no_cell_size(self, tmp_path):
        path = tmp_path / "m.txt"
        path.write_text("..\n")
        data = load_map(path)
        with pytest.raises(ValueError, match=r"m\.txt: the map has no cell size"):
            data.to_cell(0.0, 0.0)
        with pytest.raises(ValueError, match="no cell size"):
            data.to_metres([(0, 0)])


class TestToMetres:
    def test_cell_centres(self):
        metres = ros_like().to_metres(np.array([[0, 3], [5, 0], [2, 1]], np.int32))
        assert metres.dtype == np.float64
        np.testing.assert_allclose(metres, [[-0.875, 3.125], [0.375, 3.875], [-0.375, 3.625]])

    def test_round_trip_over_every_cell(self):
        data = ros_like(height=7, width=9, size=0.05)
        ys, xs = np.mgrid[0:7, 0:9]
        cells = np.column_stack([xs.ravel(), ys.ravel()])
        metres = data.to_metres(cells)
        back = [data.to_cell(x, y) for x, y in metres]
        assert back == [tuple(cell) for cell in cells.tolist()]

    def test_a_route_in_metres(self, sample_data):
        # From TurtleBot3's spawn point in its world to a point past the pillars.
        data = load_map(sample_data / "ros" / "turtlebot3_world" / "map.yaml")
        start, goal = data.to_cell(-2.0, -0.5), data.to_cell(1.5, 0.5)
        route = caplan.plan(data.grid, start, goal, inflate=0).route
        assert route is not None
        metres = data.to_metres(route)
        assert metres.shape == (len(route), 2)
        half_diagonal = 0.05 / math.sqrt(2) + 1e-12  # the points lie on cell corners
        assert np.hypot(*(metres[0] - (-2.0, -0.5))) <= half_diagonal
        assert np.hypot(*(metres[-1] - (1.5, 0.5))) <= half_diagonal
        assert np.abs(np.diff(metres, axis=0)).max() == pytest.approx(0.05)

    def test_empty_and_bad_shapes(self):
        data = ros_like()
        assert data.to_metres(np.empty((0, 2), np.int32)).shape == (0, 2)
        for bad in ([1, 2], [[1, 2, 3]], [["a", "b"]], [[0.0, math.nan]]):
            with pytest.raises(ValueError, match="cells must"):
                data.to_metres(bad)


def test_corners_of_a_real_ros_map(sample_data):
    """turtlebot3_world: 384 x 384 cells of 5 cm, origin (-10, -10): the bottom-left cell
    is (0, 383), the top-right one (383, 0)."""
    data = load_map(sample_data / "ros" / "turtlebot3_world" / "map.yaml")
    assert data.grid.shape == (384, 384)
    assert data.to_cell(-10.0, -10.0) == (0, 383)
    assert data.to_cell(-10.0, 9.199) == (0, 0)
    assert data.to_cell(9.199, -10.0) == (383, 383)
    assert data.to_cell(9.199, 9.199) == (383, 0)
    assert data.to_cell(9.201, 9.201) == (384, -1)
    np.testing.assert_allclose(
        data.to_metres([(0, 383), (383, 0), (0, 0)]),
        [[-9.975, -9.975], [9.175, 9.175], [-9.975, 9.175]],
    )


def test_a_yaw_that_is_not_applied_is_warned_about_once(tmp_path, sample_data):
    from click.testing import CliRunner

    from caplan.cli import main

    source = sample_data / "ros" / "turtlebot3_world"
    yaml = (source / "map.yaml").read_text().replace("0.000000]", "0.300000]")
    assert "0.300000]" in yaml
    (tmp_path / "map.yaml").write_text(yaml)
    (tmp_path / "map.pgm").write_bytes((source / "map.pgm").read_bytes())
    plan = ["plan", str(tmp_path / "map.yaml"), "--start", "-2.0,-0.5", "--goal", "2.0,0.5"]
    route = ["--route", str(tmp_path / "route.csv")]
    for arguments in ([*plan, "--units", "m"], [*plan, "--units", "m", *route]):
        result = CliRunner().invoke(main, arguments)
        assert result.stderr.count("yaw (0.3 rad) is not applied") == 1, result.stderr
    cells = ["plan", str(tmp_path / "map.yaml"), "--start", "160,193", "--goal", "240,173"]
    result = CliRunner().invoke(main, [*cells, "--route", str(tmp_path / "cells.csv")])
    assert result.stderr.count("yaw (0.3 rad) is not applied") == 1, result.stderr
    result = CliRunner().invoke(main, cells)
    assert "yaw" not in result.stderr
