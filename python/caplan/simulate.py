"""Simulated navigation (SPEC §9): an e-puck drives the planned route and replans.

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
  the enlarged ones); it slides along them or stops, and each contact is recorded.

Coordinates: cells are ``(x, y)``, x the column and y the row, origin at the top-left
cell, as in the map image. Poses are ``(x, y, θ)`` in metres in the same frame: x along
the columns, y along the rows (downwards in the image), origin at the map's top-left
corner, so cell ``(x, y)`` has its centre at ``((x + 0.5) * c, (y + 0.5) * c)``; θ is the
heading in radians from +x towards +y (a left turn, counter-clockwise in the image,
lowers it).

This module configures runs and returns result objects; it never prints. The stepping
runs in Rust, several seeds in parallel.
"""

from __future__ import annotations

import dataclasses
import math
import operator
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from caplan import _core
from caplan.api import _cost, as_grid, as_point

#: Cell size of the paper's E3, metres: used when the map gives none.
DEFAULT_CELL_SIZE = 0.07

#: The error models by name, mildest first (:meth:`Noise.preset`).
NOISE_MODELS: tuple[str, ...] = ("none", "low", "medium", "high")

#: Contact modes: ``slide`` along the wall or ``stop`` against it.
CONTACT_MODES: tuple[str, ...] = ("slide", "stop")

#: What the robot does in a control period (:attr:`Simulation.phases`).
PHASES: Mapping[int, str] = {0: "idle", 1: "turn", 2: "drive"}


@dataclass(frozen=True)
class Robot:
    """The constants of a differential-drive robot; the defaults are the e-puck's.

    The e-puck (GCtronic/EPFL) as Webots models it: wheel radius 20.5 mm, axle (distance
    between the wheels' contact points) 52 mm, 1000 encoder steps per wheel turn (its
    stepper motors), top wheel speed 6.28 rad/s (12.9 cm/s driving straight), round body
    71 mm across. The controller and the odometry use these nominal values; the error
    model (:class:`Noise`) makes the simulated robot's true ones differ.

    Examples
    --------
    >>> Robot().max_speed  # metres per second
    0.12874
    >>> Robot(axle=0.053).axle
    0.053
    """

    wheel_radius: float = 0.0205
    axle: float = 0.052
    encoder_steps: int = 1000
    max_wheel_speed: float = 6.28
    diameter: float = 0.071

    @property
    def max_speed(self) -> float:
        """Top speed driving straight, metres per second."""
        return round(self.max_wheel_speed * self.wheel_radius, 12)

    def to_core(self) -> dict[str, float]:
        """The constants as the core takes them."""
        return {
            "wheel_radius": float(self.wheel_radius),
            "axle": float(self.axle),
            "encoder_steps": float(operator.index(self.encoder_steps)),
            "max_wheel_speed": float(self.max_wheel_speed),
            "diameter": float(self.diameter),
        }


#: Robot models by name (``--robot``).
ROBOTS: Mapping[str, Robot] = {"epuck": Robot()}


