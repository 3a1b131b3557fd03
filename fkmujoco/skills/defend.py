"""Where each defender should stand: pure target computations.

Every function returns a pose (x, y, yaw) in the field frame for a robot of
the team that guards the goal at ``x = side * field.half_length`` (the blue
team, ``side=+1``). Targets are made legal by :func:`legalize`: out of the
own defense area (all but the goalie), at least the free-kick distance from
the ball before the kick, and inside the field. Motion control drives to
them; these functions never look at physics.

Distances from robot to ball follow the referee convention used by
:mod:`fkmujoco.game.rules`: from the robot's edge to the ball centre, so a
robot centre must be ``RULES.defender_ball_distance + ROBOT.radius`` away.
"""

from __future__ import annotations

import math

import numpy as np

from fkmujoco.constants import BALL, FIELD_2015, ROBOT, RULES, FieldGeometry, Rules
from fkmujoco.geometry import distance_to_defense_area, goal_center, open_goal_intervals
from fkmujoco.skills.ball_model import DEFAULT_BALL_MODEL, STOPPED_SPEED, BallModel
from fkmujoco.skills.intercept import ROBOT_MAX_ACCEL, ROBOT_MAX_SPEED, intercept

BALL_DISTANCE_MARGIN = 0.05
"""m kept beyond the 0.5 m rule so tracking error does not cause a violation."""
DEFENSE_AREA_MARGIN = ROBOT.radius + 0.02
"""Robot centres (non-goalie) stay this far outside their own defense area: body + 2 cm."""
FIELD_MARGIN = ROBOT.radius
"""Targets keep the whole robot inside the field lines."""
GOALIE_RADIUS = 0.35
"""m from the goal centre: covers most of a 1 m goal against shots from 2-3 m and
stays deep inside the 1 m defense area."""
GOALIE_MIN_DEPTH = ROBOT.radius + 0.01
"""The goalie's centre stays this far in front of the goal line (not in the net)."""
BLOCKER_BALL_DISTANCE = RULES.defender_ball_distance + ROBOT.radius + 0.10
"""Centre distance of an angle blocker from the ball: 10 cm more than the minimum so it
does not jostle the interceptor standing at the minimum."""
MARK_DISTANCE = 0.30
"""Centre-to-centre gap of a marker goal-side of its opponent: a body width between."""
BLOCKER_CLEARANCE = 2 * ROBOT.radius + 0.02
"""Centre distance a blocker keeps from defenders already placed (no pile-ups)."""
BLOCKER_STEP = 0.05
"""m: a blocker that would overlap another defender steps back along its ray by this."""
BLOCKER_MAX_DISTANCE = 2.0
"""m: no further from the ball than this, however crowded the ray is."""
SHOT_GOAL_MARGIN = 0.15
"""A ball heading this far outside a post still counts as a shot (bounces, noise)."""
SHOT_MIN_SPEED = 0.5
"""m/s: a slower ball is not a shot the goalie must intercept."""


def min_ball_centre_distance(rules: Rules = RULES) -> float:
    """Closest legal centre distance of a defender to the ball before the kick, plus margin."""
    return rules.defender_ball_distance + ROBOT.radius + BALL_DISTANCE_MARGIN


def _face(p: np.ndarray, look_at: np.ndarray) -> float:
    d = np.asarray(look_at, dtype=float)[:2] - p
    return math.atan2(float(d[1]), float(d[0])) if np.hypot(*d) > 1e-9 else 0.0


def _push_out_of_defense_area(
    p: np.ndarray, field: FieldGeometry, side: int, clearance: float
) -> np.ndarray:
    """Move ``p`` along the distance gradient until it is ``clearance`` outside."""
    q = p.copy()
    for _ in range(4):
        d = distance_to_defense_area(q, field, side)
        if d >= clearance - 1e-9:
            break
        h = 1e-4
        gx = distance_to_defense_area(q + [h, 0], field, side) - distance_to_defense_area(
            q - [h, 0], field, side
        )
        gy = distance_to_defense_area(q + [0, h], field, side) - distance_to_defense_area(
            q - [0, h], field, side
        )
        g = np.array([gx, gy])
        n = float(np.hypot(*g))
        g = g / n if n > 1e-12 else np.array([-side, 0.0])
        q = q + g * (clearance - d)
    return q


def clamp_to_field(p: np.ndarray, field: FieldGeometry = FIELD_2015) -> np.ndarray:
    hx, hy = field.half_length - FIELD_MARGIN, field.half_width - FIELD_MARGIN
    return np.array([np.clip(p[0], -hx, hx), np.clip(p[1], -hy, hy)])


