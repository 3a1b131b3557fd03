"""One append-only result store for every experiment that writes a folder.

An experiment folder holds a configuration file (``truth.json``, ``run.json``)
and a table that grows one finished result per line (``kicks.csv``,
``records.csv``). The store is the one place that

* checks that a folder being resumed was written with the same options, and
  names the first option that differs; the recorded ``environment`` is not an
  option, but kicks are added to a study only under the physics it was made with
  (:func:`check_physics`: the same versions, CPU and C library), unless told to mix
  them, and then each new kick says what played it;
* reads a table back, dropping the last line if an interruption tore it (a
  line without its newline, or one that does not parse) and naming any other
  damage;
* appends each result and flushes it at once, so that a killed process loses
  no finished result (a table with a torn line, or in an older layout, is first
  rewritten clean, atomically, so that a torn line is never followed by good ones; a
  clean one is only appended to);
* writes a configuration or summary whole (:func:`fkmujoco.files.write_atomic`),
  and not at all when it would not change;
* locks the folder, so that a second run into it at the same time is refused
  instead of playing every kick twice;
* refuses to start a study from a git checkout whose tracked files differ from the
  commit (:func:`check_clean_tree`), unless told to.
"""

from __future__ import annotations

import csv
import fcntl
import json
import os
import sys
from collections.abc import Callable, Iterable, Mapping, Sequence
from pathlib import Path
from typing import IO, Any

from fkmujoco.errors import UserError
from fkmujoco.files import (
    atomic_open,
    check_writable_folder,
    fsync_folder,
    remove_stale_temporaries,
    write_atomic,
)

IGNORED = ("environment",)
"""Configuration keys that record where a result was made, not what it is."""


def cell(value: Any) -> Any:
    """A value as a table cell: None empty, a float as its shortest exact repr."""
    if value is None:
        return ""
    return repr(value) if isinstance(value, float) else value


def warn(message: str) -> None:
    """A one-line warning on stderr, in the command line's own form."""
    print(f"fkmujoco: warning: {message}", file=sys.stderr)


def check_config(
    path: Path,
    config: Mapping[str, Any],
    *,
    growable: Sequence[str] = (),
    flag: str = "--out",
) -> dict[str, Any] | None:
    """Compare a folder's saved configuration with ``config``; return the saved one.

    None when there is none. A differing option (other than ``growable`` ones,
    which may change between runs, and the ``environment``) is a UserError that
    names it; a differing environment is a warning naming what differs.
    """
    if not path.exists():
        return None
    try:
        old = json.loads(path.read_text())
    except (OSError, UnicodeDecodeError, ValueError) as exc:
        raise UserError(f"{path} is not a configuration this program wrote ({exc})") from None
    if not isinstance(old, dict):
        raise UserError(f"{path} is not a configuration this program wrote")
    new = json.loads(json.dumps(dict(config)))  # tuples as lists, as on disk
    skip = set(IGNORED) | set(growable)
    for key in sorted((set(old) | set(new)) - skip):
        if old.get(key, "<missing>") != new.get(key, "<missing>"):
            raise UserError(
                f"{path} was written with other options: {key} was "
                f"{old.get(key, '<missing>')!r}, now {new.get(key, '<missing>')!r}; "
                f"use another {flag} or the same options"
            )
    if "environment" in old or "environment" in new:
        from fkmujoco.provenance import differences

        diff = differences(old.get("environment") or {}, new.get("environment") or {})
        if "environment" not in old:
            warn(f"{path} recorded no environment; resuming under this one")
        elif diff:
            warn(f"{path} was written under another environment ({'; '.join(diff)})")
    return old


def write_config(path: Path, config: Mapping[str, Any], *, if_changed: bool = False) -> bool:
    """Write a configuration (or summary) file whole (:func:`~fkmujoco.files.write_atomic`);
    with ``if_changed``, not at all when it holds these bytes already. True if written."""
    return write_atomic(path, json.dumps(dict(config), indent=2) + "\n", if_changed=if_changed)


EARLIER = "earlier_environments"
"""A record's list of the environments the study was made under before its last run,
kept when it was resumed under another physics with ``--allow-mixed``."""


