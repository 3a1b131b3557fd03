"""The simulation-control port: teleports, the simulation speed, and configuration.

Teleports place the ball and robots exactly where asked, at rest unless a velocity is
given (unset position fields stay as they are; the ball's ``z`` is its centre's height,
and anything from 0 up to its radius puts it on the carpet). A teleport that would put
robots into each other or into the ball, or outside the walls, is refused whole with an
error, so that the solver never starts from overlapping bodies. ``teleport_safely``
moves robots standing on the ball's spot out of its way and stops those near it.
A robot taken off (``present = false``) waits outside the walls, unseen and
uncommanded, until it is brought back with a position.

Configuration: ``robot_specs`` are honoured where the model can honour them (kick speed
limit, speed and acceleration limits, per robot); the build of the robot (radius,
height, mass, dribbler distance, wheel angles) is the MuJoCo model's and is refused
unless it matches. ``realism_config`` takes the ER-Force simulator's
``RealismConfigErForce`` (:func:`fkmujoco.ssl.realism.apply_erforce`). ``vision_port``
moves the vision packets to another port.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from fkmujoco.constants import ROBOTS_PER_TEAM
from fkmujoco.ssl import messages
from fkmujoco.ssl.commands import protocol_wheel_order
from fkmujoco.ssl.errors import simulator_error
from fkmujoco.ssl.realism import apply_erforce

if TYPE_CHECKING:
    from fkmujoco.ssl.world import SSLWorld

OVERLAP_TOLERANCE = 0.002
"""m of interpenetration a placement may have (a ball resting in the mouth touches)."""
SAFE_GAP = 0.01
"""m that teleport_safely leaves between the ball and a robot it moves."""
SAFE_STOP_RADIUS = 0.3
"""m: teleport_safely stops robots whose centre is this close to the ball's spot."""
SPEC_TOLERANCE = 1e-3
"""Relative difference below which a robot spec matches the model."""


def robot_row(rid, errors: list) -> int | None:
    """The row of a ``RobotId``, or None (with an error) for an unknown robot."""
    team = rid.team
    if team not in (messages.TEAM_YELLOW, messages.TEAM_BLUE) or rid.id >= ROBOTS_PER_TEAM:
        errors.append(
            simulator_error(
                "FKMUJOCO_UNKNOWN_ROBOT",
                f"robot {rid.id} of team {team} does not exist (ids 0-{ROBOTS_PER_TEAM - 1}, "
                "team YELLOW or BLUE)",
            )
        )
        return None
    return rid.id + (0 if team == messages.TEAM_YELLOW else ROBOTS_PER_TEAM)


def _name(row: int) -> str:
    team = "yellow" if row < ROBOTS_PER_TEAM else "blue"
    return f"{team} robot {row % ROBOTS_PER_TEAM}"


def hull_gap(ball_xy: np.ndarray, pose: np.ndarray, mouth_distance: float, radius: float):
    """(n,) a lower bound of each robot's hull-to-ball-centre distance: the hull is the
    disc of ``radius`` cut by the flat front at ``mouth_distance``."""
    d = ball_xy - pose[:, :2]
    c, s = np.cos(pose[:, 2]), np.sin(pose[:, 2])
    forward = c * d[:, 0] + s * d[:, 1]
    return np.maximum(np.hypot(d[:, 0], d[:, 1]) - radius, forward - mouth_distance)


def apply_command(world: SSLWorld, cmd) -> list:
    """Carry out one ``SimulatorCommand``; the errors, in order."""
    errors: list = []
    if cmd.HasField("control"):
        c = cmd.control
        if c.HasField("teleport_ball") or len(c.teleport_robot):
            if world.in_play:
                errors.append(
                    simulator_error(
                        "FKMUJOCO_TELEPORT_IN_PLAY",
                        "a free kick is in play; teleports are taken during the stop",
                    )
                )
            else:
                _teleport(world, c, errors)
        if c.HasField("simulation_speed"):
            s = c.simulation_speed
            if not (math.isfinite(s) and s > 0):
                msg = f"simulation_speed {s!r} is not a finite number > 0; unchanged"
                errors.append(simulator_error("FKMUJOCO_SIMULATION_SPEED", msg))
            elif world.time_mode != "realtime":
                msg = f"simulation_speed applies in real-time mode, not {world.time_mode}"
                errors.append(simulator_error("FKMUJOCO_SIMULATION_SPEED", msg))
            else:
                world.speed = float(s)
    if cmd.HasField("config"):
        _configure(world, cmd.config, errors)
    return errors


