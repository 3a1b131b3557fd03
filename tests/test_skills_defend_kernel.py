"""The compiled goalie and interceptor targets against the Python they twin, bit for bit.

``skills.defend_kernel`` and ``intercept.intercept_rolling`` replace, inside the role
defenses' one compiled call per frame, Python that uses Python's own ``math.hypot``:
they use :func:`fkmujoco.geometry.py_hypot`, which must be that function exactly
(libm's hypot, numba's ``math.hypot``, differs in ~0.3 % of cases), and every target
must come out the same to the last bit on balls at rest, rolling, passed and shot.
"""

from __future__ import annotations

import math

import numba
import numpy as np
import pytest

from fkmujoco.constants import FIELD_2015, FIELD_DIV_B
from fkmujoco.geometry import py_hypot
from fkmujoco.skills import defend
from fkmujoco.skills import defend_kernel as dk
from fkmujoco.skills.intercept import (
    _reach_time_py,
    _reach_time_xy,
    intercept,
    intercept_limits,
    intercept_rolling,
)


@numba.njit
def _hypots(a, b, out):
    for i in range(a.shape[0]):
        out[i] = py_hypot(a[i], b[i])


@numba.njit
def _libm_hypots(a, b, out):
    for i in range(a.shape[0]):
        out[i] = math.hypot(a[i], b[i])


def test_py_hypot_is_pythons_hypot():
    rng = np.random.default_rng(21)
    n = 200_000
    sign = rng.choice([-1.0, 1.0], n)
    cases = [
        (rng.normal(0, 3, n), rng.normal(0, 3, n)),  # field distances
        (rng.uniform(-10, 10, n), rng.uniform(-1e-3, 1e-3, n)),  # very unequal
        (np.exp(rng.uniform(-745, 709, n)) * sign, np.exp(rng.uniform(-745, 709, n))),
        (rng.normal(0, 1e-310, n), rng.normal(0, 1e-308, n)),  # subnormal
        (rng.integers(-1000, 1000, n) * 1e-3, rng.integers(-1000, 1000, n) * 1e-3),
    ]
    special = [0.0, -0.0, math.inf, -math.inf, math.nan, 5e-324, 1.7976931348623157e308]
    grid = [(x, y) for x in special for y in special]
    cases.append((np.array([x for x, _ in grid]), np.array([y for _, y in grid])))
    libm_differs = 0
    for a, b in cases:
        got, libm = np.empty(len(a)), np.empty(len(a))
        _hypots(a, b, got)
        _libm_hypots(a, b, libm)
        want = np.array([math.hypot(x, y) for x, y in zip(a.tolist(), b.tolist(), strict=True)])
        same = (got == want) | (np.isnan(got) & np.isnan(want))
        assert same.all(), (a[~same][:3], b[~same][:3])
        libm_differs += int((libm != want).sum())
    assert libm_differs > 100  # the test could tell libm's hypot from Python's


def _scenes(rng: np.random.Generator, n: int):
    """Balls at rest, barely moving, rolling anywhere and shot at the goal; a robot
    anywhere (moving), a goalie near its goal."""
    for k in range(n):
        bx, by = rng.uniform(-4.6, 4.6), rng.uniform(-3.1, 3.1)
        kind = k % 5
        speed = (0.0, 1e-4, rng.uniform(0.0, 8.0), rng.uniform(0.3, 8.0), 0.5)[kind]
        if kind in (3, 4):  # at the goal
            aim = np.array([4.5, rng.uniform(-0.7, 0.7)]) - (bx, by)
            angle = math.atan2(aim[1], aim[0])
        else:
            angle = rng.uniform(-math.pi, math.pi)
        yield (
            (bx, by, speed * math.cos(angle), speed * math.sin(angle)),
            (rng.uniform(-4.4, 4.4), rng.uniform(-3.0, 3.0), *rng.normal(0.0, 1.5, 2)),
            (rng.uniform(3.6, 4.5), rng.uniform(-0.6, 0.6), *rng.normal(0.0, 1.0, 2)),
        )


@pytest.mark.parametrize("field", [FIELD_2015, FIELD_DIV_B], ids=["2015", "div_b"])
def test_targets_match_the_python_bit_for_bit(field):
    goalie, model, limits, legal = defend.defender_params(field)
    ball_model = defend.DEFAULT_BALL_MODEL
    rng = np.random.default_rng(22)
    shots = feasible = 0
    for (bx, by, bvx, bvy), (rx, ry, rvx, rvy), (gx, gy, gvx, gvy) in _scenes(rng, 20_000):
        got = dk.goalie_target(bx, by, bvx, bvy, gx, gy, gvx, gvy, goalie, model, limits)
        want = defend.goalie_target_xy(bx, by, bvx, bvy, gx, gy, gvx, gvy, field, 1, ball_model)
        assert got == want
        cross = defend._shot_xy(bx, by, bvx, bvy, field, 1, ball_model)
        assert dk.shot_crossing(bx, by, bvx, bvy, goalie, model) == (
            (False, 0.0, 0.0) if cross is None else (True, *cross)
        )
        shots += cross is not None
        it = intercept((rx, ry), (rvx, rvy), (bx, by), (bvx, bvy), model=ball_model, field=field)
        got = intercept_rolling(rx, ry, rvx, rvy, bx, by, bvx, bvy, model, limits)
        assert got == (float(it.point[0]), float(it.point[1]), it.t, it.feasible, it.ball_time)
        feasible += it.feasible
        want = defend.interceptor_target(
            np.array([rx, ry]), np.array([rvx, rvy]), np.array([bx, by]), np.array([bvx, bvy]),
            True, field,
        )  # fmt: skip
        got = dk.interceptor_target(rx, ry, rvx, rvy, bx, by, bvx, bvy, model, limits, legal)
        assert list(got) == want.tolist()
        assert dk.interceptor_wait(bx, by, goalie, legal) == defend.interceptor_wait_xy(
            bx, by, field
        )
        assert dk.face_xy(rx, ry, bx, by) == defend._face_xy(rx, ry, bx, by)
        v_max, a_max, reach = limits[:3]
        assert _reach_time_py(rx, ry, rvx, rvy, bx, by, v_max, a_max, reach) == _reach_time_xy(
            rx, ry, rvx, rvy, bx, by, v_max, a_max, reach
        )
    assert shots > 2_000 and 1_000 < feasible < 19_000  # every branch ran


def test_limits_follow_their_arguments():
    lim = intercept_limits(2.0, 4.0, reach=0.2, horizon=3.0, delay=0.1, field=FIELD_DIV_B)
    assert lim[:5] == (2.0, 4.0, 0.2, 3.0, 0.1)
    assert lim[5] > FIELD_DIV_B.half_length and lim[6] > FIELD_DIV_B.half_width
