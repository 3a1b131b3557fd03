"""The environments' render modes: rgb_array frames from the broadcast camera (headless
OpenGL), rrd recordings of every episode, truncated ones too, and Gymnasium's conventions
for modes an environment does not have."""

from __future__ import annotations

import math
import subprocess
import sys
import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from gymnasium.wrappers import TimeLimit

import fkmujoco.envs  # noqa: F401  (registers the environments)
from fkmujoco.constants import FRAME_HEIGHT, FRAME_WIDTH, TEAM_RGBA
from fkmujoco.envs import BANDIT_ID, SSL_ID
from fkmujoco.envs.render import bench_pose
from fkmujoco.envs.ssl import ACTION_FIELDS, ACTION_SIZE
from fkmujoco.errors import UserError
from fkmujoco.physics.render import FieldRenderer, qpos_map, render_model
from fkmujoco.physics.scene import SceneOptions
from fkmujoco.recording.reader import read_recording

FORWARD = ACTION_FIELDS.index("forward")


@pytest.fixture(scope="module")
def renderer():
    """One offscreen renderer (an OpenGL context); skipped where none can be opened."""
    try:
        r = FieldRenderer()
    except UserError as exc:
        pytest.skip(f"no offscreen OpenGL here: {exc}")
    yield r
    r.close()


def _quiet_check(env) -> list[str]:
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(env.unwrapped)
    return [str(w.message) for w in caught]


@pytest.mark.parametrize(("env_id", "kw"), [(SSL_ID, {}), (BANDIT_ID, {"kicks": 1})])
def test_rgb_array_passes_gymnasiums_checker(env_id, kw, renderer, two_plans_file):
    if env_id == BANDIT_ID:
        kw = {**kw, "plans": str(two_plans_file)}
    env = gym.make(env_id, render_mode="rgb_array", **kw)
    assert env.metadata["render_modes"] == ["rrd", "rgb_array"]
    assert _quiet_check(env) == []
    env.reset(seed=0)
    frame = env.render()
    assert frame.shape == (FRAME_HEIGHT, FRAME_WIDTH, 3) and frame.dtype == np.uint8
    env.close()


def _project(r: FieldRenderer, point) -> tuple[float, float]:
    """Pixel (column, row) of a world point through the renderer's camera (pinhole)."""
    cam = r.model.camera(r.camera).id
    pos = r.data.cam_xpos[cam]
    axes = r.data.cam_xmat[cam].reshape(3, 3)  # columns: image x, image y, backwards
    d = np.asarray(point, dtype=float) - pos
    x, y, z = d @ axes
    h, w = r._renderer.height, r._renderer.width
    f = (h / 2) / math.tan(math.radians(r.model.cam_fovy[cam]) / 2)
    return w / 2 + f * x / -z, h / 2 - f * y / -z


def _team_pixels(frame: np.ndarray, team: str) -> np.ndarray:
    """(row, column) of pixels in the team's colour (any shade: the light falls off)."""
    rgb = np.asarray(TEAM_RGBA[team][:3])
    px = frame.astype(float) / 255
    norm = np.linalg.norm(px, axis=2, keepdims=True) + 1e-9
    cos = (px / norm) @ (rgb / np.linalg.norm(rgb))
    return np.argwhere((cos > 0.98) & (norm[..., 0] > 0.2))


def test_a_robot_is_drawn_where_the_camera_sees_its_place(renderer):
    ball = np.array([0.0, 0.0, 0.0215])
    bench = bench_pose()
    empty = renderer.render_state(bench, ball)
    for spot in ((1.0, -1.0), (-3.0, 2.0), (3.5, 0.5)):
        pose = bench.copy()
        pose[0] = (*spot, 0.0)
        frame = renderer.render_state(pose, ball)
        changed = np.any(frame != empty, axis=2)
        yellow = _team_pixels(frame, "yellow")
        mine = yellow[changed[yellow[:, 0], yellow[:, 1]]]
        assert len(mine) > 20, spot  # a robot of 18 cm is a blob, not a pixel
        row, col = mine.mean(axis=0)
        u, v = _project(renderer, (*spot, 0.075))  # the hull's middle
        assert abs(col - u) < 6 and abs(row - v) < 8, (spot, (col, row), (u, v))


