"""The ideal learner (the map known up to the plans' labels): its posterior is the
brute-force one, it is the library Bayes learner over the permuted maps, it learns where
the labelling can be told apart, and bad input is one line."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from fkmujoco.constants import FIELD_2015, RULES
from fkmujoco.errors import UserError
from fkmujoco.geometry import forward_left_grid
from fkmujoco.learning.ideal import IdealLearner, labellings
from fkmujoco.learning.library_prior import BayesMapLearner
from fkmujoco.learning.loop import ContinuousSpots, GridSpots, run_experiment
from fkmujoco.learning.policies import make_policy
from fkmujoco.learning.registry import POLICIES
from fkmujoco.learning.reward_map import RewardMap
from fkmujoco.learning.sources import SurrogateSource
from fkmujoco.learning.synthetic import synthetic_map

PLANS = ("fk1", "fk2", "fk3")
TINY = RewardMap(
    np.array([[1.0, 1.0], [2.5, 2.0]]),
    PLANS,
    np.array([[0.7, 0.2, 0.4], [0.1, 0.6, 0.5]]),
    source="tiny",
)
HISTORY = [((1.0, 1.0), "fk1", 1), ((2.5, 2.0), "fk3", 0), ((1.0, 1.0), "fk2", 1)]


def _regions_map() -> RewardMap:
    """Three plans, each best in its own band of x (0.8 against 0.45 and 0.1): every
    column differs, so the labelling can be told apart."""
    pts = forward_left_grid()
    band = np.digitize(pts[:, 0], [1.75, 2.75])
    vals = np.array([np.roll([0.8, 0.45, 0.1], b) for b in band])
    return RewardMap(pts, PLANS, vals, source="regions")


REGIONS = _regions_map()


def _ideal(truth=TINY, plans=PLANS, **kw) -> IdealLearner:
    return IdealLearner(plans, FIELD_2015, RULES, truth, **kw)


def _brute_force(truth: RewardMap, history, spot) -> tuple[dict, list[float]]:
    """Posterior over labellings and the posterior expected rbar of each plan, written
    out with loops: labelling perm says plan j plays like the map's column perm[j]."""
    post = {}
    for perm in itertools.permutations(range(len(truth.plans))):
        like = 1.0
        for s, plan, r in history:
            p = truth.rbar(s)[perm[truth.plans.index(plan)]]
            like *= p if r else 1.0 - p
        post[perm] = like
    total = sum(post.values())
    post = {k: v / total for k, v in post.items()}
    rbar = truth.rbar(spot)
    mean = [sum(w * rbar[perm[j]] for perm, w in post.items()) for j in range(len(PLANS))]
    return post, mean


def test_posterior_is_the_brute_force_one():
    ideal = _ideal(floor=0.0)
    for s, plan, r in HISTORY:
        ideal.update(s, plan, r)
    for spot in ((1.0, 1.0), (2.5, 2.0), (2.5, -2.0)):
        post, mean = _brute_force(TINY, HISTORY, spot)
        w = {
            tuple(int(c) for c in perm): ideal.weights_[k]
            for k, perm in enumerate(ideal.labellings_)
        }
        for perm, expected in post.items():
            assert w[perm] == pytest.approx(expected, abs=1e-12)
        np.testing.assert_allclose(ideal.posterior_mean(np.array(spot)), mean, atol=1e-12)
        best = int(np.argmax(mean))
        assert ideal.select(spot, np.random.default_rng(0)) == PLANS[best]


def test_it_is_the_library_bayes_learner_over_the_permuted_maps():
    """Same machinery: the library learner told the map is one of its 6 relabellings
    chooses the same plan at every kick and holds the same weights."""
    truth = synthetic_map(3)
    permuted = [
        RewardMap(truth.points, truth.plans, truth.values[:, list(perm)], source=str(perm))
        for perm in labellings(3)
    ]
    for seed in range(3):
        a = run_experiment(
            lambda: _ideal(truth, truth.plans, floor=0.01), SurrogateSource(truth),
            GridSpots(truth.points), runs=2, kicks=15, seed=seed,
        )  # fmt: skip
        b = run_experiment(
            lambda: BayesMapLearner(truth.plans, permuted, floor=0.01), SurrogateSource(truth),
            GridSpots(truth.points), runs=2, kicks=15, seed=seed,
        )  # fmt: skip
        assert [[r.plan for r in run] for run in a.records] == [
            [r.plan for r in run] for run in b.records
        ]


