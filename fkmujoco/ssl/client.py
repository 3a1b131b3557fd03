"""A client of the SSL simulation protocol: send robot commands and teleports, read
vision and the referee.

It speaks the league's protocol, not fkmujoco's: the same client drives grSim, the
ER-Force simulator or ``fkmujoco serve``. A user's Python AI can use it as it is::

    from fkmujoco.ssl import Client, local_velocity
    with Client() as c:
        frame = c.vision(timeout=1.0)            # the merged cameras of one frame
        c.control("yellow", [local_velocity(0, forward=1.0, kick_speed=4.0)])

In lockstep (``fkmujoco serve --time-mode lockstep``) :meth:`Client.step` sends both
teams' commands, waits for the answers (the server answers after the frame they made)
and returns that frame's vision. Positions in :class:`VisionFrame` are metres and
radians in the field frame (the packets' millimetres divided by 1000).
"""

from __future__ import annotations

import ipaddress
import math
import select
import socket
import struct
import time
from collections.abc import Iterable

from fkmujoco.ssl import messages

TEAMS = {"yellow": messages.TEAM_YELLOW, "blue": messages.TEAM_BLUE}


def _team(team) -> int:
    if isinstance(team, str):
        if team.lower() not in TEAMS:
            raise ValueError(f"team {team!r} is not yellow or blue")
        return TEAMS[team.lower()]
    if team not in TEAMS.values():
        raise ValueError(f"team {team!r} is not TEAM_YELLOW or TEAM_BLUE")
    return int(team)


def _finish(c, kick_speed: float, kick_angle: float | None, dribbler_speed: float | None):
    if kick_speed:
        c.kick_speed = kick_speed
    if kick_angle is not None:
        c.kick_angle = kick_angle
    if dribbler_speed is not None:
        c.dribbler_speed = dribbler_speed
    return c


def local_velocity(
    robot: int,
    forward: float = 0.0,
    left: float = 0.0,
    angular: float = 0.0,
    kick_speed: float = 0.0,
    kick_angle: float | None = None,
    dribbler_speed: float | None = None,
):
    """A ``RobotCommand`` moving in the robot's frame (m/s, rad/s; kick m/s; rpm)."""
    c = messages.RobotCommand(id=robot)
    v = c.move_command.local_velocity
    v.forward, v.left, v.angular = forward, left, angular
    return _finish(c, kick_speed, kick_angle, dribbler_speed)


def global_velocity(
    robot: int,
    x: float = 0.0,
    y: float = 0.0,
    angular: float = 0.0,
    kick_speed: float = 0.0,
    kick_angle: float | None = None,
    dribbler_speed: float | None = None,
):
    """A ``RobotCommand`` moving in the field frame."""
    c = messages.RobotCommand(id=robot)
    v = c.move_command.global_velocity
    v.x, v.y, v.angular = x, y, angular
    return _finish(c, kick_speed, kick_angle, dribbler_speed)


def wheel_velocity(
    robot: int,
    front_right: float,
    back_right: float,
    back_left: float,
    front_left: float,
    kick_speed: float = 0.0,
    kick_angle: float | None = None,
    dribbler_speed: float | None = None,
):
    """A ``RobotCommand`` of four rim speeds (m/s)."""
    c = messages.RobotCommand(id=robot)
    v = c.move_command.wheel_velocity
    v.front_right, v.back_right, v.back_left, v.front_left = (
        front_right,
        back_right,
        back_left,
        front_left,
    )
    return _finish(c, kick_speed, kick_angle, dribbler_speed)


