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

import functools
import math

import numpy as np

from fkmujoco.constants import BALL, FIELD_2015, ROBOT, RULES, FieldGeometry, Rules
from fkmujoco.geometry import defense_area_distance, defense_area_params, open_goal_intervals
from fkmujoco.jit import kernel
from fkmujoco.skills.ball_model import DEFAULT_BALL_MODEL, BallModel
from fkmujoco.skills.intercept import (
    ROBOT_MAX_ACCEL,
    ROBOT_MAX_SPEED,
    intercept,
    intercept_limits,
)
from fkmujoco.skills.motion import AVOID_MARGIN, SAFETY_RADIUS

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
SHOT_BLOCK_BLOCKER = (0.31, 2.0)
"""The shot-blocking variant's blockers (fraction, cap): on the ray from the ball to the
gap, 31 % of the way out from the goal and at most 2 m from it, never nearer the ball
than BLOCKER_BALL_DISTANCE. From the derived open code of
shared/reference/defense-sources.md, as docs/reports/defense-audit.md proposed (change 4); a
variant for the library of known opponents, not the paper's defenses."""
SHOT_BLOCK_MARKER = (0.55, 3.0)
"""The shot-blocking variant's markers (fraction, cap): on the opponent-to-goal line, 55 %
of the way out from the goal and at most 3 m from it (0.9 m in front of an opponent
2 m out), instead of MARK_DISTANCE goal-side; same source as SHOT_BLOCK_BLOCKER."""
NO_GOAL_STANDOFF = (0.0, math.inf)
"""(fraction, cap) that keeps the fixed distances: the paper's defenses."""
DEFENDER_SEPARATION = SAFETY_RADIUS + AVOID_MARGIN + 0.05
"""m centre to centre between defenders' targets before the kick (0.30): the motion
controller keeps robots SAFETY_RADIUS + AVOID_MARGIN (0.25) apart, so two targets closer
than that (the defenses' blockers keep only 0.20 from the interceptor's spot) make the two
robots push each other for the whole wait, and the one on the ball side is pushed inside
the 0.5 m circle (81 of the 91 defender-distance fouls of the committed study)."""
SEPARATED_ROLES = ("blocker", "marker")
"""Roles whose targets step back; the goalie's and the interceptor's never move."""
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


@kernel
def _push_out(x: float, y: float, side: int, area: tuple, clearance: float) -> tuple[float, float]:
    """Move (x, y) along the distance gradient until it is ``clearance`` outside."""
    for _ in range(4):
        d = defense_area_distance(x, y, side, *area)
        if d >= clearance - 1e-9:
            break
        h = 1e-4
        gx = defense_area_distance(x + h, y, side, *area) - defense_area_distance(
            x - h, y, side, *area
        )
        gy = defense_area_distance(x, y + h, side, *area) - defense_area_distance(
            x, y - h, side, *area
        )
        n = math.hypot(gx, gy)
        if n > 1e-12:
            gx, gy = gx / n, gy / n
        else:
            gx, gy = -side, 0.0
        x, y = x + gx * (clearance - d), y + gy * (clearance - d)
    return x, y


@kernel
def legalize_k(
    x: float, y: float, bx: float, by: float, kicked: bool, goalie: bool, side: int, legal: tuple
) -> tuple[float, float]:
    """:func:`legalize` on the field's numbers, ``legal`` (:func:`_legal_params`).
    Compiled: every marker, blocker and interceptor target of every frame passes through
    it."""
    area, r_min, hx, hy, clearance = legal
    for _ in range(4):
        x0, y0 = x, y
        if not goalie:
            x, y = _push_out(x, y, side, area, clearance)
        if not kicked:
            dx, dy = x - bx, y - by
            n = math.hypot(dx, dy)
            if n < r_min:
                if n > 1e-9:
                    ux, uy = dx / n, dy / n
                else:
                    ux, uy = side * area[0] - bx, 0.0 - by
                m = max(math.hypot(ux, uy), 1e-9)
                ux, uy = ux / m, uy / m
                x, y = bx + ux * r_min, by + uy * r_min
        x = min(max(x, -hx), hx)
        y = min(max(y, -hy), hy)
        if x == x0 and y == y0:  # a fixed point: further rounds change nothing
            break
    return x, y


