"""The simulated world behind the SSL protocols, without the sockets.

:class:`SSLWorld` takes the bytes of the protocol's packets and gives back the bytes of
the answers, and steps the MuJoCo world one 60 Hz frame at a time, returning the vision
and referee packets of that frame. The server (:mod:`fkmujoco.ssl.server`) moves these
bytes over UDP and paces the frames; a test or a script can drive the same object
in-process, and gets the same bytes.

Per frame: the built-in teams decide (:mod:`fkmujoco.ssl.freekicks`), the network
teams' standing orders are turned into commands (:mod:`fkmujoco.ssl.commands`), the
physics runs, the referee watches, and the cameras see (:mod:`fkmujoco.ssl.vision`,
through the realism profile's noise and delay, :mod:`fkmujoco.ssl.realism`).
Everything random draws from generators seeded by the world's seed, one per purpose: a
world fed the same packets in the same frames sends the same packets.
"""

from __future__ import annotations

import logging
import math
import time
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from fkmujoco.constants import (
    CONTROL_DT,
    FIELDS,
    MAX_BALL_SPEED_DIV_B,
    N_ROBOTS,
    ROBOTS_PER_TEAM,
    RULES,
)
from fkmujoco.errors import UserError
from fkmujoco.physics.scene import SceneOptions
from fkmujoco.physics.simulator import Simulator
from fkmujoco.ssl import messages, wire
from fkmujoco.ssl.commands import RobotOrders, team_rows
from fkmujoco.ssl.control import apply_command, hull_gap
from fkmujoco.ssl.errors import simulator_error
from fkmujoco.ssl.freekicks import NETWORK, FreeKick, Task, ball_spots, series_tasks
from fkmujoco.ssl.realism import Realism, realism_profile
from fkmujoco.ssl.referee import RefereeState
from fkmujoco.ssl.robot_control import RobotControlReader
from fkmujoco.ssl.vision import (
    GEOMETRY_INTERVAL,
    VisionEncoder,
    geometry_message,
    measured_ball_model,
)
from fkmujoco.state import Commands, Snapshot

log = logging.getLogger("fkmujoco.ssl")

TIME_MODES = ("realtime", "lockstep", "fast")
FREE_KICK_KINDS = ("direct", "indirect")
PLANS = "plans"
"""``--yellow plans``: every plan of the plan set in turn, as the truth study plays them."""
DEFAULT_SETUP_TIME = 2.0
"""s of STOP before each free kick when a team is on the network (none without one)."""
VISION_STREAM, RADIO_STREAM = 0x7151, 0x7152
"""Second seed words of the realism's generators (vision noise; lost commands)."""
LOG_INTERVAL = 1.0
"""s of wall time between two log lines of the same error code."""
PLACEMENT_GAP = 0.02
"""m kept between a network robot and what the referee places at the free-kick command."""


@dataclass(frozen=True)
class WorldConfig:
    """What the world plays: each team ``network`` or built in (``yellow``: a plan id,
    or ``plans`` for all of them; ``blue``: a defense name), and the free kicks."""

    yellow: str = NETWORK
    blue: str = NETWORK
    field: str = "2015"
    realism: str = "none"
    seed: int = 0
    free_kicks: int = 0
    """How many of the study's free kicks to play (0: free play, no referee flow)."""
    ball_spots: str = "quadrant"
    setup_time: float | None = None
    """s of STOP before each free kick (None: DEFAULT_SETUP_TIME with a network team)."""
    free_kick: str = "direct"
    plans_file: str | None = None
    plan_name: str = NETWORK
    """The kick table's ``plan`` for a network attack."""

    def validate(self) -> None:
        from fkmujoco.game.defenses.registry import DEFENSES

        if self.field not in FIELDS:
            raise UserError(f"--field {self.field!r} is not one of {', '.join(FIELDS)}")
        realism_profile(self.realism)
        if self.blue != NETWORK:
            DEFENSES.key(self.blue)
        if self.yellow not in (NETWORK, PLANS):
            from fkmujoco.game.plans import get_plan, load_plans

            get_plan(load_plans(self.plans_file, FIELDS[self.field]), self.yellow)
        if isinstance(self.seed, bool) or not isinstance(self.seed, int) or self.seed < 0:
            raise UserError(f"--seed {self.seed!r} must be a whole number >= 0")
        fk = self.free_kicks
        if isinstance(fk, bool) or not isinstance(fk, int) or fk < 0:
            raise UserError(f"--free-kicks {fk!r} must be a whole number >= 0")
        if self.free_kicks == 0 and (self.yellow != NETWORK or self.blue != NETWORK):
            raise UserError("a built-in team plays free kicks: give --free-kicks N (N >= 1)")
        if self.setup_time is not None and not (
            math.isfinite(self.setup_time) and 0 <= self.setup_time <= 60
        ):
            raise UserError(f"--setup-time {self.setup_time!r} must be 0-60 s")
        if self.free_kick not in FREE_KICK_KINDS:
            raise UserError(f"--free-kick {self.free_kick!r} is not direct or indirect")
        ball_spots(self.ball_spots, FIELDS[self.field])
        if not self.plan_name or "," in self.plan_name:
            raise UserError(f"--plan-name {self.plan_name!r} must be a name without commas")

    @property
    def has_network_team(self) -> bool:
        return self.yellow == NETWORK or self.blue == NETWORK