class VisionFrame:
    """One frame of vision, merged over the cameras that saw it (a robot or the ball
    seen by two cameras is at the mean of the two). The merge is made when first read,
    so that a frame nobody reads costs only its parsing."""

    def __init__(self, frame_number: int, t_capture: float, t_sent: float):
        self.frame_number = frame_number
        self.t_capture = t_capture
        self.t_sent = t_sent
        self.cameras: set[int] = set()
        self._detections: list = []
        self._merged: tuple | None = None

    def add(self, det) -> None:
        """Merge one camera's ``SSL_DetectionFrame`` into the frame."""
        self.cameras.add(det.camera_id)
        self._detections.append(det)
        self._merged = None

    @property
    def balls(self) -> list[tuple[float, float, float]]:
        """The ball as seen (m), merged: an empty list if no camera saw it."""
        return self._merge()[0]

    @property
    def ball(self) -> tuple[float, float, float] | None:
        """The ball (m), or None if no camera saw it."""
        balls = self._merge()[0]
        return balls[0] if balls else None

    @property
    def yellow(self) -> dict[int, tuple[float, float, float]]:
        """Yellow robots by id: (x, y, orientation), m and rad."""
        return self._merge()[1]

    @property
    def blue(self) -> dict[int, tuple[float, float, float]]:
        return self._merge()[2]

    def robots(self, team) -> dict[int, tuple[float, float, float]]:
        return self.yellow if _team(team) == messages.TEAM_YELLOW else self.blue

    def _merge(self) -> tuple:
        if self._merged is not None:
            return self._merged
        ball = [0, 0.0, 0.0, 0.0]
        teams: tuple[dict, dict] = ({}, {})
        for det in self._detections:
            for b in det.balls[:1]:
                ball[0] += 1
                ball[1] += b.x
                ball[2] += b.y
                ball[3] += b.z
            for team, robots in zip(teams, (det.robots_yellow, det.robots_blue), strict=True):
                for r in robots:
                    s = team.get(r.robot_id)
                    if s is None:
                        team[r.robot_id] = [1, r.x, r.y, math.cos(r.orientation),
                                            math.sin(r.orientation)]  # fmt: skip
                    else:
                        s[0] += 1
                        s[1] += r.x
                        s[2] += r.y
                        s[3] += math.cos(r.orientation)
                        s[4] += math.sin(r.orientation)
        n = ball[0]
        balls = [(ball[1] / n / 1000, ball[2] / n / 1000, ball[3] / n / 1000)] if n else []
        out = tuple(
            {
                i: (s[1] / s[0] / 1000, s[2] / s[0] / 1000, math.atan2(s[4], s[3]))
                for i, s in sorted(team.items())
            }
            for team in teams
        )
        self._merged = (balls, *out)
        return self._merged