_LEGAL_PARAMS: list = [None, None, None]
"""[field, rules, legal] of the last :func:`_legal_params` call."""


def _legal_params(field: FieldGeometry, rules: Rules) -> tuple:
    """``legal``, the one argument in which every kernel that makes a target legal
    takes the field and the rules: (the own defense area's numbers
    (:func:`~fkmujoco.geometry.defense_area_params`), the closest centre distance to the
    ball before the kick (:func:`min_ball_centre_distance`), the field's half length and
    half width less FIELD_MARGIN, DEFENSE_AREA_MARGIN). The module's constants are read
    here, not inside the kernels, so a value changed at run time reaches them."""
    hit = _LEGAL_PARAMS[2]
    if (
        _LEGAL_PARAMS[0] is not field
        or _LEGAL_PARAMS[1] is not rules
        or hit[4] != DEFENSE_AREA_MARGIN
    ):
        _LEGAL_PARAMS[:] = [
            field,
            rules,
            (
                defense_area_params(field),
                min_ball_centre_distance(rules),
                field.half_length - FIELD_MARGIN,
                field.half_width - FIELD_MARGIN,
                float(DEFENSE_AREA_MARGIN),
            ),
        ]
    return _LEGAL_PARAMS[2]


def defender_params(
    field: FieldGeometry = FIELD_2015, rules: Rules = RULES, model: BallModel = DEFAULT_BALL_MODEL
) -> tuple[tuple, tuple, tuple, tuple]:
    """(goalie, model, limits, legal): the numbers the compiled goalie and interceptor
    targets (:mod:`fkmujoco.skills.defend_kernel`) take, side +1, read here so that a
    value changed at run time reaches them. ``goalie``: goal x, the field's half extents
    less FIELD_MARGIN, GOALIE_RADIUS, GOALIE_MIN_DEPTH, SHOT_MIN_SPEED and the half width
    within which a ball crossing the goal line is a shot; ``model``: the ball model's
    slide and roll decelerations; ``limits``: :func:`intercept_limits` at
    :func:`interceptor_target`'s defaults; ``legal``: :func:`_legal_params`."""
    goalie = (
        float(field.half_length),
        field.half_length - FIELD_MARGIN,
        field.half_width - FIELD_MARGIN,
        float(GOALIE_RADIUS),
        float(GOALIE_MIN_DEPTH),
        float(SHOT_MIN_SPEED),
        field.goal_width / 2 + SHOT_GOAL_MARGIN,
    )
    return (
        goalie,
        (float(model.slide_decel), float(model.roll_decel)),
        intercept_limits(ROBOT_MAX_SPEED, ROBOT_MAX_ACCEL, field=field),
        _legal_params(field, rules),
    )


def legalize_xy(
    x: float,
    y: float,
    bx: float,
    by: float,
    kicked: bool,
    goalie: bool = False,
    field: FieldGeometry = FIELD_2015,
    side: int = 1,
    rules: Rules = RULES,
) -> tuple[float, float]:
    """:func:`legalize` on floats: the same corrections, returned as (x, y)."""
    return legalize_k(
        float(x), float(y), float(bx), float(by), bool(kicked), bool(goalie), int(side),
        _legal_params(field, rules),
    )  # fmt: skip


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
    q = legalize_xy(
        float(p[0]),
        float(p[1]),
        float(ball_xy[0]),
        float(ball_xy[1]),
        kicked,
        goalie,
        field,
        side,
        rules,
    )
    return np.array(q)


def _face_xy(x: float, y: float, lx: float, ly: float) -> float:
    dx, dy = lx - x, ly - y
    return math.atan2(dy, dx) if math.hypot(dx, dy) > 1e-9 else 0.0