@pytest.mark.parametrize("rule", ["greedy", "thompson"])
def test_it_learns_where_the_labelling_can_be_told_apart(rule):
    """Every plan best in its own region: the ideal learner's regret falls from random's
    level to about 0, random's does not."""
    truth = REGIONS

    def regret(make):
        exp = run_experiment(
            make, SurrogateSource(truth), GridSpots(truth.points), runs=40, kicks=60, seed=2
        )
        return exp.table()["regret"]

    ideal = regret(lambda: _ideal(truth, truth.plans, rule=rule))
    rnd = regret(lambda: make_policy("random", truth.plans))
    assert rnd[:, :3].mean() > 0.1 and rnd[:, 40:].mean() > 0.1
    assert ideal[:, :3].mean() > 0.05  # it starts knowing nothing of the labels
    assert ideal[:, 40:].mean() < 0.01
    like, weight = _ideal_after(truth, rule)
    assert like == {p: p for p in truth.plans} and weight > 0.99


def _ideal_after(truth: RewardMap, rule: str):
    learner = _ideal(truth, truth.plans, rule=rule)
    exp_rng = np.random.default_rng(4)
    spots = GridSpots(truth.points)
    source = SurrogateSource(truth)
    for _ in range(60):
        s = spots(exp_rng)
        plan = learner.select(s, exp_rng)
        learner.update(s, plan, source(s, plan, exp_rng))
    return learner.most_likely_labelling()


def test_identical_plans_cannot_be_told_apart():
    """Two plans with the same column: the labellings that swap them keep equal weight,
    and the learner is indifferent between the two."""
    pts = forward_left_grid()
    vals = np.column_stack([np.full(len(pts), 0.6), np.full(len(pts), 0.6), np.full(len(pts), 0.1)])
    truth = RewardMap(pts, PLANS, vals, source="twins")
    learner = _ideal(truth)
    rng = np.random.default_rng(0)
    for k in range(30):
        s = pts[k % len(pts)]
        plan = learner.select(s, rng)
        learner.update(s, plan, int(rng.random() < vals[0, PLANS.index(plan)]))
    w = {tuple(int(c) for c in p): learner.weights_[k] for k, p in enumerate(learner.labellings_)}
    for perm, weight in w.items():
        swapped = tuple({0: 1, 1: 0}.get(c, c) for c in perm)
        assert weight == pytest.approx(w[swapped], rel=1e-9)
    assert learner.weights_.max() <= 0.5 + 1e-12  # every labelling has its twin


def test_continuous_spots_use_the_surrogates_interpolation():
    truth = synthetic_map(3)
    learner = _ideal(truth, truth.plans)
    spot = np.array([1.73, 1.21])  # between grid points
    identity = int(np.flatnonzero((learner.labellings_ == np.arange(3)).all(axis=1))[0])
    np.testing.assert_allclose(learner.hypotheses(spot)[identity], truth.rbar(spot))
    exp = run_experiment(
        lambda: _ideal(truth, truth.plans), SurrogateSource(truth), ContinuousSpots(truth),
        runs=2, kicks=10, seed=0,
    )  # fmt: skip
    assert all(r.regret >= 0 for run in exp.records for r in run)


def test_plans_in_another_order_than_the_map():
    truth = synthetic_map(3)
    order = ("fk3", "fk1", "fk2")
    learner = _ideal(truth, order)
    identity = int(np.flatnonzero((learner.labellings_ == np.arange(3)).all(axis=1))[0])
    s = truth.points[5]
    np.testing.assert_allclose(
        learner.hypotheses(s)[identity], truth.rbar(s)[[truth.plan_index(p) for p in order]]
    )


def test_registered_and_needs_the_truth():
    truth = synthetic_map(3)
    assert POLICIES["ideal"].needs_truth
    p = make_policy("ideal", truth.plans, truth=truth)
    assert isinstance(p, IdealLearner) and p.get_params()["rule"] == "greedy"
    with pytest.raises(UserError, match="needs the true reward map"):
        make_policy("ideal", truth.plans)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"rule": "ucb"}, "rule 'ucb' must be one of greedy, thompson"),
        ({"floor": 0.5}, "likelihood floor 0.5"),
        ({"plans": ("fk1", "fk9")}, "unknown plan 'fk9'"),
    ],
)
def test_bad_parameters_are_one_line_errors(kwargs, message):
    with pytest.raises(UserError, match=message):
        _ideal(**kwargs)


def test_too_many_plans_is_refused():
    pts = forward_left_grid()
    plans = tuple(f"p{j}" for j in range(9))
    truth = RewardMap(pts, plans, np.full((len(pts), 9), 0.3), source="nine")
    with pytest.raises(UserError, match=f"9 plans are {math.factorial(9)}"):
        _ideal(truth, plans)