def test_the_simulators_state_is_copied_joint_for_joint():
    from fkmujoco.physics.simulator import Simulator

    sim = Simulator()
    src, dst = qpos_map(sim.model, render_model(SceneOptions()))
    assert sorted(src) == list(range(sim.model.nq))  # every joint of the lean model
    assert len(set(dst)) == len(dst)


def test_frames_follow_the_world_and_never_change_it(renderer):
    a = np.zeros(ACTION_SIZE, np.float32)
    a[FORWARD] = 0.6

    def play(render: bool):
        env = gym.make(SSL_ID, ball=(2.0, 1.0), render_mode="rgb_array" if render else None)
        obs, _ = env.reset(seed=4)
        out, frames = [obs], []
        for _ in range(40):
            obs, r, term, trunc, info = env.step(a)
            out.append(obs)
            if render:
                frames.append(env.render())
        env.close()
        return np.array(out), frames

    seen, frames = play(True)
    unseen, _ = play(False)
    assert np.array_equal(seen, unseen)  # rendering reads the simulator, never writes it
    assert np.any(frames[0] != frames[-1])  # the kicker drove on
    again = gym.make(SSL_ID, ball=(2.0, 1.0), render_mode="rgb_array")
    again.reset(seed=4)
    for _ in range(40):
        again.step(a)
    assert np.array_equal(again.render(), frames[-1])  # the same world, the same picture
    again.close()


def test_size_and_camera_are_options():
    env = gym.make(SSL_ID, render_mode="rgb_array", width=320, height=180, camera_name="overview")
    env.reset(seed=0)
    try:
        frame = env.render()
    except UserError as exc:
        pytest.skip(f"no offscreen OpenGL here: {exc}")
    assert frame.shape == (180, 320, 3)
    env.close()


@pytest.mark.parametrize(
    ("kw", "message"),
    [
        ({"width": 4000}, "width 4000 must be a whole number of pixels from 16 to 1280"),
        ({"height": 0}, "height 0 must be"),
        ({"width": 64.5}, "width 64.5 must be"),
        ({"camera_name": "blimp"}, "unknown camera 'blimp' (choose from overview, broadcast)"),
    ],
)
def test_bad_frame_options_are_refused_in_one_line(kw, message):
    for env_id in (SSL_ID, BANDIT_ID):
        with pytest.raises(UserError, match=message.replace("(", r"\(").replace(")", r"\)")) as e:
            gym.make(env_id, render_mode="rgb_array", **kw)
        assert "\n" not in str(e.value)


def test_render_before_reset_is_refused():
    for env_id in (SSL_ID, BANDIT_ID):
        env = gym.make(env_id, render_mode="rgb_array")
        with pytest.raises(UserError, match="call reset"):
            env.unwrapped.render()  # gym.make's OrderEnforcing would stop it first


def test_bandit_frames_show_the_spot_then_each_kicks_end(renderer, two_plans_file):
    env = gym.make(BANDIT_ID, plans=str(two_plans_file), kicks=2, render_mode="rgb_array")
    env.reset(seed=1)
    before = env.render()
    yellow = _team_pixels(before, "yellow")
    # before the first kick the robots wait in a row beyond the far wall: high in the picture
    bench_row = _project(renderer, (0.0, bench_pose()[0, 1], 0.075))[1]
    assert len(yellow) > 100 and abs(yellow[:, 0].mean() - bench_row) < 10
    env.step(0)
    after = env.render()
    assert _team_pixels(after, "yellow")[:, 0].mean() > bench_row + 20  # on the field now
    assert env.metadata["render_fps"] == 1
    env.close()


def test_no_offscreen_opengl_is_one_line():
    """Neither EGL nor OSMesa found: rendering says so in one line (a fresh process, since
    a backend, once loaded, stays loaded)."""
    code = """
import ctypes.util, os
os.environ.pop("MUJOCO_GL", None); os.environ.pop("PYOPENGL_PLATFORM", None)
ctypes.util.find_library = lambda name: None
import gymnasium as gym, fkmujoco.envs
from fkmujoco.errors import UserError
env = gym.make("fkmujoco/SSLFreeKick-v0", render_mode="rgb_array")  # made: nothing opened
env.reset(seed=0)
try:
    env.render()
except UserError as exc:
    print("ERROR", exc)
"""
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr[-2000:]
    (line,) = [x for x in out.stdout.splitlines() if x.startswith("ERROR")]
    assert "neither libEGL nor libOSMesa" in line and "apt-get install" in line


