"""One offensive free kick, played for real in the MuJoCo scene.

At the referee's command (t = 0) the world is placed at rest: the ball on the
free-kick spot, our receivers at their plan's setup points, the kicker behind
the ball, and the defenders where their defense sends them against that
setup (jittered by the seeded generator). From then on nothing is placed:
both teams move only through their wheel, kicker and dribbler actuators,
and the ball only through contacts. Every frame (60 Hz) the defense
re-assigns its roles, the attack runs its plan, the motion controller turns
both into wheel commands, and the referee (:class:`RuleMonitor`) watches.

Randomness, all from ``numpy.random.default_rng(seed)``: the defenders'
starting spots (``PLACEMENT_JITTER``), the defense's reaction latency
(``DEFENSE_LATENCY_FRAMES``), the pass's aim error, and optional vision
noise. The same seed gives the same episode.

The episode stops as soon as the referee's outcome is decided (it is
latched, see :mod:`fkmujoco.game.rules`); with ``early_stop=False`` it runs on
to 10 s after the kick and also reports ``reward_full``: whether the ball
entered the goal at any time in that window unless the referee had stopped
play before (ball out, a violation), i.e. ignoring our own end-of-play model
(defender possession). ``fkmujoco kick --full`` and the tests compare the two.
"""

from __future__ import annotations

import math
import time
from collections import deque
from dataclasses import dataclass, field

import numpy as np

from fkmujoco.constants import (
    BALL,
    CONTROL_DT,
    DEFENSE_LATENCY_FRAMES,
    FIELD_2015,
    N_ROBOTS,
    RULES,
    FieldGeometry,
)
from fkmujoco.errors import UserError
from fkmujoco.game.attack import GOALIE, FreeKickAttack
from fkmujoco.game.defenses.decision import GOALIE as GOALIE_ROLE
from fkmujoco.game.defenses.decision import INTERCEPTOR, ROLE_NAMES, DefenseDecision
from fkmujoco.game.defenses.protocol import Defense
from fkmujoco.game.defenses.registry import as_defense
from fkmujoco.game.defenses.separation import separate_rows, separation_constants
from fkmujoco.game.pass_scores import PassScore, as_pass_score
from fkmujoco.game.plans import Plan, default_plans, get_plan
from fkmujoco.game.rules import ATTACK_GIVE_UP_FRAMES, RuleMonitor
from fkmujoco.geometry import free_kick_spot_problem
from fkmujoco.jit import kernel
from fkmujoco.physics.simulator import Simulator
from fkmujoco.skills.motion import KEEP_OUT_OWN, MotionController, MotionPlan
from fkmujoco.state import Commands, EpisodeTrace, Event, Frame, Snapshot

SETTLE_TIME = 0.5
"""s at the setup points before the receivers run: the defense settles against them."""
PLACEMENT_JITTER = 0.05
"""m (1 sigma): defenders' starting spots around their assigned targets."""
DEFENDER_BALL_CLEARANCE = 0.5 + 0.09 + 0.17
"""m centre to ball kept by defenders before the kick: the rule's 0.5 m from the robot's
body plus 17 cm of margin for braking, vision latency and being jostled by other robots
(with targets DEFENDER_SEPARATION apart the remaining pushes, by a robot coming past, reach
15-17 cm; the 11 cm used before left 2 of 123 replayed fouls)."""
START_SEPARATION = 0.26
"""m centre to centre between robots at the start (0.18 is touching): the referee's
placement leaves room, and robots placed in contact would spring apart."""


PASS_SCORE_STREAM = 0x9A55
"""A second seed word: a pass score's own random stream, apart from the episode's."""


PHASES = ("none", "pass", "reception", "shot", "goalie")
"""The phase of the free kick that ended it (``info["phase"]``, see :func:`failed_phase`)."""


PASS_TERMS = ("score", "runner_up", "lane", "slack", "open_angle", "shot_distance")
"""The committed pass's score and its terms (``receiver_choice``), in ``info`` as
``pass_<term>``: what a calibration of the pass score against outcomes needs."""


def pass_terms(choice) -> dict[str, float | None]:
    """``info``'s ``pass_*`` entries of a committed :class:`PassChoice` (None: no pass,
    or a term without a finite value, e.g. the runner-up of a single receiver)."""
    out: dict[str, float | None] = {}
    for term in PASS_TERMS:
        v = None if choice is None else float(getattr(choice, term))
        out[f"pass_{term}"] = v if v is not None and math.isfinite(v) else None
    return out


