"""Readable Python statements of the role core's compiled frame (:func:`roles._frame`).

The compiled frame decides, at every frame, who is goalie, interceptor, blocker and
marker, ranks the opponents and pairs markers with them, in one call with 25
positional arguments and its results packed into two arrays. :func:`role_frame_reference`
is the same decision written for reading: the rules of :mod:`.roles` one after the
other, with Python lists, ``sorted`` and ``itertools.permutations``; a test holds the
kernel to it bit for bit on the inputs of real episodes
(``tests/test_game_defense_reference.py``). It calls the compiled primitives whose own
tests hold them to their references (the ball model's time to a distance, the open
goal angle, the marker's target) and reimplements everything the frame decides.

Distances use ``np.hypot`` (libm's hypot, as in compiled code; Python's own
``math.hypot`` rounds differently in rare cases).
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np

from fkmujoco.game.defenses import threats
from fkmujoco.geometry import widest_angle
from fkmujoco.skills.ball_model import time_to_distance_at
from fkmujoco.skills.defend import marker_target_k

GOALIE, INTERCEPTOR, BLOCKER, MARKER = 0, 1, 2, 3
"""The role codes of the frame's ``roles`` (those left unpaired block: code 2)."""


def _dist(ax: float, ay: float, bx: float, by: float) -> float:
    return float(np.hypot(ax - bx, ay - by))


def sticky_choice(
    cost: list[float], free: list[bool], prev_robot: list[int], prev_role: list[int], role: int,
    hyst: float,
) -> int:  # fmt: skip
    """:func:`~.stability.sticky_choice`: the free robot of least cost (the first of equals),
    unless last frame's holder of ``role`` is free and within ``hyst`` of it."""
    best = min((i for i in range(len(cost)) if free[i]), key=lambda i: cost[i])
    for i, r in zip(prev_robot, prev_role, strict=True):
        if r == role and free[i] and cost[i] <= cost[best] + hyst:
            return i
    return best


def rank_reference(
    times: list[float], angles: list[float], incumbent: list[bool], measure: int, phi_max: float
) -> list[int]:
    """:func:`~.threats.threat_order`: positions most threatening first; a stable sort, so equal
    keys keep robot order. Time: quicker first. Angle: wider first. Combined: those
    wider than ``phi_max`` by time, then the rest by angle. Incumbents get the
    hysteresis bonus."""
    keys = []
    for t, a, inc in zip(times, angles, incumbent, strict=True):
        if inc:
            t, a = t - threats.THREAT_TIME_HYSTERESIS, a + threats.THREAT_ANGLE_HYSTERESIS
        if measure == 0 or (measure == 2 and a > phi_max):
            keys.append((0, t))
        else:
            keys.append((1 if measure == 2 else 0, -a))
    return sorted(range(len(times)), key=lambda i: keys[i])


@dataclass
class RoleFrame:
    """The frame's decision, unpacked: ``robots`` in role order (goalie, interceptor,
    blockers, paired markers by rank, unpaired markers), their role codes, marked
    opponents (-1 none) and threat ranks (-1 none); the opponents' ranking (positions
    in ``opponents``), open angles and threat times; the paired markers' targets."""

    robots: list[int]
    roles: list[int]
    marks: list[int]
    ranks: list[int]
    order: list[int]
    angles: list[float]
    times: list[float]
    targets: list[tuple[float, float, float]]
    n_blockers: int
    n_marked: int