@dataclass
class Stats:
    """What the world counted (the server adds its own drops)."""

    frames: int = 0
    packets: dict[str, int] = field(default_factory=dict)
    errors: dict[str, int] = field(default_factory=dict)
    commands_lost: int = 0
    feedback_lost: int = 0
    physics_seconds: float = 0.0
    """CPU time (this thread's) in the simulator's step: the frame's physics."""
    ai_seconds: float = 0.0
    """CPU time (this thread's) of the built-in teams and the referee (its placements and
    rule monitor): what an in-process episode runs too. The rest of a server's CPU time
    is the protocol's (``fkmujoco bench --only ssl``)."""

    def error(self, code: str) -> None:
        self.errors[code] = self.errors.get(code, 0) + 1


def lineup(field) -> np.ndarray:
    """(12, 3) the start of free play: each team in its own half, facing the other."""
    hx = field.half_length
    yellow = np.array(
        [
            (-hx + 0.3, 0.0, 0.0),
            (-2.5, 1.0, 0.0),
            (-2.5, -1.0, 0.0),
            (-1.5, 2.0, 0.0),
            (-1.5, -2.0, 0.0),
            (-1.0, 0.0, 0.0),
        ]
    )
    blue = yellow * (-1.0, 1.0, 1.0)
    blue[:, 2] = math.pi
    return np.r_[yellow, blue]


def parked(row: int, field) -> np.ndarray:
    """Where a robot taken off the field waits: outside the wall along the bottom side."""
    y = -(field.half_width + field.runoff + field.wall_thickness + 0.4)
    return np.array([-3.0 + 0.5 * row, y, 0.0])