def legalize(
    p: np.ndarray,
    ball_xy: np.ndarray,
    kicked: bool,
    goalie: bool = False,
    field: FieldGeometry = FIELD_2015,
    side: int = 1,
    rules: Rules = RULES,
) -> np.ndarray:
    """Nearest legal point to ``p`` for a defender (see module docstring).

    Alternates the three corrections a few times: pushing away from the ball
    can push into the defense area and back. The free-kick spot is at least
    0.7 m from the defense area, so a point satisfying both exists.
    """
    q = np.asarray(p, dtype=float)[:2].copy()
    b = np.asarray(ball_xy, dtype=float)[:2]
    r_min = min_ball_centre_distance(rules)
    for _ in range(4):
        if not goalie:
            q = _push_out_of_defense_area(q, field, side, DEFENSE_AREA_MARGIN)
        if not kicked:
            d = q - b
            n = float(np.hypot(*d))
            if n < r_min:
                u = d / n if n > 1e-9 else (goal_center(field, side) - b)
                u = u / max(float(np.hypot(*u)), 1e-9)
                q = b + u * r_min
        q = clamp_to_field(q, field)
    return q


def _pose(p: np.ndarray, look_at: np.ndarray) -> np.ndarray:
    return np.array([p[0], p[1], _face(p, look_at)])


# ----------------------------------------------------------------------
# goalie
# ----------------------------------------------------------------------
def shot_on_goal(
    ball_xy: np.ndarray,
    ball_vel: np.ndarray,
    field: FieldGeometry = FIELD_2015,
    side: int = 1,
    model: BallModel = DEFAULT_BALL_MODEL,
) -> np.ndarray | None:
    """Where a moving ball will cross the goal line, if it heads into the goal.

    Returns the crossing point (x, y) or None: not moving toward the goal,
    too slow, crossing outside the posts (+ margin), or stopping short
    (rolling-only prediction, the generous one).
    """
    b = np.asarray(ball_xy, dtype=float)[:2]
    v = np.asarray(ball_vel, dtype=float)[:2]
    speed = float(np.hypot(*v))
    if speed < SHOT_MIN_SPEED or side * v[0] <= 1e-6:
        return None
    gx = side * field.half_length
    t = (gx - b[0]) / v[0]
    y = b[1] + v[1] * t
    if abs(y) > field.goal_width / 2 + SHOT_GOAL_MARGIN:
        return None
    dist = speed * t
    if model.stopping_distance(speed, fresh=False) < dist:
        return None
    return np.array([gx, y])


def goalie_target(
    ball_xy: np.ndarray,
    ball_vel: np.ndarray,
    goalie_xy: np.ndarray,
    goalie_vel: np.ndarray | None = None,
    field: FieldGeometry = FIELD_2015,
    side: int = 1,
    model: BallModel = DEFAULT_BALL_MODEL,
) -> np.ndarray:
    """Goalie pose: on its arc facing the ball, or on the shot line during a shot.

    The arc point lies on the segment goal centre -> ball, ``GOALIE_RADIUS``
    from the goal centre (never behind ``GOALIE_MIN_DEPTH``). On a shot
    (see :func:`shot_on_goal`) the goalie goes to the earliest point of the
    shot line it can reach before the ball; if none, to the point of the shot
    line nearest to it (its best chance at a deflection).
    """
    b = np.asarray(ball_xy, dtype=float)[:2]
    g = np.asarray(goalie_xy, dtype=float)[:2]
    gv = np.zeros(2) if goalie_vel is None else np.asarray(goalie_vel, dtype=float)[:2]
    c = goal_center(field, side)
    gx = c[0]
    cross = shot_on_goal(b, ball_vel, field, side, model)
    if cross is not None:
        it = intercept(g, gv, b, ball_vel, model=model, field=field)
        front = side * (gx - it.point[0]) >= GOALIE_MIN_DEPTH
        if it.feasible and front:
            p = it.point
        else:
            u = cross - b
            u = u / max(float(np.hypot(*u)), 1e-9)
            s = float(np.dot(g - b, u))
            p = b + u * s
        p = p.copy()
        p[0] = gx - side * max(side * (gx - p[0]), GOALIE_MIN_DEPTH)
        return _pose(clamp_to_field(p, field), b)
    d = b - c
    n = float(np.hypot(*d))
    u = d / n if n > 1e-9 else np.array([-side, 0.0])
    p = c + u * min(GOALIE_RADIUS, n)
    p[0] = gx - side * max(side * (gx - p[0]), GOALIE_MIN_DEPTH)
    return _pose(clamp_to_field(p, field), b)


# ----------------------------------------------------------------------
# interceptor
# ----------------------------------------------------------------------
def interceptor_wait_target(
    ball_xy: np.ndarray,
    field: FieldGeometry = FIELD_2015,
    side: int = 1,
    rules: Rules = RULES,
) -> np.ndarray:
    """Before the kick: on the ball -> goal-centre line, just outside the legal distance."""
    b = np.asarray(ball_xy, dtype=float)[:2]
    u = goal_center(field, side) - b
    u = u / max(float(np.hypot(*u)), 1e-9)
    p = b + u * min_ball_centre_distance(rules)
    return _pose(legalize(p, b, False, False, field, side, rules), b)


