"""The simulator: 60 Hz control frames over MuJoCo physics substeps.

Everything that moves is moved by an actuator or a contact: wheel servos
drive the robots, the kicker plate hits the ball, the dribbler roller spins
it. The simulator only translates radio-style commands into actuator
controls (the robot's firmware: wheel inverse kinematics, kick pulse,
dribbler speed) and reads the state back; after :meth:`Simulator.reset` it
never writes a position or a velocity.
"""

from __future__ import annotations

import ctypes
import functools
import math
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numba
import numpy as np
from llvmlite import ir
from numba.extending import intrinsic

from fkmujoco.constants import (
    CONTROL_DT,
    N_ROBOTS,
    TEAMS,
)
from fkmujoco.errors import SimulationError, UserError
from fkmujoco.jit import kernel
from fkmujoco.physics.firmware import WheelFirmware, frame_packed
from fkmujoco.physics.kicker import KickerModel
from fkmujoco.physics.scene import SceneOptions, robot_name, scene_xml
from fkmujoco.state import Commands, Snapshot

_INSTABILITY = np.array(
    [
        mujoco.mjtWarning.mjWARN_BADQACC,
        mujoco.mjtWarning.mjWARN_BADQVEL,
        mujoco.mjtWarning.mjWARN_BADQPOS,
        mujoco.mjtWarning.mjWARN_CONTACTFULL,
        mujoco.mjtWarning.mjWARN_CNSTRFULL,
    ],
    dtype=int,
)

TOUCH_SPEED_SLACK = 1.5
"""Factor on the fastest robot's speed in the touch bound (an equal-mass
collision can leave a robot with at most sqrt(2) of the faster speed)."""
TOUCH_ACCEL_SLACK = 20.0
"""m/s^2 of speed-up assumed within a frame (motors ~9 m/s^2, gravity on a
flying ball) in the touch bound."""
TOUCH_GAP = 0.01
"""m of extra clearance in the touch bound."""


@functools.lru_cache(maxsize=4)
def compiled_model(options: SceneOptions) -> mujoco.MjModel:
    """Compile once per option set; every simulator in a process shares it.

    Compiled lean: MuJoCo poses every body, geom and site at every step whether
    anything reads it or not, so the scene loses what only a viewer needs. MuJoCo's
    own passes drop the visual-only geoms (robot shells, field markings:
    ``MjSpec.discard_visual``) and fuse the 12 robots' static attachment frames
    into the world (``MjSpec.fuse_static``; the walls and goals stay static bodies of
    their own, see ``_build_field``); sites no actuator or sensor uses (the
    mouth markers) go too: about 1-2 us of a 33 us step in A/B runs. The motion is the same
    bit for bit (tested). ``scene_xml`` and ``fkmujoco/models/`` keep everything for viewers."""
    spec = mujoco.MjSpec.from_string(scene_xml(options))
    spec.discard_visual()
    for body in spec.bodies:  # walls and goals stay bodies (see _build_field)
        if not body.joints and any(g.contype or g.conaffinity for g in body.geoms):
            body.fuse = 0
    spec.fuse_static()
    used = {a.target for a in spec.actuators} | {
        n for sensor in spec.sensors for n in (sensor.objname, sensor.refname)
    }
    for site in list(spec.sites):
        if site.name not in used:
            spec.delete(site)
    return spec.compile()


