"""Policies: every name runs, ties are broken by the seed, bad input is named."""

import numpy as np
import pytest

from fkmujoco.errors import UserError
from fkmujoco.learning.loop import GridSpots, run_experiment
from fkmujoco.learning.policies import PolicyConfig, argmax_tie, make_policy
from fkmujoco.learning.registry import POLICIES
from fkmujoco.learning.sources import SurrogateSource
from fkmujoco.learning.synthetic import synthetic_map

TRUTH = synthetic_map()


@pytest.mark.parametrize("name", list(POLICIES))
def test_every_policy_runs_and_returns_known_plans(name):
    exp = run_experiment(
        lambda: make_policy(name, TRUTH.plans, truth=TRUTH),
        SurrogateSource(TRUTH),
        GridSpots(TRUTH.points),
        runs=1,
        kicks=8,
        seed=5,
    )
    recs = exp.records[0]
    assert len(recs) == 8
    assert {r.plan for r in recs} <= set(TRUTH.plans)
    assert all(r.reward in (0, 1) and r.regret >= 0 for r in recs)


def test_oracle_has_zero_regret_and_best_fixed_is_constant():
    for name in ("oracle", "best-fixed"):
        exp = run_experiment(
            lambda n=name: make_policy(n, TRUTH.plans, truth=TRUTH),
            SurrogateSource(TRUTH),
            GridSpots(TRUTH.points),
            runs=2,
            kicks=15,
            seed=1,
        )
        recs = [r for run in exp.records for r in run]
        if name == "oracle":
            assert max(r.regret for r in recs) == 0.0
        else:
            assert {r.plan for r in recs} == {TRUTH.best_fixed_plan()}


def test_ties_are_broken_by_the_seeded_generator():
    # before any data every plan has the same UCB: the choice is the generator's
    firsts = []
    for seed in range(12):
        pol = make_policy("gp-ucb", TRUTH.plans)
        a = pol.select((2.0, 1.0), np.random.default_rng(seed))
        b = make_policy("gp-ucb", TRUTH.plans).select((2.0, 1.0), np.random.default_rng(seed))
        assert a == b
        firsts.append(a)
    assert len(set(firsts)) >= 3
    assert argmax_tie(np.array([0.1, 0.5, 0.2]), np.random.default_rng(0)) == 1


def test_ucb_uses_beta():
    # one plan tried and mediocre; with beta = 0 the untried plans' prior (0.3) is not
    # enough to beat a plan whose mean is above it, with a large beta the untried one wins
    plans = ("fk1", "fk2")
    rng = np.random.default_rng(0)
    greedy = make_policy("gp-ucb", plans, PolicyConfig(beta=0.0))
    explore = make_policy("gp-ucb", plans, PolicyConfig(beta=5.0))
    for pol in (greedy, explore):
        for _ in range(6):
            pol.update((2.0, 1.0), "fk1", 1)
        pol.update((2.0, 1.0), "fk1", 0)
    assert greedy.select((2.0, 1.0), rng) == "fk1"
    assert explore.select((2.0, 1.0), rng) == "fk2"


def test_schedule_beta_grows_with_t():
    pol = make_policy("gp-ucb-schedule", TRUTH.plans)
    b1 = pol.current_beta()
    for _ in range(50):
        pol.update((2.0, 1.0), "fk1", 0)
    assert pol.current_beta() > b1 > 3.0


@pytest.mark.parametrize(
    "kwargs, needle",
    [
        ({"name": "nope"}, "unknown policy 'nope'"),
        ({"name": "gp-ucb", "config": PolicyConfig(beta=-0.5)}, "beta -0.5 must be"),
        ({"name": "oracle"}, "policy 'oracle' needs the true reward map"),
    ],
)
def test_bad_policy_settings_named(kwargs, needle):
    with pytest.raises(UserError, match=needle):
        make_policy(plans=TRUTH.plans, **kwargs)


@pytest.mark.parametrize("name", ["gp-ucb", "ucb1", "linucb", "cgp-ucb", "gpc-ucb"])
def test_policies_validate_their_input(name):
    pol = make_policy(name, TRUTH.plans)
    rng = np.random.default_rng(0)
    with pytest.raises(UserError, match=r"\(0, -3.5\) is off the field"):
        pol.select((0.0, -3.5), rng)
    with pytest.raises(UserError, match="unknown plan 'fk0'"):
        pol.update((1.0, 1.0), "fk0", 1)
    with pytest.raises(UserError, match="reward -1 is not 0 or 1"):
        pol.update((1.0, 1.0), "fk1", -1)
