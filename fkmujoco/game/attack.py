"""Our team running one Two-Step Free Kick Plan, frame by frame.

Robots: yellow 0 takes the kick, 1..4 are the plan's receivers (receiver k
of the plan is robot k + 1), 5 keeps our goal. The two steps of the paper:

1. **setup**: receivers stand at their setup points x_i^s while the defense
   settles against them; the kicker waits behind the ball, off it.
2. **run**: receivers run to their targets x_i^f; the kicker hovers behind
   the ball on the line to the currently best pass (re-evaluated at
   ``DECIDE_HZ``) and commits once the receivers have reached their target
   discs (or after ``MAX_RUN``; in place or not after ``MAX_RUN`` +
   ``HOVER_WAIT_MAX``): it passes to the best receiver at the best
   point within the paper's fixed radius of its target
   (:func:`fkmujoco.game.receiver_choice.choose_receiver`, with hysteresis
   ``CHOICE_MARGIN`` toward the receiver it is lined up for). The chosen
   receiver traps the ball and shoots at the widest open interval, or
   redirects it in one touch when ``REDIRECT_MAX_TURN`` allows (which, as it
   stands, the plans never give: see its docstring).

The kicker never touches the ball before it commits (touching it puts it in
play and frees the defenders) and never after its kick (double touch); it
drives onto the ball aimed at the free-kick spot, not at the ball, so it cannot
push the ball the 5 cm that would put it in play early; and it fires only
while every attacker keeps the rule's 0.2 m from the opponent defense area
(:func:`attackers_clear_of_area`).
"""

from __future__ import annotations

import math

import numpy as np

from fkmujoco.constants import CONTROL_HZ, FIELD_2015, ROBOT, RULES, FieldGeometry
from fkmujoco.game.pass_scores import PassScore
from fkmujoco.game.plans import ConcretePlan
from fkmujoco.game.receiver_choice import PassChoice, choose_receiver
from fkmujoco.geometry import (
    defense_area_distance,
    defense_area_params,
    goal_center,
    libm_hypot,
)
from fkmujoco.jit import kernel
from fkmujoco.skills.ball_handling import (
    APPROACH_CLEARANCE,
    APPROACH_GAP,
    HOLD_DISTANCE,
    KickAt,
    Receive,
    Redirect,
    Shoot,
    SkillOrder,
)
from fkmujoco.skills.motion import KEEP_OUT_OPPONENT, MotionPlan
from fkmujoco.state import Commands, Event, Snapshot

KICKER = 0
RECEIVERS = (1, 2, 3, 4)
_RECEIVER_ROWS = slice(RECEIVERS[0], RECEIVERS[-1] + 1)
"""RECEIVERS as a slice of the pose array (a view, where a list index would copy)."""
assert tuple(range(12)[_RECEIVER_ROWS]) == RECEIVERS
GOALIE = 5
_FIELD_ROWS = slice(KICKER, RECEIVERS[-1] + 1)
"""The kicker and the receivers as a slice of the pose array (one row copy, not five)."""
assert tuple(range(12)[_FIELD_ROWS]) == (KICKER, *RECEIVERS)
OWN_GOAL_POSE = (-4.25, 0.0, 0.0)
_OWN_GOAL_ROW = np.array(OWN_GOAL_POSE)
"""OWN_GOAL_POSE as an array: a row written from an array skips the tuple's conversion."""

