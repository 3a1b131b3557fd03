"""Robot commands of the simulation protocol, mapped onto the robots' actuators.

Each accepted ``RobotCommand`` becomes its robot's standing order, as a radio packet does
on a real robot: the firmware acts on the last packet until the next one, and stops the
robot when none has come for :data:`COMMAND_TIMEOUT`. Every frame the standing orders are
turned into the simulator's :class:`~fkmujoco.state.Commands`: a body velocity for the
wheel firmware (:mod:`fkmujoco.physics.firmware`, which keeps the motors' real current
and speed limits), a kick speed for the kicker's force pulse, a roller speed.

The three move forms:

* ``local_velocity`` (forward, left, angular) is what the firmware takes;
* ``global_velocity`` (x, y, angular) is turned into the robot's frame every frame with
  the robot's heading half a frame ahead (as the project's own motion control does);
* ``wheel_velocity`` (rim speeds, m/s, front right, back right, back left, front left;
  positive turns the robot counter-clockwise) becomes the body velocity that gives those
  rim speeds; four speeds that no rigid motion gives are answered with an error and the
  nearest rigid motion is driven.

A robot's ``RobotSpecs.limits`` (speed, acceleration) are applied to its orders here, in
the field frame, before the firmware; what the protocol asks that the model cannot do is
answered with a ``SimulatorError`` (:mod:`fkmujoco.ssl.errors`).
"""

from __future__ import annotations

import math

import numpy as np

from fkmujoco.constants import CONTROL_DT, N_ROBOTS, ROBOTS_PER_TEAM, RobotParams
from fkmujoco.physics.firmware import wheel_matrix
from fkmujoco.ssl import messages
from fkmujoco.ssl.errors import simulator_error
from fkmujoco.state import Commands, Snapshot

COMMAND_TIMEOUT = 0.2
"""s of simulated time without a command after which a robot stops (its firmware's
watchdog: a team that stops sending leaves no robot driving on)."""
WHEEL_TOLERANCE = 0.05
"""m/s: four rim speeds further than this from every rigid motion are inconsistent."""
RPM = 2.0 * math.pi / 60.0
"""rad/s per rpm."""
PROTOCOL_WHEELS = ("front_right", "back_right", "back_left", "front_left")
"""The protocol's wheel order."""


def protocol_wheel_order(robot: RobotParams) -> list[int]:
    """For each of :data:`PROTOCOL_WHEELS`, the index of that wheel in the model's
    ``wheel_angles_deg`` (angles counter-clockwise from the front)."""
    angles = [a % 360.0 for a in robot.wheel_angles_deg]
    quadrant = {"front_right": (270, 360), "back_right": (180, 270)}
    quadrant |= {"back_left": (90, 180), "front_left": (0, 90)}
    order = []
    for name in PROTOCOL_WHEELS:
        lo, hi = quadrant[name]
        hits = [i for i, a in enumerate(angles) if lo < a < hi]
        if len(hits) != 1:
            raise ValueError(f"wheel angles {robot.wheel_angles_deg} have no single {name} wheel")
        order.append(hits[0])
    return order


