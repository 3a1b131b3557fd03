"""The numba kernel behind ``MotionController.command`` against the numpy reference.

The golden file pins the kernel on the 2015 field with default limits; here the
kernel must also match :meth:`MotionController.command_reference` where the golden
frames do not reach (Division B's rectangular areas, per-robot limits, options
given as scalars or other dtypes), and must run in worker processes as the study's
process pools start them.
"""

from __future__ import annotations

import multiprocessing as mp
from concurrent.futures import ProcessPoolExecutor

import numpy as np
import pytest
from test_skills_motion_regression import FRAMES, _frame, _make_frames

from fkmujoco.constants import FIELD_2015, FIELD_DIV_B, N_ROBOTS
from fkmujoco.skills import motion, motion_kernel
from fkmujoco.skills.motion import MotionController, MotionLimits, measure_command_time

TOL = 1e-9


@pytest.fixture(scope="module")
def frames() -> dict[str, np.ndarray]:
    f = _make_frames(seed=7)
    f["keep_out_defense"] &= motion.KEEP_OUT_OWN | motion.KEEP_OUT_OPPONENT
    return f


def _compare(frames: dict[str, np.ndarray], count: int, **controller) -> None:
    fast, ref = MotionController(**controller), MotionController(**controller)
    for k in range(count):
        if k % FRAMES == 0:
            fast.reset()
            ref.reset()
        s, tgt, kw = _frame(frames, k)
        np.testing.assert_allclose(
            fast.command(s, tgt, **kw), ref.command_reference(s, tgt, **kw), rtol=0, atol=TOL
        )


@pytest.mark.parametrize("field", [FIELD_2015, FIELD_DIV_B], ids=["2015", "div_b"])
def test_kernel_matches_reference(frames, field):
    _compare(frames, len(frames["pose"]), field=field)


def test_kernel_matches_reference_with_per_robot_limits_and_one_team(frames):
    rng = np.random.default_rng(3)
    limits = MotionLimits(
        max_speed=rng.uniform(1.0, 3.5, N_ROBOTS),
        max_accel=rng.uniform(1.5, 4.0, N_ROBOTS),
        max_yaw_rate=4.0,
        max_yaw_accel=rng.uniform(10.0, 30.0, N_ROBOTS),
    )
    _compare(frames, 3 * FRAMES, limits=limits, controlled=np.arange(N_ROBOTS) >= 6)


def test_options_as_scalars_lists_and_other_dtypes(frames):
    s, tgt, _ = _frame(frames, 5)
    kw = {
        "avoid_ball": True,
        "ball_clearance": 0.5,
        "keep_out_defense": np.full(N_ROBOTS, 3, dtype=np.int32),
        "max_speed": [2.0] * N_ROBOTS,
        "arrive_speed": np.linspace(0.0, 1.0, N_ROBOTS, dtype=np.float32),
        "max_yaw_rate": np.full((N_ROBOTS, 2), 3.0)[:, 0],  # strided view
    }
    fast, ref = MotionController(), MotionController()
    for _ in range(3):
        got = fast.command(s, tgt.tolist(), **kw)
        np.testing.assert_allclose(got, ref.command_reference(s, tgt, **kw), rtol=0, atol=TOL)


def test_keep_out_bits_agree():
    assert motion_kernel.KEEP_OUT_OWN == motion.KEEP_OUT_OWN
    assert motion_kernel.KEEP_OUT_OPPONENT == motion.KEEP_OUT_OPPONENT


def _worker_commands(seed: int) -> np.ndarray:
    frames = _make_frames(seed=seed)
    mc = MotionController()
    out = []
    for k in range(5):
        s, tgt, kw = _frame(frames, k)
        out.append(mc.command(s, tgt, **kw))
    return np.stack(out)


@pytest.mark.parametrize("method", ["fork", "spawn"])
def test_kernel_runs_in_worker_processes(method):
    with ProcessPoolExecutor(2, mp_context=mp.get_context(method)) as pool:
        got = list(pool.map(_worker_commands, [11, 12]))
    for seed, g in zip([11, 12], got, strict=True):
        np.testing.assert_array_equal(g, _worker_commands(seed))


def test_benchmark_reports_both_implementations():
    t = measure_command_time(calls=20)
    assert t["command_ms"] > 0 and t["reference_command_ms"] > 0


@pytest.mark.parametrize("field", [FIELD_2015, FIELD_DIV_B], ids=["2015", "div_b"])
def test_drive_is_command_plan_view_then_write_commands(frames, field):
    """``drive`` (the episode's one compiled call) writes the same body-frame commands,
    bit for bit, and leaves the same controller memory as the two calls it replaces;
    a plan in the kernel's layout goes through it, other options through the calls."""
    from fkmujoco.skills.motion import MotionPlan, write_commands
    from fkmujoco.state import Commands

    fast, ref = MotionController(field=field), MotionController(field=field)
    plan, cmd_fast, cmd_ref = MotionPlan(), Commands(), Commands()
    for k in range(len(frames["pose"])):
        if k % FRAMES == 0:
            fast.reset()
            ref.reset()
        s, tgt, kw = _frame(frames, k)
        plan.target[:] = tgt
        for name, default in (
            ("avoid_ball", False), ("ball_clearance", np.nan), ("keep_out_defense", 0),
            ("max_speed", np.nan), ("arrive_speed", 0.0), ("max_yaw_rate", np.nan),
        ):  # fmt: skip
            getattr(plan, name)[:] = kw.get(name, default)
        fast.drive(s, plan, cmd_fast)
        write_commands(cmd_ref, s, ref.command_plan_view(s, plan))
        assert np.array_equal(cmd_fast.body_vel, cmd_ref.body_vel)
        assert np.array_equal(fast.last_command, ref.last_command)
    # a plan with an option of another dtype goes through the two calls, the same
    odd = MotionPlan(avoid_ball=np.zeros(N_ROBOTS, dtype=np.int64))
    odd.target[:] = tgt
    fast.drive(s, odd, cmd_fast)
    write_commands(cmd_ref, s, ref.command_plan_view(s, odd))
    assert np.array_equal(cmd_fast.body_vel, cmd_ref.body_vel)
