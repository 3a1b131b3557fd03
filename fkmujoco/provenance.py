"""What produced a result: Python, the versions of the packages that decide an
episode or a learning curve, the CPU and the commit.

Every result file (``truth.json``, ``run.json``, ``summary.json``,
``bench.json``) and every Rerun recording carries this under the key
``environment``, so that a study that promises bit-for-bit replay says which
MuJoCo build (and which numpy, numba, scikit-learn) it promises it for.
:func:`differences` names what differs between two of them; ``fkmujoco
replay`` prints that as a warning and still compares, and :func:`same_physics` says
whether a replay may expect every kick bit for bit.

The versions the package was validated on (``fkmujoco physics``, the identity test,
the committed studies) are those of the lock, ``uv.lock``, copied at release into
``fkmujoco/data/validated.json`` (:func:`validated_from_lock`; ``make validated``
writes it, a test holds it equal to the lock). Every command compares the installed
ones with it at start (:func:`check_validated`) and says in one line when they differ.
"""

from __future__ import annotations

import functools
import json
import os
import platform
import subprocess
import sys
import tomllib
from collections.abc import Mapping
from importlib import metadata, resources
from pathlib import Path

PACKAGES = ("mujoco", "dm-control", "numpy", "scikit-learn", "numba", "rerun-sdk")
"""The packages whose versions are recorded: those that change an episode (the
physics, the compiled control), a learner (the GPs) or a recording."""

VALIDATED_PACKAGES = ("mujoco", "dm-control", "numba")
"""The packages whose version decides an episode bit for bit: the physics, the model
loader, the compiled control kernels."""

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
    """A read-only git command. ``--no-optional-locks``: ``git status`` otherwise
    refreshes the index under ``.git/index.lock``, and a call cut off by the timeout (or
    a run killed meanwhile) would leave that lock behind, so that the user's next
    ``git commit`` fails."""
    return subprocess.run(
        ["git", "--no-optional-locks", *args], cwd=cwd, capture_output=True, text=True,
        timeout=10,
    )  # fmt: skip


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


def same_physics(recorded: Mapping, current: Mapping | None = None) -> bool:
    """Whether an episode recorded under ``recorded`` must come out bit for bit the same
    under ``current`` (default: here): the same Python, package versions, CPU model and
    C library. The kernel's release (the rest of ``platform``) does not round numbers."""
    current = environment() if current is None else current
    if recorded.get("python") != current.get("python") or recorded.get("cpu") != current.get("cpu"):
        return False
    if (recorded.get("packages") or {}) != (current.get("packages") or {}):
        return False
    return _libc(recorded.get("platform")) == _libc(current.get("platform"))


def worker_versions(env: Mapping) -> str:
    """An environment as a kick row's ``worker_versions`` cell: the validated packages'
    versions and the CPU ("mujoco=4.2.0 dm-control=1.0.53 numba=0.68.1 cpu=AMD EPYC")."""
    packages = env.get("packages") or {}
    parts = [f"{n}={packages.get(n, '?')}" for n in VALIDATED_PACKAGES]
    return " ".join([*parts, f"cpu={env.get('cpu', '?')}"])


def _libc(platform_text: object) -> str:
    """The C library of a ``platform.platform()`` string ("glibc2.36"), "" if none."""
    text = str(platform_text or "")
    return text.rsplit("-with-", 1)[1] if "-with-" in text else ""


# ---------------------------------------------------------------- validated versions
def validated_from_lock(lock_text: str) -> dict[str, str]:
    """The versions of :data:`VALIDATED_PACKAGES` in a ``uv.lock`` file's text."""
    packages = tomllib.loads(lock_text).get("package", [])
    found = {p["name"]: p["version"] for p in packages if p.get("name") in VALIDATED_PACKAGES}
    missing = [n for n in VALIDATED_PACKAGES if n not in found]
    if missing:
        raise ValueError(f"the lock has no {', '.join(missing)}")
    return {n: found[n] for n in VALIDATED_PACKAGES}


def write_validated(lock: str | Path, out: str | Path | None = None) -> Path:
    """Write ``fkmujoco/data/validated.json`` (or ``out``) from the lock file ``lock``."""
    path = Path(out) if out is not None else _SOURCE / "data" / "validated.json"
    return _write_packages(path, validated_from_lock(Path(lock).read_text()))


def _write_packages(path: Path, packages: Mapping[str, str]) -> Path:
    """A ``validated.json`` of ``packages`` at ``path``, written atomically."""
    from fkmujoco.files import write_atomic

    write_atomic(path, json.dumps({"packages": dict(packages)}, indent=2) + "\n")
    return path


VALIDATING_ENV = "FKMUJOCO_VALIDATING"
"""An environment variable naming a ``validated.json`` of the versions a run is
validating, in place of the shipped one: ``make test-latest`` runs the suite on the
newest releases to validate them, so their versions are the expected ones there, and a
warning about them would be noise in every command's output the suite checks."""


def shipped_validated() -> dict[str, str]:
    """The versions the package was validated on (its shipped ``validated.json``)."""
    text = (resources.files("fkmujoco") / "data" / "validated.json").read_text()
    return dict(json.loads(text)["packages"])


def validated() -> dict[str, str]:
    """The versions the installed physics is checked against: the shipped ones, or
    those of the file :data:`VALIDATING_ENV` names."""
    path = os.environ.get(VALIDATING_ENV)
    if not path:
        return shipped_validated()
    return dict(json.loads(Path(path).read_text())["packages"])


def write_installed(out: str | Path) -> Path:
    """Write the installed versions of :data:`VALIDATED_PACKAGES` as a ``validated.json``
    at ``out`` (for :data:`VALIDATING_ENV`)."""
    return _write_packages(Path(out), {n: package_version(n) for n in VALIDATED_PACKAGES})


def unvalidated(installed: Mapping[str, str] | None = None) -> list[str]:
    """``name installed (validated on V)`` for each validated package whose installed
    version differs; [] when all match."""
    want = validated()
    have = installed if installed is not None else {n: package_version(n) for n in want}
    return [f"{n} {have.get(n)} (validated on {v})" for n, v in want.items() if have.get(n) != v]


def check_validated() -> None:
    """Say in one line on stderr when the installed physics is not the validated one.

    Episodes are then the installed versions' own: a replay of a committed study is
    checked statistically, not kick for kick (docs/robustness.md)."""
    try:
        diff = unvalidated()
    except (OSError, ValueError, KeyError) as exc:
        if os.environ.get(VALIDATING_ENV):
            print(
                f"fkmujoco: warning: {VALIDATING_ENV}={os.environ[VALIDATING_ENV]!r} is not a "
                f"readable validated.json ({type(exc).__name__}); versions not checked",
                file=sys.stderr,
            )
        return  # a damaged install is reported by what it breaks, not here
    if diff:
        print(
            f"fkmujoco: warning: installed {', '.join(diff)}: episodes may differ from the "
            "validated ones and the committed studies (docs/robustness.md)",
            file=sys.stderr,
        )
