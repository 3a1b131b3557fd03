"""Drive every robot to a pose: speed profile, acceleration limit, avoidance.

One :class:`MotionController` serves all 12 robots at once. Per frame and per
robot it

1. makes the target legal (on the field, outside a keep-out disc around the
   ball and outside the defense areas the robot must stay out of);
2. asks for the speed of a time-optimal stop along the straight line to the
   target, ``sqrt(2 a d)``, blended into a proportional law near the target
   (a pure square root has infinite gain at d = 0 and chatters at 60 Hz);
   ``arrive_speed > 0`` passes through at that speed instead of stopping;
3. bends that velocity around obstacles: for every other robot, the ball,
   the defense areas and the field lines, the closing speed toward it is
   capped at the speed from which the robot can still brake before the
   safety gap, and what is removed is turned into a sideways slide (ties go
   to the robot's right, so two robots meeting head-on pass each other
   instead of deadlocking);
4. limits the change of the commanded velocity to the acceleration the
   wheels can give in that direction of the body (omni wheels push harder
   forward than diagonally), remembering its last command.

Heading follows the same stop profile with its own rate and acceleration.
The controller only outputs world-frame velocities; :func:`write_commands`
turns them into the robots' body-frame radio commands.

:meth:`MotionController.command_reference` is the reference behaviour, written
as whole-array numpy steps on (12, 17) robot x obstacle arrays.
:meth:`MotionController.command`, which the game calls every frame, runs the same
steps as loops in a numba kernel (:mod:`fkmujoco.skills.motion_kernel`): at this
size numpy's per-call overhead, not arithmetic, was the cost (~0.15 ms a frame,
a fifth of an episode), and the kernel does a frame in ~0.01 ms. Both agree to
rounding (``tests/test_skills_motion_regression.py``); a behaviour change has to
be made in both.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from fkmujoco.constants import (
    BALL,
    CONTROL_DT,
    FIELD_2015,
    N_ROBOTS,
    ROBOT,
    ROBOTS_PER_TEAM,
    RULES,
    FieldGeometry,
    RobotParams,
)
from fkmujoco.jit import kernel
from fkmujoco.skills import motion_kernel as _k
from fkmujoco.skills.intercept import ROBOT_MAX_SPEED
from fkmujoco.state import Commands, Snapshot

# keep-out flags (bit mask per robot)
KEEP_OUT_NONE = 0
KEEP_OUT_OWN = 1
"""Stay out of the own team's defense area (every robot but the goalie)."""
KEEP_OUT_OPPONENT = 2
"""Stay ``RULES.attacker_defense_area_margin`` outside the opponent's defense area."""

# --------------------------------------------------------------------------
# tunables
# --------------------------------------------------------------------------
POSITION_GAIN = 5.0
"""1/s: proportional gain near the target; 0.2 s time constant is 4 frames of the
~2-frame command-to-motion lag, so it settles without ringing."""
YAW_GAIN = 6.0
"""1/s: same role for the heading."""
LAG = 0.05
"""s: command-to-motion delay (one frame plus the firmware's 30 ms tracking); the stop
profile brakes for the distance covered during it, which removes the overshoot."""
ACCEL_USE = 0.75
"""Fraction of the wheels' direction-dependent acceleration the command may ask for:
the rest absorbs back-EMF and servo error so the robot can follow the command."""
BRAKE_USE = 0.9
"""Fraction of the acceleration limit the stop profile plans with (braking margin)."""
COMMAND_BAND = 0.3
"""m/s: the remembered command is kept within this of the measured velocity, so a robot
that is blocked or slower than asked (back-EMF near top speed) does not wind up."""
SAFETY_RADIUS = 2 * ROBOT.radius + 0.04
"""m centre to centre: two bodies (0.18 m) plus 4 cm for tracking error."""
AVOID_MARGIN = 0.03
"""m added to every keep-out gap before braking is planned (the braking law is exact
only in continuous time)."""
AVOID_DECEL = 1.5
"""m/s^2: braking assumed toward an obstacle; below the worst-direction limit so that the
acceleration cap never keeps the robot from obeying the closing-speed cap."""
COURSE_MARGIN = 0.03
"""m: a closest approach this much outside the gap still counts as a collision course,
so the slide stops a little wide of the obstacle instead of grazing it."""
NEAR_GAP = 0.15
"""m: closer than this a robot or the ball is always an obstacle, whatever the course."""
FULL_SHARE_GAP = 0.05
"""m: this close, each robot avoids as if the other would not yield (the other may be
braking or turning for its own target and not do its half)."""
PUSH_OUT_GAIN = 3.0
"""1/s: a robot found inside a keep-out gap leaves it at this rate per metre."""
TIE_BIAS = 0.05
"""m/s: sideways velocities smaller than this count as a tie and slide to the right."""
BALL_AVOID_RADIUS = ROBOT.radius + BALL.radius + 0.08
"""m centre to centre kept from the ball when ``avoid_ball`` and no clearance is given:
8 cm of air between body and ball."""
OWN_AREA_MARGIN = ROBOT.radius + 0.02
"""Robot centres stay this far outside their own defense area (whole body + 2 cm)."""
OPPONENT_AREA_MARGIN = RULES.attacker_defense_area_margin + ROBOT.radius + 0.06
"""Centres stay this far outside the opponent's area: the rule's 0.2 m + body + 6 cm
(room for being jostled by a defender at the moment of the kick)."""
FIELD_MARGIN = ROBOT.radius
"""Centres stay this far inside the field lines (the whole robot on the field)."""

