"""The one builder of episode traces (``EpisodeTrace.build`` / ``from_frames``), which the
game, the Gymnasium environment and the synthetic recording all use."""

from __future__ import annotations

import numpy as np
import pytest

from fkmujoco.constants import N_ROBOTS
from fkmujoco.state import EpisodeTrace, Event, Snapshot


def _snapshots(n: int, rng: np.random.Generator) -> list[Snapshot]:
    return [
        Snapshot(
            k / 60,
            rng.normal(size=(N_ROBOTS, 3)),
            rng.normal(size=(N_ROBOTS, 3)),
            rng.normal(size=3),
            rng.normal(size=3),
        )  # fmt: skip
        for k in range(n)
    ]


def test_frames_stack_in_order_and_events_sort_stably():
    snaps = _snapshots(5, np.random.default_rng(0))
    frames = [(s.t, s.robot_pose, s.robot_vel, s.ball_pos, s.ball_vel) for s in snaps]
    events = [Event(0.05, "pass", "b"), Event(0.01, "kick", "a"), Event(0.05, "touch", "c")]
    roles = [{6: "goalie"}] * 5
    tr = EpisodeTrace.from_frames(frames, roles=roles, events=events, info={"plan": "x"})
    assert np.array_equal(tr.t, [s.t for s in snaps])
    assert np.array_equal(tr.robot_pose, np.stack([s.robot_pose for s in snaps]))
    assert np.array_equal(tr.ball_vel, np.stack([s.ball_vel for s in snaps]))
    assert [e.text for e in tr.events] == ["a", "b", "c"]  # same-time events keep order
    assert tr.roles == roles and tr.info == {"plan": "x"} and tr.plan_points == {}


def test_inconsistent_parts_are_refused():
    snaps = _snapshots(3, np.random.default_rng(1))
    frames = [(s.t, s.robot_pose, s.robot_vel, s.ball_pos, s.ball_vel) for s in snaps]
    with pytest.raises(ValueError, match="role frames"):
        EpisodeTrace.from_frames(frames, roles=[{}])
    with pytest.raises(ValueError, match="ball_pos"):
        EpisodeTrace.build(np.zeros(3), np.zeros((3, 12, 3)), np.zeros((3, 12, 3)),
                           np.zeros((3, 2)), np.zeros((3, 3)))  # fmt: skip
    with pytest.raises(ValueError, match="at least one frame"):
        EpisodeTrace.from_frames([])
