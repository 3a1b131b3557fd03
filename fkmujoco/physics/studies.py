"""Validation studies of the physics: what ``fkmujoco physics`` reports.

Each study sets up the scene once (``Simulator.reset``), then only commands
the robots, exactly as play does, and measures what comes out: the ball's
roll-out, kick calibration, omni-wheel tracking and limits, dribbling,
receiving, bounces and tunnelling. Every number in ``docs/physics.md``
comes from here.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import asdict, dataclass, field, replace

import numpy as np

from fkmujoco.constants import CONTROL_DT, N_ROBOTS, KickerCalibration
from fkmujoco.physics.calibration import kicker_calibration
from fkmujoco.physics.criteria import CRITERIA, Criterion
from fkmujoco.physics.scene import SceneOptions
from fkmujoco.physics.simulator import Simulator
from fkmujoco.state import Commands, Snapshot


@dataclass
class StudyItem:
    """One line of the physics report."""

    name: str
    value: float
    target: str
    passed: bool
    unit: str = ""
    detail: str = ""

    def __post_init__(self) -> None:
        # numpy scalars leak in from the measurements; the report is plain JSON
        self.value = float(self.value)
        self.passed = bool(self.passed)

    def as_json(self) -> dict:
        d = asdict(self)
        d["pass"] = d.pop("passed")
        return d

    @classmethod
    def measured(
        cls,
        name: str,
        value: float,
        criterion: Criterion | str,
        detail: str = "",
        requires: bool = True,
    ) -> StudyItem:
        """An item judged by ``criterion`` (or the family of that name in
        :data:`~fkmujoco.physics.criteria.CRITERIA`): target text, unit and
        verdict all come from it. ``requires`` is a precondition of the
        measurement itself (e.g. that the first kick fired)."""
        c = CRITERIA[criterion] if isinstance(criterion, str) else criterion
        return cls(name, value, c.target, bool(requires) and c.check(float(value)), c.unit, detail)


@dataclass
class StudyResult:
    items: list[StudyItem]
    series: dict[str, np.ndarray] = field(default_factory=dict)
    """Arrays for plots (time, speed, ...)."""


def parked_pose() -> np.ndarray:
    """All robots in the run-off along the touch lines, out of the way."""
    pose = np.zeros((N_ROBOTS, 3))
    for i in range(N_ROBOTS):
        side = -1 if i < N_ROBOTS // 2 else 1
        pose[i] = (-3.0 + (i % (N_ROBOTS // 2)) * 1.2, side * 3.45, 0.0)
    return pose


def _ball_local(s: Snapshot, robot: int) -> np.ndarray:
    x, y, yaw = s.robot_pose[robot]
    d = s.ball_pos[:2] - (x, y)
    c, si = math.cos(yaw), math.sin(yaw)
    return np.array([c * d[0] + si * d[1], -si * d[0] + c * d[1]])


def hold_distance(sim: Simulator) -> float:
    """Robot centre to ball centre when the ball rests against the kicker plate."""
    return sim.kicker.hold_distance


# --------------------------------------------------------------------------
# Ball
# --------------------------------------------------------------------------
def _kick_and_track(sim: Simulator, speed: float, start, heading: float, seconds: float):
    pose = parked_pose()
    pose[0] = (start[0], start[1], heading)
    rest = hold_distance(sim)
    ball = (start[0] + rest * math.cos(heading), start[1] + rest * math.sin(heading))
    sim.reset(pose, ball)
    cmd = Commands()
    cmd.kick_speed[0] = speed
    s = sim.step(cmd)
    cmd.kick_speed[0] = 0.0
    t, v, z = [s.t], [float(np.hypot(*s.ball_vel[:2]))], [float(s.ball_pos[2])]
    for _ in range(int(seconds / CONTROL_DT)):
        s = sim.step(cmd)
        t.append(s.t)
        v.append(float(np.hypot(*s.ball_vel[:2])))
        z.append(float(s.ball_pos[2]))
        if v[-1] < 0.02:
            break
    return np.array(t), np.array(v), np.array(z), sim.kicks


def rollout_phases(t: np.ndarray, v: np.ndarray) -> tuple[float, float, float, float]:
    """(sliding decel, switch speed, rolling decel, switch time) from a speed trace.

    Two straight lines fitted with the breakpoint that minimises the squared
    error: robust to the few-millimetre hop after a kick, which makes the
    per-frame speed advance in steps while the ball is airborne.
    """
    best = None
    n = len(t)
    for k in range(4, n - 4):
        p1 = np.polyfit(t[:k], v[:k], 1)
        p2 = np.polyfit(t[k:], v[k:], 1)
        sse = np.sum((np.polyval(p1, t[:k]) - v[:k]) ** 2) + np.sum(
            (np.polyval(p2, t[k:]) - v[k:]) ** 2
        )
        if best is None or sse < best[0]:
            best = (sse, k, p1, p2)
    _, k, p1, p2 = best
    # the switch is where the two lines meet
    t_sw = (p2[1] - p1[1]) / (p1[0] - p2[0]) if p1[0] != p2[0] else t[k]
    return float(-p1[0]), float(np.polyval(p1, t_sw)), float(-p2[0]), float(t_sw)


def study_rollout(options: SceneOptions | None = None) -> StudyResult:
    """Kick the ball along the long diagonal and read the two phases off its speed."""
    sim = Simulator(options)
    items: list[StudyItem] = []
    series: dict[str, np.ndarray] = {}
    for v0 in (3.0, 5.0):
        heading = math.atan2(5.6, 8.6)
        t, v, z, _ = _kick_and_track(sim, v0, (-4.3, -2.8), heading, 3.0)
        a_s, v_sw, a_r, _ = rollout_phases(t, v)
        kick_v = v0
        tag = f"rollout_{v0:g}"
        items += [
            StudyItem.measured(f"{tag}_sliding_decel", a_s, "rollout_sliding_decel"),
            StudyItem.measured(
                f"{tag}_switch_ratio",
                v_sw / kick_v,
                "rollout_switch_ratio",
                f"switch at {v_sw:.2f} m/s of {kick_v:.2f} m/s",
            ),
            StudyItem.measured(f"{tag}_rolling_decel", a_r, "rollout_rolling_decel"),
            StudyItem.measured(
                f"{tag}_hop",
                float(z.max() - z[-1]),
                "rollout_hop",
                "highest ball centre above resting height after the kick",
            ),
        ]
        series[f"rollout_{v0:g}_t"] = t - t[0]
        series[f"rollout_{v0:g}_v"] = v
    return StudyResult(items, series)


# --------------------------------------------------------------------------
# Kicker
# --------------------------------------------------------------------------
def measure_kick(sim: Simulator, speed: float, dribble: bool, offset_y: float = 0.0):
    """Ball speed and direction one frame after a kick command (or None if no kick)."""
    pose = parked_pose()
    pose[0] = (-2.0, 0.0, 0.0)
    rest = hold_distance(sim)
    sim.reset(pose, (-2.0 + rest, offset_y))
    cmd = Commands()
    cmd.dribble[0] = dribble
    if dribble:  # let the roller take hold of the ball, as before a real pass
        for _ in range(20):
            sim.step(cmd)
    cmd.kick_speed[0] = speed
    s = sim.step(cmd)
    fired = bool(sim.kicks)
    v = s.ball_vel[:2]
    return fired, float(np.hypot(*v)), math.degrees(math.atan2(v[1], v[0]))


def calibrate_kicker(
    options: SceneOptions | None = None,
    iterations: int = 4,
    start: KickerCalibration | None = None,
) -> tuple[KickerCalibration, dict[str, np.ndarray]]:
    """Fixed-point iteration u <- u * v_wanted / v_measured, per table entry,
    from ``start`` (default: the package's table). Returns the new table and
    the residuals (measured/commanded - 1) of the last iteration."""
    sim = Simulator(options)
    cal = kicker_calibration() if start is None else start
    speeds = np.array(cal.speeds)
    errors: dict[str, np.ndarray] = {}
    for _ in range(iterations):
        sim.kicker = sim.kicker.with_calibration(cal)
        new = {}
        for mode, dribble in (("plain", False), ("dribbling", True)):
            table = np.array(getattr(cal, mode))
            measured = np.array([measure_kick(sim, float(v), dribble)[1] for v in speeds])
            errors[mode] = measured / speeds - 1.0
            new[mode] = tuple(round(float(u), 4) for u in table * speeds / measured)
        cal = replace(cal, **new)
    return cal, errors


def study_kick(options: SceneOptions | None = None) -> StudyResult:
    sim = Simulator(options)
    items: list[StudyItem] = []
    # half-integer speeds fall between the calibration table's entries
    speeds = np.arange(1.0, 8.01, 0.5)
    rows = {}
    for dribble in (False, True):
        meas, dirs = [], []
        # a dribbled ball below 1.5 m/s leaves with the roller's drag: the
        # calibration is stated from 1.5 m/s there (passes are faster)
        speeds = np.arange(1.5 if dribble else 1.0, 8.01, 0.5)
        for v in speeds:
            _, m, a = measure_kick(sim, float(v), dribble)
            meas.append(m)
            dirs.append(a)
        meas = np.array(meas)
        err = (meas - speeds) / speeds
        tag = "dribbling" if dribble else "plain"
        rows[tag] = meas
        rows[f"{tag}_cmd"] = speeds
        worst = float(np.abs(err).max())
        items.append(
            StudyItem.measured(
                f"kick_speed_error_{tag}",
                worst,
                "kick_speed_error",
                f"worst |measured/commanded - 1| over {speeds[0]:g}..8 m/s in 0.5 m/s steps",
            )
        )
        items.append(
            StudyItem.measured(
                f"kick_direction_error_{tag}", float(np.abs(dirs).max()), "kick_direction_error"
            )
        )
    # the 8 m/s cap: the simulator refuses more (checked in tests); here the top kick
    top = float(rows["plain"][-1])
    items.append(StudyItem.measured("kick_speed_at_cap", top, "kick_speed_at_cap"))
    # no ball in the mouth: nothing happens
    pose = parked_pose()
    pose[0] = (-2.0, 0.0, 0.0)
    sim.reset(pose, (-1.85, 0.0))
    cmd = Commands()
    cmd.kick_speed[0] = 6.0
    s = sim.step(cmd)
    moved = float(np.hypot(*s.ball_vel[:2]))
    items.append(
        StudyItem.measured(
            "kick_without_ball",
            moved,
            "kick_without_ball",
            "ball 6 cm in front of the mouth",
            requires=not sim.kicks,
        )
    )
    # recharge: a second command right after a kick does not fire
    fired, _, _ = measure_kick(sim, 3.0, False)
    n_before = len(sim.kicks)
    cmd = Commands()
    cmd.kick_speed[0] = 3.0
    for _ in range(5):
        sim.step(cmd)
    items.append(
        StudyItem.measured(
            "kick_recharge",
            float(len(sim.kicks) - n_before),
            "kick_recharge",
            f"recharge time {sim.options.robot.kick_recharge:g} s",
            requires=fired,
        )
    )
    return StudyResult(items, {f"kick_{k}": v for k, v in rows.items()})


# --------------------------------------------------------------------------
# Drive
# --------------------------------------------------------------------------
def _drive(sim: Simulator, body_vel, seconds: float, start=(-3.5, 0.0, 0.0)):
    pose = parked_pose()
    pose[0] = start
    sim.reset(pose, (4.0, -2.5))
    cmd = Commands()
    cmd.body_vel[0] = body_vel
    out = []
    for _ in range(int(seconds / CONTROL_DT)):
        s = sim.step(cmd)
        yaw = s.robot_pose[0, 2]
        vx, vy, w = s.robot_vel[0]
        c, si = math.cos(yaw), math.sin(yaw)
        out.append((s.t, c * vx + si * vy, -si * vx + c * vy, w))
    return np.array(out)


def study_drive(options: SceneOptions | None = None) -> StudyResult:
    sim = Simulator(options)
    items: list[StudyItem] = []
    cases = {
        "forward": (2.0, 0.0, 0.0),
        "sideways": (0.0, 2.0, 0.0),
        "diagonal": (1.4, 1.4, 0.0),
        "rotating": (0.0, 0.0, 4.0),
        "combined": (1.0, 0.5, 1.5),
    }
    for name, cmd in cases.items():
        tr = _drive(sim, cmd, 1.5)
        steady = tr[-30:, 1:].mean(axis=0)
        err = float(np.abs(steady - cmd).max())
        items.append(
            StudyItem.measured(
                f"track_{name}",
                err,
                "track",
                "steady body velocity "
                + ", ".join(f"{v:.3f}" for v in steady)
                + " for command "
                + ", ".join(f"{v:g}" for v in cmd),
            )
        )
    # top speed and acceleration per direction (body frame)
    series = {}
    for deg in (0, 45, 90, 135, 180):
        # turn the robot so that the body direction runs along the field's length
        a = math.radians(deg)
        tr = _drive(sim, (8.0 * math.cos(a), 8.0 * math.sin(a), 0.0), 2.4, start=(-4.5, 0.0, -a))
        speed = np.hypot(tr[:, 1], tr[:, 2])
        top = float(speed.max())
        k = int(np.argmax(speed >= 1.0))
        acc = 1.0 / tr[k, 0] if k > 0 else float("nan")
        series[f"drive_{deg}_t"] = tr[:, 0]
        series[f"drive_{deg}_v"] = speed
        if deg == 0:
            items.append(StudyItem.measured("top_speed_forward", top, "top_speed_forward"))
            items.append(StudyItem.measured("accel_forward", acc, "accel_forward"))
        else:
            items.append(StudyItem.measured(f"top_speed_{deg}deg", top, "top_speed"))
            items.append(StudyItem.measured(f"accel_{deg}deg", acc, "accel"))
    return StudyResult(items, series)


# --------------------------------------------------------------------------
# Dribbler
# --------------------------------------------------------------------------
def _hold(sim: Simulator, body_vel, seconds: float = 2.0) -> float:
    pose = parked_pose()
    pose[0] = (0.0, 0.0, 0.0)
    rest = hold_distance(sim)
    sim.reset(pose, (rest, 0.0))
    cmd = Commands()
    cmd.dribble[0] = True
    for _ in range(20):
        s = sim.step(cmd)
    ref = _ball_local(s, 0)
    cmd.body_vel[0] = body_vel
    worst = 0.0
    for _ in range(int(seconds / CONTROL_DT)):
        s = sim.step(cmd)
        worst = max(worst, float(np.hypot(*(_ball_local(s, 0) - ref))))
    return worst


def study_dribbler(options: SceneOptions | None = None) -> StudyResult:
    sim = Simulator(options)
    items = []
    for name, cmd in {
        "turning_2rad_s": (0.0, 0.0, 2.0),
        "forward_0.5": (0.5, 0.0, 0.0),
        "backward_0.5": (-0.5, 0.0, 0.0),
        "sideways_0.5": (0.0, 0.5, 0.0),
    }.items():
        d = _hold(sim, cmd)
        items.append(
            StudyItem.measured(
                f"dribble_hold_{name}",
                d,
                "dribble_hold",
                "largest ball displacement from its held position over 2 s",
            )
        )
    # receive a 4 m/s pass with the dribbler on
    pose = parked_pose()
    pose[0] = (2.0, 0.0, math.pi)
    rest = hold_distance(sim)
    mouth_x = 2.0 - rest
    start_x = mouth_x - 0.6
    sim.reset(pose, (start_x, 0.0), ball_vel=(4.15, 0.0))
    cmd = Commands()
    cmd.dribble[0] = True
    arrive = None
    for _ in range(90):
        s = sim.step(cmd)
        if arrive is None and s.ball_pos[0] > mouth_x - 0.05:
            arrive = float(s.ball_vel[0])
    final = float(abs(s.ball_pos[0] - mouth_x) + abs(s.ball_pos[1]))
    items.append(
        StudyItem.measured(
            "receive_4m_s_pass",
            final,
            "receive_4m_s_pass",
            f"ball distance from the mouth 1.5 s after arrival at {arrive or float('nan'):.2f} m/s",
        )
    )
    return StudyResult(items)


# --------------------------------------------------------------------------
# Bounces
# --------------------------------------------------------------------------
def _bounce(sim: Simulator, ball_xy, ball_vel, pose=None, seconds=0.8):
    sim.reset(parked_pose() if pose is None else pose, ball_xy, ball_vel=ball_vel)
    cmd = Commands()
    vin = np.array(ball_vel, dtype=float)
    direction = vin / np.linalg.norm(vin)
    vs, ps = [], []
    for _ in range(int(seconds / CONTROL_DT)):
        s = sim.step(cmd)
        vs.append(s.ball_vel[:2].copy())
        ps.append(s.ball_pos[:2].copy())
    vs = np.array(vs)
    along = vs @ direction
    k = int(np.argmax(along < 0))  # first frame moving back
    if k == 0:
        return float("nan"), np.array(ps)
    before = float(along[max(k - 3, 0)])
    after = float(-along[k : k + 3].min())
    return after / before, np.array(ps)


def study_bounce(options: SceneOptions | None = None) -> StudyResult:
    sim = Simulator(options)
    f = sim.options.field
    items = []
    wall_x = f.half_length + f.runoff
    e_wall, _ = _bounce(sim, (wall_x - 0.6, 1.5), (3.0, 0.0))
    # a golf ball is lively (COR ~0.8 on hard surfaces); robots' covers absorb
    items.append(StudyItem.measured("restitution_wall_3m_s", e_wall, "restitution_wall_3m_s"))
    pose = parked_pose()
    pose[6] = (1.0, 0.0, math.pi / 2)  # side of a robot toward the ball
    e_robot, _ = _bounce(sim, (0.4, 0.0), (3.0, 0.0), pose)
    items.append(StudyItem.measured("restitution_robot_3m_s", e_robot, "restitution_robot_3m_s"))
    post_y = f.goal_width / 2 + f.goal_wall_thickness / 2
    e_post, _ = _bounce(sim, (f.half_length - 0.5, post_y), (3.0, 0.0))
    items.append(StudyItem.measured("restitution_post_3m_s", e_post, "restitution_post_3m_s"))
    # tunnelling at 8 m/s: the ball must stay on the near side of the obstacle's face
    stays = CRITERIA["no_tunnelling_8m_s"]
    checks: list[tuple[str, float, tuple, tuple, np.ndarray | None]] = [
        ("wall", wall_x, (wall_x - 0.8, -1.5), (8.0, 0.0), None),
        ("robot", 1.0, (0.0, 0.0), (8.0, 0.0), pose),
        ("goal_post", f.half_length, (f.half_length - 0.8, post_y), (8.0, 0.0), None),
    ]
    for name, face, start, vel, pz in checks:
        _, ps = _bounce(sim, start, vel, pz, seconds=0.5)
        items.append(
            StudyItem.measured(
                f"no_tunnelling_8m_s_{name}",
                float(ps[:, 0].max()),
                stays.below(face),
                "largest x the ball reached",
            )
        )
    return StudyResult(items)


STUDIES: dict[str, Callable[[SceneOptions | None], StudyResult]] = {
    "rollout": study_rollout,
    "kick": study_kick,
    "drive": study_drive,
    "dribbler": study_dribbler,
    "bounce": study_bounce,
}


def run_studies(names=None, options: SceneOptions | None = None) -> tuple[list[StudyItem], dict]:
    items: list[StudyItem] = []
    series: dict[str, np.ndarray] = {}
    for name in names or STUDIES:
        r = STUDIES[name](options)
        items += r.items
        series.update(r.series)
    return items, series