def check_physics(path: Path, saved: Mapping[str, Any] | None, allow_mixed: bool) -> str:
    """Before kicks are added to the study saved in ``path``: whether this process plays
    them with the physics its kicks were played with (:func:`~fkmujoco.provenance.
    same_physics`: the Python, the package versions, the CPU model, the C library).

    The same, or nothing recorded to compare: "". Another, refused in one line naming
    what differs, since the study would mix two physics' kicks under one record (same
    seeds give other episodes on another MuJoCo or CPU). With ``allow_mixed``: this
    process's ``worker_versions`` cell, which every new kick row then carries (the rows
    before keep theirs, or the study's earlier environment, :func:`keep_earlier`)."""
    from fkmujoco.provenance import differences, environment, same_physics, worker_versions

    recorded = (saved or {}).get("environment")
    if not isinstance(recorded, Mapping):
        return ""
    here = environment()
    if same_physics(recorded, here):
        return ""
    if allow_mixed:
        warn(f"{path} was made under another physics: admitted (--allow-mixed)")
        return worker_versions(here)
    diff = [d for d in differences(recorded, here) if not d.startswith("platform:")]
    shown = "; ".join(diff[:3]) + (f" and {len(diff) - 3} more" if len(diff) > 3 else "")
    raise UserError(
        f"{path} was made under another physics ({shown or 'another C library'}): its "
        "kicks and kicks played here would be mixed in one study; play it where it was "
        "made, check it here with fkmujoco replay, or give --allow-mixed (each kick row "
        "then records the versions that played it)"
    )


def keep_earlier(record: dict[str, Any], saved: Mapping[str, Any] | None, mixed: str) -> None:
    """Set the :data:`EARLIER` list of ``record``, the record a run is about to write: the
    saved one, and the saved environment too when this run adds kicks under another
    physics (``mixed``, from :func:`check_physics`, is not empty); no entry if empty."""
    earlier = list((saved or {}).get(EARLIER) or [])
    if mixed and isinstance((saved or {}).get("environment"), Mapping):
        earlier.append(dict(saved["environment"]))  # type: ignore[index]
    if earlier:
        record[EARLIER] = earlier


class Table:
    """An append-only CSV table of results with a fixed header.

    ``parse`` turns a row (a dict of strings) into what the reader returns and
    raises ``KeyError``, ``TypeError`` or ``ValueError`` on a damaged row.
    """

    def __init__(
        self,
        path: str | Path,
        fields: Sequence[str],
        parse: Callable[[dict], Any],
        legacy: Sequence[Sequence[str]] = (),
    ) -> None:
        self.path = Path(path)
        self.fields = tuple(fields)
        self.legacy = tuple(tuple(h) for h in legacy)
        """Older headers still read (a field they lack is read as empty)."""
        self.parse = parse
        self._fh: IO[str] | None = None
        self._writer: Any = None
        self._clean = False
        """Whether the file, as last read, is whole and in this layout (then ``open``
        appends to it instead of rewriting it)."""
        self.lines: list[int] = []
        """The file's line number of each row the last ``read`` returned (for messages)."""

    def read(self) -> list:
        """Every finished result; a torn last line is dropped, other damage named."""
        self._clean, self.lines = False, []
        if not self.path.exists():
            return []
        try:
            text = self.path.read_text()
        except (OSError, UnicodeDecodeError) as exc:
            raise UserError(f"{self.path} cannot be read ({exc})") from None
        if not text:
            return []
        torn_tail = not text.endswith("\n")
        lines = list(csv.reader(text.splitlines(keepends=True)))
        if not lines:
            return []
        header = tuple(lines[0])
        if header != self.fields and header not in self.legacy:
            raise UserError(f"{self.path}: not a table of this version (header differs)")
        body = lines[1:]
        out = []
        clean = header == self.fields
        for i, cells in enumerate(body):
            last = i == len(body) - 1
            if last and torn_tail:
                clean = False
                break  # the interruption stopped inside this line
            try:
                if len(cells) != len(header):
                    raise ValueError("wrong number of cells")
                row = dict.fromkeys(self.fields, "") | dict(zip(header, cells, strict=True))
                out.append(self.parse(row))
                self.lines.append(i + 2)
            except (KeyError, TypeError, ValueError):
                if last:
                    clean = False
                    break
                raise UserError(f"{self.path}:{i + 2} is not a result row") from None
        self._clean = clean
        return out

    def open(self, rows: Iterable[Mapping[str, Any]]) -> None:
        """Make the table ready to append to: a file that ``read`` found whole and in
        this layout is appended to as it is; any other (torn, of an older layout,
        missing) is first rewritten clean with ``rows`` (those ``read`` returned),
        atomically. Call it only when there is something to append: a run that adds
        nothing leaves the file alone."""
        if not (self._clean and self.path.is_file()):
            with atomic_open(self.path, "w", newline="") as fh:
                w = csv.writer(fh)
                w.writerow(self.fields)
                for row in rows:
                    w.writerow([cell(row[f]) for f in self.fields])
            self._clean = True
        self._fh = open(self.path, "a", newline="")
        self._writer = csv.writer(self._fh)

    def append(self, row: Mapping[str, Any]) -> None:
        """Write one result and flush it, so that a killed process keeps it (not
        fsynced row by row: a row costs microseconds for the surrogate learner; a power
        cut may tear the last rows, which reading drops)."""
        assert self._writer is not None and self._fh is not None, "open() the table first"
        self._writer.writerow([cell(row[f]) for f in self.fields])
        self._fh.flush()

    def close(self) -> None:
        """Flush and fsync what was appended, and close the file."""
        if self._fh is not None:
            try:
                self._fh.flush()
                os.fsync(self._fh.fileno())
            finally:
                self._fh.close()
                self._fh = self._writer = None
            fsync_folder(self.path.parent)