Pose = tuple[float, float, float]
"""(x, y, yaw) as floats: what the ``*_xy`` fast paths return."""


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
    c = _shot_xy(
        float(ball_xy[0]),
        float(ball_xy[1]),
        float(ball_vel[0]),
        float(ball_vel[1]),
        field,
        side,
        model,
    )
    return None if c is None else np.array(c)


def _shot_xy(
    bx: float,
    by: float,
    vx: float,
    vy: float,
    field: FieldGeometry,
    side: int,
    model: BallModel,
) -> tuple[float, float] | None:
    speed = math.hypot(vx, vy)
    if speed < SHOT_MIN_SPEED or side * vx <= 1e-6:
        return None
    gx = side * field.half_length
    t = (gx - bx) / vx
    y = by + vy * t
    if abs(y) > field.goal_width / 2 + SHOT_GOAL_MARGIN:
        return None
    dist = speed * t
    if model.stopping_distance(speed, fresh=False) < dist:
        return None
    return gx, y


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
    gv = (0.0, 0.0) if goalie_vel is None else (float(goalie_vel[0]), float(goalie_vel[1]))
    return np.array(
        goalie_target_xy(
            float(ball_xy[0]),
            float(ball_xy[1]),
            float(ball_vel[0]),
            float(ball_vel[1]),
            float(goalie_xy[0]),
            float(goalie_xy[1]),
            gv[0],
            gv[1],
            field,
            side,
            model,
        )
    )


def goalie_target_xy(
    bx: float,
    by: float,
    bvx: float,
    bvy: float,
    gx_: float,
    gy_: float,
    gvx: float = 0.0,
    gvy: float = 0.0,
    field: FieldGeometry = FIELD_2015,
    side: int = 1,
    model: BallModel = DEFAULT_BALL_MODEL,
) -> Pose:
    """:func:`goalie_target` on floats."""
    gx = side * field.half_length
    hx, hy = field.half_length - FIELD_MARGIN, field.half_width - FIELD_MARGIN
    cross = _shot_xy(bx, by, bvx, bvy, field, side, model)
    if cross is not None:
        it = intercept((gx_, gy_), (gvx, gvy), (bx, by), (bvx, bvy), model=model, field=field)
        ix, iy = float(it.point[0]), float(it.point[1])
        front = side * (gx - ix) >= GOALIE_MIN_DEPTH
        if it.feasible and front:
            px, py = ix, iy
        else:
            ux, uy = cross[0] - bx, cross[1] - by
            m = max(math.hypot(ux, uy), 1e-9)
            ux, uy = ux / m, uy / m
            s = (gx_ - bx) * ux + (gy_ - by) * uy
            px, py = bx + ux * s, by + uy * s
    else:
        dx, dy = bx - gx, by - 0.0
        n = math.hypot(dx, dy)
        if n > 1e-9:
            ux, uy = dx / n, dy / n
        else:
            ux, uy = -side, 0.0
        r = min(GOALIE_RADIUS, n)
        px, py = gx + ux * r, 0.0 + uy * r
    px = gx - side * max(side * (gx - px), GOALIE_MIN_DEPTH)
    px, py = min(max(px, -hx), hx), min(max(py, -hy), hy)
    return px, py, _face_xy(px, py, bx, by)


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
    return np.array(interceptor_wait_xy(float(ball_xy[0]), float(ball_xy[1]), field, side, rules))


