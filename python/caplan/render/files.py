"""Writing pictures and animations to files, whole or not at all.

:func:`save_picture` writes a still picture in the format its file's suffix names
(PNG, JPEG, WebP, BMP, TIFF, ... as pillow maps suffixes to formats);
:func:`save_gif` writes an animated GIF. Both write through :mod:`caplan.output`: an
existing file is refused unless ``overwrite``, and a failed or interrupted write leaves
the target as it was.
"""

from __future__ import annotations

import functools
import io
import os
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path

import numpy as np
from PIL import Image

from caplan import output
from caplan.errors import ParameterError
from caplan.render.colours import RGB

# Colours of a GIF palette; the rest of the 256 entries are kept for twin entries.
_GIF_COLOURS = 240
# Options of the lossy formats: keep the flat colours of a map as they are.
_SAVE_OPTIONS: Mapping[str, Mapping[str, object]] = {
    "JPEG": {"quality": 95, "subsampling": 0},
    "WEBP": {"lossless": True},
    "AVIF": {"quality": 95},
}


def picture_formats() -> dict[str, str]:
    """The suffixes :func:`save_picture` writes, each with its pillow format name.

    A suffix is listed when pillow registers it for a format that can write an RGB
    picture (tried once, on a one-pixel picture).

    Examples
    --------
    >>> formats = picture_formats()
    >>> formats[".png"], formats[".jpg"], formats[".tif"]
    ('PNG', 'JPEG', 'TIFF')
    """
    return dict(_writable_formats())


@functools.lru_cache(maxsize=1)
def _writable_formats() -> tuple[tuple[str, str], ...]:
    Image.init()
    pixel = Image.new("RGB", (1, 1))
    writable = set()
    for name in Image.SAVE:
        try:
            pixel.save(io.BytesIO(), format=name)
        except Exception:  # whatever the failure, pillow cannot write RGB in it
            continue
        writable.add(name)
    extensions = Image.registered_extensions()
    return tuple(sorted((suffix, name) for suffix, name in extensions.items() if name in writable))


def picture_format(path: str | os.PathLike[str]) -> str:
    """The pillow format :func:`save_picture` writes ``path`` in, named by its suffix.

    Raises
    ------
    ValueError
        If the suffix names no format pillow can write (one line naming the suffix and
        the ones it can).

    Examples
    --------
    >>> picture_format("route.PNG"), picture_format("route.jpeg")
    ('PNG', 'JPEG')
    """
    target = Path(path)
    formats = picture_formats()
    suffix = target.suffix.lower()
    if suffix not in formats:
        named = f"{suffix!r}" if suffix else "a file without a suffix"
        raise ParameterError(
            f"cannot write a picture as {named} ({target.name}); the suffixes pillow "
            f"writes are {', '.join(formats)}"
        )
    return formats[suffix]


def save_picture(
    image: Image.Image, path: str | os.PathLike[str], *, overwrite: bool = False
) -> None:
    """Write ``image`` to ``path`` in the format its suffix names (``.png``, ``.jpg``, ...).

    Parameters
    ----------
    image
        The picture (converted to RGB for JPEG).
    path
        The file to write; its suffix, in any case, picks the format (see
        :func:`picture_formats`).
    overwrite
        Replace ``path`` if it is an existing file (see :mod:`caplan.output`).

    Raises
    ------
    ValueError
        If the suffix names no format pillow can write (:func:`picture_format`).
    FileExistsError, IsADirectoryError
        As for :func:`caplan.output.check_new`.

    Examples
    --------
    >>> import shutil, tempfile
    >>> folder = Path(tempfile.mkdtemp())
    >>> save_picture(Image.new("RGB", (4, 4), "white"), folder / "map.jpg")
    >>> with Image.open(folder / "map.jpg") as written:
    ...     written.format
    'JPEG'
    >>> save_picture(Image.new("RGB", (4, 4)), folder / "map.xyz")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    caplan.ParameterError: cannot write a picture as '.xyz' (map.xyz); the suffixes ...
    >>> shutil.rmtree(folder)
    """
    target = Path(path)
    kind = picture_format(target)
    output.check_new([target], overwrite)
    if kind == "JPEG" and image.mode not in ("RGB", "L"):
        image = image.convert("RGB")
    with output.atomic_file(target, overwrite) as file:
        image.save(file, format=kind, **_SAVE_OPTIONS.get(kind, {}))


def save_png(image: Image.Image, path: str | os.PathLike[str], *, overwrite: bool = False) -> None:
    """Write ``image`` to ``path``: :func:`save_picture`, kept under its former name."""
    save_picture(image, path, overwrite=overwrite)


def save_gif(
    images: Iterable[Image.Image],
    path: str | os.PathLike[str],
    *,
    duration_ms: float = 80,
    hold_last_ms: float | None = 2000,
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
        The frames, all of the same size (e.g. from :func:`~caplan.render.render_frames`).
    path
        The file to write; it must end in ``.gif``.
    duration_ms
        How long each frame shows, in milliseconds (GIF stores hundredths of a second).
    hold_last_ms
        How long the last frame shows, so that the final state can be seen before the
        animation starts again; ``None`` shows it for ``duration_ms`` like the others.
    overwrite
        Replace ``path`` if it is an existing file (see :mod:`caplan.output`).

    Raises
    ------
    FileExistsError, IsADirectoryError
        As for :func:`caplan.output.check_new` (checked before the frames are encoded).
    ValueError
        If the suffix is not ``.gif``, there are no images, they differ in size, or a
        duration is not positive.
    """
    target = Path(path)
    if target.suffix.lower() != ".gif":
        raise ParameterError(f"an animation is written as a GIF: {target.name} must end in .gif")
    durations = [_milliseconds(duration_ms, "duration_ms")]
    if hold_last_ms is not None:
        durations.append(_milliseconds(hold_last_ms, "hold_last_ms"))
    output.check_new([target], overwrite)
    frames = [image.convert("RGB") for image in images]
    if not frames:
        raise ParameterError("save_gif needs at least one image")
    sizes = {frame.size for frame in frames}
    if len(sizes) != 1:
        raise ParameterError(f"all images must have the same size, got {sorted(sizes)}")
    palette, indices = _shared_palette(frames)
    indices = _distinct_consecutive(indices, palette)
    palette_bytes = np.asarray(palette, dtype=np.uint8).tobytes()
    paletted = []
    for index in indices:
        frame = Image.frombytes("P", frames[0].size, index.tobytes())
        frame.putpalette(palette_bytes)
        paletted.append(frame)
    shown = [durations[0]] * (len(paletted) - 1) + [durations[-1]]
    with output.atomic_file(target, overwrite) as file:
        paletted[0].save(
            file,
            format="GIF",
            save_all=True,
            append_images=paletted[1:],
            duration=shown,
            loop=0,
            optimize=False,
            disposal=1,
        )


def _milliseconds(value: float, name: str) -> int:
    duration = float(value)
    if not (duration > 0 and np.isfinite(duration)):
        raise ParameterError(f"{name} must be a positive number, not {value!r}")
    return round(duration)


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
