"""Map images: pictures in the paper's palette, and greyscale occupancy images.

An image in colour (or with a colour palette) is a palette map: each pixel takes the
nearest of the :data:`PALETTE` colours. A greyscale image (8-bit, 16-bit or float) is
an occupancy map read by map_server's thresholds. The image's size is checked against
the cell limit from its header, before a pixel is decoded.
"""

from __future__ import annotations

import math
import threading
from collections.abc import Iterator
from contextlib import contextmanager

import numpy as np
from PIL import Image, UnidentifiedImageError

from caplan.codes import FREE, GOAL, OBSTACLE, START, WALL
from caplan.errors import CaplanError, InvalidMapError
from caplan.io.limits import check_cells
from caplan.io.mapdata import MapData
from caplan.io.markers import take_endpoints
from caplan.io.occupancy import trinary
from caplan.io.options import ReadOptions

#: The paper's colours of a palette map (RGB): each pixel takes the nearest one.
PALETTE = {
    "free": (255, 255, 255),
    "wall": (0, 128, 0),
    "obstacle": (0, 0, 0),
    "start": (255, 220, 0),
    "goal": (0, 0, 255),
}
_PALETTE_CODES = {"free": FREE, "wall": WALL, "obstacle": OBSTACLE, "start": START, "goal": GOAL}

#: File suffixes read as images.
IMAGE_SUFFIXES = (
    ".png", ".bmp", ".gif", ".tif", ".tiff", ".jpg", ".jpeg", ".pgm", ".ppm", ".pnm",
    ".pbm", ".webp",
)  # fmt: skip

_EIGHT_BIT_MODES = {"1", "L", "LA"}
_SIXTEEN_BIT_MODES = {"I;16", "I;16B", "I;16L", "I;16N"}
#: Pillow opens 16-bit PNGs (older versions) and PGMs as 32-bit ``I`` images; a PGM
#: with a maximum value other than 65535 is rescaled to 0..65535 on reading.
_SIXTEEN_BIT_I_FORMATS = {"PNG", "PPM"}
#: Image modes read as greyscale occupancy maps.
GREY_MODES = frozenset(_EIGHT_BIT_MODES | _SIXTEEN_BIT_MODES | {"I", "F"})

#: Pixels of a palette map compared with the colours at a time (bounds a temporary).
_PALETTE_BLOCK = 4_000_000

_BOMB_CHECK_LOCK = threading.Lock()


def read_image(source: str, options: ReadOptions) -> MapData:
    """Read a palette or greyscale map image (see :func:`caplan.load_map`)."""
    with open_image(source, options.max_cells) as image:
        cell_size = _cell_size_of(image, source)
        if image.mode in GREY_MODES:
            levels, full_scale = grey_levels(image, source)
            grid = trinary(levels, full_scale, unknown=options.unknown)
            return MapData(grid, cell_size=cell_size, source=source, format="greyscale")
        codes = _classify_palette(image, source, options.tolerance)
    start, goal = take_endpoints(codes, source, ("yellow", "blue"), "pixels")
    return MapData(codes, start, goal, cell_size, source, "palette", walls="map")


def open_image(source: str, max_cells: int) -> Image.Image:
    """Open and decode an image whose header gives at most ``max_cells`` pixels.

    Raises
    ------
    caplan.InvalidMapError
        Not an image, over the limit (checked before decoding) or unreadable.
    """
    with _without_pillow_bomb_check():
        try:
            image = Image.open(source)
        except FileNotFoundError:
            raise
        except UnidentifiedImageError:
            raise InvalidMapError(f"{source}: not an image the reader knows") from None
        except Exception as error:  # pillow's parsers fail in many ways on corrupt files
            raise InvalidMapError(f"{source}: unreadable image ({one_line(error)})") from None
        try:
            check_cells(source, image.width, image.height, max_cells)
            image.load()
        except CaplanError:
            image.close()
            raise
        except Exception as error:  # a decoder's error on corrupt data, whatever its kind
            image.close()
            raise InvalidMapError(f"{source}: unreadable image ({one_line(error)})") from None
        except BaseException:
            image.close()
            raise
    return image


def one_line(error: BaseException) -> str:
    """The first line of an error's message, shortened, or its type."""
    text = str(error).splitlines()[0] if str(error) else type(error).__name__
    return text if len(text) <= 80 else text[:77] + "..."


