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
