"""Pass scores: the registry, the built-in models, and how the episode uses them."""

import json
import math

import numpy as np
import pytest

from fkmujoco.errors import UserError
from fkmujoco.game.pass_score_models import (
    HeuristicPassScore,
    SplineLogisticPassScore,
    UniformPassScore,
    bspline_basis,
)
from fkmujoco.game.pass_scores import PASS_SCORES, as_pass_score, make_pass_score
from fkmujoco.game.receiver_choice import choose_receiver, score_points
from tests.test_game_receiver_choice import scene


@pytest.mark.parametrize("marked_first", [True, False])
def test_heuristic_object_gives_the_inline_bits(marked_first):
    """The object computes the same product in the same order as the inline default."""
    s, receivers, targets = scene(marked_first)
    inline = choose_receiver(s, receivers, targets)
    obj = choose_receiver(s, receivers, targets, pass_score=HeuristicPassScore())
    assert inline is not None and obj is not None
    assert (inline.robot, inline.score, inline.runner_up) == (obj.robot, obj.score, obj.runner_up)
    assert np.array_equal(inline.point, obj.point)


def test_names_and_errors():
    assert {"heuristic", "calibrated", "uniform"} <= set(PASS_SCORES)
    assert as_pass_score(None) is None and as_pass_score(" Heuristic ") is None
    with pytest.raises(UserError, match="unknown pass score 'bogus'.*heuristic"):
        PASS_SCORES.key("bogus")
    with pytest.raises(UserError, match="already registered"):
        PASS_SCORES.register("uniform", UniformPassScore)
    with pytest.raises(UserError, match="lower case"):
        PASS_SCORES.register("Bad Name", UniformPassScore)
    assert isinstance(make_pass_score("calibrated"), SplineLogisticPassScore)
    assert make_pass_score("calibrated") is make_pass_score("calibrated")  # read once
    with pytest.raises(UserError, match="has no score"):
        as_pass_score(object())


def test_a_user_score_is_used_by_name(request):
    """A script registers its own score; the kicker then maximises it (here: the
    open goal angle alone), by name, like a built-in."""

    class AngleOnly:
        name = "angle-only"

        def score(self, terms):
            return np.where(np.isfinite(terms["slack"]), terms["open_angle"], -1.0)

        def start_episode(self, rng):
            return self

    PASS_SCORES.register("angle-only", AngleOnly)
    request.addfinalizer(lambda: PASS_SCORES.unregister("angle-only"))
    s, receivers, targets = scene(True)
    c = choose_receiver(s, receivers, targets, pass_score=make_pass_score("angle-only"))
    terms = score_points(
        np.array([c.point]), s.ball_pos[:2], s.robot_pose[c.robot, :2], [0, 0],
        s.robot_pose[6:, :2], np.zeros((6, 2)),
    )  # fmt: skip
    assert c.score == pytest.approx(terms["angle"][0])
    assert c.score == pytest.approx(c.open_angle)


def test_uniform_is_fixed_per_episode_and_varies_between_them():
    s, receivers, targets = scene(True)
    picks = set()
    for seed in range(12):
        u = UniformPassScore().start_episode(np.random.default_rng(seed))
        first = choose_receiver(s, receivers, targets, pass_score=u)
        again = choose_receiver(s, receivers, targets, pass_score=u)
        assert first is not None and np.array_equal(first.point, again.point)
        picks.add((first.robot, tuple(np.round(first.point, 6))))
    assert len(picks) >= 6  # 12 draws over about 30 candidates
    with pytest.raises(UserError, match="start_episode"):
        UniformPassScore().score({"slack": np.zeros(3)})


def _fitted_pipeline(seed=0, n=600):
    from sklearn.linear_model import LogisticRegression
    from sklearn.preprocessing import SplineTransformer

    rng = np.random.default_rng(seed)
    x = np.c_[rng.uniform(-0.5, 0.5, n), rng.uniform(0.0, 0.4, n)]
    y = (rng.random(n) < 1 / (1 + np.exp(-(2 * x[:, 0] + 5 * x[:, 1] - 1)))).astype(int)
    spl = SplineTransformer(n_knots=5, degree=3, extrapolation="constant").fit(x)
    lr = LogisticRegression(C=1.0, max_iter=3000).fit(spl.transform(x), y)
    per = len(spl.bsplines_[0].t) - 4
    model = SplineLogisticPassScore(
        ("lane", "open_angle"),
        tuple(tuple(b.t) for b in spl.bsplines_),
        tuple(tuple(r) for r in lr.coef_[0].reshape(2, per)),
        float(lr.intercept_[0]),
    )
    return spl, lr, model


