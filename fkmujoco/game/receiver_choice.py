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
from dataclasses import dataclass, replace

import numpy as np

from fkmujoco.constants import BALL, CONTROL_DT, FIELD_2015, ROBOT, RULES, FieldGeometry
from fkmujoco.game.receiver_kernel import lane_margins, reach_times, segment_argmax
from fkmujoco.geometry import distance_to_defense_area, open_goal_angles
from fkmujoco.skills.ball_model import DEFAULT_BALL_MODEL, BallModel
from fkmujoco.skills.intercept import (
    BALL_REACH,
    ROBOT_MAX_ACCEL,
    ROBOT_MAX_SPEED,
    reach_times_grid,
)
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
    """The chosen pass; ``receiver`` indexes the receivers passed in. ``runner_up`` is
    the best score of any other receiver (-inf if there is none): how close the argmax
    was, for calibrating the score against outcomes (docs/reports/diagnostics.md)."""

    receiver: int
    robot: int
    point: np.ndarray
    pass_speed: float
    score: float
    lane: float
    slack: float
    open_angle: float
    shot_distance: float
    runner_up: float = -math.inf


_RING_OFFSETS: dict[float, np.ndarray] = {}


def _ring_offsets(radius: float) -> np.ndarray:
    """Offsets (19, 2) of the centre and the rings from the disc centre (cached per radius)."""
    off = _RING_OFFSETS.get(radius)
    if off is None:
        rows = [np.zeros((1, 2))]
        for k, n in enumerate(RING_POINTS, start=1):
            r = radius * k / len(RING_POINTS)
            a = np.arange(n) * 2 * math.pi / n
            rows.append(r * np.stack([np.cos(a), np.sin(a)], axis=1))
        off = _RING_OFFSETS[radius] = np.concatenate(rows)
    return off


def _legal(px: np.ndarray, py: np.ndarray, bx: float, by: float, field: FieldGeometry):
    """Which candidate points (any shape) are legal receive points (see candidate_points)."""
    m = ROBOT.radius
    ok = (np.abs(px) <= field.half_length - m) & (np.abs(py) <= field.half_width - m)
    if field.defense_area == "quarter_circles":
        # distance_to_defense_area in front of both goal lines (points off the field
        # are already out)
        dy = np.maximum(np.abs(py) - field.defense_stretch / 2, 0.0)
        hl, rad = field.half_length, field.defense_radius
        ok &= np.hypot(hl - px, dy) - rad >= RECEIVE_AREA_CLEARANCE
        ok &= np.hypot(hl + px, dy) - rad >= RECEIVE_AREA_CLEARANCE
    else:
        for idx in zip(*np.nonzero(ok), strict=True):
            p = (px[idx], py[idx])
            ok[idx] = (
                distance_to_defense_area(p, field, 1) >= RECEIVE_AREA_CLEARANCE
                and distance_to_defense_area(p, field, -1) >= RECEIVE_AREA_CLEARANCE
            )
    ok &= np.hypot(px - bx, py - by) >= MIN_PASS_DISTANCE
    return ok


def candidate_points(
    centre: np.ndarray,
    ball_xy: np.ndarray,
    radius: float = RECEIVE_RADIUS,
    field: FieldGeometry = FIELD_2015,
) -> np.ndarray:
    """Legal candidate receive points of the disc around ``centre``, (N, 2)."""
    c = np.asarray(centre, dtype=float)[:2]
    pts = c + _ring_offsets(radius)
    b = np.asarray(ball_xy, dtype=float)[:2]
    return pts[_legal(pts[:, 0], pts[:, 1], float(b[0]), float(b[1]), field)]


