"""Pictures of lattices, routes, goal-distance fields and CA runs, as PIL images.

Points are ``(x, y)``: x the column, y the row, origin at the top-left cell, as in the
map image. Arrays are indexed ``[y, x]``. Every ``render_*`` function returns new RGB
:class:`PIL.Image.Image` objects and never prints or shows anything. :func:`save_png`
and :func:`save_gif` write them and refuse to overwrite a file unless asked to.

Scale: a picture has ``scale`` x ``scale`` pixels per cell. With ``scale=None`` (the
default) :func:`cell_scale` picks the scale so that the long side is about 800 pixels.
A map with more than 800 cells on its long side is sampled down (nearest cell) to
exactly 800 pixels on its long side. Routes and start/goal markers are then drawn on the
sampled picture, so they stay visible. An explicit ``scale`` is always honoured exactly.

Colours follow the paper: see :data:`STATE_COLOURS`, :data:`ROUTE_COLOURS`,
:data:`FRAME_COLOURS` and :data:`DISTANCE_COLOURS`.
"""

from __future__ import annotations

import contextlib
import functools
import operator
import os
from collections.abc import Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from types import MappingProxyType
from typing import IO, Any

import numpy as np
from PIL import Image, ImageDraw, ImageFont, features

RGB = tuple[int, int, int]

#: Colour of each cell state (SPEC §1 codes).
STATE_COLOURS: Mapping[int, RGB] = MappingProxyType(
    {
        0: (255, 255, 255),  # free: white
        1: (0, 128, 0),  # wall: green
        2: (0, 0, 0),  # obstacle: black
        3: (150, 225, 150),  # virtual wall: light green
        4: (96, 96, 96),  # virtual obstacle: dark grey
        5: (255, 220, 0),  # start: yellow
        6: (0, 0, 255),  # goal: blue
        7: (200, 200, 200),  # shaded: light grey
    }
)

#: Colour of the route of each variant (the paper's Fig. 12).
ROUTE_COLOURS: Mapping[str, RGB] = MappingProxyType(
    {
        "PATHP": (30, 144, 255),  # blue
        "PATHP+D": (220, 20, 20),  # red
        "PATHP+D+S": (0, 0, 0),  # black
    }
)

#: Colours given, in order, to routes whose name is not in :data:`ROUTE_COLOURS`.
FALLBACK_ROUTE_COLOURS: tuple[RGB, ...] = (
    (255, 0, 255),  # magenta
    (255, 140, 0),  # orange
    (0, 170, 170),  # teal
    (140, 80, 20),  # brown
    (130, 60, 200),  # purple
    (120, 170, 0),  # olive
)

#: Colour of each code of an animation frame: the cell states 0..7 and four more codes.
FRAME_COLOURS: Mapping[int, RGB] = MappingProxyType(
    {
        **STATE_COLOURS,
        8: (255, 140, 0),  # GD set by a lateral update (GDLS) in this step: orange
        9: (150, 60, 210),  # GD set by a diagonal update (GDDS) in this step: purple
        10: (200, 222, 250),  # GD set before this step: pale blue
        11: (220, 20, 20),  # route cell: red
    }
)

#: Control colours of the goal-distance heat map (viridis-like), lowest distance first.
DISTANCE_COLOURS: tuple[RGB, ...] = (
    (68, 1, 84),
    (71, 44, 122),
    (59, 81, 139),
    (44, 113, 142),
    (33, 145, 140),
    (39, 173, 129),
    (92, 200, 99),
    (170, 220, 50),
    (253, 231, 37),
)

#: Colour of a cell without goal distance when :func:`render_distance` has no lattice.
NO_DISTANCE_COLOUR: RGB = (64, 64, 64)

_TARGET = 800
_MAX_SCALE = 16
_MAX_CODE = max(FRAME_COLOURS)
_LUT = np.array([FRAME_COLOURS[code] for code in range(_MAX_CODE + 1)], dtype=np.uint8)
_BACKGROUND: RGB = (255, 255, 255)
_TEXT: RGB = (0, 0, 0)
_RULE: RGB = (150, 150, 150)
_OUTLINE: RGB = (40, 40, 40)
_PAD = 6
# Colours of a GIF palette; the rest of the 256 entries are kept for twin entries.
_GIF_COLOURS = 240


