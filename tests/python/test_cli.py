"""The ``caplan`` command through click's CliRunner: exit codes, JSON, outputs, errors."""

from __future__ import annotations

import csv
import json
import sys
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner
from PIL import Image

import caplan
from caplan.cli import main
from caplan.render import STATE_COLOURS

MAPS = Path(__file__).resolve().parents[2] / "maps"


@pytest.fixture
def runner() -> CliRunner:
    return CliRunner()


def write_ascii(folder: Path, text: str, name: str = "room.txt") -> Path:
    path = folder / name
    path.write_text(text)
    return path


ROOM = """\
WWWWWWWWWWWWWW
WS...........W
W............W
W.....##.....W
W.....##.....W
W............W
W............W
W............W
W...........GW
WWWWWWWWWWWWWW
"""

CLOSED = """\
WWWWWWWWWW
WS..W....W
W...W....W
W...W...GW
WWWWWWWWWW
"""


def run(runner: CliRunner, *arguments: str):
    return runner.invoke(main, [str(a) for a in arguments], catch_exceptions=False)


class TestPlan:
    def test_bundled_map_plans_with_a_table(self, runner):
        result = run(runner, "plan", MAPS / "demo.png")
        assert result.exit_code == 0, result.output
        assert "rotations" in result.output
        assert "diffuse" in result.output

    def test_json_has_every_field(self, runner, tmp_path):
        result = run(runner, "plan", write_ascii(tmp_path, ROOM), "--json", "--variant", "d")
        assert result.exit_code == 0
        data = json.loads(result.stdout)
        assert data["variant"] == "PATHP+D"
        assert data["found"] is True
        assert data["start"] == [1, 1] and data["goal"] == [12, 8]
        assert data["route"][0] == [1, 1] and data["route"][-1] == [12, 8]
        for key in ("distance", "cost", "length", "moves", "rotations", "turning_deg"):
            assert key in data["metrics"]
        assert set(data["steps"]) == {"enlarge", "shade", "diffuse", "route"}
        assert set(data["timings"]) == {"enlarge", "shade", "diffuse", "route"}
        assert data["shading_dropped"] is False

    def test_no_route_exits_1_and_still_prints(self, runner, tmp_path):
        result = run(runner, "plan", write_ascii(tmp_path, CLOSED), "--json", "--inflate", "0")
        assert result.exit_code == 1
        data = json.loads(result.stdout)
        assert data["found"] is False and data["route"] is None and data["metrics"] is None

    def test_options_override_the_map(self, runner, tmp_path):
        path = write_ascii(tmp_path, ROOM)
        result = run(
            runner, "plan", path, "--start", "2,3", "--goal", "11,1", "--json", "--inflate", "0",
            "--kd", "1.4142135623730951", "--no-corner-cutting", "--literal",
        )  # fmt: skip
        assert result.exit_code == 0
        data = json.loads(result.stdout)
        assert data["start"] == [2, 3] and data["goal"] == [11, 1]

    def test_overlay_and_animation_are_written(self, runner, tmp_path):
        overlay, animation = tmp_path / "route.png", tmp_path / "run.gif"
        result = run(
            runner, "plan", write_ascii(tmp_path, ROOM), "-o", overlay, "--animate", animation
        )
        assert result.exit_code == 0
        with Image.open(overlay) as picture:
            assert picture.size[0] > 0
        with Image.open(animation) as gif:
            assert gif.n_frames > 5

    def test_animation_has_one_frame_per_traced_step(self, runner, tmp_path):
        animation = tmp_path / "run.gif"
        path = MAPS / "cluster.png"
        assert run(runner, "plan", path, "--animate", animation).exit_code == 0
        data = caplan.load_map(path)
        traced = caplan.trace(data.grid, data.start, data.goal, max_frames=300)
        with Image.open(animation) as gif:
            assert gif.n_frames == len(traced.labels)
        assert traced.labels[0] == "map" and traced.labels[1] == "enlarge 1"
        assert any(label.startswith("shade") for label in traced.labels)
        assert any(label.startswith("diffuse") for label in traced.labels)
        assert traced.labels[-1].startswith("route")

    def test_existing_output_is_not_overwritten(self, runner, tmp_path):
        overlay = tmp_path / "route.png"
        overlay.write_bytes(b"precious")
        result = runner.invoke(main, ["plan", str(write_ascii(tmp_path, ROOM)), "-o", str(overlay)])
        assert result.exit_code == 2
        assert "--overwrite" in result.output
        assert overlay.read_bytes() == b"precious"
        again = run(runner, "plan", write_ascii(tmp_path, ROOM), "-o", overlay, "--overwrite")
        assert again.exit_code == 0
        assert overlay.read_bytes() != b"precious"


