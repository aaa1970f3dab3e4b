"""Output files: written whole or not at all, and never over a path caplan did not create."""

from __future__ import annotations

import os
import signal
import stat
from collections.abc import Callable
from pathlib import Path

import pytest

from caplan import output

HINT = "; pass --overwrite to replace it"


def listing(folder: Path) -> list[str]:
    """Every path below ``folder``, hidden ones included, relative and sorted."""
    return sorted(path.relative_to(folder).as_posix() for path in folder.rglob("*"))


# Single files ----------------------------------------------------------------------


def test_a_new_file_is_written_whole(tmp_path):
    target = tmp_path / "table.csv"
    output.write_text(target, "x,y\n1,2\n")
    assert target.read_text() == "x,y\n1,2\n"
    output.write_bytes(tmp_path / "blob.bin", b"\x00\x01")
    assert (tmp_path / "blob.bin").read_bytes() == b"\x00\x01"
    assert listing(tmp_path) == ["blob.bin", "table.csv"]


def test_an_interrupted_write_keeps_the_old_file_and_leaves_no_temporary(tmp_path):
    target = tmp_path / "report.md"
    target.write_text("old report")
    with pytest.raises(KeyboardInterrupt), output.atomic_file(target, overwrite=True) as file:
        file.write(b"half of the new")
        raise KeyboardInterrupt
    assert target.read_text() == "old report"
    assert listing(tmp_path) == ["report.md"]


def test_a_failed_write_of_a_new_file_leaves_nothing(tmp_path):
    with pytest.raises(RuntimeError), output.atomic_file(tmp_path / "new.csv") as file:
        file.write(b"x")
        raise RuntimeError("the writer failed")
    assert listing(tmp_path) == []


def test_a_missing_folder_is_named(tmp_path):
    with pytest.raises(FileNotFoundError) as raised:
        output.write_text(tmp_path / "missing" / "table.csv", "x")
    assert raised.value.filename == str(tmp_path / "missing")
    assert listing(tmp_path) == []


def test_an_existing_file_is_refused_without_overwrite_and_nothing_is_written(tmp_path):
    target = tmp_path / "table.csv"
    target.write_text("keep me")
    with pytest.raises(FileExistsError) as raised:
        output.write_text(target, "new")
    message = str(raised.value)
    assert message.endswith(HINT) and "table.csv" in message and "\n" not in message
    assert target.read_text() == "keep me"
    assert listing(tmp_path) == ["table.csv"]
    output.write_text(target, "new", overwrite=True)
    assert target.read_text() == "new"


def test_a_file_that_appears_during_the_write_is_not_replaced(tmp_path):
    target = tmp_path / "late.csv"
    with pytest.raises(FileExistsError, match=HINT), output.atomic_file(target) as file:
        file.write(b"caplan's")
        target.write_text("someone else's")
    assert target.read_text() == "someone else's"
    assert listing(tmp_path) == ["late.csv"]


def test_permissions_follow_the_umask_and_a_replaced_file_keeps_its_own(tmp_path):
    previous = os.umask(0o022)
    try:
        fresh = tmp_path / "fresh.txt"
        output.write_text(fresh, "new")
        assert stat.S_IMODE(fresh.stat().st_mode) == 0o644
        private = tmp_path / "private.txt"
        private.write_text("old")
        private.chmod(0o600)
        output.write_text(private, "new", overwrite=True)
        assert stat.S_IMODE(private.stat().st_mode) == 0o600
        assert private.read_text() == "new"
    finally:
        os.umask(previous)


def test_a_symlink_is_refused_without_overwrite_and_replaced_itself_with_it(tmp_path):
    linked = tmp_path / "linked.txt"
    linked.write_text("the link's target")
    link = tmp_path / "link.txt"
    link.symlink_to(linked)
    with pytest.raises(FileExistsError, match=HINT):
        output.write_text(link, "new")
    assert link.is_symlink()
    output.write_text(link, "new", overwrite=True)
    assert not link.is_symlink() and link.read_text() == "new"
    assert linked.read_text() == "the link's target"


