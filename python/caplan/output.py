"""Output files that are written whole or not at all.

Every file caplan writes goes through this module: pictures, animations, tables, reports
and folders of files. A file is written to a temporary file in its target's folder,
flushed to disk, and only then renamed onto the target, so the target holds either what
it held before or the whole new file. On any failure or interruption (Ctrl-C included)
only the temporary file is removed.

caplan never unlinks, truncates or writes through a path it did not create:

- without ``overwrite``, an existing path is refused, before any work is done and again
  at the rename, which then cannot replace a file that appeared in the meantime;
- with ``overwrite``, only a regular file or a symbolic link is replaced. A link is
  replaced by the new file (the file it pointed to is left as it is); a folder, a
  device, a FIFO or a socket is refused.

A new file gets the permissions a newly created file gets (``0o666`` less the umask); a
replaced file keeps its permissions.
"""

from __future__ import annotations

import contextlib
import errno
import os
import secrets
import shutil
import signal
import stat
import threading
from collections.abc import Iterable, Iterator
from pathlib import Path
from typing import IO

from caplan.errors import ParameterError

PathLike = str | os.PathLike[str]

#: The end of the message that refuses an existing output.
OVERWRITE_HINT = "pass --overwrite to replace it"


def check_new(paths: Iterable[PathLike | None], overwrite: bool = False) -> list[Path]:
    """Refuse, before any work, outputs that could not be written.

    Parameters
    ----------
    paths
        The files a command will write; ``None`` entries (outputs not asked for) are
        skipped.
    overwrite
        Whether existing regular files and symbolic links may be replaced.

    Returns
    -------
    list of pathlib.Path
        The paths, without the ``None`` entries.

    Raises
    ------
    FileExistsError
        If a path exists and ``overwrite`` is false, or (with ``overwrite``) it is a
        device, a FIFO or a socket.
    IsADirectoryError
        If a path is a folder.
    ValueError
        If the same path is given for two outputs.

    Examples
    --------
    >>> import shutil, tempfile
    >>> folder = Path(tempfile.mkdtemp())
    >>> (folder / "old.png").write_bytes(b"")
    0
    >>> check_new([folder / "new.png", None])[0].name
    'new.png'
    >>> check_new([folder / "old.png"])  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    FileExistsError: ...old.png already exists; pass --overwrite to replace it
    >>> check_new([folder / "a.png", folder / "." / "a.png"])  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    caplan.ParameterError: ...a.png is given for two outputs
    >>> shutil.rmtree(folder)
    """
    seen: set[Path] = set()
    checked = []
    for given in paths:
        if given is None:
            continue
        path = Path(given)
        # The folder is resolved, the name is not: a link is replaced, not followed.
        identity = Path(os.path.normcase(os.path.realpath(path.parent))) / path.name
        if identity in seen:
            raise ParameterError(f"{path} is given for two outputs")
        seen.add(identity)
        _check_replaceable(path, overwrite)
        checked.append(path)
    return checked


@contextlib.contextmanager
def atomic_file(path: PathLike, overwrite: bool = False) -> Iterator[IO[bytes]]:
    """Open a temporary file to write ``path`` with; it replaces ``path`` when the block ends.

    The temporary file lies in the target's folder. When the block ends normally, the
    file is flushed to disk and renamed onto ``path``; when it raises (or is
    interrupted), the temporary file is removed and ``path`` is left as it was.

    Parameters
    ----------
    path
        The file to write. Its folder must exist (else ``FileNotFoundError`` naming it).
    overwrite
        Replace ``path`` if it is an existing regular file or symbolic link.

    Yields
    ------
    typing.IO[bytes]
        The temporary file, open for writing bytes.

    Raises
    ------
    FileExistsError, IsADirectoryError
        As for :func:`check_new`, when the block begins and again before the rename.

    Examples
    --------
    >>> import shutil, tempfile
    >>> target = Path(tempfile.mkdtemp()) / "table.csv"
    >>> with atomic_file(target) as file:
    ...     _ = file.write(b"x,y\\n")
    >>> target.read_bytes()
    b'x,y\\n'
    >>> with atomic_file(target, overwrite=True) as file:
    ...     _ = file.write(b"half")
    ...     raise RuntimeError("the writer failed")
    Traceback (most recent call last):
    RuntimeError: the writer failed
    >>> target.read_bytes(), sorted(p.name for p in target.parent.iterdir())
    (b'x,y\\n', ['table.csv'])
    >>> shutil.rmtree(target.parent)
    """
    target = Path(path)
    _check_replaceable(target, overwrite)
    if not target.parent.is_dir():
        raise FileNotFoundError(errno.ENOENT, "no such folder", str(target.parent))
    temporary: Path | None = None
    try:
        temporary = _create_unique(target.parent, target.name, make_folder=False)
        with open(temporary, "wb") as file:
            yield file
            file.flush()
            os.fsync(file.fileno())
        _move_into_place(temporary, target, overwrite)
        temporary = None
    finally:
        if temporary is not None:
            with contextlib.suppress(FileNotFoundError):
                os.unlink(temporary)


