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

import math
from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np
from numba import njit

from fkmujoco.constants import (
    BALL,
    FIELD_2015,
    N_ROBOTS,
    ROBOT,
    ROBOTS_PER_TEAM,
    RULES,
    FieldGeometry,
    Rules,
)
from fkmujoco.errors import UserError
from fkmujoco.geometry import _widest_angle, goal_center, open_goal_angle
from fkmujoco.skills import defend
from fkmujoco.skills.ball_model import DEFAULT_BALL_MODEL, BallModel, time_to_distance_at
from fkmujoco.skills.defend import MARK_DISTANCE, SEPARATED_ROLES, _marker_target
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


@dataclass(slots=True)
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


class DefenseDecision:
    """The six roles of one frame, and the threat ranking behind the marking.

    Held as rows, one per robot in role order (goalie, interceptor, blockers, markers):
    ``robots``, ``role_codes`` (see ``ROLE_NAMES``), ``target_rows`` (n, 3) x, y, yaw,
    ``touch`` (may touch the ball), ``ranks`` and ``marks`` (markers' threat rank and
    marked yellow robot, else -1). The episode copies the rows into its motion plan in
    one compiled call; ``assignments`` (one :class:`RoleAssignment` per robot, in robot
    order, each target a view of its row) is built when first read, as are ``threats``,
    ``threat_time`` and ``threat_angle`` (from the compiled core's arrays): the episode
    reads the rows alone."""

    __slots__ = (
        "robots", "role_codes", "target_rows", "touch", "ranks", "marks", "kicker",
        "_assignments", "_threats", "_time", "_angle", "_arrays",
    )  # fmt: skip

    def __init__(
        self,
        assignments: dict[int, RoleAssignment],
        threats: list[int] | None = None,
        threat_time: dict[int, float] | None = None,
        threat_angle: dict[int, float] | None = None,
        kicker: int | None = None,
    ) -> None:
        """A decision from role assignments (the rows copy their targets)."""
        a = list(assignments.values())
        self._set(
            np.array(list(assignments), dtype=np.int64),
            np.array([_ROLE_CODES[x.role] for x in a], dtype=np.int64),
            np.array([np.asarray(x.target, dtype=float)[:3] for x in a]).reshape(-1, 3),
            np.array([x.may_touch_ball for x in a], dtype=bool),
            np.array([-1 if x.threat_rank is None else x.threat_rank for x in a], np.int64),
            np.array([-1 if x.marked is None else x.marked for x in a], dtype=np.int64),
            kicker,
            None,
        )
        self._threats = [] if threats is None else threats
        self._time = {} if threat_time is None else threat_time
        self._angle = {} if threat_angle is None else threat_angle

    @classmethod
    def of_rows(
        cls,
        robots: np.ndarray,
        role_codes: np.ndarray,
        target_rows: np.ndarray,
        touch: np.ndarray,
        ranks: np.ndarray,
        marks: np.ndarray,
        kicker: int | None,
        arrays: tuple | None = None,
    ) -> DefenseDecision:
        """The decision as :meth:`Defense.assign` builds it; ``arrays`` (opponents,
        ranking positions, times, angles) stand in for the three threat containers."""
        d = cls.__new__(cls)
        d._set(robots, role_codes, target_rows, touch, ranks, marks, kicker, arrays)
        d._threats, d._time, d._angle = [], {}, {}
        return d

    def _set(self, robots, role_codes, target_rows, touch, ranks, marks, kicker, arrays):
        self.robots = robots
        self.role_codes = role_codes
        self.target_rows = target_rows
        self.touch = touch
        self.ranks = ranks
        self.marks = marks
        self.kicker = kicker
        self._arrays = arrays
        self._assignments: dict[int, RoleAssignment] | None = None

    @property
    def assignments(self) -> dict[int, RoleAssignment]:
        """Robot -> its role, in robot order (targets are views of ``target_rows``)."""
        if self._assignments is None:
            names, rows = ROLE_NAMES, self.target_rows
            out = {}
            for i, k in sorted(zip(self.robots.tolist(), range(len(self.robots)), strict=True)):
                rank, mark = int(self.ranks[k]), int(self.marks[k])
                out[i] = RoleAssignment(
                    i, names[int(self.role_codes[k])], rows[k],
                    threat_rank=None if rank < 0 else rank,
                    marked=None if mark < 0 else mark,
                    may_touch_ball=bool(self.touch[k]),
                )  # fmt: skip
            self._assignments = out
        return self._assignments

    def _unpack(self) -> None:
        if self._arrays is not None:
            opponents, order, times, angles = self._arrays
            self._threats = [opponents[j] for j in order.tolist()]
            self._time = dict(zip(opponents, times.tolist(), strict=True))
            self._angle = dict(zip(opponents, angles.tolist(), strict=True))
            self._arrays = None

    @property
    def threats(self) -> list[int]:
        self._unpack()
        return self._threats

    @property
    def threat_time(self) -> dict[int, float]:
        self._unpack()
        return self._time

    @property
    def threat_angle(self) -> dict[int, float]:
        self._unpack()
        return self._angle

    def labels(self) -> dict[int, str]:
        """Robot -> role label, as EpisodeTrace.roles stores them ("marker#2")."""
        return {i: a.label for i, a in self.assignments.items()}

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
    code = _MEASURE_CODES.get(measure)
    if code is None:
        raise ValueError(f"unknown threat measure {measure!r}")
    inc = set(incumbents)
    ids = sorted(times)
    order = _rank(
        np.array([times[i] for i in ids], dtype=float),
        np.array([0.0 if code == 0 else angles[i] for i in ids], dtype=float),
        np.array([i in inc for i in ids], dtype=np.bool_),
        code,
        phi_max,
    )
    return [ids[k] for k in order.tolist()]


