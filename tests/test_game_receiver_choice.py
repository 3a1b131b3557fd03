"""Receiver choice: open beats marked, legal points, receivable pass speed."""

import time

import numpy as np
import pytest

from fkmujoco.game.receiver_choice import (
    PASS_ARRIVE_SPEED,
    RECEIVE_RADIUS,
    candidate_points,
    choose_receiver,
)
from fkmujoco.geometry import distance_to_defense_area
from fkmujoco.skills.ball_model import DEFAULT_BALL_MODEL as M
from fkmujoco.state import Snapshot

BALL = np.array([2.0, 1.0])


def scene(marked_first: bool) -> tuple[Snapshot, list[int], np.ndarray]:
    pose = np.zeros((12, 3))
    a, b = np.array([3.0, 1.6]), np.array([3.0, 0.4])  # mirror images about y = 1
    pose[:6, :2] = [BALL - [0.11, 0], a, b, [0.0, 2.5], [0.0, -2.5], [-4.2, 0.0]]
    marked = a if marked_first else b
    pose[6:, :2] = [
        [4.2, 0.0],  # goalie
        marked + [0.25, 0.0],  # goal-side marker on one receiver
        marked + [-0.3, 0.1],  # and one in its lane
        [-2.0, 2.5],
        [-2.5, 2.5],
        [-3.0, 2.5],
    ]
    s = Snapshot(0.0, pose, np.zeros((12, 3)), np.array([*BALL, 0.0215]), np.zeros(3))
    return s, [1, 2], np.array([a, b])


@pytest.mark.parametrize("marked_first", [True, False])
def test_prefers_the_open_receiver(marked_first):
    s, receivers, targets = scene(marked_first)
    c = choose_receiver(s, receivers, targets)
    assert c is not None
    assert c.robot == (2 if marked_first else 1)
    assert np.hypot(*(c.point - targets[c.receiver])) <= RECEIVE_RADIUS + 1e-9
    assert 0.0 < c.score < 1.0
    # the ball arrives receivable at the chosen point
    d = float(np.hypot(*(c.point - BALL)))
    assert M.speed_at_distance(d, c.pass_speed) == pytest.approx(PASS_ARRIVE_SPEED, abs=1e-6)


def test_candidates_are_legal():
    pts = candidate_points([3.55, 0.0], BALL)  # a target hugging the defense area
    assert len(pts) > 0
    for p in pts:
        assert distance_to_defense_area(p) > 0.1
    assert len(candidate_points([2.1, 1.0], BALL)) < 19  # points near the ball dropped


def test_fast_enough_for_every_frame():
    s, receivers, targets = scene(True)
    s.robot_pose[3, :2], s.robot_pose[4, :2] = [3.2, -1.0], [2.5, 2.2]
    t0 = time.perf_counter()
    for _ in range(10):
        choose_receiver(s, [1, 2, 3, 4], np.vstack([targets, [[3.2, -1.0], [2.5, 2.2]]]))
    assert (time.perf_counter() - t0) / 10 < 0.05


def test_hysteresis_keeps_the_receiver_lined_up_for():
    """A slightly better pass elsewhere does not flip the choice (CHOICE_MARGIN); a clearly
    better one does; without ``prefer`` the plain best is chosen."""
    s, receivers, targets = scene(marked_first=False)  # robot 1 open, robot 2 marked
    best = choose_receiver(s, receivers, targets)
    other = choose_receiver(s, [2], targets[1:])
    assert best is not None and other is not None and best.robot == 1
    gap = best.score - other.score
    assert gap > 0
    kept = choose_receiver(s, receivers, targets, prefer=2, margin=gap + 1e-6)
    assert kept is not None and kept.robot == 2 and kept.score == other.score
    switched = choose_receiver(s, receivers, targets, prefer=2, margin=gap - 1e-6)
    assert switched is not None and switched.robot == 1
    assert choose_receiver(s, receivers, targets, prefer=1, margin=0.5).robot == 1


def test_runner_up_is_the_best_other_receivers_score():
    """``runner_up`` is how close the argmax was: the other receiver's own best score,
    also when hysteresis keeps the worse one; -inf with a single receiver."""
    s, receivers, targets = scene(marked_first=False)  # robot 1 open, robot 2 marked
    best = choose_receiver(s, receivers, targets)
    one = choose_receiver(s, [1], targets[:1])
    other = choose_receiver(s, [2], targets[1:])
    assert best.runner_up == other.score < best.score
    assert one.runner_up == other.runner_up == -np.inf
    kept = choose_receiver(s, receivers, targets, prefer=2, margin=1.0)
    assert kept.robot == 2 and kept.runner_up == best.score > kept.score
