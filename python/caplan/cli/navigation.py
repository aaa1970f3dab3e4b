"""The ``caplan simulate`` and ``caplan export-webots`` commands: the e-puck driving
the planned route with replanning (docs/model.md §9), and the Webots project of a map.
Data goes to stdout, diagnostics to stderr; exit code 2 for bad input.
"""

from __future__ import annotations

import sys
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import click
from rich.table import Table

import caplan
from caplan import render
from caplan.api import phase_lattice
from caplan.cli.common import (
    BadInput,
    Endpoints,
    check_outputs,
    command,
    map_options,
    map_summary,
    one_line,
    option_group,
    picture_outputs,
    robot_radius_option,
    route_inputs,
    scale_option,
    sized_options,
)
from caplan.cli.show import print_json, quantity, say, stdout, warn
from caplan.io import MapData
from caplan.obstacles import obstacles_to_data, read_obstacles
from caplan.simulate import (
    CONTACT_MODES,
    DEFAULT_BLOCKED_TIMEOUT,
    DEFAULT_CELL_SIZE,
    MAX_PEOPLE,
    NOISE_MODELS,
    ROBOTS,
    Controller,
    Noise,
    Simulation,
    spread,
)
from caplan.simulate import simulate as run_simulation
from caplan.webots import export_webots as write_webots


def _duration(seconds: float | None) -> str:
    """``1'18.6"`` for 78.6 seconds, as the paper writes times."""
    if seconds is None:
        return "—"
    minutes, rest = divmod(float(seconds), 60)
    return f"{int(minutes)}'{rest:04.1f}\""


@dataclass(frozen=True)
class Vehicle:
    """The robot and the controller that drives it, from the robot options."""

    robot: Any
    controller: Any


def _vehicle(
    robot_name: str,
    wheel_radius: float | None,
    axle: float | None,
    encoder_steps: int | None,
    max_wheel_speed: float | None,
    diameter: float | None,
    replan: int,
) -> Vehicle:
    """The robot of ``--robot`` with the constants given, and the default controller
    replanning every ``replan`` moves, its speeds capped at the robot's top wheel speed."""
    overrides = {
        "wheel_radius": wheel_radius,
        "axle": axle,
        "encoder_steps": encoder_steps,
        "max_wheel_speed": max_wheel_speed,
        "diameter": diameter,
    }
    robot = ROBOTS[robot_name].replace(
        **{key: value for key, value in overrides.items() if value is not None}
    )
    default = Controller()
    controller = default.replace(
        replan_every=replan,
        drive_speed=min(default.drive_speed, robot.max_wheel_speed),
        turn_speed=min(default.turn_speed, robot.max_wheel_speed / 2),
    )
    return Vehicle(robot, controller)


def robot_plan_options(
    options: caplan.PlanOptions, robot_radius: float | None, robot: Any, cell_size: float
) -> tuple[caplan.PlanOptions, list[str]]:
    """The plan options of a robot: the enlargement of ``--robot-radius``, else of
    ``--inflate`` when given, else of the robot's own body (half its diameter); and a
    warning when the body is wider than the clearance planned with."""
    inflate_given = (
        click.get_current_context().get_parameter_source("inflate")
        is click.core.ParameterSource.COMMANDLINE
    )
    if robot_radius is None and not inflate_given:
        robot_radius = robot.diameter / 2
    options = sized_options(options, robot_radius, cell_size)
    clearance = (options.inflate + 0.5) * cell_size
    body = robot.diameter / 2
    if clearance < body * (1 - 1e-12):
        wanted = caplan.api.inflation_for(body, cell_size)
        return options, [
            f"the robot's body (diameter {quantity(robot.diameter, 'm')}) is wider than the "
            f"clearance planned with ({quantity(clearance, 'm')} from a blocked cell's edge "
            f"with --inflate {options.inflate} and {quantity(cell_size, 'm')} cells); "
            f"--inflate {wanted} keeps it clear"
        ]
    return options, []


def _cell_size(data: MapData, cell: float | None) -> float:
    if cell is not None:
        if not cell > 0:
            raise BadInput(f"--cell must be a positive number of metres, not {cell:g}")
        return cell
    return data.cell_size or DEFAULT_CELL_SIZE


