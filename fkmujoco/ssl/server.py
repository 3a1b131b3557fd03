"""The SSL simulator's UDP servers and the three time modes.

Three request/response ports (the simulation protocol's): simulation control (10300,
``SimulatorCommand`` -> ``SimulatorResponse``), blue (10301) and yellow (10302)
robot control (``RobotControl`` -> ``RobotControlResponse``), answered to the sender's
address. Vision (``SSL_WrapperPacket``) goes to 127.0.0.1:10020 by default, the
referee (``Referee``) to 127.0.0.1:10003; with multicast, to SSL-Vision's
224.5.23.2:10020 and the game controller's 224.5.23.1:10003. Every port can be 0 (the
system picks a free one: :attr:`Server.ports` says which).

Time modes:

* ``realtime``: frames paced to the wall clock (times ``simulation_speed``); packets
  are taken as they come and answered at once, the standing orders act from the next
  frame, as a team's AI expects of a simulator.
* ``lockstep``: one frame per set of commands: the world steps once every team on the
  network has sent a ``RobotControl`` (or after ``lockstep_timeout`` s without), then
  sends the frame's vision and referee packets and, last, the answers to the
  commands that made the frame (their feedback is the state after it). The same seed
  and the same packets give the same packets back. Until a first command arrives the
  world does not move; it sends the current vision every ``lockstep_timeout`` so that a
  client that waits for vision can start.
* ``fast``: frames back to back; whatever arrived in between is applied.

Bad input never stops the server or touches the world: an unreadable packet is answered
with an error (:mod:`fkmujoco.ssl.errors`); beyond :data:`MAX_PACKETS_PER_FRAME` packets
a frame on one port, the rest are read and dropped, counted in :attr:`Server.dropped`,
with one log line a second.
"""

from __future__ import annotations

import ipaddress
import logging
import math
import selectors
import socket
import time
from dataclasses import dataclass

from fkmujoco.constants import CONTROL_DT
from fkmujoco.errors import UserError
from fkmujoco.ssl import messages
from fkmujoco.ssl.world import SSLWorld

log = logging.getLogger("fkmujoco.ssl")

CONTROL_PORT, BLUE_PORT, YELLOW_PORT = 10300, 10301, 10302
VISION_PORT, REFEREE_PORT = 10020, 10003
VISION_GROUP, REFEREE_GROUP = "224.5.23.2", "224.5.23.1"
MAX_PACKETS_PER_FRAME = 64
"""Packets taken from one port per frame; more are dropped (counted)."""
DRAIN_PER_FRAME = 4096
"""Packets read and dropped from one port per frame at most (the kernel drops beyond)."""
MAX_DATAGRAM = 65535
LATE_FRAMES = 5
"""Real time: a server this many frames behind the wall clock skips ahead (counted)."""


@dataclass(frozen=True)
class Addresses:
    """Where the server listens and sends. ``vision`` and ``referee`` are (host, port);
    a multicast host is sent to through ``multicast_interface`` (the address of a local
    interface; None: the system's choice) with ``multicast_ttl``."""

    host: str = "127.0.0.1"
    control_port: int = CONTROL_PORT
    blue_port: int = BLUE_PORT
    yellow_port: int = YELLOW_PORT
    vision: tuple[str, int] = ("127.0.0.1", VISION_PORT)
    referee: tuple[str, int] | None = ("127.0.0.1", REFEREE_PORT)
    multicast_interface: str | None = None
    multicast_ttl: int = 1

    @classmethod
    def multicast(cls, **kw) -> Addresses:
        """The league's multicast groups for vision and referee."""
        return cls(vision=(VISION_GROUP, VISION_PORT), referee=(REFEREE_GROUP, REFEREE_PORT), **kw)


def _is_multicast(host: str) -> bool:
    try:
        return ipaddress.ip_address(host).is_multicast
    except ValueError:
        return False


def _check_port(name: str, port: int) -> int:
    if isinstance(port, bool) or not isinstance(port, int) or not 0 <= port <= 65535:
        raise UserError(f"{name} {port!r} must be a port number 0-65535")
    return port


