"""Field geometry shared by physics, skills, defenses, rules and the learner.

Pure numpy, no MuJoCo: the learner validates spots with it, the rules code
tests defense areas with it, skills and defenses compute open goal angles
with it. All points are (x, y) in the field frame of :mod:`fkmujoco.constants`;
the goal attacked by the kicking team is at ``x = +field.half_length``
(``side=+1``); ``side=-1`` is the other goal.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from fkmujoco.constants import FIELD_2015, RULES, FieldGeometry, Rules

Point = Sequence[float] | np.ndarray


def mirror_y(p: Point) -> np.ndarray:
    """Reflect about the x axis: plans and GPs assume this symmetry."""
    q = np.array(p, dtype=float)
    q[..., 1] = -q[..., 1]
    return q


def goal_center(field: FieldGeometry = FIELD_2015, side: int = 1) -> np.ndarray:
    return np.array([side * field.half_length, 0.0])


def distance_to_defense_area(p: Point, field: FieldGeometry = FIELD_2015, side: int = 1) -> float:
    """Signed distance from ``p`` to the defense area of the goal at ``side``.

    Negative inside. The 2015 area is the set of points within
    ``defense_radius`` of the segment joining (goal line, +-stretch/2), cut
    by the goal line; the Division B area is a rectangle.
    """
    x, y = float(p[0]), float(p[1])
    gx = side * field.half_length
    depth = side * (gx - x)  # distance in front of the goal line, > 0 in the field
    if field.defense_area == "quarter_circles":
        half = field.defense_stretch / 2
        dy = max(abs(y) - half, 0.0)
        if depth >= 0:
            return math.hypot(depth, dy) - field.defense_radius
        # behind the goal line: distance to the region {depth >= 0}
        inner = math.hypot(0.0, dy) - field.defense_radius
        return max(inner, -depth) if inner < 0 else math.hypot(-depth, max(inner, 0.0))
    half_w = field.defense_width / 2
    # rectangle [0, depth] x [-half_w, half_w] in (depth, y)
    qx = max(-depth, depth - field.defense_depth)
    qy = abs(y) - half_w
    outside = math.hypot(max(qx, 0.0), max(qy, 0.0))
    return outside if outside > 0 else max(qx, qy)


def on_field(p: Point, field: FieldGeometry = FIELD_2015, margin: float = 0.0) -> bool:
    """Inside the field-of-play lines, shrunk by ``margin``."""
    return (
        abs(float(p[0])) <= field.half_length - margin
        and abs(float(p[1])) <= field.half_width - margin
    )


def free_kick_spot_problem(
    p: Point, field: FieldGeometry = FIELD_2015, rules: Rules = RULES
) -> str | None:
    """Why ``p`` is not a legal free-kick spot, or None if it is.

    Legal: finite, inside the field of play, and at least
    ``rules.free_kick_defense_distance`` from both defense areas.
    """
    try:
        x, y = float(p[0]), float(p[1])
    except (TypeError, ValueError, IndexError):
        return f"ball position {p!r} is not two numbers"
    if not (math.isfinite(x) and math.isfinite(y)):
        return f"ball position ({x}, {y}) is not finite"
    if not on_field((x, y), field):
        return (
            f"ball position ({x:g}, {y:g}) is off the field "
            f"(|x| <= {field.half_length:g}, |y| <= {field.half_width:g})"
        )
    for side in (1, -1):
        d = distance_to_defense_area((x, y), field, side)
        if d < rules.free_kick_defense_distance - 1e-9:
            return (
                f"ball position ({x:g}, {y:g}) is {max(d, 0.0):.2f} m from a defense area; "
                f"a free kick must be at least {rules.free_kick_defense_distance:g} m away"
            )
    return None


def is_legal_free_kick_spot(
    p: Point, field: FieldGeometry = FIELD_2015, rules: Rules = RULES
) -> bool:
    return free_kick_spot_problem(p, field, rules) is None


def forward_left_grid(
    step: float = 0.5,
    x_range: tuple[float, float] = (0.5, 4.0),
    y_range: tuple[float, float] = (0.5, 2.5),
    field: FieldGeometry = FIELD_2015,
    rules: Rules = RULES,
) -> np.ndarray:
    """Legal spots of a regular grid over the forward-left quadrant, (N, 2).

    The default is the 32-point study grid of ``free-kick-plans.md``.
    """
    xs = np.arange(x_range[0], x_range[1] + 1e-9, step)
    ys = np.arange(y_range[0], y_range[1] + 1e-9, step)
    pts = np.array([(x, y) for x in xs for y in ys])
    keep = [is_legal_free_kick_spot(q, field, rules) for q in pts]
    return pts[np.array(keep, dtype=bool)]


def _angle(v: np.ndarray) -> float:
    return math.atan2(float(v[1]), float(v[0]))


def open_goal_intervals(
    origin: Point,
    obstacles: np.ndarray,
    obstacle_radius: float,
    field: FieldGeometry = FIELD_2015,
    side: int = 1,
    ball_radius: float = 0.0215,
) -> list[tuple[float, float]]:
    """Open intervals of the goal mouth seen from ``origin``, widest first.

    Each interval is (y_low, y_high) on the goal line. An obstacle (robot
    centre, in ``obstacles`` (N, 2)) shadows the goal by its radius plus the
    ball radius; obstacles behind the origin or behind the goal line are
    ignored. Working in goal-line coordinates keeps the answer usable both
    as an aim point (interval midpoint) and as an angle (see
    :func:`open_goal_angle`).
    """
    o = np.asarray(origin, dtype=float)[:2]
    gx = side * field.half_length
    half = field.goal_width / 2 - ball_radius
    depth = side * (gx - o[0])
    if depth <= 1e-6:
        return []
    shadows: list[tuple[float, float]] = []
    obs = np.asarray(obstacles, dtype=float).reshape(-1, 2)
    r = obstacle_radius + ball_radius
    for c in obs:
        d = c - o
        along = side * d[0]
        dist = float(np.hypot(*d))
        if along <= 0 or side * (gx - c[0]) < -r or dist <= r:
            if dist <= r:
                return []  # origin is inside an obstacle's shadow disc
            continue
        centre = _angle(d)
        half_ang = math.asin(min(1.0, r / dist))
        ys = []
        for a in (centre - half_ang, centre + half_ang):
            c_a = math.cos(a)
            t = (gx - o[0]) / c_a if abs(c_a) > 1e-12 else -1.0
            ys.append(o[1] + t * math.sin(a) if t > 0 else math.copysign(1e9, math.sin(a)))
        lo, hi = min(ys), max(ys)
        shadows.append((lo, hi))
    shadows.sort()
    free: list[tuple[float, float]] = []
    cur = -half
    for lo, hi in shadows:
        if hi <= cur:
            continue
        if lo > cur:
            free.append((cur, min(lo, half)))
        cur = max(cur, hi)
        if cur >= half:
            break
    if cur < half:
        free.append((cur, half))
    free = [(a, b) for a, b in free if b - a > 1e-6]
    free.sort(key=lambda ab: ab[1] - ab[0], reverse=True)
    return free


def interval_angle(
    origin: Point, interval: tuple[float, float], field: FieldGeometry = FIELD_2015, side: int = 1
) -> float:
    """Angle (rad) that a goal-line interval subtends at ``origin``."""
    o = np.asarray(origin, dtype=float)[:2]
    gx = side * field.half_length
    a = _angle(np.array([gx, interval[0]]) - o)
    b = _angle(np.array([gx, interval[1]]) - o)
    d = abs(b - a)
    return min(d, 2 * math.pi - d)


def open_goal_angle(
    origin: Point,
    obstacles: np.ndarray,
    obstacle_radius: float,
    field: FieldGeometry = FIELD_2015,
    side: int = 1,
) -> float:
    """Widest open angle on the goal from ``origin`` (rad); 0 if none."""
    iv = open_goal_intervals(origin, obstacles, obstacle_radius, field, side)
    return max((interval_angle(origin, i, field, side) for i in iv), default=0.0)


# ----------------------------------------------------------------------
# fast paths (plain floats; same arithmetic as the functions above)
# ----------------------------------------------------------------------
def _free_intervals_xy(
    ox: float,
    oy: float,
    obstacles: Sequence[Sequence[float]],
    r: float,
    gx: float,
    half: float,
    side: int,
    _hypot=math.hypot,
    _atan2=math.atan2,
    _asin=math.asin,
    _cos=math.cos,
    _sin=math.sin,
    _copysign=math.copysign,
) -> list[tuple[float, float]]:
    """Open goal-line intervals, unsorted and unfiltered (see open_goal_intervals)."""
    dxg = gx - ox
    shadows = []
    for c in obstacles:
        cx, cy = c[0], c[1]
        dx, dy = cx - ox, cy - oy
        dist = _hypot(dx, dy)
        if dist <= r:
            return []  # origin is inside an obstacle's shadow disc
        if side * dx <= 0 or side * (gx - cx) < -r:
            continue
        centre = _atan2(dy, dx)
        half_ang = _asin(min(1.0, r / dist))
        a = centre - half_ang
        c_a = _cos(a)
        t = dxg / c_a if abs(c_a) > 1e-12 else -1.0
        y1 = oy + t * _sin(a) if t > 0 else _copysign(1e9, _sin(a))
        a = centre + half_ang
        c_a = _cos(a)
        t = dxg / c_a if abs(c_a) > 1e-12 else -1.0
        y2 = oy + t * _sin(a) if t > 0 else _copysign(1e9, _sin(a))
        shadows.append((y1, y2) if y1 <= y2 else (y2, y1))
    shadows.sort()
    free = []
    cur = -half
    for lo, hi in shadows:
        if hi <= cur:
            continue
        if lo > cur:
            free.append((cur, lo if lo < half else half))
        if hi > cur:
            cur = hi
        if cur >= half:
            break
    if cur < half:
        free.append((cur, half))
    return free


def open_goal_intervals_xy(
    ox: float,
    oy: float,
    obstacles: Sequence[Sequence[float]],
    obstacle_radius: float,
    field: FieldGeometry = FIELD_2015,
    side: int = 1,
    ball_radius: float = 0.0215,
) -> list[tuple[float, float]]:
    """:func:`open_goal_intervals` for an origin given as floats and obstacles as (x, y) pairs.

    Same arithmetic in Python floats (no small numpy arrays), about 10x faster;
    the answer agrees to rounding.
    """
    gx = side * field.half_length
    if side * (gx - ox) <= 1e-6:
        return []
    free = _free_intervals_xy(
        ox,
        oy,
        obstacles,
        obstacle_radius + ball_radius,
        gx,
        field.goal_width / 2 - ball_radius,
        side,
    )
    free = [(a, b) for a, b in free if b - a > 1e-6]
    free.sort(key=lambda ab: ab[1] - ab[0], reverse=True)
    return free


def open_goal_angle_xy(
    ox: float,
    oy: float,
    obstacles: Sequence[Sequence[float]],
    obstacle_radius: float,
    field: FieldGeometry = FIELD_2015,
    side: int = 1,
    ball_radius: float = 0.0215,
) -> float:
    """:func:`open_goal_angle` for an origin given as floats and obstacles as (x, y) pairs."""
    gx = side * field.half_length
    dx = gx - ox
    if side * dx <= 1e-6:
        return 0.0
    best = 0.0
    atan2, two_pi = math.atan2, 2 * math.pi
    free = _free_intervals_xy(
        ox,
        oy,
        obstacles,
        obstacle_radius + ball_radius,
        gx,
        field.goal_width / 2 - ball_radius,
        side,
    )
    for lo, hi in free:
        if hi - lo > 1e-6:
            d = abs(atan2(hi - oy, dx) - atan2(lo - oy, dx))
            if two_pi - d < d:
                d = two_pi - d
            if d > best:
                best = d
    return best
