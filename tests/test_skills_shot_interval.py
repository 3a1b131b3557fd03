"""Shoot's compiled interval choice gives exactly what the open-goal query and its Python did.

``_shot_interval`` replaced ``open_goal_intervals`` (kernel, filter, widest-first stable
sort) plus the held-interval rule in ``Shoot.aim_point``; episodes replay bit for bit, so
the two must agree to the last bit, ties included (two equal gaps beside a centred goalie
is the case the held rule exists for).
"""

from __future__ import annotations

import math

import numpy as np

from fkmujoco.constants import BALL, FIELD_2015, ROBOT
from fkmujoco.geometry import open_goal_intervals
from fkmujoco.skills.ball_handling import SHOT_KEEP_FRACTION, _shot_interval


def reference(ball: tuple[float, float], obs: np.ndarray, held_y: float):
    """The former ``Shoot.aim_point`` on floats: (found, middle, angle)."""
    iv = open_goal_intervals(ball, obs, ROBOT.radius, FIELD_2015, 1, BALL.radius)
    if not iv:
        return False, 0.0, 0.0
    gx = FIELD_2015.half_length
    lo, hi = iv[0]
    held = [ab for ab in iv if ab[0] <= held_y <= ab[1]]
    if held and held[0][1] - held[0][0] >= SHOT_KEEP_FRACTION * (hi - lo):
        lo, hi = held[0]
    a = math.atan2(lo - ball[1], gx - ball[0])
    b = math.atan2(hi - ball[1], gx - ball[0])
    return True, 0.5 * (lo + hi), abs(b - a)


def compiled(ball: tuple[float, float], obs: np.ndarray, held_y: float):
    f = FIELD_2015
    got = _shot_interval(
        ball[0], ball[1], obs, ROBOT.radius + BALL.radius, f.half_length,
        f.goal_width / 2 - BALL.radius, held_y, SHOT_KEEP_FRACTION,
    )  # fmt: skip
    return bool(got[0]), float(got[1]), float(got[2])


def test_random_scenes_agree_bit_for_bit():
    rng = np.random.default_rng(7)
    pose = np.zeros((12, 3))
    for _ in range(3000):
        pose[6:12, 0] = rng.uniform(2.5, 4.6, 6)
        pose[6:12, 1] = rng.uniform(-1.0, 1.0, 6)
        ball = (float(rng.uniform(0.0, 4.0)), float(rng.uniform(-2.5, 2.5)))
        obs = pose[6:12, :2]  # a strided view, as Shoot passes it
        for held_y in (0.0, float(rng.uniform(-0.35, 0.35)), math.nan):
            assert compiled(ball, obs, held_y) == reference(ball, obs, held_y)


def test_equal_gaps_beside_a_centred_goalie():
    """Mirror-symmetric scenes: the two widest gaps are equal; the leftmost wins unless
    the aim so far is in the other."""
    pose = np.zeros((12, 3))
    pose[6:12, :2] = [[4.4, 0.0], [-3.0, 2.0], [-3.0, -2.0], [-2.0, 2.0], [-2.0, -2.0], [0, 3]]
    obs = pose[6:12, :2]
    for x in (1.0, 2.5, 3.5):
        for held_y in (-0.2, 0.0, 0.2, 0.5):
            assert compiled((x, 0.0), obs, held_y) == reference((x, 0.0), obs, held_y)
    # no open goal: the ball inside a shadow
    assert compiled((4.35, 0.0), obs, 0.0) == reference((4.35, 0.0), obs, 0.0) == (False, 0, 0)