_MEASURE_CODES = {"time": 0, "angle": 1, "combined": 2}


@njit(cache=True)
def _rank(
    times: np.ndarray, angles: np.ndarray, incumbent: np.ndarray, measure: int, phi_max: float
) -> np.ndarray:
    """Positions of the opponents (given in robot order), most threatening first.

    ``measure`` 0 = time, 1 = angle, 2 = combined (wide angles by time, then the
    rest by angle). A stable insertion sort: equal keys keep robot order, so ties
    break by robot index. Compiled so that the per-frame marking is one call.
    """
    n = times.shape[0]
    group = np.zeros(n, dtype=np.int64)
    key = np.empty(n)
    for i in range(n):
        t = times[i] - THREAT_TIME_HYSTERESIS if incumbent[i] else times[i]
        a = angles[i] + THREAT_ANGLE_HYSTERESIS if incumbent[i] else angles[i]
        if measure == 0 or (measure == 2 and a > phi_max):
            key[i] = t
        else:
            key[i] = -a
            group[i] = 1 if measure == 2 else 0
    order = np.arange(n)
    for i in range(1, n):
        j = i
        while j > 0:
            p, q = order[j - 1], order[j]
            if group[p] > group[q] or (group[p] == group[q] and key[p] > key[q]):
                order[j - 1], order[j] = q, p
                j -= 1
            else:
                break
    return order


@njit(cache=True)
def _threat_times(
    xy: np.ndarray, opponents: np.ndarray, bx: float, by: float, gx: float, tp: tuple, ts: tuple
) -> np.ndarray:
    """:func:`threat_time` of each opponent (goal centre (gx, 0)), inside :func:`_frame`."""
    out = np.empty(opponents.shape[0])
    for k in range(opponents.shape[0]):
        x, y = xy[opponents[k], 0], xy[opponents[k], 1]
        out[k] = time_to_distance_at(math.hypot(x - bx, y - by), tp) + time_to_distance_at(
            math.hypot(gx - x, y), ts
        )
    return out


# ----------------------------------------------------------------------
# the defense
# ----------------------------------------------------------------------
DEFENSE_NAMES = ("time", "angle", "combined", "none")


@njit(cache=True)
def _open_angles_of(
    pose: np.ndarray, rows: np.ndarray, seen_by: np.ndarray, r: float, gx: float, half: float
) -> np.ndarray:
    """Open goal angle from each robot of ``rows``, robots ``seen_by`` as obstacles.

    Indexes the snapshot inside compiled code: numpy's fancy indexing of a
    few rows costs more than the angles themselves.
    """
    obs = np.empty((seen_by.shape[0], 2))
    for k in range(seen_by.shape[0]):
        obs[k, 0], obs[k, 1] = pose[seen_by[k], 0], pose[seen_by[k], 1]
    out = np.empty(rows.shape[0])
    for k in range(rows.shape[0]):
        out[k] = _widest_angle(pose[rows[k], 0], pose[rows[k], 1], obs, r, gx, half, 1)
    return out