def interceptor_target(
    robot_xy: np.ndarray,
    robot_vel: np.ndarray,
    ball_xy: np.ndarray,
    ball_vel: np.ndarray,
    kicked: bool,
    field: FieldGeometry = FIELD_2015,
    side: int = 1,
    rules: Rules = RULES,
    model: BallModel = DEFAULT_BALL_MODEL,
    v_max: float = ROBOT_MAX_SPEED,
    a_max: float = ROBOT_MAX_ACCEL,
) -> np.ndarray:
    """After the kick: the intercept point of the ball path (out of the defense area)."""
    if not kicked:
        return interceptor_wait_target(ball_xy, field, side, rules)
    b = np.asarray(ball_xy, dtype=float)[:2]
    it = intercept(robot_xy, robot_vel, b, ball_vel, v_max, a_max, model=model, field=field)
    p = legalize(it.point, b, True, False, field, side, rules)
    return _pose(p, b)


# ----------------------------------------------------------------------
# angle blocker
# ----------------------------------------------------------------------
def blocker_target(
    ball_xy: np.ndarray,
    obstacles: np.ndarray,
    kicked: bool = False,
    avoid: np.ndarray | None = None,
    distance: float = BLOCKER_BALL_DISTANCE,
    field: FieldGeometry = FIELD_2015,
    side: int = 1,
    rules: Rules = RULES,
) -> tuple[np.ndarray, float]:
    """Block the widest open goal interval seen from the ball.

    ``obstacles`` are the defenders already placed (their targets) that cast
    a shadow; ``avoid`` (default: the obstacles) are the spots the blocker
    must not overlap, which may include robots that will leave (the
    interceptor). The blocker stands on the ray from the ball to the middle of the widest
    open interval, ``distance`` from the ball, or further along the ray if
    that spot overlaps a defender already placed. Returns (pose, width of that
    interval in rad before blocking; 0 if the goal is already covered, in
    which case it covers the goal centre).
    """
    b = np.asarray(ball_xy, dtype=float)[:2]
    obs = np.asarray(obstacles, dtype=float).reshape(-1, 2)
    iv = open_goal_intervals(b, obs, ROBOT.radius, field, side, BALL.radius)
    gx = side * field.half_length
    if iv:
        lo, hi = iv[0]
        aim = np.array([gx, 0.5 * (lo + hi)])
        a = math.atan2(lo - b[1], gx - b[0])
        c = math.atan2(hi - b[1], gx - b[0])
        width = abs(c - a)
    else:
        aim, width = goal_center(field, side), 0.0
    u = aim - b
    u = u / max(float(np.hypot(*u)), 1e-9)
    keep_clear = obs if avoid is None else np.asarray(avoid, dtype=float).reshape(-1, 2)
    r = distance
    p = legalize(b + u * r, b, kicked, False, field, side, rules)
    while r < BLOCKER_MAX_DISTANCE and len(keep_clear):
        if float(np.min(np.hypot(*(keep_clear - p).T))) >= BLOCKER_CLEARANCE:
            break
        r += BLOCKER_STEP
        p = legalize(b + u * r, b, kicked, False, field, side, rules)
    return _pose(p, b), width


# ----------------------------------------------------------------------
# marker
# ----------------------------------------------------------------------
def marker_target(
    opponent_xy: np.ndarray,
    ball_xy: np.ndarray,
    kicked: bool,
    distance: float = MARK_DISTANCE,
    field: FieldGeometry = FIELD_2015,
    side: int = 1,
    rules: Rules = RULES,
) -> np.ndarray:
    """Goal-side marking: ``distance`` from the opponent toward the goal centre.

    Goal side rather than on the pass line because the threat measures
    rank opponents by their shot (time to shoot, open angle), and a
    goal-side marker both shadows that shot and meets a pass that the
    opponent would have to turn with. Faces the ball.
    """
    o = np.asarray(opponent_xy, dtype=float)[:2]
    b = np.asarray(ball_xy, dtype=float)[:2]
    u = goal_center(field, side) - o
    n = float(np.hypot(*u))
    u = u / n if n > 1e-9 else np.array([side, 0.0])
    p = legalize(o + u * min(distance, n), b, kicked, False, field, side, rules)
    return _pose(p, b)


def formation_target(
    index: int,
    ball_xy: np.ndarray,
    field: FieldGeometry = FIELD_2015,
    side: int = 1,
) -> np.ndarray:
    """Fixed far-away spot ``index`` (0..4) for the 'none' defense: out of play.

    A line across the other half of the field, so the idle robots never
    stand in a pass lane or a shot line of the free kick.
    """
    x = -side * (field.half_length - 1.5)
    ys = np.linspace(-field.half_width + 1.0, field.half_width - 1.0, 5)
    p = np.array([x, ys[index % 5]])
    return _pose(p, np.asarray(ball_xy, dtype=float)[:2])


def ball_is_moving(ball_vel: np.ndarray) -> bool:
    return float(np.hypot(*np.asarray(ball_vel, dtype=float)[:2])) > STOPPED_SPEED