_TEAM_SIDE = np.r_[np.full(ROBOTS_PER_TEAM, -1.0), np.full(N_ROBOTS - ROBOTS_PER_TEAM, 1.0)]
"""Goal each robot's team defends: yellow (0..5) the -x goal, blue (6..11) the +x goal."""


@dataclass(frozen=True)
class MotionLimits:
    """Limits of the commanded motion; each field is a float or a (12,) array.

    Defaults follow the simulated robot: ``max_speed`` is the intercept model's 3 m/s
    (below the 3.6 m/s forward top speed, reachable in most directions);
    ``max_accel`` caps the direction-dependent wheel limit (3.5 m/s^2 forward,
    ~2.2 diagonally) and is what the tests hold the robot to.
    """

    max_speed: float | np.ndarray = ROBOT_MAX_SPEED
    max_accel: float | np.ndarray = 3.0
    max_yaw_rate: float | np.ndarray = 5.0
    """rad/s: the robot reaches ~6; 5 leaves margin for translation sharing the wheels."""
    max_yaw_accel: float | np.ndarray = 20.0
    """rad/s^2: a quarter turn takes ~0.5 s; more would eat the translation's wheel force."""

    def arrays(self) -> dict[str, np.ndarray]:
        return {
            k: np.broadcast_to(np.asarray(getattr(self, k), dtype=float), (N_ROBOTS,)).copy()
            for k in ("max_speed", "max_accel", "max_yaw_rate", "max_yaw_accel")
        }


def wheel_accel_capacity(robot: RobotParams = ROBOT, n_dirs: int = 72) -> np.ndarray:
    """Peak acceleration (m/s^2) at rest for ``n_dirs`` body directions 0..2pi.

    Same force allocation as the robot's firmware (least squares over the four
    wheels, all scaled down together until the busiest wheel is at its limit), so
    the skill layer knows where the robot is weak without calling physics.
    """
    th = np.radians(robot.wheel_angles_deg)
    j = np.stack([-np.sin(th), np.cos(th), np.full_like(th, robot.wheel_mount_radius)], axis=1)
    alloc = (j @ np.linalg.inv(j.T @ j)).T  # (3, 4): body wrench -> wheel forces
    a = np.linspace(0.0, 2 * np.pi, n_dirs, endpoint=False)
    u = np.stack([np.cos(a), np.sin(a)], axis=1)
    per_wheel = np.abs(robot.mass * u @ alloc[:2])  # (n_dirs, 4) force per 1 m/s^2
    return robot.wheel_force_max / per_wheel.max(axis=1)


_N_DIRS = 72
_ACCEL_TABLE = wheel_accel_capacity(ROBOT, _N_DIRS)


def _wrap(a: np.ndarray) -> np.ndarray:
    return (a + np.pi) % (2 * np.pi) - np.pi


