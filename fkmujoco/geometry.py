"""Field geometry shared by physics, skills, defenses, rules and the learner.

Numpy (and one compiled open-goal kernel), no MuJoCo: the learner validates
spots with it, the rules code tests defense areas with it, skills, defenses
and the receiver choice compute open goal angles with it. All points are
(x, y) in the field frame of :mod:`fkmujoco.constants`; the goal attacked by
the kicking team is at ``x = +field.half_length`` (``side=+1``); ``side=-1``
is the other goal.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from fkmujoco.constants import BALL, FIELD_2015, RULES, FieldGeometry, Rules
from fkmujoco.jit import kernel

Point = Sequence[float] | np.ndarray


def libm_hypot(x: float, y: float) -> float:
    """``float(np.hypot(x, y))`` on two floats for a tenth of its cost: the absolute value
    of a complex number is libm's ``hypot``, as numpy's (Python's own ``math.hypot``
    rounds differently in ~0.3 % of cases, which episodes replayed bit for bit would
    show). Plain Python, cheaper than a compiled call's dispatch; compiled code calls
    ``math.hypot``, which is libm's too."""
    return abs(complex(x, y))


_VELTKAMP = 134217729.0
"""2**27 + 1: splits a double into two halves whose products are exact (Dekker)."""


@kernel
def py_hypot(a: float, b: float) -> float:
    """Python's own ``math.hypot(a, b)``, compiled, bit for bit: CPython 3.11's
    ``vector_norm`` for two numbers (squares summed exactly in double length, one
    differential correction of the square root). Compiled ``math.hypot`` is libm's
    (:func:`libm_hypot`), which rounds differently in ~0.3 % of cases: code moved from
    Python into a kernel uses this one so that episodes stay the same bit for bit
    (tested against ``math.hypot`` on millions of pairs, subnormal to huge)."""
    x0, x1 = abs(a), abs(b)
    m = 0.0
    if x0 > m:
        m = x0
    if x1 > m:
        m = x1
    if math.isinf(m):
        return m
    if x0 != x0 or x1 != x1:
        return math.nan
    if m == 0.0:
        return m
    _, max_e = math.frexp(m)
    csum, frac1, frac2, frac3 = 1.0, 0.0, 0.0, 0.0
    if max_e < -1023:  # ldexp(1.0, -max_e) would overflow: divide by the largest
        for x in (x0 / m, x1 / m):
            x = x * x
            old = csum
            csum += x
            frac1 += (old - csum) + x
        return m * math.sqrt(csum - 1.0 + frac1)
    scale = math.ldexp(1.0, -max_e)
    for x in (x0 * scale, x1 * scale):
        t = x * _VELTKAMP
        hi = t - (t - x)
        lo = x - hi
        x = hi * hi
        old = csum
        csum += x
        frac1 += (old - csum) + x
        x = 2.0 * hi * lo
        old = csum
        csum += x
        frac2 += (old - csum) + x
        frac3 += lo * lo
    h = math.sqrt(csum - 1.0 + (frac1 + frac2 + frac3))
    t = h * _VELTKAMP
    hi = t - (t - h)
    lo = h - hi
    x = -hi * hi
    old = csum
    csum += x
    frac1 += (old - csum) + x
    x = -2.0 * hi * lo
    old = csum
    csum += x
    frac2 += (old - csum) + x
    x = -lo * lo
    old = csum
    csum += x
    frac3 += (old - csum) + x
    x = csum - 1.0 + (frac1 + frac2 + frac3)
    return (h + x / (2.0 * h)) / scale


def mirror_y(p: Point) -> np.ndarray:
    """Reflect about the x axis: plans and GPs assume this symmetry."""
    q = np.array(p, dtype=float)
    q[..., 1] = -q[..., 1]
    return q


def goal_center(field: FieldGeometry = FIELD_2015, side: int = 1) -> np.ndarray:
    return np.array([side * field.half_length, 0.0])


@kernel
def defense_area_distance(
    x: float,
    y: float,
    side: int,
    half_length: float,
    circles: bool,
    radius: float,
    stretch: float,
    width: float,
    depth_: float,
) -> float:
    """:func:`distance_to_defense_area` on the field's numbers; compiled so that the
    defenders' target legalisation (which pushes points out along its gradient) can
    call it from compiled code too."""
    gx = side * half_length
    depth = side * (gx - x)  # distance in front of the goal line, > 0 in the field
    if circles:
        dy = max(abs(y) - stretch / 2, 0.0)
        if depth >= 0:
            return math.hypot(depth, dy) - radius
        # behind the goal line: distance to the region {depth >= 0}
        inner = math.hypot(0.0, dy) - radius
        return max(inner, -depth) if inner < 0 else math.hypot(-depth, max(inner, 0.0))
    half_w = width / 2
    # rectangle [0, depth] x [-half_w, half_w] in (depth, y)
    qx = max(-depth, depth - depth_)
    qy = abs(y) - half_w
    outside = math.hypot(max(qx, 0.0), max(qy, 0.0))
    return outside if outside > 0 else max(qx, qy)


