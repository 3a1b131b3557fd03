"""Rules: kick detection, goals (whole ball over the line), violations, timeouts."""

import numpy as np
import pytest

from fkmujoco.constants import BALL, ROBOT, RULES
from fkmujoco.game.rules import DEAD_BALL_FRAMES, POSSESSION_FRAMES, RuleMonitor
from fkmujoco.state import Snapshot

DT = 1 / 60
SPOT = np.array([2.0, 1.0])


def base_pose() -> np.ndarray:
    pose = np.zeros((12, 3))
    pose[:6, :2] = [
        [SPOT[0] - 0.11, SPOT[1]],
        [2.5, 0.0],
        [1.0, 2.0],
        [1.0, -2.0],
        [0.0, 0.0],
        [-4.2, 0],
    ]
    pose[6:, :2] = [[4.2, 0.0], [2.6, 0.6], [-1.0, 2.5], [-1.5, 2.5], [-2.0, 2.5], [-2.5, 2.5]]
    return pose


def frame(t, ball=SPOT, z=BALL.radius, vel=(0.0, 0.0), pose=None, contact=()) -> Snapshot:
    c = np.zeros(12, dtype=bool)
    c[list(contact)] = True
    p = base_pose() if pose is None else pose
    return Snapshot(
        t,
        p,
        np.zeros((12, 3)),
        np.array([ball[0], ball[1], z]),
        np.array([*vel, 0.0]),
        ball_contact=c,
    )


def kick(m: RuleMonitor, t0: float = 0.0) -> float:
    """Kicker 0 kicks the ball toward +x; returns the time of the kick frame."""
    m.update(frame(t0, contact=[0]))
    m.update(frame(t0 + DT, ball=SPOT + [0.06, 0], vel=(5, 0), contact=[0]))
    return t0 + DT


def test_kick_detected_by_distance_or_touch():
    m = RuleMonitor(kicker=0)
    m.update(frame(0.0))
    m.update(frame(DT, ball=SPOT + [0.03, 0]))
    assert not m.kicked
    m.update(frame(2 * DT, ball=SPOT + [0.05, 0]))
    assert m.kicked and m.kick_time == pytest.approx(2 * DT)
    m2 = RuleMonitor()
    m2.update(frame(0.0))
    m2.update(frame(DT, ball=SPOT + [0.01, 0], vel=(2.0, 0), contact=[0]))
    assert m2.kicked and m2.kicker == 0
    assert [e.kind for e in m2.events] == ["kick"]


def test_goal_needs_the_whole_ball_over_the_line():
    m = RuleMonitor(kicker=0)
    t = kick(m)
    partly = 4.5 + BALL.radius * 0.5
    m.update(frame(t + DT, ball=(partly, 0.1), vel=(5, 0)))
    assert not m.done
    m.update(frame(t + 2 * DT, ball=(4.5 + BALL.radius + 0.001, 0.1), vel=(5, 0)))
    assert m.outcome == "goal" and m.reward == 1


def test_ball_beside_or_over_the_goal_is_out():
    m = RuleMonitor(kicker=0)
    t = kick(m)
    m.update(frame(t + DT, ball=(4.53, 0.8), vel=(5, 0)))  # past the line, outside the posts
    assert m.outcome == "out" and m.reward == 0
    m = RuleMonitor(kicker=0)
    t = kick(m)
    m.update(frame(t + DT, ball=(4.55, 0.0), z=0.2, vel=(5, 0)))  # over the crossbar
    assert m.outcome == "out"
    m = RuleMonitor(kicker=0)
    t = kick(m)
    m.update(frame(t + DT, ball=(1.0, 3.0 + BALL.radius + 0.01), vel=(0, 3)))
    assert m.outcome == "out"


def test_ball_in_the_other_goal():
    m = RuleMonitor(kicker=0)
    t = kick(m)
    m.update(frame(t + DT, ball=(-4.55, 0.0), vel=(-5, 0)))
    assert m.outcome == "out" and "other" in m.reason and m.reward == 0


def test_double_touch():
    m = RuleMonitor(kicker=0)
    t = kick(m)
    m.update(frame(t + DT, ball=SPOT + [0.15, 0], vel=(4, 0)))  # released
    m.update(frame(t + 2 * DT, ball=SPOT + [0.2, 0], vel=(1, 0), contact=[0]))
    assert m.outcome == "violation"
    assert m.violations[-1].kind == "double_touch" and m.violations[-1].robot == 0


def test_kicker_may_touch_after_someone_else():
    m = RuleMonitor(kicker=0)
    t = kick(m)
    m.update(frame(t + DT, ball=SPOT + [0.5, 0], vel=(4, 0)))
    m.update(frame(t + 2 * DT, ball=SPOT + [0.5, 0], vel=(0.0, 0), contact=[1]))
    m.update(frame(t + 3 * DT, ball=SPOT + [0.3, 0], vel=(-2, 0)))
    m.update(frame(t + 4 * DT, ball=SPOT + [0.1, 0], vel=(-1, 0), contact=[0]))
    assert not m.done


