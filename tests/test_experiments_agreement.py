"""The statistics of a replay elsewhere (fkmujoco.experiments.agreement): McNemar per
cell, the sign test, the pooled test and Holm, and a verdict at its stated level."""

import random

import pytest
from scipy.stats import binomtest

from fkmujoco.experiments.agreement import agreement, holm, mcnemar_p, pooled_test


def _replay(rng: random.Random, cells: int, kicks: int, changed: float, shift=lambda c: 0.0):
    """Paired (study, replay) kicks: each kick of a cell is a goal with the cell's rate;
    a ``changed`` share of them is played again independently (chaos on another CPU),
    at the rate moved by ``shift(cell)``."""
    pairs = []
    for c in range(cells):
        rate = rng.uniform(0.1, 0.9)
        for _ in range(kicks):
            old = int(rng.random() < rate)
            new = int(rng.random() < min(1.0, max(0.0, rate + shift(c))))
            pairs.append(
                (f"fk{c % 6 + 1}", float(c // 6), 0.5, old, new if rng.random() < changed else old)
            )
    return pairs


def test_identical_kicks_agree_and_each_cell_is_counted():
    pairs = [("fk1", 1.0, 0.5, r, r) for r in (0, 1, 1)] + [("fk2", 1.0, 0.5, 0, 0)]
    a = agreement(pairs)
    assert a.consistent and (a.within, len(a.cells), a.lost, a.gained) == (2, 2, 0, 0)
    assert a.verdict.startswith("statistically consistent: 2 of 2 cells within their 95 %")
    (c1, c2) = a.cells
    assert (c1.plan, c1.kicks, c1.study_goals, c1.replay_goals, c1.p_value) == ("fk1", 3, 2, 2, 1)


def test_the_per_cell_test_is_mcnemars_exact_test():
    assert mcnemar_p(0, 0) == 1.0
    assert mcnemar_p(7, 0) == pytest.approx(2 * 0.5**7)
    assert mcnemar_p(3, 9) == pytest.approx(binomtest(3, 12, 0.5).pvalue)


def test_holm_steps_down():
    assert holm([0.01, 0.04, 0.03], 0.05) == [True, False, False]
    assert holm([0.001, 0.02, 0.03], 0.05) == [True, True, True]


def test_a_consistent_replay_is_called_inconsistent_at_most_at_the_stated_level():
    rng = random.Random(1)
    calls = [agreement(_replay(rng, 24, 8, 0.4), seed=k, draws=1000).consistent for k in range(150)]
    assert sum(not c for c in calls) / len(calls) <= 0.09  # alpha 0.05, its noise at n=150


def test_a_moved_goal_rate_and_one_moved_cell_are_caught():
    rng = random.Random(2)
    everywhere = agreement(_replay(rng, 48, 10, 0.5, lambda c: -0.25), draws=2000)
    assert not everywhere.consistent and everywhere.sign_p_value < 0.05 / 3
    assert everywhere.lost > everywhere.gained
    one = [(p, x, y, 1, 0) for p, x, y in [("fk3", 9.0, 0.5)] * 20]
    quiet = agreement([*_replay(rng, 48, 4, 0.0), *one], draws=2000)
    assert not quiet.consistent
    assert [(c["plan"], c["x"]) for c in quiet.holm_differing] == [("fk3", 9.0)]


def test_the_pooled_test_is_exact_for_small_cells():
    """One changed kick a cell carries no evidence: T is then fixed, p = 1."""
    assert pooled_test([(1, 0)] * 30, draws=500)[1] == 1.0
    t, p = pooled_test([(6, 0)] * 10, draws=2000)
    assert t == 60 and p < 0.001
