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
    """
    pts, times = ball_path(ball_xy, ball_vel, model, fresh, kick_speed, horizon, field=field)
    t_robot = time_to_reach(robot_xy, robot_vel, pts, v_max, a_max, reach) + delay
    ok = np.nonzero(t_robot <= times)[0]
    if len(ok):
        i = int(ok[0])
        return Intercept(pts[i].copy(), float(times[i]), True, float(times[i]))
    if len(times) == 1:  # ball at rest: go to it
        return Intercept(pts[0].copy(), float(t_robot[0]), True, 0.0)
    return Intercept(pts[-1].copy(), float(t_robot[-1]), False, float(times[-1]))


def reach_margin(
    robot_xy: np.ndarray,
    robot_vel: np.ndarray,
    path_pts: np.ndarray,
    path_times: np.ndarray,
    v_max: float = ROBOT_MAX_SPEED,
    a_max: float = ROBOT_MAX_ACCEL,
    reach: float = BALL_REACH,
    delay: float = 0.0,
) -> float:
    """min over the path of (robot time - ball time): below 0 the robot gets there first."""
    t_robot = time_to_reach(robot_xy, robot_vel, path_pts, v_max, a_max, reach) + delay
    return float(np.min(t_robot - path_times))
