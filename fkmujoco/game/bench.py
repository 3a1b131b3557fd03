"""Speed figures of the game's per-frame pieces (the ``bench`` command reads them).

Benchmarks, not tests: the timings depend on the machine. They live here, not beside
the code they time, so that the domain modules hold the domain alone.
"""

from __future__ import annotations

import functools
import statistics
import time
from collections.abc import Iterable

import numpy as np

from fkmujoco.constants import BALL, N_ROBOTS
from fkmujoco.game.defenses.registry import DEFENSES, make_defense
from fkmujoco.game.episode import run_episode
from fkmujoco.game.plans import get_plan, load_plans
from fkmujoco.game.receiver_choice import candidate_points, choose_receiver, score_points
from fkmujoco.physics.bench import record_controls, replay_raw
from fkmujoco.physics.simulator import Simulator
from fkmujoco.skills.ball_model import DEFAULT_BALL_MODEL
from fkmujoco.skills.motion import measure_command_time
from fkmujoco.state import EpisodeTrace, Snapshot

EPISODE_CASES = (
    ("fk1", "time", (3.0, 2.0)),
    ("fk3", "combined", (2.5, 1.5)),
    ("fk5", "angle", (1.5, 1.0)),
    ("fk2", "time", (2.0, 2.5)),
    ("fk4", "combined", (3.0, 2.5)),
    ("fk6", "angle", (1.0, 0.5)),
)
"""The bench's episodes: (plan, defense, ball spot), cycled; every defense twice."""


def benchmark_snapshots() -> dict[str, tuple[Snapshot, bool]]:
    """The benchmark frames: a free kick from (2.5, 1.5), before and after the kick.

    Yellow kicker at the ball, four receivers on plan 3's setup points, goalie
    at (-4.3, 0); six blue robots spread in front of their goal (x 3.0-4.0).
    After the kick: the ball 0.1 s into a 4 m/s pass to receiver 1's target
    ("after_kick"), or a 6 m/s shot just inside the far post ("after_kick_shot",
    where the goalie's intercept is computed as well).
    """
    model = DEFAULT_BALL_MODEL
    spot = np.array([2.5, 1.5])
    plan = load_plans()[2].for_ball(spot)
    pose = np.zeros((N_ROBOTS, 3))
    pose[0] = (2.2, 1.5, 0.0)
    pose[1:5, :2] = plan.setups
    pose[5] = (-4.3, 0.0, 0.0)
    for i in range(6):
        pose[6 + i] = (3.0 + 0.2 * i, -1.0 + 0.4 * i, 0.0)
    vel = np.zeros((N_ROBOTS, 3))
    before = Snapshot(0.0, pose, vel, np.array([2.5, 1.5, 0.0215]), np.zeros(3))
    out = {"before_kick": (before, False)}
    for key, aim, speed in (
        ("after_kick", plan.targets[0], 4.0),
        ("after_kick_shot", np.array([4.5, -0.4]), 6.0),
    ):
        u = (aim - spot) / np.hypot(*(aim - spot))
        p, v = model.predict(spot, u * speed, 0.1, fresh=True)
        moved = pose.copy()
        moved[0, :2] += (0.1, 0.0)  # the kicker follows through
        mvel = vel.copy()
        mvel[6:, :2] = 0.5 * u  # the defenders have started to react
        out[key] = (Snapshot(0.1, moved, mvel, np.array([*p, 0.0215]), np.array([*v, 0.0])), True)
    return out


def measure_assign_time(calls: int = 300, names: Iterable[str] = DEFENSES) -> dict:
    """Median wall time (ms) of one ``decide`` call, per defense and frame kind.

    Returns ``{defense: {"before_kick": ms, "after_kick": ms, "after_kick_shot": ms}}``
    (frames from :func:`benchmark_snapshots`); each call is timed on its own and
    every defense first sees the pre-kick frame, as in an episode.
    """
    frames = benchmark_snapshots()
    before = frames["before_kick"][0]
    res: dict[str, dict[str, float]] = {}
    for name in names:
        res[name] = {}
        for key, (snap, kicked) in frames.items():
            d = make_defense(name)
            d.decide(before, False)
            samples = []
            for _ in range(calls):
                t0 = time.perf_counter()
                d.decide(snap, kicked)
                samples.append(time.perf_counter() - t0)
            res[name][key] = float(np.median(samples) * 1e3)
    return res


