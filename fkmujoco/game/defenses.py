"""The paper's three defenses (Time, Angle, Combined) and a goalie-only one.

Rules, re-applied every frame (60 Hz) to the blue team guarding x = +4.5:

1. **Goalie**: the blue robot closest to its goal centre.
2. **Interceptor**: of the others, the one closest to the ball. Before the
   kick it waits on the ball -> goal line just outside the 0.5 m distance;
   after the kick it drives to the earliest reachable point of the ball's
   predicted path and may touch the ball.
3. **Blockers** ("one or two, as needed"): the first remaining robot always
   blocks the widest open goal interval seen from the free-kick spot x^b,
   given the goalie; a second one blocks too if the widest interval still
   open after the first is wider than ``SECOND_BLOCKER_ANGLE``. The
   interceptor's shadow is not counted (it leaves at the kick), but blockers
   keep clear of its waiting spot. Blocking is from x^b (the paper's
   wording), which makes the blockers' targets constant for the episode.
4. **Markers**: the rest mark the most threatening opponents, goal-side
   (:func:`fkmujoco.skills.defend.marker_target`). The kicker (the yellow
   robot at the ball, latched at the kick) is never marked. Threat ranking:

   * Time: pass from the ball at ``PASS_SPEED`` plus shot at ``SHOT_SPEED``
     to the goal centre, both with the two-phase ball model of fresh kicks;
     shorter first.
   * Angle: widest open goal angle from the opponent given the goalie,
     interceptor and blockers (markers are left out so that marking an
     opponent does not make it look harmless next frame); wider first.
   * Combined: opponents with an open angle wider than ``PHI_MAX`` come
     first, ranked by Time; the others follow, ranked by Angle.

Stability: a robot keeps its role while it is no more than
``ROLE_HYSTERESIS`` worse than the best candidate, marked opponents keep
their rank unless beaten by ``THREAT_TIME_HYSTERESIS`` /
``THREAT_ANGLE_HYSTERESIS``, markers keep their opponent unless a
re-pairing saves more than ``ROLE_HYSTERESIS`` of travel, and the second
blocker leaves only when the gap falls below half its threshold. The memory
resets when time goes backwards (a new episode) or on :meth:`Defense.reset`.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field

import numpy as np

from fkmujoco.constants import (
    FIELD_2015,
    N_ROBOTS,
    ROBOT,
    ROBOTS_PER_TEAM,
    RULES,
    FieldGeometry,
    Rules,
)
from fkmujoco.errors import UserError
from fkmujoco.geometry import goal_center, open_goal_angle
from fkmujoco.skills import defend
from fkmujoco.skills.ball_model import DEFAULT_BALL_MODEL, BallModel
from fkmujoco.state import Snapshot

PASS_SPEED = 5.0
"""m/s, the paper's pass speed for the Time threat."""
SHOT_SPEED = RULES.max_ball_speed
"""m/s, the paper's 'maximum legal shot speed' (8 m/s in 2015)."""
PHI_MAX = math.radians(10.0)
"""Combined threshold. A 10 deg gap is ~0.35 m of goal mouth at a typical 2 m shot: over
three times what the goalie covers (reach 0.11 m + ~0.1 m of travel) in the 0.25 s of an
8 m/s shot, so above it every opponent can score and the quickest one matters most."""
SECOND_BLOCKER_ANGLE = math.radians(5.0)
"""A second blocker is needed if the goalie and the first blocker leave a gap wider than this
from x^b: 5 deg is ~0.2 m at 2.5 m, about four ball diameters. On the 32-spot study grid this
gives two blockers for central spots (x >= 1.5, y <= 1.5) and one elsewhere."""
ROLE_HYSTERESIS = 0.3
"""m: an incumbent keeps its role unless another robot is this much closer (1/100 s of
flicker costs more than 0.3 m of worse coverage)."""
THREAT_TIME_HYSTERESIS = 0.1
"""s: a newly ranked opponent must be this much quicker than a marked one to overtake it."""
THREAT_ANGLE_HYSTERESIS = math.radians(1.0)
"""rad: same for the open angle."""
KICKER_RADIUS = 0.5
"""m: the yellow robot closest to the ball within this distance is the kicker."""
FORMATION_SPOTS = 5

