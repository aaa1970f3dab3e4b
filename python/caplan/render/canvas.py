"""How every picture is laid out and framed: cells to pixels, text, legends, titles,
the colour bar and margins.

Scale: a picture has ``scale`` x ``scale`` pixels per cell. With ``scale=None`` (the
default) :func:`cell_scale` picks the scale so that the long side is about 800 pixels.
A map with more than 800 cells on its long side is drawn with exactly 800 pixels on its
long side, each pixel showing the most important cell it covers
(:data:`~caplan.render.colours.DRAW_PRIORITY`), so that thin walls stay visible. Routes
and markers are then drawn over that picture as lines and squares, so they stay whole.
An explicit ``scale`` is always honoured exactly, within the size limits: a picture's
map has at most :data:`MAX_PICTURE_PIXELS` pixels, and the maps of all the frames of an
animation at most :data:`MAX_ANIMATION_PIXELS`, so that a mistyped ``--scale`` is an
error and not an exhausted memory.
"""

from __future__ import annotations

import functools
import operator
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from PIL import Image, ImageDraw, ImageFont, features

from caplan.errors import ParameterError
from caplan.render.colours import NO_DISTANCE_COLOUR, RGB, heat

#: The most pixels the map of one picture may have (width x height x scale²).
MAX_PICTURE_PIXELS = 100_000_000
#: The most pixels the maps of all the frames of one animation may have together.
MAX_ANIMATION_PIXELS = 1_000_000_000

#: The long side, in pixels, that :func:`cell_scale` aims at.
TARGET = 800
#: The most pixels per cell :func:`cell_scale` gives.
MAX_SCALE = 16
#: The space around text and swatches in the margins, in pixels.
PAD = 6

BACKGROUND: RGB = (255, 255, 255)
TEXT: RGB = (0, 0, 0)
RULE: RGB = (150, 150, 150)
OUTLINE: RGB = (40, 40, 40)


def cell_scale(width: int, height: int, *, target: int = 800, max_scale: int = 16) -> int:
    """Return the pixels per cell that make a ``width`` x ``height`` map about ``target`` wide.

    The long side of the picture is ``target // max(width, height)`` pixels per cell,
    clamped to ``1 .. max_scale``. A map with more than ``target`` cells on its long side
    gets 1: the ``render_*`` functions, when their ``scale`` is ``None``, then draw that
    map with less than one pixel per cell, so that its long side is exactly ``target``
    pixels.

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
            raise ParameterError(f"{name} must be at least 1, not {value}")
    long_side = max(values["width"], values["height"])
    return max(1, min(values["max_scale"], values["target"] // long_side))


# Layout ----------------------------------------------------------------------------


@dataclass(frozen=True)
class Layout:
    """Where the cells of a ``width`` x ``height`` map go in a picture."""

    width: int
    height: int
    pixel_width: int
    pixel_height: int
    scale: int | None  # pixels per cell, or None when there is less than one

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

    def reduce(self, array: np.ndarray, combine: np.ufunc) -> np.ndarray:
        """One value per pixel: ``combine`` (e.g. ``np.maximum``) over the cells under it.

        ``array`` is indexed ``[..., y, x]``; each pixel covers the cells from
        ``floor(i * cells / pixels)`` up to the next pixel's first cell, on both axes.
        With one pixel per cell or more, ``array`` itself.
        """
        if self.scale is not None:
            return array
        rows = np.arange(self.pixel_height) * self.height // self.pixel_height
        columns = np.arange(self.pixel_width) * self.width // self.pixel_width
        return combine.reduceat(combine.reduceat(array, rows, axis=-2), columns, axis=-1)

    def enlarge(self, image: Image.Image) -> Image.Image:
        """``image`` (one pixel per cell, or already at size) at the picture's size."""
        if image.size == (self.pixel_width, self.pixel_height):
            return image
        return image.resize((self.pixel_width, self.pixel_height), Image.Resampling.NEAREST)