class Server:
    """The protocol's UDP endpoints around one :class:`~fkmujoco.ssl.world.SSLWorld`."""

    def __init__(self, world: SSLWorld, addresses: Addresses | None = None, lockstep_timeout=1.0):
        self.world = world
        self.addresses = a = addresses or Addresses()
        if not (math.isfinite(lockstep_timeout) and lockstep_timeout > 0):
            raise UserError(f"--lockstep-timeout {lockstep_timeout!r} must be > 0 s")
        self.lockstep_timeout = float(lockstep_timeout)
        self.dropped: dict[str, int] = {}
        self.send_failures = 0
        self.late_frames = 0
        self._stopping = False
        self._sockets: dict[str, socket.socket] = {}
        self._budget: dict[str, int] = {}
        self._last_drop_log = -math.inf
        try:
            for name, port in (
                ("control", a.control_port),
                ("blue", a.blue_port),
                ("yellow", a.yellow_port),
            ):
                _check_port(f"--{name}-port", port)
                s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
                s.setblocking(False)
                try:
                    s.bind((a.host, port))
                except OSError as exc:
                    s.close()
                    raise UserError(
                        f"cannot listen on {a.host}:{port} for {name} ({exc.strerror})"
                    ) from None
                self._sockets[name] = s
            self._out = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
            self._out.setblocking(False)
            multicast = _is_multicast(a.vision[0]) or (
                a.referee is not None and _is_multicast(a.referee[0])
            )
            if multicast:
                self._out.setsockopt(socket.IPPROTO_IP, socket.IP_MULTICAST_TTL, a.multicast_ttl)
                self._out.setsockopt(socket.IPPROTO_IP, socket.IP_MULTICAST_LOOP, 1)
                if a.multicast_interface:
                    self._out.setsockopt(
                        socket.IPPROTO_IP,
                        socket.IP_MULTICAST_IF,
                        socket.inet_aton(a.multicast_interface),
                    )
            self._wake_r, self._wake_w = socket.socketpair()
            self._wake_r.setblocking(False)
            self._selector = selectors.DefaultSelector()
            for name, s in self._sockets.items():
                self._selector.register(s, selectors.EVENT_READ, name)
            self._selector.register(self._wake_r, selectors.EVENT_READ, "wake")
        except BaseException:
            self.close()
            raise
        self._team = {"blue": messages.TEAM_BLUE, "yellow": messages.TEAM_YELLOW}

    # ------------------------------------------------------------------ public
    @property
    def ports(self) -> dict[str, int]:
        """The ports listened on (the system's choice where 0 was asked)."""
        return {name: s.getsockname()[1] for name, s in self._sockets.items()}

    @property
    def vision_address(self) -> tuple[str, int]:
        host, port = self.addresses.vision
        return host, self.world.vision_port or port

    def stop(self) -> None:
        """Ask :meth:`serve` to return after the current frame (from any thread)."""
        self._stopping = True
        try:
            self._wake_w.send(b"x")
        except OSError:
            pass

    def close(self) -> None:
        for s in self._sockets.values():
            s.close()
        for name in ("_out", "_wake_r", "_wake_w"):
            s = getattr(self, name, None)
            if s is not None:
                s.close()
        sel = getattr(self, "_selector", None)
        if sel is not None:
            sel.close()

    def __enter__(self) -> Server:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def serve(self, frames: int | None = None, seconds: float | None = None) -> int:
        """Run until the world's free kicks are done, :meth:`stop`, ``frames`` frames or
        ``seconds`` of wall time; returns the frames stepped."""
        mode = self.world.time_mode
        start_frame = self.world.frame
        deadline = None if seconds is None else time.monotonic() + seconds
        loop = {"realtime": self._realtime, "lockstep": self._lockstep, "fast": self._fast}[mode]

        def more() -> bool:
            if self._stopping or self.world.done:
                return False
            if frames is not None and self.world.frame - start_frame >= frames:
                return False
            return deadline is None or time.monotonic() < deadline

        self._send_packets([self.world.geometry_packet])
        loop(more)
        return self.world.frame - start_frame

    # ------------------------------------------------------------------ modes
    def _realtime(self, more) -> None:
        next_t = time.monotonic()
        while more():
            now = time.monotonic()
            wait = next_t - now
            if wait > 0:
                self._poll(wait, respond=True)
                continue
            self._reset_budget()
            self._frame([])
            next_t += CONTROL_DT / self.world.speed
            if time.monotonic() - next_t > LATE_FRAMES * CONTROL_DT / self.world.speed:
                self.late_frames += 1
                next_t = time.monotonic()

    def _fast(self, more) -> None:
        while more():
            self._poll(0.0, respond=True)
            self._reset_budget()
            self._frame([])

    def _lockstep(self, more) -> None:
        network = {
            ("yellow" if t == messages.TEAM_YELLOW else "blue") for t in self.world.network_teams
        }
        self._pending: dict[str, list] = {name: [] for name in network}
        started = False
        last = time.monotonic()
        while more():
            ready = all(self._pending[n] for n in network)
            if ready:
                started = True
                batch = [(n, data, addr) for n in network for data, addr in self._pending[n]]
                for n in network:
                    self._pending[n] = []
                self._reset_budget()
                self._frame(batch)
                last = time.monotonic()
                continue
            wait = last + self.lockstep_timeout - time.monotonic()
            if wait <= 0:
                if started:  # a frame without (some) commands
                    batch = [(n, d, a) for n in network for d, a in self._pending[n]]
                    for n in network:
                        self._pending[n] = []
                    self._reset_budget()
                    self._frame(batch)
                else:  # nobody has spoken yet: show the world as it is, unmoved
                    self._send_packets(self.world.current_packets())
                last = time.monotonic()
                continue
            self._poll(wait, respond=False)

    # ------------------------------------------------------------------ parts
    def _frame(self, batch: list) -> None:
        """Apply the ``batch`` of (team, data, address) robot commands, step one frame,
        send its packets, then answer the batch."""
        world, team = self.world, self._team
        applied = [(n, world.robot_control(team[n], data), addr) for n, data, addr in batch]
        vision, referee = world.step()
        self._send_packets(vision)
        if referee is not None and self.addresses.referee is not None:
            self._send(referee, self.addresses.referee)
        for n, (errors, ids), addr in applied:
            self._reply(n, world.add_feedback(team[n], errors, ids), addr)

    def _poll(self, timeout: float, respond: bool) -> None:
        """Wait up to ``timeout`` for packets and take every one that is there: control
        packets are answered at once; robot commands too if ``respond``, else queued
        for the next lockstep frame."""
        for key, _ in self._selector.select(timeout):
            name = key.data
            if name == "wake":
                try:
                    self._wake_r.recv(64)
                except OSError:
                    pass
                continue
            self._drain(name, respond)

    def _drain(self, name: str, respond: bool) -> None:
        s = self._sockets[name]
        budget = self._budget
        for _ in range(MAX_PACKETS_PER_FRAME + DRAIN_PER_FRAME):
            try:
                data, addr = s.recvfrom(MAX_DATAGRAM)
            except (BlockingIOError, InterruptedError):
                return
            except OSError:  # e.g. an ICMP error from an earlier send: nothing to read
                continue
            taken = budget.get(name, 0)
            if taken >= MAX_PACKETS_PER_FRAME:
                self._drop(name)
                continue
            budget[name] = taken + 1
            if name == "control":
                self._reply(name, self.world.simulator_command(data), addr)
            elif respond:
                team = self._team[name]
                errors, ids = self.world.robot_control(team, data)
                self._reply(name, self.world.add_feedback(team, errors, ids), addr)
            else:
                self._pending.setdefault(name, []).append((data, addr))

    def _reset_budget(self) -> None:
        self._budget.clear()

    def _drop(self, name: str) -> None:
        self.dropped[name] = self.dropped.get(name, 0) + 1
        now = time.monotonic()
        if now - self._last_drop_log >= 1.0:
            self._last_drop_log = now
            total = ", ".join(f"{k} {v}" for k, v in sorted(self.dropped.items()))
            log.warning(
                "packet flood: more than %d packets a frame on one port; dropped so far: %s",
                MAX_PACKETS_PER_FRAME,
                total,
            )

    def _send_packets(self, packets: list[bytes]) -> None:
        address = self.vision_address
        for p in packets:
            self._send(p, address)

    def _send(self, data: bytes, address) -> None:
        try:
            self._out.sendto(data, address)
        except OSError:  # nobody listening (an ICMP error), a full buffer: UDP's loss
            self.send_failures += 1

    def _reply(self, name: str, data: bytes, address) -> None:
        """An answer from the port the request came to (a client may have connected its
        socket to that port)."""
        try:
            self._sockets[name].sendto(data, address)
        except OSError:
            self.send_failures += 1


