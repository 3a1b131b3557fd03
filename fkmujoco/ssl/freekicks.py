"""The study's free kicks with either team on the network: one episode, and the series.

A free kick here is :func:`fkmujoco.game.episode.run_episode`'s, played frame by frame
so that either team can be a client's: the built-in defense (one of the paper's,
seeing the world ``DEFENSE_LATENCY_FRAMES`` late) is placed against the attack's setup
by :func:`~fkmujoco.game.episode.defenders_start` and plays through
:func:`~fkmujoco.game.episode.defense_frame`; the built-in attack is the plan's
:class:`~fkmujoco.game.attack.FreeKickAttack`; both are driven by one
:class:`~fkmujoco.skills.motion.MotionController`, and the
:class:`~fkmujoco.game.rules.RuleMonitor` referees and decides the outcome, with the
episode's own ends (early stop when decided, 10 s to kick, 10 s after the kick). With
both teams built in, the episode is run_episode's to the bit (tested): the same seed
gives the same kick. A network team's robots move only by its commands.

The series is the truth study's (:mod:`fkmujoco.experiments.truth`): its grid of spots,
its seeds (:func:`~fkmujoco.experiments.truth.kick_seed`), its order (repetition, plan,
spot) and its table (``kicks.csv``, the same columns), resumed kick by kick.
"""

from __future__ import annotations

import math
import time
from collections import deque
from dataclasses import dataclass

import numpy as np

from fkmujoco.constants import BALL, CONTROL_DT, DEFENSE_LATENCY_FRAMES, RULES, FieldGeometry
from fkmujoco.errors import UserError
from fkmujoco.experiments.truth import kick_seed
from fkmujoco.game.attack import FreeKickAttack
from fkmujoco.game.defenses.registry import as_defense
from fkmujoco.game.episode import (
    SETTLE_TIME,
    defenders_start,
    defense_frame,
    failed_phase,
    pass_terms,
)
from fkmujoco.game.plans import Plan
from fkmujoco.game.rules import ATTACK_GIVE_UP_FRAMES, RuleMonitor
from fkmujoco.geometry import forward_left_grid, free_kick_spot_problem
from fkmujoco.skills.motion import MotionController, MotionPlan, write_commands
from fkmujoco.state import Commands, Snapshot

NETWORK = "network"
"""A team played by a client over the protocol."""
HORIZON = RULES.kick_time_limit + RULES.reward_window + SETTLE_TIME
"""s: run_episode's limit for a free kick that is never kicked."""
PREVIEW_STREAM = 0x55C1
"""A second seed word: the built-in defense's placement shown during the stop (the
episode's own placement, at the free-kick command, draws from the episode's stream)."""


@dataclass(frozen=True)
class Task:
    """One free kick of the series: the attacking plan's label and index in the plan
    set (for its seed), the spot, the repetition and the seed."""

    plan: str
    plan_index: int
    x: float
    y: float
    rep: int
    seed: int


def series_tasks(
    plans: list[str],
    count: int,
    spots: np.ndarray,
    seed: int,
    plan_indices: list[int] | None = None,
) -> list[Task]:
    """The first ``count`` free kicks of the truth study's order over ``plans``: every
    plan at every spot, repetition after repetition, each with its study seed."""
    idx = plan_indices if plan_indices is not None else list(range(len(plans)))
    per_rep = len(plans) * len(spots)
    reps = max(1, math.ceil(count / per_rep))
    tasks = [
        Task(p, pi, float(s[0]), float(s[1]), rep, kick_seed(seed, pi, si, rep))
        for rep in range(reps)
        for p, pi in zip(plans, idx, strict=True)
        for si, s in enumerate(spots)
    ]
    return tasks[:count]


def ball_spots(text: str, field: FieldGeometry) -> np.ndarray:
    """The spots of ``--ball-spots``: ``quadrant`` (the truth study's 0.5 m grid over the
    forward-left quadrant) or one spot ``X,Y``."""
    if text.strip().lower() == "quadrant":
        return forward_left_grid(field=field)
    try:
        x, y = (float(v) for v in text.split(","))
    except ValueError:
        raise UserError(f"--ball-spots {text!r} is neither 'quadrant' nor X,Y") from None
    problem = free_kick_spot_problem((x, y), field)
    if problem:
        raise UserError(f"--ball-spots {text!r}: {problem}")
    return np.array([[x, y]])