@njit(cache=True)
def _mark(
    pose: np.ndarray,
    opponents: np.ndarray,
    markers: np.ndarray,
    incumbent: np.ndarray,
    hyst: float,
    perms: np.ndarray,
    bx: float,
    by: float,
    kicked: bool,
    distance: float,
    side: int,
    area: tuple,
    r_min: float,
    hx: float,
    hy: float,
) -> tuple[np.ndarray, int]:
    """Marker targets of ``opponents`` (N, 3), and the row of ``perms`` (markers for
    opponents 0..k-1) of least travel; a marker keeping its ``incumbent`` opponent
    saves ``hyst``.

    A later ordering must be better by 1e-9 to win, so rounding never flips a tie.
    Compiled: 24 orderings x 4 pairs at every frame are too many small Python steps.
    """
    tgt = np.empty((opponents.shape[0], 3))
    for i in range(opponents.shape[0]):
        o = opponents[i]
        tgt[i, 0], tgt[i, 1], tgt[i, 2] = _marker_target(
            pose[o, 0], pose[o, 1], bx, by, kicked, distance, side, area, r_min, hx, hy
        )
    best, best_cost = -1, math.inf
    for p in range(perms.shape[0]):
        cost = 0.0
        for j in range(perms.shape[1]):
            m = perms[p, j]
            cost += math.hypot(pose[markers[m], 0] - tgt[j, 0], pose[markers[m], 1] - tgt[j, 1])
            if incumbent[m] == opponents[j]:
                cost -= hyst
        if best < 0 or cost < best_cost - 1e-9:
            best, best_cost = p, cost
    return tgt, best


ROLE_NAMES = (GOALIE, INTERCEPTOR, BLOCKER, MARKER, IDLE)
"""Role by code (``DefenseDecision.role_codes``, the compiled core's codes)."""
_ROLE_CODES = {r: k for k, r in enumerate(ROLE_NAMES)}
_TOUCH = (np.zeros(ROBOTS_PER_TEAM, dtype=bool), np.arange(ROBOTS_PER_TEAM) < 2)
"""``DefenseDecision.touch`` in role order before and after the kick: the goalie and the
interceptor (rows 0 and 1) may touch the ball once it is kicked."""
_TOUCH_GOALIE_ONLY = (_TOUCH[0], np.arange(ROBOTS_PER_TEAM) < 1)
"""The same for the goalie-only defense (the goalie, then five idle robots)."""
_NONE_PER_ROW = np.full(ROBOTS_PER_TEAM, -1, dtype=np.int64)
"""-1 for each row: no threat rank, no marked opponent."""
for _a in (*_TOUCH, *_TOUCH_GOALIE_ONLY, _NONE_PER_ROW):
    _a.flags.writeable = False


@njit(cache=True)
def _sticky(
    cost: np.ndarray, free: np.ndarray, prev_robot: np.ndarray, prev_role: np.ndarray, role: int
) -> int:
    """The free robot (``free[k]``, robot order) of least ``cost``, unless last frame's
    holder of ``role`` is within ROLE_HYSTERESIS of it (the first such, in last
    frame's order)."""
    best = -1
    for i in range(free.shape[0]):
        if free[i] and (best < 0 or cost[i] < cost[best]):
            best = i
    limit = cost[best] + ROLE_HYSTERESIS
    for k in range(prev_robot.shape[0]):
        i = prev_robot[k]
        if prev_role[k] == role and free[i] and cost[i] <= limit:
            return i
    return best


@njit(cache=True)
def _pick_goalie(xy: np.ndarray, prev_robot: np.ndarray, prev_role: np.ndarray, gx: float) -> int:
    """The blue robot (6..11) closest to its goal centre (x = gx), sticky."""
    n_blue = xy.shape[0] - 6
    cost = np.empty(n_blue)
    for i in range(n_blue):
        cost[i] = math.hypot(xy[6 + i, 0] - gx, xy[6 + i, 1])
    return 6 + _sticky(cost, np.ones(n_blue, dtype=np.bool_), prev_robot - 6, prev_role, 0)


@njit(cache=True)
def _k_permutations(n: int, k: int) -> np.ndarray:
    """All orderings of k of range(n) in :func:`itertools.permutations` order (P, k):
    lexicographic, so the first of equally good pairings is always the same."""
    total = 1
    for _ in range(k):
        total *= n
    out = np.empty((total, k), dtype=np.int64)
    rows = 0
    digits = np.zeros(k, dtype=np.int64)
    for _ in range(total):
        ok = True
        for a in range(k):
            for b in range(a):
                if digits[a] == digits[b]:
                    ok = False
        if ok:
            out[rows, :] = digits
            rows += 1
        for a in range(k - 1, -1, -1):  # next k-digit number in base n
            digits[a] += 1
            if digits[a] < n:
                break
            digits[a] = 0
    return out[:rows]