def _lane(
    bx: float,
    by: float,
    ux: np.ndarray,
    uy: np.ndarray,
    dist: np.ndarray,
    speed: np.ndarray,
    t_arr: np.ndarray,
    finite: np.ndarray,
    defs: np.ndarray,
    dvel: np.ndarray,
    model: BallModel,
    v_max: float,
    a_max: float,
) -> np.ndarray:
    """:func:`_lane_reference` compiled (:mod:`fkmujoco.game.receiver_kernel`): the same
    margins, bit for bit, at a fraction of the reference's ufunc-call overhead."""
    return lane_margins(
        bx, by, ux, uy, dist, speed, t_arr, finite,
        np.ascontiguousarray(defs[:, 0]), np.ascontiguousarray(defs[:, 1]),
        np.ascontiguousarray(dvel[:, 0]), np.ascontiguousarray(dvel[:, 1]),
        model.slide_decel, model.roll_decel, model.switch_ratio,
        v_max, a_max, BALL_REACH, DEFENDER_REACTION, CONTROL_DT,
    )  # fmt: skip


def _lane_reference(
    bx: float,
    by: float,
    ux: np.ndarray,
    uy: np.ndarray,
    dist: np.ndarray,
    speed: np.ndarray,
    t_arr: np.ndarray,
    finite: np.ndarray,
    defs: np.ndarray,
    dvel: np.ndarray,
    model: BallModel,
    v_max: float,
    a_max: float,
) -> np.ndarray:
    """min over defenders and path samples of (defender time - ball time), per point.

    The numpy formulation, the reference behaviour of :func:`_lane`. The samples are
    k * CONTROL_DT while the ball is on its way (k * dt <= t_arr), all
    points' samples in one flat array; inf for points without a finite arrival.
    """
    n = len(dist)
    t_last = np.where(finite, t_arr, -1.0)
    k_max = int(t_last.max() / CONTROL_DT) + 3
    tk = np.arange(k_max) * CONTROL_DT
    counts = np.searchsorted(tk, t_last, side="right")
    starts = np.zeros(n, dtype=np.intp)
    np.cumsum(counts[:-1], out=starts[1:])
    seg = np.repeat(np.arange(n), counts)
    ts = tk[np.arange(len(seg)) - starts[seg]]
    vs, t1, d1 = model.fresh_phases(speed)
    pd = model.distances_at(ts, speed[seg], (vs[seg], t1[seg], d1[seg]))
    pd = np.minimum(pd, dist[seg])
    sx = bx + pd * ux[seg]
    sy = by + pd * uy[seg]
    t_def = reach_times_grid(
        defs[:, 0:1], defs[:, 1:2], dvel[:, 0:1], dvel[:, 1:2], sx, sy, v_max, a_max,
        BALL_REACH, scratch=True,
    )  # fmt: skip
    # x -> x + reaction - ts is monotonic (also in rounding): min over defenders first
    margin = t_def.min(axis=0)
    margin += DEFENDER_REACTION
    margin -= ts
    lane = np.full(n, math.inf)
    has = counts > 0
    lane[has] = np.minimum.reduceat(margin, starts[has])
    return lane


def _paths(
    px: np.ndarray, py: np.ndarray, bx: float, by: float, field: FieldGeometry, model: BallModel
) -> tuple:
    """What a pass to each point is, whoever plays it: distance and direction from the
    ball, the fresh-kick speed that arrives at PASS_ARRIVE_SPEED and its arrival time,
    whether it arrives, the shot distance from the point and the score's shot factor."""
    dx, dy = px - bx, py - by
    dist = np.hypot(dx, dy)
    safe = np.maximum(dist, 1e-9)
    ux, uy = dx / safe, dy / safe
    speed, t_arr = model.fresh_passes(dist, PASS_ARRIVE_SPEED, MAX_PASS_SPEED)
    finite = np.isfinite(t_arr)
    shot = np.hypot(field.half_length - px, -py)
    return dist, ux, uy, speed, t_arr, finite, bool(finite.any()), shot, np.exp(-shot / SHOT_SCALE)


def receive_turn(px, py, bx: float, by: float, field: FieldGeometry = FIELD_2015) -> np.ndarray:
    """rad in [0, pi]: how far a receiver at each point (``px``, ``py``), facing the ball
    at (``bx``, ``by``) to trap it, must turn to face the goal centre and shoot."""
    return np.abs(
        (np.arctan2(by - py, bx - px) - np.arctan2(-py, field.half_length - px) + math.pi)
        % (2 * math.pi)
        - math.pi
    )


