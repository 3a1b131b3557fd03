"""A real simulated episode written to Rerun and read back with rerun's own reader."""

import numpy as np

from fkmujoco.game.episode import run_episode
from fkmujoco.recording.episode import write_episode_recording
from fkmujoco.recording.reader import read_recording


def test_simulated_episode_round_trip(tmp_path):
    res = run_episode("fk5", "time", (2.0, 1.0), seed=1, record=True)
    path = tmp_path / "ep.rrd"
    write_episode_recording(res.trace, path)
    rec = read_recording(path)
    assert rec.kind == "episode"
    assert rec.info["plan"] == "fk5" and rec.info["reward"] == res.info["reward"]
    frames, ball = rec.ball_positions()
    assert len(frames) == len(res.trace.t)
    assert np.allclose(ball, res.trace.ball_pos, atol=1e-5)
    _, centres = rec.temporal("/world/robots", "Cylinders3D:centers")
    assert np.allclose(np.array(centres[-1])[:, :2], res.trace.robot_pose[-1, :, :2], atol=1e-5)