def failed_phase(outcome: str, received: bool, shot: bool) -> str:
    """Which phase of the plan ended a kick that did not score.

    From the outcome and what the attack had done when play stopped:
    ``none`` for a goal; ``pass`` if the chosen receiver never got the ball
    (no kick, a violation, the pass intercepted, missed or out); ``reception``
    if it received the ball but no shot followed (lost while turning to shoot);
    ``goalie`` if a shot (or a one-touch redirect) was taken and the goalie
    touched the ball last (outcome ``saved``); ``shot`` if the shot was taken
    and failed otherwise (a field defender's block, wide, out, too slow).
    """
    if outcome == "goal":
        return "none"
    if shot:
        return "goalie" if outcome == "saved" else "shot"
    return "reception" if received else "pass"


@dataclass
class EpisodeResult:
    info: dict
    trace: EpisodeTrace | None = None
    events: list[Event] = field(default_factory=list)


DEFENDER_ARRIVE_SPEED = 0.5
"""m/s: after the kick goalie and interceptor pass through their targets at this speed
instead of stopping there (the motion plan's ``arrive_speed``)."""
_PLAN_CONSTANTS = (
    ROLE_NAMES.index(GOALIE_ROLE),
    ROLE_NAMES.index(INTERCEPTOR),
    KEEP_OUT_OWN,
    DEFENDER_BALL_CLEARANCE,
    DEFENDER_ARRIVE_SPEED,
)


def defenders_start(
    defense: Defense, yellow: np.ndarray, ball: np.ndarray, rng: np.random.Generator
) -> np.ndarray:
    """Defenders where their defense wants them against the setup, a little off
    (public: the Gymnasium environments start their episodes the same way)."""
    blue = np.zeros((6, 3))
    blue[:, 0] = 3.6
    blue[:, 1] = np.linspace(-1.5, 1.5, 6)
    blue[0] = (4.3, 0.0, math.pi)
    for _ in range(2):  # roles depend on where robots are: settle the assignment
        snap = Snapshot(0.0, np.r_[yellow, blue], np.zeros((N_ROBOTS, 3)), ball, np.zeros(3))
        dec = defense.decide(snap, False)
        for i, a in dec.assignments.items():
            blue[i - 6] = a.target
    defense.reset()
    blue[:, :2] += rng.normal(0.0, PLACEMENT_JITTER, size=(6, 2))
    # a legal, collision-free start: outside the 0.5 m circle, apart from every robot
    for _ in range(20):
        moved = False
        d = blue[:, :2] - ball[:2]
        r = np.hypot(d[:, 0], d[:, 1])
        close = r < DEFENDER_BALL_CLEARANCE
        if close.any():
            scale = DEFENDER_BALL_CLEARANCE / np.maximum(r[close], 1e-9)
            blue[close, :2] = ball[:2] + d[close] * scale[:, None]
            moved = True
        everyone = np.r_[yellow[:, :2], blue[:, :2]]
        for i in range(6):
            gap = everyone - blue[i, :2]
            dist = np.hypot(gap[:, 0], gap[:, 1])
            dist[6 + i] = np.inf
            j = int(np.argmin(dist))
            if dist[j] < START_SEPARATION:
                away = -gap[j] / max(dist[j], 1e-9)
                blue[i, :2] += away * (START_SEPARATION - dist[j] + 1e-3)
                moved = True
        if not moved:
            break
    return blue


@kernel
def _defense_rows(
    robots, codes, rows, touch, kicked, bx, by, order, movable, base, legal, separation,
    target, avoid, clear, keep, max_speed, arrive, max_yaw_rate, kick, dribble, consts,
) -> int:  # fmt: skip
    """The defense's frame after its decision, in one compiled call: before the kick the
    rows separated (``separate_defenders``, its kernel ``separate_rows`` on the ball at
    (``bx``, ``by``) and ``separation_constants``: ``order`` to ``separation``), then
    :func:`_start_frame`. Returns the goalie (-1 if none)."""
    if not kicked:
        separate_rows(robots, codes, rows, order, movable, base, bx, by, legal, separation)
    return _start_frame(
        robots, codes, rows, touch, kicked, target, avoid, clear, keep, max_speed, arrive,
        max_yaw_rate, kick, dribble, consts,
    )  # fmt: skip