DECIDE_HZ = 4
"""Pass choice re-evaluated 4 times a second while waiting (a choice costs a few ms;
the choice that counts is recomputed at the moment of commitment)."""
ARRIVED = 0.25
"""m: a receiver this close to its target has made its run."""
MAX_RUN = 3.0
"""s: the kicker commits after this long even if a receiver is still running."""
HOVER_TOLERANCE = (0.06, math.radians(6.0))
"""(m, rad): the kicker is in place behind the ball within these."""
CHOICE_MARGIN = 0.05
"""Score by which another receiver must beat the one the kicker is lined up for before
the choice switches (hysteresis; scores are in [0, 1)). Without it, the best receiver
flipped between two robots whose passes go opposite ways at every re-evaluation: the
kicker's hover pose jumped across the ball and it committed late or never (kicks left
untaken: docs/reports/reproduction.md, "The first study's rule audit")."""
HOVER_WAIT_MAX = 1.0
"""s after MAX_RUN: the kicker commits even if it is not yet in place behind the ball
(the kick skill then drives round the ball onto the pass line itself)."""
REDIRECT_MAX_TURN = math.radians(45.0)
"""rad: one-touch redirect when, seen from the receive point, the kicker is within this
angle of the goal (the angle between the pass's reversed direction and the shot's);
otherwise the receiver traps and shoots. Note what this is: the ball itself would turn
by 180 deg minus it, 135 deg or more, and the plans' receivers stand ahead of the
kicker, so in the study no pass is redirected. Choosing the redirect by the ball's own
turn (<= 45 deg, what the Redirect skill can do) was measured on 51 seeded kicks
(random plan, spot and defense): 14 goals against 19 for receive-and-shoot, the
one-touch shots going at the goal centre into nearby markers. Kept as it is until the
redirect aims at the open part of the goal (docs/game.md)."""
PASS_AIM_NOISE = math.radians(1.0)
"""rad (1 sigma): the pass point is jittered sideways by this much as seen from the ball
(aiming, vision and kicker tolerance), from the episode's seeded generator."""

KICK_AREA_SLACK = 0.03
"""m beyond the rule's 0.2 m (robot body to the opponent defense area) that every
attacker must have before the kicker may fire, now and KICK_LOOKAHEAD ahead: a receiver
sliding along the area's keep-out line round a defender dips a few cm into it."""
KICK_LOOKAHEAD = 0.1
"""s: the kick is seen by the referee a frame or two after the order; positions are
extrapolated this far at the robots' current velocity."""


@kernel
def _clear_of_area(
    pose: np.ndarray,
    vel: np.ndarray,
    n: int,
    need: float,
    lookahead: float,
    half_length: float,
    circles: bool,
    radius: float,
    stretch: float,
    width: float,
    depth: float,
) -> bool:
    """:func:`attackers_clear_of_area` for robots ``0 <= r < n`` in one compiled call, where
    the Python loop made twelve: the same distance function, and ``q`` is the 2-vector
    ``p + v * lookahead`` element by element (a product, then a sum: no fused multiply-add
    without fastmath)."""
    for r in range(n):
        px, py = pose[r, 0], pose[r, 1]
        # min(d(p), d(q)) < need, asking for d(q) only when d(p) does not decide it
        d = defense_area_distance(px, py, 1, half_length, circles, radius, stretch, width, depth)
        if d < need:
            return False
        qx = px + vel[r, 0] * lookahead
        qy = py + vel[r, 1] * lookahead
        d = defense_area_distance(qx, qy, 1, half_length, circles, radius, stretch, width, depth)
        if d < need:
            return False
    return True


@kernel
def _face_ball(
    target: np.ndarray, points: np.ndarray, first: int, skip: int, bx: float, by: float
) -> None:
    """Rows ``first + k`` (but ``skip``) of ``target`` to ``points[k]``, facing the ball
    at (bx, by): one compiled call for the receivers' rows each frame (libm's atan2, as
    Python's ``math.atan2`` on finite numbers)."""
    for k in range(points.shape[0]):
        r = first + k
        if r != skip:
            x, y = points[k, 0], points[k, 1]
            target[r, 0] = x
            target[r, 1] = y
            target[r, 2] = math.atan2(by - y, bx - x)


@kernel
def _yellow_rows(
    target: np.ndarray,
    keep_out: np.ndarray,
    avoid: np.ndarray,
    points: np.ndarray,
    skip: int,
    bx: float,
    by: float,
    goalie_row: np.ndarray,
    keep_code: int,
) -> None:
    """The attack's part of every frame's plan in one compiled call: the six yellow rows
    keep ``keep_code`` (KEEP_OUT_OPPONENT) and avoid the ball, the goalie (row 5) goes to
    ``goalie_row``, and the receivers (rows 1..4, but ``skip``) to ``points`` facing the
    ball (:func:`_face_ball`; none when ``points`` is empty)."""
    for r in range(6):
        keep_out[r] = keep_code
        avoid[r] = True
    for a in range(3):
        target[5, a] = goalie_row[a]
    if points.shape[0]:
        _face_ball(target, points, 1, skip, bx, by)


