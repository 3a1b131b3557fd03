"""The compiled pass kinematics (:meth:`BallModel.fresh_passes`) against the numpy twins
:meth:`~BallModel.kick_speeds_for` and :meth:`~BallModel.times_to_distance`, bit for bit."""

from __future__ import annotations

import numpy as np
import pytest

from fkmujoco.skills.ball_model import DEFAULT_BALL_MODEL, BallModel

MODELS = (DEFAULT_BALL_MODEL, BallModel(slide_decel=2.0, roll_decel=0.4, switch_ratio=0.6))


@pytest.mark.parametrize("seed", range(12))
def test_fresh_passes_match_the_numpy_twins(seed):
    rng = np.random.default_rng(seed)
    model = MODELS[seed % 2]
    d = rng.uniform(0, 12, int(rng.integers(1, 200)))
    d[: len(d) // 5] = 0.0  # at the ball
    v_arrive = float(rng.choice([0.0, 1.0, 2.5, 5.0]))
    v_max = float(rng.choice([1.0, 3.0, 6.5, 10.0]))  # capped passes stop short: inf
    speed, t = model.fresh_passes(d, v_arrive, v_max)
    ref_speed = model.kick_speeds_for(d, v_arrive, v_max)
    ref_t = model.times_to_distance(d, ref_speed)
    assert speed.tobytes() == ref_speed.tobytes()
    assert t.tobytes() == ref_t.tobytes()
