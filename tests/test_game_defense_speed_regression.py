"""Defense decisions must not change when the code is made faster.

``tests/data/defense_golden.npz`` holds ~200 plausible frames (10 episodes of
20 frames: free-kick spots of the study grid, receivers near their plan
points, blue robots in front of their goal following the defense's own
targets, a moving ball after the kick, some shots on goal) and what every
defense decided for them, frame after frame through one Defense object per
kind (so hysteresis and the reset on a new episode are exercised). The
snapshots are stored, not regenerated, so the test does not depend on the
plans file or random streams.

Regenerate (only when a decision change is intended) with::

    .venv/bin/python tests/test_game_defense_speed_regression.py
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from fkmujoco.constants import CONTROL_DT
from fkmujoco.game.defenses import DEFENSES, make_defense
from fkmujoco.state import Snapshot

GOLDEN = Path(__file__).parent / "data" / "defense_golden.npz"
EPISODES = 10
FRAMES = 20
KICK_FRAME = 8
ROLE_CODES = ("goalie", "interceptor", "blocker", "marker", "idle")
TOL = 1e-9


# ----------------------------------------------------------------------
# frames
# ----------------------------------------------------------------------
def _make_frames(seed: int = 20150) -> dict[str, np.ndarray]:
    """Snapshots of EPISODES short episodes; blue robots follow a reference defense."""
    from fkmujoco.game.plans import load_plans
    from fkmujoco.geometry import forward_left_grid
    from fkmujoco.skills.ball_model import DEFAULT_BALL_MODEL as MODEL

    rng = np.random.default_rng(seed)
    spots = forward_left_grid()
    plans = load_plans()
    n = EPISODES * FRAMES
    out = {
        "t": np.zeros(n),
        "pose": np.zeros((n, 12, 3)),
        "vel": np.zeros((n, 12, 3)),
        "ball_pos": np.zeros((n, 3)),
        "ball_vel": np.zeros((n, 3)),
        "kicked": np.zeros(n, dtype=bool),
    }
    ref = make_defense("combined")
    k = 0
    for e in range(EPISODES):
        spot = spots[rng.integers(len(spots))].copy()
        if e % 3 == 2:
            spot[1] = -spot[1]  # mirrored plans too
        cp = plans[rng.integers(len(plans))].for_ball(spot)
        pose = np.zeros((12, 3))
        pose[0, :2] = spot + [-0.2, 0.0] + rng.normal(0, 0.02, 2)
        pose[1:5, :2] = cp.setups + rng.normal(0, 0.1, (4, 2))
        pose[5, :2] = (-4.3, 0.0)
        pose[6, :2] = (4.3 + rng.normal(0, 0.05), rng.normal(0, 0.2))
        pose[7:12, 0] = rng.uniform(2.8, 4.0, 5)
        pose[7:12, 1] = rng.uniform(-2.0, 2.0, 5)
        pose[:, 2] = rng.uniform(-np.pi, np.pi, 12)
        vel = np.zeros((12, 3))
        ball = np.array([spot[0], spot[1], 0.0215])
        bvel = np.zeros(3)
        kick_v = None
        for f in range(FRAMES):
            t = f * CONTROL_DT
            kicked = f >= KICK_FRAME
            if f == KICK_FRAME:
                kind = e % 4
                if kind == 0:  # a shot at the goal
                    aim = np.array([4.5, rng.uniform(-0.4, 0.4)])
                    speed = rng.uniform(5.0, 8.0)
                elif kind == 3:  # a miskick: the ball barely moves
                    aim = cp.targets[0]
                    speed = 0.3
                else:  # a pass to a receiver's target
                    aim = cp.targets[rng.integers(4)]
                    speed = rng.uniform(3.0, 6.0)
                u = aim - ball[:2]
                n_u = np.hypot(*u)
                u = u / n_u if n_u > 1e-9 else np.array([1.0, 0.0])
                kick_v = (ball[:2].copy(), u * speed, 0)
            if kick_v is not None and f >= KICK_FRAME:
                p0, v0, _ = kick_v
                dt = (f - KICK_FRAME) * CONTROL_DT + 1e-3
                pb, vb = MODEL.predict(p0, v0, dt, fresh=True)
                ball[:2], bvel[:2] = pb, vb
            # receivers drift to their targets after the kick, jitter before
            if kicked:
                step = cp.targets - pose[1:5, :2]
                pose[1:5, :2] += 0.05 * step + rng.normal(0, 0.01, (4, 2))
                vel[1:5, :2] = 3.0 * step
            else:
                pose[1:5, :2] += rng.normal(0, 0.01, (4, 2))
            s = Snapshot(t, pose.copy(), vel.copy(), ball.copy(), bvel.copy())
            out["t"][k] = t
            out["pose"][k] = s.robot_pose
            out["vel"][k] = s.robot_vel
            out["ball_pos"][k] = s.ball_pos
            out["ball_vel"][k] = s.ball_vel
            out["kicked"][k] = kicked
            k += 1
            # blue robots move toward the reference defense's targets (with noise)
            dec = ref.assign(s, kicked)
            for i, a in dec.assignments.items():
                d = a.target[:2] - pose[i, :2]
                move = d * 0.25 + rng.normal(0, 0.015, 2)
                pose[i, :2] += move
                vel[i, :2] = move / CONTROL_DT
                pose[i, 2] = a.target[2] + rng.normal(0, 0.05)
    return out


def _decide(frames: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Run every defense through the frames in order; pack the decisions into arrays."""
    n = len(frames["t"])
    res: dict[str, np.ndarray] = {}
    for name in DEFENSES:
        d = make_defense(name)
        role = np.full((n, 6), -1, dtype=np.int64)
        rank = np.full((n, 6), -1, dtype=np.int64)
        marked = np.full((n, 6), -1, dtype=np.int64)
        target = np.full((n, 6, 3), np.nan)
        may = np.zeros((n, 6), dtype=bool)
        threats = np.full((n, 6), -1, dtype=np.int64)
        ttime = np.full((n, 6), np.nan)
        tangle = np.full((n, 6), np.nan)
        kicker = np.full(n, -1, dtype=np.int64)
        for k in range(n):
            s = Snapshot(
                float(frames["t"][k]),
                frames["pose"][k].copy(),
                frames["vel"][k].copy(),
                frames["ball_pos"][k].copy(),
                frames["ball_vel"][k].copy(),
            )
            dec = d.assign(s, bool(frames["kicked"][k]))
            assert sorted(dec.assignments) == list(range(6, 12))
            for i, a in dec.assignments.items():
                j = i - 6
                role[k, j] = ROLE_CODES.index(a.role)
                rank[k, j] = -1 if a.threat_rank is None else a.threat_rank
                marked[k, j] = -1 if a.marked is None else a.marked
                target[k, j] = a.target
                may[k, j] = a.may_touch_ball
            threats[k, : len(dec.threats)] = dec.threats
            for o, v in dec.threat_time.items():
                ttime[k, o] = v
            for o, v in dec.threat_angle.items():
                tangle[k, o] = v
            kicker[k] = -1 if dec.kicker is None else dec.kicker
        for key, arr in (
            ("role", role),
            ("rank", rank),
            ("marked", marked),
            ("target", target),
            ("may", may),
            ("threats", threats),
            ("ttime", ttime),
            ("tangle", tangle),
            ("kicker", kicker),
        ):
            res[f"{name}/{key}"] = arr
    return res


