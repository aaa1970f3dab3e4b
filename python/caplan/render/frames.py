"""Pictures of a CA run's phases, one per frame, for the animations of ``caplan plan
--animate``: the enlargement, each ECR step, the diffusion wave and the route."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from PIL import Image

from caplan.errors import ParameterError
from caplan.render.canvas import animation_layout, with_titles
from caplan.render.lattice import cell_codes, map_image


def render_frames(
    frames: Any, labels: Sequence[str] | None = None, *, scale: int | None = None
) -> list[Image.Image]:
    """Draw the frames of a CA run, one image per frame, all of the same size.

    Parameters
    ----------
    frames
        3-D integer array ``[frame, y, x]`` of codes 0..11: the cell states of docs/model.md §1,
        and 8 (GD set by a lateral update, GDLS, in this step), 9 (set by a diagonal
        update, GDDS, in this step), 10 (GD set before this step), 11 (route cell).
        Colours in :data:`~caplan.render.FRAME_COLOURS`.
    labels
        Optional text for each frame (e.g. ``"shade 3"``), written in a margin above
        the map. Without labels the images are exactly the map.
    scale
        Pixels per cell; ``None`` picks one with :func:`~caplan.render.cell_scale`.

    Returns
    -------
    list of PIL.Image.Image
        One RGB image per frame.

    Raises
    ------
    TypeError
        If the frames do not hold integers.
    ValueError
        If they are not 3-D, hold a code outside 0..11, the number of labels differs
        from the number of frames, or the frames would be larger together than
        :data:`~caplan.render.MAX_ANIMATION_PIXELS`.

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
            raise ParameterError(f"got {len(labels)} labels for 0 frames")
        return []
    codes = cell_codes(array, "frames", ndim=3)
    count, height, width = codes.shape
    texts = None
    if labels is not None:
        if isinstance(labels, str):
            raise TypeError("labels must be a sequence of strings, one per frame, not a string")
        texts = [str(label) for label in labels]
        if len(texts) != count:
            raise ParameterError(f"got {len(texts)} labels for {count} frames")
    geometry = animation_layout(width, height, scale, count)
    images = [map_image(codes[index], geometry) for index in range(count)]
    if texts is None:
        return images
    return with_titles(images, texts)