@njit(cache=True)
def _frame(
    xy: np.ndarray,
    prev_robot: np.ndarray,
    prev_role: np.ndarray,
    prev_mark: np.ndarray,
    n_blockers_before: int,
    stage_xy: np.ndarray,
    second_gap: float,
    opponents: np.ndarray,
    tp: tuple,
    ts: tuple,
    measure: int,
    phi_max: float,
    bx: float,
    by: float,
    kicked: bool,
    area: tuple,
    r_min: float,
    hx: float,
    hy: float,
    r: float,
    gx: float,
    half: float,
) -> tuple[np.ndarray, np.ndarray, int, int]:
    """Who does what this frame, and the marking, in one compiled call.

    ``xy`` are the 12 robot positions (columns 0 and 1); blue robots are 6..11.
    Returns (ints, floats, how many blockers, how many marked opponents k): ints
    are the robots in role order (goalie, interceptor, blockers, markers, then those
    left), their role codes, their marked opponents or -1 and their threat ranks
    (1 = most threatening) or -1 (6 each), then the opponents' ranking (positions in
    ``opponents``); floats are the opponents' open angles, their threat times (from
    the ball-model phases ``tp`` of the pass and ``ts`` of the shot), then the k
    markers' targets (k x 3, row by row). Each compiled call costs ~2 us of
    dispatch, more than the work in it, hence one call.
    """
    n_blue = xy.shape[0] - 6
    times = _threat_times(xy, opponents, bx, by, gx, tp, ts)
    free = np.ones(n_blue, dtype=np.bool_)
    prev = prev_robot - 6
    cost = np.empty(n_blue)
    chosen = np.full(n_blue, -1, dtype=np.int64)
    g = _pick_goalie(xy, prev_robot, prev_role, gx) - 6
    free[g] = False
    chosen[0] = g
    for i in range(n_blue):
        cost[i] = math.hypot(xy[6 + i, 0] - bx, xy[6 + i, 1] - by)
    it = _sticky(cost, free, prev, prev_role, 1)
    free[it] = False
    chosen[1] = it
    n_chosen = 2
    n_blockers = 0
    while n_chosen < n_blue and n_blockers < 2:
        if n_blockers == 1:
            need = SECOND_BLOCKER_ANGLE * (0.5 if n_blockers_before >= 2 else 1.0)
            if second_gap <= need:
                break
        tx, ty = stage_xy[n_blockers, 0], stage_xy[n_blockers, 1]
        for i in range(n_blue):
            cost[i] = math.hypot(xy[6 + i, 0] - tx, xy[6 + i, 1] - ty)
        b = _sticky(cost, free, prev, prev_role, 2)
        free[b] = False
        chosen[n_chosen] = b
        n_chosen += 1
        n_blockers += 1
    chosen += 6
    # markers: the rest, in robot order
    n_m = n_blue - n_chosen
    markers = np.empty(n_m, dtype=np.int64)
    j = 0
    for i in range(n_blue):
        if free[i]:
            markers[j] = 6 + i
            j += 1
    # open angles seen past the goalie, the interceptor and the blockers
    angles = _open_angles_of(xy, opponents, chosen[:n_chosen], r, gx, half)
    marked_before = np.zeros(opponents.shape[0], dtype=np.bool_)
    incumbent = np.full(n_m, -1, dtype=np.int64)
    for k in range(prev_robot.shape[0]):
        if prev_mark[k] >= 0:
            for q in range(opponents.shape[0]):
                if opponents[q] == prev_mark[k]:
                    marked_before[q] = True
            for q in range(n_m):
                if markers[q] == prev_robot[k]:
                    incumbent[q] = prev_mark[k]
    order = _rank(times, angles, marked_before, measure, phi_max)
    k = min(n_m, opponents.shape[0])
    ranked = np.empty(k, dtype=np.int64)
    for q in range(k):
        ranked[q] = opponents[order[q]]
    perms = _k_permutations(n_m, k)
    tgt, row = _mark(
        xy, ranked, markers, incumbent, ROLE_HYSTERESIS, perms, bx, by, kicked,
        MARK_DISTANCE, 1, area, r_min, hx, hy,
    )  # fmt: skip
    roles = np.full(n_blue, 2, dtype=np.int64)  # those left block too
    roles[0], roles[1] = 0, 1
    marks = np.full(n_blue, -1, dtype=np.int64)
    ranks = np.full(n_blue, -1, dtype=np.int64)
    for q in range(k):
        chosen[n_chosen + q] = markers[perms[row, q]]
        roles[n_chosen + q] = 3
        marks[n_chosen + q] = ranked[q]
        ranks[n_chosen + q] = q + 1
    left = 0
    for i in range(n_m):  # markers without an opponent, in robot order
        used = False
        for q in range(k):
            if perms[row, q] == i:
                used = True
        if not used:
            chosen[n_chosen + k + left] = markers[i]
            left += 1
    # two arrays out instead of seven: boxing each returned array costs a Python call
    n_opp = opponents.shape[0]
    ints = np.empty(4 * n_blue + n_opp, dtype=np.int64)
    ints[:n_blue] = chosen
    ints[n_blue : 2 * n_blue] = roles
    ints[2 * n_blue : 3 * n_blue] = marks
    ints[3 * n_blue : 4 * n_blue] = ranks
    ints[4 * n_blue :] = order
    floats = np.empty(2 * n_opp + 3 * k)
    floats[:n_opp] = angles
    floats[n_opp : 2 * n_opp] = times
    floats[2 * n_opp :] = tgt.ravel()
    return ints, floats, n_blockers, k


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
        # blocker targets per (spot, kicked): pure functions of the settings, kept across episodes
        self._blocker_cache: dict[tuple[float, float, bool], tuple] = {}
        # per-frame constants of the settings, looked up once
        self._goal_x = field.half_length  # the goal defended is at +x (side 1)
        self._legal = defend._legal_params(field, rules)
        self.reset()

    def reset(self) -> None:
        """Forget roles: call between episodes (also automatic when t goes back)."""
        self._last_t: float | None = None
        # last frame's robots in role order, their role codes and marked opponents (-1)
        self._prev = (np.empty(0, np.int64), np.empty(0, np.int64), np.empty(0, np.int64))
        self._n_blockers = 1
        self._spot_xy: tuple[float, float] | None = None  # the free-kick spot
        self._kicker: int | None = None
        self._wait: tuple | None = None  # (ball, interceptor wait pose): the ball rests
        self._goalie_rest: tuple | None = None  # (ball, goalie target): the ball rests
        # pure functions of the settings, kept across episodes: the ball model's phases
        # of a pass and a shot, for the threat times inside _frame
        self._pass_phases = self.model.kick_phases(PASS_SPEED)
        self._shot_phases = self.model.kick_phases(SHOT_SPEED)
        # per-frame constants of the compiled call, built when their inputs change
        self._stage_memo: tuple | None = None  # (stages, their xy array, target arrays)
        self._opponent_memo: tuple | None = None  # (kicker, opponents, as an array)
        f = self.field
        self._frame_consts = (ROBOT.radius + BALL.radius, f.goal_width / 2 - BALL.radius)

    # -- helpers -----------------------------------------------------------
    def _find_kicker_xy(self, xy: list, bx: float, by: float) -> int | None:
        hypot = math.hypot
        d = [hypot(xy[i][0] - bx, xy[i][1] - by) for i in YELLOW]
        i = d.index(min(d))  # first of equals, like argmin
        if d[i] > KICKER_RADIUS:
            return None
        if self._kicker is not None and d[self._kicker] <= d[i] + ROLE_HYSTERESIS:
            return self._kicker
        return YELLOW[i]

    def _blocker_stages(self, sx: float, sy: float, kicked: bool) -> tuple:
        """Blocker targets from the spot x^b: constant for an episode (before/after the kick).

        Returns ([(target pose, gap before placing it)] for the first and
        second blocker, obstacles, avoid), exactly what the per-frame loop
        of the paper's rule computes, cached per (spot, kicked).
        """
        key = (sx, sy, kicked)
        hit = self._blocker_cache.get(key)
        if hit is not None:
            return hit
        f = self.field
        gc = goal_center(f, 1)
        g = defend.goalie_target_xy(
            sx, sy, 0.0, 0.0, float(gc[0]), float(gc[1]), field=f, side=1, model=self.model
        )
        w = defend.interceptor_wait_xy(sx, sy, f, 1, self.rules)
        obstacles = [(g[0], g[1])]
        avoid = obstacles + [(w[0], w[1])]
        stages = []
        for _ in range(2):
            (x, y, yaw), gap = defend.blocker_target_xy(
                sx, sy, obstacles, False, avoid, field=f, side=1
            )
            x, y = defend.legalize_xy(x, y, sx, sy, kicked, False, f, 1, self.rules)
            stages.append(((x, y, yaw), gap))
            obstacles = obstacles + [(x, y)]
            avoid = avoid + [(x, y)]
        if len(self._blocker_cache) > 16:
            self._blocker_cache.clear()
        self._blocker_cache[key] = hit = (stages, obstacles, avoid)
        return hit

    # -- main --------------------------------------------------------------
    def assign(self, snapshot: Snapshot, kicked: bool) -> DefenseDecision:
        """Roles and target poses for all six blue robots this frame."""
        snap = snapshot
        if self._last_t is not None and snap.t < self._last_t:
            self.reset()
        self._last_t = snap.t
        f, side = self.field, 1
        pose, vel = snap.robot_pose, snap.robot_vel
        xy = pose.tolist()  # rows (x, y, yaw) as floats; only x and y are read
        bx, by, _ = snap.ball_pos.tolist()
        bvx, bvy, _ = snap.ball_vel.tolist()
        if not kicked or self._spot_xy is None:
            self._spot_xy = (bx, by)
        if not kicked:
            self._kicker = self._find_kicker_xy(xy, bx, by)
        sx, sy = self._spot_xy
        gcx = self._goal_x
        # roles (goalie, interceptor, blockers, markers) and the marking: one compiled call
        prev_robot, prev_role, prev_mark = self._prev
        if self.measure is None:  # goalie only, the others stand in a far formation
            g = _pick_goalie(np.ascontiguousarray(pose), prev_robot, prev_role, gcx)
            robots = np.array([g, *(i for i in BLUE if i != g)], dtype=np.int64)
            rows = np.empty((len(BLUE), 3))
            rows[0] = self._goalie(g, xy, vel, bx, by, bvx, bvy)
            ball = np.array([bx, by])
            for k in range(1, len(BLUE)):
                rows[k] = defend.formation_target(k - 1, ball, f, side)
            codes = np.full(len(BLUE), _ROLE_CODES[IDLE], dtype=np.int64)
            codes[0] = _ROLE_CODES[GOALIE]
            self._prev = (robots, codes, _NONE_PER_ROW)  # what _frame returns on the full path
            return DefenseDecision.of_rows(
                robots,
                codes,
                rows,
                _TOUCH_GOALIE_ONLY[1 if kicked else 0],
                _NONE_PER_ROW,
                _NONE_PER_ROW,
                self._kicker,
            )
        stages, all_obstacles, all_avoid = self._blocker_stages(sx, sy, kicked)
        memo = self._stage_memo
        if memo is None or memo[0] is not stages:
            memo = self._stage_memo = (
                stages,
                self._stage_xy(stages),
                np.array([st[0] for st in stages]),
            )
        om = self._opponent_memo
        if om is None or om[0] != self._kicker:
            opp = [i for i in YELLOW if i != self._kicker]
            om = self._opponent_memo = (self._kicker, opp, np.array(opp, dtype=np.int64))
        opponents = om[1]
        area, r_min, hx, hy = self._legal
        r_obs, half = self._frame_consts
        # the kernels read columns 0 and 1 of each row: the (12, 3) poses go in as they are
        ints, floats, n_blockers, n_marked = _frame(
            np.ascontiguousarray(pose), prev_robot, prev_role, prev_mark,
            self._n_blockers, memo[1], stages[1][1],
            om[2], self._pass_phases, self._shot_phases,
            _MEASURE_CODES[self.measure], self.phi_max,
            bx, by, bool(kicked), area, r_min, hx, hy,
            r_obs, gcx, half,
        )  # fmt: skip
        n_opp = len(opponents)
        nb = len(BLUE)
        robots, codes = ints[:nb], ints[nb : 2 * nb]
        self._prev = (robots, codes, ints[2 * nb : 3 * nb])  # robots, roles, marks
        chosen = robots.tolist()
        rows = np.empty((nb, 3))  # the targets in role order

        # 1. goalie
        rows[0] = self._goalie(chosen[0], xy, vel, bx, by, bvx, bvy)

        # 2. interceptor
        it = chosen[1]
        if kicked:
            rows[1] = defend.interceptor_target(
                pose[it, :2], vel[it, :2], snap.ball_xy, snap.ball_vel, True, f, side, self.rules,
                self.model,
            )  # fmt: skip
        else:
            if self._wait is None or self._wait[0] != (bx, by):
                w = defend.interceptor_wait_xy(bx, by, f, side, self.rules)
                self._wait = ((bx, by), w)
            rows[1] = self._wait[1]

        # 3. blockers, from the free-kick spot (constant through the episode)
        marked_from = 2 + n_blockers
        rows[2:marked_from] = memo[2][:n_blockers]
        self._n_blockers = max(n_blockers, 1)

        # 4. markers
        left_from = marked_from + n_marked
        rows[marked_from:left_from] = floats[2 * n_opp :].reshape(n_marked, 3)
        if left_from < nb:  # nobody left to mark: block what is left
            obstacles = list(all_obstacles[: 1 + n_blockers])
            avoid = list(all_avoid[: 2 + n_blockers])
            for k in range(left_from, nb):
                (x, y, yaw), _ = defend.blocker_target_xy(sx, sy, obstacles, False, avoid, field=f)
                x, y = defend.legalize_xy(x, y, bx, by, kicked, False, f, 1, self.rules)
                rows[k] = (x, y, yaw)
                obstacles.append((x, y))
                avoid.append((x, y))
        return DefenseDecision.of_rows(
            robots, codes, rows, _TOUCH[1 if kicked else 0], ints[3 * nb : 4 * nb],
            ints[2 * nb : 3 * nb],
            self._kicker,
            arrays=(opponents, ints[4 * nb :], floats[n_opp : 2 * n_opp], floats[:n_opp]),
        )  # fmt: skip

    def _goalie(
        self, g: int, xy: list, vel: np.ndarray, bx: float, by: float, bvx: float, bvy: float
    ) -> defend.Pose:
        """The goalie's target pose."""
        if bvx == 0.0 and bvy == 0.0:
            # a ball at rest (the whole wait before the kick) is no shot: the goalie's
            # target then depends on the ball's position alone, computed once
            memo = self._goalie_rest
            if memo is None or memo[0] != (bx, by):
                gt = defend.goalie_target_xy(
                    bx, by, 0.0, 0.0, xy[g][0], xy[g][1], field=self.field, model=self.model
                )
                memo = self._goalie_rest = ((bx, by), gt)
            return memo[1]
        return defend.goalie_target_xy(
            bx, by, bvx, bvy, xy[g][0], xy[g][1], float(vel[g, 0]), float(vel[g, 1]),
            self.field, 1, self.model,
        )  # fmt: skip

    @staticmethod
    def _stage_xy(stages: list) -> np.ndarray:
        return np.array([stages[0][0][:2], stages[1][0][:2]])