@kernel
def _start_frame(
    robots, codes, rows, touch, kicked,
    target, avoid, clear, keep, max_speed, arrive, max_yaw_rate, kick, dribble, consts,
) -> int:  # fmt: skip
    """Clear the frame's motion plan and commands, then write the defense's rows into
    the plan; returns the goalie (the lowest such robot; -1 if none). One compiled call
    for what were nine fills and a Python loop over the six roles.

    Every defender keeps out of its own defense area but the goalie; before the kick
    all keep DEFENDER_BALL_CLEARANCE from the ball, after it all but those that may
    touch it avoid it, and goalie and interceptor pass through their targets at
    DEFENDER_ARRIVE_SPEED. ``consts`` are
    _PLAN_CONSTANTS (arguments, not globals: a cached kernel keeps the globals it was
    compiled with)."""
    goalie_code, interceptor_code, keep_own, clearance, arrive_speed = consts
    target[:] = np.nan
    avoid[:] = False
    clear[:] = np.nan
    keep[:] = 0
    max_speed[:] = np.nan
    arrive[:] = 0.0
    max_yaw_rate[:] = np.nan
    kick[:] = 0.0
    dribble[:] = False
    goalie = -1
    for k in range(robots.shape[0]):
        i = robots[k]
        for a in range(3):
            target[i, a] = rows[k, a]
        c = codes[k]
        if c == goalie_code:
            if goalie < 0 or i < goalie:
                goalie = i
        else:
            keep[i] = keep_own
        if not kicked:
            avoid[i] = True
            clear[i] = clearance
        else:
            if not touch[k]:
                avoid[i] = True
            if c == goalie_code or c == interceptor_code:
                arrive[i] = arrive_speed
    return goalie


def defense_frame(
    defense: Defense,
    seen: Snapshot,
    kicked: bool,
    mplan: MotionPlan,
    cmd: Commands,
    field: FieldGeometry = FIELD_2015,
) -> tuple[DefenseDecision, int | None]:
    """The defense's part of one frame, on the world as it sees it (``seen``).

    Assigns the roles (separating the defenders before the kick), clears the frame's
    motion plan and commands and writes the defense's rows into them. Returns the
    decision and the goalie the referee watches (None if there is none). One piece for
    :func:`run_episode` and the Gymnasium environments, whose attack is an agent."""
    decision = defense.decide(seen, kicked)
    order, movable, base, legal, separation = separation_constants(field)
    ball = seen.ball_pos
    g = _defense_rows(
        decision.robots, decision.role_codes, decision.target_rows, decision.touch,
        bool(kicked), float(ball[0]), float(ball[1]), order, movable, base, legal, separation,
        mplan.target, mplan.avoid_ball, mplan.ball_clearance, mplan.keep_out_defense,
        mplan.max_speed, mplan.arrive_speed, mplan.max_yaw_rate,
        cmd.kick_speed, cmd.dribble, _PLAN_CONSTANTS,
    )  # fmt: skip
    return decision, None if g < 0 else g


def _ball_in_goal(ball: np.ndarray, f: FieldGeometry) -> bool:
    return (
        ball[0] > f.half_length + BALL.radius
        and abs(ball[1]) < f.goal_width / 2
        and ball[2] < f.goal_height
    )


