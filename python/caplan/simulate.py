"""Simulated navigation (docs/model.md §9): an e-puck drives the planned route and replans.

The paper checked its routes by driving an e-puck in Webots with wheel-encoder odometry,
replanning every 5 moves. :func:`simulate` repeats that experiment in caplan's Rust core:

- **robot** (:class:`Robot`): a differential drive, the e-puck by default;
- **controller** (:class:`Controller`): rotate in place to the heading of the next cell,
  then drive to its centre, measuring with the wheel encoders only; every N moves an
  overhead camera locates the robot on the grid and the route is planned again from its
  actual cell with the chosen variant;
- **error model** (:class:`Noise`), seeded: wheel slip whose variance grows with the
  distance rolled, systematic wheel-radius and axle errors drawn once per run, and the
  camera's measurement error; ``"none"`` is the ideal robot;
- **world**: the robot's disc collides with the map's real walls and obstacles (not
  the enlarged ones); it slides along them or stops, and each contact is recorded;
- **moving obstacles** (:class:`MovingObstacle`, :mod:`caplan.obstacles`) and seeded
  walkers of a person's size: the camera shows the cells they cover to the planner at
  every fix, which repairs its goal distance there (:class:`caplan.Planner`); without a
  route the robot waits, looking again every ``wait_interval`` seconds, and reports
  ``"blocked"`` after ``blocked_timeout``. Contacts with them are counted apart.

Coordinates: cells are ``(x, y)``, x the column and y the row, origin at the top-left
cell, as in the map image. Poses are ``(x, y, θ)`` in metres in the same frame: x along
the columns, y along the rows (downwards in the image), origin at the map's top-left
corner, so cell ``(x, y)`` has its centre at ``((x + 0.5) * c, (y + 0.5) * c)``; θ is the
heading in radians from +x towards +y (a left turn, counter-clockwise in the image,
lowers it).

The robot, the error model, the controller and the record of a run are the core's
classes, with the core's defaults; this module converts units (degrees, the default
cell size, seeds) and summarises several runs. It never prints. The stepping runs in
Rust, several seeds in parallel.
"""

from __future__ import annotations

import math
import operator
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from caplan import _core
from caplan.api import PlanOptions, as_grid, as_point, plan_options, with_robot_radius
from caplan.errors import ParameterError
from caplan.obstacles import MovingObstacle

#: Cell size of the paper's E3, metres: used when the map gives none.
DEFAULT_CELL_SIZE = 0.07

#: The robot's constants (the e-puck's by default), the error model (``medium`` by
#: default; ``Noise.preset(name)``) and the controller: the core's classes.
Robot = _core.Robot
Noise = _core.Noise
Controller = _core.Controller

#: One simulated run, and its measures.
Simulation = _core.Run
Summary = _core.Summary

#: The error models by name, mildest first (:meth:`Noise.preset`).
NOISE_MODELS: tuple[str, ...] = tuple(_core.noise_models())

#: Contact modes: ``slide`` along the wall or ``stop`` against it.
CONTACT_MODES: tuple[str, ...] = ("slide", "stop")

#: What the robot does in a control period (:attr:`Simulation.phases`).
PHASES: Mapping[int, str] = {0: "idle", 1: "turn", 2: "drive"}

#: Robot models by name (``--robot``).
ROBOTS: Mapping[str, Any] = {"epuck": Robot()}

#: The most runs one call simulates.
MAX_RUNS = 10_000

#: The most seeded walkers of a run (the core's limit).
MAX_PEOPLE: int = _core.MAX_PEOPLE

#: How a robot without a route among moving obstacles waits, seconds: it looks again
#: every interval and reports ``"blocked"`` after the timeout.
DEFAULT_WAIT_INTERVAL = 0.5
DEFAULT_BLOCKED_TIMEOUT = 30.0


@dataclass(frozen=True)
class Slip:
    """A disturbance injected at ``time`` seconds: the true pose jumps by ``(dx, dy)``
    metres and ``dtheta_deg`` degrees (from +x towards +y) while the encoders notice
    nothing."""

    time: float
    dx: float = 0.0
    dy: float = 0.0
    dtheta_deg: float = 0.0


def _noise(noise: Any) -> Any:
    if noise is None:
        return Noise()
    if isinstance(noise, str):
        return Noise.preset(noise)
    if not isinstance(noise, Noise):
        raise TypeError(f"noise must be a Noise or a model name, not {noise!r}")
    return noise


def _route(route: Any) -> list[tuple[int, int]] | None:
    if route is None:
        return None
    cells = np.asarray(route)
    if cells.dtype.kind not in "iu" or cells.ndim != 2 or cells.shape[1] != 2:
        raise TypeError("route must be an (N, 2) array of integer (x, y) cells")
    return [(int(x), int(y)) for x, y in cells.tolist()]