# ---------------------------------------------------------------------- teleports
def _teleport(world: SSLWorld, c, errors: list) -> None:
    sim, opts = world.sim, world.sim.options
    f, robot, r_ball = opts.field, opts.robot, opts.ball.radius
    snap = sim.snapshot()
    pose = snap.robot_pose.copy()
    vel = snap.robot_vel.copy()
    ball, ball_vel = snap.ball_pos.copy(), snap.ball_vel.copy()
    present = world.orders.present.copy()
    lim_x = f.half_length + f.runoff - robot.radius
    lim_y = f.half_width + f.runoff - robot.radius
    moved: dict[int, tuple[np.ndarray, np.ndarray]] = {}
    bring = set()
    for t in c.teleport_robot:
        row = robot_row(t.id, errors)
        if row is None:
            continue
        if t.by_force:
            msg = f"{_name(row)}: by_force teleports are not simulated"
            errors.append(simulator_error("FKMUJOCO_BY_FORCE_UNSUPPORTED", msg))
            continue
        if t.HasField("present") and not t.present:
            world.take_off(row)
            present[row] = False
            continue
        has_xy = t.HasField("x") and t.HasField("y")
        if not present[row] and not has_xy:
            msg = f"{_name(row)} is off the field: bringing it back needs x and y"
            errors.append(simulator_error("FKMUJOCO_TELEPORT_INCOMPLETE", msg))
            continue
        p = pose[row].copy()
        if not present[row]:
            p[2] = 0.0
        for k, name in enumerate(("x", "y", "orientation")):
            if t.HasField(name):
                p[k] = getattr(t, name)
        v = np.array([t.v_x, t.v_y, t.v_angular], dtype=float)
        if not (np.isfinite(p).all() and np.isfinite(v).all()):
            msg = f"{_name(row)}: teleport to {tuple(p)} moving {tuple(v)} is not finite"
            errors.append(simulator_error("FKMUJOCO_NOT_FINITE", msg))
            continue
        if abs(p[0]) > lim_x or abs(p[1]) > lim_y:
            msg = (
                f"{_name(row)}: ({p[0]:g}, {p[1]:g}) is outside the walls "
                f"(|x| <= {lim_x:g}, |y| <= {lim_y:g})"
            )
            errors.append(simulator_error("FKMUJOCO_TELEPORT_OFF_FIELD", msg))
            continue
        moved[row] = (p, v)
        if not present[row]:
            bring.add(row)
    ball_moved = False
    safely = roll = False
    if c.HasField("teleport_ball"):
        b = c.teleport_ball
        if b.by_force:
            msg = "ball: by_force teleports are not simulated"
            errors.append(simulator_error("FKMUJOCO_BY_FORCE_UNSUPPORTED", msg))
        else:
            q = ball.copy()
            for k, name in enumerate(("x", "y", "z")):
                if b.HasField(name):
                    q[k] = getattr(b, name)
            placed = b.HasField("x") or b.HasField("y") or b.HasField("z")
            bv = ball_vel.copy() if not placed else np.zeros(3)
            for k, name in enumerate(("vx", "vy", "vz")):
                if b.HasField(name):
                    bv[k] = getattr(b, name)
            lim_bx = f.half_length + f.runoff - r_ball
            lim_by = f.half_width + f.runoff - r_ball
            if not (np.isfinite(q).all() and np.isfinite(bv).all()):
                msg = f"ball: teleport to {tuple(q)} moving {tuple(bv)} is not finite"
                errors.append(simulator_error("FKMUJOCO_NOT_FINITE", msg))
            elif abs(q[0]) > lim_bx or abs(q[1]) > lim_by or q[2] < 0:
                msg = (
                    f"ball: ({q[0]:g}, {q[1]:g}, {q[2]:g}) is outside the walls or under "
                    f"the carpet (|x| <= {lim_bx:g}, |y| <= {lim_by:g}, z >= 0)"
                )
                errors.append(simulator_error("FKMUJOCO_TELEPORT_OFF_FIELD", msg))
            else:
                q[2] = max(q[2], r_ball)
                ball, ball_vel, ball_moved = q, bv, True
                safely = b.teleport_safely
                roll = b.roll
    # the layout after the teleports: refuse what overlaps (robots moved by this packet
    # against everything; the ball against every robot)
    for row, (p, v) in moved.items():
        pose[row], vel[row] = p, v
        present[row] = True
    if ball_moved and safely:
        _clear_ball_spot(pose, vel, present, ball, robot, r_ball, moved)
    rejected = _overlaps(pose, present, moved, robot, errors)
    for row in rejected:
        moved.pop(row, None)
    gap = hull_gap(ball[:2], pose, robot.mouth_distance, robot.radius)
    if ball_moved and (gap[present] < r_ball - OVERLAP_TOLERANCE).any() and ball[2] < 0.2:
        row = int(np.flatnonzero(present & (gap < r_ball - OVERLAP_TOLERANCE))[0])
        msg = f"ball: ({ball[0]:g}, {ball[1]:g}) is inside {_name(row)}; not moved"
        errors.append(simulator_error("FKMUJOCO_TELEPORT_OVERLAP", msg))
        ball_moved = False
    else:
        for row in moved:
            if ball[2] < 0.2 and gap[row] < r_ball - OVERLAP_TOLERANCE:
                msg = f"{_name(row)}: its spot holds the ball; not moved"
                errors.append(simulator_error("FKMUJOCO_TELEPORT_OVERLAP", msg))
                rejected.add(row)
        for row in rejected:
            moved.pop(row, None)
    for row, (p, v) in moved.items():
        world.place_robot(row, p, v, present=True)
    if ball_moved:
        sim.place_ball(ball, ball_vel, roll=roll)


