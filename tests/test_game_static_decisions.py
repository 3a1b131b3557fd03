"""The game's decisions without physics (fkmujoco/game/static_decisions.py): the defense
replayed over a recorded episode, settled against a plan's setup and targets, and its
marking of the receiver in flight."""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np
import pytest

from fkmujoco.errors import UserError
from fkmujoco.game.attack import RECEIVERS
from fkmujoco.game.episode import run_episode
from fkmujoco.game.plans import default_plans, get_plan
from fkmujoco.game.static_decisions import (
    flight_marking,
    replay_defense,
    settled_decision,
    setup_snapshot,
)

ROOT = Path(__file__).resolve().parents[1]
FK1 = get_plan(default_plans(), "fk1")


def test_the_replayed_defense_is_the_episodes_own_and_another_is_not():
    trace = run_episode("fk1", "time", (2.0, 1.0), 7, record=True).trace
    own = replay_defense(trace, "time")
    assert own["roles_match"] == 1
    assert own["blockers_setup"] in (1, 2) and own["blockers_kick"] in (1, 2)
    assert own["marks_kick"] and set(own["threats_kick"].split(";")) <= {"1", "2", "3", "4"}
    # a defense that did not play the episode does not reproduce its role labels
    assert replay_defense(trace, "angle")["roles_match"] == 0


def test_the_setup_snapshot_puts_the_receivers_at_their_targets_facing_the_ball():
    ball = (2.0, 1.0)
    concrete = FK1.for_ball(np.array(ball))
    s = setup_snapshot(FK1, ball)
    for k, r in enumerate(RECEIVERS):
        x, y, yaw = s.robot_pose[r]
        assert (x, y) == pytest.approx(tuple(concrete.targets[k]))
        assert yaw == pytest.approx(math.atan2(ball[1] - y, ball[0] - x))
    assert s.robot_pose[6].tolist() == [4.3, 0.0, math.pi]  # the goalie on its line
    assert s.ball_pos.tolist() == [2.0, 1.0, 0.0] and not s.ball_vel.any()
    at_setup = setup_snapshot(FK1, ball, at_targets=False)
    for k, r in enumerate(RECEIVERS):
        assert tuple(at_setup.robot_pose[r, :2]) == pytest.approx(tuple(concrete.setups[k]))


def test_settled_decisions_are_the_committed_fine_transects():
    """Every settled decision of the committed fine transect's first cell (0.05 m along
    y = 1.0, fk1 against Time), made again."""
    with open(ROOT / "runs/diagnostics/transect-fine/static.csv", newline="") as fh:
        cell = ("y=1.0-fine", "time", "fk1")
        rows = [r for r in csv.DictReader(fh) if (r["line"], r["defense"], r["plan"]) == cell]
    assert len(rows) == 50
    for r in rows:
        ball = (float(r["x"]), float(r["y"]))
        s, t = settled_decision("time", FK1, ball), settled_decision("time", FK1, ball, "targets")
        assert (str(s["blockers"]), s["marks"], s["threats"]) == (
            r["blockers_setup"], r["marks_setup"], r["threats_setup"],
        )  # fmt: skip
        assert (str(t["blockers"]), t["marks"], t["threats"], str(t["receiver"])) == (
            r["blockers_targets"], r["marks_targets"], r["threats_targets"],
            r["receiver_targets"],
        )  # fmt: skip
    assert {r["blockers_setup"] for r in rows} == {"1", "2"}  # the second blocker's switch
    with pytest.raises(UserError, match="'kick'"):
        settled_decision("time", FK1, (2.0, 1.0), "kick")


@pytest.mark.parametrize("ball", [(1.0, 1.0), (1.5, 1.0), (2.5, 1.0), (2.0, 2.0)])
def test_flight_marking_starts_from_the_settled_decision_at_the_targets(ball):
    """Before the kick, the receiver and its marking are the settled decision's; in flight
    the defense decides again on the moving ball."""
    settled = settled_decision("time", FK1, ball, "targets")
    fm = flight_marking("time", FK1, ball)
    assert fm["receiver"] == settled["receiver"]
    assert fm["marked_before"] == (str(fm["receiver"]) in settled["marks"].split(";"))
    assert isinstance(fm["marked_in_flight"], bool)
