"""The goalie's and the interceptor's targets, compiled.

Twins of :func:`fkmujoco.skills.defend.goalie_target_xy`,
:func:`~fkmujoco.skills.defend.interceptor_wait_xy` and
:func:`~fkmujoco.skills.defend.interceptor_target`, for the role defenses' one compiled
call per frame: the same expressions in the same order, Python's hypot
(:func:`~fkmujoco.geometry.py_hypot`) where the Python uses it, and the defenders'
intercept (:func:`~fkmujoco.skills.intercept.intercept_rolling`), so that they give the
Python's answers bit for bit (tests/test_skills_defend_kernel.py). The Python functions
stay the readable statement and the reference; a behaviour change is made in both.

Every number comes in as an argument, built on the Python side by
:func:`fkmujoco.skills.defend.defender_params`: ``goalie`` (goal x, field half extents
less FIELD_MARGIN, GOALIE_RADIUS, GOALIE_MIN_DEPTH, SHOT_MIN_SPEED, the shot's half
width at the goal line), ``model`` (slide and roll decelerations), ``limits``
(:func:`~fkmujoco.skills.intercept.intercept_limits`) and ``legal``
(:func:`~fkmujoco.skills.defend._legal_params`). Side is +1 (the goal at +x).
"""

from __future__ import annotations

import math

from fkmujoco.geometry import py_hypot
from fkmujoco.jit import kernel
from fkmujoco.skills.defend import legalize_k
from fkmujoco.skills.intercept import intercept_rolling


@kernel
def face_xy(x: float, y: float, lx: float, ly: float) -> float:
    """``defend._face_xy``: the heading from (x, y) to (lx, ly), 0 when on it."""
    dx, dy = lx - x, ly - y
    return math.atan2(dy, dx) if py_hypot(dx, dy) > 1e-9 else 0.0


@kernel
def shot_crossing(
    bx: float, by: float, vx: float, vy: float, goalie: tuple, model: tuple
) -> tuple[bool, float, float]:
    """``defend._shot_xy`` with side +1: (whether the ball is a shot, where it crosses
    the goal line); the rolling-only stopping distance of ``BallModel``."""
    gx, _, _, _, _, min_speed, half_mouth = goalie
    slide_decel, roll_decel = model
    speed = py_hypot(vx, vy)
    if speed < min_speed or vx <= 1e-6:
        return False, 0.0, 0.0
    t = (gx - bx) / vx
    y = by + vy * t
    if abs(y) > half_mouth:
        return False, 0.0, 0.0
    dist = speed * t
    v0 = max(speed, 0.0)  # BallModel.stopping_distance(speed, fresh=False)
    vs = v0
    d1 = (v0 * v0 - vs * vs) / (2.0 * slide_decel)
    if d1 + vs * vs / (2.0 * roll_decel) < dist:
        return False, 0.0, 0.0
    return True, gx, y


@kernel
def goalie_target(
    bx: float,
    by: float,
    bvx: float,
    bvy: float,
    gx_: float,
    gy_: float,
    gvx: float,
    gvy: float,
    goalie: tuple,
    model: tuple,
    limits: tuple,
) -> tuple[float, float, float]:
    """``defend.goalie_target_xy`` with side +1: on the arc facing the ball, or on the
    shot line during a shot."""
    gx, hx, hy, radius, min_depth, _, _ = goalie
    shot, cx, cy = shot_crossing(bx, by, bvx, bvy, goalie, model)
    if shot:
        ix, iy, _, feasible, _ = intercept_rolling(
            gx_, gy_, gvx, gvy, bx, by, bvx, bvy, model, limits
        )
        front = gx - ix >= min_depth
        if feasible and front:
            px, py = ix, iy
        else:
            ux, uy = cx - bx, cy - by
            m = max(py_hypot(ux, uy), 1e-9)
            ux, uy = ux / m, uy / m
            s = (gx_ - bx) * ux + (gy_ - by) * uy
            px, py = bx + ux * s, by + uy * s
    else:
        dx, dy = bx - gx, by - 0.0
        n = py_hypot(dx, dy)
        if n > 1e-9:
            ux, uy = dx / n, dy / n
        else:
            ux, uy = -1.0, 0.0
        r = min(radius, n)
        px, py = gx + ux * r, 0.0 + uy * r
    px = gx - max(gx - px, min_depth)
    px, py = min(max(px, -hx), hx), min(max(py, -hy), hy)
    return px, py, face_xy(px, py, bx, by)


@kernel
def interceptor_wait(bx: float, by: float, goalie: tuple, legal: tuple) -> tuple:
    """``defend.interceptor_wait_xy`` with side +1: on the ball -> goal-centre line,
    just outside the legal distance (``legal[1]``)."""
    gx = goalie[0]
    ux, uy = gx - bx, 0.0 - by
    m = max(py_hypot(ux, uy), 1e-9)
    ux, uy = ux / m, uy / m
    r = legal[1]
    x, y = legalize_k(bx + ux * r, by + uy * r, bx, by, False, False, 1, legal)
    return x, y, face_xy(x, y, bx, by)


@kernel
def interceptor_target(
    rx: float,
    ry: float,
    rvx: float,
    rvy: float,
    bx: float,
    by: float,
    bvx: float,
    bvy: float,
    model: tuple,
    limits: tuple,
    legal: tuple,
) -> tuple[float, float, float]:
    """``defend.interceptor_target`` after the kick, side +1: the intercept point of
    the ball's path, made legal."""
    ix, iy, _, _, _ = intercept_rolling(rx, ry, rvx, rvy, bx, by, bvx, bvy, model, limits)
    x, y = legalize_k(ix, iy, bx, by, True, False, 1, legal)
    return x, y, face_xy(x, y, bx, by)