@kernel
def _all_within(pose: np.ndarray, first: int, points: np.ndarray, radius: float) -> bool:
    """Whether every robot ``first + k`` is within ``radius`` of ``points[k]`` (centre to
    point; libm hypot, as numpy's)."""
    for k in range(points.shape[0]):
        r = first + k
        if not math.hypot(pose[r, 0] - points[k, 0], pose[r, 1] - points[k, 1]) < radius:
            return False
    return True


def attackers_clear_of_area(snap: Snapshot, field: FieldGeometry = FIELD_2015) -> bool:
    """Whether every yellow robot keeps the rule's distance from the opponent defense area,
    with KICK_AREA_SLACK, now and KICK_LOOKAHEAD ahead (the kick may fire)."""
    need = RULES.attacker_defense_area_margin + ROBOT.radius + KICK_AREA_SLACK
    pose = np.asarray(snap.robot_pose, dtype=float)
    vel = np.asarray(snap.robot_vel, dtype=float)
    return _clear_of_area(pose, vel, 6, need, KICK_LOOKAHEAD, *defense_area_params(field))


_HOLD_KICKER = SkillOrder(target=np.full(3, np.nan), avoid_ball=True)
"""The kicker's order once it has passed: stay where it is, clear of the ball (the
options of this one order, written with each frame's pose as the target)."""


_NO_POINTS = np.empty((0, 2))
"""No receiver points: the yellow rows of a frame in which nobody runs (the attack gave up)."""

_NO_CHOICE = object()
"""FreeKickAttack's hover cache before the first pass choice (None is a choice: no pass)."""


def _unit(v: np.ndarray) -> np.ndarray:
    n = float(np.hypot(v[0], v[1]))
    return v / n if n > 1e-9 else np.array([1.0, 0.0])