# ----------------------------------------------------------------------
# separation of the waiting defenders (before the kick)
# ----------------------------------------------------------------------
_SEPARATION_ORDER = {GOALIE: 0, INTERCEPTOR: 1, BLOCKER: 2, MARKER: 3}
_SEPARATION_ROWS = (
    np.array([_SEPARATION_ORDER.get(r, 4) for r in ROLE_NAMES], dtype=np.int64),
    np.array([r in SEPARATED_ROLES for r in ROLE_NAMES]),
    N_ROBOTS + 1,
)
"""By role code: the visiting order, whether a target may step back, and the key's
robot base; for the compiled separation (the same tables as the reference's)."""


def separate_defenders(
    decision: DefenseDecision, ball_xy: np.ndarray, field: FieldGeometry = FIELD_2015
) -> None:
    """Before the kick, make the defenders' targets DEFENDER_SEPARATION apart, in place.

    The goalie's and the interceptor's targets stay; blockers, then markers, whose
    target is too close to one already kept step back along their ray from the ball
    (the paper's blocker rule: "further along the ray if that spot overlaps a
    defender already placed"), so they wait beside, not against, the interceptor.
    One compiled call on the decision's rows (:func:`_separate_rows`);
    :func:`separate_defenders_reference` is the Python it is held to.
    """
    if len(decision.robots) == 0:
        return
    area, r_min, hx, hy = defend._legal_params(field, RULES)
    order, movable, base = _SEPARATION_ROWS
    _separate_rows(
        decision.robots, decision.role_codes, decision.target_rows, order, movable, base,
        float(ball_xy[0]), float(ball_xy[1]), area, r_min, hx, hy,
    )  # fmt: skip