def test_bspline_basis_is_scikit_learns_including_beyond_the_range():
    spl, _, _ = _fitted_pipeline()
    x = np.r_[np.linspace(-1.0, 1.0, 101), -0.5, 0.5]  # in range, beyond it, the edges
    ours = bspline_basis(x, np.asarray(spl.bsplines_[0].t), 3)
    theirs = spl.transform(np.c_[x, np.full_like(x, 0.2)])[:, :7]
    np.testing.assert_allclose(ours, theirs, atol=1e-12)
    np.testing.assert_allclose(ours.sum(axis=1), 1.0)  # a partition of unity


def test_spline_score_is_the_fitted_pipelines_probability():
    spl, lr, model = _fitted_pipeline()
    rng = np.random.default_rng(1)
    lane = np.r_[rng.uniform(-0.8, 0.8, 50), np.inf, -np.inf]
    angle = rng.uniform(-0.1, 0.5, 52)
    slack = np.r_[np.zeros(51), -np.inf]
    p = model.score({"lane": lane, "open_angle": angle, "slack": slack})
    x = np.c_[np.clip(lane, -0.5, 0.5), angle]
    expect = lr.predict_proba(spl.transform(x))[:, 1]
    np.testing.assert_allclose(p[:51], expect[:51], rtol=1e-10)
    assert p[51] == 0.0  # a point the pass cannot reach


def test_spline_model_round_trips_and_refuses_bad_files(tmp_path):
    _, _, model = _fitted_pipeline()
    path = tmp_path / "m.json"
    path.write_text(json.dumps({"model": model.as_json()}))
    assert SplineLogisticPassScore.from_json(path) == model
    with pytest.raises(UserError, match="no calibrated pass score"):
        SplineLogisticPassScore.from_json(tmp_path / "missing.json")
    bad = model.as_json()
    bad["coef"] = bad["coef"][:1]
    path.write_text(json.dumps({"model": bad}))
    with pytest.raises(UserError, match="do not fit together"):
        SplineLogisticPassScore.from_json(path)
    path.write_text("{}")
    with pytest.raises(UserError, match="not a pass score model"):
        SplineLogisticPassScore.from_json(path)


def test_the_packaged_model_loads_and_rates_the_scene():
    """The committed calibration is readable, and rates every candidate in [0, 1)."""
    s, receivers, targets = scene(True)
    c = choose_receiver(s, receivers, targets, pass_score=make_pass_score("calibrated"))
    assert c is not None and 0.0 < c.score < 1.0


def test_episode_with_a_score_is_seeded_and_labelled():
    from fkmujoco.game.episode import run_episode

    a = run_episode("fk1", "time", (2.0, 1.0), 3, pass_score="uniform").info
    b = run_episode("fk1", "time", (2.0, 1.0), 3, pass_score="uniform").info
    plain = run_episode("fk1", "time", (2.0, 1.0), 3).info
    assert a["pass_scorer"] == "uniform" and "pass_scorer" not in plain
    for k in ("wall_seconds",):
        a.pop(k), b.pop(k)
    assert a == b  # the same seed, the same episode
    # the score's own stream leaves the episode's draws alone
    assert a["defense_latency_frames"] == plain["defense_latency_frames"]


def test_receive_turn():
    """From facing the ball to facing the goal centre (4.5, 0)."""
    from fkmujoco.game.receiver_choice import receive_turn

    px, py = np.array([1.0, 3.0, 3.0, 3.0]), np.array([0.0, 0.0, 1.5, -1.5])
    turn = receive_turn(px, py, 2.0, 0.0)
    # behind the ball: none; ahead of it: about; at (3, +-1.5): the ball 56.3 deg off the
    # -x axis one way, the goal 45 deg off the +x axis the other way
    side = 0.75 * math.pi - math.atan2(1.5, 1.0)
    np.testing.assert_allclose(turn, [0.0, math.pi, side, side], atol=1e-12)
