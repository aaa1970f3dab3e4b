"""Moving obstacles in simulations: obstacle files, doors that close and open, carts
and walkers, what the camera shows the planner, the pictures and the command line."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner
from PIL import Image

import caplan
from caplan import render
from caplan.cli import main
from caplan.obstacles import (
    MovingObstacle,
    obstacle_from_dict,
    obstacles_from_data,
    obstacles_to_data,
    read_obstacles,
)
from caplan.render.colours import TRAJECTORY_COLOURS
from caplan.simulate import simulate

CELL = 0.07


def split_room() -> np.ndarray:
    """A 24 x 9 room split by a wall at x = 11 with a 3-cell doorway, rows 3 to 5."""
    grid = np.zeros((9, 24), np.uint8)
    grid[[0, -1], :] = 1
    grid[:, [0, -1]] = 1
    grid[:, 11] = 1
    grid[3:6, 11] = 0
    return grid


START, GOAL = (3, 4), (20, 4)


def door(**changes: object) -> MovingObstacle:
    """A 1 x 3 door standing in the doorway; ``changes`` replace its fields."""
    fields: dict[str, object] = {
        "size": [1, 3],
        "waypoints": [[11, 3]],
        "speed": 0.05,
        "loop": False,
        "delay": 0,
    }
    fields.update(changes)
    return obstacle_from_dict(fields)


def ideal(grid: np.ndarray, **settings: object) -> caplan.simulate.Simulation:
    return simulate(grid, START, GOAL, cell_size=CELL, noise="none", inflate=0, **settings)


# Obstacle files ----------------------------------------------------------------------


def test_an_obstacle_file_round_trips(tmp_path: Path) -> None:
    obstacles = [door(), door(waypoints=[[2, 1], [6, 1.5]], loop=True, delay=2.5, speed=0.3)]
    path = tmp_path / "obstacles.json"
    path.write_text(json.dumps(obstacles_to_data(obstacles)))
    read = read_obstacles(path)
    assert read == obstacles
    assert read[1].waypoints == [(2.0, 1.0), (6.0, 1.5)]
    assert (read[1].loop, read[1].delay, read[1].speed) == (True, 2.5, 0.3)


@pytest.mark.parametrize(
    ("data", "match"),
    [
        ([], r'expected an object \{"obstacles"'),
        ({"obstacles": [], "units": "m"}, "and nothing else"),
        ({"obstacles": {}}, "obstacles must be a list"),
        ({"obstacles": [3]}, "moving obstacle 1 must be an object"),
        ({"obstacles": [{"size": [1, 1], "waypoints": [[0, 0]], "sped": 1}]}, "unknown key 'sped'"),
        ({"obstacles": [{"size": [1, 1], "waypoints": [[0, 0]]}]}, "has no 'speed'"),
        ({"obstacles": [{"size": [0, 1], "waypoints": [[0, 0]], "speed": 1}]}, "at least 1 x 1"),
        ({"obstacles": [{"size": [1.5, 1], "waypoints": [[0, 0]], "speed": 1}]}, "two whole"),
        ({"obstacles": [{"size": [1, 1], "waypoints": [], "speed": 1}]}, "non-empty list"),
        ({"obstacles": [{"size": [1, 1], "waypoints": [[0]], "speed": 1}]}, "waypoint 1 must"),
        ({"obstacles": [{"size": [1, 1], "waypoints": [[0, "a"]], "speed": 1}]}, "y must be a"),
        ({"obstacles": [{"size": [1, 1], "waypoints": [[-1, 0]], "speed": 1}]}, "at least 0"),
        ({"obstacles": [{"size": [1, 1], "waypoints": [[0, 0]], "speed": 0}]}, "positive"),
        ({"obstacles": [{"size": [1, 1], "waypoints": [[0, 0]], "speed": True}]}, "a number"),
        ({"obstacles": [{"size": [1, 1], "waypoints": [[0, 0]], "speed": 1, "delay": -2}]}, "dela"),
        ({"obstacles": [{"size": [1, 1], "waypoints": [[0, 0]], "speed": 1, "loop": 1}]}, "loop"),
    ],
)
def test_bad_obstacle_data_is_one_clear_error(data: object, match: str) -> None:
    with pytest.raises(caplan.ParameterError, match=match) as caught:
        obstacles_from_data(data, "doors.json")
    assert "\n" not in str(caught.value)


def test_the_core_s_checks_name_the_file_and_the_obstacle() -> None:
    entry = {"size": [1, 1], "waypoints": [[0, 0], [1e300, 0]], "speed": 1}
    with pytest.raises(caplan.ParameterError) as caught:
        obstacles_from_data({"obstacles": [entry, entry]}, "doors.json")
    message = str(caught.value)
    assert message.startswith("doors.json: moving obstacle 1: at waypoint (1e300, 0)")
    assert len(message) < 200


def test_unreadable_and_non_json_files_are_refused(tmp_path: Path) -> None:
    with pytest.raises(caplan.ParameterError, match="cannot read the obstacles"):
        read_obstacles(tmp_path / "missing.json")
    bad = tmp_path / "bad.json"
    bad.write_text('{"obstacles": [')
    with pytest.raises(caplan.ParameterError, match="not JSON"):
        read_obstacles(bad)
    nan = tmp_path / "nan.json"
    nan.write_text('{"obstacles": [{"size": [1, 1], "waypoints": [[NaN, 0]], "speed": 1}]}')
    with pytest.raises(caplan.ParameterError, match="must be finite"):
        read_obstacles(nan)


def test_too_many_obstacles_are_refused_before_any_is_built(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    monkeypatch.setattr("caplan.obstacles.MAX_OBSTACLES", 2)
    entry = {"size": [1, 1], "waypoints": [[0, 0]], "speed": 1}
    with pytest.raises(caplan.ParameterError, match="over the limit of 2"):
        obstacles_from_data({"obstacles": [entry] * 3})


# Runs among moving obstacles ---------------------------------------------------------


def test_a_door_that_stays_shut_leaves_the_robot_blocked_after_the_timeout() -> None:
    run = ideal(split_room(), obstacles=[door()], blocked_timeout=4.0)
    assert run.outcome == "blocked"
    assert not run.reached
    assert run.summary.moves == 0
    assert run.summary.waiting_time == pytest.approx(4.0, abs=0.2)
    # The same wall as part of the map is no route at once: nothing moves to wait for.
    closed = split_room()
    closed[3:6, 11] = 1
    assert ideal(closed).outcome == "no route"


def test_the_robot_waits_for_a_door_to_open_and_drives_through() -> None:
    # Shut for 6 s, then it slides up into the wall in 3 cells at 5 cm/s.
    opening = door(waypoints=[[11, 3], [11, 0]], delay=6.0)
    run = ideal(split_room(), obstacles=[opening])
    assert run.outcome == "reached", run.summary.to_dict()
    assert run.summary.waiting_time > 4.0
    assert run.summary.contacts == 0
    # Every move was made after the door had opened enough for the robot's cell.
    moving = run.times[run.phases != 0]
    assert moving.min() > 6.0


def test_a_door_closing_ahead_of_the_robot_stops_it_before_the_doorway() -> None:
    # Open above the doorway, it slides down and shuts it while the robot approaches.
    closing = door(waypoints=[[11, 0], [11, 3]], speed=0.07, delay=2.0)
    run = ideal(split_room(), obstacles=[closing], blocked_timeout=3.0)
    assert run.outcome == "blocked"
    assert run.summary.moves > 0
    # It never got past the door; between two camera fixes it may bump into it, a
    # contact with a moving obstacle, not with the map.
    assert run.poses[:, 0].max() < 11 * CELL
    assert run.summary.contacts == 0


def test_contacts_with_a_cart_are_counted_apart_from_walls() -> None:
    cart = obstacle_from_dict(
        {"size": [2, 2], "waypoints": [[15, 1], [15, 6]], "speed": 0.3, "loop": True}
    )
    controller = caplan.simulate.Controller().replace(replan_every=50)
    run = ideal(split_room(), obstacles=[cart], controller=controller)
    assert run.summary.contacts == 0
    assert run.summary.mover_contacts > 0
    assert run.summary.mover_contact_time > 0
    assert {contact.mover for contact in run.contacts} == {0}
    assert run.to_dict()["contacts"][0]["mover"] == 0


def test_walkers_are_seeded_and_start_clear_of_the_robot() -> None:
    grid = np.zeros((40, 60), np.uint8)
    grid[[0, -1], :] = 1
    grid[:, [0, -1]] = 1
    runs = [
        simulate(grid, (3, 3), (55, 35), cell_size=0.05, people=3, seed=seed, max_time=60)
        for seed in (4, 4, 5)
    ]
    assert runs[0].to_dict() == runs[1].to_dict()
    assert [walker.to_dict() for walker in runs[0].movers] != [
        walker.to_dict() for walker in runs[2].movers
    ]
    side = int(np.ceil(0.45 / 0.05))
    for walker in runs[0].movers:
        assert walker.size == (side, side)
        assert walker.loop
        x, y = walker.waypoints[0]
        assert not (x <= 3 < x + side and y <= 3 < y + side)


def test_movers_at_gives_the_rectangles_in_metres() -> None:
    cart = obstacle_from_dict({"size": [2, 1], "waypoints": [[2, 1], [8, 1]], "speed": 0.07})
    run = ideal(split_room(), obstacles=[cart], max_time=5)
    where = run.movers_at([0.0, 1.0, 100.0])
    assert where.shape == (3, 1, 4)
    np.testing.assert_allclose(where[0, 0], np.array([2, 1, 4, 2]) * CELL)
    np.testing.assert_allclose(where[1, 0], np.array([3, 1, 5, 2]) * CELL)
    np.testing.assert_allclose(where[2, 0], np.array([8, 1, 10, 2]) * CELL)


def test_bad_moving_obstacles_are_refused() -> None:
    outside = door(waypoints=[[23.5, 3]])
    with pytest.raises(caplan.ParameterError, match="moving obstacle 1: at waypoint"):
        ideal(split_room(), obstacles=[outside])
    with pytest.raises(TypeError, match="MovingObstacle"):
        ideal(split_room(), obstacles=[{"size": [1, 1]}])
    with pytest.raises(caplan.ParameterError, match="people must be"):
        ideal(split_room(), people=-1)
    with pytest.raises(caplan.ParameterError, match="blocked_timeout"):
        ideal(split_room(), obstacles=[door()], blocked_timeout=0)
    corridor = np.zeros((5, 24), np.uint8)  # 5 rows of 7 cm: no room for a person
    with pytest.raises(caplan.ParameterError, match="fits a person"):
        simulate(corridor, (1, 2), (20, 2), cell_size=CELL, people=1)


# Pictures and the command line -------------------------------------------------------


def _blue(image: Image.Image) -> np.ndarray:
    return (np.asarray(image.convert("RGB")) == TRAJECTORY_COLOURS["moving obstacle"]).all(axis=-1)


def test_pictures_draw_the_obstacles_where_they_stand() -> None:
    cart = obstacle_from_dict({"size": [2, 1], "waypoints": [[13, 1], [20, 1]], "speed": 0.07})
    run = ideal(split_room(), obstacles=[cart])
    picture = render.render_trajectory(split_room(), run, scale=10, labels=False)
    blue = _blue(picture)
    # At the end of the run the cart stands at its last waypoint, x 20 to 21, row 1.
    assert blue[12:18, 202:218].all()
    assert not blue[12:18, 132:148].any()
    frames = render.render_animation(split_room(), run, frames=4, scale=10)
    assert _blue(frames[0])[12:18, 132:148].all()
    assert _blue(frames[-1])[12:18, 202:218].all()


def _write_map(tmp_path: Path) -> Path:
    path = tmp_path / "split.txt"
    rows = ["".join("#" if cell else "." for cell in row) for row in split_room()]
    path.write_text("\n".join(rows) + "\n")
    return path


def test_cli_simulate_with_obstacles_and_people(tmp_path: Path) -> None:
    obstacles = tmp_path / "door.json"
    shut = obstacles_to_data([door()])
    obstacles.write_text(json.dumps(shut))
    common = [
        "simulate",
        str(_write_map(tmp_path)),
        "--start",
        "3,4",
        "--goal",
        "20,4",
        "--cell",
        "0.07",
        "--inflate",
        "0",
        "--noise",
        "none",
        "--obstacles",
        str(obstacles),
        "--blocked-timeout",
        "2",
    ]
    result = CliRunner().invoke(main, [*common, "--json"])
    assert result.exit_code == 1, result.output
    report = json.loads(result.stdout)
    assert report["obstacles"] == shut["obstacles"]
    assert report["runs"][0]["outcome"] == "blocked"
    assert report["runs"][0]["movers"] == shut["obstacles"]
    assert report["runs"][0]["summary"]["waiting_time"] > 1.9
    table = CliRunner().invoke(main, common)
    assert "blocked" in table.stdout
    assert "moving obstacles" in table.stdout


def test_cli_refuses_bad_obstacle_files_in_one_line(tmp_path: Path) -> None:
    obstacles = tmp_path / "door.json"
    obstacles.write_text('{"obstacles": [{"size": [1, 3], "waypoints": [[11, 3]], "speeed": 1}]}')
    arguments = ["simulate", str(_write_map(tmp_path)), "--start", "3,4", "--goal", "20,4"]
    result = CliRunner().invoke(main, [*arguments, "--obstacles", str(obstacles)])
    assert result.exit_code == 2
    assert "unknown key 'speeed'" in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1
    outside = tmp_path / "outside.json"
    outside.write_text(json.dumps(obstacles_to_data([door(waypoints=[[30, 3]])])))
    result = CliRunner().invoke(main, [*arguments, "--obstacles", str(outside)])
    assert result.exit_code == 2
    assert f"{outside}: moving obstacle 1: at waypoint (30, 3)" in result.stderr
    assert "leave the 24 x 9 map" in result.stderr
    result = CliRunner().invoke(main, [*arguments, "--obstacles", str(tmp_path / "none.json")])
    assert result.exit_code == 2
    assert len(result.stderr.strip().splitlines()) == 1


def test_the_bundled_door_on_e1_is_gone_round() -> None:
    maps = Path(__file__).resolve().parents[2] / "maps"
    e1 = caplan.load_map(maps / "E1.png")
    (shut,) = read_obstacles(maps / "E1-door.json")
    run = simulate(e1.grid, e1.start, e1.goal, obstacles=[shut], noise="none")
    assert run.outcome == "reached"
    assert run.summary.contacts == 0
    # The first route ran where the door shuts; the driven path goes round it.
    door = run.movers_at([float(run.times[-1])])[0, 0] / run.cell_size
    first = run.route
    across = (first[:, 0] == door[0]) & (first[:, 1] >= door[1]) & (first[:, 1] < door[3])
    assert across.any()
    cells = np.floor(run.poses[:, :2] / run.cell_size)
    inside = (cells[:, 0] == door[0]) & (cells[:, 1] >= door[1]) & (cells[:, 1] < door[3])
    assert not inside[run.times > shut.delay + 10].any()
    assert run.summary.distance > run.summary.planned_length