@njit(cache=True)
def _separate_rows(
    robots, codes, rows, order, movable, base, bx, by, area, r_min, hx, hy
) -> None:  # fmt: skip
    """:func:`fkmujoco.skills.defend._separate` on a decision's rows, written back in
    place: visited by (``order`` of the role code, robot), movable where ``movable``
    (``_SEPARATION_ROWS``)."""
    n = robots.shape[0]
    flat = np.empty(5 * n)
    for k in range(n):
        c = codes[k]
        flat[5 * k] = order[c] * base + robots[k]
        flat[5 * k + 1] = 1.0 if movable[c] else 0.0
        for a in range(3):
            flat[5 * k + 2 + a] = rows[k, a]
    out, moved = defend._separate(flat, bx, by, area, r_min, hx, hy)
    for k in range(n):
        if moved[k]:
            for a in range(3):
                rows[k, a] = out[k, a]


def separate_defenders_reference(
    decision: DefenseDecision, ball_xy: np.ndarray, field: FieldGeometry = FIELD_2015
) -> None:
    """:func:`separate_defenders` in Python, as it was in the episode: the reference."""
    order = _SEPARATION_ORDER
    items = sorted(decision.assignments.items(), key=lambda ia: (order.get(ia[1].role, 4), ia[0]))
    kept: list[tuple[float, float]] = []
    bx, by = float(ball_xy[0]), float(ball_xy[1])
    for _, a in items:
        p = a.target
        x, y = float(p[0]), float(p[1])
        if a.role not in SEPARATED_ROLES or not kept or not defend._crowded(x, y, kept):
            kept.append((x, y))
            continue
        x, y = defend._step_back(p, x, y, bx, by, kept, field)
        if (x, y) != (float(p[0]), float(p[1])):
            p[:3] = (x, y, math.atan2(by - y, bx - x))  # the decision's row, in place
        kept.append((x, y))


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


