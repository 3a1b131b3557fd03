"""The shot-blocking variants (docs/reports/defense-audit.md, change 4): the same roles and
ranking as the paper's defenses, with blockers and markers placed out from the goal as
the derived open code places them (``defend.SHOT_BLOCK_BLOCKER``, ``SHOT_BLOCK_MARKER``)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from fkmujoco.constants import FIELD_2015
from fkmujoco.game.defenses import make_defense
from fkmujoco.game.defenses.decision import BLOCKER, MARKER
from fkmujoco.skills import defend
from fkmujoco.state import Snapshot

GX = FIELD_2015.half_length
LEGAL_NEAR_GOAL = 1.3
"""m from the goal centre: a non-goalie target is pushed out of the defense area to
about here (the 1 m area plus its margin, measured from the goal centre)."""


def _setup(spot: tuple[float, float]) -> Snapshot:
    """Attackers spread in front of the goal, the defenders near their goal, at rest."""
    pose = np.zeros((12, 3))
    pose[:6, :2] = [
        [spot[0] - 0.2, spot[1]], [2.6, -0.8], [3.0, 0.9], [2.2, 0.2], [1.4, -1.6], [-2.0, 0.0],
    ]  # fmt: skip
    pose[6:, :2] = [[4.2, 0.0], [3.6, 0.6], [3.6, -0.6], [3.3, 1.2], [3.3, -1.2], [3.0, 0.0]]
    ball = np.array([spot[0], spot[1], 0.0215])
    return Snapshot(0.0, pose, np.zeros((12, 3)), ball, np.zeros(3))


def _targets(name: str, spot: tuple[float, float]) -> dict[str, list]:
    d = make_defense(name)
    out: dict[str, list] = {BLOCKER: [], MARKER: []}
    for a in d.decide(_setup(spot), False).assignments.values():
        if a.role in out:
            out[a.role].append((a.target[:2].copy(), a.marked))
    return out


@pytest.mark.parametrize("measure", ["time", "angle", "combined"])
def test_the_variant_keeps_the_roles_and_moves_the_places(measure):
    spot = (2.0, 1.0)
    base, var = _targets(measure, spot), _targets(f"{measure}-shotblock", spot)
    assert len(base[BLOCKER]) == len(var[BLOCKER]) >= 1
    # markers mark the same opponents (the ranking is the defense's, not the variant's)
    assert sorted(m for _, m in base[MARKER]) == sorted(m for _, m in var[MARKER])
    # blockers: near the ball in the paper's defenses, out from the goal in the variant
    # (31 % of the way, or just outside the defense area where that is inside it)
    frac, cap = defend.SHOT_BLOCK_BLOCKER
    ball_to_goal = math.hypot(GX - spot[0], spot[1])
    for (b, _), (v, _) in zip(base[BLOCKER], var[BLOCKER], strict=True):
        b_goal, v_goal = math.hypot(GX - b[0], b[1]), math.hypot(GX - v[0], v[1])
        assert math.hypot(b[0] - spot[0], b[1] - spot[1]) <= defend.BLOCKER_MAX_DISTANCE
        assert v_goal < b_goal - 0.4
        assert v_goal <= max(min(frac * ball_to_goal, cap), LEGAL_NEAR_GOAL)
    # markers: 0.30 m goal-side of their opponent, or 55 % of the way out from the goal
    snap = _setup(spot)
    frac, cap = defend.SHOT_BLOCK_MARKER
    by_mark = {m: t for t, m in var[MARKER]}
    for bt, m in base[MARKER]:
        ox, oy = snap.robot_pose[m, :2]
        n = math.hypot(GX - ox, oy)
        vt = by_mark[m]
        assert math.hypot(bt[0] - ox, bt[1] - oy) <= defend.MARK_DISTANCE + 1e-9
        v_goal = math.hypot(GX - vt[0], vt[1])
        assert v_goal <= max(min(frac * n, cap), LEGAL_NEAR_GOAL) + 1e-9
        assert math.hypot(vt[0] - ox, vt[1] - oy) > defend.MARK_DISTANCE


def test_the_paper_defenses_are_unchanged_by_the_variant_setting():
    d = make_defense("time")
    assert not d.shot_blocking
    assert d._marking[1] == (defend.MARK_DISTANCE, 0.0, math.inf)
    variant = make_defense("time-shotblock")._marking[1]
    assert variant == (defend.MARK_DISTANCE, *defend.SHOT_BLOCK_MARKER)
