"""Pass scores: the registry, the built-in models, and how the episode uses them."""

import json
import math

import numpy as np
import pytest

from fkmujoco.errors import UserError
from fkmujoco.game import pass_scores
from fkmujoco.game.pass_score_models import (
    HeuristicPassScore,
    LogisticPassScore,
    UniformPassScore,
)
from fkmujoco.game.pass_scores import (
    FEATURES,
    TIME_CLIP,
    as_pass_score,
    make_pass_score,
    pass_score_name,
    pass_score_names,
    register_pass_score,
)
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
    assert {"heuristic", "calibrated", "uniform"} <= set(pass_score_names())
    assert as_pass_score(None) is None and as_pass_score(" Heuristic ") is None
    with pytest.raises(UserError, match="unknown pass score 'bogus'.*heuristic"):
        pass_score_name("bogus")
    with pytest.raises(UserError, match="already registered"):
        register_pass_score("uniform", UniformPassScore)
    with pytest.raises(UserError, match="lower case"):
        register_pass_score("Bad Name", UniformPassScore)
    with pytest.raises(UserError, match="has no score"):
        as_pass_score(object())


def test_a_user_score_is_used_by_name(request):
    """A script registers its own score; the kicker then maximises it (here: the
    open goal angle alone), by name, like a built-in."""

    class AngleOnly:
        name = "angle-only"

        def score(self, lane, slack, angle, shot, shot_quality):
            return np.where(np.isfinite(slack), angle, -1.0)

        def start_episode(self, rng):
            return self

    register_pass_score("angle-only", AngleOnly, replace=True)
    request.addfinalizer(lambda: pass_scores._FACTORIES.pop("angle-only", None))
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
        UniformPassScore().score(np.zeros(3), np.zeros(3), np.zeros(3), np.zeros(3))


def test_logistic_score_clips_and_refuses_unreachable_points():
    m = LogisticPassScore(0.1, (1.0, 2.0, 3.0, -0.5))
    lane = np.array([math.inf, 0.2, 10.0, -math.inf])
    slack = np.array([0.0, 0.1, 0.0, -math.inf])
    angle, shot = np.full(4, 0.2), np.full(4, 2.0)
    f = m.features(lane, slack, angle, shot)
    assert f[0, 0] == TIME_CLIP and f[2, 0] == TIME_CLIP and f[3, 0] == -TIME_CLIP
    p = m.score(lane, slack, angle, shot)
    z = 0.1 + 1.0 * 0.2 + 2.0 * 0.1 + 3.0 * 0.2 - 0.5 * 2.0
    assert p[1] == pytest.approx(1 / (1 + math.exp(-z)))
    assert p[0] == p[2] and p[3] == 0.0  # beyond the clip nothing changes; unreachable: 0
    with pytest.raises(UserError, match="not 6 numbers"):
        LogisticPassScore(float("nan"), (1.0, 2.0, 3.0, 4.0))


def test_logistic_from_json(tmp_path):
    path = tmp_path / "m.json"
    model = {"features": list(FEATURES), "intercept": -1.0, "coef": [1, 2, 3, -4], "clip": 0.5}
    path.write_text(json.dumps({"model": model}))
    m = LogisticPassScore.from_json(path)
    assert m.coef == (1.0, 2.0, 3.0, -4.0) and m.intercept == -1.0
    with pytest.raises(UserError, match="no calibrated pass score"):
        LogisticPassScore.from_json(tmp_path / "missing.json")
    path.write_text(json.dumps({"model": {**model, "features": ["lane"]}}))
    with pytest.raises(UserError, match="features"):
        LogisticPassScore.from_json(path)
    path.write_text("{}")
    with pytest.raises(UserError, match="not a pass score model"):
        LogisticPassScore.from_json(path)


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
