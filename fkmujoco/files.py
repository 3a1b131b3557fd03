"""Result files written whole or not at all, and output paths checked before a run.

Every result file of the package (``map.csv``, ``summary.json``, ``truth.json``,
``run.json``, ``results.json``, figures, recordings, the scene's MJCF) is written
through :func:`write_atomic` or :func:`atomic_path`: into a temporary file in the same
folder (so that the rename cannot cross file systems), flushed and fsynced, renamed
over the old file with :func:`os.replace` (atomic on POSIX), and the folder fsynced
so that the rename itself survives a power cut. A reader, a crash, a full disk or a
``ulimit -f`` then sees either the old file or the new one, never a file cut short:
with ``ulimit -f 4`` a rewrite of a finished ``results.json`` used to leave 4096
bytes of invalid JSON (issue 27).

Append-only tables (``kicks.csv``, ``records.csv``) are not written here: they grow a
row at a time and keep their own rule (a torn last row is dropped on reading,
:mod:`fkmujoco.experiments.store`).

:func:`check_output_file` is the check a command makes of an output file before it
plays anything: a file that exists is refused unless ``--force`` is given, and a
folder that cannot be written to is named at once, not after the work is done.
Standard library only: every layer writes its results with it (recording, learning
and physics included).
"""

from __future__ import annotations

import contextlib
import errno
import os
import re
import secrets
from collections.abc import Iterator
from pathlib import Path
from typing import IO

from fkmujoco.errors import NotWritable, UserError

_TEMP = re.compile(r"^\..+\.[0-9a-f]{8}\.tmp(\.[^.]+)?$")
"""The names :func:`temporary_name` makes (``.map.csv.1a2b3c4d.tmp.csv``)."""


def temporary_name(path: Path) -> Path:
    """A fresh hidden name beside ``path`` that keeps its suffix (matplotlib and Rerun
    choose a format by it): ``.NAME.<8 hex>.tmp.SUFFIX``."""
    return path.with_name(f".{path.name}.{secrets.token_hex(4)}.tmp{path.suffix}")


def is_temporary(path: Path) -> bool:
    """Whether ``path`` is a name :func:`temporary_name` made (a stale one, left by a
    killed process, is removed by :func:`remove_stale_temporaries`)."""
    return bool(_TEMP.match(path.name))


def fsync_folder(folder: Path) -> None:
    """Make a rename or a new file in ``folder`` durable (a no-op where folders cannot
    be opened, as on Windows)."""
    try:
        fd = os.open(folder, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)


def _fsync_file(path: Path) -> None:
    fd = os.open(path, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


@contextlib.contextmanager
def atomic_path(path: str | Path, *, durable: bool = True) -> Iterator[Path]:
    """A temporary path beside ``path`` for a writer that wants a file name
    (``savefig``, ``RecordingStream.save``); on leaving the block without an exception
    it is fsynced and renamed over ``path``, else removed. The writer must have closed
    the file when the block ends.

    ``durable=False`` skips the two fsyncs: the file is still whole or absent after a
    crash of the process, but a power cut may lose it. For the per-kick episode
    recordings, where the fsyncs (16 ms for a 300 kB file on this machine's disk)
    would cost more than the 5 % of an episode that recording may take, and the kick
    is in the table anyway."""
    target = Path(path)
    tmp = temporary_name(target)
    try:
        yield tmp
        replace_with(tmp, target, durable=durable)
    except BaseException:
        discard(tmp)
        raise


def replace_with(tmp: Path, target: Path, *, durable: bool = True) -> None:
    """Put the finished temporary file ``tmp`` in the place of ``target`` (fsynced
    first, and the folder after, when ``durable``): the end of :func:`atomic_path`, for
    a writer that cannot be one block (a recording written kick by kick)."""
    if durable:
        _fsync_file(tmp)
    os.replace(tmp, target)
    if durable:
        fsync_folder(Path(target).parent)


def discard(tmp: Path) -> None:
    """Remove an unfinished temporary file (gone already is fine)."""
    with contextlib.suppress(OSError):
        Path(tmp).unlink()


@contextlib.contextmanager
def atomic_open(
    path: str | Path, mode: str = "w", newline: str | None = None, *, durable: bool = True
) -> Iterator[IO]:
    """``open(path, mode)`` for writing a whole file, atomically (see the module)."""
    if mode not in ("w", "wb"):
        raise ValueError(f"atomic_open writes a whole file: mode 'w' or 'wb', not {mode!r}")
    with atomic_path(path, durable=durable) as tmp:
        # O_EXCL: never another's file; 0o666 & umask: the mode a plain open() gives
        fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)
        encoding = None if "b" in mode else "utf-8"
        with open(fd, mode, newline=newline, encoding=encoding) as fh:
            yield fh


