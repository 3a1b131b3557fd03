"""Plan sets by name: the package's two, a script's own, and a name or a path wherever a
plan file goes."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from fkmujoco.cli import main
from fkmujoco.errors import UserError
from fkmujoco.game.plan_sets import PLAN_SETS
from fkmujoco.game.plans import default_plans_path, load_plans

ROOT = Path(__file__).resolve().parents[1]


def same_plans(a, b) -> bool:
    return [(p.id, p.name, p.description) for p in a] == [
        (p.id, p.name, p.description) for p in b
    ] and all(
        np.array_equal(p.setups, q.setups) and np.array_equal(p.targets, q.targets)
        for p, q in zip(a, b, strict=True)
    )


def test_the_builtin_sets():
    assert PLAN_SETS.names() == ("default", "principled")
    assert same_plans(load_plans("default"), load_plans())
    assert same_plans(load_plans(" Default "), load_plans(default_plans_path()))
    assert [p.id for p in load_plans("principled")] == [f"pr{k}" for k in range(1, 7)]


def test_the_packaged_principled_set_is_the_one_its_studies_played():
    """The committed studies of runs/plans-principled read their own copy (truth.json's
    plans_file); the package's must not drift from it."""
    assert same_plans(
        load_plans("principled"), load_plans(ROOT / "runs/plans-principled/plans.toml")
    )


def test_a_scripts_set_by_name_is_checked_as_a_file(tmp_path):
    good = load_plans("principled")[:2]
    PLAN_SETS.register("two", lambda: good, description="two plans")
    PLAN_SETS.register("broken", lambda: [{"id": "x", "name": "x", "receivers": []}])
    try:
        assert [p.id for p in load_plans("two")] == ["pr1", "pr2"]
        with pytest.raises(UserError, match="plan 'x' 'receivers': expected 4 receivers"):
            load_plans("broken")
    finally:
        PLAN_SETS.unregister("two")
        PLAN_SETS.unregister("broken")


def test_anything_else_is_a_path(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(UserError, match="nowhere.toml: cannot read plans file"):
        load_plans("nowhere.toml")
    (tmp_path / "principled").write_text(default_plans_path().read_text())
    assert load_plans("principled")[0].id == "pr1"  # the name wins
    assert load_plans("./principled")[0].id == "fk1"  # a path is a path


def test_kick_takes_a_set_by_name(capsys):
    assert main(["kick", "--plans", "principled", "--plan", "fk1", "--defense", "none",
                 "--ball", "2.5", "1.5"]) == 2  # fmt: skip
    assert "unknown plan 'fk1' (choose from pr1" in capsys.readouterr().err


def test_listing_the_sets_loads_no_plan():
    code = (
        "import sys; from fkmujoco.game.plan_sets import PLAN_SETS; PLAN_SETS.describe(); "
        "print(sorted(m for m in ('numpy', 'fkmujoco.game.plans') if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"