def _score(
    px: np.ndarray,
    py: np.ndarray,
    bx: float,
    by: float,
    rx: np.ndarray,
    ry: np.ndarray,
    rvx: np.ndarray,
    rvy: np.ndarray,
    defs: np.ndarray,
    dvel: np.ndarray,
    field: FieldGeometry,
    model: BallModel,
    v_max: float,
    a_max: float,
    paths: tuple | None = None,
    pass_score=None,
) -> dict[str, np.ndarray]:
    """:func:`score_points` for points (N,) as x/y arrays and one receiver per point
    (receiver positions and velocities (N,) too). ``paths`` is :func:`_paths` of the
    points, when the caller has it already. ``pass_score`` (a
    :class:`~fkmujoco.game.pass_scores.PassScore`) replaces the module docstring's
    score; None computes that one inline, bit for bit as the committed studies played it."""
    n = len(px)
    dist, ux, uy, speed, t_arr, finite, any_finite, shot, shot_quality = paths or _paths(
        px, py, bx, by, field, model
    )
    if any_finite and len(defs):
        lane = _lane(bx, by, ux, uy, dist, speed, t_arr, finite, defs, dvel, model, v_max, a_max)
    else:
        lane = np.full(n, math.inf)
    lane = np.where(finite, lane, -math.inf)
    t_recv = reach_times(rx, ry, rvx, rvy, px, py, v_max, a_max, BALL_REACH)
    slack = np.where(finite, t_arr - t_recv, -math.inf)
    angle = open_goal_angles(px, py, defs, ROBOT.radius, field)
    if pass_score is None:
        score = (
            sigmoid(lane / TIME_SCALE)
            * sigmoid(slack / TIME_SCALE)
            * angle
            / (angle + ANGLE_HALF)
            * shot_quality
        )
    else:
        terms = {
            "lane": lane, "slack": slack, "open_angle": angle, "shot_distance": shot,
            "shot_quality": shot_quality, "pass_distance": dist,
            "turn": receive_turn(px, py, bx, by, field),
            "point_x": px, "point_y": py, "ball_x": np.full(n, bx), "ball_y": np.full(n, by),
        }  # fmt: skip
        score = pass_score.score(terms)
    return {
        "score": score,
        "lane": lane,
        "slack": slack,
        "angle": angle,
        "shot": shot,
        "speed": speed,
        "t_arrive": t_arr,
    }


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
    pass_score=None,
) -> dict[str, np.ndarray]:
    """Score terms for passes from ``ball_xy`` to each of ``points`` (N, 2).

    All points, all path samples and all defenders in one set of array operations;
    ``pass_score`` as in :func:`choose_receiver`.
    """
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    b = np.asarray(ball_xy, dtype=float)
    r = np.asarray(receiver_xy, dtype=float)
    rv = np.asarray(receiver_vel, dtype=float)
    n = len(pts)
    return _score(
        pts[:, 0], pts[:, 1], float(b[0]), float(b[1]),
        np.full(n, r[0]), np.full(n, r[1]), np.full(n, rv[0]), np.full(n, rv[1]),
        np.asarray(defenders_xy, dtype=float).reshape(-1, 2),
        np.asarray(defenders_vel, dtype=float).reshape(-1, 2),
        field, model, v_max, a_max, None, pass_score,
    )  # fmt: skip


def sigmoid(x: np.ndarray) -> np.ndarray:
    """The logistic function, argument clipped to +-50 (no overflow warnings): the
    heuristic score's soft margin, shared with its object form (pass_score_models)."""
    return 0.5 * (1.0 + np.tanh(0.5 * np.clip(x, -50, 50)))


_CANDIDATES: dict[tuple, tuple | None] = {}


