"""``caplan bench`` at a small size: the maps, the agreement checks and the report.

Times are not asserted (speed is measured by running the benchmark, not in tests); the
peers that are not installed are skipped.
"""

from __future__ import annotations

import importlib.util
import json
import math
from collections.abc import Callable

import numpy as np
import pytest
from click.testing import CliRunner

import caplan
from caplan import bench
from caplan.bench import timing as bench_timing
from caplan.cli import bench as bench_cli

SIZE = 64


def test_room_maps_are_seeded_walled_and_connected() -> None:
    grid = bench.room_map(SIZE, seed=5)
    assert np.array_equal(grid, bench.room_map(SIZE, seed=5))
    assert not np.array_equal(grid, bench.room_map(SIZE, seed=6))
    assert set(np.unique(grid)) <= {0, 1, 2}
    border = np.concatenate([grid[0], grid[-1], grid[:, 0], grid[:, -1]])
    assert (border == 1).all()
    # Every free cell is reachable from the centre, also after one enlargement step.
    goal = bench.bench_map("rooms", grid).start
    for inflate in (0, 1):
        free = caplan.preprocess(grid, variant="PATHP+D", inflate=inflate) == 0
        field = caplan.goal_distance(grid, goal=goal, inflate=inflate)
        assert np.isfinite(field[free]).all()


def test_random_map_has_the_density_asked() -> None:
    grid = bench.random_map(256, 0.2, seed=1)
    assert set(np.unique(grid)) <= {0, 2}
    assert abs(float((grid == 2).mean()) - 0.2) < 0.01


def test_bench_maps_add_the_random_map_at_1024() -> None:
    names = [item.name for item in bench.bench_maps([SIZE], seed=0)]
    assert names == [f"rooms-{SIZE}"]
    bench_map = bench.bench_maps([SIZE])[0]
    height, width = bench_map.grid.shape
    for x, y in (bench_map.goal, bench_map.start, bench_map.target):
        assert 0 <= x < width and 0 <= y < height and bench_map.grid[y, x] == 0