_AREA_PARAMS: dict[int, tuple[FieldGeometry, tuple[float, bool, float, float, float, float]]] = {}


def defense_area_params(field: FieldGeometry) -> tuple[float, bool, float, float, float, float]:
    """The numbers :func:`defense_area_distance` needs, after ``side``.

    Cached by identity: hashing a frozen dataclass costs more than the distance.
    """
    hit = _AREA_PARAMS.get(id(field))
    if hit is None or hit[0] is not field:
        params = (
            float(field.half_length),
            field.defense_area == "quarter_circles",
            float(field.defense_radius),
            float(field.defense_stretch),
            float(field.defense_width),
            float(field.defense_depth),
        )
        hit = _AREA_PARAMS[id(field)] = (field, params)
    return hit[1]


def distance_to_defense_area(p: Point, field: FieldGeometry = FIELD_2015, side: int = 1) -> float:
    """Signed distance from ``p`` to the defense area of the goal at ``side``.

    Negative inside. The 2015 area is the set of points within
    ``defense_radius`` of the segment joining (goal line, +-stretch/2), cut
    by the goal line; the Division B area is a rectangle.
    """
    return defense_area_distance(float(p[0]), float(p[1]), side, *defense_area_params(field))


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

    Legal: finite, at least ``rules.free_kick_line_distance`` inside the field lines,
    and at least ``rules.free_kick_defense_distance`` from both defense areas.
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
        if d < 0.0:
            return (
                f"ball position ({x:g}, {y:g}) is inside a defense area; "
                f"a free kick must be at least {rules.free_kick_defense_distance:g} m away"
            )
        if d < rules.free_kick_defense_distance - 1e-9:
            return (
                f"ball position ({x:g}, {y:g}) is {max(d, 0.0):.2f} m from a defense area; "
                f"a free kick must be at least {rules.free_kick_defense_distance:g} m away"
            )
    inside = min(field.half_length - abs(x), field.half_width - abs(y))
    if inside < rules.free_kick_line_distance - 1e-9:
        return (
            f"ball position ({x:g}, {y:g}) is {inside:.2f} m from a field line; "
            f"a free kick is taken at least {rules.free_kick_line_distance:g} m inside the field"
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

    The default is the 32-point study grid of ``docs/free-kick-plans.md``.
    """
    xs = np.arange(x_range[0], x_range[1] + 1e-9, step)
    ys = np.arange(y_range[0], y_range[1] + 1e-9, step)
    pts = np.array([(x, y) for x in xs for y in ys])
    keep = [is_legal_free_kick_spot(q, field, rules) for q in pts]
    return pts[np.array(keep, dtype=bool)]


@kernel
def _interval_ends(
    ox: float, oy: float, cx: float, cy: float, r: float, gx: float
) -> tuple[float, float]:
    """Goal-line ends (low, high) of the shadow of the disc (cx, cy, r) seen from (ox, oy)."""
    dx, dy = cx - ox, cy - oy
    dist = math.hypot(dx, dy)
    centre = math.atan2(dy, dx)
    half_ang = math.asin(min(1.0, r / dist))
    a = centre - half_ang
    c_a = math.cos(a)
    t = (gx - ox) / c_a if abs(c_a) > 1e-12 else -1.0
    y1 = oy + t * math.sin(a) if t > 0 else math.copysign(1e9, math.sin(a))
    a = centre + half_ang
    c_a = math.cos(a)
    t = (gx - ox) / c_a if abs(c_a) > 1e-12 else -1.0
    y2 = oy + t * math.sin(a) if t > 0 else math.copysign(1e9, math.sin(a))
    return (y1, y2) if y1 <= y2 else (y2, y1)


@kernel
def free_intervals(
    ox: float, oy: float, obs: np.ndarray, r: float, gx: float, half: float, side: int
) -> tuple[np.ndarray, int]:
    """Open goal-line intervals from (ox, oy) as rows of a (N + 1, 2) array, and their count.

    Gaps between shadows sorted by their low end, left to right, unfiltered.
    The one implementation behind every open-goal query (compiled: defenses ask
    it for every opponent at every frame, the receiver choice for hundreds of
    candidate points).
    """
    free = np.empty((obs.shape[0] + 1, 2))
    if side * (gx - ox) <= 1e-6:
        return free, 0
    lo = np.empty(obs.shape[0])
    hi = np.empty(obs.shape[0])
    n = 0
    for k in range(obs.shape[0]):
        cx, cy = obs[k, 0], obs[k, 1]
        dx = cx - ox
        if math.hypot(dx, cy - oy) <= r:
            return free, 0  # origin is inside an obstacle's shadow disc
        if side * dx <= 0 or side * (gx - cx) < -r:
            continue  # behind the origin or behind the goal line
        a, b = _interval_ends(ox, oy, cx, cy, r, gx)
        # insertion sort by (low, high): at most a dozen shadows
        j = n
        while j > 0 and (lo[j - 1] > a or (lo[j - 1] == a and hi[j - 1] > b)):
            lo[j], hi[j] = lo[j - 1], hi[j - 1]
            j -= 1
        lo[j], hi[j] = a, b
        n += 1
    m = 0
    cur = -half
    for k in range(n):
        if hi[k] <= cur:
            continue
        if lo[k] > cur:
            free[m, 0], free[m, 1] = cur, min(lo[k], half)
            m += 1
        cur = max(cur, hi[k])
        if cur >= half:
            break
    if cur < half:
        free[m, 0], free[m, 1] = cur, half
        m += 1
    return free, m


@kernel
def widest_angle(
    ox: float, oy: float, obs: np.ndarray, r: float, gx: float, half: float, side: int
) -> float:
    """Widest angle an open interval subtends at (ox, oy); 0 if none."""
    free, m = free_intervals(ox, oy, obs, r, gx, half, side)
    dx = gx - ox
    best = 0.0
    for k in range(m):
        lo, hi = free[k, 0], free[k, 1]
        if hi - lo > 1e-6:
            d = abs(math.atan2(hi - oy, dx) - math.atan2(lo - oy, dx))
            d = min(d, 2 * math.pi - d)
            best = max(best, d)
    return best


@kernel
def _widest_angles(
    px: np.ndarray, py: np.ndarray, obs: np.ndarray, r: float, gx: float, half: float, side: int
) -> np.ndarray:
    out = np.empty(px.shape[0])
    for i in range(px.shape[0]):
        out[i] = widest_angle(px[i], py[i], obs, r, gx, half, side)
    return out


def _obstacle_array(obstacles: np.ndarray | Sequence[Sequence[float]]) -> np.ndarray:
    """(N, 2) float64, C-contiguous: the kernels compile for that layout only."""
    obs = np.ascontiguousarray(obstacles, dtype=float)
    if obs.ndim != 2 or obs.shape[1] != 2:
        obs = obs.reshape(-1, 2)
    return obs


def _goal_view(
    obstacles: np.ndarray | Sequence[Sequence[float]],
    obstacle_radius: float,
    field: FieldGeometry,
    side: int,
    ball_radius: float,
) -> tuple[np.ndarray, float, float, float, int]:
    """The open-goal kernels' arguments after the origin: obstacles (N, 2), their
    shadow radius, the goal line's x, the half-width open to the ball's centre, side."""
    return (
        _obstacle_array(obstacles),
        obstacle_radius + ball_radius,
        side * field.half_length,
        field.goal_width / 2 - ball_radius,
        side,
    )


def open_goal_intervals(
    origin: Point,
    obstacles: np.ndarray | Sequence[Sequence[float]],
    obstacle_radius: float,
    field: FieldGeometry = FIELD_2015,
    side: int = 1,
    ball_radius: float = BALL.radius,
) -> list[tuple[float, float]]:
    """Open intervals of the goal mouth seen from ``origin``, widest first.

    Each interval is (y_low, y_high) on the goal line. An obstacle (robot
    centre, in ``obstacles`` (N, 2)) shadows the goal by its radius plus the
    ball radius; obstacles behind the origin or behind the goal line are
    ignored. Working in goal-line coordinates keeps the answer usable both
    as an aim point (interval midpoint) and as an angle (see
    :func:`open_goal_angle`).
    """
    free, m = free_intervals(
        float(origin[0]),
        float(origin[1]),
        *_goal_view(obstacles, obstacle_radius, field, side, ball_radius),
    )
    iv = [(a, b) for a, b in free[:m].tolist() if b - a > 1e-6]
    iv.sort(key=lambda ab: ab[1] - ab[0], reverse=True)
    return iv


def interval_angle(
    origin: Point, interval: tuple[float, float], field: FieldGeometry = FIELD_2015, side: int = 1
) -> float:
    """Angle (rad) that a goal-line interval subtends at ``origin``."""
    ox, oy = float(origin[0]), float(origin[1])
    dx = side * field.half_length - ox
    d = abs(math.atan2(interval[1] - oy, dx) - math.atan2(interval[0] - oy, dx))
    return min(d, 2 * math.pi - d)


def open_goal_angle(
    origin: Point,
    obstacles: np.ndarray | Sequence[Sequence[float]],
    obstacle_radius: float,
    field: FieldGeometry = FIELD_2015,
    side: int = 1,
    ball_radius: float = BALL.radius,
) -> float:
    """Widest open angle on the goal from ``origin`` (rad); 0 if none."""
    return widest_angle(
        float(origin[0]),
        float(origin[1]),
        *_goal_view(obstacles, obstacle_radius, field, side, ball_radius),
    )


def open_goal_angles(
    px: np.ndarray,
    py: np.ndarray,
    obstacles: np.ndarray | Sequence[Sequence[float]],
    obstacle_radius: float,
    field: FieldGeometry = FIELD_2015,
    side: int = 1,
    ball_radius: float = BALL.radius,
) -> np.ndarray:
    """:func:`open_goal_angle` for many origins (x and y arrays) in one call."""
    return _widest_angles(
        np.ascontiguousarray(px, dtype=float),
        np.ascontiguousarray(py, dtype=float),
        *_goal_view(obstacles, obstacle_radius, field, side, ball_radius),
    )