_HELD_LOCKS: set[int] = set()
"""Descriptors of the folder locks this process holds (closed in a forked child)."""


def _close_locks_in_child() -> None:
    """In a forked child (a pool worker): close the parent's lock descriptors, which
    would otherwise keep the folder locked after the parent dies. Closed, not
    unlocked: ``flock(LOCK_UN)`` here would release the parent's lock too."""
    for fd in list(_HELD_LOCKS):
        try:
            os.close(fd)
        except OSError:
            pass
    _HELD_LOCKS.clear()


if hasattr(os, "register_at_fork"):
    os.register_at_fork(after_in_child=_close_locks_in_child)


def process_alive(pid: int) -> bool:
    """Whether process ``pid`` exists on this machine (someone else's counts)."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True  # someone else's process
    return True


def _holders(path: Path) -> list[int]:
    """Processes with ``path`` open (Linux ``/proc``; [] elsewhere or unknown)."""
    target = os.path.realpath(path)
    out = []
    for proc in Path("/proc").glob("[0-9]*"):
        try:
            if any(os.path.realpath(fd) == target for fd in (proc / "fd").iterdir()):
                out.append(int(proc.name))
        except OSError:
            continue
    return sorted(p for p in out if p != os.getpid())


class FolderLock:
    """An exclusive lock on an output folder for the life of one run.

    A second run into the same folder is refused with a one-line UserError,
    instead of both playing every missing kick. The lock is the kernel's
    (``flock``), so it is released when the process ends, however it ends; it is not
    inherited: the descriptor is closed on exec and in a forked child (a pool worker
    of an interrupted run must not keep the folder locked). The file holds the owner's
    process id while it runs and is emptied when it ends, so a run that finds another's
    id in it (killed, crashed) says in one line that it takes the lock over.
    """

    def __init__(self, folder: str | Path) -> None:
        self.folder = Path(folder)
        self._fd: int | None = None

    def __enter__(self) -> FolderLock:
        path = self.folder / ".lock"
        fd = os.open(path, os.O_RDWR | os.O_CREAT | os.O_CLOEXEC, 0o644)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            owner = self._owner(fd)
            os.close(fd)
            if owner is not None and not process_alive(owner):
                held = ", ".join(map(str, _holders(path))) or "?"
                raise UserError(
                    f"{self.folder} is locked by process {held}, left over from run {owner}, "
                    "which is gone; stop it or use another --out"
                ) from None
            raise UserError(
                f"{self.folder} is in use by another run (process {owner or '?'}); "
                "wait for it to finish or use another --out"
            ) from None
        owner = self._owner(fd)
        if owner is not None and owner != os.getpid() and not process_alive(owner):
            warn(
                f"{self.folder}: run {owner} ended without releasing it (killed or "
                "crashed); this run takes its lock over"
            )
        os.lseek(fd, 0, os.SEEK_SET)
        os.ftruncate(fd, 0)
        os.write(fd, f"{os.getpid()}\n".encode())
        self._fd = fd
        _HELD_LOCKS.add(fd)
        remove_stale_temporaries(self.folder)  # a killed writer's; none can be at work now
        return self

    @staticmethod
    def _owner(fd: int) -> int | None:
        """The process id the lock file names, None if none."""
        try:
            os.lseek(fd, 0, os.SEEK_SET)
            text = os.read(fd, 32).decode().strip()
            return int(text) if text else None
        except (OSError, ValueError, UnicodeDecodeError):
            return None

    def __exit__(self, *exc: object) -> None:
        if self._fd is not None:
            _HELD_LOCKS.discard(self._fd)
            try:
                os.ftruncate(self._fd, 0)  # a clean end: no owner left named
            except OSError:
                pass
            fcntl.flock(self._fd, fcntl.LOCK_UN)
            os.close(self._fd)
            self._fd = None


def prepare_folder(folder: str | Path, flag: str = "--out") -> Path:
    """An output folder that exists or can be made, and can be written to; a file
    there is a UserError, a read-only one :class:`~fkmujoco.errors.NotWritable` (exit
    7), before anything is played."""
    from fkmujoco.errors import NOT_WRITABLE, NotWritable

    out = Path(folder)
    if out.exists() and not out.is_dir():
        raise UserError(f"{flag} {str(out)!r} is a file, not a folder")
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        if exc.errno in NOT_WRITABLE:
            raise NotWritable(f"{flag} {str(out)!r}: cannot create it ({exc.strerror})") from None
        raise UserError(f"{flag} {str(out)!r}: cannot create it ({exc.strerror})") from None
    check_writable_folder(out, f"{flag} {str(out)!r}")
    return out


# ---------------------------------------------------------------- the git tree
ALLOW_DIRTY_VARIABLE = "FKMUJOCO_ALLOW_DIRTY"
"""``FKMUJOCO_ALLOW_DIRTY=1`` in the environment is ``--allow-dirty`` for every study
(the test suite sets it: its studies are throwaway, and a checkout being edited is
dirty by definition)."""
SHOWN_CHANGES = 50
"""Changed files a record lists at most (the count is always recorded)."""


def _checkout_root() -> Path | None:
    """The top folder of the git checkout the package's source is in (None: none)."""
    import subprocess

    from fkmujoco import provenance

    try:
        top = subprocess.run(
            ["git", "rev-parse", "--show-toplevel"],
            cwd=Path(provenance.__file__).resolve().parent,
            capture_output=True, text=True, timeout=10,
        )  # fmt: skip
    except (OSError, subprocess.SubprocessError):
        return None
    return Path(top.stdout.strip()) if top.returncode == 0 else None