def _clear_ball_spot(pose, vel, present, ball, robot, r_ball, moved) -> None:
    """teleport_safely: robots on the ball's spot step back from it, robots near it stop."""
    for row in np.flatnonzero(present):
        d = pose[row, :2] - ball[:2]
        dist = float(np.hypot(*d))
        if dist < robot.radius + r_ball + SAFE_GAP:
            away = d / dist if dist > 1e-9 else np.array([-1.0, 0.0])
            pose[row, :2] = ball[:2] + away * (robot.radius + r_ball + SAFE_GAP)
            vel[row] = 0.0
            moved[row] = (pose[row].copy(), vel[row].copy())
        elif dist < SAFE_STOP_RADIUS:
            vel[row] = 0.0
            moved[row] = (pose[row].copy(), vel[row].copy())


def _overlaps(pose, present, moved, robot, errors: list) -> set[int]:
    """Rows of robots moved by this packet that would overlap another robot."""
    bad: set[int] = set()
    limit = 2 * robot.radius - OVERLAP_TOLERANCE
    rows = np.flatnonzero(present)
    for row in moved:
        d = np.hypot(pose[rows, 0] - pose[row, 0], pose[rows, 1] - pose[row, 1])
        hit = [int(r) for r, dd in zip(rows, d, strict=True) if r != row and dd < limit]
        if hit:
            msg = (
                f"{_name(row)}: ({pose[row, 0]:g}, {pose[row, 1]:g}) overlaps "
                f"{_name(hit[0])}; not moved"
            )
            errors.append(simulator_error("FKMUJOCO_TELEPORT_OVERLAP", msg))
            bad.add(row)
    return bad