def interceptor_wait_xy(
    bx: float, by: float, field: FieldGeometry = FIELD_2015, side: int = 1, rules: Rules = RULES
) -> Pose:
    """:func:`interceptor_wait_target` on floats."""
    ux, uy = side * field.half_length - bx, 0.0 - by
    m = max(math.hypot(ux, uy), 1e-9)
    ux, uy = ux / m, uy / m
    r = min_ball_centre_distance(rules)
    x, y = legalize_xy(bx + ux * r, by + uy * r, bx, by, False, False, field, side, rules)
    return x, y, _face_xy(x, y, bx, by)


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
    bx, by = float(ball_xy[0]), float(ball_xy[1])
    it = intercept(robot_xy, robot_vel, (bx, by), ball_vel, v_max, a_max, model=model, field=field)
    x, y = legalize_xy(
        float(it.point[0]), float(it.point[1]), bx, by, True, False, field, side, rules
    )
    return np.array([x, y, _face_xy(x, y, bx, by)])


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
    goal_standoff: tuple[float, float] = NO_GOAL_STANDOFF,
) -> tuple[np.ndarray, float]:
    """Block the widest open goal interval seen from the ball.

    ``obstacles`` are the defenders already placed (their targets) that cast
    a shadow; ``avoid`` (default: the obstacles) are the spots the blocker
    must not overlap, which may include robots that will leave (the
    interceptor). The blocker stands on the ray from the ball to the middle of the widest
    open interval, ``distance`` from the ball, or further along the ray if
    that spot overlaps a defender already placed. Returns (pose, width of that
    interval in rad before blocking; 0 if the goal is already covered, in
    which case it covers the goal centre). ``goal_standoff`` (fraction, cap), when its
    fraction is positive, puts the blocker that fraction of the way out from the goal
    along the same ray, at most cap from the goal and never nearer the ball than
    ``distance`` (the shot-blocking variant, SHOT_BLOCK_BLOCKER).
    """
    obs = np.asarray(obstacles, dtype=float).reshape(-1, 2).tolist()
    keep = None if avoid is None else np.asarray(avoid, dtype=float).reshape(-1, 2).tolist()
    pose, width = blocker_target_xy(
        float(ball_xy[0]), float(ball_xy[1]), obs, kicked, keep, distance, field, side, rules,
        goal_standoff,
    )  # fmt: skip
    return np.array(pose), width


def blocker_target_xy(
    bx: float,
    by: float,
    obstacles: list,
    kicked: bool = False,
    avoid: list | None = None,
    distance: float = BLOCKER_BALL_DISTANCE,
    field: FieldGeometry = FIELD_2015,
    side: int = 1,
    rules: Rules = RULES,
    goal_standoff: tuple[float, float] = NO_GOAL_STANDOFF,
) -> tuple[Pose, float]:
    """:func:`blocker_target` on floats; obstacles and avoid are lists of (x, y)."""
    iv = open_goal_intervals((bx, by), obstacles, ROBOT.radius, field, side, BALL.radius)
    gx = side * field.half_length
    if iv:
        lo, hi = iv[0]
        ax, ay = gx, 0.5 * (lo + hi)
        a = math.atan2(lo - by, gx - bx)
        c = math.atan2(hi - by, gx - bx)
        width = abs(c - a)
    else:
        ax, ay, width = gx, 0.0, 0.0
    ux, uy = ax - bx, ay - by
    m = max(math.hypot(ux, uy), 1e-9)
    ux, uy = ux / m, uy / m
    keep_clear = obstacles if avoid is None else avoid
    r, r_max = distance, BLOCKER_MAX_DISTANCE
    if goal_standoff[0] > 0.0:  # the shot-blocking variant: measured out from the goal
        r = max(distance, _standoff(m, distance, goal_standoff[0], goal_standoff[1]))
        r_max = max(r_max, m)
    x, y = legalize_xy(bx + ux * r, by + uy * r, bx, by, kicked, False, field, side, rules)
    while r < r_max and len(keep_clear):
        if min(math.hypot(k[0] - x, k[1] - y) for k in keep_clear) >= BLOCKER_CLEARANCE:
            break
        r += BLOCKER_STEP
        x, y = legalize_xy(bx + ux * r, by + uy * r, bx, by, kicked, False, field, side, rules)
    return (x, y, _face_xy(x, y, bx, by)), width


# ----------------------------------------------------------------------
# separation of the waiting defenders (before the kick)
# ----------------------------------------------------------------------
def _crowded(x: float, y: float, kept: list[tuple[float, float]]) -> bool:
    """Whether (x, y) is closer than DEFENDER_SEPARATION to a kept target."""
    hypot = math.hypot
    for kx, ky in kept:
        if hypot(kx - x, ky - y) < DEFENDER_SEPARATION:
            return True
    return False