@dataclass(frozen=True)
class Noise:
    """The seeded error model; every value is a standard deviation.

    - ``slip`` (√m): each stretch ``s`` a wheel rolls moves its contact point by
      ``s + ε``, ``ε ~ N(0, slip² · |s|)``: the slip's variance grows linearly with the
      distance rolled (Chong and Kleeman's model of non-systematic odometry error). The
      default 0.002 is 2 mm of slip after a metre.
    - ``wheel_radius`` and ``axle`` (relative): the true radius of each wheel and the true
      axle are drawn once per run as ``nominal · (1 + sd · N(0, 1))``, ``sd`` the value
      given (the systematic errors of Borenstein's UMBmark); defaults 0.25 % and 1 %.
    - ``camera_position`` (m) and ``camera_heading_deg`` (degrees): the error of the
      overhead camera's fix; defaults 2 mm and 1°.

    The defaults are the ``medium`` model, chosen (not measured) to give an e-puck a drift
    of centimetres over a few metres; ``low`` is half of it, ``high`` twice, ``none`` the
    ideal robot.

    Examples
    --------
    >>> Noise.preset("none").slip
    0.0
    >>> Noise.preset("high").axle
    0.02
    """

    slip: float = 0.002
    wheel_radius: float = 0.0025
    axle: float = 0.01
    camera_position: float = 0.002
    camera_heading_deg: float = 1.0

    @classmethod
    def preset(cls, name: str) -> Noise:
        """The model called ``name``: one of :data:`NOISE_MODELS`."""
        presets = _core.navigation_defaults()["noise"]
        key = str(name).strip().lower()
        if key not in presets:
            raise ValueError(
                f"unknown noise model {name!r}; valid models: {', '.join(NOISE_MODELS)}"
            )
        values = dict(presets[key])
        values["camera_heading_deg"] = math.degrees(values.pop("camera_heading"))
        return cls(**{k: round(v, 12) for k, v in values.items()})

    def to_core(self) -> dict[str, float]:
        """The model as the core takes it (the camera heading in radians)."""
        return {
            "slip": float(self.slip),
            "wheel_radius": float(self.wheel_radius),
            "axle": float(self.axle),
            "camera_position": float(self.camera_position),
            "camera_heading": math.radians(float(self.camera_heading_deg)),
        }


@dataclass(frozen=True)
class Controller:
    """The paper's controller: rotate in place to the next cell's heading, then drive.

    - ``replan_every``: moves between two camera fixes and replans (the paper's N = 5);
      0 never replans.
    - ``drive_speed``, ``turn_speed``: wheel speeds when driving and when rotating in
      place, rad/s (defaults: the e-puck's top speed, and half of it).
    - ``control_period``: seconds per control step (32 ms, a usual Webots step).
    - ``turn_threshold_deg``: a move starts with a rotation in place when the target's
      bearing differs from the heading by more than this (10°; the route's turns are
      multiples of 45°, smaller errors are drift and are steered away while driving).
    - ``turn_tolerance_deg``: a rotation ends within this (0.5°).
    - ``position_tolerance``: a move ends when its target is no more than this ahead
      (0.25 mm, two encoder steps of the e-puck's wheel).
    - ``lateral_tolerance``: if the robot then stands more than this off the target it
      turns to it again (5 mm); and if at the route's end the camera finds it in the
      goal cell but more than this off its centre, it drives to the centre once more.
    - ``steer_time``: time constant of the steering while driving (0.2 s);
      ``steer_distance``: no steering in the last stretch of a move (1 cm).

    The speeds of a turn or a drive are the highest that land on the target at the end
    of a whole number of control steps. Apart from N = 5, the values are chosen
    defaults, not the paper's (it does not give them).
    """

    replan_every: int = 5
    drive_speed: float = 6.28
    turn_speed: float = 3.14
    control_period: float = 0.032
    turn_threshold_deg: float = 10.0
    turn_tolerance_deg: float = 0.5
    position_tolerance: float = 0.00025
    lateral_tolerance: float = 0.005
    steer_time: float = 0.2
    steer_distance: float = 0.01

    def to_core(self) -> dict[str, float]:
        """The parameters as the core takes them (angles in radians)."""
        every = operator.index(self.replan_every)
        if every < 0:
            raise ValueError(f"replan_every must be 0 (never) or more moves, not {every}")
        return {
            "replan_every": float(every),
            "drive_speed": float(self.drive_speed),
            "turn_speed": float(self.turn_speed),
            "control_period": float(self.control_period),
            "turn_threshold": math.radians(float(self.turn_threshold_deg)),
            "turn_tolerance": math.radians(float(self.turn_tolerance_deg)),
            "position_tolerance": float(self.position_tolerance),
            "lateral_tolerance": float(self.lateral_tolerance),
            "steer_time": float(self.steer_time),
            "steer_distance": float(self.steer_distance),
        }


@dataclass(frozen=True)
class Slip:
    """A disturbance injected at ``time`` seconds: the true pose jumps by ``(dx, dy)``
    metres and ``dtheta_deg`` degrees (from +x towards +y) while the encoders notice
    nothing."""

    time: float
    dx: float = 0.0
    dy: float = 0.0
    dtheta_deg: float = 0.0


