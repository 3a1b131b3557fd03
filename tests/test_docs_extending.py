"""docs/extending.md: its code blocks, run in order in one namespace, as a user would.

The registrations the page makes are undone afterwards, so that the other tests see the
built-in defenses and learners only."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from fkmujoco.game import pass_scores as pass_score_registry
from fkmujoco.game.defenses import registry as defense_registry
from fkmujoco.learning import registry as policy_registry

DOC = Path(__file__).resolve().parents[1] / "docs" / "extending.md"


def code_blocks(text: str) -> list[str]:
    return re.findall(r"^```python\n(.*?)^```", text, flags=re.S | re.M)


@pytest.fixture
def clean_registries():
    defenses = dict(defense_registry._FACTORIES), dict(defense_registry._DESCRIPTIONS)
    policies = dict(policy_registry._SPECS)
    scores = dict(pass_score_registry._FACTORIES)
    yield
    for saved, now in zip(
        (*defenses, policies, scores),
        (
            defense_registry._FACTORIES,
            defense_registry._DESCRIPTIONS,
            policy_registry._SPECS,
            pass_score_registry._FACTORIES,
        ),
        strict=True,
    ):
        now.clear()
        now.update(saved)


def test_the_page_has_code_for_a_defense_a_learner_and_a_plan_set():
    code = "\n".join(code_blocks(DOC.read_text()))
    for call in ("register_defense(", "register_policy(", "load_plans(", "run_episode("):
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


def test_the_page_leaves_the_registries_as_they_were():
    assert "wall" not in defense_registry.DEFENSE_NAMES
    assert "win-rate" not in policy_registry.POLICIES
    assert "open-angle" not in pass_score_registry.pass_score_names()
