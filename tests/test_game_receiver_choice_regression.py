"""Pass choices must not change when the receiver choice is made faster.

``tests/data/receiver_golden.npz`` holds 200 seeded free-kick-like snapshots:
a spot of the study grid (jittered a little), a plan of ``plans.toml`` made
concrete for it, the kicker behind the ball, receivers somewhere between their
setup and target points (some running), blue robots in front of their goal,
on the receivers and in the lanes (some moving), a few scenes with targets off
the field (no candidate at all) or with fewer receivers. For each it stores what
:func:`choose_receiver` chose (receiver, robot, point, pass speed, score, lane,
slack, open angle, shot distance; receiver -1 = None) and every score term of
:func:`score_points` for the first receiver's candidates. The snapshots are
stored, not regenerated, so the test does not depend on the plans file or
random streams.

Regenerate (only when a decision change is intended) with::

    .venv/bin/python tests/test_game_receiver_choice_regression.py
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from fkmujoco.game.receiver_choice import candidate_points, choose_receiver, score_points
from fkmujoco.state import Snapshot

GOLDEN = Path(__file__).parent / "data" / "receiver_golden.npz"
N = 200
TOL = 1e-9
FIELDS = ("pass_speed", "score", "lane", "slack", "open_angle", "shot_distance")
TERMS = ("score", "lane", "slack", "angle", "shot", "speed", "t_arrive")


def _make_scenes(seed: int = 4) -> dict[str, np.ndarray]:
    from fkmujoco.game.plans import load_plans
    from fkmujoco.geometry import forward_left_grid

    rng = np.random.default_rng(seed)
    spots = forward_left_grid()
    plans = load_plans()
    out = {
        "pose": np.zeros((N, 12, 3)),
        "vel": np.zeros((N, 12, 3)),
        "ball_pos": np.zeros((N, 3)),
        "targets": np.zeros((N, 4, 2)),
        "n_receivers": np.full(N, 4),
    }
    for k in range(N):
        ball = spots[rng.integers(len(spots))] + rng.normal(0.0, 0.05, 2)
        if rng.random() < 0.5:
            ball[1] = -ball[1]  # the mirrored half of the field
        cp = plans[rng.integers(len(plans))].for_ball(ball)
        targets = cp.targets.copy()
        if rng.random() < 0.1:
            targets += rng.normal(0.0, 0.3, targets.shape)
        if k % 50 == 7:
            targets[:] = [[6.0, 4.0], [-6.0, 4.0], [6.0, -4.0], [0.0, 5.0]]  # none legal
        pose = np.zeros((12, 3))
        vel = np.zeros((12, 3))
        aim = np.array([4.5, 0.0]) - ball
        aim /= np.hypot(*aim)
        pose[0, :2] = ball - 0.2 * aim
        run = rng.uniform(0.0, 1.0, 4)[:, None]
        pose[1:5, :2] = cp.setups + run * (cp.targets - cp.setups) + rng.normal(0.0, 0.1, (4, 2))
        moving = rng.random(4) < 0.5
        vel[1:5, :2] = np.where(
            moving[:, None], (cp.targets - cp.setups) * rng.uniform(0.3, 1.5), 0.0
        )
        pose[5, :2] = (-4.25, 0.0)
        pose[6, :2] = (4.3 + rng.normal(0.0, 0.05), rng.normal(0.0, 0.3))  # goalie
        for j in range(7, 12):
            mode = rng.random()
            if mode < 0.4:  # marking a receiver, goal side
                r = pose[1 + rng.integers(4), :2]
                p = r + 0.3 * (np.array([4.5, 0.0]) - r) / np.hypot(*(np.array([4.5, 0.0]) - r))
            elif mode < 0.7:  # in a lane
                r = pose[1 + rng.integers(4), :2]
                p = ball + rng.uniform(0.3, 0.8) * (r - ball)
            else:  # in front of the goal
                p = np.array([rng.uniform(2.5, 3.9), rng.uniform(-1.5, 1.5)])
            pose[j, :2] = p + rng.normal(0.0, 0.1, 2)
            if rng.random() < 0.4:
                vel[j, :2] = rng.normal(0.0, 1.2, 2)
        pose[:, 2] = rng.uniform(-np.pi, np.pi, 12)
        out["pose"][k] = pose
        out["vel"][k] = vel
        out["ball_pos"][k] = (ball[0], ball[1], 0.0215)
        out["targets"][k] = targets
        if k % 10 == 3:
            out["n_receivers"][k] = 1 + rng.integers(3)
    return out


def _run(scenes: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    res = {
        "receiver": np.full(N, -1),
        "robot": np.full(N, -1),
        "point": np.full((N, 2), np.nan),
        **{f: np.full(N, np.nan) for f in FIELDS},
    }
    terms: dict[str, list] = {t: [] for t in TERMS}
    counts = np.zeros(N, dtype=int)
    for k in range(N):
        s = Snapshot(
            0.0,
            scenes["pose"][k].copy(),
            scenes["vel"][k].copy(),
            scenes["ball_pos"][k].copy(),
            np.zeros(3),
        )
        m = int(scenes["n_receivers"][k])
        receivers = list(range(1, 1 + m))
        targets = scenes["targets"][k][:m].copy()
        c = choose_receiver(s, receivers, targets)
        if c is not None:
            res["receiver"][k], res["robot"][k] = c.receiver, c.robot
            res["point"][k] = c.point
            for f in FIELDS:
                res[f][k] = getattr(c, f)
        pts = candidate_points(targets[0], s.ball_xy)
        counts[k] = len(pts)
        if len(pts):
            sp = score_points(
                pts, s.ball_xy, s.robot_pose[1, :2], s.robot_vel[1, :2],
                s.robot_pose[6:, :2], s.robot_vel[6:, :2],
            )  # fmt: skip
            for t in TERMS:
                terms[t].append(np.asarray(sp[t], dtype=float))
    res["counts"] = counts
    for t in TERMS:
        res[f"term_{t}"] = np.concatenate(terms[t]) if terms[t] else np.zeros(0)
    return res


def _generate() -> None:
    scenes = _make_scenes()
    res = _run(scenes)
    GOLDEN.parent.mkdir(parents=True, exist_ok=True)
    np.savez_compressed(GOLDEN, **scenes, **{f"out_{k}": v for k, v in res.items()})


def test_receiver_choice_matches_golden():
    data = np.load(GOLDEN)
    scenes = {k: data[k] for k in data.files if not k.startswith("out_")}
    res = _run(scenes)
    for key in ("receiver", "robot", "counts"):
        np.testing.assert_array_equal(res[key], data[f"out_{key}"], err_msg=key)
    for key, v in res.items():
        if key not in ("receiver", "robot", "counts"):
            np.testing.assert_allclose(v, data[f"out_{key}"], rtol=0, atol=TOL, err_msg=key)


if __name__ == "__main__":
    _generate()
    print(f"wrote {GOLDEN}")
