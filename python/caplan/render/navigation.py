"""Pictures of simulated runs: the planned route and the driven trajectory over the map.

The map and the planned route are drawn by :func:`caplan.render.render_overlay` (the
paper's colours), the trajectories on top of it. Poses are in metres in the map frame
(x along the columns, y along the rows, origin at the map's top-left corner), so a pose
``(x, y)`` falls on pixel ``(x / cell_size * pixels_per_cell, y / cell_size *
pixels_per_cell)``.

Every function returns new RGB :class:`PIL.Image.Image` objects and never prints;
write them with :func:`caplan.render.save_picture` and :func:`caplan.render.save_gif`.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from PIL import Image, ImageDraw

from caplan.errors import ParameterError
from caplan.render.canvas import animation_layout, same_size, with_legend
from caplan.render.colours import RGB, STATE_COLOURS, TRAJECTORY_COLOURS, route_colours
from caplan.render.lattice import cell_codes, render_overlay
from caplan.simulate import Simulation


def _runs(simulations: Simulation | Sequence[Simulation]) -> list[Simulation]:
    runs = [simulations] if isinstance(simulations, Simulation) else list(simulations)
    if not runs:
        raise ParameterError("nothing to draw: no simulation given")
    if not all(isinstance(run, Simulation) for run in runs):
        raise TypeError("simulations must be Simulation objects")
    return runs


def _base(lattice: Any, run: Simulation, scale: int | None) -> tuple[Image.Image, float]:
    """The map with the run's first route, and the pixels per metre."""
    codes = np.asarray(lattice)
    routes = {run.variant: run.route} if run.route is not None else {}
    image = render_overlay(codes, routes, scale=scale, labels=False)
    pixels_per_cell = image.width / codes.shape[1]
    return image, pixels_per_cell / run.cell_size


def _pixels(points: np.ndarray, per_metre: float) -> list[tuple[float, float]]:
    return [tuple(point) for point in (np.asarray(points)[:, :2] * per_metre).tolist()]


def _draw_run(
    draw: ImageDraw.ImageDraw,
    run: Simulation,
    per_metre: float,
    *,
    upto: int | None = None,
    width: int = 2,
    details: bool = True,
    colour: RGB = TRAJECTORY_COLOURS["driven"],
) -> None:
    """The run's trajectory (up to sample ``upto``), and with ``details`` its odometry,
    later routes, fixes and contacts."""
    end = len(run.times) if upto is None else upto + 1
    now = run.times[end - 1]
    if details:
        for plan in run.plans[1:]:
            if plan.time > now:
                break
            cells = (plan.route.astype(float) + 0.5) * run.cell_size
            if len(cells) > 1:
                draw.line(_pixels(cells, per_metre), fill=TRAJECTORY_COLOURS["replanned"], width=1)
        if end > 1:
            draw.line(
                _pixels(run.odometry[:end], per_metre), fill=TRAJECTORY_COLOURS["odometry"], width=1
            )
    if end > 1:
        draw.line(_pixels(run.poses[:end], per_metre), fill=colour, width=width, joint="curve")
    if not details:
        return
    dot = max(2.0, per_metre * run.cell_size / 6)
    for fix in run.fixes:
        if fix.time > now:
            break
        x, y = fix.pose[0] * per_metre, fix.pose[1] * per_metre
        draw.ellipse((x - dot, y - dot, x + dot, y + dot), fill=TRAJECTORY_COLOURS["fix"])
    ring = max(4.0, per_metre * run.robot.diameter / 2)
    for contact in run.contacts:
        if contact.time > now:
            break
        x, y = contact.position[0] * per_metre, contact.position[1] * per_metre
        draw.ellipse(
            (x - ring, y - ring, x + ring, y + ring), outline=TRAJECTORY_COLOURS["contact"], width=2
        )