def clear_frame(plan: MotionPlan, cmd: Commands) -> None:
    """An empty motion plan and no kick or dribbler for anyone: what
    :func:`~fkmujoco.game.episode.defense_frame` leaves before the attack's rows, for a
    frame without a built-in defense."""
    plan.target[:] = np.nan
    plan.avoid_ball[:] = False
    plan.ball_clearance[:] = np.nan
    plan.keep_out_defense[:] = 0
    plan.max_speed[:] = np.nan
    plan.arrive_speed[:] = 0.0
    plan.max_yaw_rate[:] = np.nan
    cmd.kick_speed[:] = 0.0
    cmd.dribble[:] = False


class FreeKick:
    """One free kick; ``plan`` (the built-in attack) or ``defense`` (a registered name,
    the built-in defense) None for a team on the network."""

    def __init__(
        self,
        task: Task,
        plan: Plan | None,
        defense: str | None,
        field: FieldGeometry,
        pass_score=None,
    ):
        self.task = task
        self.field = field
        self.spot = np.array([task.x, task.y])
        self.ball3 = np.array([task.x, task.y, BALL.radius])
        self.rng = np.random.default_rng(task.seed)
        self.attack = None
        if plan is not None:
            concrete = plan.for_ball(self.spot, field)
            self.attack = FreeKickAttack(
                concrete, self.rng, field, settle_time=SETTLE_TIME, pass_score=pass_score
            )
        self.defense_name = defense
        self.defense = as_defense(defense) if defense is not None else None
        self.monitor: RuleMonitor | None = None
        self.latency = 0
        self.seen: deque[Snapshot] | None = None
        self.goalie: int | None = None
        self._attack_over = False
        self.t_start = 0.0
        self.wall_start = 0.0
        self.done = False
        self.end_time = 0.0
        if self.defense is not None:
            self.defense.reset()

    # ------------------------------------------------------------------ setup
    def yellow_setup(self) -> np.ndarray | None:
        """(6, 3) the built-in attack's placement, None if yellow is on the network."""
        return None if self.attack is None else self.attack.initial_pose()

    def blue_preview(self, yellow: np.ndarray) -> np.ndarray | None:
        """(6, 3) where the built-in defense stands during the stop, against ``yellow``
        (drawn from a stream of its own, so that the episode's draws are run_episode's)."""
        if self.defense is None:
            return None
        preview = as_defense(self.defense_name)
        rng = np.random.default_rng([self.task.seed, PREVIEW_STREAM])
        return defenders_start(preview, yellow, self.ball3, rng)

    def placement(self, pose: np.ndarray) -> np.ndarray:
        """(12, 3) every robot at the free-kick command: the built-in teams placed as
        run_episode places them (the same draws), a network team where it stands."""
        pose = np.array(pose, dtype=float)
        yellow = self.yellow_setup()
        if yellow is not None:
            pose[:6] = yellow
        if self.defense is not None:
            pose[6:] = defenders_start(self.defense, pose[:6], self.ball3, self.rng)
        return pose

    def start(self, snap: Snapshot, network_yellow: bool, network_blue: bool) -> None:
        """The free-kick command has been given and the world placed (``snap``)."""
        self.latency = int(
            self.rng.integers(DEFENSE_LATENCY_FRAMES[0], DEFENSE_LATENCY_FRAMES[1] + 1)
        )
        self.seen = deque([snap] * (self.latency + 1), maxlen=self.latency + 1)
        controlled = None
        if network_yellow or network_blue:
            controlled = np.ones(12, dtype=bool)
            controlled[:6] = not network_yellow
            controlled[6:] = not network_blue
        self.motion = MotionController(field=self.field, controlled=controlled)
        self.mplan = MotionPlan()
        kicker = 0 if self.attack is not None else None
        self.monitor = RuleMonitor(kicker=kicker, field=self.field)
        self.t_start = snap.t
        self.wall_start = time.perf_counter()
        self.events: list = []

    # ------------------------------------------------------------------ frames
    def control(self, snap: Snapshot, cmd: Commands) -> None:
        """The built-in teams' rows of the frame's ``cmd`` (a network team's rows are
        left with a zero command, for the caller to fill)."""
        assert self.monitor is not None and self.seen is not None
        view = snap
        if self.defense is not None:
            self.seen.append(view)
            _, self.goalie = defense_frame(
                self.defense, self.seen[0], self.monitor.kicked, self.mplan, cmd, self.field
            )
        else:
            clear_frame(self.mplan, cmd)
            self.goalie = None
        if self.attack is not None:
            self.events += self.attack.update(view, self.mplan, cmd)
        vel = self.motion.command_plan_view(view, self.mplan)
        write_commands(cmd, view, vel)

    def observe(self, snap: Snapshot) -> bool:
        """Referee the frame just stepped; True once the free kick is over."""
        m = self.monitor
        assert m is not None
        active = self.attack.active if self.attack is not None else not self._attack_over
        self.events += m.update(snap, goalie=self.goalie, attack_active=active)
        if m.kicked and m.blue_hold_frames >= ATTACK_GIVE_UP_FRAMES:
            if self.attack is not None:
                if self.attack.active:
                    self.events += self.attack.give_up(snap.t)
            else:
                self._attack_over = True
        self.end_time = snap.t
        if m.done:
            self.done = True
        elif m.kicked:
            assert m.kick_time is not None
            self.done = snap.t - m.kick_time > RULES.reward_window + CONTROL_DT
        else:
            self.done = snap.t - self.t_start > HORIZON
        return self.done

    # ------------------------------------------------------------------ result
    def info(self, kicks: list[tuple[float, int, float]]) -> dict:
        """The episode's result in run_episode's ``info`` keys (``kicks``: the
        simulator's kick log, to find a network attack's receiver and shot)."""
        m = self.monitor
        assert m is not None
        res = m.result()
        outcome = res["outcome"] or "timeout"
        if self.attack is not None:
            committed = self.attack.committed
            receiver = None if committed is None else committed.robot
            received, shot = self.attack.received, self.attack.shot_taken
            pass_point = None if committed is None else [float(v) for v in committed.point]
            terms = pass_terms(committed)
        else:
            receiver, received, shot = self._network_receiver(kicks)
            pass_point, terms = None, {}
        t0 = self.t_start

        def rel(t):
            return None if t is None else float(t - t0)

        return {
            "plan": self.task.plan,
            "defense": self.defense.name if self.defense is not None else NETWORK,
            "ball": [self.task.x, self.task.y],
            "seed": int(self.task.seed),
            "reward": int(res["reward"] or 0),
            "outcome": outcome,
            "reason": res["reason"],
            "kick_time": rel(res["kick_time"]),
            "end_time": rel(self.end_time),
            "outcome_time": rel(res["outcome_time"]),
            "receiver": receiver,
            "pass_point": pass_point,
            **terms,
            "violations": [{**v, "t": rel(v["t"])} for v in res["violations"]],
            "phase": failed_phase(outcome, received, shot),
            "defense_latency_frames": self.latency if self.defense is not None else None,
            "sim_seconds": float(self.end_time - t0),
            "wall_seconds": time.perf_counter() - self.wall_start,
        }

    def _network_receiver(self, kicks) -> tuple[int | None, bool, bool]:
        """For an attack on the network: the first yellow robot other than the kicker
        to touch the ball after the kick (the receiver), and whether it kicked it."""
        m = self.monitor
        assert m is not None
        if not m.kicked:
            return None, False, False
        touch = [e for e in m.events if e.kind == "touch" and e.robot is not None and e.robot < 6]
        first = next((e for e in touch if e.robot != m.kicker), None)
        if first is None:
            return None, False, False
        shot = any(t >= first.t and r == first.robot for t, r, _ in kicks)
        return first.robot, True, shot