def test_check_field_catches_a_wrong_field() -> None:
    grid = bench.room_map(SIZE, seed=2)
    goal = bench.bench_map("rooms", grid).goal
    field = caplan.goal_distance(grid, goal=goal)
    bench.check_field(field, field.copy(), "same")
    finite = np.argwhere(np.isfinite(field) & (field > 0))
    y, x = finite[len(finite) // 2]
    wrong = field.copy()
    wrong[y, x] += 0.5
    with pytest.raises(bench.AgreementError, match="differ"):
        bench.check_field(wrong, field, "one value off")
    unreached = field.copy()
    unreached[y, x] = math.inf
    with pytest.raises(bench.AgreementError, match="reachability"):
        bench.check_field(unreached, field, "one cell unreachable")
    with pytest.raises(bench.AgreementError, match="shape"):
        bench.check_field(field[1:], field, "cropped")


def test_path_cost_checks_the_steps() -> None:
    free = np.ones((3, 3), bool)
    assert bench.path_cost([(0, 0), (1, 1), (2, 1)], free, 1.0, 1.5) == 2.5
    with pytest.raises(bench.AgreementError, match="neighbour"):
        bench.path_cost([(0, 0), (2, 2)], free, 1.0, 1.5)
    free[1, 1] = False
    with pytest.raises(bench.AgreementError, match="blocked"):
        bench.path_cost([(0, 0), (1, 1)], free, 1.0, 1.5)


@pytest.mark.skipif(importlib.util.find_spec("tcod") is None, reason="tcod is not installed")
def test_caplan_field_equals_tcod_dijkstra2d_and_a_wrong_one_is_refused(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    bench_map = bench.bench_maps([SIZE], seed=3)[0]
    reference = bench.tcod_reference(bench_map.grid, bench_map.goal)
    bench.check_field(caplan.goal_distance(bench_map.grid, goal=bench_map.goal), reference, "ok")
    real = caplan.goal_distance

    def off_by_half(*args: object, **kwargs: object) -> np.ndarray:
        field = real(*args, **kwargs)
        field[np.isfinite(field) & (field > 3)] += 0.5
        return field

    monkeypatch.setattr(caplan, "goal_distance", off_by_half)
    with pytest.raises(bench.AgreementError):
        bench.field_rows(bench_map, ["tcod"], runs=1, memory=False)


def test_harness_times_caplan_and_every_installed_peer() -> None:
    installed, missing = bench.installed_peers()
    assert sorted(installed + missing) == sorted(bench.PEERS)
    report = bench.run_bench([SIZE], runs=1, tasks=("field", "route", "ecr"))
    assert report.installed == installed and report.missing == missing
    tools = {(row.task, row.tool) for row in report.rows}
    assert {("field", "caplan"), ("route", "caplan PATHP+D"), ("ecr", "caplan PATHP+D+S")} <= tools
    expected = {
        "tcod": {("field", "tcod.dijkstra2d"), ("field", "tcod.Dijkstra"), ("route", "tcod.AStar")},
        "scipy": {("field", "scipy.dijkstra")},
        "scikit-image": {("field", "skimage.MCP")},
        "pyastar2d": {("route", "pyastar2d")},
        "w9-pathfinding": {("field", "w9.Dijkstra"), ("route", "w9.AStar")},
    }
    for peer in installed:
        assert expected[peer] <= tools
    for peer in missing:
        assert not expected[peer] & tools
    for row in report.rows:
        # Every installed peer agrees with caplan on these maps, so every row is timed.
        assert row.timing is not None and row.agrees is not False, row
        assert row.timing.min <= row.timing.median <= row.timing.max
        assert row.timing.peak_mb is None or row.timing.peak_mb >= 0
    if "tcod" in installed:
        assert all(row.agrees for row in report.rows)


def test_without_peers_only_caplan_runs() -> None:
    report = bench.run_bench([SIZE], peers=[], runs=1, tasks=("field",), memory=False)
    assert [row.tool for row in report.rows] == ["caplan"]
    assert report.rows[0].note.startswith("unchecked")
    assert bench.fastest_peer_ratios(report.rows) == []


class _Clock:
    """A stand-in for ``time.perf_counter`` that only the timed call moves on."""

    def __init__(self, call_seconds: float) -> None:
        self.now = 0.0
        self.call_seconds = call_seconds
        self.calls = 0

    def __call__(self) -> float:
        return self.now

    def call(self) -> int:
        self.now += self.call_seconds
        self.calls += 1
        return self.calls


@pytest.mark.parametrize(
    ("call_seconds", "repeats", "timed"),
    [
        (0.3, bench.Repeats(runs=2, min_seconds=1.0), 4),  # 4 calls fill the second
        (2.0, bench.Repeats(runs=2, min_seconds=1.0), 2),  # slow calls: the count decides
        (0.001, bench.Repeats(runs=5, min_seconds=1.0, max_runs=50), 50),  # capped
        (0.001, bench.Repeats(runs=3), 3),
    ],
)
def test_fast_calls_run_until_the_minimum_time(
    monkeypatch: pytest.MonkeyPatch, call_seconds: float, repeats: bench.Repeats, timed: int
) -> None:
    clock = _Clock(call_seconds)
    monkeypatch.setattr(bench_timing.time, "perf_counter", clock)
    result, timing = bench.time_calls(clock.call, repeats)
    assert len(timing.runs) == timed
    assert result == timed + 1  # one warm-up call, then the timed ones
    assert timing.median == pytest.approx(call_seconds)


def test_json_report_structure() -> None:
    result = CliRunner().invoke(
        bench_cli.bench,
        [
            "--sizes",
            str(SIZE),
            "--runs",
            "1",
            "--min-time",
            "0",
            "--tasks",
            "field,route",
            "--json",
        ],
    )
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert set(data) == {"machine", "settings", "peers", "results", "ratios", "field_time_exponent"}
    assert data["settings"]["sizes"] == [SIZE]
    assert data["settings"]["runs"] == 1 and data["settings"]["min_seconds"] == 0
    assert set(data["peers"]) == {"installed", "missing"}
    assert {"cpu", "cores", "python", "numpy", "caplan", "peers"} <= set(data["machine"])
    for row in data["results"]:
        assert {"task", "map", "size", "tool", "agrees", "note"} <= set(row)
        if "median_s" in row:
            assert row["min_s"] <= row["median_s"] <= row["max_s"]
            assert row["runs"] == 1
    for entry in data["ratios"]:
        assert entry["ratio"] == pytest.approx(entry["fastest_peer_s"] / entry["median_s"])
        assert entry["task"] in ("field", "route")


def test_tables_and_missing_peers_are_listed() -> None:
    result = CliRunner().invoke(
        bench_cli.bench, ["--sizes", str(SIZE), "--runs", "1", "--tasks", "field", "--no-memory"]
    )
    assert result.exit_code == 0, result.output
    assert "goal-distance field" in result.stdout
    missing = bench.installed_peers()[1]
    if missing:
        assert "not installed" in result.stderr


def test_paper_workload_runs_in_the_core_and_as_a_command() -> None:
    rows = bench.paper_rows(seed=0, runs=1)
    assert [row.tool for row in rows] == ["caplan core", "caplan compare (command)"]
    assert all(row.agrees and row.timing is not None for row in rows)


@pytest.mark.parametrize(
    ("option", "value"), [("--peers", "fastpath"), ("--tasks", "sprint"), ("--sizes", "4")]
)
def test_bad_options_are_usage_errors(option: str, value: str) -> None:
    result = CliRunner().invoke(bench_cli.bench, [option, value, "--runs", "1"])
    assert result.exit_code == 2


@pytest.mark.parametrize(
    ("option", "value", "limit"),
    [
        ("--sizes", "7", "8 to 8192 cells a side"),
        ("--sizes", "100,8193", "8 to 8192 cells a side"),
        ("--sizes", "-5,100,100000", "8 to 8192 cells a side"),
        ("--sizes", ",", "at least 8 cells"),
        ("--runs", "0", "1<=x<=1000"),
        ("--runs", "1001", "1<=x<=1000"),
        ("--min-time", "-1", "0.0<=x<=600.0"),
        ("--min-time", "601", "0.0<=x<=600.0"),
        ("--min-time", "inf", "0.0<=x<=600.0"),
        ("--min-time", "nan", "from 0 to 600"),
        ("--seed", "-1", "x>=0"),
    ],
)
def test_sizes_runs_and_times_are_bounded_before_anything_runs(
    monkeypatch: pytest.MonkeyPatch, option: str, value: str, limit: str
) -> None:
    def never(*args: object, **kwargs: object) -> None:
        raise AssertionError("the benchmark ran")

    monkeypatch.setattr(bench_cli, "run_bench", never)
    monkeypatch.setattr(bench.maps, "room_map", never)
    result = CliRunner().invoke(bench_cli.bench, [option, value])
    assert result.exit_code == 2, result.output
    errors = [line for line in result.stderr.splitlines() if line.startswith("Error")]
    assert len(errors) == 1 and option in errors[0] and limit in errors[0], result.stderr


def test_the_limits_themselves_are_accepted(monkeypatch: pytest.MonkeyPatch) -> None:
    asked: dict[str, object] = {}

    def record(
        sizes: list[int], peers: list[str], repeats: bench.Repeats, *args: object, **kwargs: object
    ) -> bench.Report:
        asked.update(sizes=sizes, runs=repeats.runs, min_seconds=repeats.min_seconds)
        return bench.Report({}, [], [], [])

    monkeypatch.setattr(bench_cli, "run_bench", record)
    options = ["--sizes", "8,8192", "--runs", "1000", "--min-time", "600", "--json"]
    result = CliRunner().invoke(bench_cli.bench, options)
    assert result.exit_code == 0, result.output
    assert asked == {"sizes": [8, 8192], "runs": 1000, "min_seconds": 600.0}
    assert bench_cli.MAX_SIZE**2 == 64 * 2**20


def _fake_solver(
    task: str, tool: str, answer: Callable[[bench.BenchMap], object], diagonal: float = 1.5
) -> bench.Solver:
    """A solver whose timed call returns ``answer(bench_map)``, read as it is."""

    def prepare(query: bench.Query) -> bench.Prepared:
        return bench.Prepared(lambda: answer(query.bench), lambda result: result)

    return bench.Solver(task, tool, prepare, diagonal)


def _off_by_half(bench_map: bench.BenchMap) -> np.ndarray:
    field = caplan.goal_distance(bench_map.grid, goal=bench_map.goal)
    field[np.isfinite(field) & (field > 3)] += 0.5
    return field


def _breaks(bench_map: bench.BenchMap) -> None:
    raise RuntimeError("out of fuel")


FAKES = (
    bench.Adapter(
        "fake planner",
        "fake-planner",
        "caplan",
        (
            _fake_solver(
                "field",
                "fake.field",
                lambda bench_map: caplan.goal_distance(bench_map.grid, goal=bench_map.goal),
            ),
            _fake_solver(
                "field",
                "fake.unit",
                lambda bench_map: {
                    bench_map.start: float(
                        caplan.goal_distance(bench_map.grid, goal=bench_map.goal, kd=1.0)[
                            bench_map.start[1], bench_map.start[0]
                        ]
                    )
                },
                diagonal=1.0,
            ),
            _fake_solver("field", "fake.wrong", _off_by_half),
            _fake_solver("field", "fake.broken", _breaks),
            _fake_solver(
                "route",
                "fake.route",
                lambda bench_map: (
                    caplan.plan(
                        bench_map.grid, bench_map.start, bench_map.target, "PATHP+D", inflate=0
                    ).route
                ),
            ),
            _fake_solver(
                "route",
                "fake.detour",
                lambda bench_map: (
                    caplan.plan(
                        bench_map.grid, bench_map.start, bench_map.target, "PATHP", inflate=0
                    ).route
                ),
            ),
        ),
    ),
    bench.Adapter("absent planner", "absent-planner", "caplan_no_such_module", ()),
)


def test_a_peer_is_one_adapter_and_its_answers_are_checked() -> None:
    report = bench.run_bench(
        [SIZE],
        peers=["fake-planner", "absent-planner"],
        runs=1,
        tasks=("field", "route"),
        memory=False,
        adapters=FAKES,
    )
    assert (report.installed, report.missing) == (["fake-planner"], ["absent-planner"])
    rows = {row.tool: row for row in report.rows}
    assert [row.tool for row in report.rows] == [
        "caplan",
        "fake.field",
        "fake.unit",
        "fake.wrong",
        "fake.broken",
        "caplan PATHP+D",
        "fake.route",
        "fake.detour",
    ]
    for tool in ("fake.field", "fake.unit", "fake.route"):
        assert rows[tool].agrees is True and rows[tool].timing is not None, rows[tool]
    assert rows["fake.wrong"].agrees is False and rows["fake.wrong"].timing is None
    assert rows["fake.wrong"].note.startswith("disagrees: fake.wrong: ")
    assert rows["fake.broken"].note == "failed: RuntimeError: out of fuel"
    # PATHP's route (diagonals cost 1) is not the cheapest with diagonals of 1.5.
    assert rows["fake.detour"].agrees is False and "cost" in rows["fake.detour"].note
    ratios = bench.fastest_peer_ratios(report.rows)
    assert {entry["fastest_peer"] for entry in ratios} <= {"fake.field", "fake.unit", "fake.route"}
    with pytest.raises(ValueError, match="unknown peers"):
        bench.run_bench([SIZE], peers=["tcod"], runs=1, adapters=FAKES)


def test_the_registry_has_one_adapter_a_peer_and_known_tasks() -> None:
    assert bench.PEERS == ("tcod", "scipy", "scikit-image", "pyastar2d", "w9-pathfinding")
    assert {adapter.package for adapter in bench.ADAPTERS} == set(bench.PEERS)
    tools = [solver.tool for adapter in bench.ADAPTERS for solver in adapter.solvers]
    assert len(tools) == len(set(tools))
    with pytest.raises(ValueError, match="field, route"):
        bench.Solver("sprint", "fake", lambda query: bench.Prepared(int, int))


def test_dynamic_rows_time_every_planner_after_the_costs_agree() -> None:
    from caplan.bench.maps import bench_map, room_map

    rows = bench.dynamic_rows(
        bench_map("rooms-64", room_map(64, seed=1)), seed=3, runs=1, events=30
    )
    assert [row.tool for row in rows] == [
        "Planner.route",
        "Planner.plan",
        "D* Lite",
        "from scratch",
    ]
    medians = {row.tool: row.timing.median for row in rows}
    means = {row.tool: row.extra["mean_s"] for row in rows}
    for row in rows:
        extra = row.extra
        assert row.agrees and len(row.timing.runs) == extra["events"] == 30
        assert row.timing.min <= extra["mean_s"] <= row.timing.max
        assert extra["times_faster_than_scratch"] == pytest.approx(
            medians["from scratch"] / medians[row.tool]
        )
        assert extra["times_faster_than_d_star_lite"] == pytest.approx(
            medians["D* Lite"] / medians[row.tool]
        )
        assert extra["mean_times_faster_than_d_star_lite"] == pytest.approx(
            means["D* Lite"] / means[row.tool]
        )
    assert rows[0].extra["memory_over_field"] > 0


def test_the_dynamic_task_runs_from_the_command_line() -> None:
    arguments = ["--sizes", str(SIZE), "--runs", "1", "--min-time", "0", "--tasks", "dynamic"]
    result = CliRunner().invoke(bench_cli.bench, [*arguments, "--peers", "none"])
    assert result.exit_code == 0, result.output
    assert "x D* mean" in result.stdout and "D* Lite" in result.stdout