def check_clean_tree(
    allow_dirty: bool, outputs: Sequence[str | Path] = (), what: str = "a study"
) -> list[str]:
    """Refuse to start ``what`` from a git checkout whose tracked files differ from the
    commit (:func:`fkmujoco.provenance.tracked_changes`: modified, deleted or staged;
    untracked files do not count), unless ``allow_dirty`` (``--allow-dirty``, or
    ``FKMUJOCO_ALLOW_DIRTY=1``). Files inside ``outputs`` (the study's own folder) do
    not count: they are its results, and what in them decides kicks (the options, a
    plans file's definitions) is checked against the folder's record anyway; so a
    committed study interrupted and resumed is not refused for its own new rows.

    Returns every changed tracked file (outputs too), for the record (:func:`record_of`);
    [] for a clean tree and outside a checkout (an installed wheel: there is no commit
    to differ from, and nothing to refuse)."""
    from fkmujoco.provenance import tracked_changes

    changes = tracked_changes()
    if not changes:
        return []
    root = _checkout_root()
    inside = [Path(o).resolve() for o in outputs if o is not None]

    def is_output(name: str) -> bool:
        if root is None:
            return False
        p = (root / name).resolve()
        return any(p == o or o in p.parents for o in inside)

    code = [c for c in changes if not is_output(c)]
    allowed = allow_dirty or os.environ.get(ALLOW_DIRTY_VARIABLE) == "1"
    if code and not allowed:
        shown = ", ".join(code[:3]) + (f" and {len(code) - 3} more" if len(code) > 3 else "")
        raise UserError(
            f"the git checkout has uncommitted changes to tracked files ({shown}): commit "
            f"them before {what}, or give --allow-dirty to run anyway (the record then "
            "names the changed files)"
        )
    return changes


def record_of(changes: Sequence[str]) -> dict[str, Any]:
    """What a result records of the code that made it: the environment
    (:func:`fkmujoco.provenance.environment`: versions, CPU, commit, ``+dirty``) and,
    for a dirty tree, which tracked files differed (``changes``, at most
    :data:`SHOWN_CHANGES` of them, and ``changed_files``, how many)."""
    from fkmujoco.provenance import environment

    env: dict[str, Any] = dict(environment())
    if changes:
        env["changed_files"] = len(changes)
        env["changes"] = list(changes[:SHOWN_CHANGES])
    return env
