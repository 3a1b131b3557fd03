"""Throughput of the 12-robot scene: raw physics, and the simulator with a
60 Hz vectorised control loop, on one core and on all cores.

Every robot drives all the time (to random waypoints, re-drawn when reached)
and the ball is in play (rolling, bouncing off robots and walls), so the
contact load is that of a game, not of an empty field.
"""

from __future__ import annotations

import argparse
import os
import statistics
import time
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor
from typing import TypeVar

import mujoco
import numpy as np

from fkmujoco.constants import CONTROL_DT, N_ROBOTS, PHYSICS_SUBSTEPS
from fkmujoco.physics.simulator import Simulator
from fkmujoco.state import Commands

T = TypeVar("T")

WAYPOINT_SPEED = 2.0
"""m/s: robots cruise between waypoints at a typical game speed."""


def _start(sim: Simulator) -> None:
    pose = np.zeros((N_ROBOTS, 3))
    pose[:, 0] = np.linspace(-3.5, 3.5, N_ROBOTS)
    pose[:, 1] = np.where(np.arange(N_ROBOTS) % 2 == 0, -1.5, 1.5)
    sim.reset(pose, (0.0, 0.0), ball_vel=(2.5, 1.2))


class WaypointDriver:
    """The benchmark's controller: numpy only, one call per frame for all robots."""

    def __init__(self, rng: np.random.Generator):
        self.rng = rng
        self.goal = rng.uniform((-4.0, -2.8), (4.0, 2.8), size=(N_ROBOTS, 2))

    def __call__(self, s, cmd: Commands) -> None:
        xy = s.robot_pose[:, :2]
        d = self.goal - xy
        dist = np.hypot(d[:, 0], d[:, 1])
        done = dist < 0.2
        if done.any():
            self.goal[done] = self.rng.uniform((-4.0, -2.8), (4.0, 2.8), size=(done.sum(), 2))
        v = d * (np.minimum(WAYPOINT_SPEED, 2.0 * dist) / np.maximum(dist, 1e-9))[:, None]
        yaw = s.robot_pose[:, 2]
        c, si = np.cos(yaw), np.sin(yaw)
        cmd.body_vel[:, 0] = c * v[:, 0] + si * v[:, 1]
        cmd.body_vel[:, 1] = -si * v[:, 0] + c * v[:, 1]
        cmd.body_vel[:, 2] = 1.0
        cmd.dribble[:] = True


def run_controlled(seconds: float, seed: int = 0, record: bool = False):
    """Wall seconds per simulated second of Simulator.step with the driver.

    With ``record`` also returns the start state and every frame's actuator
    controls, so that :func:`run_raw` can replay exactly the same motion.
    """
    sim = Simulator()
    rng = np.random.default_rng(seed)
    _start(sim)
    m, d = sim.model, sim.data
    kind = mujoco.mjtState.mjSTATE_FULLPHYSICS
    start = np.empty(mujoco.mj_stateSize(m, kind))
    mujoco.mj_getState(m, d, start, kind)
    driver = WaypointDriver(rng)
    cmd = Commands()
    s = sim.snapshot()
    frames = int(seconds / CONTROL_DT)
    ctrls = np.empty((frames, m.nu)) if record else None
    t0 = time.perf_counter()
    for k in range(frames):
        driver(s, cmd)
        s = sim.step(cmd)
        if record:
            ctrls[k] = d.ctrl
    wall = (time.perf_counter() - t0) / seconds
    return (wall, start, ctrls) if record else wall


def run_raw(start: np.ndarray, ctrls: np.ndarray) -> float:
    """Wall seconds per simulated second of bare mj_step replaying recorded controls."""
    sim = Simulator()
    m, d = sim.model, sim.data
    mujoco.mj_setState(m, d, start, mujoco.mjtState.mjSTATE_FULLPHYSICS)
    n = sim.substeps
    t0 = time.perf_counter()
    for c in ctrls:
        d.ctrl[:] = c
        mujoco.mj_step(m, d, n)
    return (time.perf_counter() - t0) / (len(ctrls) * CONTROL_DT)


def record_controls(sim: Simulator, play: Callable[[], T]) -> tuple[T, np.ndarray, np.ndarray]:
    """Run ``play`` (which starts with ``sim.reset``) and record, through MuJoCo's control
    callback, the state after the reset and the actuator controls of every physics step.

    Returns (what ``play`` returned, the start state (``mjSTATE_INTEGRATION``), controls
    (steps, nu)). The callback runs once per ``mj_forward``: first in the reset, then in
    every step, whether the simulator steps from Python or from compiled code."""
    m = sim.model
    kind = mujoco.mjtState.mjSTATE_INTEGRATION
    start = np.empty(mujoco.mj_stateSize(m, kind))
    ctrls: list[np.ndarray] = []

    def grab(m_: mujoco.MjModel, d_: mujoco.MjData) -> None:
        if not ctrls:
            mujoco.mj_getState(m_, d_, start, kind)
        ctrls.append(d_.ctrl.copy())

    before = mujoco.get_mjcb_control()
    mujoco.set_mjcb_control(grab)
    try:
        out = play()
    finally:
        mujoco.set_mjcb_control(before)
    return out, start, np.array(ctrls[1:])  # the first is the reset's mj_forward


