"""The attackers' ball skills: kick (pass, shot), receive, one-touch redirect.

Each skill is a small per-robot state machine. Once per frame the episode
calls ``order = skill.update(snapshot)`` and gets a :class:`SkillOrder`: a
target pose and motion options for the :class:`~fkmujoco.skills.motion.MotionController`
plus kick and dribble orders; :meth:`SkillOrder.apply` writes it into the
frame's :class:`~fkmujoco.skills.motion.MotionPlan` and :class:`Commands`.
``skill.status`` names the phase and ``skill.done`` says whether it is over.

The skills see only the :class:`Snapshot` (what vision gives), never the
simulator: whether the ball is in the mouth is read off the ball's position
in the robot frame, the way a robot's own break-beam would tell it.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from fkmujoco.constants import BALL, FIELD_2015, ROBOT, RULES, FieldGeometry
from fkmujoco.geometry import free_intervals, goal_center, libm_hypot
from fkmujoco.jit import kernel
from fkmujoco.skills.ball_model import DEFAULT_BALL_MODEL, BallModel
from fkmujoco.skills.motion import MotionPlan
from fkmujoco.state import Commands, Snapshot

HOLD_DISTANCE = ROBOT.mouth_distance + BALL.radius
"""m, robot centre to ball centre with the ball against the kicker plate (0.104 m;
the same as ``physics.studies.hold_distance``)."""
MOUTH_DEPTH = (-0.008, 0.012)
"""m around HOLD_DISTANCE where the ball counts as in the mouth: the kicker's own window
(-4 mm, +12 mm) with a little more room behind (a ball pressed into the roller)."""
GRAB_DEPTH = 0.006
"""m beyond HOLD_DISTANCE within which the ball counts as caught: the robot starts turning
with it (and keeps pressing gently forward)."""
FIRE_DEPTH = 0.003
"""m beyond HOLD_DISTANCE within which a kick may fire: with a gap the plate gathers speed
before it meets the ball, and 5 mm already gives an 8 % faster ball (measured)."""
FIRE_REL_SPEED = 0.1
"""m/s: a kick waits until the ball has settled against the plate: the roller pulls a
caught ball in at ~0.4 m/s, which a kick at that moment adds to the ball (~+10 %)."""
FIRE_MAX_VZ = 0.05
"""m/s: nor while the ball still hops from being pulled in (a kick then chips it: 8.3 m/s
and a 1.5 m/s lift measured for a 7.5 m/s order)."""
PRESS = 0.004
"""m: while holding, the robot's centre is aimed this far closer to the ball than
HOLD_DISTANCE, so it closes any gap the roller leaves."""
MOUTH_HALF_WIDTH = ROBOT.mouth_half_width - 0.005
"""m: the ball's centre must be this close to the mouth's axis (kicker's window)."""
APPROACH_GAP = 0.15
"""m between the ball and the mouth at the approach point: the last stretch is driven
slowly with the dribbler on, so the robot meets the ball instead of pushing it off."""
APPROACH_CLEARANCE = HOLD_DISTANCE + 0.09
"""m centre to ball kept while going around the ball to the approach point: 9 cm of air,
less than the approach point's HOLD_DISTANCE + APPROACH_GAP."""
ANCHOR_RANGE = 0.03
"""m: a free kick's dribble-in aims DRIBBLE_IN_OVERLAP into the ball as it lies on the spot
while the ball is within this of the spot. Aimed into the ball where it is now, a robot
whose roller has not caught the ball yet keeps pushing it ahead (seen: 5 cm in 1.4 s),
and 5 cm puts the ball in play before the kick, so the kicker's next contact is a double
touch. Only the along-the-aim part is the spot's: across the aim line the target follows
the ball, or a ball nudged sideways is pressed at its side, never taken into the mouth."""
DRIBBLE_IN_SPEED = 0.5
"""m/s: the dribbler holds the ball up to 0.5 m/s (physics study); faster pushes it away."""
CONTACT_SPEED = 0.1
"""m/s: the dribble-in meets the ball at this speed. Met at 0.3 m/s, the ball springs off
the plate at 0.4 m/s before the roller can catch it and rolls 5 cm, which puts it in play
(seen twice in 17280 kicks: the kicker's next touch was a double touch)."""
CONTACT_DECEL = 1.0
"""m/s^2: the dribble-in's speed limit falls toward CONTACT_SPEED at this rate as the gap
between mouth and ball closes (from 0.5 m/s at 12 cm of gap), well inside what the robot
can brake."""
CONTACT_LAG_GAP = 0.02
"""m of gap between mouth and ball inside which the speed limit is CONTACT_SPEED itself:
room for the 50 ms command-to-motion lag."""
DRIBBLE_IN_OVERLAP = 0.01
"""m: the dribble-in target sits this far into the ball so the plate meets it for sure."""
LINE_TOLERANCE = 0.01
"""m: sideways offset from the aim line beyond which the robot backs out and realigns."""
HEADING_TOLERANCE_IN = math.radians(8.0)
"""rad: heading error up to which the robot may drive onto the ball."""
DRIBBLE_TURN_RATE = 1.8
"""rad/s: turning with the ball; the dribbler holds it at 2 rad/s (physics study)."""
KICK_TOLERANCE = math.radians(2.0)
"""rad: heading error below which a pass is fired (3 cm of miss at 1 m... 10 cm at 3 m)."""
KICK_MAX_YAW_RATE = 0.6
"""rad/s: no firing while the robot still swings (the error would grow after the shot)."""
KICKED_FRACTION = 0.5
"""A ball faster than this fraction of the ordered speed after a kick order was kicked."""
PASS_ARRIVE_SPEED = 2.5
"""m/s at the receiver: the dribbler traps 4 m/s, 2.5 leaves margin and keeps the pass quick."""
RECEIVE_MIN_SPEED = 0.3
"""m/s: a slower ball is fetched (driven onto) rather than waited for on its line."""
FETCH_LEAD = 0.1
"""s: a loose ball is chased where it will be this far ahead (a frame or two of lag, plus
the robot's own reaction)."""
RECEIVED_SPEED = 0.5
"""m/s: a ball in the mouth moving slower than this relative to the robot is trapped."""
RECEIVED_FRAMES = 3
"""Frames in a row the ball must stay trapped before the pass counts as received."""
REDIRECT_ARM_DISTANCE = 0.8
"""m: the redirecting robot holds the kick order while the ball is this close."""
REDIRECT_TANGENT_KEEP = 1.0
"""Fraction of the incoming ball's velocity across the heading that survives a one-touch
kick: measured ~1 (the plate has no grip; the kick fires the frame the ball enters, before
the roller can trap it): a 3 m/s ball from 30 deg off the heading leaves 11 deg to the
other side of it."""
REDIRECT_OUT_FACTOR = 0.93
"""Outgoing speed along the heading per commanded kick speed for a ball arriving at
~3 m/s (measured 7.3-7.6 m/s for 8 m/s)."""
REDIRECT_MAX_ANGLE = math.radians(35.0)
"""rad: largest angle between the heading and the incoming ball's reversed direction that
still reaches the plate (measured: 30 deg kicks, 45 deg hits the front corner); a wider
redirect is clamped to this and misses its aim by the difference."""
REDIRECT_EXPECTED_SPEED = 3.0
"""m/s: pass speed assumed at the redirect spot before the pass, to turn in advance."""
SHOT_TOLERANCE_FRACTION = 0.25
"""A shot fires once the heading is within this fraction of the open interval's angle."""
SHOT_TOLERANCE_MAX = math.radians(6.0)
SHOT_KEEP_FRACTION = 0.7
"""The shooter sticks to its interval while it is at least this fraction of the widest."""
SKILL_TIMEOUT = 8.0
"""s: a skill that has not finished by then reports "failed" (the free kick's 10 s)."""
MAX_KICK = min(RULES.max_ball_speed, ROBOT.kick_speed_max)


# --------------------------------------------------------------------------
# orders and geometry
# --------------------------------------------------------------------------
@dataclass(slots=True)
class SkillOrder:
    """One robot's orders for one frame: where to go and what to do with the ball.

    Slotted: skills build one or two every frame, and slots make both the construction
    and :meth:`apply`'s eight reads cheaper."""

    target: np.ndarray
    """(x, y, yaw); NaN yaw keeps the heading."""
    max_speed: float = math.nan
    max_yaw_rate: float = math.nan
    arrive_speed: float = 0.0
    avoid_ball: bool = False
    ball_clearance: float = math.nan
    kick_speed: float = 0.0
    dribble: bool = False

    def apply(self, robot: int, plan: MotionPlan, commands: Commands) -> None:
        """Write this order into row ``robot`` of the frame's plan and commands."""
        self.apply_target(robot, self.target, plan, commands)

    def apply_target(
        self, robot: int, target: np.ndarray, plan: MotionPlan, commands: Commands
    ) -> None:
        """:meth:`apply` with ``target`` in place of ``self.target``: one order object can
        serve every frame without being built again."""
        plan.target[robot] = target
        plan.max_speed[robot] = self.max_speed
        plan.max_yaw_rate[robot] = self.max_yaw_rate
        plan.arrive_speed[robot] = self.arrive_speed
        plan.avoid_ball[robot] = self.avoid_ball
        plan.ball_clearance[robot] = self.ball_clearance
        commands.kick_speed[robot] = self.kick_speed
        commands.dribble[robot] = self.dribble


def pass_speed(distance: float, model: BallModel = DEFAULT_BALL_MODEL) -> float:
    """Kick speed that brings a pass over ``distance`` at PASS_ARRIVE_SPEED (capped 8 m/s)."""
    return model.kick_speed_for(distance, PASS_ARRIVE_SPEED, MAX_KICK)


def _wrap(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi


def _unit(v: np.ndarray, fallback: tuple[float, float] = (1.0, 0.0)) -> np.ndarray:
    n = float(np.hypot(v[0], v[1]))
    return v / n if n > 1e-9 else np.array(fallback, dtype=float)


def _local(
    px: float, py: float, yaw: float, bx: float, by: float
) -> tuple[float, float, float, float]:
    """(forward, left) of the ball (bx, by) in the frame of a robot at (px, py, yaw),
    and the cos and sin of its heading (the skills reuse them)."""
    dx, dy = bx - px, by - py
    c, s = math.cos(yaw), math.sin(yaw)
    return c * dx + s * dy, -s * dx + c * dy, c, s


def ball_local(snapshot: Snapshot, robot: int) -> tuple[float, float]:
    """(forward, left) of the ball centre in the robot's frame."""
    x, y, yaw = snapshot.robot_pose[robot].tolist()
    fwd, left, _, _ = _local(x, y, yaw, float(snapshot.ball_pos[0]), float(snapshot.ball_pos[1]))
    return fwd, left


def ball_in_mouth(snapshot: Snapshot, robot: int) -> bool:
    """Whether the ball sits against the robot's kicker plate (its break-beam)."""
    fwd, side = ball_local(snapshot, robot)
    return _in_mouth(fwd, side, float(snapshot.ball_pos[2]))


def _ball_speed_rel(snapshot: Snapshot, robot: int) -> float:
    # the same subtractions and libm hypot as on the 2-vectors, on floats (Python's
    # math.hypot would round differently now and then)
    bv, rv = snapshot.ball_vel, snapshot.robot_vel
    return libm_hypot(float(bv[0]) - float(rv[robot, 0]), float(bv[1]) - float(rv[robot, 1]))


def _in_mouth(fwd: float, side: float, z: float) -> bool:
    """:func:`ball_in_mouth` from the ball's (forward, left) and height, computed once."""
    lo, hi = MOUTH_DEPTH
    return (
        HOLD_DISTANCE + lo < fwd < HOLD_DISTANCE + hi
        and abs(side) < MOUTH_HALF_WIDTH
        and (z < 2 * BALL.radius)
    )


def _hold_order(snapshot: Snapshot, robot: int) -> SkillOrder:
    return SkillOrder(target=snapshot.robot_pose[robot].copy())


# --------------------------------------------------------------------------
# kick
# --------------------------------------------------------------------------
class KickAt:
    """Get the ball and kick it at ``speed`` toward ``aim`` (a pass or a shot).

    Phases: "approach" (drive around the ball to a point APPROACH_GAP behind it on
    the aim line), "dribble_in" (slowly onto the ball, dribbler on), "turn" (ball
    in the mouth, turn with it until the heading is on the aim line), "aligned"
    (kick ordered; fires when the kicker is charged), then "kicked", or "failed"
    after SKILL_TIMEOUT. A ball already in the mouth skips straight to "turn".
    """

    def __init__(
        self,
        robot: int,
        aim: Sequence[float],
        speed: float,
        anchor: Sequence[float] | None = None,
    ):
        self.robot = int(robot)
        self.aim = np.asarray(aim, dtype=float)[:2].copy()
        self.anchor = None if anchor is None else np.asarray(anchor, dtype=float)[:2].copy()
        """A free kick's spot: driving onto the ball, the robot aims at a point fixed to the
        spot, not to the ball, so it cannot push the ball along (see ANCHOR_RANGE)."""
        self.speed = float(min(speed, MAX_KICK))
        self.status = "approach"
        self.kick_time: float | None = None
        self._t0: float | None = None
        self._ordered = False
        self.hold_fire = False
        """Set by the caller each frame: aligned but not allowed to kick yet (the kick
        would be a foul, e.g. a team-mate too close to the opponent's defense area)."""

    @property
    def done(self) -> bool:
        return self.status in ("kicked", "failed")

    def tolerance(self, snapshot: Snapshot) -> float:
        return KICK_TOLERANCE

    def aim_point(self, snapshot: Snapshot) -> np.ndarray:
        return self.aim

    def update(self, snapshot: Snapshot) -> SkillOrder:
        i = self.robot
        t = snapshot.t
        if self._t0 is None:
            self._t0 = t
        if self.done:
            return _hold_order(snapshot, i)
        bvx, bvy, bvz = snapshot.ball_vel.tolist()
        # the ball's speed only matters once the kick is ordered
        if self._ordered and libm_hypot(bvx, bvy) > KICKED_FRACTION * self.speed:
            self.status, self.kick_time = "kicked", t
            return _hold_order(snapshot, i)
        if t - self._t0 > SKILL_TIMEOUT:
            self.status = "failed"
            return _hold_order(snapshot, i)
        # scalars as Python floats: every expression below is the one the 2-vector
        # code evaluated element by element (dot products stay numpy's, which rounds
        # them its own way: a fused multiply-add in OpenBLAS's kernel)
        bx, by, bz = snapshot.ball_pos.tolist()
        px, py, pyaw = snapshot.robot_pose[i].tolist()
        aim = self.aim_point(snapshot)
        # u = _unit(aim - ball)
        vx, vy = float(aim[0]) - bx, float(aim[1]) - by
        n = libm_hypot(vx, vy)
        ux, uy = (vx / n, vy / n) if n > 1e-9 else (1.0, 0.0)
        aim_yaw = math.atan2(uy, ux)
        err = _wrap(aim_yaw - pyaw)
        self._ordered = False

        holding = self.status in ("turn", "aligned")
        fwd, left, c, s = _local(px, py, pyaw, bx, by)
        if _in_mouth(fwd, left, bz) and (holding or fwd < HOLD_DISTANCE + GRAB_DEPTH):
            aligned = (
                abs(err) < self.tolerance(snapshot)
                and abs(snapshot.robot_vel[i, 2]) < KICK_MAX_YAW_RATE
                and fwd < HOLD_DISTANCE + FIRE_DEPTH
                and _ball_speed_rel(snapshot, i) < FIRE_REL_SPEED
                and abs(bvz) < FIRE_MAX_VZ
                and not self.hold_fire
            )
            self.status = "aligned" if aligned else "turn"
            self._ordered = aligned
            k = HOLD_DISTANCE - PRESS
            return SkillOrder(
                target=np.array([bx - c * k, by - s * k, aim_yaw]),
                max_speed=DRIBBLE_IN_SPEED,
                max_yaw_rate=DRIBBLE_TURN_RATE,
                dribble=True,
                kick_speed=self.speed if aligned else 0.0,
            )
        # where is the robot relative to the ball and the aim line? (numpy's dot on
        # the 2-vectors robot - ball and u)
        along = -float(np.array([px - bx, py - by]) @ np.array([ux, uy]))  # > 0: behind
        rx, ry = px - bx, py - by
        side = float(rx * -uy + ry * ux)
        near = along < HOLD_DISTANCE + APPROACH_GAP + 0.05
        on_line = along > 0 and abs(side) < LINE_TOLERANCE and abs(err) < HEADING_TOLERANCE_IN
        if self.status in ("dribble_in", "turn", "aligned"):
            on_line = along > 0 and abs(side) < 2 * LINE_TOLERANCE and near
        if on_line and near:
            self.status = "dribble_in"
            refx, refy = bx, by
            if self.anchor is not None:
                ax, ay = self.anchor.tolist()
                if libm_hypot(bx - ax, by - ay) < ANCHOR_RANGE:
                    # along the aim line the spot, across it the ball: a ball nudged
                    # sideways is met square, not pressed at its side
                    lat = (bx - ax) * -uy + (by - ay) * ux
                    refx, refy = ax - uy * lat, ay + ux * lat
            k = HOLD_DISTANCE - DRIBBLE_IN_OVERLAP
            gap = max(fwd - HOLD_DISTANCE - CONTACT_LAG_GAP, 0.0)
            return SkillOrder(
                target=np.array([refx - ux * k, refy - uy * k, aim_yaw]),
                max_speed=min(
                    DRIBBLE_IN_SPEED, math.sqrt(CONTACT_SPEED**2 + 2 * CONTACT_DECEL * gap)
                ),
                max_yaw_rate=DRIBBLE_TURN_RATE,
                dribble=True,
            )
        self.status = "approach"
        k = HOLD_DISTANCE + APPROACH_GAP
        return SkillOrder(
            target=np.array([bx - ux * k, by - uy * k, aim_yaw]),
            avoid_ball=True,
            ball_clearance=APPROACH_CLEARANCE,
            dribble=along > 0 and near,
        )


@kernel
def _shot_interval(
    ox: float,
    oy: float,
    obs: np.ndarray,
    r: float,
    gx: float,
    half: float,
    held_y: float,
    keep: float,
) -> tuple[bool, float, float]:
    """The goal-line interval a shot from (ox, oy) aims at: (found, its middle's y, the
    angle it subtends). One compiled call for what :func:`~fkmujoco.geometry.
    open_goal_intervals` (its kernel, its filter, its widest-first stable sort) and the
    Python around it did: the widest interval, ties to the leftmost; but the widest of
    those holding ``held_y`` (the aim so far) while it is at least ``keep`` as wide."""
    free, m = free_intervals(ox, oy, obs, r, gx, half, 1)
    best = -1
    held = -1
    for k in range(m):
        a, b = free[k, 0], free[k, 1]
        w = b - a
        if not w > 1e-6:
            continue
        if best < 0 or w > free[best, 1] - free[best, 0]:
            best = k
        if a <= held_y and held_y <= b and (held < 0 or w > free[held, 1] - free[held, 0]):
            held = k
    if best < 0:
        return False, 0.0, 0.0
    lo, hi = free[best, 0], free[best, 1]
    if held >= 0 and free[held, 1] - free[held, 0] >= keep * (hi - lo):
        lo, hi = free[held, 0], free[held, 1]
    a = math.atan2(lo - oy, gx - ox)
    b = math.atan2(hi - oy, gx - ox)
    return True, 0.5 * (lo + hi), abs(b - a)


class Shoot(KickAt):
    """Kick at the middle of the widest open goal interval, at the legal maximum.

    ``opponents`` are the robot indices that shadow the goal (default: the blue
    team); the aim is recomputed every frame from where they are.
    """

    def __init__(
        self,
        robot: int,
        opponents: Sequence[int] = range(6, 12),
        speed: float = MAX_KICK,
        field: FieldGeometry = FIELD_2015,
    ):
        super().__init__(robot, goal_center(field), speed)
        self.opponents = np.asarray(list(opponents), dtype=int)
        self.field = field
        self._angle = 0.0
        n, first = len(self.opponents), int(self.opponents[0]) if len(self.opponents) else 0
        self._rows: slice | np.ndarray = (
            slice(first, first + n)
            if n and np.array_equal(self.opponents, np.arange(first, first + n))
            else self.opponents
        )
        """``opponents`` as a slice of the pose array when they are consecutive (the blue
        team): a view, where the fancy index gathers a copy."""
        # open_goal_intervals' numbers for the goal at +x (its _goal_view)
        self._shadow = ROBOT.radius + BALL.radius
        self._half_open = field.goal_width / 2 - BALL.radius

    def aim_point(self, snapshot: Snapshot) -> np.ndarray:
        b = snapshot.ball_pos.tolist()
        gx = self.field.half_length
        # the widest open interval of the goal mouth; but keep the interval aimed at so
        # far while it stays nearly as wide as the widest: two equal gaps beside a
        # centred goalie would otherwise swap every frame and the shooter would turn
        # back and forth
        found, mid, angle = _shot_interval(
            b[0], b[1], np.ascontiguousarray(snapshot.robot_pose[self._rows, :2]), self._shadow, gx,
            self._half_open, float(self.aim[1]), SHOT_KEEP_FRACTION,
        )  # fmt: skip
        if found:
            self.aim = np.array([gx, mid])
            self._angle = angle
        else:
            self.aim = goal_center(self.field)
            self._angle = 0.0
        return self.aim

    def tolerance(self, snapshot: Snapshot) -> float:
        # np.clip's value (NaN included) without its ~3 us of dispatch on a scalar
        return float(
            min(max(SHOT_TOLERANCE_FRACTION * self._angle, KICK_TOLERANCE), SHOT_TOLERANCE_MAX)
        )


# --------------------------------------------------------------------------
# receive
# --------------------------------------------------------------------------
class Receive:
    """Meet a pass on its line, facing it, dribbler on, and trap it.

    Phases: "wait" (ball not coming: stand at ``wait_point`` facing the ball),
    "intercept" (on the ball's line where the robot's centre projects onto it),
    "fetch" (a ball that stopped short, bounced off or went by is driven onto),
    "received" once the ball has stayed in the mouth, slow, for RECEIVED_FRAMES
    frames; "failed" after SKILL_TIMEOUT.
    """

    def __init__(
        self,
        robot: int,
        wait_point: Sequence[float] | None = None,
        model: BallModel = DEFAULT_BALL_MODEL,
    ):
        self.robot = int(robot)
        self.wait_point = None if wait_point is None else np.asarray(wait_point, float)[:2]
        self.model = model
        self.status = "wait"
        self._count = 0
        self._t0: float | None = None

    @property
    def done(self) -> bool:
        return self.status in ("received", "failed")

    def update(self, snapshot: Snapshot) -> SkillOrder:
        i = self.robot
        if self._t0 is None:
            self._t0 = snapshot.t
        # floats where the 2-vector code worked element by element; numpy's dot kept
        px, py, pyaw = snapshot.robot_pose[i].tolist()
        bx, by, bz = snapshot.ball_pos.tolist()
        bv = snapshot.ball_vel.tolist()
        vx, vy = bv[0], bv[1]
        speed = libm_hypot(vx, vy)
        fwd, left, _, _ = _local(px, py, pyaw, bx, by)
        in_mouth = _in_mouth(fwd, left, bz)
        if in_mouth and _ball_speed_rel(snapshot, i) < RECEIVED_SPEED:
            self._count += 1
        else:
            self._count = 0
        if self._count >= RECEIVED_FRAMES:
            self.status = "received"
        if self.status == "received":
            return SkillOrder(
                target=snapshot.robot_pose[i].copy(), max_speed=DRIBBLE_IN_SPEED, dribble=True
            )
        if snapshot.t - self._t0 > SKILL_TIMEOUT:
            self.status = "failed"
            return _hold_order(snapshot, i)
        # numpy's dot (robot - ball) . v only when the ball is fast enough to be coming
        v = snapshot.ball_vel[:2]
        if speed > RECEIVE_MIN_SPEED and float(v @ (rel := np.array([px - bx, py - by]))) > 0:
            self.status = "intercept"
            ux, uy = vx / speed, vy / speed
            s = float(rel @ np.array([ux, uy]))
            stop = self.model.stopping_distance(speed, fresh=False)
            d = max(min(s, stop + HOLD_DISTANCE), HOLD_DISTANCE)
            return SkillOrder(
                target=np.array([bx + ux * d, by + uy * d, math.atan2(-uy, -ux)]), dribble=True
            )
        if self.status in ("intercept", "fetch"):
            # the pass stopped short, bounced off the plate or went by: drive onto it,
            # facing it, where it will be a moment from now
            self.status = "fetch"
            pose = snapshot.robot_pose[i]
            ball = snapshot.ball_pos[:2] + v * FETCH_LEAD
            w = _unit(ball - pose[:2])
            dist = float(np.hypot(*(ball - pose[:2])))
            c = ball - w * (HOLD_DISTANCE - DRIBBLE_IN_OVERLAP)
            slow = dist < HOLD_DISTANCE + APPROACH_GAP + 0.1
            return SkillOrder(
                target=np.array([c[0], c[1], math.atan2(w[1], w[0])]),
                max_speed=DRIBBLE_IN_SPEED if slow else math.nan,
                max_yaw_rate=DRIBBLE_TURN_RATE,
                dribble=True,
            )
        self.status = "wait"
        qx, qy = (px, py) if self.wait_point is None else self.wait_point.tolist()
        return SkillOrder(
            target=np.array([qx, qy, math.atan2(by - qy, bx - qx)]),
            avoid_ball=True,
            dribble=True,
        )


# --------------------------------------------------------------------------
# one-touch redirect
# --------------------------------------------------------------------------
def redirect_heading(
    incoming: np.ndarray,
    out_dir: np.ndarray,
    kick_speed: float = MAX_KICK,
    tangent_keep: float = REDIRECT_TANGENT_KEEP,
    max_angle: float = REDIRECT_MAX_ANGLE,
) -> float:
    """Heading (rad) that sends a ball arriving with velocity ``incoming`` along ``out_dir``.

    Model (fitted to the simulator): the kick sets the ball's velocity along the
    heading to REDIRECT_OUT_FACTOR x ``kick_speed`` and keeps ``tangent_keep`` of
    the part across it. A few fixed-point rotations solve it. The heading is then
    clamped to within ``max_angle`` of where the ball comes from, or the ball would
    hit the robot's side instead of the mouth.
    """
    vin = np.asarray(incoming, dtype=float)[:2]
    want = math.atan2(out_dir[1], out_dir[0])
    k = REDIRECT_OUT_FACTOR * kick_speed
    h = want
    vx, vy = vin.tolist()
    for _ in range(5):
        cx, cy = math.cos(h), math.sin(h)
        # the 2-vector expression element by element; the dot product stays numpy's
        dot = vin @ np.array([cx, cy])
        out_x = k * cx + tangent_keep * (vx - dot * cx)
        out_y = k * cy + tangent_keep * (vy - dot * cy)
        h += _wrap(want - math.atan2(out_y, out_x))
    back = math.atan2(-vin[1], -vin[0])
    off = _wrap(h - back)
    # np.clip's value on a scalar, NaN included
    return _wrap(back + float(min(max(off, -max_angle), max_angle)))


class Redirect:
    """One-touch: stand on the pass line turned to send the ball at ``aim``, kick on arrival.

    Phases: "wait" (ball still: stand at ``wait_point`` turned for a pass from the
    ball's current spot), "position" (ball coming: mouth on its line), "kicked"
    once the ball leaves fast, "failed" if it gets past or after SKILL_TIMEOUT.
    """

    def __init__(
        self,
        robot: int,
        aim: Sequence[float],
        wait_point: Sequence[float] | None = None,
        kick_speed: float = MAX_KICK,
        dribble: bool = False,
    ):
        self.robot = int(robot)
        self.aim = np.asarray(aim, dtype=float)[:2].copy()
        self.wait_point = None if wait_point is None else np.asarray(wait_point, float)[:2]
        self.kick_speed = float(min(kick_speed, MAX_KICK))
        self.dribble = dribble
        self.status = "wait"
        self.kick_time: float | None = None
        self._t0: float | None = None
        self._ordered = False
        self._target: np.ndarray | None = None

    @property
    def done(self) -> bool:
        return self.status in ("kicked", "failed")

    def _stand(self, mouth_on_line: np.ndarray, incoming: np.ndarray) -> np.ndarray:
        h = redirect_heading(incoming, _unit(self.aim - mouth_on_line), self.kick_speed)
        c = mouth_on_line - HOLD_DISTANCE * np.array([math.cos(h), math.sin(h)])
        return np.array([c[0], c[1], h])

    def update(self, snapshot: Snapshot) -> SkillOrder:
        i = self.robot
        if self._t0 is None:
            self._t0 = snapshot.t
        if self.done:
            return _hold_order(snapshot, i)
        pose = snapshot.robot_pose[i]
        ball = snapshot.ball_pos[:2]
        v = snapshot.ball_vel[:2]
        speed = float(np.hypot(v[0], v[1]))
        if self._ordered and speed > KICKED_FRACTION * self.kick_speed:
            self.status, self.kick_time = "kicked", snapshot.t
            return _hold_order(snapshot, i)
        if snapshot.t - self._t0 > SKILL_TIMEOUT:
            self.status = "failed"
            return _hold_order(snapshot, i)
        heading = np.array([math.cos(pose[2]), math.sin(pose[2])])
        mouth = pose[:2] + HOLD_DISTANCE * heading
        rel = mouth - ball
        coming = speed > RECEIVE_MIN_SPEED and float(v @ rel) > 0
        if coming:
            self.status = "position"
            u = v / speed
            q = ball + u * max(float(rel @ u), 0.0)
            target = self._stand(q, v)
            self._target = target
            close = float(np.hypot(rel[0], rel[1])) < REDIRECT_ARM_DISTANCE
            self._ordered = close
            return SkillOrder(
                target=target,
                kick_speed=self.kick_speed if close else 0.0,
                dribble=self.dribble,
            )
        if self.status == "position":
            if float(np.hypot(rel[0], rel[1])) < REDIRECT_ARM_DISTANCE:
                # at the plate or bounced off it: the kicker fires as soon as the ball
                # is in its window at a frame start, so hold still and keep the order
                self._ordered = True
                target = pose.copy() if self._target is None else self._target
                return SkillOrder(target=target, kick_speed=self.kick_speed, dribble=self.dribble)
            self.status = "failed"  # the ball went by, or stopped short
            return _hold_order(snapshot, i)
        self.status = "wait"
        p = mouth if self.wait_point is None else self.wait_point
        target = self._stand(p, _unit(p - ball) * REDIRECT_EXPECTED_SPEED)
        if self.wait_point is None:
            target[:2] = pose[:2]
        return SkillOrder(target=target, avoid_ball=True, dribble=self.dribble)
