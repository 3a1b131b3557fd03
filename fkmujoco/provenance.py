"""What produced a result: Python, the versions of the packages that decide an
episode or a learning curve, the CPU and the commit.

Every result file (``truth.json``, ``run.json``, ``summary.json``,
``bench.json``) and every Rerun recording carries this under the key
``environment``, so that a study that promises bit-for-bit replay says which
MuJoCo build (and which numpy, numba, scikit-learn) it promises it for.
:func:`differences` names what differs between two of them; ``fkmujoco
replay`` prints that as a warning and still compares.
"""

from __future__ import annotations

import functools
import platform
import subprocess
from collections.abc import Mapping
from importlib import metadata
from pathlib import Path

PACKAGES = ("mujoco", "dm-control", "numpy", "scikit-learn", "numba", "rerun-sdk")
"""The packages whose versions are recorded: those that change an episode (the
physics, the compiled control), a learner (the GPs) or a recording."""

_SOURCE = Path(__file__).resolve().parent


def package_version(name: str) -> str:
    """The installed version of the distribution ``name``, read from its metadata
    (nothing is imported), or "not installed"."""
    try:
        return metadata.version(name)
    except metadata.PackageNotFoundError:
        return "not installed"


def cpu_model() -> str:
    """The CPU's model name (``/proc/cpuinfo``), or what ``platform`` knows."""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def _git(args: list[str], cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run(["git", *args], cwd=cwd, capture_output=True, text=True, timeout=10)


def tracked_changes(source: Path = _SOURCE) -> list[str] | None:
    """The repository-relative paths of tracked files that differ from the commit (in
    the work tree or the index: modified, deleted, staged), for the git repository whose
    tracked tree holds ``source``; None when there is no such repository (an installed
    wheel, or a copy of the package inside an ignored folder of a checkout, such as a
    virtual environment's site-packages, which is not that checkout's source).

    Untracked files are not changes: a study's new outputs, scratch files and caches do
    not make the tree dirty. The whole tree counts, not only the package: a config
    under runs/ that differs from the commit changes what a study does."""
    try:
        top = _git(["rev-parse", "--show-toplevel"], source)
        if top.returncode != 0:
            return None
        if not _git(["ls-files", "--", "."], source).stdout.strip():
            return None  # inside a checkout, but not its tracked source
        status = _git(
            ["status", "--porcelain=v1", "-z", "--untracked-files=no"], Path(top.stdout.strip())
        )
        if status.returncode != 0:
            return None
    except (OSError, subprocess.SubprocessError):
        return None
    out = []
    entries = iter(status.stdout.split("\0"))
    for entry in entries:
        if not entry:
            continue
        out.append(entry[3:])
        if entry[0] in "RC":  # a rename or copy: the next field is its origin
            next(entries, None)
    return out


def commit(source: Path = _SOURCE) -> str:
    """The git commit of the package's source, with ``+dirty`` when tracked files differ
    from it (:func:`tracked_changes`; untracked files do not count); ``unknown`` when
    the source is not a checkout's tracked tree (an installed wheel)."""
    changes = tracked_changes(source)
    if changes is None:
        return "unknown"
    try:
        head = _git(["rev-parse", "HEAD"], source)
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    if head.returncode != 0:
        return "unknown"
    return head.stdout.strip() + ("+dirty" if changes else "")


@functools.cache
def environment() -> dict[str, object]:
    """Python, package versions, CPU model and commit, as a JSON-ready dict.

    Cached: it is asked once per process (the commit does not change while a
    study runs, and asking git per kick would cost more than the kick)."""
    return {
        "python": platform.python_version(),
        "packages": {name: package_version(name) for name in PACKAGES},
        "cpu": cpu_model(),
        "platform": platform.platform(),
        "commit": commit(),
    }


def differences(recorded: Mapping, current: Mapping | None = None) -> list[str]:
    """What differs between a recorded environment and this one (or another),
    one ``what: recorded -> current`` string each; the CPU and platform are
    compared too, since a SIMD kernel may round differently on another CPU. The
    commit is not: a replay is how a change is checked against a study."""
    current = environment() if current is None else current
    out = []
    if recorded.get("python") != current.get("python"):
        out.append(f"python: {recorded.get('python')} -> {current.get('python')}")
    rec_pk, cur_pk = recorded.get("packages") or {}, current.get("packages") or {}
    for name in sorted(set(rec_pk) | set(cur_pk)):
        if rec_pk.get(name) != cur_pk.get(name):
            out.append(f"{name}: {rec_pk.get(name, 'not recorded')} -> {cur_pk.get(name)}")
    for key in ("cpu", "platform"):
        if recorded.get(key) != current.get(key):
            out.append(f"{key}: {recorded.get(key)} -> {current.get(key)}")
    return out