def _candidates(
    rob: np.ndarray,
    targets: np.ndarray,
    bx: float,
    by: float,
    radius: float,
    field: FieldGeometry,
    model: BallModel,
) -> tuple | None:
    """The legal candidate points of every receiver, (N, 2), the robot of each, how many
    each receiver has, and their :func:`_paths`: None if there is none. A pure function
    of the targets and the ball, which stand still while the kicker waits (the choice
    is re-evaluated at 4 Hz), so it is kept for the last few calls."""
    cen = np.asarray(targets, dtype=float).reshape(len(rob), -1)[:, :2]
    key = (rob.tobytes(), cen.tobytes(), bx, by, radius, field, model)
    if key in _CANDIDATES:
        return _CANDIDATES[key]
    pts = cen[:, None, :] + _ring_offsets(radius)[None, :, :]  # (R, 19, 2)
    keep = _legal(pts[..., 0], pts[..., 1], bx, by, field)
    out = None
    if keep.any():
        which = np.nonzero(keep)[0]  # receiver of each kept point
        sel = pts[keep]
        out = (
            sel,
            rob[which],
            keep.sum(axis=1),
            _paths(sel[:, 0], sel[:, 1], bx, by, field, model),
        )
    if len(_CANDIDATES) >= 8:
        _CANDIDATES.clear()
    _CANDIDATES[key] = out
    return out


def choose_receiver(
    snapshot: Snapshot,
    receivers: Sequence[int],
    targets: np.ndarray,
    radius: float = RECEIVE_RADIUS,
    field: FieldGeometry = FIELD_2015,
    model: BallModel = DEFAULT_BALL_MODEL,
    prefer: int | None = None,
    margin: float = 0.0,
    pass_score=None,
) -> PassChoice | None:
    """Best (receiver, point, pass speed, score) for a pass kicked now.

    ``receivers`` are the yellow robot indices of the plan's receivers and
    ``targets`` (len(receivers), 2) their concrete plan targets. Defenders
    are all blue robots. None if no receiver has a legal candidate point.

    ``prefer`` (a yellow robot index, the receiver chosen before) is hysteresis:
    another receiver is chosen only if its best score beats ``prefer``'s best by
    more than ``margin``. Without it two passes of near-equal score in opposite
    directions make the kicker's hover pose jump across the ball at every
    re-evaluation, and it never gets in place to commit.

    ``pass_score`` (a :class:`~fkmujoco.game.pass_scores.PassScore`, already started
    for the episode) rates the candidates instead of the module docstring's score.
    """
    pose, vel = snapshot.robot_pose, snapshot.robot_vel
    bx, by = float(snapshot.ball_pos[0]), float(snapshot.ball_pos[1])
    rob = np.asarray(receivers, dtype=int)
    if not len(rob):
        return None
    cand = _candidates(rob, targets, bx, by, radius, field, model)
    if cand is None:
        return None
    sel, rr, counts, paths = cand
    s = _score(
        sel[:, 0], sel[:, 1], bx, by,
        pose[rr, 0], pose[rr, 1], vel[rr, 0], vel[rr, 1],
        pose[6:12, :2], vel[6:12, :2], field, model, ROBOT_MAX_SPEED, ROBOT_MAX_ACCEL,
        paths, pass_score,
    )  # fmt: skip
    score = s["score"]
    best: PassChoice | None = None
    kept: PassChoice | None = None
    per_receiver = [-math.inf] * len(rob)
    for k, j in enumerate(segment_argmax(score, counts).tolist()):
        if j < 0:
            continue
        per_receiver[k] = float(score[j])
        robot = int(rob[k])
        if best is None or score[j] > best.score or robot == prefer:
            choice = PassChoice(
                receiver=k,
                robot=robot,
                point=sel[j].copy(),
                pass_speed=float(s["speed"][j]),
                score=float(score[j]),
                lane=float(s["lane"][j]),
                slack=float(s["slack"][j]),
                open_angle=float(s["angle"][j]),
                shot_distance=float(s["shot"][j]),
            )
            if robot == prefer:
                kept = choice
            if best is None or choice.score > best.score:
                best = choice
    out = best
    if kept is not None and best is not None and best.score <= kept.score + margin:
        out = kept
    if out is None:
        return None
    others = [v for k, v in enumerate(per_receiver) if k != out.receiver]
    return replace(out, runner_up=max(others, default=-math.inf))