def write_bytes(path: PathLike, data: bytes, *, overwrite: bool = False) -> None:
    """Write ``data`` to ``path`` whole or not at all (see :func:`atomic_file`).

    Raises
    ------
    FileExistsError, IsADirectoryError
        As for :func:`check_new`.
    """
    with atomic_file(path, overwrite) as file:
        file.write(data)


def write_text(
    path: PathLike, text: str, *, overwrite: bool = False, encoding: str = "utf-8"
) -> None:
    """Write ``text`` to ``path`` whole or not at all, line ends as they are in ``text``.

    Raises
    ------
    FileExistsError, IsADirectoryError
        As for :func:`check_new`.

    Examples
    --------
    >>> import shutil, tempfile
    >>> target = Path(tempfile.mkdtemp()) / "report.md"
    >>> write_text(target, "# caplan\\n")
    >>> write_text(target, "# again\\n")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    FileExistsError: ...report.md already exists; pass --overwrite to replace it
    >>> target.read_text()
    '# caplan\\n'
    >>> shutil.rmtree(target.parent)
    """
    write_bytes(path, text.encode(encoding), overwrite=overwrite)


@contextlib.contextmanager
def staged_folder(
    target: PathLike, names: Iterable[PathLike], *, overwrite: bool = False
) -> Iterator[Path]:
    """Write a folder of files in a staging folder, and move them into ``target`` at the end.

    Every file the block may write is named up front, and the whole output is refused
    before any work when one of them exists (unless ``overwrite``). The block writes its
    files into the staging folder it is given (the parent folders of every name are
    made there). When it ends normally, a new ``target`` is the staging folder renamed
    (one rename); into an existing ``target`` each file written is renamed in turn, in
    the order of ``names``, and the other files there are left alone (Ctrl-C is held
    until the moves are done). When the block raises, the staging folder is removed and
    ``target`` is left as it was, as are the folders above it.

    Parameters
    ----------
    target
        The folder to write; made, with its missing parents, if it does not exist.
    names
        The paths, relative to ``target``, of every file the block may write (e.g.
        ``"report.md"``, ``"worlds/e3.wbt"``). A name the block does not write is left
        as it is in ``target``.
    overwrite
        Replace existing regular files and symbolic links of those names.

    Yields
    ------
    pathlib.Path
        The staging folder, to write ``staging / name`` for each name.

    Raises
    ------
    FileExistsError, IsADirectoryError
        As for :func:`check_new`, for any of the files.
    NotADirectoryError
        If ``target``, or a folder of a name inside it, exists and is not a folder.
    ValueError
        If a name is absolute, leaves the folder (``..``) or is given twice, or the
        block wrote a file it did not name.

    Examples
    --------
    >>> import shutil, tempfile
    >>> out = Path(tempfile.mkdtemp()) / "reproduction"
    >>> with staged_folder(out, ["report.md", "figures/e1.png"]) as staging:
    ...     _ = (staging / "report.md").write_text("# report\\n")
    ...     _ = (staging / "figures" / "e1.png").write_bytes(b"png")
    >>> sorted(p.relative_to(out).as_posix() for p in out.rglob("*") if p.is_file())
    ['figures/e1.png', 'report.md']
    >>> with staged_folder(out, ["report.md"]) as staging:  # doctest: +ELLIPSIS
    ...     pass
    Traceback (most recent call last):
    FileExistsError: ...report.md already exists; pass --overwrite to replace it
    >>> shutil.rmtree(out.parent)
    """
    folder = Path(target)
    relative = _relative_names(names)
    if os.path.lexists(folder) and not folder.is_dir():
        raise NotADirectoryError(f"{folder} exists and is not a folder")
    for name in relative:
        for parent in reversed(name.parents[:-1]):
            inside = folder / parent
            if os.path.lexists(inside) and not inside.is_dir():
                raise NotADirectoryError(f"{inside} exists and is not a folder")
    check_new([folder / name for name in relative], overwrite)

    made: list[Path] = []
    staging: Path | None = None
    done = False
    try:
        made += _make_folders(folder.parent)
        new = not os.path.lexists(folder)
        staging = _create_unique(folder.parent if new else folder, folder.name, make_folder=True)
        for name in relative:
            (staging / name).parent.mkdir(parents=True, exist_ok=True)
        yield staging
        written = _files_below(staging)
        undeclared = sorted(set(written) - set(relative))
        if undeclared:
            raise ParameterError(f"{undeclared[0]} was written but not named as an output")
        _remove_empty_folders(staging)
        with _interrupts_held():
            if new and not os.path.lexists(folder):
                os.rename(staging, folder)
                staging = None
            else:
                for name in [name for name in relative if name in written]:
                    made += _make_folders((folder / name).parent)
                    _move_into_place(staging / name, folder / name, overwrite)
            done = True
    finally:
        if staging is not None:
            shutil.rmtree(staging, ignore_errors=True)
        if not done:
            for made_folder in reversed(made):
                with contextlib.suppress(OSError):
                    os.rmdir(made_folder)


