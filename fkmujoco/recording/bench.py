"""How much writing an episode recording costs, against the 5 % budget.

An episode of 10 s sim time at ~40x real time takes ~0.25 s of wall time,
so recording it may take ~12 ms. The per-frame ``rr.log`` reference shows
why the writer uses ``send_columns``. Run: ``python -m fkmujoco.recording.bench``.
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
import uuid
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import rerun as rr

from fkmujoco.constants import ROBOT
from fkmujoco.recording import layout as L
from fkmujoco.recording.episode import write_episode_recording
from fkmujoco.state import EpisodeTrace

EPISODE_WALL_S = 0.25
"""Wall time of a 10 s episode at ~40x real time, the budget's reference."""
BUDGET = 0.05


def _per_frame_reference(trace: EpisodeTrace, path: Path) -> None:
    """The same robots, ball, headings and speeds logged one frame at a time."""
    rec = rr.RecordingStream("fkmujoco-bench", recording_id=uuid.uuid4())
    rec.save(path)
    n = trace.robot_pose.shape[1]
    centers = np.empty((n, 3))
    for k, t in enumerate(trace.t):
        rec.set_time(L.SIM_TIME, duration=float(t))
        rec.set_time(L.FRAME, sequence=k)
        centers[:, :2] = trace.robot_pose[k, :, :2]
        centers[:, 2] = ROBOT.height / 2
        rec.log(L.ROBOTS, rr.Cylinders3D(centers=centers, lengths=ROBOT.height, radii=ROBOT.radius))
        yaw = trace.robot_pose[k, :, 2]
        vec = np.column_stack([np.cos(yaw), np.sin(yaw), np.zeros(n)]) * 0.13
        rec.log(L.HEADING, rr.Arrows3D(origins=centers, vectors=vec))
        rec.log(L.BALL, rr.Points3D(trace.ball_pos[k : k + 1]))
        rec.log(L.PLOT_BALL_SPEED, rr.Scalars(float(np.linalg.norm(trace.ball_vel[k, :2]))))
        rec.log(
            L.PLOT_ROBOT_SPEED,
            rr.Scalars(np.hypot(trace.robot_vel[k, :, 0], trace.robot_vel[k, :, 1])),
        )
    rec.flush()
    rec.disconnect()


def _median_time(fn, repeats: int) -> float:
    fn()  # warm-up: first use of each archetype pays one-off import/JIT costs
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def measure_recording_overhead(trace: EpisodeTrace, repeats: int = 5) -> dict:
    """Median wall seconds to write ``trace``: the real writer vs per-frame ``rr.log``.

    The writer's time includes opening the file, the blueprint, static data
    and waiting for the footer, i.e. everything an episode run would pay.
    """
    with tempfile.TemporaryDirectory() as tmp:
        cols = _median_time(lambda: write_episode_recording(trace, Path(tmp) / "cols.rrd"), repeats)
        ref = _median_time(lambda: _per_frame_reference(trace, Path(tmp) / "log.rrd"), repeats)
        size = (Path(tmp) / "cols.rrd").stat().st_size
    frames = len(trace.t)
    sim_s = float(trace.t[-1] - trace.t[0]) if frames else 0.0
    wall = EPISODE_WALL_S * sim_s / 10.0 if sim_s else EPISODE_WALL_S
    return {
        "frames": frames,
        "send_columns_s": cols,
        "per_frame_log_s": ref,
        "speedup": ref / cols if cols else float("inf"),
        "episode_wall_s": wall,
        "overhead_fraction": cols / wall,
        "within_budget": cols / wall <= BUDGET,
        "file_bytes": size,
    }


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m fkmujoco.recording.bench``: the writer against the per-frame reference
    on a synthetic episode, and the overhead against the budget."""
    p = argparse.ArgumentParser(
        prog="python -m fkmujoco.recording.bench", description=__doc__.splitlines()[0]
    )
    p.add_argument("--frames", type=int, default=600, help="frames of the synthetic episode")
    p.add_argument("--repeats", type=int, default=5, help="timed writes of each (median)")
    a = p.parse_args(argv)
    if a.frames < 2 or a.repeats < 1:
        p.error(f"--frames {a.frames} must be >= 2 and --repeats {a.repeats} >= 1")
    from fkmujoco.recording.synthetic import synthetic_trace

    r = measure_recording_overhead(synthetic_trace(a.frames), a.repeats)
    print(f"episode recording, {r['frames']} frames ({r['file_bytes'] / 1e3:.0f} kB):")
    print(f"  write_episode_recording (send_columns): {1e3 * r['send_columns_s']:.1f} ms")
    print(f"  per-frame rr.log reference (subset):    {1e3 * r['per_frame_log_s']:.1f} ms")
    print(f"  speed-up: {r['speedup']:.0f}x")
    print(
        f"  overhead vs a {r['episode_wall_s']:.2f} s episode: "
        f"{100 * r['overhead_fraction']:.1f} % (budget {100 * BUDGET:.0f} %): "
        + ("within budget" if r["within_budget"] else "OVER budget")
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