#: The options that choose the robot, override its constants and set the replanning;
#: the command receives ``vehicle``, a :class:`Vehicle`.
robot_options = option_group(
    click.option(
        "--robot",
        "robot_name",
        type=click.Choice(sorted(ROBOTS)),
        default="epuck",
        show_default=True,
        help="Robot model: the e-puck (wheel radius 20.5 mm, axle 52 mm, 1000 encoder "
        "steps per turn, top wheel speed 6.28 rad/s, body 71 mm).",
    ),
    click.option("--wheel-radius", type=float, help="Override the wheel radius, metres."),
    click.option("--axle", type=float, help="Override the axle length, metres."),
    click.option(
        "--encoder-steps", type=click.IntRange(min=1), help="Override encoder steps per turn."
    ),
    click.option("--max-wheel-speed", type=float, help="Override the top wheel speed, rad/s."),
    click.option("--diameter", type=float, help="Override the body diameter, metres."),
    click.option(
        "--replan",
        type=click.IntRange(min=0),
        default=5,
        show_default=True,
        help="Locate the robot and replan every N moves (0: never).",
    ),
    into="vehicle",
    build=_vehicle,
)

#: ``--cell``: metres per cell when the map gives none.
cell_option = click.option(
    "--cell",
    type=float,
    default=None,
    help=f"Cell size in metres [default: the map's, else {DEFAULT_CELL_SIZE}].",
)


def _summary_table(run: Simulation, title: str) -> Table:
    s = run.summary
    table = Table(title=title)
    table.add_column("measure")
    table.add_column("value", justify="right")
    table.add_row("outcome", run.outcome)
    table.add_row(
        "travel time",
        f"{_duration(s.travel_time)} ({s.travel_time:.2f} s: turning {s.turning_time:.2f} s, "
        f"driving {s.driving_time:.2f} s)",
    )
    planned = run.planned
    rotations = f"{s.rotations}"
    if planned is not None:
        rotations += f" (planned route: {planned.rotations})"
    table.add_row("rotations in place", rotations)
    table.add_row("turned in place", f"{s.turning_deg:.0f}°")
    table.add_row("distance driven", f"{s.distance:.3f} m (planned route {s.planned_length:.3f} m)")
    table.add_row("moves / plans", f"{s.moves} / {s.plans}")
    deviation = f"mean {s.deviation_mean * 1e3:.1f} mm, max {s.deviation_max * 1e3:.1f} mm"
    table.add_row("deviation from route", deviation)
    table.add_row("final position error", f"{s.final_error * 1e3:.2f} mm")
    table.add_row(
        "odometry drift",
        f"final {s.drift_final * 1e3:.2f} mm / {s.heading_drift_final:.2f}°, "
        f"max {s.drift_max * 1e3:.1f} mm / {s.heading_drift_max:.1f}°",
    )
    first = "" if s.first_contact is None else f", first at {s.first_contact:.2f} s"
    table.add_row("contacts", f"{s.contacts}{first}")
    if run.movers:
        table.add_row(
            "moving obstacles",
            f"{len(run.movers)}: {s.mover_contacts} contacts ({s.mover_contact_time:.2f} s), "
            f"waited {s.waiting_time:.2f} s for a route",
        )
    return table


def _runs_table(runs: list[Simulation], title: str) -> Table:
    table = Table(title=title)
    moving = any(run.movers for run in runs)
    columns = ("seed", "outcome", "time s", "rot.", "driven m", "dev. mm", "final mm")
    extra = ("contacts", "moving", "waited s") if moving else ("contacts",)
    for column in (*columns, *extra):
        table.add_column(column, justify="left" if column == "outcome" else "right")
    for run in runs:
        s = run.summary
        moved = (str(s.mover_contacts), f"{s.waiting_time:.2f}") if moving else ()
        table.add_row(
            str(run.seed),
            run.outcome,
            f"{s.travel_time:.2f}",
            str(s.rotations),
            f"{s.distance:.3f}",
            f"{s.deviation_mean * 1e3:.1f}/{s.deviation_max * 1e3:.0f}",
            f"{s.final_error * 1e3:.2f}",
            str(s.contacts),
            *moved,
        )
    table.caption = "rot.: rotations in place; dev.: mean/max distance from the planned route"
    if moving:
        table.caption += "; moving: contacts with moving obstacles"
    return table