class RobotOrders:
    """The standing order of each of the 12 robots (yellow 0-5, blue 0-5 as in
    :mod:`fkmujoco.state`), the limits set by ``RobotSpecs``, and the frame's commands.

    ``legal_kick_speed`` is the rules' ball speed limit (8 m/s in 2015, 6.5 m/s in
    Division B); ``robot`` the model's robot."""

    def __init__(self, robot: RobotParams, legal_kick_speed: float):
        self.robot = robot
        self.legal_kick_speed = float(min(legal_kick_speed, robot.kick_speed_max))
        self.roller_max = float(robot.dribbler_speed)
        j = wheel_matrix(robot)
        order = protocol_wheel_order(robot)
        self._wheels = j[order]  # (4, 3): body velocity -> protocol-ordered rim speeds
        self._wheel_pinv = np.linalg.pinv(self._wheels)
        self.vel = np.zeros((N_ROBOTS, 3))
        self.is_global = np.zeros(N_ROBOTS, dtype=bool)
        self.kick = np.zeros(N_ROBOTS)
        self.roller = np.zeros(N_ROBOTS)  # rad/s
        self.stamp = np.full(N_ROBOTS, -np.inf)
        self.kick_limit = np.full(N_ROBOTS, self.legal_kick_speed)
        # RobotSpecs.limits, in the field frame: speed, turn rate, speed-up, brake,
        # angular speed-up, angular brake (inf: none beyond the motors)
        self.limits = np.full((N_ROBOTS, 6), np.inf)
        self._limited_rows: set[int] = set()  # rows with a finite limit (set_limit)
        self._applied = np.zeros((N_ROBOTS, 3))  # last world-frame order, for the limits
        self.present = np.ones(N_ROBOTS, dtype=bool)

    def reset(self) -> None:
        """Forget every order (the world was placed anew)."""
        self.vel[:] = 0.0
        self.is_global[:] = False
        self.kick[:] = 0.0
        self.roller[:] = 0.0
        self.stamp[:] = -np.inf
        self._applied[:] = 0.0

    def stop(self, row: int) -> None:
        """Forget one robot's order (it was placed, or taken off the field)."""
        self.vel[row] = 0.0
        self.kick[row] = 0.0
        self.roller[row] = 0.0
        self.stamp[row] = -np.inf
        self._applied[row] = 0.0

    # ------------------------------------------------------------------ packets
    def accept(self, first: int, commands: list, now: float, errors: list, lost=None) -> list[int]:
        """Take the ``commands`` of one ``RobotControl``
        (:class:`~fkmujoco.ssl.robot_control.Command`) for the team whose robots are rows
        ``first .. first + 5``; append a ``SimulatorError`` for each problem to
        ``errors``; return the ids of the robots commanded. ``lost(id)`` (realism) says
        whether a robot's command is lost in transit."""
        seen: list[int] = []
        present = self.present
        for c in commands:
            rid = c.id
            if rid >= ROBOTS_PER_TEAM:
                errors.append(
                    simulator_error(
                        "FKMUJOCO_UNKNOWN_ROBOT",
                        f"robot id {rid} does not exist (ids 0-{ROBOTS_PER_TEAM - 1})",
                    )
                )
                continue
            if rid in seen:
                errors.append(
                    simulator_error(
                        "FKMUJOCO_DUPLICATE_ROBOT", f"robot {rid} is commanded twice in one packet"
                    )
                )
                continue
            seen.append(rid)
            row = first + rid
            if not present[row]:
                errors.append(
                    simulator_error(
                        "FKMUJOCO_ROBOT_ABSENT", f"robot {rid} is off the field (present=false)"
                    )
                )
                continue
            if lost is not None and lost(rid):
                continue
            self._accept_one(row, rid, c, now, errors)
        return seen

    def _accept_one(self, row: int, rid: int, c, now: float, errors: list) -> None:
        form, values = c.form, c.values
        kick, angle, rpm = c.kick_speed, c.kick_angle, c.dribbler_speed
        # a sum of float32 numbers is finite exactly when each of them is
        if not math.isfinite(sum(values) + kick + angle + rpm):
            bad = [x for x in (*values, kick, angle, rpm) if not math.isfinite(x)]
            errors.append(
                simulator_error(
                    "FKMUJOCO_NOT_FINITE",
                    f"robot {rid}: command holds {bad[0]!r}; the command is not applied",
                )
            )
            return
        # motion
        if c.has_move and form is None:
            errors.append(
                simulator_error(
                    "FKMUJOCO_NO_MOVE_COMMAND", f"robot {rid}: move_command holds no move form"
                )
            )
        elif form == "wheel_velocity":
            w = np.array(values)
            body = self._wheel_pinv @ w
            off = float(np.abs(self._wheels @ body - w).max())
            if off > WHEEL_TOLERANCE:
                errors.append(
                    simulator_error(
                        "FKMUJOCO_WHEEL_VELOCITY_INCONSISTENT",
                        f"robot {rid}: wheel speeds {tuple(round(x, 3) for x in values)} are "
                        f"{off:.3f} m/s from every rigid motion; driving forward "
                        f"{body[0]:.3f}, left {body[1]:.3f} m/s, turning {body[2]:.3f} rad/s",
                    )
                )
            self.vel[row] = body
            self.is_global[row] = False
        elif form is not None:
            vel = self.vel
            vel[row, 0], vel[row, 1], vel[row, 2] = values
            self.is_global[row] = form == "global_velocity"
        # else no move command: the robot keeps its motion (unset means unchanged)
        # kicker
        fire = 0.0
        if kick < 0:
            errors.append(
                simulator_error(
                    "FKMUJOCO_KICK_SPEED_NEGATIVE", f"robot {rid}: kick speed {kick:g} m/s; no kick"
                )
            )
        elif kick > 0 and angle != 0:
            errors.append(
                simulator_error(
                    "FKMUJOCO_CHIP_UNSUPPORTED",
                    f"robot {rid}: kick angle {angle:g} deg; this kicker only kicks along the "
                    "carpet (0 deg); no kick",
                )
            )
        elif kick > 0:
            limit = float(self.kick_limit[row])
            fire = kick
            if kick > limit + 1e-6:
                errors.append(
                    simulator_error(
                        "FKMUJOCO_KICK_SPEED_LIMIT",
                        f"robot {rid}: kick speed {kick:g} m/s is above the limit {limit:g} "
                        f"m/s; kicked at {limit:g} m/s",
                    )
                )
                fire = limit
        self.kick[row] = fire
        # dribbler
        roller = rpm * RPM
        if rpm < 0:
            errors.append(
                simulator_error(
                    "FKMUJOCO_DRIBBLER_SPEED_NEGATIVE",
                    f"robot {rid}: dribbler speed {rpm:g} rpm; the roller stops",
                )
            )
            roller = 0.0
        elif roller > self.roller_max * (1 + 1e-6):
            top = self.roller_max / RPM
            errors.append(
                simulator_error(
                    "FKMUJOCO_DRIBBLER_SPEED_LIMIT",
                    f"robot {rid}: dribbler speed {rpm:g} rpm is above the roller's "
                    f"{top:.0f} rpm; it runs at {top:.0f} rpm",
                )
            )
            roller = self.roller_max
        self.roller[row] = roller
        self.stamp[row] = now

    # ------------------------------------------------------------------ frames
    def set_limit(self, row: int, k: int, value: float) -> None:
        """One of a robot's ``RobotSpecs.limits`` (column ``k`` of :attr:`limits`)."""
        self.limits[row, k] = value
        self._limited_rows.add(row)

    def write(self, cmd: Commands, snap: Snapshot, rows: slice, now: float) -> None:
        """Put the standing orders of ``rows`` into the frame's ``cmd`` (body velocity,
        kick, dribbler on); robots whose last order is older than the watchdog stop.

        Every frame: the common cases (every robot live, no limits, one move form for
        all) take the fewest numpy calls; each gives the general case's numbers."""
        live = (now - self.stamp[rows]) <= COMMAND_TIMEOUT + 1e-9
        live &= self.present[rows]
        every = live.all()
        vel = self.vel[rows] if every else np.where(live[:, None], self.vel[rows], 0.0)
        glob = self.is_global[rows]
        if self._limited_rows and any(rows.start <= r < rows.stop for r in self._limited_rows):
            # the spec limits act in the field frame: local orders are turned there first
            yaw = snap.robot_pose[rows, 2]
            c, s = np.cos(yaw), np.sin(yaw)
            world = vel.copy()
            loc = ~glob
            world[loc, 0] = c[loc] * vel[loc, 0] - s[loc] * vel[loc, 1]
            world[loc, 1] = s[loc] * vel[loc, 0] + c[loc] * vel[loc, 1]
            world = _limited(world, self._applied[rows], self.limits[rows], CONTROL_DT)
            self._applied[rows] = world
            glob = np.ones_like(glob)
            vel = world
        else:
            self._applied[rows] = vel
        if glob.any():
            # heading half a frame ahead, as fkmujoco.skills.motion.write_commands turns
            # its world-frame velocities into radio commands
            body = vel.copy()
            yaw = snap.robot_pose[rows, 2]
            sel = slice(None) if glob.all() else glob
            h = yaw[sel] + vel[sel, 2] * (CONTROL_DT / 2)
            c, s = np.cos(h), np.sin(h)
            body[sel, 0] = c * vel[sel, 0] + s * vel[sel, 1]
            body[sel, 1] = -s * vel[sel, 0] + c * vel[sel, 1]
            cmd.body_vel[rows] = body
        else:
            cmd.body_vel[rows] = vel
        if every:
            cmd.kick_speed[rows] = self.kick[rows]
            np.greater(self.roller[rows], 0.0, out=cmd.dribble[rows])
        else:
            cmd.kick_speed[rows] = np.where(live, self.kick[rows], 0.0)
            cmd.dribble[rows] = live & (self.roller[rows] > 0.0)


