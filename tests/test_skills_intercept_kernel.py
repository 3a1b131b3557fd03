"""The fused rolling-ball intercept against the path arrays it replaced, bit for bit.

:func:`fkmujoco.skills.intercept.intercept` walks a rolling ball's path in one compiled
pass (``_rolling_intercept``); the reference builds the samples with ``_rolling_path``
and scans them with ``_first_reached``, as every intercept did before. Random robots and
balls cover hits, misses, balls leaving the field, balls at the edge and delays.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from fkmujoco.constants import BALL, FIELD_2015, FIELD_DIV_B
from fkmujoco.skills import intercept as icp
from fkmujoco.skills.ball_model import DEFAULT_BALL_MODEL, STOPPED_SPEED


def _reference(r, rv, b, bv, delay, field, horizon) -> tuple:
    """The intercept from the path arrays (the code before the fused kernel)."""
    rx, ry, rvx, rvy = *r, *rv
    bx, by, vx, vy = *b, *bv
    speed = math.hypot(vx, vy)
    hx, hy = field.half_length + BALL.radius, field.half_width + BALL.radius
    model = DEFAULT_BALL_MODEL
    setup = icp._path_setup(bx, by, vx, vy, speed, model, False, None, horizon)
    assert setup[4]  # an observed ball only rolls
    times, px, py = icp._sampled_path(bx, by, speed, model, False, None, setup, hx, hy)
    args = (icp.ROBOT_MAX_SPEED, icp.ROBOT_MAX_ACCEL, icp.BALL_REACH, delay)
    i, t_r = icp._first_reached(rx, ry, rvx, rvy, px, py, times, *args)
    if i >= 0:
        return px[i], py[i], float(times[i]), True, float(times[i])
    if len(times) == 1:
        return px[0], py[0], t_r, True, 0.0
    return px[-1], py[-1], t_r, False, float(times[-1])


@pytest.mark.parametrize("seed", range(20))
def test_rolling_intercept_matches_the_path_arrays(seed):
    rng = np.random.default_rng(seed)
    field = FIELD_DIV_B if seed % 4 == 3 else FIELD_2015
    for _ in range(200):
        b = (rng.uniform(-1, 1) * field.half_length, rng.uniform(-1, 1) * field.half_width)
        speed = rng.choice([rng.uniform(STOPPED_SPEED, 0.05), rng.uniform(0.05, 6.5)])
        a = rng.uniform(-math.pi, math.pi)
        bv = (speed * math.cos(a), speed * math.sin(a))
        r = (rng.uniform(-5, 5), rng.uniform(-3.5, 3.5))
        if rng.random() < 0.2:
            r = b  # at the ball
        rv = tuple(rng.uniform(-3, 3, 2))
        delay = float(rng.choice([0.0, 0.1]))
        horizon = float(rng.choice([icp.INTERCEPT_HORIZON, 0.5]))
        it = icp.intercept(r, rv, b, bv, delay=delay, field=field, horizon=horizon)
        ref = _reference(r, rv, b, bv, delay, field, horizon)
        got = (it.point[0], it.point[1], it.t, it.feasible, it.ball_time)
        assert np.array(got, dtype=float).tobytes() == np.array(ref, dtype=float).tobytes()
