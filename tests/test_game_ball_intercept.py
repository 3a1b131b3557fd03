"""Ball model and intercept: closed forms against the two-phase constants."""

import math

import numpy as np
import pytest

from fkmujoco.constants import BALL, GRAVITY, RULES
from fkmujoco.skills.ball_model import DEFAULT_BALL_MODEL as M
from fkmujoco.skills.ball_model import BallModel
from fkmujoco.skills.intercept import BALL_REACH, intercept, time_to_reach


def test_constants_match_two_phase_model():
    assert M.slide_decel == pytest.approx(BALL.sliding_friction * GRAVITY)
    assert M.switch_ratio == pytest.approx(1 / (1 + BALL.inertia_factor))
    expected = GRAVITY * BALL.rolling_friction / ((1 + BALL.inertia_factor) * BALL.radius)
    assert M.roll_decel == pytest.approx(expected)
    assert 0.25 <= M.roll_decel <= 0.50  # the measured carpet range (ssl-facts)


def test_stopping_distance_five_metres_per_second():
    # two phases: slide down to the switch speed, then roll (ssl-facts: ~20-24 m, ~13 s)
    vs = 5.0 * M.switch_ratio
    d = (25.0 - vs**2) / (2 * M.slide_decel) + vs**2 / (2 * M.roll_decel)
    assert M.stopping_distance(5.0) == pytest.approx(d)
    assert 18.0 < M.stopping_distance(5.0) < 25.0
    assert 11.0 < M.stop_time(5.0) < 14.0
    # rolling only goes much further than slide + roll
    assert M.stopping_distance(5.0, fresh=False) > M.stopping_distance(5.0) + 10


def test_switch_speed_choices():
    assert M.switch_speed(6.0) == pytest.approx(6.0 * M.switch_ratio)
    assert M.switch_speed(3.0, fresh=False) == 3.0
    assert M.switch_speed(5.0, fresh=False, kick_speed=6.0) == pytest.approx(6.0 * M.switch_ratio)
    assert M.switch_speed(3.0, fresh=False, kick_speed=6.0) == pytest.approx(3.0)


def test_speed_and_distance_are_consistent():
    t = np.linspace(0, 15, 3001)
    d = M.distance_at(t, 6.0)
    v = M.speed_at(t, 6.0)
    assert np.all(np.diff(d) >= -1e-12)
    # speed is the derivative of distance
    dv = np.gradient(d, t)
    assert np.allclose(dv[1:-1], v[1:-1], atol=0.02)
    # sliding phase decelerates at mu g, rolling at the small rate
    assert (v[0] - v[50]) / (t[50] - t[0]) == pytest.approx(M.slide_decel, rel=1e-6)
    late = (t > 2) & (v > 0.1)
    assert np.allclose(-np.gradient(v[late], t[late]), M.roll_decel, rtol=1e-3)


@pytest.mark.parametrize("d,v", [(0.5, 3.0), (2.0, 2.5), (3.0, 0.5), (4.0, 0.0), (1.0, 5.0)])
def test_kick_speed_inversion(d, v):
    v0 = M.kick_speed_for(d, v)
    assert v0 <= RULES.max_ball_speed
    assert M.speed_at_distance(d, v0) == pytest.approx(v, abs=1e-6)
    assert M.distance_at(M.time_to_distance(d, v0), v0) == pytest.approx(d, abs=1e-6)


def test_kick_speed_is_capped():
    v0 = M.kick_speed_for(6.0, 7.0)
    assert v0 == RULES.max_ball_speed
    assert M.speed_at_distance(6.0, v0) < 7.0


def test_time_to_distance_beyond_stop_is_inf():
    assert math.isinf(M.time_to_distance(M.stopping_distance(2.0) + 0.1, 2.0))
    assert M.time_to_distance(0.0, 2.0) == 0.0


def test_predict_direction_and_stationary():
    p, v = M.predict([1.0, 1.0, 0.02], [0.0, -2.0, 0.0], np.array([0.0, 0.5]))
    assert p[0] == pytest.approx([1.0, 1.0])
    assert p[1, 0] == pytest.approx(1.0) and p[1, 1] < 1.0
    p, v = M.predict([1.0, 1.0], [0.0, 0.0], 3.0)
    assert p == pytest.approx([1.0, 1.0]) and np.all(v == 0)


def test_other_parameters_change_the_model():
    slow = BallModel.from_params(g=GRAVITY * 2)
    assert slow.stopping_distance(5.0) < M.stopping_distance(5.0)


def test_time_to_reach_trapezoid():
    t = time_to_reach([0, 0], [0, 0], np.array([[1.0, 0.0], [4.0, 0.0]]), v_max=2.0, a_max=2.0)
    # 1 m: accelerate the whole way (ramp to 2 m/s needs 1 m): sqrt(2 d / a) = 1 s
    assert t[0] == pytest.approx(1.0)
    # 4 m: 1 s ramp over 1 m, then 3 m at 2 m/s
    assert t[1] == pytest.approx(2.5)
    # moving away costs time, moving toward saves it
    away = time_to_reach([0, 0], [-1, 0], [1.0, 0.0], 2.0, 2.0)
    toward = time_to_reach([0, 0], [1, 0], [1.0, 0.0], 2.0, 2.0)
    assert toward < 1.0 < away


def test_intercept_stationary_ball():
    it = intercept([0, 0], [0, 0], [2, 0], [0, 0])
    assert it.feasible
    assert it.point == pytest.approx([2, 0])
    assert it.t == pytest.approx(float(time_to_reach([0, 0], [0, 0], [2, 0], reach=BALL_REACH)))


def test_intercept_reachable_point_is_on_path_and_in_time():
    ball, vel = np.array([0.0, 0.0]), np.array([3.0, 0.0])
    it = intercept([2.0, 1.0], [0, 0], ball, vel)
    assert it.feasible
    assert abs(it.point[1]) < 1e-9 and it.point[0] > 0.5
    # the robot gets there no later than the ball ...
    t_robot = float(time_to_reach([2.0, 1.0], [0, 0], it.point, reach=BALL_REACH))
    assert t_robot <= it.ball_time + 1e-9
    # ... and one frame earlier on the path it could not
    p_prev, _ = M.predict(ball, vel, it.ball_time - 1 / 60)
    assert (
        float(time_to_reach([2.0, 1.0], [0, 0], p_prev, reach=BALL_REACH)) > it.ball_time - 1 / 60
    )


def test_intercept_impossible_ball():
    it = intercept([-3.0, 2.5], [0, 0], [0, 0], [7.0, 0])
    assert not it.feasible