GOALIE, INTERCEPTOR, BLOCKER, MARKER, IDLE = "goalie", "interceptor", "blocker", "marker", "idle"
BLUE = tuple(range(ROBOTS_PER_TEAM, N_ROBOTS))
YELLOW = tuple(range(ROBOTS_PER_TEAM))


@dataclass
class RoleAssignment:
    """One blue robot's job this frame. Indices are global (yellow 0..5, blue 6..11)."""

    robot: int
    role: str
    target: np.ndarray
    """(x, y, yaw) to drive to."""
    threat_rank: int | None = None
    """1 = the most threatening opponent (markers only)."""
    marked: int | None = None
    """Index of the marked yellow robot (markers only)."""
    may_touch_ball: bool = False
    """Only the interceptor and the goalie after the kick."""

    @property
    def label(self) -> str:
        return f"{MARKER}#{self.threat_rank}" if self.role == MARKER else self.role


@dataclass
class DefenseDecision:
    assignments: dict[int, RoleAssignment]
    threats: list[int] = field(default_factory=list)
    """Yellow robots ranked most threatening first (kicker excluded)."""
    threat_time: dict[int, float] = field(default_factory=dict)
    threat_angle: dict[int, float] = field(default_factory=dict)
    kicker: int | None = None

    def labels(self) -> dict[int, str]:
        """Robot -> role label, as EpisodeTrace.roles stores them ("marker#2")."""
        return {i: a.label for i, a in self.assignments.items()}

    def targets(self) -> dict[int, np.ndarray]:
        return {i: a.target for i, a in self.assignments.items()}

    def with_role(self, role: str) -> list[int]:
        return sorted(i for i, a in self.assignments.items() if a.role == role)


# ----------------------------------------------------------------------
# threat measures
# ----------------------------------------------------------------------
def threat_time(
    opponent_xy: np.ndarray,
    ball_xy: np.ndarray,
    field: FieldGeometry = FIELD_2015,
    model: BallModel = DEFAULT_BALL_MODEL,
) -> float:
    """Pass time from the ball at PASS_SPEED + shot time at SHOT_SPEED (s)."""
    o = np.asarray(opponent_xy, dtype=float)[:2]
    d_pass = float(np.hypot(*(o - np.asarray(ball_xy, dtype=float)[:2])))
    d_shot = float(np.hypot(*(goal_center(field) - o)))
    return model.time_to_distance(d_pass, PASS_SPEED) + model.time_to_distance(d_shot, SHOT_SPEED)


def threat_angle(
    opponent_xy: np.ndarray, defenders_xy: np.ndarray, field: FieldGeometry = FIELD_2015
) -> float:
    """Widest open goal angle (rad) from the opponent, defenders as obstacles."""
    return open_goal_angle(opponent_xy, defenders_xy, ROBOT.radius, field)


def rank_threats(
    measure: str,
    times: dict[int, float],
    angles: dict[int, float],
    incumbents: Iterable[int] = (),
    phi_max: float = PHI_MAX,
) -> list[int]:
    """Opponents ordered most threatening first under ``measure``.

    Incumbents (opponents marked last frame) get the hysteresis bonus.
    Ties break by robot index so the order is deterministic.
    """
    inc = set(incumbents)

    def t(i: int) -> float:
        return times[i] - (THREAT_TIME_HYSTERESIS if i in inc else 0.0)

    def a(i: int) -> float:
        return angles[i] + (THREAT_ANGLE_HYSTERESIS if i in inc else 0.0)

    ids = sorted(times)
    if measure == "time":
        return sorted(ids, key=lambda i: (t(i), i))
    if measure == "angle":
        return sorted(ids, key=lambda i: (-a(i), i))
    if measure == "combined":
        wide = sorted((i for i in ids if a(i) > phi_max), key=lambda i: (t(i), i))
        narrow = sorted((i for i in ids if a(i) <= phi_max), key=lambda i: (-a(i), i))
        return wide + narrow
    raise ValueError(f"unknown threat measure {measure!r}")


# ----------------------------------------------------------------------
# the defense
# ----------------------------------------------------------------------
DEFENSE_NAMES = ("time", "angle", "combined", "none")


