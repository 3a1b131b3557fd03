"""The threat measures of the paper's defenses: Time, Angle and Combined.

A marker defense marks the most threatening opponents first; the measure says which
those are:

* Time: pass from the free-kick spot x^b at ``PASS_SPEED`` plus shot at ``SHOT_SPEED`` to the goal
  centre, both with the two-phase ball model of fresh kicks; shorter first.
* Angle: widest open goal angle from the opponent given the goalie, interceptor and
  blockers (markers are left out so that marking an opponent does not make it look
  harmless next frame); wider first.
* Combined: opponents with an open angle wider than ``PHI_MAX`` come first, ranked by
  Time; the others follow, ranked by Angle.

Marked opponents keep their rank unless beaten by ``THREAT_TIME_HYSTERESIS`` /
``THREAT_ANGLE_HYSTERESIS``. The three are one compiled ranking (:func:`threat_order`, called
inside the role core's frame kernel), selected by ``MEASURE_CODES``.
"""

from __future__ import annotations

import math
from collections.abc import Iterable

import numpy as np

from fkmujoco.constants import FIELD_2015, ROBOT, RULES, FieldGeometry
from fkmujoco.geometry import goal_center, open_goal_angle
from fkmujoco.jit import kernel
from fkmujoco.skills.ball_model import DEFAULT_BALL_MODEL, BallModel, time_to_distance_at

PASS_SPEED = 5.0
"""m/s, the paper's pass speed for the Time threat."""
SHOT_SPEED = RULES.max_ball_speed
"""m/s, the paper's 'maximum legal shot speed' (8 m/s in 2015)."""
PHI_MAX = math.radians(5.0)
"""Combined threshold: the open angle above which a shot from a receiving position beats
the goalie. The goalie closes 3.0 deg during an 8 m/s shot from the plans' median
receiving distance, 1.91 m from the goal (:func:`~fkmujoco.game.defenses.reach.goalie_reach_angle`),
and the shot needs 1 deg (1 sigma of aim) on each side: 5 deg. Grounds in
docs/reports/defense-audit.md (physics and the plans' geometry; the paper gives no value),
with why the 10 deg it replaced made Combined mark nearly as Angle."""
THREAT_TIME_HYSTERESIS = 0.1
"""s: a newly ranked opponent must be this much quicker than a marked one to overtake it."""
THREAT_ANGLE_HYSTERESIS = math.radians(1.0)
"""rad: same for the open angle."""


def threat_time(
    opponent_xy: np.ndarray,
    ball_xy: np.ndarray,
    field: FieldGeometry = FIELD_2015,
    model: BallModel = DEFAULT_BALL_MODEL,
) -> float:
    """Pass time from ``ball_xy`` at PASS_SPEED + shot time at SHOT_SPEED (s); the paper's
    Time passes from the free-kick spot x^b, so its defenses pass the spot here."""
    o = np.asarray(opponent_xy, dtype=float)[:2]
    d_pass = float(np.hypot(*(o - np.asarray(ball_xy, dtype=float)[:2])))
    d_shot = float(np.hypot(*(goal_center(field) - o)))
    return model.time_to_distance(d_pass, PASS_SPEED) + model.time_to_distance(d_shot, SHOT_SPEED)


def threat_angle(
    opponent_xy: np.ndarray, defenders_xy: np.ndarray, field: FieldGeometry = FIELD_2015
) -> float:
    """Widest open goal angle (rad) from the opponent, defenders as obstacles."""
    return open_goal_angle(opponent_xy, defenders_xy, ROBOT.radius, field)


def rank_threats(
    measure: str,
    times: dict[int, float],
    angles: dict[int, float],
    incumbents: Iterable[int] = (),
    phi_max: float = PHI_MAX,
) -> list[int]:
    """Opponents ordered most threatening first under ``measure``.

    Incumbents (opponents marked last frame) get the hysteresis bonus.
    Ties break by robot index so the order is deterministic.
    """
    code = MEASURE_CODES.get(measure)
    if code is None:
        raise ValueError(f"unknown threat measure {measure!r}")
    inc = set(incumbents)
    ids = sorted(times)
    order = threat_order(
        np.array([times[i] for i in ids], dtype=float),
        np.array([0.0 if code == 0 else angles[i] for i in ids], dtype=float),
        np.array([i in inc for i in ids], dtype=np.bool_),
        code,
        phi_max,
    )
    return [ids[k] for k in order.tolist()]


MEASURE_CODES = {"time": 0, "angle": 1, "combined": 2}
"""Threat measure -> its code in the compiled ranking (:func:`threat_order`)."""


@kernel
def threat_order(
    times: np.ndarray, angles: np.ndarray, incumbent: np.ndarray, measure: int, phi_max: float
) -> np.ndarray:
    """Positions of the opponents (given in robot order), most threatening first.

    ``measure`` 0 = time, 1 = angle, 2 = combined (wide angles by time, then the
    rest by angle). A stable insertion sort: equal keys keep robot order, so ties
    break by robot index. Compiled so that the per-frame marking is one call.
    """
    n = times.shape[0]
    group = np.zeros(n, dtype=np.int64)
    key = np.empty(n)
    for i in range(n):
        t = times[i] - THREAT_TIME_HYSTERESIS if incumbent[i] else times[i]
        a = angles[i] + THREAT_ANGLE_HYSTERESIS if incumbent[i] else angles[i]
        if measure == 0 or (measure == 2 and a > phi_max):
            key[i] = t
        else:
            key[i] = -a
            group[i] = 1 if measure == 2 else 0
    order = np.empty(n, dtype=np.int64)  # np.arange would compile its own overload
    for i in range(n):
        order[i] = i
    for i in range(1, n):
        j = i
        while j > 0:
            p, q = order[j - 1], order[j]
            if group[p] > group[q] or (group[p] == group[q] and key[p] > key[q]):
                order[j - 1], order[j] = q, p
                j -= 1
            else:
                break
    return order


@kernel
def threat_times(
    xy: np.ndarray, opponents: np.ndarray, bx: float, by: float, gx: float, tp: tuple, ts: tuple
) -> np.ndarray:
    """:func:`threat_time` of each opponent (goal centre (gx, 0)), inside :func:`_frame`."""
    out = np.empty(opponents.shape[0])
    for k in range(opponents.shape[0]):
        x, y = xy[opponents[k], 0], xy[opponents[k], 1]
        out[k] = time_to_distance_at(math.hypot(x - bx, y - by), tp) + time_to_distance_at(
            math.hypot(gx - x, y), ts
        )
    return out