class SSLWorld:
    """The world, the referee and the built-in teams; see the module docstring.

    ``on_kick(row)`` gets each finished free kick's kick-table row; ``done`` keys
    (:func:`~fkmujoco.experiments.truth.kick_key`) are free kicks already in the table,
    which are skipped (a resumed series)."""

    def __init__(
        self,
        config: WorldConfig,
        time_mode: str = "lockstep",
        on_kick: Callable[[dict], None] | None = None,
        done: set | None = None,
    ):
        config.validate()
        if time_mode not in TIME_MODES:
            raise UserError(f"--time-mode {time_mode!r} is not one of {', '.join(TIME_MODES)}")
        self.config = config
        self.time_mode = time_mode
        self.field = FIELDS[config.field]
        options = SceneOptions(field=self.field)
        self.sim = Simulator(options)
        legal = RULES.max_ball_speed if config.field == "2015" else MAX_BALL_SPEED_DIV_B
        self.orders = RobotOrders(options.robot, legal)
        self.realism: Realism = realism_profile(config.realism)
        self._vision_rng = np.random.default_rng([config.seed, VISION_STREAM])
        self._radio_rng = np.random.default_rng([config.seed, RADIO_STREAM])
        self.encoder = VisionEncoder(options, options.robot.height)
        self.geometry = geometry_message(options, measured_ball_model(options))
        wrapper = messages.SSL_WrapperPacket()
        wrapper.geometry.CopyFrom(self.geometry)
        self.geometry_packet = wrapper.SerializeToString()
        self.network = {
            messages.TEAM_YELLOW: config.yellow == NETWORK,
            messages.TEAM_BLUE: config.blue == NETWORK,
        }
        self.rows = {t: team_rows(t) for t in self.network}
        self._readers = {t: RobotControlReader() for t in self.network}
        self.has_network = any(self.network.values())
        names = (
            "network" if config.yellow == NETWORK else f"fkmujoco {config.yellow}",
            "network" if config.blue == NETWORK else f"fkmujoco {config.blue}",
        )
        self.referee = RefereeState(*names)
        self.speed = 1.0
        self.vision_port: int | None = None
        """Set by a client's SimulatorConfig.vision_port; the server reads it."""
        self.on_kick = on_kick
        self.stats = Stats()
        self._logged: dict[str, tuple[float, int]] = {}
        self.cmd = Commands()
        self.frame = 0
        self._queue: deque[tuple[int, list[bytes]]] = deque()
        self._delay_frames = self._draw_delay()
        self._mouth_frame = -1
        self._mouth = np.zeros(N_ROBOTS, dtype=bool)
        self._any_contact = False
        self._quiet_answers: dict[tuple[int, ...], bytes] = {}  # ids -> answer, no contact
        self.snap: Snapshot = self.sim.reset(lineup(self.field), (0.0, 0.0))
        # the free kicks
        self.kick: FreeKick | None = None
        self.phase = "free"
        self.tasks: deque[Task] = deque()
        self._plans: dict = {}
        self.kicks_played = 0
        if config.free_kicks:
            self._prepare_series(done or set())
        if self.tasks:
            self._begin_stop()
        elif config.free_kicks:
            self.phase = "over"
            self.referee.issue(
                messages.Referee.HALT, self.clock, status="every free kick is played"
            )
        else:
            self.referee.issue(messages.Referee.FORCE_START, self.clock)

    # ------------------------------------------------------------------ state
    @property
    def clock(self) -> float:
        """Simulation time (s) since the world was made: the packets' time stamps."""
        return self.frame * CONTROL_DT

    @property
    def in_play(self) -> bool:
        return self.phase == "play"

    @property
    def done(self) -> bool:
        """Every free kick asked for has been played."""
        return self.phase == "over"

    def place_robot(self, row: int, pose, vel=(0.0, 0.0, 0.0), present: bool = True) -> None:
        self.sim.place_robot(row, pose, vel)
        self.orders.present[row] = present
        self.orders.stop(row)
        self.snap = self.sim.snapshot()

    def take_off(self, row: int) -> None:
        """Take a robot off the field (TeleportRobot present = false)."""
        self.place_robot(row, parked(row, self.field), present=False)

    # ------------------------------------------------------------------ packets in
    def robot_control(self, team: int, data: bytes) -> tuple[list, list[int]]:
        """Apply one ``RobotControl`` packet of ``team``; the ``SimulatorError``s it
        earned and the ids commanded (for :meth:`add_feedback`)."""
        errors: list = []
        ids: list[int] = []
        name = "yellow" if team == messages.TEAM_YELLOW else "blue"
        self._count(f"robot_control_{name}")
        try:
            commands = self._readers[team].read(data)
        except messages.DecodeError as exc:
            errors.append(
                simulator_error("FKMUJOCO_UNREADABLE", f"not a RobotControl packet ({exc})")
            )
        else:
            if not self.network[team]:
                errors.append(
                    simulator_error(
                        "FKMUJOCO_TEAM_BUILT_IN",
                        f"the {name} team is played by fkmujoco's {self._builtin(team)}",
                    )
                )
            else:
                lost = None
                if self.realism.command_loss > 0:
                    p, rng = self.realism.command_loss, self._radio_rng

                    def lost(_rid: int) -> bool:
                        hit = rng.random() < p
                        self.stats.commands_lost += hit
                        return hit

                first = self.rows[team].start
                ids = self.orders.accept(first, commands, self.clock, errors, lost)
        if errors:
            self._log_errors(f"{name} robot control", errors)
        return errors, ids

    def add_feedback(self, team: int, errors: list, ids: list[int]) -> bytes:
        """The serialized ``RobotControlResponse``: ``errors`` and the feedback of the
        robots ``ids`` now."""
        feedback = []
        if ids:
            contact = self.dribbler_contact()
            loss = self.realism.response_loss
            if not errors and loss == 0 and not self._any_contact:
                # the usual answer: every robot's feedback, none touching the ball
                key = tuple(ids)
                answer = self._quiet_answers.get(key)
                if answer is None:
                    answer = wire.robot_control_response([], [(rid, False) for rid in ids])
                    self._quiet_answers[key] = answer
                return answer
            first = self.rows[team].start
            for rid in ids:
                if loss > 0 and self._radio_rng.random() < loss:
                    self.stats.feedback_lost += 1
                    continue
                feedback.append((rid, bool(contact[first + rid])))
        return wire.robot_control_response(errors, feedback)

    def simulator_command(self, data: bytes) -> bytes:
        """Carry out one ``SimulatorCommand`` packet; the serialized response."""
        self._count("simulator_command")
        try:
            cmd = messages.parse(messages.SimulatorCommand, data)
        except messages.DecodeError as exc:
            errors = [
                simulator_error("FKMUJOCO_UNREADABLE", f"not a SimulatorCommand packet ({exc})")
            ]
        else:
            errors = apply_command(self, cmd)
        self._log_errors("simulator control", errors)
        return messages.SimulatorResponse(errors=errors).SerializeToString()

    def dribbler_contact(self) -> np.ndarray:
        """(12,) the ball touches the robot's touch sensors, in its mouth (this frame)."""
        if self._mouth_frame != self.frame:
            touch = self.snap.ball_contact
            # a frame without a touch needs no look at the mouths (most frames)
            self._any_contact = bool(touch.any())
            if self._any_contact:
                self._mouth = touch & self.sim.ball_in_mouth()
                self._any_contact = bool(self._mouth.any())
            else:
                self._mouth = touch
            self._mouth_frame = self.frame
        return self._mouth

    # ------------------------------------------------------------------ frames
    def step(self) -> tuple[list[bytes], bytes | None]:
        """One frame: the vision packets released now and the referee packet (if due)."""
        t0 = time.thread_time()
        if self.phase == "stop" and self.clock >= self._stop_end - 1e-9:
            self._begin_play()
        cmd, snap = self.cmd, self.snap
        if self.phase == "play":
            assert self.kick is not None
            self.kick.control(snap, cmd)
        else:  # the built-in robots stand
            cmd.body_vel[:] = 0.0
            cmd.kick_speed[:] = 0.0
            cmd.dribble[:] = False
        t1 = time.thread_time()
        orders = self.orders
        for team, net in self.network.items():
            if net:
                orders.write(cmd, snap, self.rows[team], self.clock)
        roller = None  # no roller turns: the simulator's rated speed, all the same
        if self.has_network and cmd.dribble.any():
            roller = np.where(cmd.dribble, orders.roller_max, 0.0)
            for team, net in self.network.items():
                if net:
                    rows = self.rows[team]
                    roller[rows] = orders.roller[rows]
        if not orders.present.all():
            absent = ~orders.present
            cmd.body_vel[absent] = 0.0
            cmd.kick_speed[absent] = 0.0
            cmd.dribble[absent] = False
        t2 = time.thread_time()
        self.snap = snap = self.sim.step(cmd, roller)
        t3 = time.thread_time()
        self.frame += 1
        self.stats.frames += 1
        if self.phase == "play":
            assert self.kick is not None
            if self.kick.observe(snap):
                self._end_kick()
        t4 = time.thread_time()
        self.stats.physics_seconds += t3 - t2
        self.stats.ai_seconds += (t1 - t0) + (t4 - t3)
        return self._vision(), self._referee_packet()

    def current_packets(self) -> list[bytes]:
        """The geometry and the detection packets of the world as it is now, without
        delay or stepping (what a lockstep server sends while it waits for a first
        command, so that a client that waits for vision can start)."""
        return [self.geometry_packet, *self._detections(self.clock, self.clock)]

    def _vision(self) -> list[bytes]:
        out = []
        if (self.frame - 1) % GEOMETRY_INTERVAL == 0:
            out.append(self.geometry_packet)
        t = self.clock
        packets = self._detections(t, t + self.realism.processing)
        if self._delay_frames == 0 and not self._queue:
            return out + packets
        self._queue.append((self.frame + self._delay_frames, packets))
        while self._queue and self._queue[0][0] <= self.frame:
            out += self._queue.popleft()[1]
        return out

    def _detections(self, t_capture: float, t_sent: float) -> list[bytes]:
        s = self.snap
        return self.encoder.packets(
            self.frame,
            t_capture,
            t_sent,
            s.robot_pose,
            self.orders.present,
            s.ball_pos,
            self.realism,
            self._vision_rng,
        )

    def _referee_packet(self) -> bytes | None:
        if not self.referee.due(self.frame):
            return None
        return self.referee.packet(self.clock, self.frame)

    def _draw_delay(self) -> int:
        r = self.realism
        if r.delay_frames is None:
            return r.fixed_delay_frames
        lo, hi = r.delay_frames
        return int(self._vision_rng.integers(lo, hi + 1))

    # ------------------------------------------------------------------ free kicks
    def _prepare_series(self, done: set) -> None:
        from fkmujoco.experiments.truth import kick_key
        from fkmujoco.game.plans import load_plans

        c = self.config
        plan_set = load_plans(c.plans_file, self.field)
        self._plans = {p.id: p for p in plan_set}
        spots = ball_spots(c.ball_spots, self.field)
        if c.yellow == NETWORK:
            labels, idx = [c.plan_name], [0]
        elif c.yellow == PLANS:
            labels, idx = [p.id for p in plan_set], list(range(len(plan_set)))
        else:
            labels = [c.yellow]
            idx = [[p.id for p in plan_set].index(c.yellow)]
        tasks = series_tasks(labels, c.free_kicks, spots, c.seed, idx)
        self.tasks = deque(t for t in tasks if kick_key(t.plan, t.x, t.y, t.rep) not in done)
        setup = c.setup_time
        if setup is None:
            setup = DEFAULT_SETUP_TIME if c.has_network_team else 0.0
        self.setup_time = float(setup)

    def _begin_stop(self, previous: str = "") -> None:
        """The next free kick's stop: the ball on its spot, the built-in teams in their
        places, the network teams free to take theirs."""
        task = self.tasks.popleft()
        c = self.config
        plan = None if c.yellow == NETWORK else self._plans[task.plan]
        defense = None if c.blue == NETWORK else c.blue
        self.kick = kick = FreeKick(task, plan, defense, self.field)
        self.phase = "stop"
        self._stop_end = self.clock + self.setup_time
        r_ball = self.sim.options.ball.radius
        if self.setup_time > 0:
            pose = self.snap.robot_pose.copy()
            yellow = kick.yellow_setup()
            if yellow is not None:
                pose[:6] = yellow
            blue = kick.blue_preview(pose[:6])
            if blue is not None:
                pose[6:] = blue
            pose = self._make_room(pose, kick.spot)
            for row in range(N_ROBOTS):
                if self.orders.present[row] and not np.array_equal(
                    pose[row], self.snap.robot_pose[row]
                ):
                    self.sim.place_robot(row, pose[row])
            self.sim.place_ball((kick.spot[0], kick.spot[1], r_ball))
            self.snap = self.sim.snapshot()
        R = messages.Referee
        fk = R.DIRECT_FREE_YELLOW if c.free_kick == "direct" else R.INDIRECT_FREE_YELLOW
        self.referee.issue(
            R.STOP,
            self.clock,
            designated=(task.x, task.y),
            next_command=fk,
            status=f"{previous + '; ' if previous else ''}next: free kick "
            f"{self.kicks_played + 1} at ({task.x:g}, {task.y:g})",
        )

    def _begin_play(self) -> None:
        """The free-kick command: the referee places the world and the kick may be taken."""
        kick = self.kick
        assert kick is not None
        c = self.config
        pose = kick.placement(self.snap.robot_pose)
        if c.has_network_team:
            pose = self._make_room(pose, kick.spot)
        present = self.orders.present
        if present.all():
            self.snap = self.sim.reset(pose, (kick.spot[0], kick.spot[1]))
        else:
            r_ball = self.sim.options.ball.radius
            for row in np.flatnonzero(present):
                self.sim.place_robot(int(row), pose[row])
            self.sim.place_ball((kick.spot[0], kick.spot[1], r_ball))
            self.snap = self.sim.snapshot()
        self.orders.reset()
        kick.start(self.snap, c.yellow == NETWORK, c.blue == NETWORK)
        if self.realism.delay_frames is not None:
            self._delay_frames = self._draw_delay()
        self.phase = "play"
        R = messages.Referee
        fk = R.DIRECT_FREE_YELLOW if c.free_kick == "direct" else R.INDIRECT_FREE_YELLOW
        self.referee.issue(
            fk,
            self.clock,
            designated=(kick.task.x, kick.task.y),
            deadline=self.clock + RULES.kick_time_limit,
        )

    def _end_kick(self) -> None:
        from fkmujoco.experiments.truth import kick_row

        kick = self.kick
        assert kick is not None
        info = kick.info(self.sim.kicks)
        t = kick.task
        row = kick_row(t.plan, t.x, t.y, t.rep, t.seed, info)
        self.last_info = info
        self.kicks_played += 1
        if info["outcome"] == "goal":
            self.referee.score["yellow"] += 1
        R = messages.Referee
        status = f"{info['outcome']}: {info['reason']}"
        if self.on_kick is not None:
            self.on_kick(row)
        log.info("free kick %d at (%g, %g): %s", self.kicks_played, t.x, t.y, status)
        if self.tasks:
            self._begin_stop(previous=status)
        else:
            self.phase = "over"
            self.kick = None
            self.referee.issue(R.HALT, self.clock, status=status)

    def _make_room(self, pose: np.ndarray, spot: np.ndarray) -> np.ndarray:
        """``pose`` with each network robot moved off the built-in robots it would
        overlap, and off the ball's spot (the referee's placement never stacks bodies)."""
        pose = pose.copy()
        robot, r_ball = self.sim.options.robot, self.sim.options.ball.radius
        movable = np.zeros(N_ROBOTS, dtype=bool)
        for team, net in self.network.items():
            movable[self.rows[team]] = net
        movable &= self.orders.present
        present = self.orders.present
        for _ in range(20):
            moved = False
            for i in np.flatnonzero(movable):
                gap = hull_gap(spot, pose[i : i + 1], robot.mouth_distance, robot.radius)[0]
                if gap < r_ball + PLACEMENT_GAP:
                    d = pose[i, :2] - spot
                    n = float(np.hypot(*d)) or 1.0
                    pose[i, :2] = spot + d / n * (robot.radius + r_ball + PLACEMENT_GAP)
                    moved = True
                for j in np.flatnonzero(present):
                    if j == i:
                        continue
                    d = pose[i, :2] - pose[j, :2]
                    dist = float(np.hypot(*d))
                    need = 2 * robot.radius + PLACEMENT_GAP
                    if dist < need:
                        away = d / dist if dist > 1e-9 else np.array([0.0, 1.0])
                        pose[i, :2] += away * (need - dist + 1e-3)
                        moved = True
            if not moved:
                break
        return pose

    # ------------------------------------------------------------------ bookkeeping
    def _builtin(self, team: int) -> str:
        return self.config.yellow if team == messages.TEAM_YELLOW else self.config.blue

    def _count(self, kind: str) -> None:
        self.stats.packets[kind] = self.stats.packets.get(kind, 0) + 1

    def _log_errors(self, where: str, errors: list) -> None:
        """One log line per problem, at most one a second per code (a flood of bad
        packets is counted in ``stats.errors``, not written line by line)."""
        now = time.monotonic()
        for e in errors:
            self.stats.error(e.code)
            last, quiet = self._logged.get(e.code, (-math.inf, 0))
            if now - last >= LOG_INTERVAL:
                more = f" (and {quiet} more since the last line)" if quiet else ""
                log.warning("%s: %s: %s%s", where, e.code, e.message, more)
                self._logged[e.code] = (now, 0)
            else:
                self._logged[e.code] = (last, quiet + 1)

    def team_rows(self, team: int) -> slice:
        return self.rows[team]

    @property
    def network_teams(self) -> list[int]:
        return [t for t, net in self.network.items() if net]

    def robot_count(self) -> int:
        return int(self.orders.present.sum())


__all__ = ["ROBOTS_PER_TEAM", "SSLWorld", "WorldConfig", "TIME_MODES", "lineup"]
