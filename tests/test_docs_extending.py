"""docs/extending.md: its code blocks, run in order in one namespace, as a user would.

The registrations the page makes are undone afterwards, so that the other tests see the
built-in defenses and learners only."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from fkmujoco.game.defenses.registry import DEFENSES
from fkmujoco.game.pass_scores import PASS_SCORES
from fkmujoco.game.plan_sets import PLAN_SETS
from fkmujoco.learning.registry import POLICIES

REGISTRIES = (DEFENSES, POLICIES, PLAN_SETS, PASS_SCORES)

DOC = Path(__file__).resolve().parents[1] / "docs" / "extending.md"


def code_blocks(text: str) -> list[str]:
    return re.findall(r"^```python\n(.*?)^```", text, flags=re.S | re.M)


@pytest.fixture
def clean_registries():
    saved = [r.snapshot() for r in REGISTRIES]
    yield
    for r, entries in zip(REGISTRIES, saved, strict=True):
        r.restore(entries)


def test_the_page_has_code_for_a_defense_a_learner_and_a_plan_set():
    code = "\n".join(code_blocks(DOC.read_text()))
    for call in (
        "DEFENSES.register(", "POLICIES.register(", "PLAN_SETS.register(", "load_plans(",
        "run_episode(",
    ):  # fmt: skip
        assert call in code


def test_extending_md_runs(clean_registries, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    namespace: dict = {"__name__": "extending_md"}
    for k, block in enumerate(code_blocks(DOC.read_text())):
        exec(compile(block, f"{DOC.name} block {k + 1}", "exec"), namespace)
    out = capsys.readouterr().out
    # what the page says happens, happened
    assert "unknown defense 'zonal'" in out and "wall" in out
    assert "30 kicks, total regret" in out
    assert namespace["by_name"]["defense"] == "wall"
    assert namespace["res"]["plan"] == "box"
    assert {p.id for p in namespace["plans"]} == {"wide", "box"}
    assert namespace["greedy"]["pass_scorer"] == "open-angle"
    assert namespace["named"]["plan"] == "wide"
    assert "wide-and-box (my two plans)" in out


def test_the_page_leaves_the_registries_as_they_were():
    assert "wall" not in DEFENSES and "win-rate" not in POLICIES
    assert "open-angle" not in PASS_SCORES and "wide-and-box" not in PLAN_SETS