def _draw_movers(
    draw: ImageDraw.ImageDraw, run: Simulation, time: float, per_metre: float, *, paths: bool
) -> None:
    """The run's moving obstacles where they stand at ``time`` (filled rectangles),
    and with ``paths`` the lines their centres follow."""
    if not run.movers:
        return
    if paths:
        for mover in run.movers:
            columns, rows = mover.size
            half = np.array([columns / 2, rows / 2])
            centres = (np.asarray(mover.waypoints, float) + half) * run.cell_size
            if mover.loop and len(centres) > 2:
                centres = np.vstack([centres, centres[:1]])
            if len(centres) > 1:
                draw.line(_pixels(centres, per_metre), fill=TRAJECTORY_COLOURS["moving path"])
    for left, top, right, bottom in (run.movers_at([time])[0] * per_metre).tolist():
        draw.rectangle(
            (left, top, max(left, right - 1), max(top, bottom - 1)),
            fill=TRAJECTORY_COLOURS["moving obstacle"],
        )


def _draw_robot(draw: ImageDraw.ImageDraw, run: Simulation, index: int, per_metre: float) -> None:
    x, y, theta = run.poses[index].tolist()
    radius = max(3.0, run.robot.diameter / 2 * per_metre)
    centre = (x * per_metre, y * per_metre)
    draw.ellipse(
        (centre[0] - radius, centre[1] - radius, centre[0] + radius, centre[1] + radius),
        outline=TRAJECTORY_COLOURS["robot"],
        width=2,
    )
    tip = (centre[0] + radius * np.cos(theta), centre[1] + radius * np.sin(theta))
    draw.line((centre, tip), fill=TRAJECTORY_COLOURS["robot"], width=2)


def _caption(run: Simulation, count: int) -> str:
    s = run.summary
    minutes, seconds = divmod(s.travel_time, 60)
    text = (
        f"{run.variant}: {run.outcome} in {int(minutes)}'{seconds:04.1f}\", "
        f"{s.rotations} rotations, {s.distance:.2f} m driven, {s.contacts} contacts"
    )
    if run.movers:
        text += f", {s.mover_contacts} with moving obstacles"
    if count > 1:
        text += f" (seed {run.seed}; {count} runs drawn)"
    return text


def _legend(run: Simulation) -> list[tuple[str, RGB]]:
    entries = [
        (f"planned ({run.variant})", route_colours([run.variant])[0]),
        ("driven", TRAJECTORY_COLOURS["driven"]),
        ("odometry", TRAJECTORY_COLOURS["odometry"]),
    ]
    if len(run.plans) > 1:
        entries.append(("replans / camera fixes", TRAJECTORY_COLOURS["replanned"]))
    if run.contacts:
        entries.append(("contacts", TRAJECTORY_COLOURS["contact"]))
    if run.movers:
        entries.append(("moving obstacles", TRAJECTORY_COLOURS["moving obstacle"]))
    entries += [("start", STATE_COLOURS[5]), ("goal", STATE_COLOURS[6])]
    return entries


