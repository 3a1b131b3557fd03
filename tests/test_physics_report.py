"""The physics report's targets (issue: roll-out, kicks, drive, dribbler, bounces)."""

import json

import pytest

from fkmujoco.cli import main
from fkmujoco.physics.studies import STUDIES


@pytest.mark.parametrize("study", list(STUDIES))
def test_study_meets_its_targets(study):
    result = STUDIES[study](None)
    failed = [f"{i.name}={i.value:.4f} (target {i.target})" for i in result.items if not i.passed]
    assert not failed, failed


def test_physics_json_items(capsys):
    assert main(["physics", "--json", "--study", "kick", "--study", "bounce"]) == 0
    items = json.loads(capsys.readouterr().out)
    assert items and all({"name", "value", "target", "pass"} <= set(i) for i in items)


def test_unknown_study_is_one_line(capsys):
    assert main(["physics", "--study", "nope"]) == 2
    err = capsys.readouterr().err.strip()
    assert "nope" in err and "\n" not in err