def error_of(runner: CliRunner, *arguments: str) -> str:
    result = runner.invoke(main, [str(a) for a in arguments])
    assert result.exit_code == 2, result.output
    assert "Traceback" not in result.output
    lines = [line for line in result.output.splitlines() if line.strip()]
    assert len(lines) == 1, result.output
    return lines[0]


class TestErrors:
    def test_missing_file(self, runner, tmp_path):
        assert "no such file" in error_of(runner, "plan", tmp_path / "nothing.png")

    def test_unknown_format(self, runner, tmp_path):
        path = tmp_path / "map.xyz"
        path.write_text("hello")
        assert "unknown map format" in error_of(runner, "plan", path)

    def test_unreadable_image(self, runner, tmp_path):
        path = tmp_path / "broken.png"
        path.write_bytes(b"not a png at all")
        assert "broken.png" in error_of(runner, "plan", path)

    def test_unknown_colours_name_pixels(self, runner, tmp_path):
        pixels = np.full((4, 5, 3), 255, np.uint8)
        pixels[1, 2] = (200, 0, 200)
        path = tmp_path / "odd.png"
        Image.fromarray(pixels).save(path)
        message = error_of(runner, "plan", path, "--start", "0,0", "--goal", "4,3")
        assert "1 pixel(s)" in message and "(2, 1)" in message

    def test_several_start_pixels(self, runner, tmp_path):
        pixels = np.full((4, 5, 3), 255, np.uint8)
        pixels[0, 0] = pixels[3, 4] = STATE_COLOURS[5]
        path = tmp_path / "two.png"
        Image.fromarray(pixels).save(path)
        assert "2 start pixels" in error_of(runner, "plan", path)

    def test_start_outside_the_map(self, runner, tmp_path):
        message = error_of(runner, "plan", write_ascii(tmp_path, ROOM), "--start", "40,1")
        assert "start (40, 1) is outside" in message

    def test_goal_on_an_obstacle(self, runner, tmp_path):
        message = error_of(runner, "plan", write_ascii(tmp_path, ROOM), "--goal", "6,3")
        assert "goal (6, 3) is on an obstacle cell" in message

    @pytest.mark.parametrize("value", ["3", "a,b", "1,2,3", ""])
    def test_malformed_coordinates(self, runner, tmp_path, value):
        message = error_of(runner, "plan", write_ascii(tmp_path, ROOM), "--start", value)
        assert "X,Y" in message

    def test_empty_map(self, runner, tmp_path):
        assert "empty" in error_of(runner, "plan", write_ascii(tmp_path, "\n"))

    def test_map_over_the_cell_limit(self, runner, tmp_path):
        message = error_of(runner, "plan", write_ascii(tmp_path, ROOM), "--max-cells", "10")
        assert "--max-cells" in message

    def test_map_without_endpoints(self, runner, tmp_path):
        path = write_ascii(tmp_path, "....\n....\n")
        assert "--start" in error_of(runner, "plan", path)

    def test_unknown_variant(self, runner, tmp_path):
        message = error_of(runner, "plan", write_ascii(tmp_path, ROOM), "--variant", "fast")
        assert "PATHP, PATHP+D, PATHP+D+S" in message