def _slips(slips: Iterable[Slip]) -> list[tuple[float, float, float, float]]:
    out = []
    for slip in slips:
        if not isinstance(slip, Slip):
            raise TypeError(f"slips must be Slip objects, not {slip!r}")
        out.append((float(slip.time), float(slip.dx), float(slip.dy), float(slip.dtheta_deg)))
    return out


def _obstacles(obstacles: Iterable[Any]) -> list[Any]:
    out = list(obstacles)
    for obstacle in out:
        if not isinstance(obstacle, MovingObstacle):
            raise TypeError(f"obstacles must be MovingObstacle objects, not {obstacle!r}")
    return out


def _seconds(value: float, name: str) -> float:
    seconds = float(value)
    if not (seconds > 0 and math.isfinite(seconds)):
        raise ParameterError(f"{name} must be a positive number of seconds, not {value!r}")
    return seconds


def simulation_options(
    *,
    options: PlanOptions | None = None,
    robot: Any = None,
    noise: Any = None,
    controller: Any = None,
    contact: str = "slide",
    max_time: float = 1800.0,
    route: Any = None,
    heading_deg: float | None = None,
    slips: Iterable[Slip] = (),
    obstacles: Iterable[Any] = (),
    people: int = 0,
    wait_interval: float = DEFAULT_WAIT_INTERVAL,
    blocked_timeout: float = DEFAULT_BLOCKED_TIMEOUT,
    **fields: Any,
) -> Any:
    """The core's ``SimulationOptions`` of a run: the plan options (``options`` with
    ``fields`` replaced), the robot, the error model (a :class:`Noise` or a model name),
    the controller, the contact mode, the time limit, a route to drive instead of
    planning, the initial heading, the injected slips, the moving obstacles and seeded
    walkers, and how a robot without a route among them waits."""
    if contact not in CONTACT_MODES:
        raise ParameterError(f"contact must be one of {', '.join(CONTACT_MODES)}, not {contact!r}")
    walkers = operator.index(people)
    if not 0 <= walkers <= MAX_PEOPLE:
        raise ParameterError(f"people must be from 0 to {MAX_PEOPLE}, not {people}")
    return _core.SimulationOptions(
        plan=plan_options(options, **fields),
        robot=Robot() if robot is None else robot,
        noise=_noise(noise),
        controller=Controller() if controller is None else controller,
        contact=contact,
        max_time=float(max_time),
        route=_route(route),
        heading_deg=None if heading_deg is None else float(heading_deg),
        slips=_slips(slips),
        obstacles=_obstacles(obstacles),
        people=walkers,
        wait_interval=_seconds(wait_interval, "wait_interval"),
        blocked_timeout=_seconds(blocked_timeout, "blocked_timeout"),
    )


def cell_size_or_default(cell_size: float | None) -> float:
    """``cell_size`` checked, or :data:`DEFAULT_CELL_SIZE` for ``None``."""
    size = DEFAULT_CELL_SIZE if cell_size is None else float(cell_size)
    if not (size > 0 and math.isfinite(size)):
        raise ParameterError(f"cell_size must be a positive number of metres, not {cell_size!r}")
    return size


