"""Pictures of lattices: cell codes, routes over them, and goal-distance heat maps.

Points are ``(x, y)``: x the column, y the row, origin at the top-left cell, as in the
map image. Arrays are indexed ``[y, x]``. Every function returns a new RGB
:class:`PIL.Image.Image` and never prints or shows anything. The scale, and how a map
larger than the picture is drawn, are described in :mod:`caplan.render.canvas`.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from PIL import Image, ImageDraw

from caplan.errors import ParameterError
from caplan.render.canvas import (
    OUTLINE,
    Layout,
    layout,
    with_colour_bar,
    with_legend,
)
from caplan.render.colours import (
    CODE_RANK,
    CODE_RGB,
    DRAW_PRIORITY,
    MAX_CODE,
    NO_DISTANCE_COLOUR,
    RGB,
    STATE_COLOURS,
    heat,
    route_colours,
)

_PRIORITY = np.array(DRAW_PRIORITY, dtype=np.uint8)


def render_lattice(lattice: Any, *, scale: int | None = None) -> Image.Image:
    """Draw a lattice: one ``scale`` x ``scale`` block per cell, coloured by its code.

    Parameters
    ----------
    lattice
        2-D integer array ``[y, x]`` of codes 0..11: the cell states of docs/model.md §1 (colours
        in :data:`~caplan.render.STATE_COLOURS`) or the frame codes 8..11
        (:data:`~caplan.render.FRAME_COLOURS`).
    scale
        Pixels per cell; ``None`` picks one with :func:`~caplan.render.cell_scale` (see
        :mod:`caplan.render.canvas` on large maps).

    Returns
    -------
    PIL.Image.Image
        An RGB image of ``width * scale`` x ``height * scale`` pixels; cell ``(x, y)``
        covers pixels ``x * scale ..`` and ``y * scale ..``.

    Raises
    ------
    TypeError
        If the lattice does not hold integers, or ``scale`` is not an integer.
    ValueError
        If it is not 2-D, is empty or holds a code outside 0..11, ``scale`` < 1, or the
        picture would be larger than :data:`~caplan.render.MAX_PICTURE_PIXELS`.

    Examples
    --------
    >>> import numpy as np
    >>> lattice = np.zeros((3, 4), np.uint8)
    >>> lattice[1, 2] = 2  # an obstacle at (x, y) = (2, 1)
    >>> image = render_lattice(lattice, scale=10)
    >>> image.size, image.getpixel((25, 15))
    ((40, 30), (0, 0, 0))
    """
    codes = cell_codes(lattice, "lattice", ndim=2)
    return map_image(codes, layout(codes.shape[1], codes.shape[0], scale))


def render_overlay(
    lattice: Any,
    routes: Mapping[str, Any],
    *,
    scale: int | None = None,
    labels: bool = True,
) -> Image.Image:
    """Draw a lattice with one or more routes over it, and the start and goal on top.

    Each route is a polyline through the centres of its cells, in its variant's colour
    (:data:`~caplan.render.ROUTE_COLOURS`; other names get
    :data:`~caplan.render.FALLBACK_ROUTE_COLOURS` in turn), so it stays whole on a
    picture with less than one pixel per cell. At 1 or 2 pixels per cell the route's
    cells are also filled with that colour. When there are several routes, each one is
    drawn wider than the ones after it, so where routes share cells the earlier ones show
    as a rim around the later ones. The start (code 5) and goal (code 6) are drawn last,
    as filled squares covering their cell (outlined squares of 5 pixels at 1 or 2 pixels
    per cell, of 9 with less than one). A lattice without codes 5 and 6 (a bare map) gets
    its markers from the routes' first and last cells.

    Parameters
    ----------
    lattice
        2-D integer array ``[y, x]`` of codes 0..11, usually ``PlanResult.lattice``.
    routes
        ``{variant name: (N, 2) integer array of (x, y) cells}``, in drawing order.
        ``None`` values (no route) and empty arrays are skipped.
    scale
        Pixels per cell; ``None`` picks one with :func:`~caplan.render.cell_scale`.
    labels
        Add a legend (a colour swatch and the name of each route, the start and the goal)
        in a margin below the map. Without it the image is exactly the map.

    Returns
    -------
    PIL.Image.Image
        An RGB image: the map with its routes in the top-left ``width * scale`` x
        ``height * scale`` pixels, the legend below.

    Raises
    ------
    TypeError
        If the lattice or a route does not hold integers.
    ValueError
        If the lattice is not a valid 2-D array of codes, a route is not an (N, 2) array
        of cells inside the lattice, or the picture would be larger than
        :data:`~caplan.render.MAX_PICTURE_PIXELS`.

    Examples
    --------
    >>> import numpy as np
    >>> lattice = np.zeros((3, 5), np.uint8)
    >>> lattice[1, 0], lattice[1, 4] = 5, 6  # start (0, 1), goal (4, 1)
    >>> route = np.array([[0, 1], [1, 1], [2, 1], [3, 1], [4, 1]])
    >>> image = render_overlay(lattice, {"PATHP+D": route}, scale=9, labels=False)
    >>> image.size, image.getpixel((22, 13))  # the centre of cell (2, 1)
    ((45, 27), (220, 20, 20))
    """
    codes = cell_codes(lattice, "lattice", ndim=2)
    height, width = codes.shape
    geometry = layout(width, height, scale)
    if not isinstance(routes, Mapping):
        raise TypeError(f"routes must be a mapping of variant name to route, not {routes!r}")
    named = [
        (str(name), points)
        for name, route in routes.items()
        if route is not None and len(points := _route_points(name, route, width, height))
    ]
    colours = route_colours([name for name, _ in named])

    small = geometry.scale is not None and geometry.scale < 3
    paint = (
        [(points, colour) for (_, points), colour in zip(named, colours, strict=True)]
        if small
        else []
    )
    image = map_image(codes, geometry, paint=paint)

    draw = ImageDraw.Draw(image)
    widths = _line_widths(geometry, len(named))
    for (_, points), colour, line_width in zip(named, colours, widths, strict=True):
        _draw_route(draw, geometry, points, colour, line_width)

    starts = _marker_cells(codes, 5, [points[0] for _, points in named])
    goals = _marker_cells(codes, 6, [points[-1] for _, points in named])
    for cells, code in ((starts, 5), (goals, 6)):
        for x, y in cells.tolist():
            _draw_marker(draw, geometry, x, y, STATE_COLOURS[code])

    if not labels:
        return image
    entries = [(name, colour) for (name, _), colour in zip(named, colours, strict=True)]
    if len(starts):
        entries.append(("start", STATE_COLOURS[5]))
    if len(goals):
        entries.append(("goal", STATE_COLOURS[6]))
    return with_legend(image, entries)


def render_distance(
    goal_distance: Any, lattice: Any = None, *, scale: int | None = None
) -> Image.Image:
    """Draw a goal-distance field as a heat map, with a colour scale below it.

    Finite distances go linearly from the lowest colour of
    :data:`~caplan.render.DISTANCE_COLOURS` (dark purple, at the smallest distance: the
    goal) to the highest (yellow, at the largest). Cells without a distance (``inf`` or
    ``nan``: blocked or unreachable) are drawn in their state colour
    (:data:`~caplan.render.STATE_COLOURS`) when ``lattice`` is given, else in
    :data:`~caplan.render.NO_DISTANCE_COLOUR`. Where a pixel covers several cells, a cell
    without a distance wins over the others, else the pixel shows the lowest distance
    under it. The margin holds the colour bar with the smallest and largest distance
    written at its ends.

    Parameters
    ----------
    goal_distance
        2-D float array ``[y, x]`` (``PlanResult.goal_distance``), ``inf`` where no GD.
    lattice
        Optional 2-D integer array ``[y, x]`` of codes 0..11, the same shape.
    scale
        Pixels per cell; ``None`` picks one with :func:`~caplan.render.cell_scale`.

    Returns
    -------
    PIL.Image.Image
        An RGB image: the heat map in the top-left ``width * scale`` x ``height * scale``
        pixels, the colour bar below.

    Raises
    ------
    TypeError
        If the field is not numeric or the lattice does not hold integers.
    ValueError
        If the field is not 2-D or is empty, the lattice has another shape or invalid
        codes, or the picture would be larger than
        :data:`~caplan.render.MAX_PICTURE_PIXELS`.

    Examples
    --------
    >>> import numpy as np
    >>> field = np.array([[0.0, 1.0, np.inf]])
    >>> image = render_distance(field, scale=10)
    >>> from caplan.render import DISTANCE_COLOURS
    >>> image.getpixel((5, 5)) == DISTANCE_COLOURS[0], image.getpixel((25, 5))
    (True, (64, 64, 64))
    """
    field = np.asarray(goal_distance)
    if field.dtype.kind not in "biuf":
        raise TypeError(f"goal_distance must hold numbers, not {field.dtype}")
    if field.ndim != 2 or field.size == 0:
        raise ParameterError(
            f"goal_distance must be a non-empty 2-D [y, x] array, not {field.shape}"
        )
    codes = None
    if lattice is not None:
        codes = cell_codes(lattice, "lattice", ndim=2)
        if codes.shape != field.shape:
            raise ParameterError(
                f"lattice shape {codes.shape} differs from goal_distance shape {field.shape}"
            )
    height, width = field.shape
    geometry = layout(width, height, scale)

    field = field.astype(np.float64, copy=False)
    finite = np.isfinite(field)
    low = float(field[finite].min()) if finite.any() else None
    high = float(field[finite].max()) if finite.any() else None

    # Where cells share a pixel, a cell without GD wins (drawn in the state colour of
    # the most important such cell), else the pixel shows the lowest GD under it.
    distance = geometry.reduce(np.where(finite, field, np.inf), np.minimum)
    rgb = np.empty((*distance.shape, 3), dtype=np.uint8)
    if codes is None:
        missing = geometry.reduce(~finite, np.maximum)
        rgb[missing] = NO_DISTANCE_COLOUR
    else:
        ranks = np.where(finite, 0, CODE_RANK[codes] + 1).astype(np.uint8)
        ranks = geometry.reduce(ranks, np.maximum)
        missing = ranks > 0
        rgb[missing] = CODE_RGB[_PRIORITY[ranks[missing] - 1]]
    if low is not None and high is not None:
        span = high - low
        fraction = (distance[~missing] - low) / span if span > 0 else 0.0
        rgb[~missing] = heat(np.broadcast_to(fraction, int((~missing).sum())))
    image = geometry.enlarge(Image.fromarray(rgb))
    return with_colour_bar(image, low, high)


# Inputs ----------------------------------------------------------------------------


def cell_codes(array: Any, name: str, *, ndim: int) -> np.ndarray:
    """``array`` as an integer array of cell codes 0..11 with ``ndim`` axes (bools as
    uint8); ``name`` is what the error messages call it."""
    codes = np.asarray(array)
    if codes.dtype.kind not in "biu":
        raise TypeError(f"{name} must hold integer cell codes 0..{MAX_CODE}, not {codes.dtype}")
    if codes.ndim != ndim:
        axes = "[y, x]" if ndim == 2 else "[frame, y, x]"
        raise ParameterError(f"{name} must be a {ndim}-D {axes} array, not {codes.ndim}-D")
    if codes.size == 0:
        raise ParameterError(f"{name} is empty (shape {codes.shape})")
    if codes.dtype.kind == "b":
        return codes.astype(np.uint8)
    bad = (codes < 0) | (codes > MAX_CODE)
    if bad.any():
        *frame, y, x = np.argwhere(bad)[0].tolist()
        where = f"frame {frame[0]}, cell ({x}, {y})" if frame else f"cell ({x}, {y})"
        value = codes[(*frame, y, x)]
        raise ParameterError(f"{name} {where} holds {value}; codes must be 0..{MAX_CODE}")
    return codes


def _route_points(name: Any, route: Any, width: int, height: int) -> np.ndarray:
    points = np.asarray(route)
    if points.size == 0:
        return np.empty((0, 2), dtype=np.int64)
    if points.dtype.kind not in "iu":
        raise TypeError(f"route {name!r} must hold integer (x, y) cells, not {points.dtype}")
    if points.ndim != 2 or points.shape[1] != 2:
        raise ParameterError(
            f"route {name!r} must be an (N, 2) array of (x, y) cells, not shape {points.shape}"
        )
    points = points.astype(np.int64)
    outside = (
        (points[:, 0] < 0) | (points[:, 0] >= width) | (points[:, 1] < 0) | (points[:, 1] >= height)
    )
    if outside.any():
        x, y = points[np.argmax(outside)].tolist()
        raise ParameterError(
            f"route {name!r} has the cell ({x}, {y}) outside the {width}x{height} lattice"
        )
    return points


def _marker_cells(codes: np.ndarray, code: int, endpoints: Sequence[np.ndarray]) -> np.ndarray:
    """The ``(x, y)`` cells holding ``code``, else the given route endpoints."""
    cells = np.argwhere(codes == code)[:, ::-1]
    if len(cells) or not endpoints:
        return cells
    return np.unique(np.stack(endpoints), axis=0)


# Drawing ---------------------------------------------------------------------------


def _turns(points: np.ndarray) -> np.ndarray:
    """The route's first and last cells and the cells where its step changes."""
    if len(points) < 3:
        return points
    steps = np.diff(points, axis=0)
    keep = np.ones(len(points), dtype=bool)
    keep[1:-1] = np.any(steps[1:] != steps[:-1], axis=1)
    return points[keep]


