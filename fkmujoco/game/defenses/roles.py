"""The shared role-assignment core of the paper's Time, Angle and Combined defenses.

Rules, re-applied every frame (60 Hz) to the blue team guarding x = +4.5:

1. **Goalie**: the blue robot closest to its goal centre.
2. **Interceptor**: of the others, the one closest to the ball. Before the
   kick it waits on the ball -> goal line just outside the 0.5 m distance;
   after the kick it drives to the earliest reachable point of the ball's
   predicted path and may touch the ball.
3. **Blockers** ("one or two, as needed"): the first remaining robot always
   blocks the widest open goal interval seen from the free-kick spot x^b,
   given the goalie; a second one blocks too if the widest interval still
   open after the first is wider than the goalie's reach for a shot from x^b
   (:func:`~fkmujoco.game.defenses.reach.second_blocker_angle`). The
   interceptor's shadow is not counted (it leaves at the kick), but blockers
   keep clear of its waiting spot. Blocking is from x^b (the paper's
   wording), which makes the blockers' targets constant for the episode.
4. **Markers**: the rest mark the most threatening opponents, goal-side
   (:func:`fkmujoco.skills.defend.marker_target`). The kicker (the yellow
   robot at the ball, latched at the kick) is never marked. The threat
   measure (Time, Angle or Combined) is the one thing that differs between
   the three defenses: :mod:`fkmujoco.game.defenses.threats`.

Stability: a robot keeps its role while it is no more than
``ROLE_HYSTERESIS`` worse than the best candidate, marked opponents keep
their rank unless beaten by ``THREAT_TIME_HYSTERESIS`` /
``THREAT_ANGLE_HYSTERESIS``, markers keep their opponent unless a
re-pairing saves more than ``ROLE_HYSTERESIS`` of travel, and the second
blocker leaves only when the gap falls below half its threshold. The memory
resets when time goes backwards (a new episode) or on :meth:`RoleDefense.reset`.
"""

from __future__ import annotations

import math

import numpy as np

from fkmujoco.constants import BALL, FIELD_2015, ROBOT, RULES, FieldGeometry, Rules
from fkmujoco.game.defenses import stability
from fkmujoco.game.defenses.base import DefenseBase
from fkmujoco.game.defenses.decision import BLUE, TOUCH, YELLOW, DefenseDecision
from fkmujoco.game.defenses.goalie import pick_goalie
from fkmujoco.game.defenses.reach import second_blocker_angle
from fkmujoco.game.defenses.stability import find_kicker_k, sticky_choice
from fkmujoco.game.defenses.threats import (
    MEASURE_CODES,
    PASS_SPEED,
    PHI_MAX,
    SHOT_SPEED,
    threat_order,
    threat_times,
)
from fkmujoco.geometry import goal_center, widest_angle
from fkmujoco.jit import kernel
from fkmujoco.skills import defend
from fkmujoco.skills.ball_model import DEFAULT_BALL_MODEL, BallModel
from fkmujoco.skills.defend import marker_target_k
from fkmujoco.skills.defend_kernel import goalie_target, interceptor_target, interceptor_wait
from fkmujoco.state import Snapshot


@kernel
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
        out[k] = widest_angle(pose[rows[k], 0], pose[rows[k], 1], obs, r, gx, half, 1)
    return out