@contextmanager
def _without_pillow_bomb_check() -> Iterator[None]:
    """Turn off pillow's decompression-bomb check, which would fire before the cell limit
    (a 45-line error, or warnings between 89 and 179 M pixels): the limit guards instead.

    The setting is process-wide, so it is restored on leaving; the lock keeps readers
    in two threads from restoring each other's value.
    """
    with _BOMB_CHECK_LOCK:
        saved = Image.MAX_IMAGE_PIXELS
        Image.MAX_IMAGE_PIXELS = None
        try:
            yield
        finally:
            Image.MAX_IMAGE_PIXELS = saved


def grey_levels(image: Image.Image, source: str) -> tuple[np.ndarray, float]:
    """The grey levels of an image and the level of white, from the image's type.

    8-bit images run to 255, 16-bit ones to 65535 and float images are fractions, clipped
    to [0, 1]; a colour image's level is the mean of its channels (as map_server's).

    Raises
    ------
    caplan.InvalidMapError
        A 32-bit integer image, whose grey scale is unknown.

    Examples
    --------
    >>> dark = Image.fromarray(np.full((1, 2), 1000, np.uint16))
    >>> levels, white = grey_levels(dark, "dark.png")
    >>> dark.mode, levels.tolist(), white
    ('I;16', [[1000.0, 1000.0]], 65535.0)
    """
    mode = image.mode
    if mode in _SIXTEEN_BIT_MODES or (mode == "I" and image.format in _SIXTEEN_BIT_I_FORMATS):
        return np.clip(np.asarray(image, dtype=np.float64), 0.0, 65535.0), 65535.0
    if mode == "I":
        raise InvalidMapError(
            f"{source}: a 32-bit integer image has no known grey scale; "
            "save the map with 8 or 16 bits per pixel"
        )
    if mode == "F":
        return np.clip(np.asarray(image, dtype=np.float64), 0.0, 1.0), 1.0
    if mode == "LA":
        return np.asarray(image, dtype=np.float64)[..., 0], 255.0
    if mode in _EIGHT_BIT_MODES:
        return np.asarray(image.convert("L"), dtype=np.float64), 255.0
    return np.asarray(image.convert("RGB"), dtype=np.float64).mean(axis=2), 255.0


def _cell_size_of(image: Image.Image, source: str) -> float | None:
    text = image.info.get("cell_size")
    if text is None:
        return None
    try:
        size = float(text)
    except ValueError:
        size = math.nan
    if not (size > 0 and math.isfinite(size)):
        raise InvalidMapError(f"{source}: cell_size {text!r} is not a positive number of metres")
    return size


def _classify_palette(image: Image.Image, source: str, tolerance: float) -> np.ndarray:
    """The code of each pixel's nearest palette colour (START and GOAL included)."""
    if image.mode in ("RGBA", "PA") or (image.mode == "P" and "transparency" in image.info):
        # Transparent pixels count as free floor.
        rgba = image.convert("RGBA")
        background = Image.new("RGBA", rgba.size, (255, 255, 255, 255))
        image = Image.alpha_composite(background, rgba)
    pixels = np.asarray(image.convert("RGB"), dtype=np.int32)
    names = list(PALETTE)
    colours = np.array([PALETTE[name] for name in names], dtype=np.int32)
    height, width = pixels.shape[:2]
    nearest = np.empty((height, width), np.uint8)
    distance = np.empty((height, width), np.float64)
    rows = max(1, _PALETTE_BLOCK // max(width, 1))
    for top in range(0, height, rows):
        block = pixels[top : top + rows, :, None, :] - colours[None, None, :, :]
        squared = (block * block).sum(axis=3)
        nearest[top : top + rows] = squared.argmin(axis=2)
        distance[top : top + rows] = np.sqrt(squared.min(axis=2))
    far = distance > tolerance
    if far.any():
        ys, xs = np.nonzero(far)
        shown = ", ".join(
            f"({x}, {y}) {tuple(int(c) for c in pixels[y, x])}"
            for y, x in zip(ys[:5], xs[:5], strict=True)
        )
        raise InvalidMapError(
            f"{source}: {len(ys)} pixel(s) match no palette colour within {tolerance:g} "
            f"(white free, black obstacle, green wall, yellow start, blue goal): {shown}"
        )
    return np.array([_PALETTE_CODES[name] for name in names], np.uint8)[nearest]