def _step_back(
    p: np.ndarray,
    x: float,
    y: float,
    bx: float,
    by: float,
    kept: list[tuple[float, float]],
    field: FieldGeometry,
) -> tuple[float, float]:
    """The crowded target ``p`` (= (x, y)) stepped back along its ray from the ball.

    Python reference of :func:`_separate`'s inner loop."""
    d = p[:2] - (bx, by)
    r = float(np.hypot(*d))
    u = d / r if r > 1e-9 else np.array([1.0, 0.0])
    while r < BLOCKER_MAX_DISTANCE and _crowded(x, y, kept):
        r += BLOCKER_STEP
        x, y = legalize_xy(bx + u[0] * r, by + u[1] * r, bx, by, False, field=field)
    return x, y


@kernel
def _crowded_k(x: float, y: float, kept: np.ndarray, n: int, separation: float) -> bool:
    """:func:`_crowded` on the first ``n`` rows of ``kept`` (``separation``:
    DEFENDER_SEPARATION)."""
    for k in range(n):
        if math.hypot(kept[k, 0] - x, kept[k, 1] - y) < separation:
            return True
    return False


@kernel
def _separate(
    flat: np.ndarray,
    bx: float,
    by: float,
    legal: tuple,
    separation: float,
) -> tuple[np.ndarray, np.ndarray]:
    """Targets (N, 3) kept ``separation`` (DEFENDER_SEPARATION) apart, and which of them
    moved (``legal``: :func:`_legal_params`).

    ``flat`` holds rows (key, movable, x, y, yaw): visits the targets in increasing (unique)
    key; a movable (non-zero) one too close to one visited before steps back along
    its ray from the ball (see :func:`_step_back`, its reference). Compiled: it runs
    at every frame before the kick, and the Python loop cost ~15 us of the ~125 us
    of control.
    """
    rows = flat.reshape(-1, 5)
    n = rows.shape[0]
    order = np.empty(n, dtype=np.int64)  # by increasing key: insertion sort (n <= 6; a
    for i in range(n):  # sort call would compile numba's quicksort, ~10 s on a cold cache)
        j = i
        while j > 0 and rows[order[j - 1], 0] > rows[i, 0]:
            order[j] = order[j - 1]
            j -= 1
        order[j] = i
    targets = rows[:, 2:5]
    out = targets.copy()
    moved = np.zeros(n, dtype=np.bool_)
    kept = np.empty((n, 2))
    nk = 0
    for j in range(n):
        i = order[j]
        x, y = targets[i, 0], targets[i, 1]
        if rows[i, 1] != 0.0 and nk > 0 and _crowded_k(x, y, kept, nk, separation):
            dx, dy = x - bx, y - by
            r = math.hypot(dx, dy)
            if r > 1e-9:
                ux, uy = dx / r, dy / r
            else:
                ux, uy = 1.0, 0.0
            while r < BLOCKER_MAX_DISTANCE and _crowded_k(x, y, kept, nk, separation):
                r += BLOCKER_STEP
                x, y = legalize_k(bx + ux * r, by + uy * r, bx, by, False, False, 1, legal)
            if x != targets[i, 0] or y != targets[i, 1]:
                out[i, 0], out[i, 1], out[i, 2] = x, y, math.atan2(by - y, bx - x)
                moved[i] = True
        kept[nk, 0], kept[nk, 1] = x, y
        nk += 1
    return out, moved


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
    goal_standoff: tuple[float, float] = NO_GOAL_STANDOFF,
) -> np.ndarray:
    """Goal-side marking: ``distance`` from the opponent toward the goal centre.

    Goal side rather than on the pass line because the threat measures
    rank opponents by their shot (time to shoot, open angle), and a
    goal-side marker both shadows that shot and meets a pass that the
    opponent would have to turn with. Faces the ball. ``goal_standoff`` (fraction,
    cap), when its fraction is positive, puts the marker that fraction of the way out
    from the goal on the same line, at most cap from it (the shot-blocking variant,
    SHOT_BLOCK_MARKER).
    """
    return np.array(
        marker_target_xy(
            float(opponent_xy[0]),
            float(opponent_xy[1]),
            float(ball_xy[0]),
            float(ball_xy[1]),
            kicked,
            distance,
            field,
            side,
            rules,
            goal_standoff,
        )
    )