def defense_area_sdf(
    x: np.ndarray, y: np.ndarray, side: np.ndarray | float, field: FieldGeometry = FIELD_2015
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Signed distance (N,) to the defense area of goal ``side`` and its outward normal.

    The vectorised twin of :func:`fkmujoco.geometry.distance_to_defense_area` (which
    works point by point) for points in front of the goal line; the gradient gives
    the direction to push a target out and the obstacle normal for avoidance.
    Returns (distance, normal x, normal y).
    """
    # depth floored just above 0 so the normal is defined on the goal line too
    depth = np.maximum(field.half_length - side * x, 1e-9)
    if field.defense_area == "quarter_circles":
        dy = np.maximum(np.abs(y) - field.defense_stretch / 2, 0.0)
        h = np.hypot(depth, dy)
        inv = 1.0 / h
        return h - field.defense_radius, -side * depth * inv, np.copysign(dy * inv, y)
    half_d, half_w = field.defense_depth / 2, field.defense_width / 2
    sd = np.where(depth >= half_d, 1.0, -1.0)
    qx = np.abs(depth - half_d) - half_d
    qy = np.abs(y) - half_w
    ox, oy = np.maximum(qx, 0.0), np.maximum(qy, 0.0)
    out = np.hypot(ox, oy)
    inside = out <= 0.0
    dist = np.where(inside, np.maximum(qx, qy), out)
    safe = np.maximum(out, 1e-9)
    in_x = qx >= qy
    gdx = np.where(inside, np.where(in_x, 1.0, 0.0), ox / safe) * sd  # along +depth
    gy = np.copysign(np.where(inside, np.where(in_x, 0.0, 1.0), oy / safe), y)
    return dist, -side * gdx, gy


@dataclass
class MotionPlan:
    """What each robot is asked to do this frame, as (12, .) arrays for :meth:`command`.

    Skills fill one row each; rows left NaN in ``target`` get a zero command.
    """

    target: np.ndarray = field(default_factory=lambda: np.full((N_ROBOTS, 3), np.nan))
    avoid_ball: np.ndarray = field(default_factory=lambda: np.zeros(N_ROBOTS, dtype=bool))
    ball_clearance: np.ndarray = field(default_factory=lambda: np.full(N_ROBOTS, np.nan))
    keep_out_defense: np.ndarray = field(default_factory=lambda: np.zeros(N_ROBOTS, dtype=int))
    max_speed: np.ndarray = field(default_factory=lambda: np.full(N_ROBOTS, np.nan))
    arrive_speed: np.ndarray = field(default_factory=lambda: np.zeros(N_ROBOTS))
    max_yaw_rate: np.ndarray = field(default_factory=lambda: np.full(N_ROBOTS, np.nan))

    def kwargs(self) -> dict[str, np.ndarray]:
        return {
            "avoid_ball": self.avoid_ball,
            "ball_clearance": self.ball_clearance,
            "keep_out_defense": self.keep_out_defense,
            "max_speed": self.max_speed,
            "arrive_speed": self.arrive_speed,
            "max_yaw_rate": self.max_yaw_rate,
        }


def _kernel_params(f: FieldGeometry) -> np.ndarray:
    """Tunables and field dimensions for the kernel (see ``motion_kernel``'s docstring
    for why they are passed, not compiled in)."""
    p = np.zeros(_k.N_PARAMS)
    p[_k.P_DT] = CONTROL_DT
    p[_k.P_POSITION_GAIN] = POSITION_GAIN
    p[_k.P_YAW_GAIN] = YAW_GAIN
    p[_k.P_LAG] = LAG
    p[_k.P_BRAKE_USE] = BRAKE_USE
    p[_k.P_COMMAND_BAND] = COMMAND_BAND
    p[_k.P_SAFETY_RADIUS] = SAFETY_RADIUS
    p[_k.P_AVOID_MARGIN] = AVOID_MARGIN
    p[_k.P_AVOID_DECEL] = AVOID_DECEL
    p[_k.P_COURSE_MARGIN] = COURSE_MARGIN
    p[_k.P_NEAR_GAP] = NEAR_GAP
    p[_k.P_FULL_SHARE_GAP] = FULL_SHARE_GAP
    p[_k.P_PUSH_OUT_GAIN] = PUSH_OUT_GAIN
    p[_k.P_TIE_BIAS] = TIE_BIAS
    p[_k.P_BALL_AVOID_RADIUS] = BALL_AVOID_RADIUS
    p[_k.P_OWN_AREA_MARGIN] = OWN_AREA_MARGIN
    p[_k.P_OPPONENT_AREA_MARGIN] = OPPONENT_AREA_MARGIN
    p[_k.P_FIELD_HX] = f.half_length - FIELD_MARGIN
    p[_k.P_FIELD_HY] = f.half_width - FIELD_MARGIN
    p[_k.P_HALF_LENGTH] = f.half_length
    p[_k.P_AREA_RECTANGLE] = 0.0 if f.defense_area == "quarter_circles" else 1.0
    p[_k.P_DEFENSE_RADIUS] = f.defense_radius
    p[_k.P_HALF_STRETCH] = f.defense_stretch / 2
    p[_k.P_HALF_DEPTH] = f.defense_depth / 2
    p[_k.P_HALF_WIDTH] = f.defense_width / 2
    return p


def _floats(a: np.ndarray) -> np.ndarray:
    # no copy for the usual C-contiguous float64 arrays; anything else gets one, so the
    # kernel sees one array type (one compilation)
    return np.ascontiguousarray(a, dtype=np.float64)


_DTYPES = {
    np.bool_: np.dtype(np.bool_),
    np.int64: np.dtype(np.int64),
    np.float64: np.dtype(np.float64),
}
_SHAPE = (N_ROBOTS,)


def _option(a: np.ndarray | None, dtype: type, default: np.ndarray) -> np.ndarray:
    if a is None:
        return default
    # the usual case (a MotionPlan's own arrays) passes as is without conversion calls
    if (
        a.__class__ is np.ndarray
        and a.dtype is _DTYPES[dtype]
        and a.shape == _SHAPE
        and a.flags.c_contiguous
    ):
        return a
    a = np.asarray(a, dtype=dtype)
    if a.shape != (N_ROBOTS,) or not a.flags.c_contiguous:
        a = np.ascontiguousarray(np.broadcast_to(a, (N_ROBOTS,)))
    return a


class MotionController:
    """Velocity commands for all robots toward target poses (see the module docstring).

    Stateful only in its last command (for the acceleration limit); call
    :meth:`reset` between episodes. The reference works on preallocated (12, 17)
    obstacle buffers (11 robots + self, the ball, two defense areas, two field
    lines); the kernel needs only its arguments, built once here.
    """

    def __init__(
        self,
        limits: MotionLimits | None = None,
        field: FieldGeometry = FIELD_2015,
        controlled: np.ndarray | None = None,
    ):
        """``controlled`` (12,) bool: robots driven by this controller, which take half
        the avoidance effort of a pair (the other half is the other robot's); others
        (default: all controlled) are treated as moving obstacles that do not yield."""
        self.limits = limits or MotionLimits()
        self._lim = self.limits.arrays()
        self.field = field
        self.controlled = (
            np.ones(N_ROBOTS, dtype=bool) if controlled is None else np.asarray(controlled, bool)
        )
        n = N_ROBOTS
        self._last = np.zeros((n, 3))
        k = n + 5
        self._nx = np.zeros((n, k))
        self._ny = np.zeros((n, k))
        self._gap = np.full((n, k), np.inf)
        self._ovx = np.zeros((n, k))
        self._ovy = np.zeros((n, k))
        share = np.ones((n, k))
        share[:, :n] = np.where(self.controlled[None, :], 0.5, 1.0)
        self._share = share
        slide = np.ones(k)
        slide[n + 3 :] = 0.0  # no sliding along the field lines: they are the limit
        self._slide = slide
        self._brake = BRAKE_USE * np.minimum(self._lim["max_accel"], ACCEL_USE * _ACCEL_TABLE.min())
        self._accel_table = ACCEL_USE * _ACCEL_TABLE
        self._area_side = np.stack([_TEAM_SIDE, -_TEAM_SIDE])[:, None, :]  # (2, 1, 12)
        self._area_margin = np.array([OWN_AREA_MARGIN, OPPONENT_AREA_MARGIN])[:, None, None]
        self._area_bits = np.array([KEEP_OUT_OWN, KEEP_OUT_OPPONENT])[:, None]
        self._area_x = np.zeros((2, 2, n))
        self._area_y = np.zeros((2, 2, n))
        self._rad = np.full((n, n + 1), SAFETY_RADIUS)
        np.fill_diagonal(self._rad[:, :n], -np.inf)  # a robot is no obstacle to itself
        # the kernel's inputs: tunables read now, so a cached kernel never holds stale ones
        self._params = _kernel_params(field)
        self._kernel_limits = np.ascontiguousarray(
            np.stack(
                [self._lim[k] for k in ("max_speed", "max_accel", "max_yaw_rate", "max_yaw_accel")]
            )
        )
        self._kernel_share = np.ascontiguousarray(share[0, :n])
        # the kernel's constant arrays back to back, for drive()'s one compiled call
        # (see _drive for the layout): one argument to hand over, not six
        self._packed = np.concatenate(
            [
                self._kernel_limits.ravel(), self._brake, _TEAM_SIDE, self._kernel_share,
                self._accel_table, self._params,
            ]
        )  # fmt: skip
        self._commands: Commands | None = None  # drive()'s commands, checked once
        self._defaults = {
            "nan": np.full(n, np.nan),
            "avoid_ball": np.zeros(n, dtype=np.bool_),
            "keep_out_defense": np.zeros(n, dtype=np.int64),
            "arrive_speed": np.zeros(n),
        }
        self._bound: tuple | None = None  # a MotionPlan's arrays, see command_plan_view

    def reset(self) -> None:
        self._last[:] = 0.0

    @property
    def last_command(self) -> np.ndarray:
        return self._last.copy()

    def command_plan(self, snapshot: Snapshot, plan: MotionPlan) -> np.ndarray:
        return self.command(snapshot, plan.target, **plan.kwargs())

    def command_plan_view(self, snapshot: Snapshot, plan: MotionPlan) -> np.ndarray:
        """:meth:`command_view` for a :class:`MotionPlan`: the episode's per-frame call.

        A plan is filled in place frame after frame, so its arrays are checked (dtype,
        shape, layout) once and then handed to the kernel as they are while they are
        still the same objects: the six option conversions of :meth:`command_view`
        were a third of its Python cost. A plan whose arrays would need converting
        goes through :meth:`command_view`."""
        b = self._bound_for(plan)
        if b is None:
            return self.command_view(snapshot, plan.target, **plan.kwargs())
        return self._run_kernel(snapshot, b)

    def _bound_for(self, plan: MotionPlan) -> tuple | None:
        """The plan's arrays as the kernel takes them: those bound last while they are
        still the same objects, else bound now (None if they would need converting)."""
        b = self._bound
        if (
            b is None
            or b[0] is not plan.target
            or b[1] is not plan.avoid_ball
            or b[2] is not plan.ball_clearance
            or b[3] is not plan.keep_out_defense
            or b[4] is not plan.max_speed
            or b[5] is not plan.arrive_speed
            or b[6] is not plan.max_yaw_rate
        ):
            b = self._bound = self._bind(plan)
        return b

    def drive(self, snapshot: Snapshot, plan: MotionPlan, commands: Commands) -> None:
        """:meth:`command_plan_view` and :func:`write_commands` into ``commands``, in one
        compiled call (:func:`_drive`): the episode's per-frame motion.

        The plan's and the commands' arrays are checked when they are new objects (as
        in :meth:`command_plan_view`); the snapshot's go to the kernel as they are
        (a simulator's are C-ordered float64: numba compiles once per other layout).
        Anything the kernel does not take as it is goes through the two calls."""
        b = self._bound_for(plan)
        if self._commands is not commands:
            bv = commands.body_vel
            ok = bv.__class__ is np.ndarray and _floats(bv) is bv and bv.shape == (N_ROBOTS, 3)
            self._commands = commands if ok else None
        if b is None or self._commands is None:
            write_commands(commands, snapshot, self.command_plan_view(snapshot, plan))
            return
        _drive(
            snapshot.robot_pose, snapshot.robot_vel, snapshot.ball_pos, snapshot.ball_vel,
            *b, self._packed, self._last, commands.body_vel, CONTROL_DT / 2,
        )  # fmt: skip

    def _run_kernel(self, snapshot: Snapshot, rows: tuple) -> np.ndarray:
        """The kernel on the snapshot and the (target, six options) arrays, as it takes
        them; the result is written to (and returned as) the controller's last command."""
        _k.motion_command(
            _floats(snapshot.robot_pose),
            _floats(snapshot.robot_vel),
            _floats(snapshot.ball_pos),
            _floats(snapshot.ball_vel),
            *rows,
            self._kernel_limits,
            self._brake,
            self._accel_table,
            _TEAM_SIDE,
            self._kernel_share,
            self._params,
            self._last,
        )
        return self._last

    def _bind(self, plan: MotionPlan) -> tuple | None:
        """The plan's arrays if the kernel takes every one as it is, else None."""
        target = plan.target
        if _floats(target) is not target or target.shape != (N_ROBOTS, 3):
            return None
        d = self._defaults
        options = (
            (plan.avoid_ball, np.bool_, d["avoid_ball"]),
            (plan.ball_clearance, np.float64, d["nan"]),
            (plan.keep_out_defense, np.int64, d["keep_out_defense"]),
            (plan.max_speed, np.float64, d["nan"]),
            (plan.arrive_speed, np.float64, d["arrive_speed"]),
            (plan.max_yaw_rate, np.float64, d["nan"]),
        )
        if any(a is None or _option(a, t, default) is not a for a, t, default in options):
            return None
        return (target, *(a for a, _, _ in options))

    def command(self, snapshot: Snapshot, target_pose: np.ndarray, **options) -> np.ndarray:
        """:meth:`command_view`, copied: the caller may keep the result."""
        return self.command_view(snapshot, target_pose, **options).copy()

    def command_view(
        self,
        snapshot: Snapshot,
        target_pose: np.ndarray,
        *,
        avoid_ball: np.ndarray | None = None,
        ball_clearance: np.ndarray | None = None,
        keep_out_defense: np.ndarray | None = None,
        max_speed: np.ndarray | None = None,
        arrive_speed: np.ndarray | None = None,
        max_yaw_rate: np.ndarray | None = None,
    ) -> np.ndarray:
        """World-frame (vx, vy, omega) for every robot, (12, 3), as a view of the
        controller's own memory (its last command), valid until the next call: for a
        caller that uses the velocities at once (the episode loop hands them to
        :func:`write_commands`); :meth:`command` returns a copy.

        ``target_pose`` (12, 3): NaN x or y = robot not controlled (zero command);
        NaN yaw = keep the current heading. ``ball_clearance`` is a centre-to-centre
        distance (NaN = :data:`BALL_AVOID_RADIUS`), used where ``avoid_ball``.
        ``keep_out_defense`` holds :data:`KEEP_OUT_OWN` | :data:`KEEP_OUT_OPPONENT`
        bits. ``max_speed`` / ``max_yaw_rate`` NaN = the limits' value.

        Runs the compiled kernel; :meth:`command_reference` is the same in numpy.
        Omitted options become the arrays that mean "default" so that the kernel
        has one signature (one compilation) and no branches on ``None``.
        """
        d = self._defaults
        rows = (
            _floats(target_pose),
            _option(avoid_ball, np.bool_, d["avoid_ball"]),
            _option(ball_clearance, np.float64, d["nan"]),
            _option(keep_out_defense, np.int64, d["keep_out_defense"]),
            _option(max_speed, np.float64, d["nan"]),
            _option(arrive_speed, np.float64, d["arrive_speed"]),
            _option(max_yaw_rate, np.float64, d["nan"]),
        )
        return self._run_kernel(snapshot, rows)

    def command_reference(
        self,
        snapshot: Snapshot,
        target_pose: np.ndarray,
        *,
        avoid_ball: np.ndarray | None = None,
        ball_clearance: np.ndarray | None = None,
        keep_out_defense: np.ndarray | None = None,
        max_speed: np.ndarray | None = None,
        arrive_speed: np.ndarray | None = None,
        max_yaw_rate: np.ndarray | None = None,
    ) -> np.ndarray:
        """:meth:`command` in vectorised numpy: the reference behaviour, readable as
        whole-array steps, which the kernel must reproduce to rounding (tests check
        it on fields and options the golden file does not cover). Shares the
        controller's memory, so either can drive a sequence."""
        n = N_ROBOTS
        lim = self._lim
        f = self.field
        dt = CONTROL_DT
        pose = snapshot.robot_pose
        px, py, yaw = pose[:, 0], pose[:, 1], pose[:, 2]
        vel = snapshot.robot_vel
        vx, vy = vel[:, 0], vel[:, 1]
        bx, by = float(snapshot.ball_pos[0]), float(snapshot.ball_pos[1])
        tgt = np.asarray(target_pose, dtype=float)
        active = ~np.isnan(tgt[:, 0] + tgt[:, 1])
        gx = np.where(active, tgt[:, 0], px)
        gy = np.where(active, tgt[:, 1], py)
        vmax = lim["max_speed"] if max_speed is None else np.fmin(max_speed, lim["max_speed"])
        avoid = np.zeros(n, bool) if avoid_ball is None else np.asarray(avoid_ball, bool)
        if ball_clearance is None:
            clear = np.full(n, BALL_AVOID_RADIUS)
        else:
            clear = np.where(np.isnan(ball_clearance), BALL_AVOID_RADIUS, ball_clearance)

        # ---- 1. legal target: out of the ball disc, out of the areas, on the field
        dbx, dby = gx - bx, gy - by
        nb = np.hypot(dbx, dby)
        push = np.where(avoid & (nb < clear), clear / np.maximum(nb, 1e-9) - 1.0, 0.0)
        gx = gx + dbx * push
        gy = gy + dby * push
        gap = self._gap
        nx, ny = self._nx, self._ny
        if keep_out_defense is not None and np.any(keep_out_defense):
            # (area, target/position, robot): own and opponent area, target and robot
            ax4, ay4 = self._area_x, self._area_y
            ax4[:, 0], ay4[:, 0] = gx, gy
            ax4[:, 1], ay4[:, 1] = px, py
            sdf, sx, sy = defense_area_sdf(ax4, ay4, self._area_side, f)
            short = self._area_margin - sdf
            on = (np.asarray(keep_out_defense)[None, :] & self._area_bits) != 0  # (2, 12)
            mv = np.maximum(short[:, 0], 0.0) * on
            gx = gx + (sx[:, 0] * mv).sum(axis=0)
            gy = gy + (sy[:, 0] * mv).sum(axis=0)
            gap[:, n + 1 : n + 3] = np.where(on, -short[:, 1], np.inf).T
            nx[:, n + 1 : n + 3] = -sx[:, 1].T
            ny[:, n + 1 : n + 3] = -sy[:, 1].T
        else:
            gap[:, n + 1 : n + 3] = np.inf
        hx, hy = f.half_length - FIELD_MARGIN, f.half_width - FIELD_MARGIN
        gx = np.minimum(np.maximum(gx, -hx), hx)
        gy = np.minimum(np.maximum(gy, -hy), hy)

        # ---- 2. stop profile along the line to the target
        dx, dy = gx - px, gy - py
        dist = np.hypot(dx, dy)
        inv = 1.0 / np.maximum(dist, 1e-9)
        last = self._last
        v_now = np.hypot(last[:, 0], last[:, 1])
        d_eff = np.maximum(dist - v_now * LAG, 0.0)
        speed = np.minimum(np.sqrt(2 * self._brake * d_eff), POSITION_GAIN * dist)
        if arrive_speed is not None:
            va = np.asarray(arrive_speed, dtype=float)
            if (va > 0).any():  # else all stop
                speed = np.where(va > 0, np.sqrt(va * va + 2 * self._brake * d_eff), speed)
        speed = np.minimum(speed, vmax) * inv
        wx, wy = dx * speed, dy * speed

        # ---- 3. acceleration limit, direction-dependent in the body frame
        lx = np.minimum(np.maximum(last[:, 0], vx - COMMAND_BAND), vx + COMMAND_BAND)
        ly = np.minimum(np.maximum(last[:, 1], vy - COMMAND_BAND), vy + COMMAND_BAND)
        dvx, dvy = wx - lx, wy - ly
        dv = np.hypot(dvx, dvy)
        k = (np.arctan2(dvy, dvx) - yaw) * (_N_DIRS / (2 * np.pi))
        a_lim = np.minimum(lim["max_accel"], self._accel_table[np.rint(k).astype(int) % _N_DIRS])
        step = np.minimum(1.0, a_lim * dt / np.maximum(dv, 1e-9))

        wx = lx + dvx * step
        wy = ly + dvy * step

        # ---- 4. avoidance on the velocity that will be commanded: cap the closing speed
        # toward every obstacle. After the acceleration limit, because a robot that is
        # still speeding up would otherwise "avoid" with a velocity it never reaches;
        # the braking it asks for is planned at AVOID_DECEL, so it changes smoothly.
        m = n + 1
        rx = np.empty((n, m))
        ry = np.empty((n, m))
        rx[:, :n] = px[None, :] - px[:, None]
        ry[:, :n] = py[None, :] - py[:, None]
        rx[:, n] = bx - px
        ry[:, n] = by - py
        r = np.hypot(rx, ry)
        rinv = 1.0 / np.maximum(r, 1e-9)
        nx[:, :m] = rx * rinv
        ny[:, :m] = ry * rinv
        rad = self._rad
        rad[:, n] = np.where(avoid, clear, -np.inf)
        gap[:, :m] = r - rad
        ovx, ovy = self._ovx, self._ovy
        ovx[:, :n] = vx[None, :]
        ovy[:, :n] = vy[None, :]
        ovx[:, n] = snapshot.ball_vel[0]
        ovy[:, n] = snapshot.ball_vel[1]
        ax, ay = np.abs(px), np.abs(py)
        # field lines: the target is already clamped inside, so no extra margin there
        nx[:, n + 3], ny[:, n + 3], gap[:, n + 3] = np.sign(px), 0.0, hx - ax + AVOID_MARGIN
        nx[:, n + 4], ny[:, n + 4], gap[:, n + 4] = 0.0, np.sign(py), hy - ay + AVOID_MARGIN
        g = gap - AVOID_MARGIN
        cap = np.sqrt((2 * AVOID_DECEL) * np.maximum(g, 0.0)) + PUSH_OUT_GAIN * np.minimum(g, 0.0)
        relx = wx[:, None] - ovx
        rely = wy[:, None] - ovy
        closing = relx * nx + rely * ny
        # a robot or the ball is a threat only on a collision course (closest approach
        # inside its gap) or when already near: passing side by side costs nothing
        cx, cy = relx[:, :m], rely[:, :m]
        t_ca = np.maximum((rx * cx + ry * cy) / np.maximum(cx * cx + cy * cy, 1e-12), 0.0)
        miss = np.hypot(rx - cx * t_ca, ry - cy * t_ca)
        excess = np.maximum(closing - cap, 0.0)
        excess[:, :m] *= (miss < rad + (AVOID_MARGIN + COURSE_MARGIN)) | (g[:, :m] < NEAR_GAP)
        excess *= np.where(g < FULL_SHARE_GAP, 1.0, self._share)
        side = relx * ny - rely * nx  # along the right-hand normal (ny, -nx)
        sl = np.where(side >= -TIE_BIAS, excess, -excess) * self._slide
        wx = wx + (sl * ny - excess * nx).sum(axis=1)
        wy = wy + (-sl * nx - excess * ny).sum(axis=1)
        # the ball's keep-out is a hard limit: capped again on the summed command, since
        # the robots' corrections may push toward the ball (a defender squeezed by
        # attackers running past entered the 0.5 m circle); no slide, only the cap
        closing_ball = (wx - ovx[:, n]) * nx[:, n] + (wy - ovy[:, n]) * ny[:, n]
        hard = np.maximum(closing_ball - cap[:, n], 0.0)
        wx = wx - hard * nx[:, n]
        wy = wy - hard * ny[:, n]
        sp = np.hypot(wx, wy)
        cut = np.minimum(1.0, vmax / np.maximum(sp, 1e-9))
        wx *= cut
        wy *= cut

        # ---- heading: stop profile on the yaw error, own rate and acceleration
        want = tgt[:, 2]
        e = _wrap(np.where(np.isnan(want), yaw, want) - yaw)
        wmax = lim["max_yaw_rate"]
        if max_yaw_rate is not None:
            wmax = np.fmin(max_yaw_rate, wmax)
        ya = lim["max_yaw_accel"]
        w_last = last[:, 2]
        ae = np.abs(e)
        w_des = np.minimum(
            np.minimum(
                np.sqrt((2 * BRAKE_USE) * ya * np.maximum(ae - np.abs(w_last) * LAG, 0.0)),
                YAW_GAIN * ae,
            ),
            wmax,
        )
        w_des = np.copysign(w_des, e)

        out = last  # updated in place: the controller's memory is its last command
        out[:, 0] = wx * active
        out[:, 1] = wy * active
        out[:, 2] = (w_last + np.minimum(np.maximum(w_des - w_last, -ya * dt), ya * dt)) * active
        return out.copy()


def write_commands(
    commands: Commands,
    snapshot: Snapshot,
    world_vel: np.ndarray,
    rows: np.ndarray | slice | None = None,
) -> Commands:
    """Put world-frame velocities into ``commands.body_vel`` (all rows or ``rows``).

    The rotation uses the heading half a frame ahead: a robot that turns while it
    drives would otherwise curve away from its path by half its turn every frame.

    All rows of the usual float arrays go through :func:`_rotate_rows`, one compiled
    call for numpy's ten (~9 us a frame); it evaluates the same expressions in the
    same order, and its libm ``cos``/``sin`` give numpy's values here (checked on
    4 million headings and by the bit-identical episode replays).
    """
    bv, pose = commands.body_vel, snapshot.robot_pose
    if (
        rows is None
        and world_vel.__class__ is np.ndarray
        and bv.__class__ is np.ndarray
        and pose.__class__ is np.ndarray
        and world_vel.dtype == np.float64
        and bv.dtype == np.float64
        and pose.dtype == np.float64
        and world_vel.shape == bv.shape == pose.shape
        and bv.shape[1:] == (3,)
    ):
        _rotate_rows(pose, world_vel, bv, CONTROL_DT / 2)
        return commands
    sel = slice(None) if rows is None else rows
    yaw = snapshot.robot_pose[sel, 2] + world_vel[sel, 2] * (CONTROL_DT / 2)
    v = np.asarray(world_vel)[sel]
    c, s = np.cos(yaw), np.sin(yaw)
    commands.body_vel[sel, 0] = c * v[:, 0] + s * v[:, 1]
    commands.body_vel[sel, 1] = -s * v[:, 0] + c * v[:, 1]
    commands.body_vel[sel, 2] = v[:, 2]
    return commands


@kernel
def _rotate_rows(pose: np.ndarray, world_vel: np.ndarray, out: np.ndarray, half_dt: float):
    """:func:`write_commands` for all rows, element by element in numpy's order."""
    for i in range(pose.shape[0]):
        yaw = pose[i, 2] + world_vel[i, 2] * half_dt
        c, s = math.cos(yaw), math.sin(yaw)
        vx, vy = world_vel[i, 0], world_vel[i, 1]
        out[i, 0] = c * vx + s * vy
        out[i, 1] = -s * vx + c * vy
        out[i, 2] = world_vel[i, 2]


@kernel
def _drive(
    pose, vel, ball_pos, ball_vel, target, avoid_ball, ball_clearance, keep_out, max_speed,
    arrive_speed, max_yaw_rate, packed, last, body_vel, half_dt,
) -> None:  # fmt: skip
    """:meth:`MotionController.command_plan_view` then :func:`write_commands`: the motion
    kernel, then the rotation into body-frame commands (:func:`_rotate_rows`).

    ``packed`` holds the kernel's constant arrays back to back: the limits (4, n), the
    braking acceleration (n,), each robot's team side (n,) and avoidance share (n,),
    the acceleration table (_N_DIRS,) and the parameters (the rest)."""
    n = pose.shape[0]
    o = 4 * n
    _k.motion_command(
        pose, vel, ball_pos, ball_vel, target, avoid_ball, ball_clearance, keep_out,
        max_speed, arrive_speed, max_yaw_rate, packed[0:o].reshape(4, n),
        packed[o : o + n], packed[o + 3 * n : o + 3 * n + _N_DIRS], packed[o + n : o + 2 * n],
        packed[o + 2 * n : o + 3 * n], packed[o + 3 * n + _N_DIRS :], last,
    )  # fmt: skip
    _rotate_rows(pose, last, body_vel, half_dt)


def measure_command_time(calls: int = 1000, seed: int = 1) -> dict:
    """Median ms of :meth:`MotionController.command` (and with :func:`write_commands`)
    for 12 robots with episode-like options (every robot avoids the ball and both
    defense areas, as in a free kick), and of :meth:`~MotionController.command_reference`
    interleaved with it, so the speed-up is read under the same load. A benchmark,
    not a test: timings depend on the machine and its load. The first call (kernel
    compile or cache load) is not timed."""
    import statistics
    import time

    rng = np.random.default_rng(seed)
    pose = np.c_[rng.uniform(-3, 3, (N_ROBOTS, 2)), rng.uniform(-3, 3, N_ROBOTS)]
    vel = rng.normal(0.0, 1.0, (N_ROBOTS, 3))
    snap = Snapshot(0.0, pose, vel, np.array([0.5, 0.5, 0.0215]), np.zeros(3))
    plan = MotionPlan()
    plan.target[:] = np.c_[rng.uniform(-3, 3, (N_ROBOTS, 2)), rng.uniform(-3, 3, N_ROBOTS)]
    plan.avoid_ball[:] = True
    plan.ball_clearance[:] = 0.6
    plan.keep_out_defense[:] = KEEP_OUT_OWN | KEEP_OUT_OPPONENT
    kw = plan.kwargs()
    mc, ref, cmd = MotionController(), MotionController(), Commands()
    mc.command(snap, plan.target, **kw)
    mc.reset()
    t_cmd, t_both, t_ref = [], [], []
    for _ in range(calls):
        t0 = time.perf_counter()
        v = mc.command(snap, plan.target, **kw)
        t1 = time.perf_counter()
        write_commands(cmd, snap, v)
        t2 = time.perf_counter()
        ref.command_reference(snap, plan.target, **kw)
        t3 = time.perf_counter()
        t_cmd.append(t1 - t0)
        t_both.append(t2 - t0)
        t_ref.append(t3 - t2)
    return {
        "command_ms": 1e3 * statistics.median(t_cmd),
        "command_and_write_ms": 1e3 * statistics.median(t_both),
        "reference_command_ms": 1e3 * statistics.median(t_ref),
        "calls": calls,
    }