def measure_choice_time(calls: int = 200) -> dict:
    """Median ms of :func:`choose_receiver` for plan fk3 at ball (2.5, 1.5): 4 receivers
    on their targets, 6 defenders (two moving) marking them and in a lane. Also one
    :func:`score_points` call (one receiver). A benchmark, not a test."""
    cp = get_plan(load_plans(), "fk3").for_ball(np.array([2.5, 1.5]))
    pose = np.zeros((12, 3))
    pose[0, :2] = (2.3, 1.4)
    pose[1:5, :2] = cp.targets
    pose[5, :2] = (-4.25, 0.0)
    pose[6, :2] = (4.3, 0.1)
    pose[7:12, :2] = cp.targets[[0, 1, 2, 3, 0]] + [
        [0.3, -0.1], [0.3, 0.0], [0.2, 0.1], [0.3, -0.2], [-0.6, -0.3],
    ]  # fmt: skip
    vel = np.zeros((12, 3))
    vel[7:9, :2] = [[0.5, -0.3], [-1.0, 0.2]]
    snap = Snapshot(0.0, pose, vel, np.array([2.5, 1.5, BALL.radius]), np.zeros(3))
    pts = candidate_points(cp.targets[0], snap.ball_xy)
    t_choice, t_score = [], []
    for _ in range(calls):
        t0 = time.perf_counter()
        choose_receiver(snap, (1, 2, 3, 4), cp.targets)
        t1 = time.perf_counter()
        score_points(pts, snap.ball_xy, pose[1, :2], vel[1, :2], pose[6:, :2], vel[6:, :2])
        t2 = time.perf_counter()
        t_choice.append(t1 - t0)
        t_score.append(t2 - t1)
    return {
        "choose_receiver_ms": 1e3 * statistics.median(t_choice),
        "score_points_ms": 1e3 * statistics.median(t_score),
        "calls": calls,
    }


def bench_episodes(n: int) -> tuple[dict, EpisodeTrace | None]:
    """Episode speed, and each episode paired with its own physics: the same episode's
    actuator controls replayed with bare ``mj_step`` right after it (issue 30's "episode
    speed / raw physics speed", read per episode so that the host's drift cancels)."""
    sim = Simulator()
    run_episode(*EPISODE_CASES[0], seed=0, sim=sim)  # warm up
    walls, ratios, sims, shares = [], [], [], []
    identical = True
    trace = None
    for k in range(n):
        plan, defense, ball = EPISODE_CASES[k % len(EPISODE_CASES)]
        t0 = time.perf_counter()
        res = run_episode(plan, defense, ball, seed=k, sim=sim, record=trace is None)
        wall = time.perf_counter() - t0
        trace = trace or res.trace
        walls.append(wall)
        sims.append(res.info["sim_seconds"])
        ratios.append(res.info["sim_seconds"] / wall)
        again = functools.partial(run_episode, plan, defense, ball, seed=k, sim=sim)
        _, start, ctrls = record_controls(sim, again)
        end = sim.data.qpos.copy()
        shares.append(replay_raw(sim, start, ctrls) / wall)
        identical = identical and bool(np.array_equal(sim.data.qpos, end))
    return (
        {
            "episodes": n,
            "median_wall_seconds": statistics.median(walls),
            "median_sim_seconds": statistics.median(sims),
            "median_sim_over_wall_one_core": statistics.median(ratios),
            "target_sim_over_wall": ">= 40",
            "median_over_raw_replay": statistics.median(shares),
            "raw_replay_identical": identical,
            "target_over_raw_physics": ">= 0.85",
        },
        trace,
    )


def bench_control() -> dict:
    """Per-frame cost (ms, median) of the control pieces an episode runs every frame."""

    return {
        "motion_ms": measure_command_time(calls=500)["command_and_write_ms"],
        "defense_assign_ms": measure_assign_time(calls=200),
        "receiver_choice_ms": measure_choice_time(calls=50),
    }