# ---------------------------------------------------------------------- configuration
def _configure(world: SSLWorld, config, errors: list) -> None:
    if config.HasField("geometry"):
        ours = world.geometry.field
        theirs = config.geometry.field
        keys = ("field_length", "field_width", "goal_width", "goal_depth", "boundary_width")
        diff = [k for k in keys if getattr(theirs, k) != getattr(ours, k)]
        if diff:
            k = diff[0]
            msg = (
                f"geometry {k} {getattr(theirs, k)} mm differs from this field's "
                f"{getattr(ours, k)} mm (serve --field); unchanged"
            )
            errors.append(simulator_error("FKMUJOCO_UNSUPPORTED_GEOMETRY", msg))
    for spec in config.robot_specs:
        _spec(world, spec, errors)
    if config.HasField("realism_config"):
        for any_msg in config.realism_config.custom:
            name = any_msg.type_url.rsplit("/", 1)[-1]
            if name != messages.ERFORCE_REALISM_TYPE:
                msg = f"realism message {name!r} is not {messages.ERFORCE_REALISM_TYPE}"
                errors.append(simulator_error("FKMUJOCO_UNSUPPORTED_REALISM", msg))
                continue
            try:
                erf = messages.parse(messages.RealismConfigErForce, any_msg.value)
            except messages.DecodeError as exc:
                msg = f"realism message {name!r} is unreadable ({exc})"
                errors.append(simulator_error("FKMUJOCO_UNSUPPORTED_REALISM", msg))
                continue
            world.realism = apply_erforce(world.realism, erf, errors)
    if config.HasField("vision_port"):
        port = config.vision_port
        if not 1 <= port <= 65535:
            msg = f"vision_port {port} is not 1-65535; unchanged"
            errors.append(simulator_error("FKMUJOCO_VISION_PORT", msg))
        else:
            world.vision_port = int(port)


def _spec(world: SSLWorld, spec, errors: list) -> None:
    row = robot_row(spec.id, errors)
    if row is None:
        return
    robot = world.sim.options.robot
    who = _name(row)
    model = {
        "radius": robot.radius,
        "height": robot.height,
        "mass": robot.mass,
        "center_to_dribbler": robot.mouth_distance,
    }
    for name, value in model.items():
        if spec.HasField(name) and not math.isclose(
            getattr(spec, name), value, rel_tol=SPEC_TOLERANCE
        ):
            msg = f"{who}: {name} {getattr(spec, name):g} is not the model's {value:g}"
            errors.append(simulator_error("FKMUJOCO_UNSUPPORTED_ROBOT_SPEC", msg))
    if spec.HasField("wheel_angles"):
        order = protocol_wheel_order(robot)
        # the protocol's angles run clockwise from the front, the model's counter-clockwise
        ours = [math.radians((360.0 - robot.wheel_angles_deg[k]) % 360.0) for k in order]
        w = spec.wheel_angles
        theirs = [w.front_right, w.back_right, w.back_left, w.front_left]
        if not all(math.isclose(a, b, abs_tol=1e-3) for a, b in zip(ours, theirs, strict=True)):
            msg = (
                f"{who}: wheel angles {tuple(round(a, 4) for a in theirs)} rad are not the "
                f"model's {tuple(round(a, 4) for a in ours)}"
            )
            errors.append(simulator_error("FKMUJOCO_UNSUPPORTED_ROBOT_SPEC", msg))
    if spec.HasField("max_chip_kick_speed") and spec.max_chip_kick_speed != 0:
        msg = f"{who}: max_chip_kick_speed {spec.max_chip_kick_speed:g}: the kicker cannot chip"
        errors.append(simulator_error("FKMUJOCO_CHIP_UNSUPPORTED", msg))
    orders = world.orders
    if spec.HasField("max_linear_kick_speed"):
        v = spec.max_linear_kick_speed
        if not (math.isfinite(v) and v > 0):
            msg = f"{who}: max_linear_kick_speed {v!r} is not a number > 0; unchanged"
            errors.append(simulator_error("FKMUJOCO_ROBOT_LIMIT_UNSUPPORTED", msg))
        else:
            orders.kick_limit[row] = min(float(v), orders.legal_kick_speed)
    if spec.HasField("limits"):
        lim = spec.limits
        names = (
            "vel_absolute_max",
            "vel_angular_max",
            "acc_speedup_absolute_max",
            "acc_brake_absolute_max",
            "acc_speedup_angular_max",
            "acc_brake_angular_max",
        )
        for k, name in enumerate(names):
            if lim.HasField(name):
                v = getattr(lim, name)
                if not (math.isfinite(v) and v > 0):
                    msg = f"{who}: {name} {v!r} is not a number > 0; unchanged"
                    errors.append(simulator_error("FKMUJOCO_ROBOT_LIMIT_UNSUPPORTED", msg))
                else:
                    orders.set_limit(row, k, float(v))
