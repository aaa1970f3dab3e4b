"""Writing pictures: the format the suffix names, GIF timing, and whole-or-nothing files."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner
from PIL import Image

from caplan import render
from caplan.cli import main

MAPS = Path(__file__).resolve().parents[2] / "maps"


def picture() -> Image.Image:
    """A small picture of every cell code."""
    return render.render_lattice(np.arange(48, dtype=np.uint8).reshape(6, 8) % 12, scale=3)


def frames() -> list[Image.Image]:
    codes = np.zeros((4, 5, 6), np.uint8)
    for index in range(4):
        codes[index, 2, : index + 1] = 11
    return render.render_frames(codes, scale=2)


def listing(folder: Path) -> list[str]:
    return sorted(path.name for path in folder.iterdir())


# Formats ---------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("suffix", "magic", "lossless"),
    [
        (".png", b"\x89PNG\r\n\x1a\n", True),
        (".jpg", b"\xff\xd8\xff", False),
        (".JPEG", b"\xff\xd8\xff", False),
        (".bmp", b"BM", True),
        (".tif", b"II*\x00", True),
        (".webp", b"RIFF", True),
    ],
)
def test_a_picture_is_written_in_the_format_its_suffix_names(tmp_path, suffix, magic, lossless):
    image = picture()
    path = tmp_path / f"map{suffix}"
    render.save_picture(image, path)
    assert path.read_bytes().startswith(magic)
    with Image.open(path) as read:
        assert read.format == render.picture_formats()[suffix.lower()]
        assert read.size == image.size
        difference = np.abs(np.asarray(read.convert("RGB"), int) - np.asarray(image, int))
    assert difference.max() == 0 if lossless else difference.mean() < 8


def test_jpeg_gets_rgb_whatever_the_mode(tmp_path):
    path = tmp_path / "map.jpg"
    render.save_picture(picture().convert("RGBA"), path)
    with Image.open(path) as read:
        assert (read.format, read.mode) == ("JPEG", "RGB")


def test_save_png_is_save_picture(tmp_path):
    render.save_png(picture(), tmp_path / "map.jpg")
    assert (tmp_path / "map.jpg").read_bytes().startswith(b"\xff\xd8\xff")


@pytest.mark.parametrize(("name", "named"), [("map.xyz", "'.xyz'"), ("map", "without a suffix")])
def test_an_unknown_suffix_is_refused_in_one_line(tmp_path, name, named):
    with pytest.raises(ValueError) as raised:
        render.save_picture(picture(), tmp_path / name)
    message = str(raised.value)
    assert named in message and "\n" not in message
    assert ".png" in message and ".jpg" in message and ".webp" in message
    assert listing(tmp_path) == []
    with pytest.raises(ValueError, match=named):
        render.picture_format(name)


def test_an_animation_must_be_a_gif(tmp_path):
    with pytest.raises(ValueError, match=r"run\.png must end in \.gif"):
        render.save_gif(frames(), tmp_path / "run.png")
    assert listing(tmp_path) == []


def test_the_render_command_writes_jpeg_for_a_jpg_name(tmp_path):
    path = tmp_path / "e1.jpg"
    result = CliRunner().invoke(main, ["render", str(MAPS / "E1.png"), "-o", str(path)])
    assert result.exit_code == 0, result.output
    assert path.read_bytes().startswith(b"\xff\xd8\xff")


# GIF timing ------------------------------------------------------------------------


def durations(path: Path) -> list[int]:
    with Image.open(path) as gif:
        shown = []
        for index in range(gif.n_frames):
            gif.seek(index)
            shown.append(gif.info["duration"])
        return shown


def test_the_last_frame_of_a_gif_is_held(tmp_path):
    path = tmp_path / "run.gif"
    render.save_gif(frames(), path)
    assert durations(path) == [80, 80, 80, 2000]
    render.save_gif(frames(), path, duration_ms=50, hold_last_ms=1000, overwrite=True)
    assert durations(path) == [50, 50, 50, 1000]
    render.save_gif(frames(), path, duration_ms=50, hold_last_ms=None, overwrite=True)
    assert durations(path) == [50, 50, 50, 50]
    with pytest.raises(ValueError, match="hold_last_ms"):
        render.save_gif(frames(), tmp_path / "other.gif", hold_last_ms=0)


# Whole or nothing ------------------------------------------------------------------


def test_an_interrupted_gif_write_keeps_the_old_file(tmp_path, monkeypatch):
    path = tmp_path / "run.gif"
    path.write_bytes(b"the old animation")

    def interrupted_save(self: Image.Image, file: object, *arguments: object, **options: object):
        file.write(b"GIF89a, half of it")  # type: ignore[attr-defined]
        raise KeyboardInterrupt

    images = frames()
    assert ".png" in render.picture_formats()  # found before pillow's save is replaced
    monkeypatch.setattr(Image.Image, "save", interrupted_save)
    with pytest.raises(KeyboardInterrupt):
        render.save_gif(images, path, overwrite=True)
    with pytest.raises(KeyboardInterrupt):
        render.save_picture(images[0], tmp_path / "new.png")
    assert path.read_bytes() == b"the old animation"
    assert listing(tmp_path) == ["run.gif"]


def test_an_existing_file_is_refused_before_any_encoding(tmp_path, monkeypatch):
    for name in ("map.png", "run.gif"):
        (tmp_path / name).write_bytes(b"keep me")
    images = frames()

    def no_encoding(*arguments: object, **options: object) -> None:
        raise AssertionError("encoded although the file exists")

    assert ".png" in render.picture_formats()  # found before pillow's save is replaced
    monkeypatch.setattr(Image.Image, "save", no_encoding)
    monkeypatch.setattr(Image.Image, "quantize", no_encoding)
    monkeypatch.setattr(Image.Image, "getcolors", no_encoding)
    with pytest.raises(FileExistsError, match=r"map\.png already exists; pass --overwrite"):
        render.save_picture(images[0], tmp_path / "map.png")
    with pytest.raises(FileExistsError, match=r"run\.gif already exists; pass --overwrite"):
        render.save_gif(images, tmp_path / "run.gif")
    assert [(tmp_path / name).read_bytes() for name in ("map.png", "run.gif")] == [b"keep me"] * 2
    assert listing(tmp_path) == ["map.png", "run.gif"]


def test_overwriting_a_symlink_replaces_the_link_not_its_target(tmp_path):
    kept = tmp_path / "kept.png"
    kept.write_bytes(b"the user's file")
    link = tmp_path / "link.png"
    link.symlink_to(kept)
    with pytest.raises(FileExistsError):
        render.save_picture(picture(), link)
    render.save_picture(picture(), link, overwrite=True)
    assert not link.is_symlink()
    assert link.read_bytes().startswith(b"\x89PNG")
    assert kept.read_bytes() == b"the user's file"


def test_a_folder_is_never_written_over(tmp_path):
    folder = tmp_path / "run.gif"
    folder.mkdir()
    with pytest.raises(IsADirectoryError, match="is a folder"):
        render.save_gif(frames(), folder, overwrite=True)
    assert folder.is_dir() and listing(folder) == []
    assert listing(tmp_path) == ["run.gif"]
