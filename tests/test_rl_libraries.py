"""The RL tools people use, on both environments, as they are usually written: stable-
baselines3's PPO from the id string, make_vec_env, its env checker, and Gymnasium's
RecordVideo. They need the [rl] extra (and moviepy for the video); `make test-latest`
installs them, `make test` skips these tests."""

from __future__ import annotations

import warnings

import gymnasium as gym
import numpy as np
import pytest

pytestmark = pytest.mark.rl

sb3 = pytest.importorskip(
    "stable_baselines3", reason="needs the [rl] extra (pip install -e '.[rl]'; make test-latest)"
)
torch = pytest.importorskip("torch", reason="needs torch (the [rl] extra)")

from stable_baselines3 import PPO  # noqa: E402
from stable_baselines3.common.env_checker import check_env  # noqa: E402
from stable_baselines3.common.env_util import make_vec_env  # noqa: E402

from fkmujoco.errors import UserError  # noqa: E402

SSL = "fkmujoco.envs:fkmujoco/SSLFreeKick-v0"
BANDIT = "fkmujoco.envs:fkmujoco/FreeKickBandit-v0"


@pytest.fixture(autouse=True)
def one_thread():
    """The machine's cores are shared: torch on one thread."""
    before = torch.get_num_threads()
    torch.set_num_threads(1)
    yield
    torch.set_num_threads(before)


def test_ppo_from_the_id_string_as_written():
    # SB3 makes the env itself, with render_mode="rgb_array"
    model = PPO("MlpPolicy", SSL, n_steps=256, batch_size=64, n_epochs=1, seed=0)
    assert model.env.render_mode == "rgb_array"
    model.learn(total_timesteps=300)
    assert model.num_timesteps >= 300
    obs = model.env.reset()
    action, _ = model.predict(obs, deterministic=True)
    assert action.shape == (1, 30) and np.all(np.abs(action) <= 1)


def test_ppo_with_its_defaults_as_written():
    model = PPO("MlpPolicy", SSL)  # n_steps 2048: one rollout, ten epochs
    model.learn(total_timesteps=200)
    assert model.num_timesteps == 2048


def test_make_vec_env_and_its_frames():
    venv = make_vec_env(SSL, n_envs=2, seed=0)
    model = PPO("MlpPolicy", venv, n_steps=128, batch_size=64, n_epochs=1, seed=0)
    model.learn(total_timesteps=256)
    frames = venv.get_images()  # what SB3's VecVideoRecorder records
    assert [f.shape for f in frames] == [(360, 640, 3)] * 2
    assert not np.array_equal(frames[0], frames[1])  # two envs, two seeds, two worlds
    venv.close()


def test_make_vec_env_of_the_bandit():
    venv = make_vec_env(BANDIT, n_envs=2, seed=0, env_kwargs={"kicks": 2})
    obs = venv.reset()
    assert obs.shape == (2, 2)
    obs, rewards, dones, infos = venv.step(np.array([0, 1]))
    assert rewards.shape == (2,) and all("outcome" in i for i in infos)
    venv.close()


@pytest.mark.parametrize("env_id", [SSL, BANDIT])
def test_sb3s_checker_passes_with_no_warning(env_id):
    try:
        env = gym.make(env_id, render_mode="rgb_array")
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            check_env(env.unwrapped, warn=True)
    except UserError as exc:  # rendering has no OpenGL here
        pytest.skip(str(exc))
    assert [str(w.message) for w in caught] == []


def test_record_video_writes_a_video_of_the_ssl_env(tmp_path):
    pytest.importorskip("moviepy", reason="Gymnasium's RecordVideo needs moviepy")
    iio = pytest.importorskip("imageio.v3", reason="imageio reads the video back")
    env = gym.wrappers.RecordVideo(
        gym.wrappers.TimeLimit(gym.make(SSL, render_mode="rgb_array"), 90),
        str(tmp_path / "videos"),
        episode_trigger=lambda episode: True,
        disable_logger=True,
    )
    env.reset(seed=0)
    env.action_space.seed(0)
    truncated = False
    while not truncated:
        _, _, terminated, truncated, _ = env.step(env.action_space.sample())
        assert not terminated  # a random agent does not end it in 1.5 s
    env.close()
    (video,) = (tmp_path / "videos").glob("*.mp4")
    meta = iio.immeta(video)
    frames = iio.imread(video)
    assert meta["fps"] == 60 and meta["size"] == (640, 360)
    assert frames.shape[0] >= 90 and frames.shape[1:] == (360, 640, 3)
    assert np.abs(frames[-1].astype(int) - frames[0].astype(int)).max() > 50  # it moves
