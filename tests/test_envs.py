"""The Gymnasium environments: Gymnasium's own checker, seeding, the rules, bad input."""

import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import fkmujoco.envs  # noqa: F401  (registers the environments)
from fkmujoco.envs import BANDIT_ID, SSL_ID
from fkmujoco.envs.ssl import ACTION_FIELDS, ACTION_SIZE, OBS_SIZE, observe
from fkmujoco.errors import UserError

KICK = ACTION_FIELDS.index("kick")
FORWARD = ACTION_FIELDS.index("forward")


def _checked(env_id: str, **kw) -> list[str]:
    """Run Gymnasium's checker on a made env; the warnings it raised."""
    env = gym.make(env_id, **kw)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(env.unwrapped)
    env.close()
    return [str(w.message) for w in caught]


def test_bandit_passes_gymnasiums_checker(two_plans_file):
    assert _checked(BANDIT_ID, plans=str(two_plans_file), kicks=2) == []


def test_ssl_passes_gymnasiums_checker():
    assert _checked(SSL_ID) == []


def test_make_by_module_path_registers_on_the_way():
    env = gym.make(f"fkmujoco.envs:{SSL_ID}", defense="none")
    assert env.unwrapped.defense == "none"


def _strip(info: dict) -> dict:
    assert "wall_seconds" not in info
    return info


def test_bandit_same_seed_same_episode(two_plans_file):
    def play(seed):
        env = gym.make(BANDIT_ID, plans=str(two_plans_file), kicks=3, defense="time")
        obs, _ = env.reset(seed=seed)
        out = [obs.tolist()]
        for a in (0, 1, 0):
            obs, r, term, trunc, info = env.step(a)
            out.append((obs.tolist(), r, term, trunc, _strip(info)))
        return out

    first = play(7)
    assert first == play(7)
    assert first[-1][2] is True  # the third kick ends the episode
    assert first[1][4]["plan"] == "fk1" and first[2][4]["plan"] == "fk5"
    assert first != play(8)  # another seed: other spots


def test_bandit_info_carries_the_kicks_json_fields(two_plans_file):
    env = gym.make(BANDIT_ID, plans=str(two_plans_file), kicks=1)
    obs, _ = env.reset(seed=3)
    _, r, term, _, info = env.step(1)
    assert term and r == info["reward"]
    assert info["ball"] == pytest.approx(obs.tolist())
    for key in ("outcome", "receiver", "violations", "kick_time", "end_time", "seed"):
        assert key in info
    with pytest.raises(UserError, match="call reset"):
        env.step(0)


def test_bandit_rrd_writes_each_kick(two_plans_file, tmp_path):
    env = gym.make(
        BANDIT_ID, plans=str(two_plans_file), kicks=1, render_mode="rrd", record_dir=tmp_path
    )
    env.reset(seed=0)
    _, _, _, _, info = env.step(0)
    path = tmp_path / "kick_0000.rrd"
    assert info["recording"] == str(path) == env.render()
    assert path.stat().st_size > 10_000


def _run(env, actions):
    out = []
    for a in actions:
        obs, r, term, trunc, info = env.step(a)
        out.append((obs.copy(), r, term, info))
        if term:
            break
    return out


def test_ssl_same_seed_same_episode():
    env = gym.make(SSL_ID, defense="combined")
    rng = np.random.default_rng(0)
    actions = rng.uniform(-1, 1, (90, ACTION_SIZE)).astype(np.float32)
    obs_a, info_a = env.reset(seed=11)
    a = _run(env, actions)
    obs_b, info_b = env.reset(seed=11)
    b = _run(env, actions)
    assert info_a == info_b and np.array_equal(obs_a, obs_b)
    assert len(a) == len(b) == 90
    for x, y in zip(a, b, strict=True):
        assert np.array_equal(x[0], y[0]) and x[1:] == y[1:]
    obs_c, info_c = env.reset(seed=12)
    assert info_c["ball"] != info_a["ball"]


def _push(kick: float, forward: float, **kw):
    """The kicker (yellow 0, behind the ball facing the goal) drives on at ``forward``
    and asks for ``kick``: the episode's last step."""
    env = gym.make(SSL_ID, ball=(2.0, 1.0), **kw)
    env.reset(seed=0)
    a = np.zeros(ACTION_SIZE, np.float32)
    a[FORWARD], a[KICK] = forward, kick
    total = 0.0
    for _ in range(1300):
        obs, r, term, _, info = env.step(a)
        total += r
        if term:
            return total, info
    raise AssertionError("the referee never ended the episode")


