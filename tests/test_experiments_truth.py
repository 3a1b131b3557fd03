"""The truth study: resumable without losing or repeating a kick; maps in the learner's format."""

import csv

import pytest

from fkmujoco.errors import UserError
from fkmujoco.experiments.truth import TruthConfig, read_kicks, run_truth
from fkmujoco.learning.reward_map import load_reward_map


@pytest.fixture(scope="module")
def cfg(two_plans_file):
    # 2 plans x 2 spots x 2 repetitions = 8 kicks
    return TruthConfig(
        defense="none",
        kicks_per_plan=4,
        grid_step=1.0,
        x_range=(2.0, 3.0),
        y_range=(2.0, 2.0),
        plans_file=str(two_plans_file),
    )


@pytest.fixture(scope="module")
def full(cfg, tmp_path_factory):
    out = tmp_path_factory.mktemp("full")
    summary = run_truth(cfg, out, workers=1, progress=False)
    return out, summary


def _keys(rows):
    return sorted((r["plan"], r["x"], r["y"], r["rep"]) for r in rows)


def test_interrupted_study_resumes_without_loss_or_repeat(cfg, full, tmp_path):
    full, s_full = full
    assert s_full["kicks"] == 8
    # an interruption: the table lost its last three kicks and was cut mid-line
    part = tmp_path / "part"
    part.mkdir()
    (part / "truth.json").write_text((full / "truth.json").read_text())
    lines = (full / "kicks.csv").read_text().splitlines()
    (part / "kicks.csv").write_text("\n".join(lines[:6]) + "\n" + lines[6][:20])
    s = run_truth(cfg, part, workers=1, progress=False)
    assert s["new_kicks"] == 3
    rows = read_kicks(part / "kicks.csv")
    assert _keys(rows) == _keys(read_kicks(full / "kicks.csv"))
    assert len(set(_keys(rows))) == 8
    assert (part / "map.csv").read_text() == (full / "map.csv").read_text()
    # nothing left to do: a third run plays no kick
    assert run_truth(cfg, part, workers=1, progress=False)["new_kicks"] == 0


def test_map_is_a_reward_map(full):
    out, _ = full
    m = load_reward_map(out / "map.csv", check_spots=False)
    assert list(m.plans) == ["fk1", "fk5"]
    with open(out / "empirical.csv", newline="") as fh:
        assert sum(int(r["kicks"]) for r in csv.DictReader(fh)) == 8


def test_other_options_refuse_to_mix(cfg, full):
    other = TruthConfig(**{**cfg.__dict__, "defense": "time"})
    with pytest.raises(UserError, match="other options"):
        run_truth(other, full[0], workers=1, progress=False)


def test_pass_score_is_a_study_option_only_when_not_the_default(cfg, full, tmp_path):
    """A study that names no pass score is the study it always was (truth.json has no
    pass_score); another score is recorded, refuses to mix, and is played."""
    import json

    from fkmujoco.experiments.truth import study_config

    out, _ = full
    assert "pass_score" not in json.loads((out / "truth.json").read_text())
    assert "pass_score" not in study_config(cfg, ["fk1"])
    uni = TruthConfig(**{**cfg.__dict__, "pass_score": "uniform", "kicks_per_plan": 2})
    assert study_config(uni, ["fk1"])["pass_score"] == "uniform"
    with pytest.raises(UserError, match="other options"):
        run_truth(uni, out, workers=1, progress=False)
    with pytest.raises(UserError, match="unknown pass score 'nope'"):
        TruthConfig(**{**cfg.__dict__, "pass_score": "nope"}).validate()
    s = run_truth(uni, tmp_path / "uni", workers=1, progress=False)
    assert s["kicks"] == 4
    from fkmujoco.experiments.replay import replay_study

    assert replay_study(tmp_path / "uni", kicks=2).identical == 2