@dataclass(frozen=True, eq=False)
class RoutePlan:
    """One plan of a run: at ``time`` seconds, after ``moves`` moves, from ``cell``."""

    time: float
    moves: int
    cell: tuple[int, int]
    route: np.ndarray
    shading_dropped: bool


@dataclass(frozen=True)
class Fix:
    """A camera fix: the true pose and the measured one (which replaced the odometry's
    estimate), and the measured pose's cell (may lie off the map)."""

    time: float
    pose: tuple[float, float, float]
    measured: tuple[float, float, float]
    cell: tuple[int, int]


@dataclass(frozen=True)
class Contact:
    """The start of a contact: time, the robot's centre (metres) and the solid cell
    touched (a coordinate out of range for the outside of the map)."""

    time: float
    position: tuple[float, float]
    cell: tuple[int, int]


@dataclass(frozen=True)
class Summary:
    """The measures of a run; times in seconds, lengths in metres, angles in degrees.

    ``travel_time`` is ``turning_time + driving_time``. ``rotations`` counts rotations in
    place executed; ``turning_deg`` the true heading change during them. ``distance`` is
    the length the robot's centre drove. ``deviation_mean``/``deviation_max``: distance
    of the centre from the active planned route (the polyline through its cell centres)
    over the control steps. ``final_error``: from the goal cell's centre at the end.
    ``drift_*``: distance (and heading difference) between the odometry's estimate and
    the true pose, at the end and at worst. ``contacts``: touches of a wall or obstacle,
    ``first_contact`` the time of the first (``None`` without one), ``contact_time`` the
    time spent touching. ``planned_length``: the first route's polyline.
    """

    travel_time: float
    turning_time: float
    driving_time: float
    rotations: int
    turning_deg: float
    distance: float
    moves: int
    plans: int
    deviation_mean: float
    deviation_max: float
    final_error: float
    drift_final: float
    drift_max: float
    heading_drift_final: float
    heading_drift_max: float
    contacts: int
    first_contact: float | None
    contact_time: float
    planned_length: float

    def to_dict(self) -> dict[str, Any]:
        """The measures as a plain dict."""
        return dataclasses.asdict(self)


@dataclass(frozen=True, eq=False)
class Simulation:
    """One simulated run.

    ``outcome`` is ``"reached"`` (the route was driven to its end and the robot stands
    in the goal cell), ``"missed"`` (it believes it is there but is not), ``"no route"``
    or ``"timeout"``. The arrays hold one row per control step and one at the end:
    ``times`` (T,), ``poses`` (T, 3) the true ``(x, y, θ)``, ``odometry`` (T, 3) the
    estimate, ``wheel_speeds`` (T, 2) the commanded left and right wheel speeds (rad/s)
    held until the next row, ``phases`` (T,) uint8 (:data:`PHASES`), ``touching`` (T,)
    whether the disc touched a wall before the next row.
    """

    outcome: str
    seed: int
    variant: str
    start: tuple[int, int]
    goal: tuple[int, int]
    cell_size: float
    summary: Summary
    planned: dict[str, Any] | None
    times: np.ndarray
    poses: np.ndarray
    odometry: np.ndarray
    wheel_speeds: np.ndarray
    phases: np.ndarray
    touching: np.ndarray
    plans: tuple[RoutePlan, ...]
    fixes: tuple[Fix, ...]
    contacts: tuple[Contact, ...]
    wheels: dict[str, float]
    robot: Robot
    noise: Noise
    controller: Controller

    @property
    def reached(self) -> bool:
        """Whether the robot reached the goal cell."""
        return self.outcome == "reached"

    @property
    def route(self) -> np.ndarray | None:
        """The first planned route, an (N, 2) int32 array of ``(x, y)`` cells."""
        return self.plans[0].route if self.plans else None

    def to_dict(self, *, trajectory: bool = False) -> dict[str, Any]:
        """The run as JSON-ready data; ``trajectory`` adds the per-step arrays."""
        data: dict[str, Any] = {
            "outcome": self.outcome,
            "reached": self.reached,
            "seed": self.seed,
            "variant": self.variant,
            "start": list(self.start),
            "goal": list(self.goal),
            "cell_size": self.cell_size,
            "summary": self.summary.to_dict(),
            "planned": self.planned,
            "true_wheels": dict(self.wheels),
            "plans": [
                {
                    "time": plan.time,
                    "moves": plan.moves,
                    "cell": list(plan.cell),
                    "route": plan.route.tolist(),
                    "shading_dropped": plan.shading_dropped,
                }
                for plan in self.plans
            ],
            "fixes": [dataclasses.asdict(fix) for fix in self.fixes],
            "contacts": [dataclasses.asdict(contact) for contact in self.contacts],
        }
        if trajectory:
            data["trajectory"] = {
                "times": self.times.tolist(),
                "poses": self.poses.tolist(),
                "odometry": self.odometry.tolist(),
                "wheel_speeds": self.wheel_speeds.tolist(),
                "phases": self.phases.tolist(),
                "touching": self.touching.tolist(),
            }
        return data