def run_episode(
    plan: str | Plan,
    defense: str | Defense,
    ball: tuple[float, float],
    seed: int = 0,
    *,
    plans: list[Plan] | None = None,
    record: bool = False,
    early_stop: bool = True,
    vision_noise: float = 0.0,
    field: FieldGeometry = FIELD_2015,
    sim: Simulator | None = None,
    pass_score: str | PassScore | None = None,
) -> EpisodeResult:
    """Play one free kick and return its JSON result (and the trace if ``record``).

    ``plan`` is a plan id (looked up in ``plans``, by default the package's plan set) or a
    :class:`Plan`; ``defense`` a registered name (:mod:`fkmujoco.game.defenses.registry`)
    or an object implementing :class:`~fkmujoco.game.defenses.protocol.Defense`, which is
    reset first and then called every frame. ``pass_score`` is how the kicker rates its
    passes, a registered name or an object (:mod:`fkmujoco.game.pass_scores`); None or
    "heuristic" is the default, and then ``info`` has no ``pass_scorer`` entry (episodes
    the committed studies played, bit for bit). Any other score draws its episode
    randomness from its own stream of ``seed``, so the episode's own draws (placement,
    latency, aim) are those of the default game."""
    wall0 = time.perf_counter()
    if isinstance(plan, str):
        plan = get_plan(plans if plans is not None else default_plans(), plan)
    elif not isinstance(plan, Plan):
        raise UserError(f"plan {plan!r} is neither a plan id nor a Plan")
    dfn = as_defense(defense)
    try:
        bx, by = float(ball[0]), float(ball[1])
    except (TypeError, ValueError, IndexError) as exc:
        raise UserError(f"ball position {ball!r} is not two numbers") from exc
    problem = free_kick_spot_problem((bx, by), field)
    if problem:
        raise UserError(problem)
    if vision_noise < 0 or not math.isfinite(vision_noise):
        raise UserError(f"vision noise {vision_noise!r} must be a finite number >= 0")
    scorer = as_pass_score(pass_score)
    rng = np.random.default_rng(seed)
    if scorer is not None:
        scorer = scorer.start_episode(np.random.default_rng([int(seed), PASS_SCORE_STREAM]))
    sim = sim or Simulator()
    concrete = plan.for_ball(np.array([bx, by]), field)
    attack = FreeKickAttack(concrete, rng, field, settle_time=SETTLE_TIME, pass_score=scorer)
    dfn.reset()
    ball3 = np.array([bx, by, BALL.radius])
    yellow = attack.initial_pose()
    blue = defenders_start(dfn, yellow, ball3, rng)
    snap = sim.reset(np.r_[yellow, blue], (bx, by))
    latency = int(rng.integers(DEFENSE_LATENCY_FRAMES[0], DEFENSE_LATENCY_FRAMES[1] + 1))
    seen: deque[Snapshot] = deque([snap] * (latency + 1), maxlen=latency + 1)

    motion = MotionController(field=field)
    monitor = RuleMonitor(kicker=0, field=field)
    cmd = Commands()
    mplan = MotionPlan()
    events: list[Event] = []
    frames: list[Frame] = []
    roles: list[dict[int, str]] = []
    last_roles: dict[int, str] = {}
    goal_any_time: float | None = None
    t_start = snap.t
    horizon = RULES.kick_time_limit + RULES.reward_window + SETTLE_TIME
    window_end = RULES.reward_window + CONTROL_DT  # after the kick: the loop's last frame

    # the plan's arrays are filled in place every frame (the motion controller checks
    # them once, see MotionController.drive)
    noisy = vision_noise != 0
    while True:
        if record:
            frames.append((snap.t, snap.robot_pose, snap.robot_vel, snap.ball_pos, snap.ball_vel))
        view = _noisy(snap, rng, vision_noise) if noisy else snap
        seen.append(view)
        # defense: sees the world `latency` frames late
        decision, goalie = defense_frame(dfn, seen[0], monitor.kicked, mplan, cmd, field)
        # attack
        events += attack.update(view, mplan, cmd)
        if record:  # role labels only feed the recording
            labels = decision.labels()
            labels[0] = "kicker"
            if attack.committed is not None:
                labels[attack.committed.robot] = "receiver"
            labels[GOALIE] = "goalie"
            if labels != last_roles:
                last_roles = labels
            roles.append(last_roles)
        motion.drive(view, mplan, cmd)
        snap = sim.step(cmd)
        active = attack.active
        new = monitor.update(snap, goalie, active)
        if new:
            events += new
        kicked = monitor.kicked
        if active and kicked and monitor.blue_hold_frames >= ATTACK_GIVE_UP_FRAMES:
            events += attack.give_up(snap.t)
        done = monitor.done
        if (
            not early_stop
            and goal_any_time is None
            and kicked
            and not (done and monitor.rule_stop and monitor.outcome != "goal")  # stopped
            and _ball_in_goal(snap.ball_pos, field)
        ):
            assert monitor.kick_time is not None
            if snap.t - monitor.kick_time <= RULES.reward_window:
                goal_any_time = snap.t
        if done and early_stop:
            break
        if kicked:
            assert monitor.kick_time is not None
            if snap.t - monitor.kick_time > window_end:
                break
        elif snap.t - t_start > horizon:
            break
    if record:
        frames.append((snap.t, snap.robot_pose, snap.robot_vel, snap.ball_pos, snap.ball_vel))
        roles.append(last_roles)

    res = monitor.result()
    info = {
        "plan": plan.id,
        "defense": dfn.name,
        "ball": [bx, by],
        "seed": int(seed),
        "reward": int(res["reward"] or 0),
        "outcome": res["outcome"] or "timeout",
        "reason": res["reason"],
        "kick_time": res["kick_time"],
        "end_time": float(snap.t),
        "outcome_time": res["outcome_time"],
        "receiver": None if attack.committed is None else attack.committed.robot,
        "pass_point": None
        if attack.committed is None
        else [float(v) for v in attack.committed.point],
        **pass_terms(attack.committed),
        "violations": res["violations"],
        "phase": failed_phase(res["outcome"] or "timeout", attack.received, attack.shot_taken),
        "defense_latency_frames": latency,
        "sim_seconds": float(snap.t - t_start),
        "wall_seconds": time.perf_counter() - wall0,
    }
    if scorer is not None:
        info["pass_scorer"] = scorer.name
    if not early_stop:
        info["reward_full"] = int(goal_any_time is not None)
    trace = None
    if record:
        trace = EpisodeTrace.from_frames(
            frames, roles=roles, events=events, info=info, plan_points=concrete.as_trace_points()
        )
    return EpisodeResult(info, trace, events)


def _noisy(snap: Snapshot, rng: np.random.Generator, sigma: float) -> Snapshot:
    pose = snap.robot_pose.copy()
    pose[:, :2] += rng.normal(0.0, sigma, size=(N_ROBOTS, 2))
    ball = snap.ball_pos.copy()
    ball[:2] += rng.normal(0.0, sigma, size=2)
    return Snapshot(
        snap.t, pose, snap.robot_vel, ball, snap.ball_vel, snap.kicker_ready, snap.ball_contact
    )
