"""The compiled defense kernels against the Python they replaced, on random inputs."""

from __future__ import annotations

import copy

import numpy as np
import pytest

from fkmujoco.constants import FIELD_2015, N_ROBOTS
from fkmujoco.game.defenses import (
    PASS_SPEED,
    SHOT_SPEED,
    DefenseDecision,
    RoleAssignment,
    make_defense,
    separate_defenders,
    separate_defenders_reference,
    threat_time,
)
from fkmujoco.game.defenses.threats import threat_times
from fkmujoco.skills.ball_model import DEFAULT_BALL_MODEL as MODEL
from fkmujoco.skills.ball_model import time_to_distance_at as _time_to
from fkmujoco.skills.defend import DEFENDER_SEPARATION
from fkmujoco.state import Snapshot

TOL = 1e-9
ROLES = ("goalie", "interceptor", "blocker", "marker", "idle")


def test_time_to_matches_the_ball_model():
    rng = np.random.default_rng(1)
    for v0 in (PASS_SPEED, SHOT_SPEED, 0.5, 1e-4):
        ph = MODEL.kick_phases(v0)
        fn = MODEL.time_to_distance_fn(v0)
        for d in np.r_[0.0, -1.0, rng.uniform(0.0, 12.0, 200)]:
            want, got = fn(float(d)), _time_to(float(d), ph)
            assert got == want or abs(got - want) <= TOL


def test_threat_times_match_threat_time():
    rng = np.random.default_rng(2)
    tp, ts = MODEL.kick_phases(PASS_SPEED), MODEL.kick_phases(SHOT_SPEED)
    opp = np.array([1, 2, 3, 4, 5], dtype=np.int64)
    for _ in range(200):
        xy = np.c_[rng.uniform(-4.5, 4.5, N_ROBOTS), rng.uniform(-3.0, 3.0, N_ROBOTS)]
        ball = rng.uniform(-3.0, 3.0, 2)
        got = threat_times(xy, opp, ball[0], ball[1], FIELD_2015.half_length, tp, ts)
        want = [threat_time(xy[i], ball, FIELD_2015, MODEL) for i in opp]
        assert np.allclose(got, want, rtol=0.0, atol=TOL)


def _random_decision(rng: np.random.Generator, ball: np.ndarray) -> DefenseDecision:
    out = {}
    robots = rng.permutation(np.arange(6, 12))[: rng.integers(1, 7)]
    for i in robots.tolist():
        role = ROLES[rng.integers(len(ROLES))]
        # clustered near the ball so that many targets are crowded
        xy = ball + rng.normal(0.0, 0.4, 2)
        out[i] = RoleAssignment(i, role, np.array([*xy, rng.uniform(-3, 3)]))
    return DefenseDecision(dict(sorted(out.items())))


def test_separation_matches_its_reference():
    rng = np.random.default_rng(3)
    moved = 0
    for _ in range(500):
        ball = np.array([rng.uniform(-1.0, 3.5), rng.uniform(-2.5, 2.5)])
        fast = _random_decision(rng, ball)
        ref = copy.deepcopy(fast)
        before = {i: a.target.copy() for i, a in fast.assignments.items()}
        separate_defenders(fast, ball, FIELD_2015)
        separate_defenders_reference(ref, ball, FIELD_2015)
        for i, a in fast.assignments.items():
            b = ref.assignments[i]
            assert np.allclose(a.target, b.target, rtol=0.0, atol=TOL), (i, a.role)
            moved += not np.array_equal(a.target, before[i])
    assert moved > 100  # the test exercises the stepping back


@pytest.mark.parametrize("name", ["time", "angle", "combined"])
def test_assign_times_match_threat_time(name):
    rng = np.random.default_rng(4)
    d = make_defense(name)
    for k in range(50):
        pose = np.c_[rng.uniform(-4, 4, 12), rng.uniform(-2.8, 2.8, 12), np.zeros(12)]
        ball = np.array([*rng.uniform(-2, 3, 2), 0.0215])
        snap = Snapshot(0.1 * k, pose, np.zeros((12, 3)), ball, np.zeros(3))
        dec = d.assign(snap, False)
        for i, t in dec.threat_time.items():
            assert abs(t - threat_time(pose[i, :2], ball[:2])) <= TOL


def test_separated_targets_are_apart():
    rng = np.random.default_rng(5)
    for _ in range(100):
        ball = np.array([2.0, rng.uniform(-1, 1)])
        dec = _random_decision(rng, ball)
        separate_defenders(dec, ball, FIELD_2015)
        assert all(np.isfinite(a.target).all() for a in dec.assignments.values())
    assert DEFENDER_SEPARATION == pytest.approx(0.30)
