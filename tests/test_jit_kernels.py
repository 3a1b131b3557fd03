"""Compiled kernels cannot go stale (issue 15).

Numba freezes a kernel's globals and links the compiled functions it calls into its
cached machine code, and its cache checks only the kernel's own file. These tests hold
every kernel of the package to :mod:`fkmujoco.jit`'s rules: each is a
:class:`~fkmujoco.jit.Kernel` (its cache keyed on the source of every package file
its file imports), reads only constants written in its own file, and an edit in
another file, or a module constant changed at run time, reaches its results.
"""

from __future__ import annotations

import ast
import importlib
import math
import os
import pkgutil
import shutil
import subprocess
import sys
import textwrap
import types
from pathlib import Path

import numpy as np
import pytest
from numba.core.registry import CPUDispatcher

import fkmujoco
from fkmujoco import jit

PACKAGE_DIR = Path(fkmujoco.__file__).resolve().parent
ALLOWED_MODULES = {"math", "np", "numba"}


def _package_modules() -> list[types.ModuleType]:
    mods = []
    for info in pkgutil.walk_packages(fkmujoco.__path__, "fkmujoco."):
        if info.name.endswith("__main__"):
            continue
        mods.append(importlib.import_module(info.name))
    return mods


def _dispatchers() -> list[tuple[types.ModuleType, str, CPUDispatcher]]:
    found = []
    for mod in _package_modules():
        for name, obj in vars(mod).items():
            if isinstance(obj, CPUDispatcher) and obj.py_func.__module__ == mod.__name__:
                found.append((mod, name, obj))
    return found


KERNELS = _dispatchers()


def _names_read(code: types.CodeType) -> set[str]:
    names, todo = set(), [code]
    while todo:
        c = todo.pop()
        names |= set(c.co_names)
        todo += [k for k in c.co_consts if isinstance(k, types.CodeType)]
    return names


def _top_level_assignments(path: str) -> dict[str, ast.expr]:
    out = {}
    for node in ast.parse(Path(path).read_text()).body:
        if isinstance(node, ast.Assign):
            for t in node.targets:
                if isinstance(t, ast.Name):
                    out[t.id] = node.value
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name) and node.value:
            out[node.target.id] = node.value
    return out


def _local_constant(
    name: str, assigned: dict[str, ast.expr], seen: frozenset = frozenset()
) -> bool:
    """Whether ``name`` is written in the file from literals, math and numpy, and other
    such names of the same file only (not from another module's value)."""
    if name in ALLOWED_MODULES:
        return True
    if name not in assigned or name in seen:
        return False
    return all(
        _local_constant(n.id, assigned, seen | {name})
        for n in ast.walk(assigned[name])
        if isinstance(n, ast.Name)
    )


def test_the_package_has_its_kernels():
    assert len(KERNELS) >= 45  # the walk finds them (a broken walk would pass the rest)


@pytest.mark.parametrize(
    "mod, name, disp", KERNELS, ids=[f"{m.__name__}.{n}" for m, n, _ in KERNELS]
)
def test_every_kernel_is_a_source_tree_kernel(mod, name, disp):
    assert isinstance(disp, jit.Kernel), f"{mod.__name__}.{name}: use fkmujoco.jit.kernel"
    assert isinstance(disp._cache, jit.SourceTreeCache)


@pytest.mark.parametrize(
    "mod, name, disp", KERNELS, ids=[f"{m.__name__}.{n}" for m, n, _ in KERNELS]
)
def test_kernels_read_only_constants_of_their_own_file(mod, name, disp):
    """A kernel's globals: modules, kernels (their files are in its cache key), and
    constants written in its own file; a value of another module comes as an argument."""
    g = disp.py_func.__globals__
    assigned = _top_level_assignments(mod.__file__)
    bad = []
    for n in sorted(_names_read(disp.py_func.__code__)):
        if n not in g:
            continue  # an attribute name or a builtin
        v = g[n]
        if isinstance(v, types.ModuleType) or isinstance(v, jit.Kernel):
            continue
        if callable(v) and getattr(v, "__module__", None) == mod.__name__:
            continue  # an intrinsic of the same file
        if not _local_constant(n, assigned):
            bad.append(n)
    assert not bad, f"{mod.__name__}.{name} reads {bad}: pass them as arguments"


def _copy_package(dst: Path) -> Path:
    shutil.copytree(PACKAGE_DIR, dst / "fkmujoco", ignore=shutil.ignore_patterns("__pycache__"))
    return dst / "fkmujoco"


def test_source_digest_covers_every_imported_file_and_only_those(tmp_path):
    root = _copy_package(tmp_path)
    geometry, defend = root / "geometry.py", root / "skills" / "defend.py"
    before = jit.source_digest.__wrapped__(geometry, root)
    defend_before = jit.source_digest.__wrapped__(defend, root)
    # a file geometry does not import: no change
    demo = root / "commands" / "demo.py"
    demo.write_text(demo.read_text() + "\n# edited\n")
    assert jit.source_digest.__wrapped__(geometry, root) == before
    # constants.py, which geometry imports: a new key for geometry and for defend (which
    # imports geometry)
    constants = root / "constants.py"
    constants.write_text(constants.read_text() + "\n# edited\n")
    assert jit.source_digest.__wrapped__(geometry, root) != before
    assert jit.source_digest.__wrapped__(defend, root) != defend_before
    # a relative import counts too
    (root / "skills" / "helper_rel.py").write_text("X = 1\n")
    probe = root / "skills" / "probe_rel.py"
    probe.write_text("from .helper_rel import X\n")
    d1 = jit.source_digest.__wrapped__(probe, root)
    (root / "skills" / "helper_rel.py").write_text("X = 2\n")
    assert jit.source_digest.__wrapped__(probe, root) != d1