def _line_widths(geometry: Layout, count: int) -> list[int]:
    """Line width of each of ``count`` routes, widest first.

    The last route is about ``scale // 3`` wide (less when many routes must share a cell);
    each earlier one is wider by a rim on both sides. No rims at 1 or 2 pixels per cell.
    """
    scale = 6 if geometry.scale is None else geometry.scale
    if scale < 3:
        return [1] * count
    rim = max(1, scale // 5)
    base = max(1, min(scale // 3, scale - 2 * rim * (count - 1)))
    return [base + 2 * rim * (count - 1 - order) for order in range(count)]


def _draw_route(
    draw: ImageDraw.ImageDraw, geometry: Layout, points: np.ndarray, colour: RGB, width: int
) -> None:
    pixels = geometry.centres(_turns(points))
    if len(pixels) == 1 or not np.any(pixels != pixels[0]):
        x, y = pixels[0].tolist()
        half = (width - 1) / 2
        draw.ellipse((x - half, y - half, x + half, y + half), fill=colour)
        return
    draw.line(
        pixels.ravel().tolist(), fill=colour, width=width, joint="curve" if width > 2 else None
    )


def _draw_marker(draw: ImageDraw.ImageDraw, geometry: Layout, x: int, y: int, colour: RGB) -> None:
    if geometry.scale is not None and geometry.scale >= 3:
        outline = OUTLINE if geometry.scale >= 6 else None
        draw.rectangle(geometry.box(x, y), fill=colour, outline=outline)
        return
    half = 4 if geometry.scale is None else 2
    centre_x, centre_y = geometry.centres(np.array([[x, y]]))[0].tolist()
    box = (centre_x - half, centre_y - half, centre_x + half, centre_y + half)
    draw.rectangle(box, fill=colour, outline=OUTLINE)


def map_image(
    codes: np.ndarray,
    geometry: Layout,
    paint: Sequence[tuple[np.ndarray, RGB]] = (),
) -> Image.Image:
    """The picture of ``codes`` ``[y, x]``, with the ``paint`` cells in their colours."""
    rgb = CODE_RGB[shown_codes(codes, geometry)]
    for points, colour in paint:
        rgb[points[:, 1], points[:, 0]] = colour
    return geometry.enlarge(Image.fromarray(rgb))


def shown_codes(codes: np.ndarray, geometry: Layout) -> np.ndarray:
    """The code each pixel shows: with less than one pixel per cell, the most important
    (:data:`~caplan.render.colours.DRAW_PRIORITY`) of the cells under it."""
    if geometry.scale is not None:
        return codes
    return _PRIORITY[geometry.reduce(CODE_RANK[codes], np.maximum)]
