"""Pictures of lattices, routes, goal-distance fields, CA runs and simulated runs.

Points are ``(x, y)``: x the column, y the row, origin at the top-left cell, as in the
map image. Arrays are indexed ``[y, x]``. Every ``render_*`` function returns new RGB
:class:`PIL.Image.Image` objects and never prints or shows anything;
:func:`save_picture` and :func:`save_gif` write them, whole or not at all, and refuse
to replace a file unless asked to.

- :mod:`~caplan.render.colours`: the colours of cell codes, routes, trajectories and
  the heat map;
- :mod:`~caplan.render.canvas`: the layout every picture shares (pixels per cell, the
  size limits, text, legends, titles, the colour bar);
- :mod:`~caplan.render.lattice`: :func:`render_lattice`, :func:`render_overlay`,
  :func:`render_distance`;
- :mod:`~caplan.render.frames`: :func:`render_frames`, the phases of a CA run;
- :mod:`~caplan.render.navigation`: :func:`render_trajectory`, :func:`render_animation`,
  simulated runs;
- :mod:`~caplan.render.files`: :func:`save_picture` (the format its suffix names),
  :func:`save_gif`.
"""

from caplan.render.canvas import MAX_ANIMATION_PIXELS, MAX_PICTURE_PIXELS, cell_scale
from caplan.render.colours import (
    DISTANCE_COLOURS,
    DRAW_PRIORITY,
    FALLBACK_ROUTE_COLOURS,
    FRAME_COLOURS,
    NO_DISTANCE_COLOUR,
    ROUTE_COLOURS,
    STATE_COLOURS,
    TRAJECTORY_COLOURS,
)
from caplan.render.files import (
    picture_format,
    picture_formats,
    save_gif,
    save_picture,
    save_png,
)
from caplan.render.frames import render_frames
from caplan.render.lattice import render_distance, render_lattice, render_overlay
from caplan.render.navigation import render_animation, render_trajectory

__all__ = [
    "DISTANCE_COLOURS",
    "DRAW_PRIORITY",
    "FALLBACK_ROUTE_COLOURS",
    "FRAME_COLOURS",
    "MAX_ANIMATION_PIXELS",
    "MAX_PICTURE_PIXELS",
    "NO_DISTANCE_COLOUR",
    "ROUTE_COLOURS",
    "STATE_COLOURS",
    "TRAJECTORY_COLOURS",
    "cell_scale",
    "picture_format",
    "picture_formats",
    "render_animation",
    "render_distance",
    "render_frames",
    "render_lattice",
    "render_overlay",
    "render_trajectory",
    "save_gif",
    "save_picture",
    "save_png",
]