@dataclass(frozen=True)
class _Index:
    """Addresses into qpos/qvel/ctrl, gathered once so that stepping is vectorised."""

    pose_qpos: np.ndarray  # (12, 3) x, y, yaw
    pose_qvel: np.ndarray  # (12, 3)
    wheel_ctrl: np.ndarray  # (12, 4)
    kicker_ctrl: np.ndarray  # (12,)
    dribbler_ctrl: np.ndarray  # (12,)
    ball_qpos: int
    ball_qvel: int
    touch_sensor: int  # sensordata address of the first of 12 consecutive touch sensors
    reach: float  # m from a robot's centre that its ball-touching geoms can reach

    @classmethod
    def of(cls, m: mujoco.MjModel) -> _Index:
        def jq(name):
            return m.jnt_qposadr[m.joint(name).id]

        def jv(name):
            return m.jnt_dofadr[m.joint(name).id]

        names = [robot_name(t, i) for t in TEAMS for i in range(N_ROBOTS // 2)]
        touch = [int(m.sensor_adr[m.sensor(f"touch_{n}").id]) for n in names]
        if touch != list(range(touch[0], touch[0] + N_ROBOTS)):
            raise RuntimeError("touch sensors must be consecutive, in robot order")
        ball_j = m.joint("ball").id
        return cls(
            reach=_reach(m, m.body(f"{names[0]}/base").id, m.geom("ball").id),
            pose_qpos=np.array([[jq(f"{n}/{j}") for j in ("x", "y", "yaw")] for n in names]),
            pose_qvel=np.array([[jv(f"{n}/{j}") for j in ("x", "y", "yaw")] for n in names]),
            wheel_ctrl=np.array(
                [[m.actuator(f"{n}/wheel{k}").id for k in range(1, 5)] for n in names]
            ),
            kicker_ctrl=np.array([m.actuator(f"{n}/kicker").id for n in names]),
            dribbler_ctrl=np.array([m.actuator(f"{n}/dribbler").id for n in names]),
            ball_qpos=int(m.jnt_qposadr[ball_j]),
            ball_qvel=int(m.jnt_dofadr[ball_j]),
            touch_sensor=touch[0],
        )


def _reach(m: mujoco.MjModel, base: int, ball: int) -> float:
    """Radius around the robot's centre outside which none of its geoms that
    collide with the ball can be: mesh vertices and the corners of the other
    geoms' bounding boxes, plus margins, at the kicker's full stroke (from the
    compiled model, at the reference pose), plus the ball's radius."""
    d = mujoco.MjData(m)
    mujoco.mj_kinematics(m, d)

    def under(b: int) -> bool:
        while b > 0:
            if b == base:
                return True
            b = m.body_parentid[b]
        return False

    reach, stroke = 0.0, 0.0
    for g in range(m.ngeom):
        collides = (m.geom_contype[g] & m.geom_conaffinity[ball]) or (
            m.geom_conaffinity[g] & m.geom_contype[ball]
        )
        if collides and under(m.geom_bodyid[g]):
            mesh = m.geom_dataid[g]
            if m.geom_type[g] == mujoco.mjtGeom.mjGEOM_MESH:  # its hull's vertices
                start, n = m.mesh_vertadr[mesh], m.mesh_vertnum[mesh]
                corners = m.mesh_vert[start : start + n]
            else:
                centre, half = m.geom_aabb[g][:3], m.geom_aabb[g][3:]
                corners = centre + half * np.array(
                    [[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]
                )
            world = d.geom_xpos[g] + corners @ d.geom_xmat[g].reshape(3, 3).T
            off = np.hypot(*(world[:, :2] - d.xpos[base][:2]).T).max()
            reach = max(reach, off + m.geom_margin[g])
    for j in range(m.njnt):
        if m.jnt_type[j] == mujoco.mjtJoint.mjJNT_SLIDE and under(m.jnt_bodyid[j]):
            if m.body_parentid[m.jnt_bodyid[j]] == base:  # the kicker plate
                stroke = max(stroke, float(m.jnt_range[j].max()))
    return reach + stroke + m.geom_rbound[ball] + m.geom_margin[ball]


@kernel
def _frame_start(body_vel, kick, qpos, qvel, pose_qpos, pose_qvel, ball_qpos, ball_qvel, bound):
    """Per-frame checks in one compiled call.

    Returns (first robot with a non-finite command or -1, any kick requested,
    whether a robot might touch the ball within the frame). The last is a
    conservative bound: every robot is farther from the ball than its reach
    plus what ball and fastest robot can close in one frame (``bound``:
    reach, frame time, speed slack, acceleration slack, gap)."""
    bad = -1
    kicking = False
    for i in range(body_vel.shape[0]):
        ok = math.isfinite(kick[i])
        for a in range(body_vel.shape[1]):
            ok = ok and math.isfinite(body_vel[i, a])
        if not ok and bad < 0:
            bad = i
        kicking = kicking or kick[i] != 0.0
    reach, dt, k_speed, accel, gap = bound[0], bound[1], bound[2], bound[3], bound[4]
    v_robot = 0.0
    for i in range(pose_qvel.shape[0]):
        v_robot = max(v_robot, math.hypot(qvel[pose_qvel[i, 0]], qvel[pose_qvel[i, 1]]))
    v_ball = math.sqrt(qvel[ball_qvel] ** 2 + qvel[ball_qvel + 1] ** 2 + qvel[ball_qvel + 2] ** 2)
    closing = reach + dt * (v_ball + k_speed * v_robot + accel * dt) + gap
    bx, by = qpos[ball_qpos], qpos[ball_qpos + 1]
    near = False
    for i in range(pose_qpos.shape[0]):
        if math.hypot(bx - qpos[pose_qpos[i, 0]], by - qpos[pose_qpos[i, 1]]) <= closing:
            near = True
    return bad, kicking, near


def _mj_step_address() -> int:
    """Address of the C function ``mj_step`` in the MuJoCo library the bindings load
    (0 if it cannot be found: the simulator then steps from Python)."""
    try:
        lib = next(Path(mujoco.__file__).parent.glob("libmujoco.so*"))
        return int(ctypes.cast(ctypes.CDLL(str(lib)).mj_step, ctypes.c_void_p).value or 0)
    except (StopIteration, OSError, AttributeError):
        return 0


_MJ_STEP = _mj_step_address()
_NO_SENSORS = int(mujoco.mjtDisableBit.mjDSBL_SENSOR)


@intrinsic
def _call_mj_step(typingctx, fn, model, data):
    """Call ``mj_step(model, data)`` through its address from compiled code (the
    addresses are arguments, so the kernel below stays cacheable)."""
    sig = numba.types.void(numba.types.intp, numba.types.intp, numba.types.intp)

    def codegen(context, builder, signature, args):
        i64 = ir.IntType(64)
        f = builder.inttoptr(args[0], ir.FunctionType(ir.VoidType(), [i64, i64]).as_pointer())
        builder.call(f, [args[1], args[2]])
        return context.get_dummy_value()

    return sig, codegen


@kernel
def _substeps(fn, model, data, n, pulse, kicker_ctrl, ctrl, touch_now, touch):
    """The frame's ``n`` physics steps one by one, in one compiled call: the kick
    pulse (``pulse`` steps, 0 = none) ends on time and ``touch`` collects which
    robots' touch sensors read > 0 at any step. From Python the same loop costs
    ~2 us a step in call overhead (the sensors must be read between steps).

    Bypassing the bindings has one cost: a MuJoCo *fatal* error (``mju_error``) in
    a step would end the process instead of raising. MuJoCo raises those for broken
    models and exhausted memory only; a diverging simulation comes as warnings,
    which :meth:`Simulator._check_stable` turns into an error after the frame."""
    touch[:] = False
    for k in range(n):
        if pulse and k == pulse:  # the kick pulse ends
            for a in kicker_ctrl:
                ctrl[a] = 0.0
        _call_mj_step(fn, model, data)
        for i in range(touch.shape[0]):
            if touch_now[i] > 0.0:
                touch[i] = True


STEPPED = -1
"""``_frame``: the frame's substeps ran and MuJoCo flagged no instability."""
UNSTABLE = -2
"""``_frame``: the substeps ran and MuJoCo flagged an instability."""
NOT_STEPPED = -3
"""``_frame``: the substeps are left to Python (a kick is requested, or no compiled
stepping); ``NOT_STEPPED - 1`` when a robot may touch the ball within the frame."""


@kernel
def _frame(
    fn, model, data, n, body_vel, kick, dribble, qpos, qvel, act_vel, ctrl, robots,
    ball_qpos, ball_qvel, bound, integral, firmware, dribbler_speed, touch_now, touch,
    flags, no_sensors, warnings, unstable,
) -> int:  # fmt: skip
    """A control frame in one compiled call: :func:`_frame_start`'s checks, the wheel
    firmware, the dribblers and, unless a kick is requested (the kickers fire from
    Python, in a few frames of an episode) or ``fn`` is 0, the ``n`` substeps and the
    stability check. What :meth:`Simulator.step` does from Python, step by step and in
    the same order; tests hold the two to the same states bit for bit.

    ``robots`` (12, 12) holds each robot's addresses: qpos and qvel of (x, y, yaw)
    (columns 0-5), the wheel, dribbler and kicker actuators (6-9, 10, 11). With every
    robot out of the ball's reach the substeps run with the sensors off (``flags``: a
    view of the model's ``opt.disableflags``, ``no_sensors`` the bit, restored after),
    as ``mj_step(m, d, n)`` from Python runs them. ``warnings`` are MuJoCo's warning
    counters, ``unstable`` the bit mask of those that mean a diverging simulation.
    Returns the first robot with a non-finite command (nothing written), or STEPPED,
    UNSTABLE, NOT_STEPPED (- 1 when a robot may touch the ball)."""
    bad, kicking, near = _frame_start(
        body_vel, kick, qpos, qvel, robots[:, 0:3], robots[:, 3:6], ball_qpos, ball_qvel, bound
    )
    if bad >= 0:
        return bad
    frame_packed(body_vel, act_vel, ctrl, robots[:, 6:10], integral, firmware)
    for i in range(robots.shape[0]):
        ctrl[robots[i, 10]] = dribble[i] * dribbler_speed[i]
    if kicking or fn == 0:
        return NOT_STEPPED - 1 if near else NOT_STEPPED
    if near:
        _substeps(fn, model, data, n, 0, robots[:, 11], ctrl, touch_now, touch)
    else:
        old = flags[0]
        flags[0] = old | no_sensors
        for _ in range(n):
            _call_mj_step(fn, model, data)
        flags[0] = old
        touch[:] = False
    for k in range(warnings.shape[0]):
        if (unstable >> k) & 1 != 0 and warnings[k] > 0:
            return UNSTABLE
    return STEPPED


def _option_flags_view(model: mujoco.MjModel) -> np.ndarray | None:
    """``model.opt.disableflags`` as a one-element int32 view of MuJoCo's memory, for
    compiled code (None if it cannot be found: the simulator then sets it from Python).

    The bindings expose the field as a Python int, not an array; its place is found by
    writing two marker values through the bindings and looking for the one int32 that
    follows them in the bytes after ``opt.gravity`` (a view into the same struct,
    whose integer fields come after its floating-point ones). The model is left as
    it was."""
    opt = model.opt
    base = opt.gravity.ctypes.data
    window = np.ctypeslib.as_array((ctypes.c_int32 * 256).from_address(base))
    before = opt.disableflags
    found = None
    try:
        for marker in (0x2A5A0000, 0x15A50000):
            opt.disableflags = before | marker
            hits = set(np.flatnonzero(window == (before | marker)).tolist())
            found = hits if found is None else found & hits
    finally:
        opt.disableflags = before
    if found is None or len(found) != 1:
        return None
    k = found.pop()
    view = window[k : k + 1]
    return view if int(view[0]) == before else None


def _rows_view(a: np.ndarray, addresses: np.ndarray) -> np.ndarray | None:
    """``a[addresses]`` for an (n, k) address table as a strided view of ``a`` when the
    rows are evenly spaced runs of consecutive addresses, else None (MuJoCo's arrays
    never move, so the view stays valid)."""
    n, k = addresses.shape
    start = int(addresses[0, 0])
    stride = int(addresses[1, 0] - addresses[0, 0]) if n > 1 else k
    want = start + stride * np.arange(n)[:, None] + np.arange(k)[None, :]
    if stride < k or not np.array_equal(addresses, want) or start + stride * (n - 1) + k > len(a):
        return None
    step = a.strides[0]
    return np.lib.stride_tricks.as_strided(a[start:], shape=(n, k), strides=(stride * step, step))


class Simulator:
    """The 12-robot scene, stepped at the 60 Hz control rate.

    ``step(commands)`` runs ``substeps`` physics steps and returns a
    :class:`Snapshot`. Touches of the ball by each robot are collected at
    every substep (the rules need them: a 2 ms rebound falls between frames).
    The physics is deterministic: the same placement and commands give the
    same states; an episode's randomness lives in its own seeded generator.
    """

    def __init__(self, options: SceneOptions | None = None):
        self.options = options or SceneOptions()
        self.model = compiled_model(self.options)
        self.data = mujoco.MjData(self.model)
        self.idx = _Index.of(self.model)
        self.substeps = max(1, round(CONTROL_DT / self.model.opt.timestep))
        self.kicker = KickerModel.for_options(self.options, self.model.opt.timestep)
        self.firmware = WheelFirmware(self.options.robot, N_ROBOTS)
        self._last_kick = np.full(N_ROBOTS, -np.inf)
        self._kicked_any = False  # whether any _last_kick is finite
        # after a kick: the snapshots' kicker_ready, shared while it does not change, and
        # the robots whose kicker is still recharging (see _ready)
        self._ready_now: np.ndarray | None = None
        self._recharging: list[int] = []
        self._touch = np.zeros(N_ROBOTS, dtype=bool)
        a = self.idx.touch_sensor
        self._touch_now = self.data.sensordata[a : a + N_ROBOTS]  # a view, read every substep
        self._bound = np.array(
            [self.idx.reach, CONTROL_DT, TOUCH_SPEED_SLACK, TOUCH_ACCEL_SLACK, TOUCH_GAP]
        )
        self._warning = self.data.warning
        self._opt = self.model.opt
        # MuJoCo's arrays, fetched once (each attribute access builds a new view)
        self._qpos, self._qvel = self.data.qpos, self.data.qvel
        self._ctrl, self._act_vel = self.data.ctrl, self.data.actuator_velocity
        self._warning_number = self._warning.number  # a live view of the counters
        # per-substep touch readings of one frame, for stepping from Python: the frame's
        # touches are the robots with any reading > 0 (touch sensors are >= 0)
        self._touch_steps = np.zeros((self.substeps, N_ROBOTS))
        self._addresses = (_MJ_STEP, self.model._address, self.data._address)
        self._dribbler_speed = float(self.options.robot.dribbler_speed)
        self._rated_rollers = np.full(N_ROBOTS, self._dribbler_speed)
        self._kick_recharge = self.options.robot.kick_recharge
        ix = self.idx
        self._ball_pos_slice = slice(ix.ball_qpos, ix.ball_qpos + 3)
        # the robots' (x, y, yaw) as strided views of qpos / qvel when each robot's joints
        # are laid out one robot after another (a copy of a view is cheaper than numpy's
        # fancy indexing with the (12, 3) address table)
        self._pose_view = _rows_view(self._qpos, ix.pose_qpos)
        self._vel_view = _rows_view(self._qvel, ix.pose_qvel)
        self._all_ready = np.ones(N_ROBOTS, dtype=bool)
        self._all_ready.flags.writeable = False  # shared by every snapshot before a kick
        self._ball_vel_slice = slice(ix.ball_qvel, ix.ball_qvel + 3)
        # the ball's position and velocity as views, fetched once (slicing qpos anew each
        # frame costs more than the copy)
        self._ball_pos_view = self._qpos[self._ball_pos_slice]
        self._ball_vel_view = self._qvel[self._ball_vel_slice]
        # what the compiled frame (_frame) takes, gathered once: each robot's addresses
        # in one table, the firmware's state and constants, the option flags' view
        self._robot_table = np.ascontiguousarray(
            np.c_[
                ix.pose_qpos, ix.pose_qvel, ix.wheel_ctrl, ix.dribbler_ctrl, ix.kicker_ctrl
            ].astype(np.int64)
        )
        self._firmware_arrays = self.firmware.kernel_arrays()
        flags = _option_flags_view(self.model)
        # without the flags' view (or mj_step's address) _frame leaves the substeps to
        # Python (fn = 0), and the placeholder is never read
        self._frame_fn = _MJ_STEP if flags is not None else 0
        self._flags = flags if flags is not None else np.zeros(1, dtype=np.int32)
        self._unstable_mask = int(sum(1 << int(k) for k in _INSTABILITY))
        self.frame = 0
        self.kicks: list[tuple[float, int, float]] = []  # (t, robot, commanded speed)

    # ------------------------------------------------------------------ reset
    def reset(
        self,
        robot_pose: np.ndarray,
        ball_xy: tuple[float, float] | np.ndarray,
        ball_vel: tuple[float, float] = (0.0, 0.0),
    ) -> Snapshot:
        """Place everything at rest (the only place positions are written)."""
        pose = np.asarray(robot_pose, dtype=float)
        if pose.shape != (N_ROBOTS, 3):
            raise UserError(f"robot placement must be {N_ROBOTS} x 3 (x, y, yaw), got {pose.shape}")
        f = self.options.field
        lim_x = f.half_length + f.runoff - self.options.robot.radius
        lim_y = f.half_width + f.runoff - self.options.robot.radius
        for i, (x, y, yaw) in enumerate(pose):
            if not all(math.isfinite(v) for v in (x, y, yaw)):
                raise UserError(f"robot {i} placement ({x}, {y}, {yaw}) is not finite")
            if abs(x) > lim_x or abs(y) > lim_y:
                raise UserError(f"robot {i} placement ({x:g}, {y:g}) is off the field")
        bx, by = (float(v) for v in ball_xy)
        if not (math.isfinite(bx) and math.isfinite(by)):
            raise UserError(f"ball placement ({bx}, {by}) is not finite")
        r_ball = self.options.ball.radius
        if (
            abs(bx) > f.half_length + f.runoff - r_ball
            or abs(by) > f.half_width + f.runoff - r_ball
        ):
            raise UserError(f"ball placement ({bx:g}, {by:g}) is off the field")
        m, d, ix = self.model, self.data, self.idx
        mujoco.mj_resetData(m, d)
        d.qpos[ix.pose_qpos] = pose
        d.qpos[ix.ball_qpos : ix.ball_qpos + 3] = (bx, by, r_ball)
        d.qpos[ix.ball_qpos + 3 : ix.ball_qpos + 7] = (1, 0, 0, 0)
        d.qvel[ix.ball_qvel : ix.ball_qvel + 2] = ball_vel
        # a ball set moving is set rolling, not sliding
        speed = math.hypot(*ball_vel)
        if speed > 0:
            d.qvel[ix.ball_qvel + 3 : ix.ball_qvel + 5] = (
                -ball_vel[1] / r_ball,
                ball_vel[0] / r_ball,
            )
        mujoco.mj_forward(m, d)
        self._last_kick[:] = -np.inf
        self._kicked_any = False
        self._ready_now, self._recharging = None, []
        self._touch[:] = False
        self.firmware.reset()
        self.frame = 0
        self.kicks = []
        return self.snapshot()

    def place_robot(self, robot: int, pose, vel=(0.0, 0.0, 0.0)) -> None:
        """Put one robot at ``pose`` (x, y, yaw) moving at ``vel`` (world vx, vy, yaw rate).

        For a caller that places things by request (the SSL server's teleports, the
        referee's placement of absent robots); play itself never does. The robot's
        firmware forgets its integrated error. Positions are checked by the caller."""
        ix, d = self.idx, self.data
        d.qpos[ix.pose_qpos[robot]] = pose
        d.qvel[ix.pose_qvel[robot]] = vel
        self.firmware.reset_robot(robot)
        mujoco.mj_forward(self.model, d)

    def place_ball(self, pos, vel=(0.0, 0.0, 0.0), roll: bool = False) -> None:
        """Put the ball at ``pos`` (x, y, z) moving at ``vel``, without spin, or with the
        spin of rolling along the carpet if ``roll`` (see :meth:`place_robot`)."""
        ix, d, r = self.idx, self.data, self.options.ball.radius
        d.qpos[ix.ball_qpos : ix.ball_qpos + 3] = pos
        d.qpos[ix.ball_qpos + 3 : ix.ball_qpos + 7] = (1, 0, 0, 0)
        d.qvel[ix.ball_qvel : ix.ball_qvel + 3] = vel
        spin = (-vel[1] / r, vel[0] / r, 0.0) if roll else (0.0, 0.0, 0.0)
        d.qvel[ix.ball_qvel + 3 : ix.ball_qvel + 6] = spin
        mujoco.mj_forward(self.model, d)

    # ------------------------------------------------------------------ state
    @property
    def time(self) -> float:
        return float(self.data.time)

    def ball_in_mouth(self) -> np.ndarray:
        """(12,) whether the ball sits in each robot's mouth (kickable)."""
        d, ix = self.data, self.idx
        pose = d.qpos[ix.pose_qpos]
        ball = d.qpos[ix.ball_qpos : ix.ball_qpos + 3]
        dx, dy = ball[0] - pose[:, 0], ball[1] - pose[:, 1]
        c, s = np.cos(pose[:, 2]), np.sin(pose[:, 2])
        fwd = c * dx + s * dy
        side = -s * dx + c * dy
        k = self.kicker
        return (
            (fwd > k.mouth_min)
            & (fwd < k.mouth_max)
            & (np.abs(side) < k.mouth_half_width)
            & (ball[2] < 0.05)
        )

    def snapshot(self) -> Snapshot:
        """The state now, in new arrays (a recording keeps every frame's snapshot).

        Reads MuJoCo's arrays through the views fetched once in ``__init__``: each
        ``data.qpos`` access would build a new view."""
        ix, qpos, qvel = self.idx, self._qpos, self._qvel
        t = self.data.time
        pv, vv = self._pose_view, self._vel_view
        return Snapshot(
            float(t),
            pv.copy() if pv is not None else qpos[ix.pose_qpos],  # fancy indexing copies
            vv.copy() if vv is not None else qvel[ix.pose_qvel],
            self._ball_pos_view.copy(),
            self._ball_vel_view.copy(),
            self._ready(t),
            self._touch.copy(),
        )

    def _ready(self, t: float) -> np.ndarray:
        """(12,) kicker recharged: ``t - last kick >= recharge``, as a read-only array
        shared by the snapshots while it does not change (all True before any kick, when
        every last kick is -inf). After a kick it changes only when a robot that kicked
        recharges (time only goes on, and the test is monotonic in it): that robot's
        test, in the same arithmetic, is all a frame asks until then."""
        if not self._kicked_any:
            return self._all_ready
        ready = self._ready_now
        if ready is None or any(
            (t - self._last_kick[i]) >= self._kick_recharge for i in self._recharging
        ):
            ready = (t - self._last_kick) >= self._kick_recharge
            ready.flags.writeable = False
            self._ready_now = ready
            self._recharging = np.flatnonzero(~ready).tolist()
        return ready

    # ------------------------------------------------------------------- step
    def step(self, commands: Commands, dribbler_speed: np.ndarray | None = None) -> Snapshot:
        """Apply one frame of commands, run the physics substeps, return the state.

        ``dribbler_speed`` (12,) sets each roller's speed (rad/s, 0 up to the rated
        ``RobotParams.dribbler_speed``) where ``commands.dribble`` is on; None runs every
        dribbling roller at the rated speed (what the kicker's dribbling table is fitted
        for). The SSL protocol's ``dribbler_speed`` in rpm comes through here.

        One compiled call (:func:`_frame`) checks the commands, runs the firmware and
        the substeps; a frame with a kick requested goes on here, from Python."""
        body_vel = np.asarray(commands.body_vel, dtype=float)
        kick = np.asarray(commands.kick_speed, dtype=float)
        dribble = np.asarray(commands.dribble, dtype=bool)
        ix = self.idx
        m_addr, d_addr = self._addresses[1], self._addresses[2]
        integral, packed = self._firmware_arrays
        rollers = self._rated_rollers if dribbler_speed is None else self._rollers(dribbler_speed)
        code = _frame(
            self._frame_fn, m_addr, d_addr, self.substeps, body_vel, kick, dribble,
            self._qpos, self._qvel, self._act_vel, self._ctrl, self._robot_table,
            ix.ball_qpos, ix.ball_qvel, self._bound, integral, packed,
            rollers, self._touch_now, self._touch,
            self._flags, _NO_SENSORS, self._warning_number, self._unstable_mask,
        )  # fmt: skip
        if code >= 0:
            raise UserError(f"command for robot {code} is not finite")
        if code == UNSTABLE:
            self._check_stable()
        elif code <= NOT_STEPPED:
            pulse = self._fire_kickers(kick, dribble) if kick.any() else 0
            self._step_physics(pulse, code < NOT_STEPPED)
            self._check_stable()
        self.frame += 1
        return self.snapshot()

    def _rollers(self, dribbler_speed: np.ndarray) -> np.ndarray:
        """(12,) roller speeds asked for, clipped to 0 .. the rated speed (rad/s)."""
        roller = np.asarray(dribbler_speed, dtype=float)
        if roller.shape != (N_ROBOTS,) or not np.isfinite(roller).all():
            raise UserError(f"dribbler speeds {roller.tolist()} are not {N_ROBOTS} finite numbers")
        return np.clip(roller, 0.0, self._dribbler_speed)

    def _step_physics(self, pulse: int, near: bool) -> None:
        """The frame's substeps from Python: one by one, reading the touch sensors, when
        a robot may touch the ball or a kick pulse runs; else in one call, sensors off."""
        m, d, ix = self.model, self.data, self.idx
        if (pulse or near) and _MJ_STEP:
            # a robot may touch the ball: read the sensors after every substep
            fn, m_addr, d_addr = self._addresses
            _substeps(
                fn, m_addr, d_addr, self.substeps, pulse, ix.kicker_ctrl, self._ctrl,
                self._touch_now, self._touch,
            )  # fmt: skip
        elif pulse or near:  # the same from Python (the readings reduced once after)
            steps, touch_now, step = self._touch_steps, self._touch_now, mujoco.mj_step
            for k in range(self.substeps):
                if pulse and k == pulse:  # the kick pulse ends
                    self._ctrl[ix.kicker_ctrl] = 0.0
                step(m, d)
                steps[k] = touch_now
            np.greater(steps.max(axis=0), 0.0, out=self._touch)
        else:
            # every robot is out of reach of the ball for the whole frame: no touch to
            # read, so MuJoCo skips the sensors (they only report; the motion is the same
            # bit for bit, tested)
            opt = self._opt
            flags = opt.disableflags
            opt.disableflags = flags | _NO_SENSORS
            try:
                mujoco.mj_step(m, d, self.substeps)
            finally:
                opt.disableflags = flags
            self._touch[:] = False

    def _fire_kickers(self, kick: np.ndarray, dribble: np.ndarray) -> int:
        """Start the plate pulse of every charged kicker holding the ball; its length."""
        vmax = self.options.robot.kick_speed_max
        if (kick > vmax + 1e-9).any() or (kick < 0).any():
            i = int(np.argmax((kick > vmax + 1e-9) | (kick < 0)))
            raise UserError(f"kick speed {kick[i]:g} m/s for robot {i} is outside 0..{vmax:g}")
        d, ix = self.data, self.idx
        fire = (kick > 0) & ((d.time - self._last_kick) >= self.options.robot.kick_recharge)
        if fire.any():
            fire &= self.ball_in_mouth()
        if not fire.any():
            return 0
        for i in np.flatnonzero(fire):
            d.ctrl[ix.kicker_ctrl[i]] = self.kicker.force_for(kick[i], bool(dribble[i]))
            self._last_kick[i] = d.time
            self._kicked_any = True
            self._ready_now = None  # kicker_ready changes with this kick
            self.kicks.append((float(d.time), int(i), float(kick[i])))
        return self.kicker.pulse_steps

    def _check_stable(self) -> None:
        """MuJoCo flags non-finite or exploding states (and resets them): raise instead."""
        number = self._warning_number
        if np.count_nonzero(number) and number[_INSTABILITY].any():
            kind = int(_INSTABILITY[np.argmax(number[_INSTABILITY] > 0)])
            raise SimulationError(
                f"MuJoCo warning {mujoco.mjtWarning(kind).name} at t = {self.data.time:.3f} s"
            )