def _limited(world: np.ndarray, last: np.ndarray, lim: np.ndarray, dt: float) -> np.ndarray:
    """``world`` (n, 3) velocity orders within the limits ``lim`` (n, 6: speed, turn rate,
    speed-up, brake, angular speed-up, angular brake) and reached from ``last`` within
    the accelerations over ``dt``."""
    out = world.copy()
    speed = np.hypot(out[:, 0], out[:, 1])
    over = speed > lim[:, 0]
    out[over, :2] *= (lim[over, 0] / speed[over])[:, None]
    out[:, 2] = np.clip(out[:, 2], -lim[:, 1], lim[:, 1])
    dv = out[:, :2] - last[:, :2]
    faster = np.hypot(out[:, 0], out[:, 1]) >= np.hypot(last[:, 0], last[:, 1])
    amax = np.where(faster, lim[:, 2], lim[:, 3]) * dt
    step = np.hypot(dv[:, 0], dv[:, 1])
    cut = step > amax
    out[cut, :2] = last[cut, :2] + dv[cut] * (amax[cut] / step[cut])[:, None]
    dw = out[:, 2] - last[:, 2]
    wmax = np.where(np.abs(out[:, 2]) >= np.abs(last[:, 2]), lim[:, 4], lim[:, 5]) * dt
    out[:, 2] = last[:, 2] + np.clip(dw, -wmax, wmax)
    return out


def team_rows(team: int) -> slice:
    """The robot rows of a protocol ``Team`` value (yellow 0-5, blue 6-11)."""
    first = 0 if team == messages.TEAM_YELLOW else ROBOTS_PER_TEAM
    return slice(first, first + ROBOTS_PER_TEAM)
