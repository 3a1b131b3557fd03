"""Motion commands must not change when the controller is made faster.

``tests/data/motion_golden.npz`` holds 300 seeded random frames (10 sequences of
30 frames: robots spread over the field, clustered around the ball and pressed
against the defense areas and field lines; random targets with NaN rows and NaN
yaws; random ``avoid_ball`` / ``ball_clearance`` / ``keep_out_defense`` /
``max_speed`` / ``arrive_speed`` / ``max_yaw_rate``, each sometimes left out)
and the (12, 3) velocities one :class:`MotionController` returned for them, in
sequence (its last command feeds the acceleration limit), plus what
:func:`write_commands` made of them for all rows and for a subset of rows.
The frames are stored, not regenerated, so the test does not depend on random
streams.

Regenerate (only when a behaviour change is intended) with::

    .venv/bin/python tests/test_skills_motion_regression.py
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from fkmujoco.constants import CONTROL_DT, N_ROBOTS
from fkmujoco.skills.motion import (
    KEEP_OUT_OPPONENT,
    KEEP_OUT_OWN,
    MotionController,
    write_commands,
)
from fkmujoco.state import Commands, Snapshot

GOLDEN = Path(__file__).parent / "data" / "motion_golden.npz"
SEQUENCES = 10
FRAMES = 30
TOL = 1e-9
OPTIONS = (
    "avoid_ball",
    "ball_clearance",
    "keep_out_defense",
    "max_speed",
    "arrive_speed",
    "max_yaw_rate",
)
SUBSET = np.array([0, 2, 5, 7, 11])


def _make_frames(seed: int = 2015) -> dict[str, np.ndarray]:
    rng = np.random.default_rng(seed)
    n = SEQUENCES * FRAMES
    out = {
        "pose": np.zeros((n, N_ROBOTS, 3)),
        "vel": np.zeros((n, N_ROBOTS, 3)),
        "ball_pos": np.zeros((n, 3)),
        "ball_vel": np.zeros((n, 3)),
        "target": np.zeros((n, N_ROBOTS, 3)),
        "given": np.zeros((n, len(OPTIONS)), dtype=bool),
        "avoid_ball": np.zeros((n, N_ROBOTS), dtype=bool),
        "ball_clearance": np.zeros((n, N_ROBOTS)),
        "keep_out_defense": np.zeros((n, N_ROBOTS), dtype=int),
        "max_speed": np.zeros((n, N_ROBOTS)),
        "arrive_speed": np.zeros((n, N_ROBOTS)),
        "max_yaw_rate": np.zeros((n, N_ROBOTS)),
    }
    k = 0
    for _ in range(SEQUENCES):
        ball = np.array([rng.uniform(-4.0, 4.0), rng.uniform(-2.8, 2.8), 0.0215])
        pose = np.zeros((N_ROBOTS, 3))
        pose[:, 0] = rng.uniform(-4.4, 4.4, N_ROBOTS)
        pose[:, 1] = rng.uniform(-2.9, 2.9, N_ROBOTS)
        near = rng.random(N_ROBOTS) < 0.4  # a cluster around the ball
        pose[near, :2] = ball[:2] + rng.normal(0.0, 0.35, (int(near.sum()), 2))
        area = rng.random(N_ROBOTS) < 0.2  # pressed against a defense area
        sides = rng.choice([-1.0, 1.0], int(area.sum()))
        pose[area, 0] = sides * rng.uniform(3.3, 4.4, int(area.sum()))
        pose[area, 1] = rng.uniform(-1.3, 1.3, int(area.sum()))
        pose[:, 2] = rng.uniform(-np.pi, np.pi, N_ROBOTS)
        vel = np.zeros((N_ROBOTS, 3))
        vel[:, :2] = rng.normal(0.0, 1.0, (N_ROBOTS, 2))
        vel[:, 2] = rng.normal(0.0, 2.0, N_ROBOTS)
        bvel = np.zeros(3)
        if rng.random() < 0.5:
            bvel[:2] = rng.normal(0.0, 2.0, 2)
        target = np.zeros((N_ROBOTS, 3))
        target[:, 0] = rng.uniform(-5.0, 5.0, N_ROBOTS)
        target[:, 1] = rng.uniform(-3.5, 3.5, N_ROBOTS)
        target[:, 2] = rng.uniform(-np.pi, np.pi, N_ROBOTS)
        tnear = rng.random(N_ROBOTS) < 0.3  # targets next to the ball
        target[tnear, :2] = ball[:2] + rng.normal(0.0, 0.3, (int(tnear.sum()), 2))
        for _f in range(FRAMES):
            if rng.random() < 0.15:  # new targets now and then
                j = rng.integers(N_ROBOTS, size=3)
                target[j, 0] = rng.uniform(-4.5, 4.5, 3)
                target[j, 1] = rng.uniform(-3.0, 3.0, 3)
            tgt = target.copy()
            tgt[rng.random(N_ROBOTS) < 0.1, 0] = np.nan  # uncontrolled rows
            tgt[rng.random(N_ROBOTS) < 0.05, 1] = np.nan
            tgt[rng.random(N_ROBOTS) < 0.2, 2] = np.nan  # keep heading
            out["pose"][k] = pose
            out["vel"][k] = vel
            out["ball_pos"][k] = ball
            out["ball_vel"][k] = bvel
            out["target"][k] = tgt
            out["given"][k] = rng.random(len(OPTIONS)) < 0.75
            out["avoid_ball"][k] = rng.random(N_ROBOTS) < 0.6
            bc = rng.uniform(0.1, 0.8, N_ROBOTS)
            bc[rng.random(N_ROBOTS) < 0.4] = np.nan
            out["ball_clearance"][k] = bc
            out["keep_out_defense"][k] = rng.integers(0, 4, N_ROBOTS)
            ms = rng.uniform(0.3, 4.0, N_ROBOTS)
            ms[rng.random(N_ROBOTS) < 0.5] = np.nan
            out["max_speed"][k] = ms
            av = rng.uniform(0.0, 2.0, N_ROBOTS)
            av[rng.random(N_ROBOTS) < 0.6] = 0.0
            out["arrive_speed"][k] = av
            yr = rng.uniform(0.5, 8.0, N_ROBOTS)
            yr[rng.random(N_ROBOTS) < 0.5] = np.nan
            out["max_yaw_rate"][k] = yr
            k += 1
            # move on: the robots roughly follow their targets, with noise
            d = target[:, :2] - pose[:, :2]
            vel[:, :2] = 0.8 * vel[:, :2] + 0.2 * np.clip(d, -2.0, 2.0)
            vel[:, :2] += rng.normal(0.0, 0.2, (N_ROBOTS, 2))
            vel[:, 2] += rng.normal(0.0, 0.5, N_ROBOTS)
            pose += vel * CONTROL_DT
            ball[:2] += bvel[:2] * CONTROL_DT
            bvel *= 0.98
    return out


def _frame(frames: dict[str, np.ndarray], k: int) -> tuple[Snapshot, np.ndarray, dict]:
    s = Snapshot(
        k * CONTROL_DT,
        frames["pose"][k].copy(),
        frames["vel"][k].copy(),
        frames["ball_pos"][k].copy(),
        frames["ball_vel"][k].copy(),
    )
    kw = {
        name: frames[name][k].copy()
        for name, given in zip(OPTIONS, frames["given"][k], strict=True)
        if given
    }
    return s, frames["target"][k].copy(), kw


def _run(frames: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    n = len(frames["pose"])
    vel = np.zeros((n, N_ROBOTS, 3))
    body = np.zeros((n, N_ROBOTS, 3))
    body_sub = np.zeros((n, N_ROBOTS, 3))
    mc = MotionController()
    for k in range(n):
        if k % FRAMES == 0:
            mc.reset()
        s, tgt, kw = _frame(frames, k)
        v = mc.command(s, tgt, **kw)
        vel[k] = v
        body[k] = write_commands(Commands(), s, v).body_vel
        body_sub[k] = write_commands(Commands(), s, v, SUBSET).body_vel
    # a controller that drives only one team (the other's robots do not yield)
    half = MotionController(controlled=np.arange(N_ROBOTS) < 6)
    vel_half = np.zeros((FRAMES, N_ROBOTS, 3))
    for k in range(FRAMES):
        s, tgt, kw = _frame(frames, k)
        vel_half[k] = half.command(s, tgt, **kw)
    return {"vel": vel, "body": body, "body_sub": body_sub, "vel_half": vel_half}


def _generate() -> None:
    frames = _make_frames()
    frames["keep_out_defense"] &= KEEP_OUT_OWN | KEEP_OUT_OPPONENT
    res = _run(frames)
    GOLDEN.parent.mkdir(parents=True, exist_ok=True)
    np.savez_compressed(GOLDEN, **frames, **{f"out_{k}": v for k, v in res.items()})


def test_motion_commands_match_golden():
    data = np.load(GOLDEN)
    frames = {k: data[k] for k in data.files if not k.startswith("out_")}
    res = _run(frames)
    for key, v in res.items():
        np.testing.assert_allclose(v, data[f"out_{key}"], rtol=0, atol=TOL, err_msg=key)


def test_command_returns_a_copy():
    data = np.load(GOLDEN)
    frames = {k: data[k] for k in data.files if not k.startswith("out_")}
    mc = MotionController()
    s, tgt, kw = _frame(frames, 0)
    v = mc.command(s, tgt, **kw)
    v[:] = 99.0
    assert not np.any(mc.last_command == 99.0)


if __name__ == "__main__":
    _generate()
    print(f"wrote {GOLDEN}")
