"""Which receiver, where, and how hard: the kicker's pass decision.

The paper's kicker "passes to the best potential target robot at the best
computed location within a fixed radius of x_i^f". Candidates are the
centre and two rings (``RECEIVE_RADIUS`` / 2 and ``RECEIVE_RADIUS``) of the
disc around each receiver's plan target, minus points that are off the
field, near the defense area or too close to the ball. Each candidate is
scored, for a pass kicked now at the speed that makes the ball arrive at
``PASS_ARRIVE_SPEED`` (two-phase model, capped at the legal maximum):

    score = sigmoid(lane / TIME_SCALE)          # no defender reaches the path first
          * sigmoid(slack / TIME_SCALE)         # the receiver is there in time
          * angle / (angle + ANGLE_HALF)        # open goal angle from the point
          * exp(-shot_distance / SHOT_SCALE)    # a shorter shot is a better shot

``lane`` is the smallest (defender time - ball time) over the sampled ball
path and all blue robots, defender time from
:func:`fkmujoco.skills.intercept.time_to_reach` plus ``DEFENDER_REACTION``;
``slack`` is ball arrival time minus the receiver's time to the point. The
sigmoids turn time margins into soft success chances (one ``TIME_SCALE`` of
margin ~ 73%), the other two factors rate the shot. Scores are in [0, 1).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from fkmujoco.constants import BALL, CONTROL_DT, FIELD_2015, ROBOT, RULES, FieldGeometry
from fkmujoco.geometry import distance_to_defense_area, goal_center, open_goal_angle
from fkmujoco.skills.ball_model import DEFAULT_BALL_MODEL, BallModel
from fkmujoco.skills.intercept import BALL_REACH, ROBOT_MAX_ACCEL, ROBOT_MAX_SPEED, time_to_reach
from fkmujoco.state import Snapshot

RECEIVE_RADIUS = 0.5
"""m: the paper's 'fixed radius' around each target; about one second of a robot's run."""
RING_POINTS = (6, 12)
"""Candidates on the half-radius and full-radius rings (plus the centre): 19 per receiver."""
PASS_ARRIVE_SPEED = 2.5
"""m/s at the receiver: trappable by the dribbler (it held 4 m/s) yet quick over the lane."""
MAX_PASS_SPEED = min(RULES.max_ball_speed, ROBOT.kick_speed_max)
MIN_PASS_DISTANCE = 0.6
"""m: a closer point is not a pass (the setup rule keeps receivers 0.6 m from the ball)."""
RECEIVE_AREA_CLEARANCE = ROBOT.radius + 2 * BALL.radius + 0.02
"""m: the ball must be received outside the defense area with room for the robot's mouth."""
DEFENDER_REACTION = 0.1
"""s: defenders start after they see the kick (vision latency plus one decision)."""
TIME_SCALE = 0.1
"""s: a 0.1 s margin is a few centimetres of robot travel, about the model's error."""
ANGLE_HALF = math.radians(5.0)
"""rad: a 5 deg open angle rates half of a wide-open goal."""
SHOT_SCALE = 4.0
"""m: shot quality falls by e over 4 m (slower ball, more time for the goalie)."""


@dataclass(frozen=True)
class PassChoice:
    """The chosen pass; ``receiver`` indexes the receivers passed in."""

    receiver: int
    robot: int
    point: np.ndarray
    pass_speed: float
    score: float
    lane: float
    slack: float
    open_angle: float
    shot_distance: float


def candidate_points(
    centre: np.ndarray,
    ball_xy: np.ndarray,
    radius: float = RECEIVE_RADIUS,
    field: FieldGeometry = FIELD_2015,
) -> np.ndarray:
    """Legal candidate receive points of the disc around ``centre``, (N, 2)."""
    c = np.asarray(centre, dtype=float)[:2]
    pts = [c]
    for k, n in enumerate(RING_POINTS, start=1):
        r = radius * k / len(RING_POINTS)
        a = np.arange(n) * 2 * math.pi / n
        pts.extend(c + r * np.stack([np.cos(a), np.sin(a)], axis=1))
    pts = np.array(pts)
    b = np.asarray(ball_xy, dtype=float)[:2]
    m = ROBOT.radius
    keep = [
        abs(p[0]) <= field.half_length - m
        and abs(p[1]) <= field.half_width - m
        and distance_to_defense_area(p, field, 1) >= RECEIVE_AREA_CLEARANCE
        and distance_to_defense_area(p, field, -1) >= RECEIVE_AREA_CLEARANCE
        and float(np.hypot(*(p - b))) >= MIN_PASS_DISTANCE
        for p in pts
    ]
    return pts[np.array(keep, dtype=bool)]