def test_defender_closer_than_half_a_metre_before_kick():
    pose = base_pose()
    d_centre = RULES.defender_ball_distance + ROBOT.radius - 0.05  # body 0.45 m from the ball
    pose[7, :2] = SPOT + [d_centre, 0]
    m = RuleMonitor(kicker=0)
    m.update(frame(0.0, pose=pose))
    pose[7, 0] -= 0.02
    m.update(frame(DT, pose=pose))
    (v,) = [v for v in m.violations if v.kind == "defender_distance"]
    assert v.robot == 7 and v.distance == pytest.approx(0.43, abs=1e-6)
    assert not m.done  # the defense's foul does not decide our reward
    # exactly at 0.5 m from the body is legal
    pose = base_pose()
    pose[7, :2] = SPOT + [RULES.defender_ball_distance + ROBOT.radius + 1e-6, 0]
    m = RuleMonitor(kicker=0)
    m.update(frame(0.0, pose=pose))
    assert m.violations == []


def test_attacker_near_defense_area_at_kick():
    pose = base_pose()
    pose[1, :2] = [3.3, 0.0]  # centre 0.2 m, body 0.11 m from the 2015 area
    m = RuleMonitor(kicker=0)
    m.update(frame(0.0, pose=pose, contact=[0]))
    m.update(frame(DT, ball=SPOT + [0.06, 0], vel=(5, 0), pose=pose, contact=[0]))
    assert m.outcome == "violation"
    assert m.violations[0].kind == "attacker_defense_area" and m.violations[0].robot == 1
    # a body exactly 0.2 m out is legal
    pose[1, :2] = [3.5 - RULES.attacker_defense_area_margin - ROBOT.radius - 1e-6, 0.0]
    m = RuleMonitor(kicker=0)
    m.update(frame(0.0, pose=pose, contact=[0]))
    m.update(frame(DT, ball=SPOT + [0.06, 0], vel=(5, 0), pose=pose, contact=[0]))
    assert m.kicked and not m.done


def test_no_kick_timeout():
    m = RuleMonitor(kicker=0)
    t = 0.0
    while not m.done and t < 20:
        m.update(frame(t))
        t += DT
    assert m.outcome == "timeout" and not m.kicked
    assert m.outcome_time == pytest.approx(RULES.kick_time_limit, abs=2 * DT)


def test_no_goal_within_window_is_timeout():
    m = RuleMonitor(kicker=0)
    t = kick(m)
    k = 1
    while not m.done:  # the attack keeps trying: only the clock ends play
        m.update(frame(t + k * DT, ball=(3.0, 2.0)), attack_active=True)
        k += 1
    assert m.outcome == "timeout" and m.rule_stop
    assert m.outcome_time - m.kick_time == pytest.approx(RULES.reward_window, abs=2 * DT)


def test_a_still_ball_ends_play_once_the_attack_is_over():
    m = RuleMonitor(kicker=0)
    t = kick(m)
    for k in range(1, 4 * DEAD_BALL_FRAMES):  # still ball, attack trying: play goes on
        m.update(frame(t + k * DT, ball=(3.0, 2.0)), attack_active=True)
    assert not m.done
    t2 = t + 4 * DEAD_BALL_FRAMES * DT
    k = 0
    while not m.done:
        m.update(frame(t2 + k * DT, ball=(3.0, 2.0)), attack_active=False)
        k += 1
    assert m.outcome == "timeout" and not m.rule_stop and m.reward == 0
    assert k == DEAD_BALL_FRAMES


def test_goalie_save_and_defender_interception():
    m = RuleMonitor(kicker=0)
    t = kick(m)
    m.update(frame(t + DT, ball=(4.1, 0.0), vel=(5, 0), contact=[6]), goalie=6)
    m.update(frame(t + 2 * DT, ball=(4.0, 0.3), vel=(-2, 2)), goalie=6)
    m.update(frame(t + 3 * DT, ball=(3.9, 3.05), vel=(0, 2)), goalie=6)
    assert m.outcome == "saved"
    m = RuleMonitor(kicker=0)
    t = kick(m)
    for k in range(1, POSSESSION_FRAMES + 1):
        m.update(frame(t + k * DT, ball=(2.7, 0.6), contact=[7]))
        assert m.done == (k == POSSESSION_FRAMES)
    assert m.outcome == "intercepted"


def test_outcome_is_latched():
    m = RuleMonitor(kicker=0)
    t = kick(m)
    m.update(frame(t + DT, ball=(1.0, -3.1), vel=(0, -2)))
    assert m.outcome == "out"
    n_events = len(m.events)
    m.update(frame(t + 2 * DT, ball=(4.6, 0.0), vel=(5, 0)))  # a later "goal" changes nothing
    assert m.outcome == "out" and m.reward == 0 and len(m.events) == n_events
    r = m.result()
    assert r["outcome"] == "out" and r["reward"] == 0