def cell_scale(width: int, height: int, *, target: int = 800, max_scale: int = 16) -> int:
    """Return the pixels per cell that make a ``width`` x ``height`` map about ``target`` wide.

    The long side of the picture is ``target // max(width, height)`` pixels per cell,
    clamped to ``1 .. max_scale``. A map with more than ``target`` cells on its long side
    gets 1: the ``render_*`` functions, when their ``scale`` is ``None``, then sample that
    picture down (nearest cell) so that its long side is exactly ``target`` pixels.

    Parameters
    ----------
    width, height
        The map's size in cells: ``width`` columns (x) and ``height`` rows (y).
    target
        The wanted long side of the picture, in pixels.
    max_scale
        The largest number of pixels per cell.

    Returns
    -------
    int
        Pixels per cell, between 1 and ``max_scale``.

    Raises
    ------
    ValueError
        If a size, ``target`` or ``max_scale`` is smaller than 1.

    Examples
    --------
    >>> cell_scale(100, 100)
    8
    >>> cell_scale(1, 1), cell_scale(4096, 4096)
    (16, 1)
    """
    values = {
        "width": operator.index(width),
        "height": operator.index(height),
        "target": operator.index(target),
        "max_scale": operator.index(max_scale),
    }
    for name, value in values.items():
        if value < 1:
            raise ValueError(f"{name} must be at least 1, not {value}")
    long_side = max(values["width"], values["height"])
    return max(1, min(values["max_scale"], values["target"] // long_side))


def render_lattice(lattice: Any, *, scale: int | None = None) -> Image.Image:
    """Draw a lattice: one ``scale`` x ``scale`` block per cell, coloured by its code.

    Parameters
    ----------
    lattice
        2-D integer array ``[y, x]`` of codes 0..11: the cell states of SPEC §1 (colours
        in :data:`STATE_COLOURS`) or the frame codes 8..11 (:data:`FRAME_COLOURS`).
    scale
        Pixels per cell; ``None`` picks one with :func:`cell_scale` (see the module notes
        on large maps).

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
        If it is not 2-D, is empty or holds a code outside 0..11, or ``scale`` < 1.

    Examples
    --------
    >>> import numpy as np
    >>> lattice = np.zeros((3, 4), np.uint8)
    >>> lattice[1, 2] = 2  # an obstacle at (x, y) = (2, 1)
    >>> image = render_lattice(lattice, scale=10)
    >>> image.size, image.getpixel((25, 15))
    ((40, 30), (0, 0, 0))
    """
    codes = _codes(lattice, "lattice", ndim=2)
    layout = _layout(codes.shape[1], codes.shape[0], scale)
    return _map_image(codes, layout)


def render_overlay(
    lattice: Any,
    routes: Mapping[str, Any],
    *,
    scale: int | None = None,
    labels: bool = True,
) -> Image.Image:
    """Draw a lattice with one or more routes over it, and the start and goal on top.

    Each route is a polyline through the centres of its cells, in its variant's colour
    (:data:`ROUTE_COLOURS`; other names get :data:`FALLBACK_ROUTE_COLOURS` in turn). At
    1 or 2 pixels per cell the route's cells are also filled with that colour. When there
    are several routes, each one is drawn wider than the ones after it, so where routes
    share cells the earlier ones show as a rim around the later ones. The start (code 5)
    and goal (code 6) are drawn last, as filled squares covering their cell (outlined
    squares of 5 pixels at 1 or 2 pixels per cell, of 9 on a sampled-down picture). A
    lattice without codes 5 and 6 (a bare map) gets its markers from the routes' first and
    last cells.

    Parameters
    ----------
    lattice
        2-D integer array ``[y, x]`` of codes 0..11, usually ``PlanResult.lattice``.
    routes
        ``{variant name: (N, 2) integer array of (x, y) cells}``, in drawing order.
        ``None`` values (no route) and empty arrays are skipped.
    scale
        Pixels per cell; ``None`` picks one with :func:`cell_scale`.
    labels
        Add a legend (a colour swatch and the name of each route, the start and the goal)
        in a margin below the map. Without it the image is exactly the map.

    Returns
    -------
    PIL.Image.Image
        An RGB image; the map fills its top-left ``width * scale`` x ``height * scale``
        pixels.

    Raises
    ------
    TypeError
        If the lattice or a route does not hold integers.
    ValueError
        If the lattice is not a valid 2-D array of codes, or a route is not an (N, 2)
        array of cells inside the lattice.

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
    codes = _codes(lattice, "lattice", ndim=2)
    height, width = codes.shape
    layout = _layout(width, height, scale)
    if not isinstance(routes, Mapping):
        raise TypeError(f"routes must be a mapping of variant name to route, not {routes!r}")
    named = [
        (str(name), points)
        for name, route in routes.items()
        if route is not None and len(points := _route_points(name, route, width, height))
    ]
    colours = _route_colours([name for name, _ in named])

    small = layout.scale is not None and layout.scale < 3
    paint = (
        [(points, colour) for (_, points), colour in zip(named, colours, strict=True)]
        if small
        else []
    )
    image = _map_image(codes, layout, paint=paint)

    draw = ImageDraw.Draw(image)
    widths = _line_widths(layout, len(named))
    for (_, points), colour, line_width in zip(named, colours, widths, strict=True):
        _draw_route(draw, layout, points, colour, line_width)

    starts = _marker_cells(codes, 5, [points[0] for _, points in named])
    goals = _marker_cells(codes, 6, [points[-1] for _, points in named])
    for cells, code in ((starts, 5), (goals, 6)):
        for x, y in cells.tolist():
            _draw_marker(draw, layout, x, y, STATE_COLOURS[code])

    if not labels:
        return image
    entries = [(name, colour) for (name, _), colour in zip(named, colours, strict=True)]
    if len(starts):
        entries.append(("start", STATE_COLOURS[5]))
    if len(goals):
        entries.append(("goal", STATE_COLOURS[6]))
    return _with_legend(image, entries)


def render_distance(
    goal_distance: Any, lattice: Any = None, *, scale: int | None = None
) -> Image.Image:
    """Draw a goal-distance field as a heat map, with a colour scale below it.

    Finite distances go linearly from the lowest colour of :data:`DISTANCE_COLOURS`
    (dark purple, at the smallest distance: the goal) to the highest (yellow, at the
    largest). Cells without a distance (``inf`` or ``nan``: blocked or unreachable) are
    drawn in their state colour (:data:`STATE_COLOURS`) when ``lattice`` is given, else
    in :data:`NO_DISTANCE_COLOUR`. The margin holds the colour bar with the smallest and
    largest distance written at its ends.

    Parameters
    ----------
    goal_distance
        2-D float array ``[y, x]`` (``PlanResult.goal_distance``), ``inf`` where no GD.
    lattice
        Optional 2-D integer array ``[y, x]`` of codes 0..11, the same shape.
    scale
        Pixels per cell; ``None`` picks one with :func:`cell_scale`.

    Returns
    -------
    PIL.Image.Image
        An RGB image; the map fills its top-left ``width * scale`` x ``height * scale``
        pixels.

    Raises
    ------
    TypeError
        If the field is not numeric or the lattice does not hold integers.
    ValueError
        If the field is not 2-D or is empty, or the lattice has another shape or invalid
        codes.

    Examples
    --------
    >>> import numpy as np
    >>> field = np.array([[0.0, 1.0, np.inf]])
    >>> image = render_distance(field, scale=10)
    >>> image.getpixel((5, 5)) == DISTANCE_COLOURS[0], image.getpixel((25, 5))
    (True, (64, 64, 64))
    """
    field = np.asarray(goal_distance)
    if field.dtype.kind not in "biuf":
        raise TypeError(f"goal_distance must hold numbers, not {field.dtype}")
    if field.ndim != 2 or field.size == 0:
        raise ValueError(f"goal_distance must be a non-empty 2-D [y, x] array, not {field.shape}")
    codes = None
    if lattice is not None:
        codes = _codes(lattice, "lattice", ndim=2)
        if codes.shape != field.shape:
            raise ValueError(
                f"lattice shape {codes.shape} differs from goal_distance shape {field.shape}"
            )
    height, width = field.shape
    layout = _layout(width, height, scale)

    field = field.astype(np.float64, copy=False)
    finite = np.isfinite(field)
    low = float(field[finite].min()) if finite.any() else None
    high = float(field[finite].max()) if finite.any() else None

    sampled_field = _sample(field, layout)
    sampled_finite = np.isfinite(sampled_field)
    if codes is None:
        rgb = np.empty((*sampled_field.shape, 3), dtype=np.uint8)
        rgb[...] = NO_DISTANCE_COLOUR
    else:
        rgb = _LUT[_sample(codes, layout)]
    if low is not None and high is not None:
        span = high - low
        fraction = (sampled_field[sampled_finite] - low) / span if span > 0 else 0.0
        rgb[sampled_finite] = _heat(np.broadcast_to(fraction, sampled_finite.sum()))
    image = _scaled(Image.fromarray(rgb), layout)
    return _with_colour_bar(image, low, high)


def render_frames(
    frames: Any, labels: Sequence[str] | None = None, *, scale: int | None = None
) -> list[Image.Image]:
    """Draw the frames of a CA run, one image per frame, all of the same size.

    Parameters
    ----------
    frames
        3-D integer array ``[frame, y, x]`` of codes 0..11: the cell states of SPEC §1,
        and 8 (GD set by a lateral update, GDLS, in this step), 9 (set by a diagonal
        update, GDDS, in this step), 10 (GD set before this step), 11 (route cell).
        Colours in :data:`FRAME_COLOURS`.
    labels
        Optional text for each frame (e.g. ``"shade 3"``), written in a margin above
        the map. Without labels the images are exactly the map.
    scale
        Pixels per cell; ``None`` picks one with :func:`cell_scale`.

    Returns
    -------
    list of PIL.Image.Image
        One RGB image per frame.

    Raises
    ------
    TypeError
        If the frames do not hold integers.
    ValueError
        If they are not 3-D, hold a code outside 0..11, or the number of labels differs
        from the number of frames.

    Examples
    --------
    >>> import numpy as np
    >>> frames = np.zeros((2, 3, 3), np.uint8)
    >>> frames[1, 1, 1] = 8
    >>> images = render_frames(frames, ["diffuse 0", "diffuse 1"], scale=8)
    >>> len(images), images[0].size == images[1].size
    (2, True)
    """
    array = np.asarray(frames)
    if array.ndim == 3 and array.shape[0] == 0:
        if labels is not None and len(labels) != 0:
            raise ValueError(f"got {len(labels)} labels for 0 frames")
        return []
    codes = _codes(array, "frames", ndim=3)
    count, height, width = codes.shape
    texts = None
    if labels is not None:
        if isinstance(labels, str):
            raise TypeError("labels must be a sequence of strings, one per frame, not a string")
        texts = [str(label) for label in labels]
        if len(texts) != count:
            raise ValueError(f"got {len(texts)} labels for {count} frames")
    layout = _layout(width, height, scale)
    images = [_map_image(codes[index], layout) for index in range(count)]
    if texts is None:
        return images
    return _with_titles(images, texts)


def save_png(image: Image.Image, path: str | os.PathLike[str], *, overwrite: bool = False) -> None:
    """Write ``image`` to ``path`` as a PNG.

    Raises
    ------
    FileExistsError
        If ``path`` exists and ``overwrite`` is false.
    """
    with _new_file(path, overwrite) as file:
        image.save(file, format="PNG")


def save_gif(
    images: Iterable[Image.Image],
    path: str | os.PathLike[str],
    *,
    duration_ms: float = 80,
    overwrite: bool = False,
) -> None:
    """Write ``images`` to ``path`` as an animated GIF, one frame per image, looping forever.

    All images share one palette: their exact colours when there are at most 240 of them,
    else 240 colours chosen by median cut. Pillow merges a frame that is identical to the
    one before it into that one; to keep one GIF frame per image, such a frame gets its
    top-left pixel from a twin palette entry of the same colour, so it looks the same but
    is a frame of its own.

    Parameters
    ----------
    images
        The frames, all of the same size (e.g. from :func:`render_frames`).
    path
        The file to write.
    duration_ms
        How long each frame shows, in milliseconds (GIF stores hundredths of a second).
    overwrite
        Replace ``path`` if it exists.

    Raises
    ------
    FileExistsError
        If ``path`` exists and ``overwrite`` is false.
    ValueError
        If there are no images, they differ in size, or ``duration_ms`` is not positive.
    """
    frames = [image.convert("RGB") for image in images]
    if not frames:
        raise ValueError("save_gif needs at least one image")
    sizes = {frame.size for frame in frames}
    if len(sizes) != 1:
        raise ValueError(f"all images must have the same size, got {sorted(sizes)}")
    duration = float(duration_ms)
    if not (duration > 0 and np.isfinite(duration)):
        raise ValueError(f"duration_ms must be a positive number, not {duration_ms!r}")
    palette, indices = _shared_palette(frames)
    indices = _distinct_consecutive(indices, palette)
    palette_bytes = np.asarray(palette, dtype=np.uint8).tobytes()
    paletted = []
    for index in indices:
        frame = Image.frombytes("P", frames[0].size, index.tobytes())
        frame.putpalette(palette_bytes)
        paletted.append(frame)
    with _new_file(path, overwrite) as file:
        paletted[0].save(
            file,
            format="GIF",
            save_all=True,
            append_images=paletted[1:],
            duration=round(duration),
            loop=0,
            optimize=False,
            disposal=1,
        )


# Layout ----------------------------------------------------------------------------


@dataclass(frozen=True)
class _Layout:
    """Where the cells of a ``width`` x ``height`` map go in a picture."""

    width: int
    height: int
    pixel_width: int
    pixel_height: int
    scale: int | None  # pixels per cell, or None when the map is sampled down

    def centres(self, points: np.ndarray) -> np.ndarray:
        """The pixel at the centre of each ``(x, y)`` cell, as an (N, 2) array."""
        x = ((2 * points[:, 0] + 1) * self.pixel_width) // (2 * self.width)
        y = ((2 * points[:, 1] + 1) * self.pixel_height) // (2 * self.height)
        return np.stack([x, y], axis=1)

    def box(self, x: int, y: int) -> tuple[int, int, int, int]:
        """The first and last pixel columns and rows of cell ``(x, y)``."""
        return (
            x * self.pixel_width // self.width,
            y * self.pixel_height // self.height,
            (x + 1) * self.pixel_width // self.width - 1,
            (y + 1) * self.pixel_height // self.height - 1,
        )


def _layout(width: int, height: int, scale: int | None) -> _Layout:
    if scale is None:
        pixels = cell_scale(width, height, target=_TARGET, max_scale=_MAX_SCALE)
        long_side = max(width, height)
        if long_side * pixels <= _TARGET:
            return _Layout(width, height, width * pixels, height * pixels, pixels)
        return _Layout(
            width,
            height,
            max(1, round(width * _TARGET / long_side)),
            max(1, round(height * _TARGET / long_side)),
            None,
        )
    if isinstance(scale, bool):
        raise TypeError(f"scale must be an integer number of pixels per cell, not {scale!r}")
    try:
        pixels = operator.index(scale)
    except TypeError:
        raise TypeError(
            f"scale must be an integer number of pixels per cell, not {scale!r}"
        ) from None
    if pixels < 1:
        raise ValueError(f"scale must be at least 1 pixel per cell, not {pixels}")
    return _Layout(width, height, width * pixels, height * pixels, pixels)


def _sample(array: np.ndarray, layout: _Layout) -> np.ndarray:
    """The cell under the centre of each pixel when the map is sampled down, else ``array``."""
    if layout.scale is not None:
        return array
    rows = ((2 * np.arange(layout.pixel_height) + 1) * layout.height) // (2 * layout.pixel_height)
    columns = ((2 * np.arange(layout.pixel_width) + 1) * layout.width) // (2 * layout.pixel_width)
    return array[rows[:, None], columns[None, :]]


def _scaled(image: Image.Image, layout: _Layout) -> Image.Image:
    if image.size == (layout.pixel_width, layout.pixel_height):
        return image
    return image.resize((layout.pixel_width, layout.pixel_height), Image.Resampling.NEAREST)


def _map_image(
    codes: np.ndarray,
    layout: _Layout,
    paint: Sequence[tuple[np.ndarray, RGB]] = (),
) -> Image.Image:
    rgb = _LUT[_sample(codes, layout)]
    for points, colour in paint:
        rgb[points[:, 1], points[:, 0]] = colour
    return _scaled(Image.fromarray(rgb), layout)


# Inputs ----------------------------------------------------------------------------


def _codes(array: Any, name: str, *, ndim: int) -> np.ndarray:
    codes = np.asarray(array)
    if codes.dtype.kind not in "biu":
        raise TypeError(f"{name} must hold integer cell codes 0..{_MAX_CODE}, not {codes.dtype}")
    if codes.ndim != ndim:
        axes = "[y, x]" if ndim == 2 else "[frame, y, x]"
        raise ValueError(f"{name} must be a {ndim}-D {axes} array, not {codes.ndim}-D")
    if codes.size == 0:
        raise ValueError(f"{name} is empty (shape {codes.shape})")
    if codes.dtype.kind == "b":
        return codes.astype(np.uint8)
    bad = (codes < 0) | (codes > _MAX_CODE)
    if bad.any():
        *frame, y, x = np.argwhere(bad)[0].tolist()
        where = f"frame {frame[0]}, cell ({x}, {y})" if frame else f"cell ({x}, {y})"
        value = codes[(*frame, y, x)]
        raise ValueError(f"{name} {where} holds {value}; codes must be 0..{_MAX_CODE}")
    return codes


def _route_points(name: Any, route: Any, width: int, height: int) -> np.ndarray:
    points = np.asarray(route)
    if points.size == 0:
        return np.empty((0, 2), dtype=np.int64)
    if points.dtype.kind not in "iu":
        raise TypeError(f"route {name!r} must hold integer (x, y) cells, not {points.dtype}")
    if points.ndim != 2 or points.shape[1] != 2:
        raise ValueError(
            f"route {name!r} must be an (N, 2) array of (x, y) cells, not shape {points.shape}"
        )
    points = points.astype(np.int64)
    outside = (
        (points[:, 0] < 0) | (points[:, 0] >= width) | (points[:, 1] < 0) | (points[:, 1] >= height)
    )
    if outside.any():
        x, y = points[np.argmax(outside)].tolist()
        raise ValueError(
            f"route {name!r} has the cell ({x}, {y}) outside the {width}x{height} lattice"
        )
    return points


def _route_colours(names: Sequence[str]) -> list[RGB]:
    known = {variant.upper(): colour for variant, colour in ROUTE_COLOURS.items()}
    others: dict[str, RGB] = {}
    colours = []
    for name in names:
        colour = known.get(name.upper())
        if colour is None:
            if name not in others:
                others[name] = FALLBACK_ROUTE_COLOURS[len(others) % len(FALLBACK_ROUTE_COLOURS)]
            colour = others[name]
        colours.append(colour)
    return colours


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


def _line_widths(layout: _Layout, count: int) -> list[int]:
    """Line width of each of ``count`` routes, widest first.

    The last route is about ``scale // 3`` wide (less when many routes must share a cell);
    each earlier one is wider by a rim on both sides. No rims at 1 or 2 pixels per cell.
    """
    scale = 6 if layout.scale is None else layout.scale
    if scale < 3:
        return [1] * count
    rim = max(1, scale // 5)
    base = max(1, min(scale // 3, scale - 2 * rim * (count - 1)))
    return [base + 2 * rim * (count - 1 - order) for order in range(count)]


def _draw_route(
    draw: ImageDraw.ImageDraw, layout: _Layout, points: np.ndarray, colour: RGB, width: int
) -> None:
    pixels = layout.centres(_turns(points))
    if len(pixels) == 1 or not np.any(pixels != pixels[0]):
        x, y = pixels[0].tolist()
        half = (width - 1) / 2
        draw.ellipse((x - half, y - half, x + half, y + half), fill=colour)
        return
    draw.line(
        pixels.ravel().tolist(), fill=colour, width=width, joint="curve" if width > 2 else None
    )


def _draw_marker(draw: ImageDraw.ImageDraw, layout: _Layout, x: int, y: int, colour: RGB) -> None:
    if layout.scale is not None and layout.scale >= 3:
        outline = _OUTLINE if layout.scale >= 6 else None
        draw.rectangle(layout.box(x, y), fill=colour, outline=outline)
        return
    half = 4 if layout.scale is None else 2
    centre_x, centre_y = layout.centres(np.array([[x, y]]))[0].tolist()
    box = (centre_x - half, centre_y - half, centre_x + half, centre_y + half)
    draw.rectangle(box, fill=colour, outline=_OUTLINE)


@functools.lru_cache(maxsize=1)
def _font() -> ImageFont.FreeTypeFont | ImageFont.ImageFont:
    if features.check_module("freetype2"):
        return ImageFont.load_default(size=12)
    return ImageFont.load_default()


def _text_size(text: str) -> tuple[int, int]:
    left, _, right, bottom = _font().getbbox(text)
    return int(right - left), int(bottom)


def _line_height() -> int:
    return _text_size("Agy+")[1]


def _canvas(width: int, height: int) -> tuple[Image.Image, ImageDraw.ImageDraw]:
    canvas = Image.new("RGB", (width, height), _BACKGROUND)
    return canvas, ImageDraw.Draw(canvas)


def _frame_map(draw: ImageDraw.ImageDraw, left: int, top: int, image: Image.Image) -> None:
    """Rule off the map from the margin beside and below it."""
    right, bottom = left + image.width, top + image.height
    draw.line((left, bottom, right, bottom), fill=_RULE)
    if top > 0:
        draw.line((left, top - 1, right, top - 1), fill=_RULE)
    draw.line((right, top, right, bottom), fill=_RULE)


def _with_legend(image: Image.Image, entries: Sequence[tuple[str, RGB]]) -> Image.Image:
    if not entries:
        return image
    line = _line_height()
    swatch = line
    widths = [swatch + 4 + _text_size(name)[0] for name, _ in entries]
    width = max(image.width, max(widths) + 2 * _PAD)
    rows: list[list[int]] = [[]]
    used = _PAD
    for index, entry_width in enumerate(widths):
        if rows[-1] and used + entry_width + _PAD > width:
            rows.append([])
            used = _PAD
        rows[-1].append(index)
        used += entry_width + 2 * _PAD
    height = image.height + _PAD + len(rows) * (line + _PAD)
    canvas, draw = _canvas(width, height)
    canvas.paste(image, (0, 0))
    _frame_map(draw, 0, 0, image)
    top = image.height + _PAD
    for row in rows:
        left = _PAD
        for index in row:
            name, colour = entries[index]
            draw.rectangle(
                (left, top, left + swatch - 1, top + swatch - 1), fill=colour, outline=_OUTLINE
            )
            draw.text((left + swatch + 4, top), name, fill=_TEXT, font=_font())
            left += widths[index] + 2 * _PAD
        top += line + _PAD
    return canvas


def _heat(fraction: np.ndarray) -> np.ndarray:
    """RGB colours of the heat map at ``fraction`` (0 = lowest distance, 1 = highest)."""
    stops = np.linspace(0.0, 1.0, len(DISTANCE_COLOURS))
    table = np.asarray(DISTANCE_COLOURS, dtype=np.float64)
    channels = [np.interp(fraction, stops, table[:, channel]) for channel in range(3)]
    return np.rint(np.stack(channels, axis=-1)).astype(np.uint8)


def _format_distance(value: float) -> str:
    return f"{value:.6g}"


def _with_colour_bar(image: Image.Image, low: float | None, high: float | None) -> Image.Image:
    line = _line_height()
    bar_height = 10
    if low is None or high is None:
        texts = ["no goal distance", "", ""]
    else:
        texts = [_format_distance(low), "goal distance", _format_distance(high)]
    text_widths = [_text_size(text)[0] for text in texts]
    width = max(image.width, 160, text_widths[0] + text_widths[2] + 2 * _PAD + 10)
    height = image.height + _PAD + bar_height + 3 + line + _PAD
    canvas, draw = _canvas(width, height)
    canvas.paste(image, (0, 0))
    _frame_map(draw, 0, 0, image)

    bar_width = width - 2 * _PAD
    top = image.height + _PAD
    if low is None:
        gradient = np.empty((bar_height, bar_width, 3), dtype=np.uint8)
        gradient[...] = NO_DISTANCE_COLOUR
    else:
        colours = _heat(np.linspace(0.0, 1.0, bar_width))
        gradient = np.broadcast_to(colours, (bar_height, bar_width, 3))
    canvas.paste(Image.fromarray(np.ascontiguousarray(gradient)), (_PAD, top))
    draw.rectangle((_PAD - 1, top - 1, _PAD + bar_width, top + bar_height), outline=_RULE)

    text_top = top + bar_height + 3
    draw.text((_PAD, text_top), texts[0], fill=_TEXT, font=_font())
    draw.text((width - _PAD - text_widths[2], text_top), texts[2], fill=_TEXT, font=_font())
    free = bar_width - text_widths[0] - text_widths[2] - 4 * _PAD
    if texts[1] and text_widths[1] <= free:
        draw.text(((width - text_widths[1]) // 2, text_top), texts[1], fill=_TEXT, font=_font())
    return canvas


def _with_titles(images: Sequence[Image.Image], texts: Sequence[str]) -> list[Image.Image]:
    line = _line_height()
    margin = line + 2 * _PAD
    width = max(images[0].width, max(_text_size(text)[0] for text in texts) + 2 * _PAD)
    titled = []
    for image, text in zip(images, texts, strict=True):
        canvas, draw = _canvas(width, image.height + margin)
        canvas.paste(image, (0, margin))
        _frame_map(draw, 0, margin, image)
        draw.text((_PAD, _PAD), text, fill=_TEXT, font=_font())
        titled.append(canvas)
    return titled


# Files -----------------------------------------------------------------------------


@contextlib.contextmanager
def _new_file(path: str | os.PathLike[str], overwrite: bool) -> Iterator[IO[bytes]]:
    """Open ``path`` for writing; refuse an existing file unless ``overwrite``.

    A file left half written by an error is removed.
    """
    target = Path(path)
    try:
        file = open(target, "wb" if overwrite else "xb")  # noqa: SIM115
    except FileExistsError:
        raise FileExistsError(
            f"{target} already exists; pass overwrite=True to replace it"
        ) from None
    try:
        with file:
            yield file
    except BaseException:
        target.unlink(missing_ok=True)
        raise


def _shared_palette(frames: Sequence[Image.Image]) -> tuple[list[RGB], list[np.ndarray]]:
    """One palette for all frames, and each frame's ``[y, x]`` uint8 palette indices."""
    colours: set[RGB] = set()
    for frame in frames:
        found = frame.getcolors(maxcolors=_GIF_COLOURS)
        if found is None:
            break
        colours.update(colour for _, colour in found)
        if len(colours) > _GIF_COLOURS:
            break
    else:
        palette = sorted(colours)
        lookup = np.zeros(1 << 24, dtype=np.uint8)
        lookup[_pack(np.asarray(palette, dtype=np.uint32))] = np.arange(len(palette))
        return palette, [lookup[_pack(np.asarray(frame, dtype=np.uint32))] for frame in frames]

    # Too many colours: a median-cut palette from a sample of the frames.
    sample = frames[:: max(1, len(frames) // 16)][:16]
    width, height = frames[0].size
    mosaic = Image.new("RGB", (width, height * len(sample)))
    for row, frame in enumerate(sample):
        mosaic.paste(frame, (0, row * height))
    reference = mosaic.quantize(
        colors=_GIF_COLOURS, method=Image.Quantize.MEDIANCUT, dither=Image.Dither.NONE
    )
    entries = reference.getpalette() or []
    palette = [tuple(entries[start : start + 3]) for start in range(0, len(entries), 3)]
    indices = [
        np.asarray(frame.quantize(palette=reference, dither=Image.Dither.NONE), dtype=np.uint8)
        for frame in frames
    ]
    used = max(int(index.max()) for index in indices) + 1
    return [(int(r), int(g), int(b)) for r, g, b in palette[:used]], indices


def _pack(rgb: np.ndarray) -> np.ndarray:
    return (rgb[..., 0] << 16) | (rgb[..., 1] << 8) | rgb[..., 2]


def _distinct_consecutive(indices: Sequence[np.ndarray], palette: list[RGB]) -> list[np.ndarray]:
    """Make every frame differ from the one before, without changing how it looks.

    A frame equal to the previous one gets its top-left pixel from the twin of that
    pixel's palette entry (an extra entry of the same colour, appended to ``palette``).
    """
    twin: dict[int, int] = {}
    original: dict[int, int] = {}
    result: list[np.ndarray] = []
    for index in indices:
        if result and np.array_equal(index, result[-1]):
            index = index.copy()
            current = int(index[0, 0])
            if current in original:
                index[0, 0] = original[current]
            else:
                if current not in twin and len(palette) < 256:
                    twin[current] = len(palette)
                    original[len(palette)] = current
                    palette.append(palette[current])
                # With no entry left, one corner pixel takes a neighbouring colour.
                index[0, 0] = twin.get(current, (current + 1) % len(palette))
        result.append(np.ascontiguousarray(index, dtype=np.uint8))
    return result