# ----------------------------------------------------------------------
# benchmark (not a test: timings depend on the machine)
# ----------------------------------------------------------------------
def benchmark_snapshots() -> dict[str, tuple[Snapshot, bool]]:
    """The benchmark frames: a free kick from (2.5, 1.5), before and after the kick.

    Yellow kicker at the ball, four receivers on plan 3's setup points, goalie
    at (-4.3, 0); six blue robots spread in front of their goal (x 3.0-4.0).
    After the kick: the ball 0.1 s into a 4 m/s pass to receiver 1's target
    ("after_kick"), or a 6 m/s shot just inside the far post ("after_kick_shot",
    where the goalie's intercept is computed as well).
    """
    from fkmujoco.game.plans import load_plans
    from fkmujoco.skills.ball_model import DEFAULT_BALL_MODEL as model

    spot = np.array([2.5, 1.5])
    plan = load_plans()[2].for_ball(spot)
    pose = np.zeros((N_ROBOTS, 3))
    pose[0] = (2.2, 1.5, 0.0)
    pose[1:5, :2] = plan.setups
    pose[5] = (-4.3, 0.0, 0.0)
    for i in range(6):
        pose[6 + i] = (3.0 + 0.2 * i, -1.0 + 0.4 * i, 0.0)
    vel = np.zeros((N_ROBOTS, 3))
    before = Snapshot(0.0, pose, vel, np.array([2.5, 1.5, 0.0215]), np.zeros(3))
    out = {"before_kick": (before, False)}
    for key, aim, speed in (
        ("after_kick", plan.targets[0], 4.0),
        ("after_kick_shot", np.array([4.5, -0.4]), 6.0),
    ):
        u = (aim - spot) / np.hypot(*(aim - spot))
        p, v = model.predict(spot, u * speed, 0.1, fresh=True)
        moved = pose.copy()
        moved[0, :2] += (0.1, 0.0)  # the kicker follows through
        mvel = vel.copy()
        mvel[6:, :2] = 0.5 * u  # the defenders have started to react
        out[key] = (Snapshot(0.1, moved, mvel, np.array([*p, 0.0215]), np.array([*v, 0.0])), True)
    return out


def measure_assign_time(calls: int = 300, names: Iterable[str] = DEFENSE_NAMES) -> dict:
    """Median wall time (ms) of one :meth:`Defense.assign` call, per defense and frame kind.

    Returns ``{defense: {"before_kick": ms, "after_kick": ms, "after_kick_shot": ms}}``
    (frames from :func:`benchmark_snapshots`); each call is timed on its own and
    every defense first sees the pre-kick frame, as in an episode.
    """
    import time

    frames = benchmark_snapshots()
    before = frames["before_kick"][0]
    res: dict[str, dict[str, float]] = {}
    for name in names:
        res[name] = {}
        for key, (snap, kicked) in frames.items():
            d = make_defense(name)
            d.assign(before, False)
            samples = []
            for _ in range(calls):
                t0 = time.perf_counter()
                d.assign(snap, kicked)
                samples.append(time.perf_counter() - t0)
            res[name][key] = float(np.median(samples) * 1e3)
    return res