# Checks ----------------------------------------------------------------------------


def _check_replaceable(path: Path, overwrite: bool) -> None:
    """Refuse an existing ``path`` unless ``overwrite``, and any path but a file or link."""
    try:
        mode = os.lstat(path).st_mode
    except FileNotFoundError:
        return
    if stat.S_ISDIR(mode):
        raise IsADirectoryError(f"{path} is a folder; caplan writes only files")
    if not overwrite:
        raise FileExistsError(f"{path} already exists; {OVERWRITE_HINT}")
    if not (stat.S_ISREG(mode) or stat.S_ISLNK(mode)):
        kind = (
            "a FIFO"
            if stat.S_ISFIFO(mode)
            else "a device"
            if stat.S_ISCHR(mode) or stat.S_ISBLK(mode)
            else "a socket"
            if stat.S_ISSOCK(mode)
            else "not a regular file"
        )
        raise FileExistsError(f"{path} is {kind}; caplan replaces only regular files")


def _relative_names(names: Iterable[PathLike]) -> list[Path]:
    relative: list[Path] = []
    for given in names:
        name = Path(given)
        if name.is_absolute() or name.anchor or not name.parts or ".." in name.parts:
            raise ParameterError(f"output name {str(given)!r} must be a path inside the folder")
        if name in relative:
            raise ParameterError(f"output name {str(given)!r} is given twice")
        relative.append(name)
    return relative


# Moves -----------------------------------------------------------------------------


def _create_unique(folder: Path, stem: str, *, make_folder: bool) -> Path:
    """Create a new hidden file or folder named after ``stem`` in ``folder``.

    ``os.open`` and ``os.mkdir`` with full modes leave the permissions to the umask, as
    for any new file (``tempfile`` would make them private to the user).
    """
    for _ in range(100):
        path = folder / f".{stem[:100]}.{secrets.token_hex(4)}.tmp"
        try:
            if make_folder:
                os.mkdir(path, 0o777)
            else:
                os.close(os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666))
        except FileExistsError:
            continue
        return path
    raise FileExistsError(f"could not make a temporary name in {folder}")


def _move_into_place(temporary: Path, target: Path, overwrite: bool) -> None:
    """Rename ``temporary`` onto ``target``; without ``overwrite`` never over a path."""
    _check_replaceable(target, overwrite)  # it may have appeared while we wrote
    if overwrite:
        with contextlib.suppress(FileNotFoundError):
            mode = os.lstat(target).st_mode
            if stat.S_ISREG(mode):
                os.chmod(temporary, stat.S_IMODE(mode))
        os.replace(temporary, target)
    else:
        try:
            # A hard link fails on an existing target, so no file is ever replaced.
            os.link(temporary, target)
        except FileExistsError:
            raise FileExistsError(f"{target} already exists; {OVERWRITE_HINT}") from None
        except OSError:  # a file system without hard links
            os.replace(temporary, target)
        else:
            os.unlink(temporary)
    _sync_folder(target.parent)


def _sync_folder(folder: Path) -> None:
    """Flush a folder's entries to disk so a rename survives a crash (where possible)."""
    try:
        descriptor = os.open(folder, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(descriptor)
    except OSError:
        pass
    finally:
        os.close(descriptor)


def _make_folders(folder: Path) -> list[Path]:
    """Make ``folder`` and its missing parents; return the ones made, outermost first."""
    missing = []
    current = folder
    while not os.path.lexists(current) and current != current.parent:
        missing.append(current)
        current = current.parent
    made = []
    for path in reversed(missing):
        try:
            os.mkdir(path)
        except FileExistsError:
            continue
        made.append(path)
    return made


def _files_below(folder: Path) -> set[Path]:
    return {
        (Path(root) / name).relative_to(folder)
        for root, _, files in os.walk(folder)
        for name in files
    }


def _remove_empty_folders(folder: Path) -> None:
    for root, _, _ in os.walk(folder, topdown=False):
        if Path(root) != folder:
            with contextlib.suppress(OSError):
                os.rmdir(root)


@contextlib.contextmanager
def _interrupts_held() -> Iterator[None]:
    """Hold Ctrl-C until the block ends, so that moving files in is not cut short.

    Only the main thread receives signals; elsewhere the block runs as it is.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    received: list[int] = []
    previous = signal.signal(signal.SIGINT, lambda number, _frame: received.append(number))
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, signal.SIG_DFL if previous is None else previous)
    if received:
        raise KeyboardInterrupt
