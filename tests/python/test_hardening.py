"""The promises around the planner under hostile input: every size bounded, integers of
any size, answers at any positive cost, one-line errors, exit codes, Ctrl-C and closed
pipes, outputs never half-written."""

from __future__ import annotations

import json
import math
import os
import signal
import struct
import subprocess
import sys
import time
import zlib
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

import caplan
from caplan.cli import main
from caplan.cli.show import finite

MAPS = Path(__file__).resolve().parents[2] / "maps"
E1 = MAPS / "E1.png"


def invoke(*arguments: object) -> tuple[int, str, str]:
    """Exit code, stdout and stderr of ``caplan ARGUMENTS``."""
    result = CliRunner().invoke(main, [str(argument) for argument in arguments])
    return result.exit_code, result.stdout, result.stderr


def one_error_line(stderr: str) -> str:
    lines = stderr.strip().splitlines()
    assert len(lines) == 1, stderr
    assert lines[0].startswith("caplan: error: "), lines[0]
    return lines[0]


def bomb_png(path: Path, width: int = 30_000, height: int = 30_000) -> Path:
    """A PNG whose header claims a huge image and holds no pixels."""

    def chunk(kind: bytes, data: bytes) -> bytes:
        return (
            struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))
        )

    header = struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0)
    path.write_bytes(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IEND", b""))
    return path


# 1. Sizes nothing bounded -------------------------------------------------------------


@pytest.mark.parametrize("max_cells", [None, 10**12])
def test_a_bomb_png_is_one_line(tmp_path: Path, max_cells: int | None) -> None:
    image = bomb_png(tmp_path / "bomb.png")
    yaml = tmp_path / "map.yaml"
    yaml.write_text("image: bomb.png\nresolution: 0.05\norigin: [0, 0, 0]\n")
    for path in (image, yaml):
        extra = [] if max_cells is None else ["--max-cells", max_cells]
        code, _, stderr = invoke("plan", path, "--start", "0,0", "--goal", "1,1", *extra)
        assert code == 2
        line = one_error_line(stderr)
        assert "Warning" not in stderr
        if max_cells is None:
            assert "--max-cells" in line


@pytest.mark.parametrize(
    ("arguments", "names"),
    [
        (["compare", E1, "--pairs", 10**9], "--pairs"),
        (["render", E1, "-o", "x.png", "--scale", 100_000], "--scale"),
        (["bench", "--sizes", 100_000, "--peers", "none"], "--sizes"),
        (["simulate", MAPS / "E3.png", "--max-time", 1e9], "--max-time"),
    ],
)
def test_sizes_are_bounded_before_anything_is_allocated(
    arguments: list[object], names: str, tmp_path: Path
) -> None:
    os.chdir(tmp_path)
    code, _, stderr = invoke(*arguments)
    assert code == 2
    assert names in one_error_line(stderr)
    assert not (tmp_path / "x.png").exists()


def test_long_runs_keep_a_bounded_trajectory() -> None:
    from caplan.simulate import Controller, simulate

    grid = caplan.load_map(MAPS / "E3.png")
    slow = Controller(drive_speed=0.05, turn_speed=0.05)
    run = simulate(grid.grid, grid.start, grid.goal, controller=slow, max_time=3000, noise="none")
    assert run.outcome == "timeout"
    assert 3000 / slow.control_period > 65_536
    assert len(run.times) <= 65_537
    assert run.times[-1] == pytest.approx(run.summary.travel_time)
    assert np.all(np.diff(run.times) > 0)


# 2. Integers of any size -----------------------------------------------------------------


@pytest.mark.parametrize("big", [2**63, 2**64, 10**40, -(2**70)])
def test_huge_points_are_endpoint_errors(big: int) -> None:
    grid = np.zeros((5, 5), np.uint8)
    with pytest.raises(caplan.EndpointError, match="outside the 5 x 5 map"):
        caplan.plan(grid, (big, 0), (1, 1))
    with pytest.raises(caplan.EndpointError, match="goal"):
        caplan.goal_distance(grid, (0, big))


@pytest.mark.parametrize("big", [2**64, 10**30, -1])
def test_huge_or_negative_inflation_is_a_parameter_error(big: int) -> None:
    with pytest.raises(caplan.ParameterError, match="inflate"):
        caplan.plan(np.zeros((5, 5), np.uint8), (0, 0), (1, 1), inflate=big)


def test_huge_integers_on_the_command_line_are_one_line() -> None:
    for arguments in (
        ["plan", E1, "--start", f"{2**63},0"],
        ["plan", E1, "--goal", f"1,{2**64}"],
        ["plan", E1, "--inflate", 2**64],
    ):
        code, _, stderr = invoke(*arguments)
        assert code == 2
        one_error_line(stderr)


def test_a_scenario_with_huge_integers_is_one_line(tmp_path: Path) -> None:
    scen = tmp_path / "huge.scen"
    scen.write_text(f"version 1\n0\tE1\t100\t100\t{2**63}\t1\t2\t2\t3.0\n")
    code, _, stderr = invoke("compare", E1, "--scen", scen)
    assert code == 2
    one_error_line(stderr)


# 3. Routes at tiny and huge costs ------------------------------------------------------


@pytest.mark.parametrize(
    ("kl", "kd"), [(1e-10, 1.5e-10), (1e300, None), (None, 1e-9), (1e-12, 1.5e-12), (1e12, 3e12)]
)
def test_routes_exist_at_any_positive_cost(kl: float | None, kd: float | None) -> None:
    data = caplan.load_map(E1)
    plain = caplan.plan(data.grid, data.start, data.goal)
    result = caplan.plan(data.grid, data.start, data.goal, kl=kl, kd=kd)
    assert result.found
    assert result.route[-1].tolist() == list(data.goal)
    if kd is not None and kl is not None and kd / kl == 1.5:
        # The same ratio: the same route, every cost scaled.
        np.testing.assert_array_equal(result.route, plain.route)
        assert result.metrics.cost == pytest.approx(plain.metrics.cost * kl, rel=1e-12)
    start = result.goal_distance[data.start[1], data.start[0]]
    if math.isfinite(start) and start < 1e250:
        assert result.metrics.cost == pytest.approx(start, rel=1e-9)


def test_tiny_costs_plan_on_the_command_line() -> None:
    code, stdout, _ = invoke("plan", E1, "--kl", "1e-10", "--kd", "1.5e-10", "--json")
    assert code == 0
    data = caplan.load_map(E1)
    plain = caplan.plan(data.grid, data.start, data.goal).metrics.cost
    assert json.loads(stdout)["metrics"]["cost"] == pytest.approx(plain * 1e-10)


# 4. A* below the lateral cost ------------------------------------------------------------


def test_astar_is_optimal_with_diagonals_cheaper_than_laterals() -> None:
    grid = np.array([[0, 0, 0, 2], [0, 0, 0, 0]], np.uint8)
    found = caplan.astar(grid, (0, 0), (3, 1), kl=1, kd=0.5, inflate=0)
    planned = caplan.plan(grid, (0, 0), (3, 1), "PATHP+D", kl=1, kd=0.5, inflate=0)
    assert found.metrics.cost == planned.metrics.cost == 1.5


# 5. Outputs --------------------------------------------------------------------------


def test_one_path_for_two_outputs_is_refused_up_front(tmp_path: Path) -> None:
    same = tmp_path / "same.png"
    code, _, stderr = invoke("plan", E1, "-o", same, "--animate", same)
    assert code == 2
    assert "two outputs" in one_error_line(stderr)
    assert not same.exists()


@pytest.mark.parametrize(("option", "name"), [("--animate", "anim.png"), ("-o", "over.xyz")])
def test_output_suffixes_are_checked_before_planning(
    tmp_path: Path, option: str, name: str
) -> None:
    code, _, stderr = invoke("plan", E1, option, tmp_path / name)
    assert code == 2
    one_error_line(stderr)
    assert list(tmp_path.iterdir()) == []


def test_an_existing_csv_is_refused_and_kept(tmp_path: Path) -> None:
    table = tmp_path / "runs.csv"
    table.write_text("mine\n")
    code, _, stderr = invoke("compare", MAPS / "demo.png", "--pairs", 2, "--csv", table)
    assert code == 2
    assert "--overwrite" in one_error_line(stderr)
    assert table.read_text() == "mine\n"


def test_an_export_with_an_existing_file_is_refused_whole(tmp_path: Path) -> None:
    project = tmp_path / "project"
    project.mkdir()
    (project / "README.md").write_text("mine\n")
    code, _, stderr = invoke("export-webots", MAPS / "E3.png", "-o", project)
    assert code == 2
    one_error_line(stderr)
    assert sorted(path.name for path in project.rglob("*")) == ["README.md"]
    assert (project / "README.md").read_text() == "mine\n"


def test_a_map_name_that_is_not_utf8_is_one_line(tmp_path: Path) -> None:
    name = os.fsdecode(b"room\xff.png")
    source = tmp_path / name
    source.write_bytes((MAPS / "E3.png").read_bytes())
    code, _, stderr = invoke("export-webots", source, "-o", tmp_path / "out")
    assert code == 2
    one_error_line(stderr)
    assert not (tmp_path / "out").exists()


# 6. Errors of one line ---------------------------------------------------------------


@pytest.mark.parametrize(
    "arguments",
    [
        ["plan", E1, "--inflate", "-1"],
        ["plan", E1, "--kl", "abc"],
        ["compare", E1, "--pairs", "0"],
        ["simulate", MAPS / "E3.png", "--noise", "loud"],
        ["bench", "--seed", "-1"],
        ["compare", E1, "--seed", "-1"],
        ["plan", "no-such-map.png"],
        ["plan", E1, "--start", "1;2"],
        ["frobnicate"],
    ],
)
def test_usage_errors_are_one_line(arguments: list[object]) -> None:
    code, _, stderr = invoke(*arguments)
    assert code == 2
    one_error_line(stderr)


def test_a_bad_reproduction_seed_writes_nothing(tmp_path: Path) -> None:
    out = tmp_path / "report"
    code, _, stderr = invoke("reproduce", "--out", out, "--seed", "-1")
    assert code == 2
    one_error_line(stderr)
    assert not out.exists()


def test_a_bug_is_reported_as_one_and_its_traceback_on_request(monkeypatch) -> None:
    def broken(*_arguments: object, **_options: object) -> None:
        raise ZeroDivisionError("division by zero")

    monkeypatch.setattr(caplan, "plan", broken)
    code, _, stderr = invoke("plan", E1)
    assert code == 1
    (line,) = stderr.strip().splitlines()
    assert line.startswith("caplan: internal error: ZeroDivisionError") and "report" in line
    monkeypatch.setenv("CAPLAN_DEBUG", "1")
    code, _, stderr = invoke("plan", E1)
    assert code == 1 and "Traceback" in stderr


# 7. Signals and pipes ----------------------------------------------------------------


def caplan_process(*arguments: object, **options: object) -> subprocess.Popen:
    return subprocess.Popen(
        [sys.executable, "-m", "caplan", *map(str, arguments)],
        stderr=subprocess.PIPE,
        text=True,
        **options,
    )


def test_ctrl_c_ends_a_long_simulation_within_a_second() -> None:
    process = caplan_process(
        "simulate", MAPS / "E3.png", "--runs", "2000", stdout=subprocess.DEVNULL
    )
    time.sleep(1.5)
    process.send_signal(signal.SIGINT)
    sent = time.perf_counter()
    _, stderr = process.communicate(timeout=30)
    assert time.perf_counter() - sent < 1.0, stderr
    assert process.returncode == 130
    assert stderr.strip().splitlines()[-1] == "caplan: interrupted"


def test_ctrl_c_stops_the_core_inside_one_long_call() -> None:
    script = (
        "import signal, threading, time, os, numpy as np, caplan\n"
        "from caplan.simulate import Controller, simulate\n"
        "grid = np.zeros((200, 200), np.uint8)\n"
        "threading.Timer(1.0, lambda: os.kill(os.getpid(), signal.SIGINT)).start()\n"
        "began = time.perf_counter()\n"
        "try:\n"
        "    simulate(grid, (1, 1), (198, 198), controller=Controller(drive_speed=0.01),\n"
        "             max_time=1e6, noise='none')\n"
        "except KeyboardInterrupt:\n"
        "    print(time.perf_counter() - began)\n"
    )
    done = subprocess.run(
        [sys.executable, "-c", script], capture_output=True, text=True, timeout=60
    )
    assert done.returncode == 0, done.stderr
    assert float(done.stdout) < 2.0


@pytest.mark.parametrize(
    "arguments",
    [["plan", E1, "--json"], ["plan", E1], ["compare", MAPS / "demo.png", "--json", "--pairs", 3]],
)
def test_a_closed_pipe_ends_quietly_with_141(arguments: list[object]) -> None:
    process = caplan_process(*arguments, stdout=subprocess.PIPE)
    process.stdout.close()
    _, stderr = process.communicate(timeout=60)
    assert process.returncode == 141
    assert stderr == ""


# 9. Smaller ----------------------------------------------------------------------------


def test_goal_errors_name_the_goal(tmp_path: Path) -> None:
    grid = np.zeros((4, 4), np.uint8)
    grid[2, 2] = 2
    with pytest.raises(caplan.EndpointError, match=r"^goal"):
        caplan.goal_distance(grid, (2, 2))
    code, _, stderr = invoke(
        "render", E1, "--phase", "distance", "--goal", "0,0", "-o", tmp_path / "d.png"
    )
    assert code == 2
    assert one_error_line(stderr).startswith("caplan: error: goal (0, 0)")


def test_json_never_holds_infinity() -> None:
    assert finite({"a": [math.inf, 1.0, -math.inf], "b": math.nan, "c": np.float64(2)}) == {
        "a": [None, 1.0, None],
        "b": None,
        "c": 2.0,
    }

    def refuse(constant: str) -> None:
        raise AssertionError(f"{constant} in JSON")

    for arguments in (
        ["plan", E1, "--json"],
        ["compare", MAPS / "demo.png", "--json", "--pairs", 3],
    ):
        code, stdout, _ = invoke(*arguments)
        assert code == 0
        json.loads(stdout, parse_constant=refuse)


def test_brackets_in_file_names_are_kept(tmp_path: Path) -> None:
    source = tmp_path / "room[1].png"
    source.write_bytes(E1.read_bytes())
    picture = tmp_path / "route[final].png"
    code, _, stderr = invoke("plan", source, "-o", picture)
    assert code == 0
    assert "route[final].png" in stderr and picture.exists()


def test_the_distance_picture_leaves_shaded_cells_without_a_distance() -> None:
    data = caplan.load_map(E1)
    options = caplan.PlanOptions("PATHP+D+S")
    field = caplan.goal_distance(data.grid, data.goal, options=options)
    lattice = caplan.preprocess(data.grid, options=options)
    shaded = lattice == 7
    assert shaded.any()
    assert np.isinf(field[shaded]).all()