def layout(width: int, height: int, scale: int | None) -> Layout:
    """The layout of a ``width`` x ``height`` map at ``scale`` (``None``: automatic).

    Raises
    ------
    TypeError
        If ``scale`` is not an integer.
    ValueError
        If ``scale`` is below 1, or the map would have more than
        :data:`MAX_PICTURE_PIXELS` pixels.

    Examples
    --------
    >>> layout(100, 50, None).scale, layout(2000, 1000, None).pixel_height
    (8, 400)
    >>> layout(4096, 4096, 100_000)
    Traceback (most recent call last):
    caplan.ParameterError: a 4096 x 4096 map at scale 100000 is 1.7e+17 pixels, over the limit of 100,000,000; use a smaller --scale
    """  # noqa: E501
    if scale is None:
        pixels = cell_scale(width, height, target=TARGET, max_scale=MAX_SCALE)
        long_side = max(width, height)
        if long_side * pixels <= TARGET:
            return Layout(width, height, width * pixels, height * pixels, pixels)
        return Layout(
            width,
            height,
            max(1, round(width * TARGET / long_side)),
            max(1, round(height * TARGET / long_side)),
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
        raise ParameterError(f"scale must be at least 1 pixel per cell, not {pixels}")
    total = width * height * pixels * pixels
    if total > MAX_PICTURE_PIXELS:
        raise ParameterError(
            f"a {width} x {height} map at scale {pixels} is {_count(total)} pixels, over the "
            f"limit of {MAX_PICTURE_PIXELS:,}; use a smaller --scale"
        )
    return Layout(width, height, width * pixels, height * pixels, pixels)


def animation_layout(width: int, height: int, scale: int | None, frames: int) -> Layout:
    """The layout of each of ``frames`` frames of a ``width`` x ``height`` map.

    Raises
    ------
    ValueError
        As for :func:`layout`, and if the frames' maps would have more than
        :data:`MAX_ANIMATION_PIXELS` pixels together.

    Examples
    --------
    >>> animation_layout(1000, 1000, 4, 100)
    Traceback (most recent call last):
    caplan.ParameterError: 100 frames of a 1000 x 1000 map at scale 4 are 1,600,000,000 pixels, over the limit of 1,000,000,000; use a smaller --scale or fewer frames
    """  # noqa: E501
    shape = layout(width, height, scale)
    total = frames * shape.pixel_width * shape.pixel_height
    if total > MAX_ANIMATION_PIXELS:
        at = "" if scale is None else f" at scale {shape.scale}"
        raise ParameterError(
            f"{frames} frames of a {width} x {height} map{at} are {_count(total)} pixels, over "
            f"the limit of {MAX_ANIMATION_PIXELS:,}; use a smaller --scale or fewer frames"
        )
    return shape


def _count(pixels: int) -> str:
    """A pixel count in digits, or with an exponent when it is past reading."""
    return f"{pixels:,}" if pixels < 10**12 else f"{pixels:.2g}"


# Text ------------------------------------------------------------------------------


@functools.lru_cache(maxsize=1)
def font() -> ImageFont.FreeTypeFont | ImageFont.ImageFont:
    """The font of every text in the margins."""
    if features.check_module("freetype2"):
        return ImageFont.load_default(size=12)
    return ImageFont.load_default()


def text_size(text: str) -> tuple[int, int]:
    """The width and height, in pixels, of ``text`` in :func:`font`."""
    left, _, right, bottom = font().getbbox(text)
    return int(right - left), int(bottom)


def line_height() -> int:
    """The height of one line of text."""
    return text_size("Agy+")[1]


# Margins ---------------------------------------------------------------------------


def blank(width: int, height: int) -> tuple[Image.Image, ImageDraw.ImageDraw]:
    """A new white picture and a pen for it."""
    canvas = Image.new("RGB", (width, height), BACKGROUND)
    return canvas, ImageDraw.Draw(canvas)


def _framed(
    image: Image.Image, width: int, height: int, top: int
) -> tuple[Image.Image, ImageDraw.ImageDraw]:
    """A white picture of ``width`` x ``height`` holding ``image`` at ``(0, top)``, the
    map ruled off from the margins beside, above and below it."""
    canvas, draw = blank(width, height)
    canvas.paste(image, (0, top))
    right, bottom = image.width, top + image.height
    draw.line((0, bottom, right, bottom), fill=RULE)
    if top > 0:
        draw.line((0, top - 1, right, top - 1), fill=RULE)
    draw.line((right, top, right, bottom), fill=RULE)
    return canvas, draw


def with_legend(
    image: Image.Image,
    entries: Sequence[tuple[str, RGB]],
    captions: Sequence[str] = (),
) -> Image.Image:
    """``image`` with a margin below it: lines of ``captions``, then a legend.

    Each legend entry is a colour swatch and its name; entries fill rows as wide as the
    picture (widened to the longest caption or entry if need be).

    Examples
    --------
    >>> map_image = Image.new("RGB", (200, 50), (0, 0, 255))
    >>> framed = with_legend(map_image, [("goal", (0, 0, 255))], ["one caption"])
    >>> framed.width, framed.height > 50, framed.getpixel((10, 10))
    (200, True, (0, 0, 255))
    """
    if not entries and not captions:
        return image
    line = line_height()
    swatch = line
    widths = [swatch + 4 + text_size(name)[0] for name, _ in entries]
    width = max(
        image.width,
        *(text_size(caption)[0] + 2 * PAD for caption in captions),
        *(entry_width + 2 * PAD for entry_width in widths),
    )
    rows: list[list[int]] = [[]] if entries else []
    used = PAD
    for index, entry_width in enumerate(widths):
        if rows[-1] and used + entry_width + PAD > width:
            rows.append([])
            used = PAD
        rows[-1].append(index)
        used += entry_width + 2 * PAD
    height = image.height + PAD + (len(captions) + len(rows)) * (line + PAD)
    canvas, draw = _framed(image, width, height, 0)
    top = image.height + PAD
    for caption in captions:
        draw.text((PAD, top), caption, fill=TEXT, font=font())
        top += line + PAD
    for row in rows:
        left = PAD
        for index in row:
            name, colour = entries[index]
            draw.rectangle(
                (left, top, left + swatch - 1, top + swatch - 1), fill=colour, outline=OUTLINE
            )
            draw.text((left + swatch + 4, top), name, fill=TEXT, font=font())
            left += widths[index] + 2 * PAD
        top += line + PAD
    return canvas


def with_colour_bar(image: Image.Image, low: float | None, high: float | None) -> Image.Image:
    """``image`` with the heat map's colour bar below it, ``low`` and ``high`` at its ends
    (``None``: no distance at all, a grey bar)."""
    line = line_height()
    bar_height = 10
    if low is None or high is None:
        texts = ["no goal distance", "", ""]
    else:
        texts = [f"{low:.6g}", "goal distance", f"{high:.6g}"]
    text_widths = [text_size(text)[0] for text in texts]
    width = max(image.width, 160, text_widths[0] + text_widths[2] + 2 * PAD + 10)
    height = image.height + PAD + bar_height + 3 + line + PAD
    canvas, draw = _framed(image, width, height, 0)

    bar_width = width - 2 * PAD
    top = image.height + PAD
    if low is None:
        gradient = np.empty((bar_height, bar_width, 3), dtype=np.uint8)
        gradient[...] = NO_DISTANCE_COLOUR
    else:
        colours = heat(np.linspace(0.0, 1.0, bar_width))
        gradient = np.broadcast_to(colours, (bar_height, bar_width, 3))
    canvas.paste(Image.fromarray(np.ascontiguousarray(gradient)), (PAD, top))
    draw.rectangle((PAD - 1, top - 1, PAD + bar_width, top + bar_height), outline=RULE)

    text_top = top + bar_height + 3
    draw.text((PAD, text_top), texts[0], fill=TEXT, font=font())
    draw.text((width - PAD - text_widths[2], text_top), texts[2], fill=TEXT, font=font())
    free = bar_width - text_widths[0] - text_widths[2] - 4 * PAD
    if texts[1] and text_widths[1] <= free:
        draw.text(((width - text_widths[1]) // 2, text_top), texts[1], fill=TEXT, font=font())
    return canvas


def with_titles(images: Sequence[Image.Image], texts: Sequence[str]) -> list[Image.Image]:
    """Each image with its text written in a margin above it, all of one width."""
    margin = line_height() + 2 * PAD
    width = max(images[0].width, max(text_size(text)[0] for text in texts) + 2 * PAD)
    titled = []
    for image, text in zip(images, texts, strict=True):
        canvas, draw = _framed(image, width, image.height + margin, margin)
        draw.text((PAD, PAD), text, fill=TEXT, font=font())
        titled.append(canvas)
    return titled


def same_size(images: Sequence[Image.Image]) -> list[Image.Image]:
    """The images on white pictures of the largest width and height among them."""
    size = (max(image.width for image in images), max(image.height for image in images))
    resized = []
    for image in images:
        if image.size != size:
            canvas, _ = blank(*size)
            canvas.paste(image, (0, 0))
            image = canvas
        resized.append(image)
    return resized
