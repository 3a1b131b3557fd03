"""The role core's compiled frame against its readable reference, bit for bit.

Inputs are the ones the defenses really pass: every call of ``roles._frame`` made by
the Time, Angle and Combined defenses over random walks of the robots and the ball
(so that last frame's roles, marks and blockers feed the hysteresis) is replayed
through :func:`fkmujoco.game.defenses.reference.role_frame_reference`; and the whole
compiled frame (``roles._decide``, what ``decide`` runs) against ``decide_reference``,
the same decision in Python.
"""

from __future__ import annotations

import numpy as np
import pytest

from fkmujoco.constants import N_ROBOTS
from fkmujoco.game.defenses import make_defense, roles
from fkmujoco.game.defenses.reference import rank_reference, role_frame_reference, unpack_frame
from fkmujoco.game.defenses.threats import threat_order
from fkmujoco.state import Snapshot


def _walk(rng: np.random.Generator, frames: int):
    pose = np.c_[
        rng.uniform(-4.0, 4.0, N_ROBOTS), rng.uniform(-2.8, 2.8, N_ROBOTS), np.zeros(N_ROBOTS)
    ]
    pose[6:, 0] = rng.uniform(1.0, 4.2, 6)  # the defenders near their goal
    ball = np.array([rng.uniform(1.0, 3.2), rng.uniform(-2.0, 2.0), 0.0215])  # some central
    for k in range(frames):
        pose[:, :2] += rng.normal(0.0, 0.05, (N_ROBOTS, 2))
        np.clip(pose[:, 0], -4.4, 4.4, out=pose[:, 0])
        np.clip(pose[:, 1], -2.9, 2.9, out=pose[:, 1])
        kicked = k >= frames // 2
        if kicked:
            ball[:2] += rng.normal(0.0, 0.08, 2)
        yield (
            Snapshot(k / 60, pose.copy(), np.zeros((N_ROBOTS, 3)), ball.copy(), np.zeros(3)),
            kicked,
        )


@pytest.mark.parametrize("name", ["time", "angle", "combined", "combined-shotblock"])
def test_frame_kernel_matches_its_reference(name, monkeypatch):
    calls = []
    kernel = roles._frame

    def recording(*args):
        out = kernel(*args)
        calls.append((args, out))
        return out

    monkeypatch.setattr(roles, "_frame", recording)
    rng = np.random.default_rng({"time": 1, "angle": 2, "combined": 3}.get(name, 4))
    for _ in range(6):
        d = make_defense(name)
        for snap, kicked in _walk(rng, 40):
            d.decide_reference(snap, kicked)  # calls _frame from Python
    assert len(calls) == 240
    kept_roles = two_blockers = 0
    for args, (ints, floats, n_blockers, k) in calls:
        got = unpack_frame(ints, floats, n_blockers, k, len(args[8]))
        want = role_frame_reference(*args)
        assert got == want
        kept_roles += list(args[1]) == got.robots
        two_blockers += got.n_blockers == 2
    assert kept_roles > 100 and two_blockers > 0  # the hysteresis and both blocker cases ran


def test_rank_kernel_matches_its_reference():
    rng = np.random.default_rng(7)
    for _ in range(500):
        n = int(rng.integers(0, 7))
        times = rng.choice([0.5, 1.0, 1.5], n) if rng.random() < 0.3 else rng.uniform(0.3, 3.0, n)
        angles = rng.uniform(0.0, 0.5, n)
        inc = rng.random(n) < 0.3
        for measure in (0, 1, 2):
            got = threat_order(times, angles, inc, measure, 0.17).tolist()
            assert got == rank_reference(
                times.tolist(), angles.tolist(), inc.tolist(), measure, 0.17
            )


def _moving_walk(rng: np.random.Generator, frames: int):
    """:func:`_walk` with moving robots and, after the kick, a moving ball: passes,
    and shots at the goal (the goalie's shot line and the interceptor's intercept)."""
    for k, (snap, kicked) in enumerate(_walk(rng, frames)):
        snap.robot_vel[:, :2] = rng.normal(0.0, 1.0, (N_ROBOTS, 2))
        if kicked and k % 3:
            aim = np.array([4.5, rng.uniform(-0.6, 0.6)]) if k % 3 == 1 else rng.normal(0, 2, 2)
            d = aim - snap.ball_pos[:2]
            snap.ball_vel[:2] = d / np.hypot(*d) * rng.uniform(0.5, 7.0)
        yield snap, kicked


@pytest.mark.parametrize("name", ["time", "angle", "combined", "time-shotblock"])
def test_decide_kernel_matches_decide_reference(name):
    """Two defenses of the same kind fed the same frames, one deciding in one compiled
    call, the other in Python: the same decisions, bit for bit, frame after frame."""
    rng = np.random.default_rng({"time": 11, "angle": 12, "combined": 13}.get(name, 14))
    shots = 0
    for _ in range(6):
        fast, ref = make_defense(name), make_defense(name)
        for snap, kicked in _moving_walk(rng, 40):
            a = fast.decide(snap, kicked)
            b = ref.decide_reference(snap, kicked)
            for field in ("robots", "role_codes", "target_rows", "touch", "ranks", "marks"):
                assert np.array_equal(getattr(a, field), getattr(b, field)), field
            assert a.kicker == b.kicker
            assert (a.threats, a.threat_time, a.threat_angle) == (
                b.threats, b.threat_time, b.threat_angle,
            )  # fmt: skip
            shots += kicked and snap.ball_vel[0] > 0.5
    assert shots > 30
