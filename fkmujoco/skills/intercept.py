"""When can a robot be where the ball will be?

Time-to-reach is a 1-D bang-bang model along the straight line to the
point: the robot keeps the component of its velocity toward the point
(braking first if it moves away), accelerates at ``a_max`` up to ``v_max``
and arrives at whatever speed it has (an interceptor does not need to stop
on the spot). The sideways component of the current velocity is ignored,
so a robot moving sideways is rated slightly too quick; at SSL speeds that
is a few centimetres and keeps the model one closed form, cheap enough to
evaluate for every defender at every frame of a predicted ball path.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from fkmujoco.constants import BALL, CONTROL_DT, FIELD_2015, ROBOT, FieldGeometry
from fkmujoco.geometry import py_hypot
from fkmujoco.jit import kernel
from fkmujoco.skills.ball_model import DEFAULT_BALL_MODEL, STOPPED_SPEED, BallModel

ROBOT_MAX_SPEED = 3.0
"""m/s: the paper's robots move 'at over 3 m/s'; below ROBOT's 3.8 m/s forward rim limit."""
ROBOT_MAX_ACCEL = 3.0
"""m/s^2: below the ~3.5 m/s^2 sideways traction limit of ROBOT (worst direction)."""
BALL_REACH = ROBOT.radius + BALL.radius
"""A robot touches the ball once its centre is this close to the ball centre."""
INTERCEPT_HORIZON = 5.0
"""s: predictions further ahead are too uncertain (bounces, other robots)."""


def time_to_reach(
    robot_xy: np.ndarray,
    robot_vel: np.ndarray,
    targets: np.ndarray,
    v_max: float = ROBOT_MAX_SPEED,
    a_max: float = ROBOT_MAX_ACCEL,
    reach: float = 0.0,
) -> np.ndarray:
    """Seconds for a robot to bring its centre within ``reach`` of each target.

    ``targets`` is (2,) or (N, 2); the result has shape () or (N,).
    """
    p = np.asarray(robot_xy, dtype=float)[:2]
    v = np.asarray(robot_vel, dtype=float)[:2]
    q = np.asarray(targets, dtype=float)
    delta = q - p
    dist = np.hypot(delta[..., 0], delta[..., 1])
    with np.errstate(invalid="ignore", divide="ignore"):
        u = np.where(dist[..., None] > 1e-9, delta / dist[..., None], 0.0)
    along = np.clip(u @ v, -v_max, v_max)
    d = np.maximum(dist - reach, 0.0)
    # moving away: brake to zero first (time and ground lost)
    t_brake = np.where(along < 0, -along / a_max, 0.0)
    d = d + np.where(along < 0, along * along / (2 * a_max), 0.0)
    u0 = np.maximum(along, 0.0)
    d_ramp = (v_max * v_max - u0 * u0) / (2 * a_max)
    t_short = (-u0 + np.sqrt(u0 * u0 + 2 * a_max * d)) / a_max
    t_long = (v_max - u0) / a_max + (d - d_ramp) / v_max
    t = t_brake + np.where(d <= d_ramp, t_short, t_long)
    return np.where(dist <= reach, 0.0, t)


@dataclass(frozen=True)
class Intercept:
    """Where and when the robot meets the ball.

    ``feasible`` False means the robot cannot catch the ball inside the
    horizon or before it leaves the field; ``point`` is then the ball's last
    predicted in-field position (where it comes to rest if it stops on the
    field) and ``t`` the robot's time to get there.
    """

    point: np.ndarray
    t: float
    feasible: bool
    ball_time: float


def ball_path(
    ball_xy: np.ndarray,
    ball_vel: np.ndarray,
    model: BallModel = DEFAULT_BALL_MODEL,
    fresh: bool = False,
    kick_speed: float | None = None,
    horizon: float = INTERCEPT_HORIZON,
    dt: float = CONTROL_DT,
    field: FieldGeometry = FIELD_2015,
) -> tuple[np.ndarray, np.ndarray]:
    """Sampled future ball positions (N, 2) and their times (N,), on-field only.

    Starts at t = 0 (the ball now). Stops at the horizon, when the ball
    comes to rest, or when it leaves the field.
    """
    b = np.asarray(ball_xy, dtype=float)[:2]
    v = np.asarray(ball_vel, dtype=float)[:2]
    speed = float(np.hypot(*v))
    if speed < STOPPED_SPEED:
        return b[None, :].copy(), np.zeros(1)
    t_end = min(horizon, model.stop_time(speed, fresh, kick_speed))
    n = max(int(math.ceil(t_end / dt)), 1)
    times = np.linspace(0.0, t_end, n + 1)
    pts, _ = model.predict(b, v, times, fresh, kick_speed)
    inside = (np.abs(pts[:, 0]) <= field.half_length + BALL.radius) & (
        np.abs(pts[:, 1]) <= field.half_width + BALL.radius
    )
    if not inside.all():
        last = int(np.argmin(inside))  # first outside sample
        keep = max(last, 1)
        pts, times = pts[:keep], times[:keep]
    return pts, times


def _reach_time_xy(
    rx: float,
    ry: float,
    vx: float,
    vy: float,
    qx: float,
    qy: float,
    v_max: float,
    a_max: float,
    reach: float,
) -> float:
    """:func:`time_to_reach` for one target, in floats."""
    dx, dy = qx - rx, qy - ry
    dist = math.hypot(dx, dy)
    if dist <= reach:
        return 0.0
    if dist > 1e-9:
        along = (dx / dist) * vx + (dy / dist) * vy
        along = min(max(along, -v_max), v_max)
    else:
        along = 0.0
    d = max(dist - reach, 0.0)
    t_brake = 0.0
    if along < 0:
        t_brake = -along / a_max
        d = d + along * along / (2 * a_max)
    u0 = max(along, 0.0)
    d_ramp = (v_max * v_max - u0 * u0) / (2 * a_max)
    if d <= d_ramp:
        return t_brake + (-u0 + math.sqrt(u0 * u0 + 2 * a_max * d)) / a_max
    return t_brake + ((v_max - u0) / a_max + (d - d_ramp) / v_max)


@kernel
def _reach_time_py(
    rx: float,
    ry: float,
    vx: float,
    vy: float,
    qx: float,
    qy: float,
    v_max: float,
    a_max: float,
    reach: float,
) -> float:
    """:func:`_reach_time_xy` compiled, the same expressions in the same order (and
    Python's hypot, :func:`~fkmujoco.geometry.py_hypot`): for compiled callers that
    must give :func:`intercept`'s answers bit for bit."""
    dx, dy = qx - rx, qy - ry
    dist = py_hypot(dx, dy)
    if dist <= reach:
        return 0.0
    if dist > 1e-9:
        along = (dx / dist) * vx + (dy / dist) * vy
        along = min(max(along, -v_max), v_max)
    else:
        along = 0.0
    d = max(dist - reach, 0.0)
    t_brake = 0.0
    if along < 0:
        t_brake = -along / a_max
        d = d + along * along / (2 * a_max)
    u0 = max(along, 0.0)
    d_ramp = (v_max * v_max - u0 * u0) / (2 * a_max)
    if d <= d_ramp:
        return t_brake + (-u0 + math.sqrt(u0 * u0 + 2 * a_max * d)) / a_max
    return t_brake + ((v_max - u0) / a_max + (d - d_ramp) / v_max)


@kernel
def _reach_time(
    rx: float,
    ry: float,
    vx: float,
    vy: float,
    qx: float,
    qy: float,
    v_max: float,
    a_max: float,
    reach: float,
) -> float:
    """:func:`time_to_reach` of one target, compiled: shared by the kernels that walk a
    ball path, so they agree bit for bit."""
    dx, dy = qx - rx, qy - ry
    dist = math.hypot(dx, dy)
    if dist <= reach:
        return 0.0
    along = dx / dist * vx + dy / dist * vy if dist > 1e-9 else 0.0
    along = min(max(along, -v_max), v_max)
    d = max(dist - reach, 0.0)
    t_brake = 0.0
    if along < 0:  # moving away: brake to zero first (time and ground lost)
        t_brake = -along / a_max
        d = d + along * along / (2 * a_max)
        along = 0.0
    u2 = along * along
    d_ramp = (v_max * v_max - u2) / (2 * a_max)
    if d <= d_ramp:
        t = (math.sqrt(u2 + 2 * a_max * d) - along) / a_max
    else:
        t = (v_max - along) / a_max + (d - d_ramp) / v_max
    return t_brake + t


@kernel
def _first_reached(
    rx: float,
    ry: float,
    vx: float,
    vy: float,
    px: np.ndarray,
    py: np.ndarray,
    times: np.ndarray,
    v_max: float,
    a_max: float,
    reach: float,
    delay: float,
) -> tuple[int, float]:
    """First path sample the robot reaches no later than the ball (-1 if none), and the
    robot's time (:func:`time_to_reach` + ``delay``) to that sample, or to the last one.

    Compiled and stopping at the first hit: the interceptor and the goalie ask this for a
    path of up to 300 samples at every frame, where numpy's per-call overhead was most of
    the cost.
    """
    t = 0.0
    for i in range(px.shape[0]):
        t = _reach_time(rx, ry, vx, vy, px[i], py[i], v_max, a_max, reach) + delay
        if t <= times[i]:
            return i, t
    return -1, t


class _Scratch:
    """Reused work arrays for :func:`reach_times_grid`: fresh ~100 kB temporaries cost more
    (page faults of a trimmed heap) than the arithmetic on them."""

    def __init__(self) -> None:
        self.size = 0
        self.f: list[np.ndarray] = []
        self.b: np.ndarray = np.zeros(0, bool)

    def get(self, shape: tuple[int, ...]) -> tuple[list[np.ndarray], np.ndarray]:
        n = math.prod(shape)
        if n > self.size:
            self.size = max(n, 2 * self.size)
            self.f = [np.empty(self.size) for _ in range(7)]
            self.b = np.empty(self.size, bool)
        return [a[:n].reshape(shape) for a in self.f], self.b[:n].reshape(shape)


_SCRATCH = _Scratch()


def reach_times_grid(
    rx: np.ndarray | float,
    ry: np.ndarray | float,
    vx: np.ndarray | float,
    vy: np.ndarray | float,
    qx: np.ndarray,
    qy: np.ndarray,
    v_max: float = ROBOT_MAX_SPEED,
    a_max: float = ROBOT_MAX_ACCEL,
    reach: float = 0.0,
    scratch: bool = False,
) -> np.ndarray:
    """:func:`time_to_reach` for robots and targets given as broadcasting x/y arrays.

    E.g. robots (D, 1) against targets (S,) give all (D, S) times in one pass. The
    same model and formulas as :func:`time_to_reach` (agrees to rounding, ~1e-16 s),
    written for large grids: no ``np.where`` or ``np.hypot`` (both several times slower
    than arithmetic), the ramp/cruise branches in one formula, every operation in
    place on reused work arrays. ``scratch=True`` returns one of those work arrays
    (valid until the next call; saves the copy).
    """
    shape = np.broadcast_shapes(np.shape(rx), np.shape(ry), np.shape(qx), np.shape(qy))
    (dx, dy, dist, along, t, tl, tb), short = _SCRATCH.get(shape)
    np.subtract(qx, rx, out=dx)
    np.subtract(qy, ry, out=dy)
    np.multiply(dx, dx, out=dist)
    np.multiply(dy, dy, out=tl)
    dist += tl
    np.sqrt(dist, out=dist)
    np.multiply(dx, vx, out=along)
    np.multiply(dy, vy, out=tl)
    along += tl
    dmin = float(dist.min())
    if dmin > 1e-9:
        along /= dist
    else:  # u = 0 at the robot itself
        along /= np.where(dist > 1e-9, dist, math.inf)
    if np.max(np.square(vx) + np.square(vy)) >= (v_max * (1.0 - 1e-9)) ** 2:
        np.clip(along, -v_max, v_max, out=along)  # else |along| < v_max: a no-op
    d = np.subtract(dist, reach, out=dx)
    if dmin <= reach:
        np.maximum(d, 0.0, out=d)
    braking = bool(along.min() < 0)
    if braking:  # moving away: brake to zero first (time and ground lost)
        back = np.minimum(along, 0.0, out=dy)
        np.divide(back, -a_max, out=tb)
        back *= back
        back /= 2 * a_max
        d += back
        np.maximum(along, 0.0, out=along)
    u0 = along
    u2 = np.multiply(u0, u0, out=dy)
    d_ramp = np.subtract(v_max * v_max, u2, out=tl)
    d_ramp /= 2 * a_max
    # accelerate over min(d, d_ramp), cruise at v_max over the rest: one formula for
    # both branches of time_to_reach (the ramp's end speed is v_max to rounding)
    np.minimum(d, d_ramp, out=t)
    d -= t
    t *= 2 * a_max
    t += u2
    np.sqrt(t, out=t)
    t -= u0
    t /= a_max
    d /= v_max  # d - min(d, d_ramp) >= 0
    t += d
    if braking:
        t += tb
    if dmin <= reach:
        np.greater(dist, reach, out=short)
        t *= short
    return t if scratch else t.copy()


def _exit_distance(bx: float, by: float, ux: float, uy: float, hx: float, hy: float) -> float:
    """Distance along the ray from (bx, by) in direction (ux, uy) to leave |x|<=hx, |y|<=hy."""
    d = math.inf
    if ux > 0:
        d = (hx - bx) / ux
    elif ux < 0:
        d = (-hx - bx) / ux
    if uy > 0:
        d = min(d, (hy - by) / uy)
    elif uy < 0:
        d = min(d, (-hy - by) / uy)
    return d


_PATH_CACHE: list = []
"""[key, path] of the last :func:`_sampled_path`: the goalie and the interceptor of a
frame predict the same ball."""


def _path_setup(
    bx: float,
    by: float,
    vx: float,
    vy: float,
    speed: float,
    model: BallModel,
    fresh: bool,
    kick_speed: float | None,
    horizon: float,
) -> tuple[float, float, float, float, bool, float, int, float]:
    """(ux, uy, v_switch, t_end, rolling only, roll_decel / 2, samples - 1, step) of the
    sampled path: what :func:`_sampled_path` and :func:`_rolling_intercept` share."""
    ux, uy = vx / speed, vy / speed
    vs, t1, _ = model._phases(speed, fresh, kick_speed)
    t_roll = vs / model.roll_decel
    t_end = min(horizon, t1 + t_roll)
    rolling_only = t1 == 0.0 and t_end <= t_roll
    half_a = 0.5 * model.roll_decel
    n = max(int(math.ceil(t_end / CONTROL_DT)), 1)
    step = t_end / n
    return ux, uy, vs, t_end, rolling_only, half_a, n, step


def _sampled_path(
    bx: float,
    by: float,
    speed: float,
    model: BallModel,
    fresh: bool,
    kick_speed: float | None,
    setup: tuple,
    hx: float,
    hy: float,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(times, x, y) of :func:`ball_path` as separate arrays, for a ball on the field
    (``setup`` from :func:`_path_setup`, the field as ``hx``, ``hy``).

    Only the samples up to the first one off the field are computed (the exit
    time is known in closed form). The arrays are shared: do not modify them.
    """
    ux, uy, vs, t_end, rolling_only, half_a, n, step = setup
    if rolling_only:
        return _rolling_path(bx, by, ux, uy, vs, half_a, step, t_end, n, hx, hy)
    # samples up to just past the field exit suffice: the path is cut at the first one outside
    m = n
    t_exit = model.time_to_distance(
        _exit_distance(bx, by, ux, uy, hx, hy) + 1e-6, speed, fresh, kick_speed
    )
    if t_exit / step + 2.0 < n:
        m = int(math.ceil(t_exit / step)) + 2
    while True:
        times = np.arange(m + 1, dtype=float) * step
        if m == n:
            times[-1] = t_end
        dist = model.distance_at(times, speed, fresh, kick_speed)
        px, py = bx + dist * ux, by + dist * uy
        # the path starts on the field and is straight: it leaves across the side it heads to
        if ux > 0:
            out = px > hx
        elif ux < 0:
            out = px < -hx
        else:
            out = None
        if uy != 0:
            out_y = py > hy if uy > 0 else py < -hy
            out = out_y if out is None else out | out_y
        k = int(out.argmax()) if out is not None else 0
        if out is not None and out[k]:
            keep = max(k, 1)
            px, py, times = px[:keep], py[:keep], times[:keep]
            break
        if m == n:
            break
        m = n  # the exit bound was too tight (should not happen): the whole path
    return times, px, py


@kernel
def _rolling_path(
    bx: float,
    by: float,
    ux: float,
    uy: float,
    vs: float,
    half_a: float,
    step: float,
    t_end: float,
    n: int,
    hx: float,
    hy: float,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """:func:`_sampled_path` for a ball that only rolls (``model.distance_at`` with
    t1 = d1 = 0): samples k * step (the last at t_end) up to the first one outside
    |x| <= hx, |y| <= hy, which is dropped unless it is the first. Same arithmetic
    as the array version, without its dozen numpy calls per frame. :func:`intercept`
    now walks such a path with :func:`_rolling_intercept`; this stays as its reference
    (tests/test_skills_intercept_kernel.py) and as :func:`_sampled_path`'s rolling case."""
    times = np.empty(n + 1)
    px = np.empty(n + 1)
    py = np.empty(n + 1)
    for i in range(n + 1):
        t = t_end if i == n else i * step
        d = vs * t - half_a * t * t
        x, y = bx + d * ux, by + d * uy
        times[i], px[i], py[i] = t, x, y
        if (
            (ux > 0 and x > hx)
            or (ux < 0 and x < -hx)
            or (uy > 0 and y > hy)
            or (uy < 0 and y < -hy)
        ):
            keep = max(i, 1)
            return times[:keep], px[:keep], py[:keep]
    return times, px, py


@kernel
def _rolling_intercept(
    rx: float,
    ry: float,
    vx: float,
    vy: float,
    bx: float,
    by: float,
    ux: float,
    uy: float,
    vs: float,
    half_a: float,
    step: float,
    t_end: float,
    n: int,
    hx: float,
    hy: float,
    v_max: float,
    a_max: float,
    reach: float,
    delay: float,
) -> tuple[int, int, float, float, float, float]:
    """:func:`_rolling_path` then :func:`_first_reached` in one pass, without the path
    arrays: the interceptor predicts a new ball every frame, so the arrays were built
    and dropped each time. The same samples and reach times, bit for bit.

    Returns (first sample reached or -1, samples on the field, that sample's or the
    last one's x, y and ball time, the robot's time to it).
    """
    t_r = 0.0
    x = y = t = 0.0
    for i in range(n + 1):
        ti = t_end if i == n else i * step
        d = vs * ti - half_a * ti * ti
        xi, yi = bx + d * ux, by + d * uy
        if i > 0 and (  # sample 0 is the ball, on the field: _rolling_path keeps it too
            (ux > 0 and xi > hx)
            or (ux < 0 and xi < -hx)
            or (uy > 0 and yi > hy)
            or (uy < 0 and yi < -hy)
        ):
            return -1, i, x, y, t, t_r
        x, y, t = xi, yi, ti
        t_r = _reach_time(rx, ry, vx, vy, xi, yi, v_max, a_max, reach) + delay
        if t_r <= ti:
            return i, i + 1, x, y, t, t_r
    return -1, n + 1, x, y, t, t_r


@kernel
def intercept_rolling(
    rx: float,
    ry: float,
    rvx: float,
    rvy: float,
    bx: float,
    by: float,
    vx: float,
    vy: float,
    model: tuple,
    limits: tuple,
) -> tuple[float, float, float, bool, float]:
    """:func:`intercept` as the defenders call it (``fresh=False``, no kick speed: a
    ball that only rolls), compiled: (point x, point y, t, feasible, ball_time), the
    same arithmetic bit for bit. ``model`` is (slide_decel, roll_decel) of the ball
    model, ``limits`` :func:`intercept_limits` (v_max, a_max, reach, horizon, delay,
    the field's half length and width plus the ball's radius, STOPPED_SPEED, dt)."""
    slide_decel, roll_decel = model
    v_max, a_max, reach, horizon, delay, hx, hy, stopped, dt = limits
    speed = py_hypot(vx, vy)
    if speed < stopped or abs(bx) > hx or abs(by) > hy:  # at rest, or already off the field
        t_r = _reach_time_py(rx, ry, rvx, rvy, bx, by, v_max, a_max, reach) + delay
        return bx, by, 0.0 if t_r <= 0.0 else t_r, True, 0.0
    # _path_setup with BallModel._phases of a ball that only rolls (v_switch = speed)
    ux, uy = vx / speed, vy / speed
    v0 = max(speed, 0.0)
    vs = v0
    t1 = (v0 - vs) / slide_decel
    t_roll = vs / roll_decel
    t_end = min(horizon, t1 + t_roll)
    half_a = 0.5 * roll_decel
    n = max(int(math.ceil(t_end / dt)), 1)
    step = t_end / n
    i, kept, x, y, ti, t_r = _rolling_intercept(
        rx, ry, rvx, rvy, bx, by, ux, uy, vs, half_a, step, t_end, n, hx, hy,
        v_max, a_max, reach, delay,
    )  # fmt: skip
    if i >= 0:
        return x, y, ti, True, ti
    if kept == 1:  # ball at rest: go to it
        return x, y, t_r, True, 0.0
    return x, y, t_r, False, ti


def intercept_limits(
    v_max: float = ROBOT_MAX_SPEED,
    a_max: float = ROBOT_MAX_ACCEL,
    reach: float = BALL_REACH,
    horizon: float = INTERCEPT_HORIZON,
    delay: float = 0.0,
    field: FieldGeometry = FIELD_2015,
) -> tuple:
    """:func:`intercept_rolling`'s ``limits``: :func:`intercept`'s defaults and the field
    as it reads them (read here, not in the kernel, so a changed value reaches it)."""
    return (
        float(v_max), float(a_max), float(reach), float(horizon), float(delay),
        field.half_length + BALL.radius, field.half_width + BALL.radius,
        float(STOPPED_SPEED), float(CONTROL_DT),
    )  # fmt: skip


def intercept(
    robot_xy: np.ndarray,
    robot_vel: np.ndarray,
    ball_xy: np.ndarray,
    ball_vel: np.ndarray,
    v_max: float = ROBOT_MAX_SPEED,
    a_max: float = ROBOT_MAX_ACCEL,
    reach: float = BALL_REACH,
    model: BallModel = DEFAULT_BALL_MODEL,
    fresh: bool = False,
    kick_speed: float | None = None,
    horizon: float = INTERCEPT_HORIZON,
    delay: float = 0.0,
    field: FieldGeometry = FIELD_2015,
) -> Intercept:
    """Earliest point of the ball's predicted path the robot reaches in time.

    ``delay`` (s) is added to the robot's time (reaction, vision latency).
    A stationary ball gives its own position and the robot's time to it.

    Same samples as :func:`ball_path` (every ``CONTROL_DT`` from now), but
    only those up to the first one off the field are computed (the exit time
    is known in closed form), in x/y arrays, and the path of the last ball is
    reused (goalie and interceptor of one frame), so a call costs ~15-25 us.
    """
    rx, ry = float(robot_xy[0]), float(robot_xy[1])
    rvx, rvy = float(robot_vel[0]), float(robot_vel[1])
    bx, by = float(ball_xy[0]), float(ball_xy[1])
    vx, vy = float(ball_vel[0]), float(ball_vel[1])
    speed = math.hypot(vx, vy)
    if speed < STOPPED_SPEED:
        t_r = _reach_time_xy(rx, ry, rvx, rvy, bx, by, v_max, a_max, reach) + delay
        return Intercept(np.array([bx, by]), 0.0 if t_r <= 0.0 else t_r, True, 0.0)
    hx, hy = field.half_length + BALL.radius, field.half_width + BALL.radius
    if abs(bx) > hx or abs(by) > hy:  # already off the field: the path is the ball now
        t_r = _reach_time_xy(rx, ry, rvx, rvy, bx, by, v_max, a_max, reach) + delay
        return Intercept(np.array([bx, by]), 0.0 if t_r <= 0.0 else t_r, True, 0.0)
    setup = _path_setup(bx, by, vx, vy, speed, model, fresh, kick_speed, horizon)
    if setup[4]:  # rolling only, the usual case after a kick: no path arrays
        ux, uy, vs, t_end, _, half_a, n, step = setup
        i, kept, x, y, ti, t_r = _rolling_intercept(
            rx, ry, rvx, rvy, bx, by, ux, uy, vs, half_a, step, t_end, n, hx, hy,
            v_max, a_max, reach, delay,
        )  # fmt: skip
        if i >= 0:
            return Intercept(np.array([x, y]), ti, True, ti)
        if kept == 1:  # ball at rest: go to it
            return Intercept(np.array([x, y]), t_r, True, 0.0)
        return Intercept(np.array([x, y]), t_r, False, ti)
    key = (bx, by, vx, vy, model, fresh, kick_speed, horizon, field)
    if _PATH_CACHE and _PATH_CACHE[0] == key:
        path = _PATH_CACHE[1]
    else:
        path = _sampled_path(bx, by, speed, model, fresh, kick_speed, setup, hx, hy)
        _PATH_CACHE[:] = [key, path]
    times, px, py = path
    i, t_r = _first_reached(rx, ry, rvx, rvy, px, py, times, v_max, a_max, reach, delay)
    if i >= 0:
        ti = float(times[i])
        return Intercept(np.array([px[i], py[i]]), ti, True, ti)
    if len(times) == 1:  # ball at rest: go to it
        return Intercept(np.array([px[0], py[0]]), t_r, True, 0.0)
    return Intercept(np.array([px[-1], py[-1]]), t_r, False, float(times[-1]))