def role_frame_reference(
    xy, prev_robot, prev_role, prev_mark, n_blockers_before, stage_xy, second_gap, second_need,
    opponents, tp, ts, measure, phi_max, sx, sy, bx, by, kicked, legal, r, gx, half, hyst,
    mark_standoff,
) -> RoleFrame:  # fmt: skip
    """:func:`~.roles._frame` (same arguments) in plain Python; see the module docstring."""
    pos = [(float(p[0]), float(p[1])) for p in np.asarray(xy)]
    blue = list(range(6, len(pos)))
    opp = [int(o) for o in opponents]
    prev = [int(i) - 6 for i in prev_robot]  # last frame's robots as blue indices
    prev_role = [int(c) for c in prev_role]
    free = [True] * len(blue)

    def pick(cost: list[float], role: int) -> int:
        i = sticky_choice(cost, free, prev, prev_role, role, hyst)
        free[i] = False
        return i

    # threat times: a pass from the spot x^b, then a shot at the goal centre (gx, 0)
    times = [
        time_to_distance_at(_dist(*pos[o], sx, sy), tp)
        + time_to_distance_at(_dist(gx, 0.0, *pos[o]), ts)
        for o in opp
    ]
    # 1. goalie: closest to the goal centre; 2. interceptor: closest to the ball
    chosen = [pick([_dist(*pos[b], gx, 0.0) for b in blue], GOALIE)]
    chosen.append(pick([_dist(*pos[b], bx, by) for b in blue], INTERCEPTOR))
    # 3. blockers: the first always; the second while the gap it would close is wide
    n_blockers = 0
    while len(chosen) < len(blue) and n_blockers < 2:
        if n_blockers == 1:
            need = second_need * (0.5 if n_blockers_before >= 2 else 1.0)
            if second_gap <= need:
                break
        tx, ty = float(stage_xy[n_blockers, 0]), float(stage_xy[n_blockers, 1])
        chosen.append(pick([_dist(*pos[b], tx, ty) for b in blue], BLOCKER))
        n_blockers += 1
    chosen = [6 + i for i in chosen]
    markers = [6 + i for i in range(len(blue)) if free[i]]
    # open angles past the goalie, the interceptor and the blockers
    obs = np.array([pos[c] for c in chosen])
    angles = [widest_angle(*pos[o], obs, r, gx, half, 1) for o in opp]
    # who was marked last frame, and which marker marked whom
    marked_before = [False] * len(opp)
    incumbent = [-1] * len(markers)
    for robot, mark in zip(prev_robot, prev_mark, strict=True):
        if mark >= 0:
            marked_before = [m or o == mark for m, o in zip(marked_before, opp, strict=True)]
            incumbent = [
                int(mark) if mk == robot else inc
                for mk, inc in zip(markers, incumbent, strict=True)
            ]
    order = rank_reference(times, angles, marked_before, measure, phi_max)
    k = min(len(markers), len(opp))
    ranked = [opp[q] for q in order[:k]]
    # 4. markers: goal-side targets of the k most threatening, and the pairing of least
    # travel (a kept pairing saves hyst; a later one must be better by 1e-9)
    targets = [marker_target_k(*pos[o], bx, by, kicked, mark_standoff, 1, legal) for o in ranked]
    best, best_cost = None, np.inf
    for perm in itertools.permutations(range(len(markers)), k):
        cost = 0.0
        for j, m in enumerate(perm):
            cost += _dist(*pos[markers[m]], targets[j][0], targets[j][1])
            if incumbent[m] == ranked[j]:
                cost -= hyst
        if best is None or cost < best_cost - 1e-9:
            best, best_cost = perm, cost
    best = best if best is not None else ()
    unpaired = [m for i, m in enumerate(markers) if i not in best]
    n = len(chosen)
    return RoleFrame(
        robots=chosen + [markers[m] for m in best] + unpaired,
        roles=[GOALIE, INTERCEPTOR] + [BLOCKER] * (n - 2) + [MARKER] * k
        + [BLOCKER] * len(unpaired),
        marks=[-1] * n + ranked + [-1] * len(unpaired),
        ranks=[-1] * n + list(range(1, k + 1)) + [-1] * len(unpaired),
        order=order,
        angles=angles,
        times=times,
        targets=[tuple(float(v) for v in t) for t in targets],
        n_blockers=n_blockers,
        n_marked=k,
    )  # fmt: skip


def unpack_frame(
    ints: np.ndarray, floats: np.ndarray, n_blockers: int, k: int, n_opp: int
) -> RoleFrame:
    """The compiled frame's packed output as a :class:`RoleFrame`."""
    nb = (len(ints) - n_opp) // 4
    f = floats.tolist()
    return RoleFrame(
        robots=ints[:nb].tolist(),
        roles=ints[nb : 2 * nb].tolist(),
        marks=ints[2 * nb : 3 * nb].tolist(),
        ranks=ints[3 * nb : 4 * nb].tolist(),
        order=ints[4 * nb :].tolist(),
        angles=f[:n_opp],
        times=f[n_opp : 2 * n_opp],
        targets=[tuple(f[2 * n_opp + 3 * q : 2 * n_opp + 3 * q + 3]) for q in range(k)],
        n_blockers=int(n_blockers),
        n_marked=int(k),
    )