def render_trajectory(
    lattice: Any,
    simulations: Simulation | Sequence[Simulation],
    *,
    scale: int | None = None,
    labels: bool = True,
) -> Image.Image:
    """Draw the planned route and the driven trajectory of one or more runs over the map.

    The first run's first route is drawn in its variant's colour
    (:data:`caplan.render.ROUTE_COLOURS`); over it the first run's later routes (thin,
    purple), its odometry's belief (thin, teal), its camera fixes (purple dots), its
    contacts (red rings) and its robot at the end (an orange ring of the body's size,
    with its heading); the true path of the first run is drawn in orange, those of the
    others thinner in light orange. Moving obstacles are drawn where they stand at the
    end of the first run (blue), with the paths they follow (light blue).

    Parameters
    ----------
    lattice
        2-D integer array ``[y, x]`` of cell codes: the map grid, or better the plan's
        lattice (``caplan.plan(...).lattice``) to show the enlarged and shaded cells.
    simulations
        A :class:`~caplan.simulate.Simulation` or a sequence of them on that map.
    scale
        Pixels per cell; ``None`` picks one as :func:`caplan.render.cell_scale` does.
    labels
        Add a caption (outcome, time, rotations, contacts) and a legend below the map.

    Returns
    -------
    PIL.Image.Image
        An RGB image; the map fills its top-left corner.

    Raises
    ------
    TypeError
        If ``simulations`` holds something else than simulations.
    ValueError
        If no run is given, or the picture would be larger than
        :data:`~caplan.render.MAX_PICTURE_PIXELS`.

    Examples
    --------
    >>> import numpy as np
    >>> from caplan.simulate import simulate
    >>> grid = np.zeros((6, 10), np.uint8)
    >>> run = simulate(grid, (1, 2), (8, 2), noise="none")
    >>> image = render_trajectory(grid, run, scale=10, labels=False)
    >>> orange = (np.asarray(image) == (255, 140, 0)).all(axis=-1)
    >>> image.size, bool(orange[24, 20:60].all())  # the driven path along row 2
    ((100, 60), True)
    """
    runs = _runs(simulations)
    first = runs[0]
    image, per_metre = _base(lattice, first, scale)
    draw = ImageDraw.Draw(image)
    for run in runs[1:]:
        _draw_run(
            draw, run, per_metre, width=1, details=False, colour=TRAJECTORY_COLOURS["other runs"]
        )
    _draw_movers(draw, first, float(first.times[-1]), per_metre, paths=True)
    _draw_run(draw, first, per_metre, width=2)
    _draw_robot(draw, first, len(first.times) - 1, per_metre)
    if not labels:
        return image
    legend = _legend(first)
    if len(runs) > 1:
        legend.insert(2, (f"{len(runs) - 1} other runs", TRAJECTORY_COLOURS["other runs"]))
    return with_legend(image, legend, [_caption(first, len(runs))])


def render_animation(
    lattice: Any,
    simulation: Simulation,
    *,
    frames: int = 120,
    scale: int | None = None,
) -> list[Image.Image]:
    """Draw a run as frames for a GIF: the trajectory so far, the robot and the moving
    obstacles at evenly spaced times, the last frame at the end of the run.

    Parameters
    ----------
    lattice
        As for :func:`render_trajectory`.
    simulation
        The run.
    frames
        How many frames (at least 2; fewer when the run has fewer control steps).
    scale
        Pixels per cell; ``None`` picks one.

    Returns
    -------
    list of PIL.Image.Image
        Frames of one size, each with the simulated time written below the map.

    Raises
    ------
    ValueError
        If more than one run is given, or the frames would be larger together than
        :data:`~caplan.render.MAX_ANIMATION_PIXELS`.

    Examples
    --------
    >>> import numpy as np
    >>> from caplan.simulate import simulate
    >>> grid = np.zeros((6, 10), np.uint8)
    >>> run = simulate(grid, (1, 1), (8, 4), noise="none")
    >>> images = render_animation(grid, run, frames=5, scale=8)
    >>> len(images), len({image.size for image in images})
    (5, 1)
    """
    runs = _runs(simulation)
    if len(runs) != 1:
        raise ParameterError("render_animation draws one run")
    run = runs[0]
    count = max(2, min(int(frames), len(run.times)))
    indices = np.unique(np.linspace(0, len(run.times) - 1, count).round().astype(int))
    height, width = cell_codes(lattice, "lattice", ndim=2).shape
    animation_layout(width, height, scale, len(indices))
    base, per_metre = _base(lattice, run, scale)
    legend = _legend(run)
    images = []
    for index in indices.tolist():
        image = base.copy()
        draw = ImageDraw.Draw(image)
        _draw_movers(draw, run, float(run.times[index]), per_metre, paths=False)
        _draw_run(draw, run, per_metre, upto=index)
        _draw_robot(draw, run, index, per_metre)
        minutes, seconds = divmod(float(run.times[index]), 60)
        text = f"{run.variant}  t = {int(minutes)}'{seconds:04.1f}\""
        images.append(with_legend(image, legend, [text]))
    # Captions of different widths could widen a frame: give all the largest size.
    return same_size(images)