class FreeKickAttack:
    """Issues every yellow robot's orders; the episode calls :meth:`update` each frame."""

    def __init__(
        self,
        plan: ConcretePlan,
        rng: np.random.Generator,
        field: FieldGeometry = FIELD_2015,
        settle_time: float = 0.5,
        pass_score: PassScore | None = None,
    ):
        """``pass_score``: how the kicker rates its candidate passes, already started
        for the episode (:mod:`fkmujoco.game.pass_scores`); None is the default
        heuristic."""
        self.plan = plan
        self.pass_score = pass_score
        self.rng = rng
        self.field = field
        self.settle_time = settle_time
        self.phase = "setup"
        self.choice: PassChoice | None = None
        self.committed: PassChoice | None = None
        self.kick: KickAt | None = None
        self.receive: Receive | Redirect | None = None
        self.shoot: Shoot | None = None
        self.kicked_at: float | None = None
        self._frame = 0
        self._run_start: float | None = None
        self._events: list[Event] = []
        self._gave_up = False
        self._kicker_start: np.ndarray | None = None  # initial_pose()[KICKER], computed once
        # the plan's points as float arrays, for the compiled calls every frame
        self._setups = np.ascontiguousarray(plan.setups, dtype=float)
        self._targets = np.ascontiguousarray(plan.targets, dtype=float)
        assert self._setups.shape == self._targets.shape == (len(RECEIVERS), 2)
        # the kicker's hover pose only changes with the pass choice: computed once per choice
        self._hover_for: object = _NO_CHOICE
        self._hover_row = np.zeros(3)

    @property
    def active(self) -> bool:
        """Still playing the ball: the shot (or the one-touch redirect) is not yet taken."""
        return self.phase != "done"

    @property
    def received(self) -> bool:
        """The chosen receiver has trapped the pass (a shot may follow)."""
        return self.shoot is not None

    @property
    def shot_taken(self) -> bool:
        """The receiver has kicked at the goal: a shot after the trap, or a redirect."""
        if self.shoot is not None:
            return self.shoot.status == "kicked"
        return self.receive is not None and self.receive.status == "kicked"

    def give_up(self, t: float) -> list[Event]:
        """The defense has won the ball: the free-kick play is over (see
        :data:`fkmujoco.game.rules.ATTACK_GIVE_UP_FRAMES`). Returns its event."""
        if self.phase == "done":
            return []
        self.phase, self._gave_up = "done", True
        return [Event(t, "attack_over", "blue has won the ball; the free kick is over")]

    # ------------------------------------------------------------------ poses
    def initial_pose(self) -> np.ndarray:
        """Yellow placement at the referee's command: receivers at their setup
        points, the kicker behind the ball looking at the goal, the goalie home."""
        ball = self.plan.ball
        pose = np.zeros((6, 3))
        aim = _unit(goal_center(self.field) - ball)
        back = ball - (HOLD_DISTANCE + APPROACH_GAP + 0.1) * aim
        pose[KICKER] = (back[0], back[1], math.atan2(aim[1], aim[0]))
        for k, r in enumerate(RECEIVERS):
            sx, sy = self.plan.setups[k]
            pose[r] = (sx, sy, math.atan2(ball[1] - sy, ball[0] - sx))
        pose[GOALIE] = OWN_GOAL_POSE
        return pose

    def _hover(self, point: np.ndarray) -> np.ndarray:
        """Kicker pose behind the ball toward ``point``."""
        ball = self.plan.ball
        aim = _unit(point - ball)
        p = ball - (HOLD_DISTANCE + APPROACH_GAP) * aim
        return np.array([p[0], p[1], math.atan2(aim[1], aim[0])])

    # ----------------------------------------------------------------- update
    def update(self, snap: Snapshot, plan: MotionPlan, cmd: Commands) -> list[Event]:
        """Fill the yellow rows of the frame's motion plan and commands."""
        self._events = []
        self._frame += 1
        t = snap.t
        # every yellow row's keep-out and ball avoidance, the goalie home, the receivers
        # on their points (setup, then target) facing the ball: one compiled call
        phase = self.phase
        if phase == "setup":
            points, skip = self._setups, -1
        elif phase == "run":
            points, skip = self._targets, -1
        elif self._gave_up:
            points, skip = _NO_POINTS, -1
        else:  # the receiver's own order writes its row
            points, skip = self._targets, self.committed.robot
        b = snap.ball_pos.tolist()
        _yellow_rows(
            plan.target, plan.keep_out_defense, plan.avoid_ball, points, skip, b[0], b[1],
            _OWN_GOAL_ROW, KEEP_OUT_OPPONENT,
        )  # fmt: skip
        if self.phase == "setup":
            self._setup(snap, plan)
            if t >= self.settle_time:
                self.phase, self._run_start = "run", t
                self._event(t, "setup_reached", "receivers at their setup points; run")
        elif self.phase == "run":
            self._run(snap, plan, cmd)
        elif self._gave_up:  # stand where they are, clear of the ball
            plan.target[_FIELD_ROWS] = snap.robot_pose[_FIELD_ROWS]
        else:
            self._play(snap, plan, cmd)
        return self._events

    def _event(self, t: float, kind: str, text: str, robot: int | None = None) -> None:
        self._events.append(Event(t, kind, text, robot))

    def _setup(self, snap: Snapshot, plan: MotionPlan) -> None:
        # the receivers are on their setup points already (update)
        if self._kicker_start is None:
            self._kicker_start = self.initial_pose()[KICKER]
        plan.target[KICKER] = self._kicker_start
        plan.ball_clearance[KICKER] = APPROACH_CLEARANCE

    def _run(self, snap: Snapshot, plan: MotionPlan, cmd: Commands) -> None:
        t = snap.t
        if self.choice is None or self._frame % (CONTROL_HZ // DECIDE_HZ) == 0:
            self.choice = self._choose(snap)
        if self.choice is not self._hover_for:
            aim = self.choice.point if self.choice is not None else goal_center(self.field)
            self._hover_row = self._hover(aim)
            self._hover_for = self.choice
        plan.target[KICKER] = self._hover_row
        plan.ball_clearance[KICKER] = APPROACH_CLEARANCE
        kx, ky, kyaw = snap.robot_pose[KICKER].tolist()
        hx, hy, hyaw = self._hover_row.tolist()
        in_place = (
            libm_hypot(kx - hx, ky - hy) < HOVER_TOLERANCE[0]
            and abs((kyaw - hyaw + math.pi) % (2 * math.pi) - math.pi) < HOVER_TOLERANCE[1]
        )
        assert self._run_start is not None
        running = t - self._run_start
        # whether the receivers have arrived is only asked when it decides
        ready = in_place and (running > MAX_RUN or self._receivers_arrived(snap))
        if self.choice is not None and (ready or running > MAX_RUN + HOVER_WAIT_MAX):
            self._commit(snap)
            self._play(snap, plan, cmd)

    def _receivers_arrived(self, snap: Snapshot) -> bool:
        """Every receiver within ARRIVED of its target."""
        return _all_within(snap.robot_pose, RECEIVERS[0], self._targets, ARRIVED)

    def _choose(self, snap: Snapshot) -> PassChoice | None:
        """The best pass now, sticking with the receiver lined up for (CHOICE_MARGIN)."""
        prefer = None if self.choice is None else self.choice.robot
        return choose_receiver(
            snap, RECEIVERS, self.plan.targets, field=self.field,
            prefer=prefer, margin=CHOICE_MARGIN, pass_score=self.pass_score,
        )  # fmt: skip

    def _commit(self, snap: Snapshot) -> None:
        choice = self._choose(snap)
        if choice is None:
            choice = self.choice
        assert choice is not None
        ball = self.plan.ball
        d = choice.point - ball
        dist = float(np.hypot(*d))
        side = np.array([-d[1], d[0]]) / max(dist, 1e-9)
        point = choice.point + side * dist * math.tan(self.rng.normal(0.0, PASS_AIM_NOISE))
        self.committed = choice
        self.kick = KickAt(KICKER, point, choice.pass_speed, anchor=ball)
        shot_aim = goal_center(self.field)
        incoming = _unit(ball - point)
        out = _unit(shot_aim - point)
        turn = math.acos(float(np.clip(incoming @ out, -1.0, 1.0)))
        if turn <= REDIRECT_MAX_TURN:
            self.receive = Redirect(choice.robot, shot_aim, wait_point=point)
        else:
            self.receive = Receive(choice.robot, wait_point=point)
        self.phase = "pass"
        how = "redirect" if isinstance(self.receive, Redirect) else "receive and shoot"
        self._event(
            snap.t,
            "pass_planned",
            f"pass to yellow {choice.robot} at ({point[0]:.2f}, {point[1]:.2f}), "
            f"{choice.pass_speed:.1f} m/s, score {choice.score:.2f}, {how}",
            choice.robot,
        )

    def _play(self, snap: Snapshot, plan: MotionPlan, cmd: Commands) -> None:
        assert self.committed is not None and self.kick is not None and self.receive is not None
        t = snap.t
        rec = self.committed.robot  # the other receivers are on their targets (update)
        # kicker
        if not self.kick.done:
            self.kick.hold_fire = not attackers_clear_of_area(snap, self.field)
            order = self.kick.update(snap)
            order.apply(KICKER, plan, cmd)
            if self.kick.done and self.kick.status == "kicked":
                self.kicked_at = t
                self._event(t, "pass", f"yellow {KICKER} passes to yellow {rec}", KICKER)
        else:
            _HOLD_KICKER.apply_target(KICKER, snap.robot_pose[KICKER], plan, cmd)
        # receiver, then shooter
        if self.shoot is not None:
            order = self.shoot.update(snap)
            order.apply(rec, plan, cmd)
            if self.shoot.done and self.phase != "done":
                self.phase = "done"
                if self.shoot.status == "kicked":
                    self._event(t, "shot", f"yellow {rec} shoots", rec)
            return
        was = self.receive.status
        order = self.receive.update(snap)
        order.apply(rec, plan, cmd)
        if self.receive.status != was and self.receive.done:
            if self.receive.status == "received":
                self._event(t, "receive", f"yellow {rec} receives the pass", rec)
                self.shoot = Shoot(rec)
            elif self.receive.status == "kicked":
                self._event(t, "shot", f"yellow {rec} redirects at the goal", rec)
                self.phase = "done"
            else:
                self._event(t, "receive_failed", f"yellow {rec} misses the pass", rec)
                self.phase = "done"