def marker_target_xy(
    ox: float,
    oy: float,
    bx: float,
    by: float,
    kicked: bool,
    distance: float = MARK_DISTANCE,
    field: FieldGeometry = FIELD_2015,
    side: int = 1,
    rules: Rules = RULES,
    goal_standoff: tuple[float, float] = NO_GOAL_STANDOFF,
) -> Pose:
    """:func:`marker_target` on floats."""
    return marker_target_k(
        float(ox), float(oy), float(bx), float(by), bool(kicked),
        _marking_standoff(distance, goal_standoff), int(side), _legal_params(field, rules),
    )  # fmt: skip


def marker_targets_xy(
    opponents_xy: np.ndarray,
    bx: float,
    by: float,
    kicked: bool,
    distance: float = MARK_DISTANCE,
    field: FieldGeometry = FIELD_2015,
    side: int = 1,
    rules: Rules = RULES,
    goal_standoff: tuple[float, float] = NO_GOAL_STANDOFF,
) -> np.ndarray:
    """:func:`marker_target` for opponents (N, 2) at once, (N, 3): one call per frame."""
    return _marker_targets(
        np.ascontiguousarray(opponents_xy, dtype=float), float(bx), float(by), bool(kicked),
        _marking_standoff(distance, goal_standoff), int(side), _legal_params(field, rules),
    )  # fmt: skip


def _marking_standoff(distance: float, goal_standoff: tuple[float, float]) -> tuple:
    """The marker kernels' ``standoff`` argument: (distance, fraction, cap) as floats."""
    return (float(distance), float(goal_standoff[0]), float(goal_standoff[1]))


@kernel
def _standoff(n: float, distance: float, fraction: float, cap: float) -> float:
    """How far from a point ``n`` from the goal a defender stands toward the goal:
    ``distance`` (at most ``n``) when ``fraction`` is 0 (the paper's defenses), else
    ``fraction`` of the way out from the goal, at most ``cap`` from it."""
    if fraction > 0.0:
        return max(n - min(fraction * n, cap), 0.0)
    return min(distance, n)


@kernel
def marker_target_k(
    ox: float,
    oy: float,
    bx: float,
    by: float,
    kicked: bool,
    standoff: tuple,
    side: int,
    legal: tuple,
) -> Pose:
    """The marker's target; ``standoff`` is (distance, fraction, cap), see :func:`_standoff`,
    ``legal`` :func:`_legal_params`."""
    ux, uy = side * legal[0][0] - ox, 0.0 - oy
    n = math.hypot(ux, uy)
    if n > 1e-9:
        ux, uy = ux / n, uy / n
    else:
        ux, uy = float(side), 0.0
    r = _standoff(n, standoff[0], standoff[1], standoff[2])
    x, y = legalize_k(ox + ux * r, oy + uy * r, bx, by, kicked, False, side, legal)
    dx, dy = bx - x, by - y
    return x, y, (math.atan2(dy, dx) if math.hypot(dx, dy) > 1e-9 else 0.0)


@kernel
def _marker_targets(
    oxy: np.ndarray,
    bx: float,
    by: float,
    kicked: bool,
    standoff: tuple,
    side: int,
    legal: tuple,
) -> np.ndarray:
    out = np.empty((oxy.shape[0], 3))
    for i in range(oxy.shape[0]):
        out[i, 0], out[i, 1], out[i, 2] = marker_target_k(
            oxy[i, 0], oxy[i, 1], bx, by, kicked, standoff, side, legal
        )
    return out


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
    y = _formation_ys(field)[index % 5]
    return np.array([x, y, _face_xy(x, y, float(ball_xy[0]), float(ball_xy[1]))])


@functools.lru_cache(maxsize=8)
def _formation_ys(field: FieldGeometry) -> tuple[float, ...]:
    return tuple(np.linspace(-field.half_width + 1.0, field.half_width - 1.0, 5).tolist())