def _spread_table(summary: dict[str, Any], title: str, *, moving: bool) -> Table:
    table = Table(title=title)
    for column in ("measure", "mean", "std", "min", "max"):
        table.add_column(column, justify="left" if column == "measure" else "right")
    units = {
        "travel_time": (1, "s"),
        "turning_time": (1, "s"),
        "driving_time": (1, "s"),
        "rotations": (1, ""),
        "distance": (1, "m"),
        "deviation_mean": (1e3, "mm"),
        "deviation_max": (1e3, "mm"),
        "final_error": (1e3, "mm"),
        "drift_final": (1e3, "mm"),
        "drift_max": (1e3, "mm"),
        "contacts": (1, ""),
        "first_contact": (1, "s"),
        "mover_contacts": (1, ""),
        "waiting_time": (1, "s"),
    }
    if not moving:
        del units["mover_contacts"], units["waiting_time"]
    for name, (factor, unit) in units.items():
        values = summary[name]
        if values is None:
            table.add_row(name.replace("_", " "), "—", "—", "—", "—")
            continue
        keys = ("mean", "std", "min", "max")
        cells = [quantity(values[key] * factor, unit) for key in keys]
        table.add_row(name.replace("_", " "), *cells)
    table.caption = (
        f"{summary['reached']} of {summary['runs']} runs reached the goal; "
        f"{summary['with_contact']} had a contact"
    )
    return table


@command(name="simulate")
@route_inputs
@robot_radius_option
@robot_options
@cell_option
@click.option(
    "--noise",
    type=click.Choice(NOISE_MODELS, case_sensitive=False),
    default="medium",
    show_default=True,
    help="Error model: wheel slip growing with distance, wheel-radius and axle errors, "
    "camera error; 'none' is the ideal robot, 'low' half of 'medium', 'high' twice.",
)
@click.option("--seed", type=click.IntRange(min=0), default=0, show_default=True, help="Seed.")
@click.option(
    "--runs",
    type=click.IntRange(min=1, max=10000),
    default=1,
    show_default=True,
    help="Runs with seeds SEED, SEED+1, …; reports each run and the spread.",
)
@click.option(
    "--contact",
    type=click.Choice(CONTACT_MODES),
    default="slide",
    show_default=True,
    help="What a move into a wall does: slide along it, or stop against it.",
)
@click.option(
    "--max-time",
    type=click.FloatRange(min=0, min_open=True),
    default=1800.0,
    show_default=True,
    help="Simulated seconds after which a run gives up.",
)
@click.option(
    "--obstacles",
    "obstacles_file",
    type=click.Path(dir_okay=False, path_type=Path),
    help='Moving obstacles, a JSON file: {"obstacles": [{"size": [columns, rows], '
    '"waypoints": [[x, y], ...], "speed": m/s, "delay": s, "loop": false}, ...]} '
    "(cells; the rectangle's top-left corner passes the waypoints).",
)
@click.option(
    "--people",
    type=click.IntRange(min=0, max=MAX_PEOPLE),
    default=0,
    show_default=True,
    help="Seeded walkers of a person's size (0.45 m) wandering the free floor.",
)
@click.option(
    "--blocked-timeout",
    type=click.FloatRange(min=0, min_open=True),
    default=DEFAULT_BLOCKED_TIMEOUT,
    show_default=True,
    help="Seconds a robot without a route among moving obstacles waits before it reports blocked.",
)
@picture_outputs(
    "Write a picture of the planned route and the driven trajectories.",
    "Write an animated GIF of the first run.",
)
@scale_option
@map_options
def simulate(
    map_file: str,
    where: Endpoints,
    options: caplan.PlanOptions,
    robot_radius: float | None,
    vehicle: Vehicle,
    cell: float | None,
    noise: str,
    seed: int,
    runs: int,
    contact: str,
    max_time: float,
    obstacles_file: Path | None,
    people: int,
    blocked_timeout: float,
    as_json: bool,
    output: Path | None,
    animate: Path | None,
    overwrite: bool,
    scale: int | None,
    read_map: Callable[[str], MapData],
) -> None:
    """Drive a simulated robot (an e-puck by default) along the route planned on MAP.

    The robot rotates in place to the heading of the next cell, then drives to its
    centre, measuring with its wheel encoders only; every --replan moves it is located
    on the grid and the route is planned again from its actual cell. Its disc collides
    with the map's real walls and obstacles. Reports travel time, rotations, distance,
    deviation from the route, final error, odometry drift and contacts. Without
    --inflate or --robot-radius the enlargement keeps the robot's body clear.

    Moving obstacles (--obstacles, --people) are seen by the camera at every fix and
    the route is repaired around them; without a route the robot waits and reports
    blocked after --blocked-timeout. Contacts with them are counted apart. Exit code 0
    when every run reached the goal, 1 otherwise, 2 for bad input.
    """
    check_outputs([output, animate], overwrite, pictures=(output,), animations=(animate,))
    obstacles = [] if obstacles_file is None else read_obstacles(obstacles_file)
    data = read_map(map_file)
    start_point, goal_point = where.resolve(data)
    size = _cell_size(data, cell)
    robot, controller = vehicle.robot, vehicle.controller
    options, warnings = robot_plan_options(options, robot_radius, robot, size)
    model = Noise.preset(noise)
    try:
        simulations = run_simulation(
            data.grid,
            start_point,
            goal_point,
            options=options,
            cell_size=size,
            robot=robot,
            noise=model,
            controller=controller,
            seed=seed,
            runs=runs,
            contact=contact,
            max_time=max_time,
            obstacles=obstacles,
            people=people,
            blocked_timeout=blocked_timeout,
        )
    except caplan.ParameterError as error:
        # The file's obstacles come first, so the core's number is the file's.
        if obstacles_file is not None and str(error).startswith("moving obstacle"):
            raise BadInput(f"{obstacles_file}: {error}") from None
        raise
    first = simulations[0]
    if output is not None or animate is not None:
        lattice = phase_lattice(
            data.grid, "shaded", start=start_point, goal=goal_point, options=options
        )
        if output is not None:
            picture = render.render_trajectory(lattice, simulations, scale=scale)
            render.save_picture(picture, output, overwrite=overwrite)
        if animate is not None:
            frames = render.render_animation(lattice, first, scale=scale)
            render.save_gif(frames, animate, duration_ms=100, overwrite=overwrite)
    summary = spread(simulations)
    if as_json:
        report = {
            "map": map_summary(data, size),
            "variant": options.variant,
            "options": options.to_dict(),
            "start": list(start_point),
            "goal": list(goal_point),
            "robot": robot.to_dict(),
            "noise": {"model": noise.lower(), **model.to_dict()},
            "controller": controller.to_dict(),
            "contact": contact,
            **obstacles_to_data(obstacles),
            "people": people,
            "runs": [run.to_dict() for run in simulations],
            "spread": summary,
            "warnings": warnings,
        }
        print_json(report)
    else:
        where = f"{Path(map_file).name}  {options.variant}  {start_point} -> {goal_point}"
        title = f"{where}  noise {noise.lower()}, replan every {controller.replan_every}"
        if runs == 1:
            stdout.print(_summary_table(first, f"{title}, seed {seed}"))
        else:
            stdout.print(_runs_table(simulations, title))
            moving = bool(first.movers)
            stdout.print(_spread_table(summary, f"spread over {runs} runs", moving=moving))
    for note in warnings:
        warn(note)
    for path, what in ((output, "trajectory"), (animate, "animation")):
        if path is not None:
            say(f"wrote {what} {path}")
    sys.exit(0 if all(run.reached for run in simulations) else 1)


