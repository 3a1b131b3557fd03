"""The compiled lane margins of the pass choice against the numpy reference, bit for bit.

The identity replays reach only the lanes their episodes happen to score; here random
scenes also cover defenders at the ball's path, braking and full-speed defenders, points
the ball never reaches and a tiny field (many illegal points).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from fkmujoco.game import receiver_choice as rc
from fkmujoco.game import receiver_kernel
from fkmujoco.skills.ball_model import DEFAULT_BALL_MODEL, BallModel
from fkmujoco.skills.intercept import BALL_REACH, ROBOT_MAX_ACCEL, ROBOT_MAX_SPEED, reach_times_grid


def _inputs(rng: np.random.Generator, model: BallModel, n: int, n_def: int) -> tuple:
    bx, by = rng.uniform(-4, 4), rng.uniform(-3, 3)
    px = bx + rng.uniform(-5, 5, n)
    py = by + rng.uniform(-4, 4, n)
    dx, dy = px - bx, py - by
    dist = np.hypot(dx, dy)
    safe = np.maximum(dist, 1e-9)
    ux, uy = dx / safe, dy / safe
    speed = model.kick_speeds_for(dist, rc.PASS_ARRIVE_SPEED, rng.choice([rc.MAX_PASS_SPEED, 3.0]))
    t_arr = model.times_to_distance(dist, speed)
    finite = np.isfinite(t_arr)
    # defenders anywhere, some on the path (inside reach), some at full speed
    defs = np.column_stack([rng.uniform(-4.5, 4.5, n_def), rng.uniform(-3, 3, n_def)])
    on = rng.random(n_def) < 0.3
    j = rng.integers(0, n, n_def)
    f = rng.uniform(0, 1, n_def)
    defs[on, 0] = bx + f[on] * dx[j[on]]
    defs[on, 1] = by + f[on] * dy[j[on]]
    defs[0] = (bx, by)  # one exactly at the ball: dist 0 at t = 0
    dvel = rng.uniform(-3, 3, (n_def, 2))
    fast = rng.random(n_def) < 0.3
    dvel[fast] *= ROBOT_MAX_SPEED / np.hypot(dvel[fast, 0], dvel[fast, 1])[:, None]
    if rng.random() < 0.3:
        dvel[:] = 0.0
    return bx, by, ux, uy, dist, speed, t_arr, finite, defs, dvel


@pytest.mark.parametrize("seed", range(40))
def test_lane_kernel_matches_reference_bit_for_bit(seed):
    rng = np.random.default_rng(seed)
    model = DEFAULT_BALL_MODEL
    if seed % 5 == 4:  # another carpet: the slide-roll switch elsewhere
        model = BallModel(slide_decel=2.0, roll_decel=0.4, switch_ratio=0.6)
    args = _inputs(rng, model, int(rng.integers(1, 80)), int(rng.integers(1, 7)))
    fast = rc._lane(*args, model, ROBOT_MAX_SPEED, ROBOT_MAX_ACCEL)
    ref = rc._lane_reference(*args, model, ROBOT_MAX_SPEED, ROBOT_MAX_ACCEL)
    assert fast.tobytes() == ref.tobytes()


def test_lane_kernel_points_without_arrival_are_inf():
    rng = np.random.default_rng(0)
    args = list(_inputs(rng, DEFAULT_BALL_MODEL, 10, 3))
    args[7] = np.zeros(10, dtype=bool)  # finite
    args[7][3] = True
    lane = rc._lane(*args, DEFAULT_BALL_MODEL, ROBOT_MAX_SPEED, ROBOT_MAX_ACCEL)
    assert math.isfinite(lane[3])
    assert np.isinf(np.delete(lane, 3)).all()


@pytest.mark.parametrize("seed", range(10))
def test_receiver_reach_times_match_the_grid_bit_for_bit(seed):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(1, 80))
    r = rng.uniform(-4, 4, (2, n))
    v = rng.uniform(-3, 3, (2, n))
    if seed % 3 == 0:
        v[:] = 0.0
    elif seed % 3 == 1:  # at full speed: the grid clips
        v *= ROBOT_MAX_SPEED / np.hypot(v[0], v[1])
    q = r + rng.uniform(-3, 3, (2, n))
    q[:, : n // 4] = r[:, : n // 4]  # some on the robot, inside reach
    args = (*r, *v, *q, ROBOT_MAX_SPEED, ROBOT_MAX_ACCEL, BALL_REACH)
    assert receiver_kernel.reach_times(*args).tobytes() == reach_times_grid(*args).tobytes()


def test_segment_argmax_is_numpys_argmax_per_segment():
    """First maximum (first NaN if any) of each segment, -1 for an empty one; ties are
    frequent here (small integers)."""
    from fkmujoco.game.receiver_kernel import segment_argmax

    rng = np.random.default_rng(0)
    for t in range(2000):
        counts = rng.integers(0, 6, rng.integers(1, 6))
        x = rng.integers(0, 4, counts.sum()).astype(float)
        if t % 5 == 0 and len(x):
            x[rng.integers(len(x))] = np.nan
        want, start = [], 0
        for c in counts:
            want.append(start + int(np.argmax(x[start : start + c])) if c else -1)
            start += c
        assert segment_argmax(x, counts).tolist() == want
