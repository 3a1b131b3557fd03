"""docs/reports/defense-audit.md: phi_max from the physics of the goalie's reach, and Combined with
it behaving as the paper's text says (Angle's measure for narrow angles, Time's for wide)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from fkmujoco.game.attack import RECEIVERS
from fkmujoco.game.defenses import PHI_MAX, RoleDefense, goalie_reach_angle, rank_threats
from fkmujoco.game.plans import default_plans
from fkmujoco.game.static_decisions import setup_snapshot
from fkmujoco.geometry import forward_left_grid

AIM_ERROR = math.radians(1.0)
"""1 sigma, the episode's pass-aim error (attack.PASS_AIM_NOISE), taken for a shot too."""


def test_phi_max_grounds():
    """The audit's table and PHI_MAX's 5 deg: the goalie's reach at the plans' median receiving
    distance plus two sigma of aim; fails if the constants it rests on move."""
    targets = np.vstack([p.targets for p in default_plans()])
    d = float(np.median(np.hypot(4.5 - targets[:, 0], targets[:, 1])))
    assert d == pytest.approx(1.91, abs=0.01)
    assert math.degrees(goalie_reach_angle(2.0)) == pytest.approx(3.1, abs=0.05)
    assert math.degrees(goalie_reach_angle(3.0)) == pytest.approx(6.4, abs=0.05)
    phi = goalie_reach_angle(d) + 2 * AIM_ERROR
    assert round(math.degrees(phi)) == round(math.degrees(PHI_MAX))


def _ranked(measure, times, angles):
    return rank_threats(measure, times, angles, phi_max=PHI_MAX)


@pytest.mark.parametrize("seed", range(20))
def test_combined_ranking_is_the_texts(seed):
    rng = np.random.default_rng(seed)
    ids = [1, 2, 3, 4, 5]
    times = {i: float(rng.uniform(0.5, 2.0)) for i in ids}
    narrow = {i: float(rng.uniform(0.0, 0.99)) * PHI_MAX for i in ids}
    wide = {i: PHI_MAX * float(rng.uniform(1.01, 4.0)) for i in ids}
    # every angle narrow: Angle's order; every angle wide: Time's
    assert _ranked("combined", times, narrow) == _ranked("angle", times, narrow)
    assert _ranked("combined", times, wide) == _ranked("time", times, wide)
    # mixed: the wide ones first, by time, then the narrow ones, by angle
    mixed = {i: (wide if i % 2 else narrow)[i] for i in ids}
    got = _ranked("combined", times, mixed)
    w = sorted((i for i in ids if mixed[i] > PHI_MAX), key=lambda i: times[i])
    n = sorted((i for i in ids if mixed[i] <= PHI_MAX), key=lambda i: -mixed[i])
    assert got == w + n


def _snapshot(plan, spot, at):
    return setup_snapshot(plan, spot, at_targets=at == "targets")


def test_combined_on_the_field_orders_narrow_by_angle_and_wide_by_time():
    """On the study's spots and plans (receivers at setup and at targets), fresh defenses
    on the same field: Combined's ranking is the wide opponents in Time's order, then the
    narrow ones in Angle's order (the same open angles for all three: the obstacles are
    the goalie, interceptor and blockers, whatever the measure). Both kinds must occur
    among the receivers, or the test says nothing."""
    narrow = wide = 0
    for plan in default_plans():
        for spot in forward_left_grid():
            for at in ("setup", "targets"):
                snap = _snapshot(plan, spot, at)
                dec = {
                    m: RoleDefense(m, phi_max=PHI_MAX).decide(snap, False)
                    for m in ("time", "angle", "combined")
                }
                ang = dec["combined"].threat_angle
                assert ang == pytest.approx(dec["angle"].threat_angle)
                is_wide = {i: a > PHI_MAX for i, a in ang.items()}
                by_time = [i for i in dec["time"].threats if is_wide[i]]
                by_angle = [i for i in dec["angle"].threats if not is_wide[i]]
                assert dec["combined"].threats == by_time + by_angle
                wide += sum(is_wide[r] for r in RECEIVERS if r in is_wide)
                narrow += sum(not is_wide[r] for r in RECEIVERS if r in is_wide)
    assert narrow >= 50 and wide >= 50, (narrow, wide)


def test_second_blocker_is_needed_where_a_shot_through_the_gap_beats_the_goalie():
    """The second blocker's threshold is the goalie's reach from the spot: it grows with
    the spot's distance from the goal (the audit's table), so far spots need a wider gap."""
    from fkmujoco.game.defenses import second_blocker_angle

    assert math.degrees(second_blocker_angle(2.0, 0.0)) == pytest.approx(4.7, abs=0.05)
    assert math.degrees(second_blocker_angle(1.5, 0.0)) == pytest.approx(6.4, abs=0.05)
    assert second_blocker_angle(0.0, 1.0) > second_blocker_angle(2.0, 1.0)
    assert goalie_reach_angle(0.2) == 0.0 and goalie_reach_angle(float("nan")) == 0.0
