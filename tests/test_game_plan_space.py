"""The plan search's space: 16 numbers, the projection every sample gets, the rules
that reject a sample, and the plans file a search writes."""

import tomllib

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fkmujoco.errors import UserError
from fkmujoco.game.plan_space import (
    PARAM_NAMES,
    SETUP_SEPARATION,
    TARGET_SEPARATION,
    PlanSpace,
    legal_point,
    plan_from_vector,
    plan_problem,
    plan_vector,
    point_problem,
)
from fkmujoco.game.plans import Plan, load_plans, parse_plans, plans_toml
from fkmujoco.geometry import forward_left_grid

PLANS = load_plans()


def test_sixteen_numbers_round_trip():
    assert len(PARAM_NAMES) == 16 and PARAM_NAMES[:4] == (
        "r1_setup_x", "r1_setup_y", "r1_target_x", "r1_target_y",
    )  # fmt: skip
    for p in PLANS:
        v = plan_vector(p)
        q = plan_from_vector(v, p.id)
        assert np.array_equal(q.setups, p.setups) and np.array_equal(q.targets, p.targets)
    with pytest.raises(UserError, match="16 finite numbers"):
        plan_from_vector([1.0] * 15, "x")


def test_hand_drawn_plans_keep_the_rules_and_are_their_spaces_centre():
    for p in PLANS:
        assert plan_problem(p) is None, p.id
        space = PlanSpace(p, 1.0)
        plan, why = space.propose(space.centre, p.id)
        assert why is None
        assert np.array_equal(plan_vector(plan), plan_vector(p))  # projection moves nothing
        lo, hi = zip(*space.bounds().values(), strict=True)
        assert np.allclose((np.array(lo) + np.array(hi)) / 2, plan_vector(p))


def test_projection_is_what_the_game_plays():
    """A point in the clearance is moved by the projection exactly where for_ball would
    move it at every kick, so the projected plan plays the same kicks as the raw one."""
    principled = load_plans("runs/plans-principled/plans.toml")
    pr5 = next(p for p in principled if p.id == "pr5")
    assert plan_problem(pr5) is not None  # a target 0.11 m from the defense area
    projected, why = PlanSpace(pr5, 0.5).propose(plan_vector(pr5), "pr5")
    assert why is None and plan_problem(projected) is None
    for ball in forward_left_grid():
        a, b = pr5.for_ball(ball), projected.for_ball(ball)
        assert np.abs(a.setups - b.setups).max() < 2e-3
        assert np.abs(a.targets - b.targets).max() < 2e-3


@settings(max_examples=300, deadline=None)
@given(st.lists(st.floats(-6.0, 6.0), min_size=16, max_size=16))
def test_every_sample_is_projected_to_legal_points_or_rejected_by_a_named_rule(values):
    space = PlanSpace(PLANS[0], 6.0)
    plan, why = space.propose(np.array(values), "x")
    for pts in (plan.setups, plan.targets):
        for p in pts:
            assert point_problem(p) is None
            assert np.allclose(p * 1000, np.round(p * 1000), atol=1e-6)  # millimetres
    if why is None:
        assert plan_problem(plan) is None
    else:
        assert "apart" in why
        d = min(
            float(np.hypot(*(a - b)))
            for pts in (plan.targets, plan.setups)
            for i, a in enumerate(pts)
            for b in pts[i + 1 :]
        )
        assert d < max(TARGET_SEPARATION, SETUP_SEPARATION)


def test_separation_rules_reject_with_the_receivers_named():
    p = PLANS[0]
    close = p.targets.copy()
    close[1] = close[0] + [0.3, 0.0]
    bad = Plan("x", "x", "", p.setups, close)
    assert plan_problem(bad) == ("targets of receivers 1 and 2 are 0.30 m apart (at least 0.70)")
    setups = p.setups.copy()
    setups[3] = setups[2] + [0.1, 0.0]
    assert "setups of receivers 3 and 4" in plan_problem(Plan("y", "y", "", setups, p.targets))


def test_legal_point_leaves_the_field_and_the_areas():
    for p in ([9.0, 9.0], [4.5, 0.0], [-4.4, 0.2], [4.0, 0.5]):
        assert point_problem(legal_point(p)) is None


def test_a_space_without_a_legal_plan_is_refused_and_a_bad_reach_too():
    p = PLANS[0]
    targets = p.targets.copy()
    targets[1] = targets[0] + [0.2, 0.0]
    crowded = Plan("crowded", "crowded", "", p.setups, targets)
    PlanSpace(crowded, 1.0).check()  # room enough to pull them apart
    with pytest.raises(UserError, match="admits no legal plan"):
        PlanSpace(crowded, 0.05).check(samples=200)
    for reach in (0, -1, float("nan"), 100.0):
        with pytest.raises(UserError, match="--reach"):
            PlanSpace(p, reach)


def test_plans_toml_reads_back_to_the_same_numbers():
    space = PlanSpace(PLANS[2], 1.0)
    rng = np.random.default_rng(3)
    designed = [
        space.propose(rng.uniform(space.centre - 1, space.centre + 1), f"d{k}", f"designed {k}")[0]
        for k in range(5)
    ]
    text = plans_toml(designed + PLANS, "a header\nof two lines")
    back = parse_plans(tomllib.loads(text), "written")
    assert text.startswith("# a header\n# of two lines\n")
    for a, b in zip(designed + PLANS, back, strict=True):
        assert (a.id, a.name, a.description) == (b.id, b.name, b.description)
        assert np.array_equal(a.setups, b.setups) and np.array_equal(a.targets, b.targets)