def replay_raw(sim: Simulator, start: np.ndarray, ctrls: np.ndarray) -> float:
    """Wall seconds of bare ``mj_step`` replaying :func:`record_controls`' steps from its
    start state: a frame whose substeps share one control is one ``mj_step`` call, as in
    :func:`run_raw`, and a frame whose control changes within it (a kick pulse) is stepped
    one by one. Sensors stay on throughout, as in :func:`run_raw`."""
    m, d, n = sim.model, sim.data, sim.substeps
    if len(ctrls) % n:
        raise ValueError(f"{len(ctrls)} recorded steps are not whole frames of {n}")
    frames = ctrls.reshape(-1, n, m.nu)
    same = (frames == frames[:, :1]).all(axis=(1, 2))
    mujoco.mj_setState(m, d, start, mujoco.mjtState.mjSTATE_INTEGRATION)
    step, ctrl = mujoco.mj_step, d.ctrl
    t0 = time.perf_counter()
    for f, one in zip(frames, same, strict=True):
        if one:
            ctrl[:] = f[0]
            step(m, d, n)
        else:
            for c in f:
                ctrl[:] = c
                step(m, d)
    return time.perf_counter() - t0


def _worker(args: tuple[float, int]) -> float:
    seconds, seed = args
    return run_controlled(seconds, seed)


def bench_physics(seconds: float = 5.0, repeats: int = 5, workers: int | None = None) -> dict:
    """Median real-time factors; ``workers`` processes for the all-cores figure."""
    raw, ctl = [], []
    for r in range(repeats):
        wall, start, ctrls = run_controlled(seconds, seed=r, record=True)
        ctl.append(wall)
        raw.append(run_raw(start, ctrls))
    raw_m, ctl_m = statistics.median(raw), statistics.median(ctl)
    n = workers or os.cpu_count() or 1
    with ProcessPoolExecutor(n) as pool:
        list(pool.map(_worker, [(0.5, i) for i in range(n)]))  # warm up (compile model)
        t0 = time.perf_counter()
        per = list(pool.map(_worker, [(seconds, i) for i in range(n * repeats)]))
        wall = time.perf_counter() - t0
    return {
        "seconds_per_run": seconds,
        "repeats": repeats,
        "raw_physics_rtf_one_core": 1.0 / raw_m,
        "controlled_rtf_one_core": 1.0 / ctl_m,
        "control_overhead": ctl_m / raw_m - 1.0,
        "us_per_physics_step": raw_m / (PHYSICS_SUBSTEPS / CONTROL_DT) * 1e6,
        "workers": n,
        "controlled_rtf_all_cores": n * repeats * seconds / wall,
        "controlled_rtf_per_worker_median": 1.0 / statistics.median(per),
        "targets": {"controlled_rtf_one_core": ">= 40", "control_overhead": "<= 0.20"},
        "pass": bool(1.0 / ctl_m >= 40 and ctl_m / raw_m - 1.0 <= 0.20),
    }


def format_physics(r: dict) -> str:
    return "\n".join(
        [
            f"physics step:                 {r['us_per_physics_step']:.1f} us (median)",
            f"raw physics, one core:        {r['raw_physics_rtf_one_core']:.1f}x real time",
            f"with 60 Hz control, one core: {r['controlled_rtf_one_core']:.1f}x real time"
            f"   (target >= 40x)",
            f"control overhead:             {100 * r['control_overhead']:.1f} % of physics"
            f"   (target <= 20 %)",
            f"with control, {r['workers']} processes:   "
            f"{r['controlled_rtf_all_cores']:.1f}x real time in aggregate",
        ]
    )


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m fkmujoco.physics.bench``: what ``fkmujoco bench --only physics`` prints."""
    p = argparse.ArgumentParser(
        prog="python -m fkmujoco.physics.bench", description=__doc__.splitlines()[0]
    )
    p.add_argument("--seconds", type=float, default=5.0, help="sim seconds per run")
    p.add_argument("--repeats", type=int, default=5, help="runs per figure (median)")
    a = p.parse_args(argv)
    if not a.seconds > 0 or a.repeats < 1:
        p.error(f"--seconds {a.seconds} must be > 0 and --repeats {a.repeats} >= 1")
    print(format_physics(bench_physics(a.seconds, a.repeats)))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