class Defense:
    """A defense team's decision logic, with memory for stable roles.

    ``measure`` is "time", "angle", "combined" or None (goalie only, the
    others stand in a far formation).
    """

    def __init__(
        self,
        name: str,
        measure: str | None,
        field: FieldGeometry = FIELD_2015,
        rules: Rules = RULES,
        model: BallModel = DEFAULT_BALL_MODEL,
        phi_max: float = PHI_MAX,
    ) -> None:
        self.name = name
        self.measure = measure
        self.field = field
        self.rules = rules
        self.model = model
        self.phi_max = phi_max
        self.reset()

    def reset(self) -> None:
        """Forget roles: call between episodes (also automatic when t goes back)."""
        self._last_t: float | None = None
        self._roles: dict[int, str] = {}
        self._marks: dict[int, int] = {}  # blue robot -> yellow robot
        self._n_blockers = 1
        self._spot: np.ndarray | None = None
        self._kicker: int | None = None

    # -- helpers -----------------------------------------------------------
    def _prev(self, role: str) -> list[int]:
        return [i for i, r in self._roles.items() if r == role]

    def _sticky(self, role: str, candidates: list[int], cost: Callable[[int], float]) -> int:
        best = min(candidates, key=lambda i: (cost(i), i))
        for i in self._prev(role):
            if i in candidates and cost(i) <= cost(best) + ROLE_HYSTERESIS:
                return i
        return best

    def _find_kicker(self, snap: Snapshot) -> int | None:
        d = np.hypot(*(snap.robot_pose[list(YELLOW), :2] - snap.ball_xy).T)
        i = int(np.argmin(d))
        if d[i] > KICKER_RADIUS:
            return None
        if self._kicker is not None and d[self._kicker] <= d[i] + ROLE_HYSTERESIS:
            return self._kicker
        return YELLOW[i]

    # -- main --------------------------------------------------------------
    def assign(self, snapshot: Snapshot, kicked: bool) -> DefenseDecision:
        """Roles and target poses for all six blue robots this frame."""
        snap = snapshot
        if self._last_t is not None and snap.t < self._last_t:
            self.reset()
        self._last_t = snap.t
        f, side = self.field, 1
        pose, vel = snap.robot_pose, snap.robot_vel
        ball = np.asarray(snap.ball_xy, dtype=float)
        ball_vel = np.asarray(snap.ball_vel, dtype=float)[:2]
        if not kicked or self._spot is None:
            self._spot = ball.copy()
        if not kicked:
            self._kicker = self._find_kicker(snap)
        spot = self._spot
        out: dict[int, RoleAssignment] = {}
        free = list(BLUE)

        # 1. goalie
        gc = goal_center(f, side)
        g = self._sticky(GOALIE, free, lambda i: float(np.hypot(*(pose[i, :2] - gc))))
        free.remove(g)
        out[g] = RoleAssignment(
            g,
            GOALIE,
            defend.goalie_target(ball, ball_vel, pose[g, :2], vel[g, :2], f, side, self.model),
            may_touch_ball=kicked,
        )

        if self.measure is None:
            for k, i in enumerate(free):
                out[i] = RoleAssignment(i, IDLE, defend.formation_target(k, ball, f, side))
            return self._finish(out, [], {}, {})

        # 2. interceptor
        it = self._sticky(INTERCEPTOR, free, lambda i: float(np.hypot(*(pose[i, :2] - ball))))
        free.remove(it)
        out[it] = RoleAssignment(
            it,
            INTERCEPTOR,
            defend.interceptor_target(
                pose[it, :2], vel[it, :2], ball, ball_vel, kicked, f, side, self.rules, self.model
            ),
            may_touch_ball=kicked,
        )

        # 3. blockers, from the free-kick spot (constant through the episode)
        obstacles = [defend.goalie_target(spot, np.zeros(2), gc, None, f, side, self.model)[:2]]
        avoid = obstacles + [defend.interceptor_wait_target(spot, f, side, self.rules)[:2]]
        prev_n = self._n_blockers
        n_blockers = 0
        while free and n_blockers < 2:
            target, gap = defend.blocker_target(
                spot, np.array(obstacles), False, np.array(avoid), field=f, side=side
            )
            if n_blockers == 1:
                need = SECOND_BLOCKER_ANGLE * (0.5 if prev_n >= 2 else 1.0)
                if gap <= need:
                    break
            target = self._legal_after_kick(target, ball, kicked)
            b = self._sticky(BLOCKER, free, lambda i, tg=target: _dist(pose[i], tg))
            free.remove(b)
            out[b] = RoleAssignment(b, BLOCKER, target)
            obstacles.append(target[:2])
            avoid.append(target[:2])
            n_blockers += 1
        self._n_blockers = max(n_blockers, 1)

        # 4. markers
        opponents = [i for i in YELLOW if i != self._kicker]
        seen_by = np.array([pose[i, :2] for i in out])
        times = {i: threat_time(pose[i, :2], ball, f, self.model) for i in opponents}
        angles = {i: threat_angle(pose[i, :2], seen_by, f) for i in opponents}
        ranking = rank_threats(self.measure, times, angles, set(self._marks.values()), self.phi_max)
        rank_of = {o: k + 1 for k, o in enumerate(ranking)}
        marked = ranking[: len(free)]
        pairs = self._pair_markers(free, marked, pose, ball, kicked)
        for i, o in pairs.items():
            out[i] = RoleAssignment(
                i,
                MARKER,
                defend.marker_target(pose[o, :2], ball, kicked, field=f, side=side),
                threat_rank=rank_of[o],
                marked=o,
            )
        for i in free:
            if i not in pairs:  # nobody left to mark: block what is left
                target, _ = defend.blocker_target(
                    spot, np.array(obstacles), False, np.array(avoid), field=f
                )
                target = self._legal_after_kick(target, ball, kicked)
                out[i] = RoleAssignment(i, BLOCKER, target)
                obstacles.append(target[:2])
                avoid.append(target[:2])
        return self._finish(out, ranking, times, angles)

    def _legal_after_kick(self, target: np.ndarray, ball: np.ndarray, kicked: bool) -> np.ndarray:
        """Blocker targets are computed from x^b; keep them clear of the live ball too."""
        p = defend.legalize(target[:2], ball, kicked, False, self.field, 1, self.rules)
        return np.array([p[0], p[1], target[2]])

    def _pair_markers(
        self,
        markers: list[int],
        opponents: list[int],
        pose: np.ndarray,
        ball: np.ndarray,
        kicked: bool,
    ) -> dict[int, int]:
        """Marker -> opponent pairing of least travel, incumbents favoured."""
        if not markers or not opponents:
            return {}
        targets = {
            o: defend.marker_target(pose[o, :2], ball, kicked, field=self.field) for o in opponents
        }
        best: tuple[float, tuple[int, ...]] | None = None
        k = min(len(markers), len(opponents))
        for chosen in itertools.permutations(markers, k):
            cost = 0.0
            for m, o in zip(chosen, opponents[:k], strict=True):
                cost += _dist(pose[m], targets[o])
                if self._marks.get(m) == o:
                    cost -= ROLE_HYSTERESIS
            if best is None or cost < best[0] - 1e-9:
                best = (cost, chosen)
        assert best is not None
        return dict(zip(best[1], opponents[:k], strict=True))

    def _finish(
        self,
        out: dict[int, RoleAssignment],
        ranking: list[int],
        times: dict[int, float],
        angles: dict[int, float],
    ) -> DefenseDecision:
        self._roles = {i: a.role for i, a in out.items()}
        self._marks = {i: a.marked for i, a in out.items() if a.marked is not None}
        return DefenseDecision(
            dict(sorted(out.items())), ranking, times, angles, kicker=self._kicker
        )


def _dist(p: np.ndarray, q: np.ndarray) -> float:
    return float(math.hypot(float(p[0]) - float(q[0]), float(p[1]) - float(q[1])))


def make_defense(
    name: str,
    field: FieldGeometry = FIELD_2015,
    rules: Rules = RULES,
    model: BallModel = DEFAULT_BALL_MODEL,
    phi_max: float = PHI_MAX,
) -> Defense:
    """Defense by name: "time", "angle", "combined" or "none" (goalie only)."""
    key = str(name).strip().lower()
    if key not in DEFENSE_NAMES:
        raise UserError(f"unknown defense {name!r} (choose from {', '.join(DEFENSE_NAMES)})")
    measure = None if key == "none" else key
    return Defense(key, measure, field, rules, model, phi_max)