def test_ssl_violation_ends_the_episode_with_zero_and_names_the_rule():
    # a soft kick run after: the kicker touches the ball again before anyone else
    total, info = _push(kick=0.1, forward=0.6)
    assert info["outcome"] == "violation" and info["rule"] == "double_touch"
    assert total == 0.0
    assert "touched the ball again" in info["reason"]


def test_ssl_goal_pays_one():
    # the kicker dribbles the ball straight at the goal; only the goalie defends
    total, info = _push(kick=0.0, forward=0.6, defense="none")
    assert info["outcome"] == "goal" and info["rule"] is None
    assert total == 1.0


def test_ssl_shaped_reward_sums_to_the_balls_approach():
    env = gym.make(SSL_ID, ball=(2.0, 1.0), reward="shaped", defense="none")
    obs0, _ = env.reset(seed=0)
    a = np.zeros(ACTION_SIZE, np.float32)
    a[FORWARD] = 0.6
    total = 0.0
    for _ in range(30):
        obs, r, term, _, info = env.step(a)
        total += r
    goal = np.array([4.5, 0.0])
    start = np.hypot(*(np.array([2.0, 1.0]) - goal))
    ball = env.unwrapped._snap.ball_pos[:2]
    assert total == pytest.approx((start - np.hypot(*(ball - goal))) / 9.0)
    assert total > 0.01


def test_ssl_observation_is_normalised_and_clipped():
    pose = np.zeros((12, 3))
    pose[0] = (5.2, -3.7, np.pi / 2)
    vel = np.zeros((12, 3))
    vel[1] = (30.0, -1.5, 2.5)
    obs = observe(pose, vel, np.array([0.0, 1.85, 0.0215]), np.array([4.0, 0.0, 0.0]))
    assert obs.shape == (OBS_SIZE,) and obs.dtype == np.float32
    assert obs[:4] == pytest.approx([1.0, -1.0, 1.0, 0.0], abs=1e-7)
    assert obs[7 + 4 : 7 + 7] == pytest.approx([2.0, -0.5, 0.5])  # 10 clipped to 2
    assert obs[-6:] == pytest.approx([0.0, 0.5, 0.0215 / 0.155, 0.5, 0.0, 0.0], rel=1e-6)


@pytest.mark.parametrize(
    ("env_id", "kw", "message"),
    [
        (BANDIT_ID, {"defense": "zonal"}, "unknown defense 'zonal'"),
        (BANDIT_ID, {"kicks": 0}, "kicks 0 must be"),
        (BANDIT_ID, {"plans": ["fk1", "fk99"]}, "unknown plan 'fk99'"),
        (BANDIT_ID, {"plans": "/nonexistent/plans.toml"}, "cannot read plans file"),
        (BANDIT_ID, {"x_range": (4.0, 0.5)}, "low < high"),
        (SSL_ID, {"ball": (4.4, 0.0)}, "inside a defense area"),
        (SSL_ID, {"reward": "dense"}, "reward 'dense'"),
        (SSL_ID, {"setup_plan": "fk0"}, "unknown plan 'fk0'"),
        (SSL_ID, {"x_range": (4.3, 4.5), "y_range": (-0.1, 0.1)}, "no legal free-kick spot"),
    ],
)
def test_bad_configuration_is_refused_in_one_line(env_id, kw, message):
    with pytest.raises(UserError, match=message) as err:
        gym.make(env_id, **kw)
    assert "\n" not in str(err.value)


def test_bad_actions_are_refused():
    env = gym.make(SSL_ID)
    with pytest.raises(UserError, match="call reset"):
        env.unwrapped.step(np.zeros(ACTION_SIZE))
    env.reset(seed=0)
    with pytest.raises(UserError, match="30 finite numbers"):
        env.unwrapped.step(np.full(ACTION_SIZE, np.nan))
    bandit = gym.make(BANDIT_ID, kicks=1)
    bandit.reset(seed=0)
    with pytest.raises(UserError, match="not a plan index"):
        bandit.unwrapped.step(99)