def _noise(noise: Noise | str | None) -> Noise:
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


def simulate(
    grid: Any,
    start: Sequence[int],
    goal: Sequence[int],
    variant: str = "PATHP+D+S",
    *,
    cell_size: float | None = None,
    robot: Robot | None = None,
    noise: Noise | str | None = None,
    controller: Controller | None = None,
    seed: int = 0,
    runs: int | None = None,
    contact: str = "slide",
    inflate: int = 1,
    kl: float | None = None,
    kd: float | None = None,
    corner_cutting: bool = True,
    literal: bool = False,
    route: Any = None,
    heading_deg: float | None = None,
    slips: Iterable[Slip] = (),
    max_time: float = 1800.0,
) -> Any:
    """Simulate the robot driving from ``start`` to ``goal``, replanning as it goes.

    Parameters
    ----------
    grid
        2-D integer array ``[y, x]``: 0 free, 1 wall, 2 obstacle.
    start, goal
        ``(x, y)`` cells.
    variant
        The variant every plan and replan uses.
    cell_size
        Metres per cell; ``None`` means 7 cm (:data:`DEFAULT_CELL_SIZE`), the paper's E3.
    robot, noise, controller
        :class:`Robot` (default the e-puck), :class:`Noise` or a model name (default
        ``"medium"``; ``"none"`` for the ideal robot), :class:`Controller`.
    seed
        Seed of the error model.
    runs
        ``None`` for one run; a number for that many runs with seeds ``seed``,
        ``seed + 1``, …, simulated in parallel, returned as a list.
    contact
        ``"slide"`` (along the wall) or ``"stop"`` (against it).
    inflate, kl, kd, corner_cutting, literal
        The planner's options, as for :func:`caplan.plan`.
    route
        An (N, 2) array of ``(x, y)`` cells to drive instead of planning (first the
        start, last the goal; consecutive cells need not be neighbours); nothing is
        replanned then.
    heading_deg
        Initial heading in degrees (from +x towards +y); ``None`` faces the first move.
    slips
        :class:`Slip` disturbances to inject.
    max_time
        Simulated seconds after which the run stops (``"timeout"``).

    Returns
    -------
    Simulation or list of Simulation

    Raises
    ------
    EndpointError, InvalidMapError
        As for :func:`caplan.plan`.
    TypeError, ValueError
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
    cells = as_grid(grid)
    start_point, goal_point = as_point("start", start), as_point("goal", goal)
    if not isinstance(variant, str):
        raise TypeError(f"variant must be a string, not {variant!r}")
    size = DEFAULT_CELL_SIZE if cell_size is None else float(cell_size)
    if not (size > 0 and math.isfinite(size)):
        raise ValueError(f"cell_size must be a positive number of metres, not {cell_size!r}")
    robot = Robot() if robot is None else robot
    model = _noise(noise)
    controller = Controller() if controller is None else controller
    count = 1 if runs is None else operator.index(runs)
    if count < 1:
        raise ValueError(f"runs must be at least 1, not {runs}")
    first_seed = operator.index(seed)
    if first_seed < 0 or first_seed + count > 2**64:
        raise ValueError(f"seed must be a whole number from 0 to 2**64 - 1, not {seed}")
    steps = operator.index(inflate)
    if steps < 0:
        raise ValueError(f"inflate must be 0 or more steps, not {inflate}")
    if contact not in CONTACT_MODES:
        raise ValueError(f"contact must be one of {', '.join(CONTACT_MODES)}, not {contact!r}")
    heading = None if heading_deg is None else math.radians(float(heading_deg))
    slip_tuples = []
    for slip in slips:
        if not isinstance(slip, Slip):
            raise TypeError(f"slips must be Slip objects, not {slip!r}")
        slip_tuples.append(
            (float(slip.time), float(slip.dx), float(slip.dy), math.radians(slip.dtheta_deg))
        )
    canonical = _core.canonical_variant(variant)
    raw = _core.simulate(
        cells,
        start_point,
        goal_point,
        canonical,
        inflate=steps,
        kl=_cost("kl", kl),
        kd=_cost("kd", kd),
        corner_cutting=bool(corner_cutting),
        literal=bool(literal),
        cell_size=size,
        robot=robot.to_core(),
        noise=model.to_core(),
        controller=controller.to_core(),
        contact=contact,
        seeds=list(range(first_seed, first_seed + count)),
        max_time=float(max_time),
        route=_route(route),
        heading=heading,
        slips=slip_tuples,
    )
    config = {
        "variant": canonical,
        "start": start_point,
        "goal": goal_point,
        "cell_size": size,
        "robot": robot,
        "noise": model,
        "controller": controller,
    }
    results = [_simulation(run, config) for run in raw]
    return results[0] if runs is None else results


def _simulation(run: dict[str, Any], config: dict[str, Any]) -> Simulation:
    return Simulation(
        outcome=run["outcome"],
        seed=run["seed"],
        summary=Summary(**run["summary"]),
        planned=run["planned"],
        times=run["times"],
        poses=run["poses"],
        odometry=run["odometry"],
        wheel_speeds=run["wheel_speeds"],
        phases=run["phases"],
        touching=run["touching"],
        plans=tuple(
            RoutePlan(p["time"], p["moves"], tuple(p["cell"]), p["route"], p["shading_dropped"])
            for p in run["plans"]
        ),
        fixes=tuple(
            Fix(f["time"], tuple(f["pose"]), tuple(f["measured"]), tuple(f["cell"]))
            for f in run["fixes"]
        ),
        contacts=tuple(
            Contact(c["time"], tuple(c["position"]), tuple(c["cell"])) for c in run["contacts"]
        ),
        wheels=dict(run["wheels"]),
        **config,
    )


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
)


def spread(runs: Sequence[Simulation]) -> dict[str, Any]:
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
        raise ValueError("spread needs at least one run")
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
    variant: str = "PATHP+D+S",
    *,
    cell_size: float | None = None,
    robot: Robot | None = None,
    controller: Controller | None = None,
    inflate: int = 1,
    kl: float | None = None,
    kd: float | None = None,
    corner_cutting: bool = True,
    literal: bool = False,
    route: Any = None,
    heading_deg: float | None = None,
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
    cells = as_grid(grid)
    size = DEFAULT_CELL_SIZE if cell_size is None else float(cell_size)
    steps = operator.index(inflate)
    if steps < 0:
        raise ValueError(f"inflate must be 0 or more steps, not {inflate}")
    return _core.Navigator(
        cells,
        as_point("start", start),
        as_point("goal", goal),
        _core.canonical_variant(variant),
        inflate=steps,
        kl=_cost("kl", kl),
        kd=_cost("kd", kd),
        corner_cutting=bool(corner_cutting),
        literal=bool(literal),
        cell_size=size,
        robot=(Robot() if robot is None else robot).to_core(),
        controller=(Controller() if controller is None else controller).to_core(),
        route=_route(route),
        heading=None if heading_deg is None else math.radians(float(heading_deg)),
    )


def core_defaults() -> dict[str, Any]:
    """The core's defaults of the robot, the error models and the controller (core units:
    metres, seconds, radians), to check them against this module's dataclasses."""
    return dict(_core.navigation_defaults())
