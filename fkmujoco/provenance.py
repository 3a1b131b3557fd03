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


def commit() -> str:
    """The git commit of the package's source, with ``+dirty`` for uncommitted
    changes; ``unknown`` for an installed wheel (no repository beside it)."""
    try:
        head = subprocess.run(
            ["git", "rev-parse", "HEAD"], cwd=_SOURCE, capture_output=True, text=True, timeout=5
        )
        if head.returncode != 0:
            return "unknown"
        dirty = subprocess.run(
            ["git", "status", "--porcelain", "--untracked-files=no", "--", "."],
            cwd=_SOURCE.parent,
            capture_output=True,
            text=True,
            timeout=5,
        )
        return head.stdout.strip() + ("+dirty" if dirty.stdout.strip() else "")
    except (OSError, subprocess.SubprocessError):
        return "unknown"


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