class Client:
    """Sockets to one simulator. ``vision_port`` 0 binds a free port (its number is
    :attr:`vision_port`, for a server told to send there); ``vision_group`` joins a
    multicast group (SSL-Vision's 224.5.23.2) on ``interface``. The referee is read
    only if ``referee_port`` is given."""

    def __init__(
        self,
        host: str = "127.0.0.1",
        control_port: int = 10300,
        blue_port: int = 10301,
        yellow_port: int = 10302,
        vision_port: int = 10020,
        vision_group: str | None = None,
        referee_port: int | None = None,
        referee_group: str | None = None,
        interface: str = "127.0.0.1",
        timeout: float = 1.0,
    ):
        self.timeout = timeout
        self._sockets: list[socket.socket] = []
        self._control = self._connected(host, control_port)
        self._teams = {
            messages.TEAM_YELLOW: self._connected(host, yellow_port),
            messages.TEAM_BLUE: self._connected(host, blue_port),
        }
        self._vision = self._listener(vision_port, vision_group, interface)
        self._referee = None
        if referee_port is not None:
            self._referee = self._listener(referee_port, referee_group, interface)
        self.geometry = None
        """The last ``SSL_GeometryData`` received."""
        self.last_referee = None
        """The last ``Referee`` message received."""
        self._frames: dict[int, VisionFrame] = {}
        self.unreadable = 0
        """Vision or referee packets that did not parse."""

    @classmethod
    def from_ready_file(cls, path, **kw) -> Client:
        """A client of the server that wrote ``path`` (``fkmujoco serve --ready-file``):
        its ports, and its vision and referee addresses when they are on this host."""
        import json

        with open(path) as fh:
            info = json.load(fh)
        host = info.get("host", "127.0.0.1")
        args = {
            "host": host,
            "control_port": info["control"],
            "blue_port": info["blue"],
            "yellow_port": info["yellow"],
        }
        vhost, vport = info["vision"]
        args["vision_port"] = vport
        if ipaddress.ip_address(vhost).is_multicast:
            args["vision_group"] = vhost
        if info.get("referee"):
            rhost, rport = info["referee"]
            args["referee_port"] = rport
            if ipaddress.ip_address(rhost).is_multicast:
                args["referee_group"] = rhost
        return cls(**{**args, **kw})

    def _connected(self, host: str, port: int) -> socket.socket:
        s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self._sockets.append(s)
        s.connect((host, port))
        return s

    def _listener(self, port: int, group: str | None, interface: str) -> socket.socket:
        s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self._sockets.append(s)
        s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        if group is not None:
            if not ipaddress.ip_address(group).is_multicast:
                raise ValueError(f"{group!r} is not a multicast group")
            s.bind((group, port))
            req = struct.pack("4s4s", socket.inet_aton(group), socket.inet_aton(interface))
            s.setsockopt(socket.IPPROTO_IP, socket.IP_ADD_MEMBERSHIP, req)
        else:
            s.bind((interface, port))
        s.setblocking(False)
        return s

    @property
    def vision_port(self) -> int:
        return self._vision.getsockname()[1]

    @property
    def referee_port(self) -> int | None:
        return None if self._referee is None else self._referee.getsockname()[1]

    def close(self) -> None:
        for s in self._sockets:
            s.close()

    def __enter__(self) -> Client:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    # ------------------------------------------------------------------ commands
    def send(self, team, commands: Iterable) -> None:
        """Send one ``RobotControl`` with ``commands`` (``RobotCommand`` messages) for
        ``team`` ("yellow", "blue" or a Team value), without waiting."""
        packet = messages.RobotControl()
        packet.robot_commands.extend(commands)
        self.send_bytes(team, packet.SerializeToString())

    def send_bytes(self, team, data: bytes) -> None:
        """Send raw bytes to a team's port (tests send garbage this way)."""
        self._teams[_team(team)].send(data)

    def response(self, team, timeout: float | None = None):
        """The next ``RobotControlResponse`` on a team's port (TimeoutError if none)."""
        data = self._receive(self._teams[_team(team)], timeout)
        return messages.parse(messages.RobotControlResponse, data)

    def control(self, team, commands: Iterable, timeout: float | None = None):
        """Send the commands and wait for their answer."""
        self._flush(self._teams[_team(team)])
        self.send(team, commands)
        return self.response(team, timeout)

    def command(self, command, timeout: float | None = None):
        """Send a ``SimulatorCommand`` and wait for its ``SimulatorResponse``."""
        return self.command_bytes(command.SerializeToString(), timeout)

    def command_bytes(self, data: bytes, timeout: float | None = None):
        self._flush(self._control)
        self._control.send(data)
        return messages.parse(messages.SimulatorResponse, self._receive(self._control, timeout))

    def teleport_ball(
        self, x: float, y: float, z: float | None = None, vx=0.0, vy=0.0, vz=0.0, **flags
    ):
        """Place the ball (m), moving at (vx, vy, vz); ``flags``: teleport_safely, roll."""
        cmd = messages.SimulatorCommand()
        b = cmd.control.teleport_ball
        b.x, b.y = x, y
        if z is not None:
            b.z = z
        b.vx, b.vy, b.vz = vx, vy, vz
        for k, v in flags.items():
            setattr(b, k, v)
        return self.command(cmd)

    def teleport_robot(self, team, robot: int, x: float, y: float, orientation: float = 0.0,
                       present: bool | None = None, **velocity):  # fmt: skip
        """Place a robot (m, rad), optionally moving (``v_x``, ``v_y``, ``v_angular``)."""
        cmd = messages.SimulatorCommand()
        t = cmd.control.teleport_robot.add()
        t.id.id, t.id.team = robot, _team(team)
        t.x, t.y, t.orientation = x, y, orientation
        if present is not None:
            t.present = present
        for k, v in velocity.items():
            setattr(t, k, v)
        return self.command(cmd)

    # ------------------------------------------------------------------ lockstep
    def step(self, yellow: Iterable | None = None, blue: Iterable | None = None,
             timeout: float | None = None):  # fmt: skip
        """Lockstep: send the given teams' commands, wait for every answer, return the
        newest ``VisionFrame`` (None if none came) and the answers by team."""
        sent = []
        for team, commands in (("yellow", yellow), ("blue", blue)):
            if commands is not None:
                self._flush(self._teams[_team(team)])
                self.send(team, commands)
                sent.append(team)
        answers = {team: self.response(team, timeout) for team in sent}
        return self.vision(timeout=0.0), answers

    # ------------------------------------------------------------------ vision
    def vision(self, timeout: float | None = None) -> VisionFrame | None:
        """Every pending vision packet read and merged; the newest frame (None if no
        detection came within ``timeout``). Geometry packets update :attr:`geometry`."""
        wait = self.timeout if timeout is None else timeout
        end = time.monotonic() + wait
        newest = None
        while True:
            got = self._read_vision()
            if got is not None:
                newest = (
                    got if newest is None or got.frame_number >= newest.frame_number else newest
                )
            if newest is not None and not got:
                expected = len(self.geometry.calib) if self.geometry is not None else 4
                if len(newest.cameras) >= expected or time.monotonic() >= end:
                    break
            left = end - time.monotonic()
            if left <= 0:
                break
            select.select([self._vision], [], [], left)
        self._frames = {
            k: v for k, v in self._frames.items() if newest is None or k >= newest.frame_number
        }
        return newest

    def _read_vision(self) -> VisionFrame | None:
        """Read what is there; the newest frame touched (None if nothing was read)."""
        newest = None
        while True:
            try:
                data = self._vision.recv(65535)
            except (BlockingIOError, InterruptedError):
                return newest
            try:
                packet = messages.parse(messages.SSL_WrapperPacket, data)
            except messages.DecodeError:
                self.unreadable += 1
                continue
            if packet.HasField("geometry"):
                self.geometry = packet.geometry
            if packet.HasField("detection"):
                d = packet.detection
                frame = self._frames.get(d.frame_number)
                if frame is None:
                    frame = VisionFrame(d.frame_number, d.t_capture, d.t_sent)
                    self._frames[d.frame_number] = frame
                frame.add(d)
                if newest is None or frame.frame_number >= newest.frame_number:
                    newest = frame

    def referee(self):
        """The newest ``Referee`` message among those pending (or the last one seen)."""
        if self._referee is None:
            raise ValueError("this client reads no referee (give referee_port)")
        while True:
            try:
                data = self._referee.recv(65535)
            except (BlockingIOError, InterruptedError):
                return self.last_referee
            try:
                self.last_referee = messages.parse(messages.Referee, data)
            except messages.DecodeError:
                self.unreadable += 1

    # ------------------------------------------------------------------ sockets
    def _receive(self, s: socket.socket, timeout: float | None) -> bytes:
        wait = self.timeout if timeout is None else timeout
        ready, _, _ = select.select([s], [], [], wait)
        if not ready:
            raise TimeoutError(f"no answer from {s.getpeername()} within {wait:g} s")
        return s.recv(65535)

    @staticmethod
    def _flush(s: socket.socket) -> None:
        """Drop answers nobody waited for (so that the next one read is this request's);
        one system call when there are none."""
        try:
            while True:
                s.recv(65535, socket.MSG_DONTWAIT)
        except (BlockingIOError, InterruptedError, ConnectionRefusedError):
            pass