def simulate(
    grid: Any,
    start: Sequence[int],
    goal: Sequence[int],
    variant: str | None = None,
    *,
    cell_size: float | None = None,
    seed: int = 0,
    runs: int | None = None,
    robot_radius: float | None = None,
    **settings: Any,
) -> Any:
    """Simulate the robot driving from ``start`` to ``goal``, replanning as it goes.

    Parameters
    ----------
    grid
        2-D integer array ``[y, x]``: 0 free, 1 wall, 2 obstacle.
    start, goal
        ``(x, y)`` cells.
    variant
        The variant every plan and replan uses (``None``: that of ``options``).
    cell_size
        Metres per cell; ``None`` means 7 cm (:data:`DEFAULT_CELL_SIZE`), the paper's E3.
    seed
        Seed of the error model.
    runs
        ``None`` for one run; a number for that many runs with seeds ``seed``,
        ``seed + 1``, …, simulated in parallel, returned as a list.
    robot_radius
        Metres: the enlargement that keeps a disc of this radius clear
        (:func:`caplan.api.inflation_for`). Without it, and without ``inflate`` or
        ``options``, the robot's own body decides (half its ``diameter``).
    **settings
        Those of :func:`simulation_options`: ``robot`` (default the e-puck), ``noise``
        (a :class:`Noise` or a model name, default ``"medium"``; ``"none"`` for the ideal
        robot), ``controller``, ``contact`` (``"slide"`` or ``"stop"``), ``max_time``
        (simulated seconds), ``route`` (an (N, 2) array of cells to drive instead of
        planning; nothing is replanned then), ``heading_deg`` (initial heading, from +x
        towards +y; ``None`` faces the first move), ``slips``, ``obstacles``
        (:class:`MovingObstacle` objects, e.g. from :func:`caplan.obstacles.read_obstacles`),
        ``people`` (seeded walkers of a person's size), ``wait_interval`` and
        ``blocked_timeout`` (seconds; how a robot without a route among them waits);
        and the plan options (``options=`` and its fields, as for :func:`caplan.plan`).

    Returns
    -------
    Simulation or list of Simulation

    Raises
    ------
    EndpointError, InvalidMapError
        As for :func:`caplan.plan`.
    ParameterError, TypeError
        For a bad option (the message names it).

    Examples
    --------
    >>> import numpy as np
    >>> grid = np.zeros((8, 12), np.uint8)
    >>> grid[[0, -1], :] = 1
    >>> grid[:, [0, -1]] = 1
    >>> run = simulate(grid, (2, 2), (9, 5), noise="none")
    >>> run.outcome, run.summary.contacts, run.summary.final_error < 0.001
    ('reached', 0, True)
    """
    if variant is not None:
        settings["variant"] = variant
    size = cell_size_or_default(cell_size)
    if robot_radius is None and "inflate" not in settings and settings.get("options") is None:
        robot_radius = (settings.get("robot") or Robot()).diameter / 2
    settings = with_robot_radius(robot_radius, size, settings)
    count = 1 if runs is None else operator.index(runs)
    if not 1 <= count <= MAX_RUNS:
        raise ParameterError(f"runs must be from 1 to {MAX_RUNS:,}, not {runs}")
    first_seed = operator.index(seed)
    if first_seed < 0 or first_seed + count > 2**64:
        raise ParameterError(f"seed must be a whole number from 0 to 2**64 - 1, not {seed}")
    results = _core.simulate(
        as_grid(grid),
        as_point("start", start),
        as_point("goal", goal),
        simulation_options(**settings),
        cell_size=size,
        seeds=list(range(first_seed, first_seed + count)),
    )
    return results[0] if runs is None else results


#: The measures :func:`spread` summarises.
SPREAD_FIELDS: tuple[str, ...] = (
    "travel_time",
    "turning_time",
    "driving_time",
    "rotations",
    "distance",
    "deviation_mean",
    "deviation_max",
    "final_error",
    "drift_final",
    "drift_max",
    "contacts",
    "first_contact",
    "mover_contacts",
    "waiting_time",
)


def spread(runs: Sequence[Any]) -> dict[str, Any]:
    """Summarise several runs: how many reached the goal and had contacts, and the mean,
    standard deviation (population), minimum and maximum of each measure in
    :data:`SPREAD_FIELDS` (``first_contact`` over the runs that had one; ``None`` when
    none did).

    Examples
    --------
    >>> import numpy as np
    >>> grid = np.zeros((6, 10), np.uint8)
    >>> runs = simulate(grid, (1, 1), (8, 4), runs=3)
    >>> s = spread(runs)
    >>> s["runs"], s["travel_time"]["min"] <= s["travel_time"]["mean"]
    (3, True)
    """
    if not runs:
        raise ParameterError("spread needs at least one run")
    result: dict[str, Any] = {
        "runs": len(runs),
        "reached": sum(run.reached for run in runs),
        "with_contact": sum(run.summary.contacts > 0 for run in runs),
    }
    for name in SPREAD_FIELDS:
        values = np.array(
            [v for run in runs if (v := getattr(run.summary, name)) is not None], dtype=float
        )
        result[name] = (
            None
            if values.size == 0
            else {
                "mean": float(values.mean()),
                "std": float(values.std()),
                "min": float(values.min()),
                "max": float(values.max()),
            }
        )
    return result


def navigator(
    grid: Any,
    start: Sequence[int],
    goal: Sequence[int],
    variant: str | None = None,
    *,
    cell_size: float | None = None,
    **settings: Any,
) -> Any:
    """The robot's side of navigation, for a controller of a real or simulated robot.

    Returns a ``caplan._core.Navigator``: the odometry, the route, the paper's controller
    and the replanning that :func:`simulate` drives with, without the world. Each control
    period, feed it the encoder readings (``encoders(left, right)``, radians) and ask
    for ``next_action()``: ``"wheels"`` (set the wheel speeds ``wheels``, rad/s, for one
    period), ``"fix"`` (locate the robot and call ``fix(x, y, theta, time)``, map frame)
    or ``"done"`` (``finish`` says why). The parameters are those of :func:`simulate`.

    Examples
    --------
    >>> import numpy as np
    >>> nav = navigator(np.zeros((3, 6), np.uint8), (0, 1), (5, 1))
    >>> nav.encoders(0.0, 0.0)
    >>> nav.next_action(), nav.wheels[0] > 0
    ('wheels', True)
    """
    if variant is not None:
        settings["variant"] = variant
    return _core.Navigator(
        as_grid(grid),
        as_point("start", start),
        as_point("goal", goal),
        simulation_options(**settings),
        cell_size=cell_size_or_default(cell_size),
    )
