"""One free kick in the simulation: reproducible, validated, physical, recorded."""

import json

import numpy as np
import pytest

from fkmujoco.cli import main
from fkmujoco.constants import CONTROL_DT
from fkmujoco.errors import UserError
from fkmujoco.game.episode import run_episode
from fkmujoco.game.rules import OUTCOMES
from fkmujoco.physics.simulator import Simulator

REQUIRED = {
    "plan",
    "defense",
    "ball",
    "seed",
    "reward",
    "outcome",
    "kick_time",
    "end_time",
    "receiver",
    "violations",
    "sim_seconds",
    "wall_seconds",
}


@pytest.fixture(scope="module")
def sim():
    return Simulator()


@pytest.fixture(scope="module")
def recorded(sim):
    return run_episode("fk3", "combined", (2.5, 1.5), seed=3, record=True, sim=sim)


def _strip(info):
    return {k: v for k, v in info.items() if k != "wall_seconds"}


def test_result_has_the_contract_fields(recorded):
    info = recorded.info
    assert REQUIRED <= set(info)
    assert info["outcome"] in OUTCOMES and info["reward"] in (0, 1)
    assert info["reward"] == int(info["outcome"] == "goal")
    json.dumps(info)


def test_same_seed_same_episode(sim, recorded):
    again = run_episode("fk3", "combined", (2.5, 1.5), seed=3, sim=Simulator())
    assert _strip(again.info) == _strip(recorded.info)


def test_other_seed_other_episode(sim, recorded):
    other = run_episode("fk3", "combined", (2.5, 1.5), seed=4, sim=sim)
    assert _strip(other.info) != _strip(recorded.info)


def test_nothing_is_teleported(recorded):
    tr = recorded.trace
    step = np.diff(tr.robot_pose[:, :, :2], axis=0)
    assert np.hypot(step[..., 0], step[..., 1]).max() < 4.5 * CONTROL_DT
    ball = np.diff(tr.ball_pos[:, :2], axis=0)
    assert np.hypot(ball[:, 0], ball[:, 1]).max() < 8.6 * CONTROL_DT


def test_defenders_keep_off_the_ball_before_the_kick(recorded):
    tr, info = recorded.trace, recorded.info
    before = tr.t < (info["kick_time"] or tr.t[-1])
    d = np.hypot(*(tr.robot_pose[before][:, 6:, :2] - tr.ball_pos[before][:, None, :2]).T)
    assert d.min() - 0.09 > 0.45  # the rule's 0.5 m, measured from the body


def test_goalie_only_is_beatable(sim):
    rewards = [
        run_episode("fk3", "none", (2.5, 1.5), seed=s, sim=sim).info["reward"] for s in range(3)
    ]
    assert sum(rewards) >= 2


def test_stopping_early_keeps_the_reward(sim):
    for seed in range(3):
        full = run_episode("fk1", "time", (3.0, 2.0), seed=seed, early_stop=False, sim=sim).info
        early = run_episode("fk1", "time", (3.0, 2.0), seed=seed, sim=sim).info
        assert full["reward"] == early["reward"] == full["reward_full"]
        assert early["end_time"] <= full["end_time"]


@pytest.mark.parametrize(
    "plan, defense, ball, word",
    [
        ("fk9", "time", (2.5, 1.5), "fk9"),
        ("fk1", "zonal", (2.5, 1.5), "zonal"),
        ("fk1", "time", (5.0, 1.5), "off the field"),
        ("fk1", "time", (3.9, 0.2), "defense area"),
    ],
)
def test_bad_input_names_the_value(sim, plan, defense, ball, word):
    with pytest.raises(UserError, match=word):
        run_episode(plan, defense, ball, sim=sim)


def test_kick_cli_json_and_errors(capsys):
    argv = ["kick", "--plan", "fk2", "--defense", "angle", "--ball", "2", "1", "--json"]
    assert main(argv) == 0
    info = json.loads(capsys.readouterr().out)
    assert REQUIRED <= set(info) and info["plan"] == "fk2"
    assert main(["kick", "--plan", "fk2", "--defense", "angle", "--ball", "2", "x"]) == 2
    err = capsys.readouterr().err.strip()
    assert "'x'" in err and "\n" not in err
    assert main(["kick", "--plan", "fk2", "--defense", "angle", "--ball", "9", "1"]) == 2
    assert "off the field" in capsys.readouterr().err