_PROBE = textwrap.dedent(
    """
    import json
    from fkmujoco.skills import defend
    # a point inside the defense area (x = 4.0 near the goal at +4.5): pushed out by
    # defend._push_out, which calls geometry.defense_area_distance (another file)
    x, y = defend.legalize_xy(4.0, 0.6, 0.0, 0.0, True)
    print(json.dumps({"x": x, "y": y, "hits": sum(defend.legalize_k.stats.cache_hits.values())}))
    """
)


def _probe(pkg_parent: Path, cache: Path) -> dict:
    env = dict(os.environ, NUMBA_CACHE_DIR=str(cache), PYTHONPATH=str(pkg_parent))
    out = subprocess.run(
        [sys.executable, "-c", _PROBE],
        env=env,
        capture_output=True,
        text=True,
        check=True,
        cwd=pkg_parent,
    )
    import json

    return {**json.loads(out.stdout.strip().splitlines()[-1]), "stderr": out.stderr}


def test_an_edit_in_another_file_reaches_a_cached_kernel(tmp_path):
    """The issue's experiment on a copy of the package, with one cache directory kept
    throughout: edit a kernel's callee in another file; the cached caller must not
    keep the old code (numba's own cache did), and the old result comes back with
    the old text."""
    root = _copy_package(tmp_path)
    cache = tmp_path / "cache"
    first = _probe(tmp_path, cache)
    assert jit.COMPILE_NOTICE in first["stderr"]  # a cold cache says so, once
    assert first["stderr"].count(jit.COMPILE_NOTICE) == 1
    warm = _probe(tmp_path, cache)
    assert (warm["x"], warm["y"]) == (first["x"], first["y"])
    assert warm["hits"] >= 1 and jit.COMPILE_NOTICE not in warm["stderr"]  # loaded, silent
    geometry = root / "geometry.py"
    text = geometry.read_text()
    old = "            return math.hypot(depth, dy) - radius\n"
    assert text.count(old) == 1
    geometry.write_text(
        text.replace(old, "            return math.hypot(depth, dy) - 1.5 * radius\n")
    )
    edited = _probe(tmp_path, cache)
    assert (edited["x"], edited["y"]) != (first["x"], first["y"])
    geometry.write_text(text)
    back = _probe(tmp_path, cache)
    assert (back["x"], back["y"]) == (first["x"], first["y"])


def test_module_constants_changed_at_run_time_reach_the_kernels(monkeypatch):
    """The constants that cross a file go in as arguments, read when the Python side
    calls (or builds the defense): a changed value is used, compiled cache or not."""
    from fkmujoco.skills import defend

    inside = (4.0, 0.6, 0.0, 0.0, True)
    x0, y0 = defend.legalize_xy(*inside)
    d0 = math.hypot(x0 - 4.5, max(abs(y0) - 0.25, 0.0)) - 1.0  # to the 2015 area
    assert d0 == pytest.approx(defend.DEFENSE_AREA_MARGIN, abs=1e-6)
    monkeypatch.setattr(defend, "DEFENSE_AREA_MARGIN", 0.5)
    x1, y1 = defend.legalize_xy(*inside)
    d1 = math.hypot(x1 - 4.5, max(abs(y1) - 0.25, 0.0)) - 1.0
    assert d1 == pytest.approx(0.5, abs=1e-6)


def test_mark_distance_changed_at_run_time_moves_the_markers(monkeypatch):
    """The confirmed stale case of issue 15: the marking distance of the defenses'
    compiled frame, changed in ``skills.defend``."""
    from fkmujoco.constants import N_ROBOTS
    from fkmujoco.game.defenses import make_defense
    from fkmujoco.skills import defend
    from fkmujoco.state import Snapshot

    rng = np.random.default_rng(3)
    pose = np.zeros((N_ROBOTS, 3))
    pose[:6, 0] = rng.uniform(0.5, 3.5, 6)
    pose[:6, 1] = rng.uniform(-2.5, 2.5, 6)
    pose[6:, 0] = rng.uniform(2.0, 4.0, 6)
    pose[6:, 1] = rng.uniform(-2.0, 2.0, 6)
    pose[0, :2] = (2.3, 1.5)  # the kicker, at the ball
    snap = Snapshot(
        0.0,
        pose,
        np.zeros((N_ROBOTS, 3)),
        np.array([2.5, 1.5, 0.0215]),
        np.zeros(3),
        np.ones(N_ROBOTS, dtype=bool),
        np.zeros(N_ROBOTS, dtype=bool),
    )

    def marker_gaps() -> list[float]:
        dec = make_defense("combined").decide(snap, True)
        return [
            float(np.hypot(*(a.target[:2] - pose[a.marked, :2])))
            for a in dec.assignments.values()
            if a.role == "marker" and a.marked is not None
        ]

    before = marker_gaps()
    assert before and max(before) < 0.45  # MARK_DISTANCE is 0.30
    monkeypatch.setattr(defend, "MARK_DISTANCE", 0.9)
    after = marker_gaps()
    assert len(after) == len(before) and max(after) > 0.6
