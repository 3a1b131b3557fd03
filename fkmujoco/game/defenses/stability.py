"""Role stability shared by every built-in defense: who keeps a role, who the kicker is.

A robot keeps its role while it is no more than ``ROLE_HYSTERESIS`` worse than the best
candidate (:func:`sticky_choice`, compiled: the role core calls it inside its frame kernel),
and the kicker (the yellow robot at the ball) is latched the same way
(:func:`find_kicker`).
"""

from __future__ import annotations

import math

import numpy as np

from fkmujoco.game.defenses.decision import YELLOW
from fkmujoco.geometry import py_hypot
from fkmujoco.jit import kernel

ROLE_HYSTERESIS = 0.3
"""m: an incumbent keeps its role unless another robot is this much closer (1/100 s of
flicker costs more than 0.3 m of worse coverage)."""
KICKER_RADIUS = 0.5
"""m: the yellow robot closest to the ball within this distance is the kicker."""


def find_kicker(xy: list, bx: float, by: float, current: int | None) -> int | None:
    """The yellow robot closest to the ball (x, y rows ``xy``), if within KICKER_RADIUS;
    the ``current`` kicker stays while it is within ROLE_HYSTERESIS of the closest."""
    hypot = math.hypot
    d = [hypot(xy[i][0] - bx, xy[i][1] - by) for i in YELLOW]
    i = d.index(min(d))  # first of equals, like argmin
    if d[i] > KICKER_RADIUS:
        return None
    if current is not None and d[current] <= d[i] + ROLE_HYSTERESIS:
        return current
    return YELLOW[i]


@kernel
def find_kicker_k(
    pose: np.ndarray, bx: float, by: float, current: int, radius: float, hyst: float
) -> int:
    """:func:`find_kicker` compiled, on the (12, 3) poses (yellow robots 0..5), -1 for
    None; KICKER_RADIUS and ROLE_HYSTERESIS as ``radius`` and ``hyst``. Python's hypot
    (:func:`~fkmujoco.geometry.py_hypot`), as the Python's."""
    best, d_best, d_current = 0, math.inf, math.inf
    for i in range(6):
        d = py_hypot(pose[i, 0] - bx, pose[i, 1] - by)
        if d < d_best:  # the first of equals, like list.index(min(...))
            best, d_best = i, d
        if i == current:
            d_current = d
    if d_best > radius:
        return -1
    if current >= 0 and d_current <= d_best + hyst:
        return current
    return best


@kernel
def sticky_choice(
    cost: np.ndarray,
    free: np.ndarray,
    prev_robot: np.ndarray,
    prev_role: np.ndarray,
    role: int,
    hyst: float,
) -> int:
    """The free robot (``free[k]``, robot order) of least ``cost``, unless last frame's
    holder of ``role`` is within ``hyst`` (ROLE_HYSTERESIS) of it (the first such, in
    last frame's order)."""
    best = -1
    for i in range(free.shape[0]):
        if free[i] and (best < 0 or cost[i] < cost[best]):
            best = i
    limit = cost[best] + hyst
    for k in range(prev_robot.shape[0]):
        i = prev_robot[k]
        if prev_role[k] == role and free[i] and cost[i] <= limit:
            return i
    return best