def test_a_link_to_a_device_is_replaced_not_written_through(tmp_path):
    if not Path(os.devnull).is_char_device():
        pytest.skip(f"{os.devnull} is not a character device here")
    link = tmp_path / "null"
    link.symlink_to(os.devnull)
    output.write_text(link, "new", overwrite=True)
    assert link.read_text() == "new"
    assert Path(os.devnull).is_char_device()


def test_a_device_is_refused_even_with_overwrite():
    if not Path(os.devnull).is_char_device():
        pytest.skip(f"{os.devnull} is not a character device here")
    with pytest.raises(FileExistsError, match="is a device; caplan replaces only regular"):
        output.check_new([os.devnull], overwrite=True)


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="no FIFOs on this system")
def test_a_fifo_is_refused_with_or_without_overwrite(tmp_path):
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    with pytest.raises(FileExistsError, match=HINT):
        output.write_text(fifo, "new")
    with pytest.raises(FileExistsError, match="is a FIFO; caplan replaces only regular files"):
        output.write_text(fifo, "new", overwrite=True)
    assert stat.S_ISFIFO(os.lstat(fifo).st_mode)
    assert listing(tmp_path) == ["pipe"]


@pytest.mark.parametrize("overwrite", [False, True])
def test_a_folder_is_refused(tmp_path, overwrite):
    folder = tmp_path / "out.png"
    folder.mkdir()
    (folder / "inside.txt").write_text("keep")
    with pytest.raises(IsADirectoryError, match="is a folder"):
        output.write_text(folder, "new", overwrite=overwrite)
    assert listing(tmp_path) == ["out.png", "out.png/inside.txt"]


def test_check_new_refuses_up_front_and_catches_a_path_given_twice(tmp_path):
    (tmp_path / "old.png").write_text("")
    assert output.check_new([None, tmp_path / "a.png", str(tmp_path / "b.gif")]) == [
        tmp_path / "a.png",
        tmp_path / "b.gif",
    ]
    with pytest.raises(FileExistsError, match=r"old\.png already exists; pass --overwrite"):
        output.check_new([tmp_path / "a.png", tmp_path / "old.png"])
    assert output.check_new([tmp_path / "old.png"], overwrite=True)
    with pytest.raises(ValueError, match="given for two outputs"):
        output.check_new([tmp_path / "a.png", tmp_path / "sub" / ".." / "a.png"])
    assert listing(tmp_path) == ["old.png"]


# Folders of files ------------------------------------------------------------------


def stage(
    folder: Path,
    names: list[str],
    write: Callable[[Path], object] = lambda staging: None,
    *,
    overwrite: bool = False,
) -> None:
    """Write a folder output with ``write(staging)``."""
    with output.staged_folder(folder, names, overwrite=overwrite) as staging:
        write(staging)


def test_a_new_folder_appears_whole_at_the_end(tmp_path):
    out = tmp_path / "deep" / "reproduction"
    with output.staged_folder(out, ["E1.png", "worlds/e3.wbt", "report.md"]) as staging:
        assert not out.exists()
        (staging / "E1.png").write_bytes(b"png")
        (staging / "worlds" / "e3.wbt").write_text("world")
        (staging / "report.md").write_text("report")
    assert listing(out) == ["E1.png", "report.md", "worlds", "worlds/e3.wbt"]
    assert listing(tmp_path / "deep") == [
        "reproduction",
        *(f"reproduction/{p}" for p in listing(out)),
    ]


def test_a_folder_output_is_refused_whole_when_one_file_exists(tmp_path):
    (tmp_path / "notes.txt").write_text("the user's notes")
    (tmp_path / "E1.png").write_bytes(b"the user's picture")
    ran = []
    with pytest.raises(FileExistsError, match=r"E1\.png already exists; pass --overwrite"):
        stage(tmp_path, ["report.md", "E1.png"], lambda staging: ran.append(staging))
    assert not ran
    assert listing(tmp_path) == ["E1.png", "notes.txt"]
    assert (tmp_path / "E1.png").read_bytes() == b"the user's picture"