class TestCompare:
    def test_tables_and_totals(self, runner):
        result = run(runner, "compare", MAPS / "demo.png", "--pairs", "6", "--seed", "3")
        assert result.exit_code == 0, result.output
        assert "totals" in result.output
        assert "PATHP+D+S" in result.output

    def test_json_and_csv(self, runner, tmp_path):
        table = tmp_path / "runs.csv"
        result = run(
            runner, "compare", MAPS / "demo.png", "--pairs", "5", "--json", "--csv", table,
            "--variants", "pathp,ds",
        )  # fmt: skip
        assert result.exit_code == 0
        data = json.loads(result.stdout)
        assert data["variants"] == ["PATHP", "PATHP+D+S"]
        assert len(data["runs"]) == 5
        assert all(run["results"]["PATHP"]["found"] for run in data["runs"])
        assert data["change_against_pathp_percent"]["PATHP"] == {"distance": 0.0, "rotations": 0.0}
        with table.open() as handle:
            rows = list(csv.DictReader(handle))
        assert len(rows) == 10
        assert {row["variant"] for row in rows} == {"PATHP", "PATHP+D+S"}

    def test_same_seed_same_pairs(self, runner):
        first = json.loads(
            run(runner, "compare", MAPS / "demo.png", "--pairs", "4", "--json").output
        )
        second = json.loads(
            run(runner, "compare", MAPS / "demo.png", "--pairs", "4", "--json").output
        )
        assert [r["start"] for r in first["runs"]] == [r["start"] for r in second["runs"]]

    def test_scenarios_as_pairs(self, runner, tmp_path):
        map_path = write_ascii(tmp_path, ROOM)
        scen = tmp_path / "room.scen"
        scen.write_text(
            "version 1\n0\troom.txt\t14\t10\t1\t1\t8\t4\t8.0\n0\troom.txt\t14\t10\t2\t1\t8\t1\t6\n"
        )
        result = run(runner, "compare", map_path, "--scen", scen, "--json", "--inflate", "0")
        assert result.exit_code == 0
        data = json.loads(result.stdout)
        assert [run["start"] for run in data["runs"]] == [[1, 1], [2, 1]]

    def test_plot_is_written(self, runner, tmp_path):
        pytest.importorskip("matplotlib")
        chart = tmp_path / "charts.png"
        result = run(runner, "compare", MAPS / "demo.png", "--pairs", "4", "--plot", chart)
        assert result.exit_code == 0
        with Image.open(chart) as picture:
            assert picture.size[0] > 100

    def test_plot_without_matplotlib_says_how_to_install_it(self, runner, tmp_path, monkeypatch):
        monkeypatch.setitem(sys.modules, "matplotlib", None)  # import matplotlib fails
        message = error_of(
            runner, "compare", MAPS / "demo.png", "--pairs", "2", "--plot", tmp_path / "c.png"
        )
        assert "pip install 'caplan[plot]'" in message
        assert not (tmp_path / "c.png").exists()

    def test_bad_variant_list(self, runner):
        message = error_of(runner, "compare", MAPS / "demo.png", "--variants", "PATHP,nope")
        assert "valid variants" in message


class TestRender:
    @pytest.mark.parametrize("phase", ["map", "enlarged", "shaded", "distance"])
    def test_each_phase_writes_an_image(self, runner, tmp_path, phase):
        output = tmp_path / f"{phase}.png"
        result = run(runner, "render", MAPS / "cluster.png", "-o", output, "--phase", phase)
        assert result.exit_code == 0, result.output
        with Image.open(output) as picture:
            assert picture.size[0] >= 24

    def test_shaded_phase_shows_shaded_cells(self, runner, tmp_path):
        output = tmp_path / "shaded.png"
        run(runner, "render", MAPS / "cluster.png", "-o", output, "--scale", "4")
        with Image.open(output) as picture:
            pixels = np.asarray(picture.convert("RGB")).reshape(-1, 3)
        assert (pixels == STATE_COLOURS[7]).all(axis=1).any()

    def test_refuses_to_overwrite(self, runner, tmp_path):
        output = tmp_path / "out.png"
        output.write_bytes(b"keep")
        assert "--overwrite" in error_of(runner, "render", MAPS / "cluster.png", "-o", output)
        assert output.read_bytes() == b"keep"


def test_variants_lists_aliases(runner):
    result = run(runner, "variants")
    assert result.exit_code == 0
    assert "pathp+d+s" in result.output


def test_help_explains_every_command(runner):
    for command in ("plan", "compare", "render", "variants"):
        result = run(runner, command, "--help")
        assert result.exit_code == 0
        assert "Usage" in result.output
