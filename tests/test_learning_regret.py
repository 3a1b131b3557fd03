"""GP-UCB learns: regret falls, and beats random and UCB1 where the best plan moves."""

import numpy as np
import pytest

from fkmujoco.errors import UserError
from fkmujoco.learning.loop import GridSpots, KickRecord, run_experiment, run_online
from fkmujoco.learning.policies import make_policy
from fkmujoco.learning.regret import mean_ci95, regret
from fkmujoco.learning.sources import SurrogateSource
from fkmujoco.learning.synthetic import synthetic_map

TRUTH = synthetic_map()
RUNS, KICKS, WINDOW = 16, 100, 20


def regrets(name: str, seed: int = 11) -> np.ndarray:
    exp = run_experiment(
        lambda: make_policy(name, TRUTH.plans, truth=TRUTH),
        SurrogateSource(TRUTH),
        GridSpots(TRUTH.points),
        runs=RUNS,
        kicks=KICKS,
        seed=seed,
    )
    return exp.table()["regret"]


@pytest.fixture(scope="module")
def table():
    return {name: regrets(name) for name in ("gp-ucb", "random", "ucb1")}


def test_the_best_plan_depends_on_position():
    assert len(set(TRUTH.values.argmax(axis=1))) >= 4
    gap = TRUTH.values.max(axis=1).mean() - TRUTH.values.mean(axis=0).max()
    assert gap > 0.15  # a position-blind learner keeps at least this regret


def test_gp_ucb_regret_falls(table):
    r = table["gp-ucb"]
    first, last = r[:, :WINDOW].mean(), r[:, -WINDOW:].mean()
    assert last < 0.75 * first, (first, last)


def test_gp_ucb_beats_random_and_ucb1(table):
    gp = table["gp-ucb"][:, -WINDOW:].mean()
    for name in ("random", "ucb1"):
        other = table[name][:, -WINDOW:].mean()
        assert gp < 0.8 * other, (name, gp, other)


def test_regret_definition():
    s = TRUTH.points[0]
    r = TRUTH.values[0]
    out = regret(TRUTH, s, "fk1")
    assert out["regret"] == pytest.approx(r.max() - r[0])
    assert out["rbar_optimal"] == pytest.approx(r.max())
    assert out["optimal_plan"] == TRUTH.plans[int(r.argmax())]


def test_ci95_is_1_96_sd_over_sqrt_r():
    v = np.array([[0.0, 1.0], [1.0, 1.0], [2.0, 1.0], [3.0, 1.0]])
    mean, ci = mean_ci95(v)
    np.testing.assert_allclose(mean, [1.5, 1.0])
    np.testing.assert_allclose(ci, [1.96 * np.std([0, 1, 2, 3], ddof=1) / 2, 0.0])


def _one_run(kicks, history=(), on_kick=None):
    return run_online(
        make_policy("gp-ucb", TRUTH.plans),
        SurrogateSource(TRUTH),
        GridSpots(TRUTH.points),
        kicks,
        seed=4,
        run=2,
        truth=TRUTH,
        history=history,
        on_kick=on_kick,
    )


def test_same_seed_same_records_and_resume_is_exact():
    full = _one_run(12)
    assert full == _one_run(12)
    seen: list[KickRecord] = []
    resumed = _one_run(12, history=full[:5], on_kick=seen.append)
    assert resumed == full
    assert [r.kick for r in seen] == list(range(5, 12))


def test_bad_reward_from_a_source_is_named():
    def source(spot, plan, rng):
        return 0.5

    with pytest.raises(UserError, match="reward 0.5 is not 0 or 1"):
        run_online(make_policy("random", TRUTH.plans), source, GridSpots(TRUTH.points), 3, seed=0)