@kernel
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
    standoff: tuple,
    side: int,
    legal: tuple,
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
        tgt[i, 0], tgt[i, 1], tgt[i, 2] = marker_target_k(
            pose[o, 0], pose[o, 1], bx, by, kicked, standoff, side, legal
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


@kernel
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
            for a in range(k):  # element by element: a slice assignment compiles numba's
                out[rows, a] = digits[a]  # shape-mismatch message, ~10 s on a cold cache
            rows += 1
        for a in range(k - 1, -1, -1):  # next k-digit number in base n
            digits[a] += 1
            if digits[a] < n:
                break
            digits[a] = 0
    return out[:rows]


@kernel
def _frame(
    xy: np.ndarray,
    prev_robot: np.ndarray,
    prev_role: np.ndarray,
    prev_mark: np.ndarray,
    n_blockers_before: int,
    stage_xy: np.ndarray,
    second_gap: float,
    second_need: float,
    opponents: np.ndarray,
    tp: tuple,
    ts: tuple,
    measure: int,
    phi_max: float,
    sx: float,
    sy: float,
    bx: float,
    by: float,
    kicked: bool,
    legal: tuple,
    r: float,
    gx: float,
    half: float,
    hyst: float,
    mark_standoff: tuple,
) -> tuple[np.ndarray, np.ndarray, int, int]:
    """Who does what this frame, and the marking, in one compiled call.

    ``xy`` are the 12 robot positions (columns 0 and 1); blue robots are 6..11.
    Returns (ints, floats, how many blockers, how many marked opponents k): ints
    are the robots in role order (goalie, interceptor, blockers, markers, then those
    left), their role codes, their marked opponents or -1 and their threat ranks
    (1 = most threatening) or -1 (6 each), then the opponents' ranking (positions in
    ``opponents``); floats are the opponents' open angles, their threat times (from
    the ball-model phases ``tp`` of the pass from the spot (``sx``, ``sy``) and ``ts`` of
    the shot), then the k markers' targets (k x 3, row by row). The second blocker is
    placed while the gap it closes, ``second_gap``, is wider than ``second_need`` (half of
    it to stay). ``hyst`` is ROLE_HYSTERESIS, ``mark_standoff`` (MARK_DISTANCE, fraction,
    cap) the markers' place (``defend._standoff``; arguments: a kernel freezes globals).
    Each compiled call costs ~2 us of dispatch, more than the work in it, hence one call.
    """
    n_blue = xy.shape[0] - 6
    times = threat_times(xy, opponents, sx, sy, gx, tp, ts)
    free = np.ones(n_blue, dtype=np.bool_)
    prev = prev_robot - 6
    cost = np.empty(n_blue)
    chosen = np.full(n_blue, -1, dtype=np.int64)
    g = pick_goalie(xy, prev_robot, prev_role, gx, hyst) - 6
    free[g] = False
    chosen[0] = g
    for i in range(n_blue):
        cost[i] = math.hypot(xy[6 + i, 0] - bx, xy[6 + i, 1] - by)
    it = sticky_choice(cost, free, prev, prev_role, 1, hyst)
    free[it] = False
    chosen[1] = it
    n_chosen = 2
    n_blockers = 0
    while n_chosen < n_blue and n_blockers < 2:
        if n_blockers == 1:
            need = second_need * (0.5 if n_blockers_before >= 2 else 1.0)
            if second_gap <= need:
                break
        tx, ty = stage_xy[n_blockers, 0], stage_xy[n_blockers, 1]
        for i in range(n_blue):
            cost[i] = math.hypot(xy[6 + i, 0] - tx, xy[6 + i, 1] - ty)
        b = sticky_choice(cost, free, prev, prev_role, 2, hyst)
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
    order = threat_order(times, angles, marked_before, measure, phi_max)
    k = min(n_m, opponents.shape[0])
    ranked = np.empty(k, dtype=np.int64)
    for q in range(k):
        ranked[q] = opponents[order[q]]
    perms = _k_permutations(n_m, k)
    tgt, row = _mark(
        xy, ranked, markers, incumbent, hyst, perms, bx, by, kicked, mark_standoff, 1, legal,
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
    # (filled element by element, as in _k_permutations)
    ints = np.empty(4 * n_blue + n_opp, dtype=np.int64)
    for i in range(n_blue):
        ints[i] = chosen[i]
        ints[n_blue + i] = roles[i]
        ints[2 * n_blue + i] = marks[i]
        ints[3 * n_blue + i] = ranks[i]
    for q in range(n_opp):
        ints[4 * n_blue + q] = order[q]
    floats = np.empty(2 * n_opp + 3 * k)
    for q in range(n_opp):
        floats[q] = angles[q]
        floats[n_opp + q] = times[q]
    for q in range(k):
        for a in range(3):
            floats[2 * n_opp + 3 * q + a] = tgt[q, a]
    return ints, floats, n_blockers, k


@kernel
def _decide(
    pose, vel, kicker, kicker_radius, kicker_hyst, prev_robot, prev_role, prev_mark,
    n_blockers_before, stage_xy, stage_rows, second_gap, second_need, tp, ts, measure,
    phi_max, sx, sy, bx, by, bvx, bvy, kicked, legal, r, gx, half, hyst, mark_standoff,
    goalie, model, limits,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, int, int, int]:  # fmt: skip
    """A role defense's whole frame in one compiled call: before the kick the kicker
    (:func:`~fkmujoco.game.defenses.stability.find_kicker_k` from last frame's
    ``kicker``, -1 none; KICKER_RADIUS, ROLE_HYSTERESIS), the opponents (the yellow
    robots but the kicker), :func:`_frame` (roles and marking), then every target row in
    role order: the goalie's (:func:`~fkmujoco.skills.defend_kernel.goalie_target`), the
    interceptor's (waiting, or at the intercept after the kick), the blockers'
    (``stage_rows``, from the spot) and the markers'. Returns (_frame's ints, its floats,
    the rows (6, 3), how many blockers, how many marked, the kicker); rows past the
    marked ones are NaN (nobody left to mark: the Python caller blocks with them).
    :meth:`RoleDefense.decide_reference` is the same in Python. ``vel`` the robots'
    velocities, (``bvx``, ``bvy``) the ball's; ``goalie``, ``model``, ``limits`` from
    :func:`~fkmujoco.skills.defend.defender_params`; the rest as :func:`_frame` takes
    them."""
    if not kicked:
        kicker = find_kicker_k(pose, bx, by, kicker, kicker_radius, kicker_hyst)
    opponents = np.empty(6 if kicker < 0 else 5, dtype=np.int64)
    j = 0
    for i in range(6):
        if i != kicker:
            opponents[j] = i
            j += 1
    ints, floats, n_blockers, k = _frame(
        pose, prev_robot, prev_role, prev_mark, n_blockers_before, stage_xy, second_gap,
        second_need, opponents, tp, ts, measure, phi_max, sx, sy, bx, by, kicked, legal, r,
        gx, half, hyst, mark_standoff,
    )  # fmt: skip
    rows = np.full((pose.shape[0] - 6, 3), np.nan)
    g, it = ints[0], ints[1]
    rows[0, 0], rows[0, 1], rows[0, 2] = goalie_target(
        bx, by, bvx, bvy, pose[g, 0], pose[g, 1], vel[g, 0], vel[g, 1], goalie, model, limits
    )
    if kicked:
        rows[1, 0], rows[1, 1], rows[1, 2] = interceptor_target(
            pose[it, 0], pose[it, 1], vel[it, 0], vel[it, 1], bx, by, bvx, bvy, model, limits,
            legal,
        )  # fmt: skip
    else:
        rows[1, 0], rows[1, 1], rows[1, 2] = interceptor_wait(bx, by, goalie, legal)
    for q in range(n_blockers):
        for a in range(3):
            rows[2 + q, a] = stage_rows[q, a]
    first = 2 * opponents.shape[0]
    for q in range(k):
        for a in range(3):
            rows[2 + n_blockers + q, a] = floats[first + 3 * q + a]
    return ints, floats, rows, n_blockers, k, kicker


class RoleDefense(DefenseBase):
    """A defense of the paper's kind: goalie, interceptor, blockers, then markers of the
    opponents ranked by a threat ``measure`` ("time", "angle" or "combined",
    :data:`~fkmujoco.game.defenses.threats.MEASURE_CODES`), with memory for stable roles.

    ``shot_blocking`` places the blockers and markers as the derived open code of the
    CMDragons defense does (``defend.SHOT_BLOCK_BLOCKER``, ``SHOT_BLOCK_MARKER``: out
    from the goal, shadowing shots) instead of near the ball and 0.30 m goal-side of
    the opponents: a variant for the library of known opponents (docs/reports/defense-audit.md,
    change 4), not the paper's defenses.
    """

    def __init__(
        self,
        measure: str,
        field: FieldGeometry = FIELD_2015,
        rules: Rules = RULES,
        model: BallModel = DEFAULT_BALL_MODEL,
        phi_max: float = PHI_MAX,
        name: str | None = None,
        shot_blocking: bool = False,
    ) -> None:
        if measure not in MEASURE_CODES:
            raise ValueError(f"unknown threat measure {measure!r}")
        self.measure = measure
        self._measure_code = MEASURE_CODES[measure]
        self.phi_max = phi_max
        self.shot_blocking = bool(shot_blocking)
        # blocker targets per (spot, kicked, standoff): pure functions of the settings,
        # kept across episodes
        self._blocker_cache: dict[tuple, tuple] = {}
        # per-frame constants of the settings, looked up once
        self._legal = defend._legal_params(field, rules)
        super().__init__(measure if name is None else name, field, rules, model)

    def reset(self) -> None:
        """Forget roles: call between episodes (also automatic when t goes back)."""
        super().reset()
        self._n_blockers = 1
        self._wait: tuple | None = None  # (ball, interceptor wait pose): the ball rests
        # pure functions of the settings, kept across episodes: the ball model's phases
        # of a pass and a shot, for the threat times inside _frame
        self._pass_phases = self.model.kick_phases(PASS_SPEED)
        self._shot_phases = self.model.kick_phases(SHOT_SPEED)
        # per-frame constants of the compiled call, built when their inputs change
        self._stage_memo: tuple | None = None  # (stages, their xy array, target arrays)
        self._last_stages: tuple | None = None  # (sx, sy, kicked, _blocker_stages' answer)
        self._opponent_memo: tuple | None = None  # (kicker, opponents, as an array)
        f = self.field
        self._frame_consts = (ROBOT.radius + BALL.radius, f.goal_width / 2 - BALL.radius)
        self._defender = defend.defender_params(f, self.rules, self.model)[:3]
        self._kicker_consts = (float(stability.KICKER_RADIUS), float(stability.ROLE_HYSTERESIS))
        # the modules' constants that _frame and the blockers use, read here (not frozen
        # in the kernel): both standoffs follow shot_blocking, in this one place
        if self.shot_blocking:
            self._blocker_standoff = defend.SHOT_BLOCK_BLOCKER
            marker = defend.SHOT_BLOCK_MARKER
        else:
            self._blocker_standoff = marker = defend.NO_GOAL_STANDOFF
        self._marking = (
            float(stability.ROLE_HYSTERESIS),
            defend._marking_standoff(defend.MARK_DISTANCE, marker),
        )

    # -- helpers -----------------------------------------------------------
    def _blocker_stages(self, sx: float, sy: float, kicked: bool) -> tuple:
        """Blocker targets from the spot x^b: constant for an episode (before/after the kick).

        Returns ([(target pose, gap before placing it)] for the first and
        second blocker, obstacles, avoid, the gap that needs the second), exactly
        what the per-frame loop of the paper's rule computes, cached per (spot, kicked) and
        blocker standoff.
        """
        last = self._last_stages  # the last call's: the spot stays all episode
        if last is not None and last[0] == sx and last[1] == sy and last[2] is kicked:
            return last[3]
        key = (sx, sy, kicked, self._blocker_standoff)
        hit = self._blocker_cache.get(key)
        if hit is not None:
            self._last_stages = (sx, sy, kicked, hit)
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
                sx, sy, obstacles, False, avoid, field=f, side=1,
                goal_standoff=self._blocker_standoff,
            )  # fmt: skip
            x, y = defend.legalize_xy(x, y, sx, sy, kicked, False, f, 1, self.rules)
            stages.append(((x, y, yaw), gap))
            obstacles = obstacles + [(x, y)]
            avoid = avoid + [(x, y)]
        if len(self._blocker_cache) > 16:
            self._blocker_cache.clear()
        need = second_blocker_angle(sx, sy, f, self.model)
        self._blocker_cache[key] = hit = (stages, obstacles, avoid, need)
        self._last_stages = (sx, sy, kicked, hit)
        return hit

    # -- main --------------------------------------------------------------
    def _stages_memo(self, sx: float, sy: float, kicked: bool) -> tuple:
        """:meth:`_blocker_stages` and, with them, the arrays the compiled frame takes of
        them (their xy, their targets), made again only when the stages are new."""
        stages, all_obstacles, all_avoid, second_need = self._blocker_stages(sx, sy, kicked)
        memo = self._stage_memo
        if memo is None or memo[0] is not stages:
            memo = self._stage_memo = (
                stages,
                self._stage_xy(stages),
                np.array([st[0] for st in stages]),
            )
        return stages, all_obstacles, all_avoid, second_need, memo

    def decide(self, snapshot: Snapshot, kicked: bool) -> DefenseDecision:
        """Roles and target poses for all six blue robots this frame: one compiled call
        (:func:`_decide`) on the frame's constants; :meth:`decide_reference` is the same
        in Python (tests hold the two to the same decisions bit for bit).

        The frame's start is :meth:`_observe`'s, with the kicker found in the compiled
        call."""
        t = snapshot.t
        if self._last_t is not None and t < self._last_t:
            self.reset()
        self._last_t = t
        bx, by, _ = snapshot.ball_pos.tolist()
        bvx, bvy, _ = snapshot.ball_vel.tolist()
        if not kicked or self._spot_xy is None:
            self._spot_xy = (bx, by)
        sx, sy = self._spot_xy
        prev_robot, prev_role, prev_mark = self._prev
        stages, all_obstacles, all_avoid, second_need, memo = self._stages_memo(sx, sy, kicked)
        r_obs, half = self._frame_consts
        ints, floats, rows, n_blockers, n_marked, kicker = _decide(
            np.ascontiguousarray(snapshot.robot_pose), np.ascontiguousarray(snapshot.robot_vel),
            -1 if self._kicker is None else self._kicker, *self._kicker_consts, prev_robot,
            prev_role, prev_mark, self._n_blockers, memo[1], memo[2], stages[1][1],
            second_need, self._pass_phases, self._shot_phases, self._measure_code,
            self.phi_max, sx, sy, bx, by, bvx, bvy, bool(kicked), self._legal, r_obs,
            self._goal_x, half, *self._marking, *self._defender,
        )  # fmt: skip
        self._kicker = None if kicker < 0 else kicker
        om = self._opponent_memo
        if om is None or om[0] != self._kicker:
            opp = [i for i in YELLOW if i != self._kicker]
            om = self._opponent_memo = (self._kicker, opp, np.array(opp, dtype=np.int64))
        opponents = om[1]
        n_opp, nb = len(opponents), len(BLUE)
        robots, codes, marks = ints[:nb], ints[nb : 2 * nb], ints[2 * nb : 3 * nb]
        self._prev = (robots, codes, marks)  # robots, roles, marks
        self._n_blockers = max(n_blockers, 1)
        left_from = 2 + n_blockers + n_marked
        if left_from < nb:  # nobody left to mark: block what is left
            self._block_the_rest(
                rows, left_from, n_blockers, all_obstacles, all_avoid, bx, by, kicked
            )
        return DefenseDecision.of_rows(
            robots, codes, rows, TOUCH[1 if kicked else 0], ints[3 * nb : 4 * nb], marks,
            self._kicker,
            arrays=(opponents, ints[4 * nb :], floats[n_opp : 2 * n_opp], floats[:n_opp]),
        )  # fmt: skip

    def _block_the_rest(
        self, rows: np.ndarray, first: int, n_blockers: int, obstacles: list, avoid: list,
        bx: float, by: float, kicked: bool,
    ) -> None:  # fmt: skip
        """Rows ``first`` on (robots with nobody left to mark) block too, each the widest
        interval left from the spot (rare: fewer opponents than markers)."""
        f, (sx, sy) = self.field, self._spot_xy
        obstacles = list(obstacles[: 1 + n_blockers])
        avoid = list(avoid[: 2 + n_blockers])
        for k in range(first, len(rows)):
            (x, y, yaw), _ = defend.blocker_target_xy(sx, sy, obstacles, False, avoid, field=f)
            x, y = defend.legalize_xy(x, y, bx, by, kicked, False, f, 1, self.rules)
            rows[k] = (x, y, yaw)
            obstacles.append((x, y))
            avoid.append((x, y))

    def decide_reference(self, snapshot: Snapshot, kicked: bool) -> DefenseDecision:
        """:meth:`decide` in Python, step by step: the compiled core (:func:`_frame`, held
        to its own reference) and the targets of :mod:`fkmujoco.skills.defend`."""
        f, side = self.field, 1
        pose, vel, xy, bx, by, bvx, bvy = self._observe(snapshot, kicked)
        sx, sy = self._spot_xy
        gcx = self._goal_x
        # roles (goalie, interceptor, blockers, markers) and the marking: one compiled call
        prev_robot, prev_role, prev_mark = self._prev
        stages, all_obstacles, all_avoid, second_need, memo = self._stages_memo(sx, sy, kicked)
        om = self._opponent_memo
        if om is None or om[0] != self._kicker:
            opp = [i for i in YELLOW if i != self._kicker]
            om = self._opponent_memo = (self._kicker, opp, np.array(opp, dtype=np.int64))
        opponents = om[1]
        r_obs, half = self._frame_consts
        # the kernels read columns 0 and 1 of each row: the (12, 3) poses go in as they are
        ints, floats, n_blockers, n_marked = _frame(
            np.ascontiguousarray(pose), prev_robot, prev_role, prev_mark,
            self._n_blockers, memo[1], stages[1][1], second_need,
            om[2], self._pass_phases, self._shot_phases,
            self._measure_code, self.phi_max, sx, sy,
            bx, by, bool(kicked), self._legal, r_obs, gcx, half, *self._marking,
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
                pose[it, :2], vel[it, :2], snapshot.ball_xy, snapshot.ball_vel, True, f, side,
                self.rules, self.model,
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
            self._block_the_rest(
                rows, left_from, n_blockers, all_obstacles, all_avoid, bx, by, kicked
            )
        return DefenseDecision.of_rows(
            robots, codes, rows, TOUCH[1 if kicked else 0], ints[3 * nb : 4 * nb],
            ints[2 * nb : 3 * nb],
            self._kicker,
            arrays=(opponents, ints[4 * nb :], floats[n_opp : 2 * n_opp], floats[:n_opp]),
        )  # fmt: skip

    @staticmethod
    def _stage_xy(stages: list) -> np.ndarray:
        return np.array([stages[0][0][:2], stages[1][0][:2]])