def score_points(
    points: np.ndarray,
    ball_xy: np.ndarray,
    receiver_xy: np.ndarray,
    receiver_vel: np.ndarray,
    defenders_xy: np.ndarray,
    defenders_vel: np.ndarray,
    field: FieldGeometry = FIELD_2015,
    model: BallModel = DEFAULT_BALL_MODEL,
    v_max: float = ROBOT_MAX_SPEED,
    a_max: float = ROBOT_MAX_ACCEL,
) -> dict[str, np.ndarray]:
    """Score terms for passes from ``ball_xy`` to each of ``points`` (N, 2)."""
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    b = np.asarray(ball_xy, dtype=float)[:2]
    n = len(pts)
    delta = pts - b
    dist = np.hypot(delta[:, 0], delta[:, 1])
    u = delta / np.maximum(dist, 1e-9)[:, None]
    speed = np.array([model.kick_speed_for(d, PASS_ARRIVE_SPEED, MAX_PASS_SPEED) for d in dist])
    t_arr = np.array([model.time_to_distance(d, v) for d, v in zip(dist, speed, strict=True)])
    finite = np.isfinite(t_arr)
    t_end = float(np.max(t_arr[finite])) if finite.any() else 0.0
    tk = np.arange(0.0, t_end + CONTROL_DT, CONTROL_DT)
    path_d = np.stack([model.distance_at(tk, v) for v in speed])  # (n, K)
    path_d = np.minimum(path_d, dist[:, None])
    path = b + path_d[..., None] * u[:, None, :]  # (n, K, 2)
    live = tk[None, :] <= np.where(finite, t_arr, -1.0)[:, None]
    flat = path.reshape(-1, 2)
    lane = np.full(n, np.inf)
    defs = np.asarray(defenders_xy, dtype=float).reshape(-1, 2)
    dvel = np.asarray(defenders_vel, dtype=float).reshape(-1, 2)
    for p, v in zip(defs, dvel, strict=True):
        t_def = time_to_reach(p, v, flat, v_max, a_max, BALL_REACH).reshape(path_d.shape)
        margin = np.where(live, t_def + DEFENDER_REACTION - tk[None, :], np.inf)
        lane = np.minimum(lane, margin.min(axis=1))
    lane = np.where(finite, lane, -np.inf)
    t_recv = time_to_reach(receiver_xy, receiver_vel, pts, v_max, a_max, BALL_REACH)
    slack = np.where(finite, t_arr - t_recv, -np.inf)
    angle = np.array([open_goal_angle(p, defs, ROBOT.radius, field) for p in pts])
    shot = np.hypot(*(goal_center(field) - pts).T)
    score = (
        _sigmoid(lane / TIME_SCALE)
        * _sigmoid(slack / TIME_SCALE)
        * angle
        / (angle + ANGLE_HALF)
        * np.exp(-shot / SHOT_SCALE)
    )
    return {
        "score": score,
        "lane": lane,
        "slack": slack,
        "angle": angle,
        "shot": shot,
        "speed": speed,
        "t_arrive": t_arr,
    }


def _sigmoid(x: np.ndarray) -> np.ndarray:
    return 0.5 * (1.0 + np.tanh(0.5 * np.clip(x, -50, 50)))


def choose_receiver(
    snapshot: Snapshot,
    receivers: Sequence[int],
    targets: np.ndarray,
    radius: float = RECEIVE_RADIUS,
    field: FieldGeometry = FIELD_2015,
    model: BallModel = DEFAULT_BALL_MODEL,
) -> PassChoice | None:
    """Best (receiver, point, pass speed, score) for a pass kicked now.

    ``receivers`` are the yellow robot indices of the plan's receivers and
    ``targets`` (len(receivers), 2) their concrete plan targets. Defenders
    are all blue robots. None if no receiver has a legal candidate point.
    """
    pose, vel = snapshot.robot_pose, snapshot.robot_vel
    ball = np.asarray(snapshot.ball_xy, dtype=float)
    defs = pose[6:12, :2]
    dvel = vel[6:12, :2]
    best: PassChoice | None = None
    for k, (robot, target) in enumerate(zip(receivers, np.asarray(targets), strict=True)):
        pts = candidate_points(target, ball, radius, field)
        if not len(pts):
            continue
        s = score_points(pts, ball, pose[robot, :2], vel[robot, :2], defs, dvel, field, model)
        j = int(np.argmax(s["score"]))
        if best is None or s["score"][j] > best.score:
            best = PassChoice(
                receiver=k,
                robot=int(robot),
                point=pts[j].copy(),
                pass_speed=float(s["speed"][j]),
                score=float(s["score"][j]),
                lane=float(s["lane"][j]),
                slack=float(s["slack"][j]),
                open_angle=float(s["angle"][j]),
                shot_distance=float(s["shot"][j]),
            )
    return best
