"""Every ``SimulatorError`` code fkmujoco answers with, and what it means.

The simulation protocol asks a simulator to answer what it does not do with an error
whose code is unique, so that a team's software can react to it; fkmujoco never drops a
field silently. Each code names what was refused and what was done instead; the table
below is the one source of docs/ssl.md's list (a test holds them equal).
"""

from __future__ import annotations

from fkmujoco.ssl import messages

ERROR_CODES: dict[str, str] = {
    # any port
    "FKMUJOCO_UNREADABLE": "the packet is not a message of the port's type (corrupt, "
    "truncated, or a required field missing); nothing in it is applied",
    "FKMUJOCO_NOT_FINITE": "a number is NaN or infinite; that robot command or teleport is "
    "not applied",
    "FKMUJOCO_UNKNOWN_ROBOT": "no robot has that id (0-5) or team; nothing is applied to it",
    # robot control (10301 blue, 10302 yellow)
    "FKMUJOCO_TEAM_BUILT_IN": "this team is played by fkmujoco's own AI (serve --yellow/"
    "--blue); its commands are not applied",
    "FKMUJOCO_ROBOT_ABSENT": "the robot was taken off the field (TeleportRobot present = "
    "false); its command is not applied",
    "FKMUJOCO_DUPLICATE_ROBOT": "the packet commands this robot twice; the first command is "
    "applied",
    "FKMUJOCO_NO_MOVE_COMMAND": "move_command is set but holds none of the three forms; the "
    "robot keeps its last motion",
    "FKMUJOCO_WHEEL_VELOCITY_INCONSISTENT": "the four wheel speeds are no rigid motion of the "
    "robot (they would make the wheels slip); the nearest rigid motion (least squares) is "
    "driven",
    "FKMUJOCO_CHIP_UNSUPPORTED": "kick_angle is not 0 (a chip kick, or a max_chip_kick_speed "
    "spec): the kicker only kicks along the carpet; no kick",
    "FKMUJOCO_KICK_SPEED_NEGATIVE": "kick_speed is negative; no kick",
    "FKMUJOCO_KICK_SPEED_LIMIT": "kick_speed is above the legal maximum (8 m/s on the 2015 "
    "field, 6.5 m/s in Division B) or the robot's max_linear_kick_speed; the kick is made at "
    "that limit",
    "FKMUJOCO_DRIBBLER_SPEED_NEGATIVE": "dribbler_speed is negative (the roller only pulls "
    "the ball in); the roller stops",
    "FKMUJOCO_DRIBBLER_SPEED_LIMIT": "dribbler_speed is above the roller's top speed; it runs "
    "at its top speed",
    # simulation control (10300)
    "FKMUJOCO_BY_FORCE_UNSUPPORTED": "by_force teleports are not simulated; nothing is moved",
    "FKMUJOCO_TELEPORT_OFF_FIELD": "the position lies outside the walls or under the carpet; "
    "nothing is moved",
    "FKMUJOCO_TELEPORT_OVERLAP": "robots (or a robot and the ball) would overlap; that "
    "teleport is not applied (teleport_safely clears robots from the ball's spot)",
    "FKMUJOCO_TELEPORT_INCOMPLETE": "a robot brought back onto the field needs x and y; not "
    "applied",
    "FKMUJOCO_TELEPORT_IN_PLAY": "the built-in referee is playing a free kick; teleports wait "
    "for its stop",
    "FKMUJOCO_SIMULATION_SPEED": "simulation_speed must be a finite number > 0, and applies "
    "in real-time mode only; unchanged",
    "FKMUJOCO_UNSUPPORTED_GEOMETRY": "the field is fixed when the server starts (serve "
    "--field); a different geometry is not applied",
    "FKMUJOCO_UNSUPPORTED_ROBOT_SPEC": "the robot's build (radius, height, mass, dribbler "
    "distance, wheel angles) is the MuJoCo model's; a different value is not applied (the "
    "message says the model's)",
    "FKMUJOCO_ROBOT_LIMIT_UNSUPPORTED": "a limit beyond what the motors can do, or not a "
    "number > 0; that limit is unchanged",
    "FKMUJOCO_UNSUPPORTED_REALISM": "a realism setting fkmujoco does not model (or a custom "
    "message other than RealismConfigErForce); that setting is unchanged",
    "FKMUJOCO_VISION_PORT": "vision_port must be 1-65535; unchanged",
}


def simulator_error(code: str, message: str):
    """A ``SimulatorError`` message with one of :data:`ERROR_CODES`."""
    if code not in ERROR_CODES:  # a typo in fkmujoco itself, not a client's
        raise KeyError(f"unknown SimulatorError code {code!r}")
    return messages.SimulatorError(code=code, message=message)