@command(name="export-webots")
@route_inputs
@robot_radius_option
@robot_options
@cell_option
@click.option(
    "-o",
    "--output",
    type=click.Path(file_okay=False, path_type=Path),
    required=True,
    help="Project directory to write (worlds/, controllers/, README.md).",
)
@click.option("--overwrite", is_flag=True, help="Replace files that exist.")
@map_options
def export_webots(
    map_file: str,
    where: Endpoints,
    options: caplan.PlanOptions,
    robot_radius: float | None,
    vehicle: Vehicle,
    cell: float | None,
    output: Path,
    overwrite: bool,
    read_map: Callable[[str], MapData],
) -> None:
    """Write a Webots world of MAP with an e-puck at the start, and its controller.

    The world has the map's size, its walls and obstacles as static boxes and an e-puck
    (a Supervisor) at the start. The controller plans with caplan (which must be
    installed in Webots' Python) and drives as `caplan simulate` does, replanning every
    --replan moves. The files have been checked against a stand-in of Webots'
    controller module, not in Webots itself.
    """
    data = read_map(map_file)
    start_point, goal_point = where.resolve(data)
    size = _cell_size(data, cell)
    options, warnings = robot_plan_options(options, robot_radius, vehicle.robot, size)
    try:
        paths = write_webots(
            data.grid,
            start_point,
            goal_point,
            output,
            options=options,
            cell_size=size,
            robot=vehicle.robot,
            controller=vehicle.controller,
            name=Path(map_file).stem or "caplan",
            source=Path(map_file).name,
            overwrite=overwrite,
        )
    except FileExistsError as error:
        raise BadInput(one_line(error)) from None
    for path in (paths.world, paths.controller, paths.config, paths.readme):
        say(f"wrote {path}")
    for note in warnings:
        warn(note)