def test_unsupported_modes_warn_as_gymnasium_does():
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        env = gym.make(SSL_ID, render_mode="bogus", disable_env_checker=True)
        direct = fkmujoco.envs.ssl.SSLFreeKickEnv(render_mode="bogus")
    texts = [str(w.message) for w in caught]
    assert any("not in the possible render_modes" in t for t in texts)  # gymnasium.make's
    assert sum("render() will return None" in t for t in texts) == 2  # the env's own
    assert env.render_mode == direct.render_mode == "bogus"
    env.reset(seed=0)
    assert env.render() is None
    # "human" is not native: gymnasium.make shows the rgb_array frames in its own window
    with pytest.warns(UserWarning, match="HumanRendering wrapper is being applied"):
        human = gym.make(SSL_ID, render_mode="human")
    assert isinstance(human, gym.wrappers.HumanRendering)
    assert human.unwrapped.render_mode == "rgb_array"


# ---------------------------------------------------------------------- rrd


def _steps(env, n, a=None):
    for _ in range(n):
        _, _, term, trunc, info = env.step(env.action_space.sample() if a is None else a)
        if term or trunc:
            return term, trunc, info
    return False, False, {}


def test_a_truncated_episode_leaves_a_recording(tmp_path, capsys):
    env = TimeLimit(gym.make(SSL_ID, render_mode="rrd", record_dir=tmp_path), 30)
    env.reset(seed=0)
    env.action_space.seed(0)
    term, trunc, info = _steps(env, 100)
    assert trunc and not term and "recording" not in info  # the env cannot see TimeLimit
    path = env.render()
    assert path == str(tmp_path / "episode_0000.rrd")
    rec = read_recording(path)
    assert rec.frames == 31  # the reset and 30 steps
    assert rec.info["finished"] is False and rec.info["outcome"] is None
    from fkmujoco.cli import main

    assert main(["inspect", path]) == 0
    assert "cut short before the referee decided" in capsys.readouterr().out
    assert env.render() == path  # nothing new: not written again
    mtime = (tmp_path / "episode_0000.rrd").stat().st_mtime_ns
    # the next episode, truncated too, but never rendered: reset() writes it
    env.reset(seed=1)
    _steps(env, 100)
    env.reset(seed=2)
    assert (tmp_path / "episode_0000.rrd").stat().st_mtime_ns == mtime
    assert read_recording(tmp_path / "episode_0001.rrd").frames == 31
    # an episode under way at close() is written too
    _steps(env, 5)
    env.close()
    assert read_recording(tmp_path / "episode_0002.rrd").frames == 6


def test_a_terminated_episode_is_written_by_its_last_step(tmp_path):
    env = gym.make(SSL_ID, ball=(2.0, 1.0), render_mode="rrd", record_dir=tmp_path)
    env.reset(seed=0)
    a = np.zeros(ACTION_SIZE, np.float32)
    a[FORWARD], a[ACTION_FIELDS.index("kick")] = 0.6, 0.1  # a double touch ends it
    term, _, info = _steps(env, 1300, a)
    assert term and info["recording"] == env.render() == str(tmp_path / "episode_0000.rrd")
    rec = read_recording(info["recording"])
    assert rec.info["finished"] is True and rec.info["outcome"] == "violation"
    env.reset(seed=1)  # nothing unfinished: no second file
    env.close()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["episode_0000.rrd"]


def test_a_vector_envs_truncated_episodes_are_recorded(tmp_path):
    envs = gym.vector.SyncVectorEnv(
        [
            lambda k=k: TimeLimit(
                gym.make(SSL_ID, render_mode="rrd", record_dir=tmp_path / f"env{k}"), 20
            )
            for k in range(2)
        ]
    )
    envs.reset(seed=0)
    actions = np.zeros((2, ACTION_SIZE), np.float32)
    for _ in range(45):  # two truncations each, and the autoresets after them
        envs.step(actions)
    envs.close()
    for k in range(2):
        names = sorted(p.name for p in (tmp_path / f"env{k}").iterdir())
        assert names == ["episode_0000.rrd", "episode_0001.rrd", "episode_0002.rrd"]
        assert read_recording(tmp_path / f"env{k}" / "episode_0000.rrd").frames == 21