def test_an_existing_folder_gets_its_files_and_keeps_the_others(tmp_path):
    (tmp_path / "notes.txt").write_text("the user's notes")
    (tmp_path / "E1.png").write_bytes(b"old picture")
    names = ["E1.png", "E2.png", "controllers/caplan/caplan.py", "report.md"]
    with output.staged_folder(tmp_path, names, overwrite=True) as staging:
        (staging / "E1.png").write_bytes(b"new picture")
        (staging / "controllers" / "caplan" / "caplan.py").write_text("code")
        (staging / "report.md").write_text("report")
        assert (tmp_path / "E1.png").read_bytes() == b"old picture"
    assert (tmp_path / "E1.png").read_bytes() == b"new picture"
    assert (tmp_path / "notes.txt").read_text() == "the user's notes"
    assert listing(tmp_path) == [
        "E1.png",
        "controllers",
        "controllers/caplan",
        "controllers/caplan/caplan.py",
        "notes.txt",
        "report.md",
    ]


@pytest.mark.parametrize("exists", [False, True])
def test_a_failed_folder_output_leaves_only_what_was_there(tmp_path, exists):
    out = tmp_path / "parent" / "out"
    if exists:
        out.mkdir(parents=True)
        (out / "E1.png").write_bytes(b"old picture")
    before = listing(tmp_path)

    def interrupted(staging: Path) -> None:
        (staging / "E1.png").write_bytes(b"new picture")
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        stage(out, ["E1.png", "sub/report.md"], interrupted, overwrite=True)
    assert listing(tmp_path) == before
    if exists:
        assert (out / "E1.png").read_bytes() == b"old picture"


def test_a_folder_output_refuses_files_it_did_not_name(tmp_path):
    (tmp_path / "E1.png").write_bytes(b"old picture")

    def stray(staging: Path) -> None:
        (staging / "E1.png").write_bytes(b"new picture")
        (staging / "stray.txt").write_text("?")

    with pytest.raises(ValueError, match=r"stray\.txt was written but not named"):
        stage(tmp_path, ["E1.png"], stray, overwrite=True)
    assert listing(tmp_path) == ["E1.png"]
    assert (tmp_path / "E1.png").read_bytes() == b"old picture"


def test_a_folder_output_checks_its_names_and_its_folders(tmp_path):
    for names in (["../escape.txt"], [str(tmp_path / "absolute.txt")], ["a.txt", "./a.txt"]):
        with pytest.raises(ValueError, match="output name"):
            stage(tmp_path / "out", names)
    (tmp_path / "file").write_text("")
    with pytest.raises(NotADirectoryError, match="not a folder"):
        stage(tmp_path / "file", ["a.txt"])
    with pytest.raises(NotADirectoryError, match="not a folder"):
        stage(tmp_path, ["file/a.txt"], overwrite=True)
    assert listing(tmp_path) == ["file"]


def test_ctrl_c_while_the_files_move_in_waits_for_the_last_one(tmp_path, monkeypatch):
    for name in ("a.txt", "b.txt"):
        (tmp_path / name).write_text("old")
    move = output._move_into_place

    def interrupted_move(*arguments: object) -> None:
        signal.raise_signal(signal.SIGINT)
        move(*arguments)

    def write_both(staging: Path) -> None:
        for name in ("a.txt", "b.txt"):
            (staging / name).write_text("new")

    monkeypatch.setattr(output, "_move_into_place", interrupted_move)
    with pytest.raises(KeyboardInterrupt):
        stage(tmp_path, ["a.txt", "b.txt"], write_both, overwrite=True)
    assert [(tmp_path / name).read_text() for name in ("a.txt", "b.txt")] == ["new", "new"]
    assert listing(tmp_path) == ["a.txt", "b.txt"]
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