def regenerate(path: Path = GOLDEN) -> None:
    frames = _make_frames()
    res = _decide(frames)
    path.parent.mkdir(parents=True, exist_ok=True)
    np.savez_compressed(path, **{f"frame/{k}": v for k, v in frames.items()}, **res)


# ----------------------------------------------------------------------
# the test
# ----------------------------------------------------------------------
@pytest.fixture(scope="module")
def golden() -> dict[str, np.ndarray]:
    with np.load(GOLDEN) as z:
        return {k: z[k] for k in z.files}


@pytest.fixture(scope="module")
def decided(golden) -> dict[str, np.ndarray]:
    frames = {k[len("frame/") :]: v for k, v in golden.items() if k.startswith("frame/")}
    return _decide(frames)


def test_golden_frames_are_plausible(golden):
    kicked = golden["frame/kicked"]
    assert len(kicked) >= 200
    assert kicked.sum() > 50 and (~kicked).sum() > 50
    moving = np.hypot(*golden["frame/ball_vel"][:, :2].T) > 0.5
    assert moving.sum() > 50
    # hysteresis is exercised: some frames change roles of the reference defense
    roles = golden["combined/role"]
    assert (roles[1:] != roles[:-1]).any()


@pytest.mark.parametrize("name", DEFENSES)
def test_decisions_match_golden(name, golden, decided):
    for key in ("role", "rank", "marked", "may", "threats", "kicker"):
        np.testing.assert_array_equal(decided[f"{name}/{key}"], golden[f"{name}/{key}"], key)
    for key in ("target", "ttime", "tangle"):
        got, want = decided[f"{name}/{key}"], golden[f"{name}/{key}"]
        np.testing.assert_array_equal(np.isnan(got), np.isnan(want), key)
        np.testing.assert_array_equal(np.isinf(got), np.isinf(want), key)
        ok = np.isfinite(want)
        np.testing.assert_allclose(got[ok], want[ok], rtol=0, atol=TOL, err_msg=key)


if __name__ == "__main__":
    regenerate()
    print(f"wrote {GOLDEN}")
