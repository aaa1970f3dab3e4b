"""The navigation simulation: the robot, the controller, the error model, the world.

The kinematics are checked against an independent integrator (RK4 on the unicycle
equations, in numpy) within 1e-9 m and 1e-9 rad over a whole run on E3.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner
from PIL import Image

import caplan
from caplan import render
from caplan.cli import main
from caplan.simulate import (
    Controller,
    Noise,
    Robot,
    Slip,
    navigator,
    simulate,
    spread,
)

MAPS = Path(__file__).resolve().parents[2] / "maps"
E3 = caplan.load_map(MAPS / "E3.png")
EPUCK = Robot()


@pytest.fixture(scope="module")
def cli() -> object:
    """The ``caplan`` group, the navigation commands on it."""
    return main


def room(width: int = 16, height: int = 11) -> np.ndarray:
    """A room with a wall border and a 2 x 3 block of obstacles in the middle."""
    grid = np.zeros((height, width), np.uint8)
    grid[[0, -1], :] = 1
    grid[:, [0, -1]] = 1
    grid[4:7, 7:9] = 2
    return grid


def centre(cell: tuple[int, int], size: float = 0.07) -> np.ndarray:
    return (np.asarray(cell, dtype=float) + 0.5) * size


# Done means ------------------------------------------------------------------------


@pytest.mark.parametrize("variant", caplan.VARIANTS)
def test_an_ideal_robot_reaches_the_goal_centre_without_contact(variant: str) -> None:
    run = simulate(E3.grid, E3.start, E3.goal, variant, cell_size=E3.cell_size, noise="none")
    assert run.outcome == "reached"
    assert run.summary.contacts == 0 and run.summary.first_contact is None
    error = np.hypot(*(run.poses[-1, :2] - centre(E3.goal)))
    assert error < 0.001
    assert run.summary.final_error == pytest.approx(error)
    # It drove the planned route: every rotation of the plan, nothing more.
    assert run.summary.rotations == run.planned.rotations
    assert run.summary.moves == run.planned.moves
    assert run.summary.distance == pytest.approx(run.planned.length, rel=1e-3)
    assert run.summary.deviation_max < 0.001
    assert run.summary.travel_time == pytest.approx(
        run.summary.turning_time + run.summary.driving_time
    )


def test_a_route_forced_through_a_wall_reports_contacts() -> None:
    grid = room()
    route = np.array([(x, 5) for x in range(2, 14)])
    for contact in ("slide", "stop"):
        run = simulate(grid, (2, 5), (13, 5), route=route, noise="none", contact=contact)
        assert run.summary.contacts >= 1, contact
        assert run.contacts[0].cell == (7, 5)
        # The disc's front meets the obstacle's side at x = 7 cells.
        meets = (7 * 0.07 - EPUCK.diameter / 2 - 2.5 * 0.07) / EPUCK.max_speed
        assert run.summary.first_contact == pytest.approx(meets, abs=0.05)
        assert run.poses[:, 0].max() <= 7 * 0.07 - EPUCK.diameter / 2 + 1e-6
        assert run.touching.any()
        assert run.outcome == "missed"
        # The odometry believes it drove through.
        assert run.odometry[-1, 0] == pytest.approx(centre((13, 5))[0], abs=0.001)
        assert run.summary.drift_final > 0.3


def test_replanning_recovers_from_injected_slip_that_a_never_replanning_run_does_not() -> None:
    grid = room()
    kick = [Slip(time=1.0, dy=0.02, dtheta_deg=25.0)]
    replanning = simulate(grid, (2, 2), (13, 2), noise="none", slips=kick)
    assert replanning.outcome == "reached"
    assert replanning.summary.final_error < 0.001
    assert replanning.summary.plans > 1
    never = simulate(
        grid, (2, 2), (13, 2), noise="none", slips=kick, controller=Controller(replan_every=0)
    )
    assert never.outcome != "reached"
    assert never.summary.plans == 1
    assert never.summary.final_error > 0.07
    assert never.summary.drift_final > 0.07


def test_the_same_seed_gives_the_same_run() -> None:
    a = simulate(E3.grid, E3.start, E3.goal, cell_size=0.07, noise="high", seed=5)
    b = simulate(E3.grid, E3.start, E3.goal, cell_size=0.07, noise="high", seed=5)
    assert a.to_dict(trajectory=True) == b.to_dict(trajectory=True)
    np.testing.assert_array_equal(a.poses, b.poses)
    c = simulate(E3.grid, E3.start, E3.goal, cell_size=0.07, noise="high", seed=6)
    assert not np.array_equal(a.poses[: len(c.poses)], c.poses[: len(a.poses)])
    assert a.wheels != c.wheels


def _rk4_poses(start: np.ndarray, left: np.ndarray, right: np.ndarray, dt: float) -> np.ndarray:
    """An independent integrator: x' = v cos θ, y' = v sin θ, θ' = ω with the wheel
    speeds held over each step, four classical Runge-Kutta sub-steps per control step,
    vectorised over the steps (θ is linear in time within a step, so each step's
    increments need only its initial θ)."""
    v = (left + right) / 2
    omega = (left - right) / EPUCK.axle  # y grows downwards: the left wheel turns +θ
    theta = start[2] + np.concatenate([[0.0], np.cumsum(omega * dt)])
    substeps, h = 4, dt / 4
    dx = np.zeros_like(v)
    dy = np.zeros_like(v)
    for k in range(substeps):
        t = k * h
        thetas = [theta[:-1] + omega * (t + f * h) for f in (0.0, 0.5, 0.5, 1.0)]
        slopes_x = [v * np.cos(angle) for angle in thetas]
        slopes_y = [v * np.sin(angle) for angle in thetas]
        dx += h / 6 * (slopes_x[0] + 2 * slopes_x[1] + 2 * slopes_x[2] + slopes_x[3])
        dy += h / 6 * (slopes_y[0] + 2 * slopes_y[1] + 2 * slopes_y[2] + slopes_y[3])
    x = start[0] + np.concatenate([[0.0], np.cumsum(dx)])
    y = start[1] + np.concatenate([[0.0], np.cumsum(dy)])
    return np.stack([x, y, theta], axis=1)


def test_a_noise_free_run_agrees_with_an_independent_integrator() -> None:
    """Tolerance 1e-9 m and 1e-9 rad over the whole run (about 5200 control steps)."""
    for replan in (5, 0):
        run = simulate(
            E3.grid,
            E3.start,
            E3.goal,
            cell_size=E3.cell_size,
            noise="none",
            controller=Controller(replan_every=replan),
        )
        assert run.summary.contacts == 0
        dt = Controller().control_period
        speeds = run.wheel_speeds[:-1] * EPUCK.wheel_radius
        poses = _rk4_poses(run.poses[0], speeds[:, 0], speeds[:, 1], dt)
        np.testing.assert_allclose(poses[:, :2], run.poses[:, :2], rtol=0, atol=1e-9)
        np.testing.assert_allclose(poses[:, 2], run.poses[:, 2], rtol=0, atol=1e-9)
        np.testing.assert_allclose(np.diff(run.times), dt, rtol=0, atol=1e-9)
    # Without fixes the odometry is the encoders alone: the same integration of the
    # wheel angles rounded to whole encoder steps.
    step = 2 * math.pi / EPUCK.encoder_steps
    shafts = np.concatenate([[[0.0, 0.0]], np.cumsum(run.wheel_speeds[:-1] * dt, axis=0)])
    readings = np.round(shafts / step) * step
    rolled = np.diff(readings, axis=0) * EPUCK.wheel_radius / dt
    odometry = _rk4_poses(run.odometry[0], rolled[:, 0], rolled[:, 1], dt)
    np.testing.assert_allclose(odometry, run.odometry, rtol=0, atol=1e-9)


# Models ----------------------------------------------------------------------------


def test_noise_makes_the_odometry_drift_and_replanning_bounds_it() -> None:
    options = {"cell_size": 0.07, "noise": "medium", "runs": 4}
    replanning = simulate(E3.grid, E3.start, E3.goal, **options)
    never = simulate(E3.grid, E3.start, E3.goal, controller=Controller(replan_every=0), **options)
    assert all(run.reached for run in replanning)
    assert max(run.summary.drift_max for run in replanning) < 0.05
    # Without fixes the drift grows over the 19 m: the robot gets lost and hits walls.
    assert all(run.outcome == "missed" for run in never)
    assert min(run.summary.drift_final for run in never) > 0.1
    assert any(run.summary.contacts for run in never)
    assert {run.seed for run in replanning} == {0, 1, 2, 3}
    # The systematic errors are drawn per run, around the nominal constants.
    radii = [run.wheels["left_radius"] for run in replanning]
    assert len(set(radii)) == 4
    assert all(abs(r / EPUCK.wheel_radius - 1) < 0.1 for r in radii)


def test_slip_grows_with_the_distance_rolled() -> None:
    """Slip alone (no systematic error, no replanning) on a straight 11-cell drive: the
    spread of the final along-track position follows k·sqrt(d) per wheel."""
    grid = np.zeros((3, 14), np.uint8)
    noise = Noise(slip=0.004, wheel_radius=0, axle=0, camera_position=0, camera_heading_deg=0)
    runs = simulate(
        grid,
        (1, 1),
        (12, 1),
        noise=noise,
        runs=200,
        controller=Controller(replan_every=0),
        route=np.array([(1, 1), (12, 1)]),
    )
    along = np.array([run.poses[-1, 0] for run in runs])
    distance = 11 * 0.07
    # Mean of two independent wheels: k·sqrt(d)/sqrt(2).
    expected = noise.slip * math.sqrt(distance) / math.sqrt(2)
    assert np.std(along) == pytest.approx(expected, rel=0.2)


def test_a_stop_contact_keeps_the_robot_against_the_wall() -> None:
    grid = room()
    run = simulate(
        grid, (2, 5), (5, 5), route=np.array([(2, 5), (5, 5)]), noise="none", contact="stop"
    )
    # No wall in the way: a clean run, then through a wall: stopped at it.
    assert run.summary.contacts == 0
    blocked = simulate(
        grid, (5, 5), (10, 5), route=np.array([(5, 5), (10, 5)]), noise="none", contact="stop"
    )
    assert blocked.summary.contacts == 1
    last = blocked.poses[-1, 0]
    assert last == pytest.approx(7 * 0.07 - EPUCK.diameter / 2, abs=0.0006)


def test_no_route_is_a_result_not_an_error() -> None:
    grid = np.zeros((5, 9), np.uint8)
    grid[:, 4] = 1
    run = simulate(grid, (1, 2), (7, 2), noise="none")
    assert run.outcome == "no route" and not run.reached
    assert run.route is None and run.plans == ()
    assert len(run.times) == 1


def test_runs_report_their_spread() -> None:
    runs = simulate(E3.grid, E3.start, E3.goal, cell_size=0.07, runs=3, seed=10)
    assert [run.seed for run in runs] == [10, 11, 12]
    summary = spread(runs)
    assert summary["runs"] == 3 and summary["reached"] == 3
    times = [run.summary.travel_time for run in runs]
    assert summary["travel_time"]["mean"] == pytest.approx(np.mean(times))
    assert summary["travel_time"]["std"] == pytest.approx(np.std(times))
    assert summary["first_contact"] is None
    json.dumps(summary)


def test_the_defaults_are_the_e_puck_and_the_medium_model() -> None:
    assert Robot().to_dict() == {
        "wheel_radius": 0.0205,
        "axle": 0.052,
        "encoder_steps": 1000,
        "max_wheel_speed": 6.28,
        "diameter": 0.071,
    }
    assert Robot().max_speed == pytest.approx(0.12874)
    assert Noise() == Noise.preset("medium")
    assert Noise.preset("high").to_dict() == pytest.approx(
        {key: 2 * value for key, value in Noise().to_dict().items()}
    )
    assert Noise.preset("none").to_dict() == dict.fromkeys(Noise().to_dict(), 0.0)
    controller = Controller()
    assert (controller.replan_every, controller.turn_threshold_deg) == (5, 10.0)
    assert controller.replace(replan_every=0).replan_every == 0
    with pytest.raises(TypeError, match="speed"):
        controller.replace(speed=1.0)


@pytest.mark.parametrize(
    ("options", "error", "match"),
    [
        (lambda: {"robot": Robot(axle=0.0)}, caplan.ParameterError, "axle"),
        (lambda: {"controller": Controller(drive_speed=7.0)}, ValueError, "top wheel speed"),
        (lambda: {"contact": "bounce"}, ValueError, "contact"),
        (lambda: {"noise": "wild"}, ValueError, "noise model"),
        (lambda: {"noise": Noise(axle=0.5)}, caplan.ParameterError, "axle error"),
        (lambda: {"max_time": 0.0}, ValueError, "time limit"),
        (lambda: {"route": np.array([(2, 2), (3, 3)])}, ValueError, "route"),
        (lambda: {"route": [(2.5, 2)]}, TypeError, "route"),
        (lambda: {"runs": 0}, ValueError, "runs"),
    ],
)
def test_bad_options_are_refused(options: object, error: type, match: str) -> None:
    with pytest.raises(error, match=match):
        simulate(room(), (2, 2), (13, 8), **options())


def test_endpoints_are_checked() -> None:
    with pytest.raises(caplan.EndpointError):
        simulate(room(), (0, 0), (13, 8))


def test_the_navigator_drives_like_the_simulation() -> None:
    """The navigator alone, fed with exact encoder readings, issues the simulation's
    first wheel commands."""
    run = simulate(E3.grid, E3.start, E3.goal, cell_size=0.07, noise="none")
    nav = navigator(E3.grid, E3.start, E3.goal, cell_size=0.07)
    nav.encoders(0.0, 0.0)
    assert nav.next_action() == "wheels"
    np.testing.assert_allclose(nav.wheels, run.wheel_speeds[0])
    assert nav.route.tolist() == run.route.tolist()
    assert nav.estimate == pytest.approx(tuple(run.poses[0]))


# Pictures and the command line -----------------------------------------------------


def test_the_trajectory_picture_shows_the_route_and_the_path() -> None:
    run = simulate(E3.grid, E3.start, E3.goal, cell_size=0.07, seed=1)
    lattice = caplan.plan(E3.grid, E3.start, E3.goal).lattice
    image = render.render_trajectory(lattice, run, scale=6)
    assert image.width >= 70 * 6 and image.height > 45 * 6
    pixels = np.asarray(image)[: 45 * 6]
    orange = (pixels == render.TRAJECTORY_COLOURS["driven"]).all(axis=-1)
    assert orange.sum() > 500
    several = render.render_trajectory(lattice, [run, run], scale=6, labels=False)
    assert several.size == (420, 270)
    frames = render.render_animation(lattice, run, frames=6, scale=4)
    assert len(frames) == 6 and len({frame.size for frame in frames}) == 1


def test_cli_simulate_json(cli: object) -> None:
    result = CliRunner().invoke(
        cli, ["simulate", str(MAPS / "E3.png"), "--json", "--noise", "none"]
    )
    assert result.exit_code == 0, result.output
    report = json.loads(result.output)
    assert report["map"]["cell_size"] == pytest.approx(0.07)
    assert report["robot"] == Robot().to_dict()
    (only,) = report["runs"]
    assert only["reached"] and only["summary"]["contacts"] == 0
    assert only["plans"][0]["route"][0] == list(E3.start)
    assert report["spread"]["reached"] == 1


def test_cli_simulate_tables_pictures_and_overwrite(cli: object, tmp_path: Path) -> None:
    picture, animation = tmp_path / "run.png", tmp_path / "run.gif"
    arguments = ["simulate", str(MAPS / "demo.png"), "--runs", "3", "-o", str(picture)]
    result = CliRunner().invoke(cli, [*arguments, "--animate", str(animation)])
    assert result.exit_code == 0, result.output
    assert "spread over 3 runs" in result.output
    with Image.open(picture) as image:
        assert image.size[0] >= 40 * 16
    with Image.open(animation) as gif:
        assert gif.n_frames > 10
    again = CliRunner().invoke(cli, arguments)
    assert again.exit_code == 2
    assert "--overwrite" in again.output
    forced = CliRunner().invoke(cli, [*arguments, "--overwrite", "--axle", "0.05"])
    assert forced.exit_code == 0, forced.output


def test_cli_simulate_bad_input_is_one_line(cli: object) -> None:
    for arguments in (
        ["--start", "0,0"],
        ["--cell", "-1"],
        ["--wheel-radius", "0"],
        ["--start", "x"],
    ):
        result = CliRunner().invoke(cli, ["simulate", str(MAPS / "E3.png"), *arguments])
        assert result.exit_code == 2, (arguments, result.output)
        assert len(result.output.strip().splitlines()) == 1, result.output


def test_cli_simulate_exit_code_1_when_the_goal_is_missed(cli: object, tmp_path: Path) -> None:
    grid = np.zeros((5, 9), np.uint8)
    grid[:, 4] = 1
    path = tmp_path / "split.txt"
    path.write_text("\n".join("".join(".#"[cell] for cell in row) for row in grid) + "\n")
    result = CliRunner().invoke(cli, ["simulate", str(path), "--start", "1,2", "--goal", "7,2"])
    assert result.exit_code == 1, result.output
    assert "no route" in result.output