def write_atomic(path: str | Path, data: str | bytes, *, if_changed: bool = False) -> bool:
    """Write ``data`` (text as UTF-8) to ``path`` atomically; True if it was written.

    ``if_changed``: a file that already holds exactly ``data`` is left alone (its
    bytes and its mtime), so that a run that computes nothing new changes no file."""
    target = Path(path)
    raw = data.encode() if isinstance(data, str) else data
    if if_changed:
        try:
            if (
                target.is_file()
                and target.stat().st_size == len(raw)
                and target.read_bytes() == raw
            ):
                return False
        except OSError:
            pass
    with atomic_open(target, "wb") as fh:
        fh.write(raw)
    return True


class FileSet:
    """Result files replaced together (:func:`atomic_files`): each is written to a
    temporary path (:meth:`path`), and none is renamed into place until every one is
    written, so that a write cut short (a full disk, ``ulimit -f``) leaves the old set
    whole, not a new map beside an old summary."""

    def __init__(self) -> None:
        self._staged: list[tuple[Path, Path]] = []

    def path(self, target: str | Path) -> Path:
        """The temporary path to write ``target``'s new content to."""
        tmp = temporary_name(Path(target))
        self._staged.append((tmp, Path(target)))
        return tmp

    def commit(self) -> None:
        """Every file fsynced, then all renamed into place in the order staged (a
        rename needs no space: what can fail has failed before the first one)."""
        for tmp, _ in self._staged:
            _fsync_file(tmp)
        for tmp, target in self._staged:
            os.replace(tmp, target)
        for folder in {target.parent for _, target in self._staged}:
            fsync_folder(folder)
        self._staged = []

    def discard(self) -> None:
        for tmp, _ in self._staged:
            discard(tmp)
        self._staged = []


@contextlib.contextmanager
def atomic_files() -> Iterator[FileSet]:
    """A :class:`FileSet`: renamed into place together when the block ends, removed
    if it raises."""
    files = FileSet()
    try:
        yield files
        files.commit()
    except BaseException:
        files.discard()
        raise


def save_figure(fig: object, path: str | Path, **savefig: object) -> Path:
    """``fig.savefig(path, **savefig)`` (a matplotlib figure), atomically; the format is
    the file's suffix (png without one), as matplotlib would choose it."""
    target = Path(path)
    savefig.setdefault("format", target.suffix[1:] or "png")
    with atomic_path(target) as tmp:
        fig.savefig(tmp, **savefig)  # type: ignore[attr-defined]
    return target


def remove_stale_temporaries(folder: str | Path) -> list[Path]:
    """Remove the temporary files a killed writer left in ``folder`` (only names that
    :func:`temporary_name` makes); call it only while holding the folder's lock, when
    no other writer can be at work there. Returns what was removed."""
    removed: list[Path] = []
    try:
        entries = list(Path(folder).iterdir())
    except OSError:
        return removed
    for p in entries:
        if is_temporary(p) and p.is_file():
            with contextlib.suppress(OSError):
                p.unlink()
                removed.append(p)
    return removed


def check_writable_folder(folder: str | Path, what: str) -> None:
    """A UserError naming ``what`` when ``folder`` is missing or not a folder, and a
    :class:`~fkmujoco.errors.NotWritable` (exit 7) with the cause when it cannot be
    written to (a new file and a rename into it are what a result needs)."""
    f = Path(folder)
    if not f.is_dir():
        raise UserError(f"folder {str(f)!r} for {what} does not exist")
    # access(2) answers for this process's user, and with EROFS on a read-only mount
    if not os.access(f, os.W_OK | os.X_OK):
        raise NotWritable(f"folder {str(f)!r} for {what} is not writable ({_why(f)})")


def _why(folder: Path) -> str:
    """Why ``folder`` cannot be written to: a read-only file system, or permissions."""
    try:
        if os.statvfs(folder).f_flag & os.ST_RDONLY:
            return os.strerror(errno.EROFS)
    except (OSError, AttributeError):
        pass
    return os.strerror(errno.EACCES)


def check_output_file(path: str | Path, flag: str, *, force: bool = False) -> Path:
    """An output file a command is about to write, checked before it plays anything:
    not a folder, its folder writable, and, unless ``force``, not a file that exists
    (a result of another run that would be lost): each a UserError naming ``flag``."""
    p = Path(path)
    if p.is_dir():
        raise UserError(f"{flag} {str(p)!r} is a folder, not a file")
    check_writable_folder(p.resolve().parent, f"{flag} {str(p)!r}")
    if p.exists() and not force:
        raise UserError(f"{flag} {str(p)!r} exists; give --force to replace it, or another file")
    return p