def run_server(
    config,
    addresses: Addresses | None = None,
    time_mode: str = "realtime",
    out_dir=None,
    lockstep_timeout: float = 1.0,
    frames: int | None = None,
    seconds: float | None = None,
    ready=None,
) -> dict:
    """``fkmujoco serve`` as a function: a world for ``config`` (a
    :class:`~fkmujoco.ssl.world.WorldConfig`) behind a :class:`Server`, until its free
    kicks are played (or ``frames``/``seconds`` run out, or it is interrupted).

    With free kicks and ``out_dir``, the folder gets ``serve.json`` (the options that
    decide the kicks), ``kicks.csv`` (the truth study's table, one row per finished
    free kick, flushed at once) and ``summary.json``; run again with the same options,
    it resumes after the last finished free kick. ``ready(server)`` is called once the
    ports are bound. Returns the summary."""
    from dataclasses import asdict

    from fkmujoco.experiments.store import (
        FolderLock,
        check_config,
        prepare_folder,
        write_config,
    )
    from fkmujoco.experiments.truth import kick_key, kick_table
    from fkmujoco.provenance import environment

    config.validate()
    out = None
    lock = None
    table = None
    done: set = set()
    rows: list = []
    if out_dir is not None and config.free_kicks:
        out = prepare_folder(out_dir)
        lock = FolderLock(out)
        lock.__enter__()
    try:
        if out is not None:
            conf = {**asdict(config), "environment": environment()}
            check_config(out / "serve.json", conf, growable=("free_kicks",))
            write_config(out / "serve.json", conf)
            table = kick_table(out / "kicks.csv")
            rows = table.read()
            done = {kick_key(r["plan"], r["x"], r["y"], r["rep"]) for r in rows}
            table.open(rows)

        def on_kick(row: dict) -> None:
            rows.append(row)
            if table is not None:
                table.append(row)

        world = SSLWorld(config, time_mode=time_mode, on_kick=on_kick, done=done)
        with Server(world, addresses, lockstep_timeout=lockstep_timeout) as server:
            if ready is not None:
                ready(server)
            t0, cpu0 = time.perf_counter(), time.process_time()
            try:
                stepped = server.serve(frames=frames, seconds=seconds)
            except KeyboardInterrupt:
                stepped = world.stats.frames
                log.warning("interrupted after %d frames", stepped)
            wall = time.perf_counter() - t0
            cpu = time.process_time() - cpu0
            physics, ai = world.stats.physics_seconds, world.stats.ai_seconds
            summary = {
                "frames": world.stats.frames,
                "sim_seconds": world.stats.frames * CONTROL_DT,
                "wall_seconds": wall,
                "cpu_seconds": cpu,
                "free_kicks": len(rows),
                "goals": sum(int(r["reward"]) for r in rows),
                "done": world.done,
                "packets": dict(world.stats.packets),
                "errors": dict(world.stats.errors),
                "dropped": dict(server.dropped),
                "send_failures": server.send_failures,
                "late_frames": server.late_frames,
                "commands_lost": world.stats.commands_lost,
                "physics_seconds": physics,
                "ai_seconds": ai,
                # the rest of the process's CPU time while serving (docs/ssl.md "Speed")
                "protocol_seconds": cpu - physics - ai,
                "environment": environment(),
            }
        if out is not None:
            write_config(out / "summary.json", summary)
        return summary
    finally:
        if table is not None:
            table.close()
        if lock is not None:
            lock.__exit__(None, None, None)
