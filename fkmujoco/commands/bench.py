"""``fkmujoco bench``: the speed figures, measured now on this machine (medians)."""

from __future__ import annotations

import argparse
import json

from fkmujoco.errors import UserError
from fkmujoco.values import number_arg, whole_arg

MIN_SECONDS = 0.5
"""s of simulation per physics run at least: the benchmark's warm-up length (30 control
frames); a shorter run times too little to say anything, and one shorter than a frame
(1/60 s) has no frame to time at all (``--seconds 1e-300`` divided by zero)."""
PARTS = ("physics", "episode", "learner", "recording", "ssl")


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "bench",
        help="benchmarks: physics real-time factor, episode speed, learner latency, recording",
        description="Measure the speed targets on this machine and print medians: the "
        "12-robot scene's real-time factor (raw and with 60 Hz control, one core and all "
        "cores), free-kick episodes (wall time, sim/wall per core), the GP-UCB decision "
        "latency, and the cost of writing an episode recording.",
    )
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument(
        "--out", metavar="FILE.json",
        help="also write that JSON object, with the environment that measured it, to FILE "
        "(atomically; checked before anything is measured)",
    )  # fmt: skip
    p.add_argument("--force", action="store_true", help="replace the --out file if it exists")
    p.add_argument(
        "--only", action="append", metavar="PART", help=f"run only these: {', '.join(PARTS)}"
    )
    p.add_argument("--seconds", type=number_arg, default=5.0, help="sim seconds per physics run")
    p.add_argument(
        "--episodes", type=whole_arg, default=12, help="episodes for the episode figures"
    )
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    parts = args.only or list(PARTS)
    for p in parts:
        if p not in PARTS:
            raise UserError(f"unknown benchmark {p!r} (choose from {', '.join(PARTS)})")
    if not args.seconds >= MIN_SECONDS:
        raise UserError(f"--seconds {args.seconds} must be >= {MIN_SECONDS}")
    if args.episodes < 1:
        raise UserError(f"--episodes {args.episodes} must be >= 1")
    if args.out:
        from fkmujoco.files import check_output_file

        check_output_file(args.out, "--out", force=args.force)
    out: dict = {}
    trace = None
    if "physics" in parts:
        from fkmujoco.physics.bench import bench_physics, format_physics

        out["physics"] = bench_physics(args.seconds)
        if not args.json:
            print(format_physics(out["physics"]))
    if "episode" in parts or "recording" in parts:
        from fkmujoco.game.bench import bench_episodes

        out["episode"], trace = bench_episodes(args.episodes)
        e = out["episode"]
        if "physics" in out:  # issue 30's ratio: episodes over the scene's raw physics
            e["over_raw_physics"] = (
                e["median_sim_over_wall_one_core"] / out["physics"]["raw_physics_rtf_one_core"]
            )
        if not args.json:
            print(
                f"free-kick episode:            median {e['median_wall_seconds']:.2f} s wall for "
                f"{e['median_sim_seconds']:.1f} s sim, {e['median_sim_over_wall_one_core']:.1f}x "
                f"real time on one core (target >= 40x; {e['episodes']} episodes)"
            )
            scene = (
                f", {e['over_raw_physics']:.2f} of raw physics above" if "physics" in out else ""
            )
            print(
                f"episode / raw physics:        {e['median_over_raw_replay']:.2f} of the same "
                f"episodes' physics replayed after each{scene} (target >= 0.85)"
                + ("" if e["raw_replay_identical"] else "; WARNING: a replay diverged")
            )
    if "episode" in parts:
        from fkmujoco.game.bench import bench_control

        out["control"] = bench_control()
        if not args.json:
            c = out["control"]
            d = c["defense_assign_ms"]
            per = ", ".join(
                f"{k} {v['before_kick']:.3f}/{v['after_kick']:.3f}" for k, v in d.items()
            )
            print(
                f"per-frame control:            motion (12 robots) {c['motion_ms']:.3f} ms; "
                f"defense assign before/after kick: {per} ms; pass choice "
                f"{c['receiver_choice_ms']['choose_receiver_ms']:.2f} ms (4 Hz while waiting)"
            )
    if "learner" in parts:
        from fkmujoco.learning.latency import measure_decision_latency

        out["learner"] = measure_decision_latency()
        if not args.json:
            lat = out["learner"]
            keys = [k for k in lat if k.endswith("_median_ms")]
            shown = ", ".join(f"{k.replace('_median_ms', '')} {lat[k]:.2f} ms" for k in keys)
            print(f"GP-UCB decision (6 plans, 200 kicks): {shown} (target <= 5 ms)")
    if "recording" in parts:
        from fkmujoco.recording.bench import measure_recording_overhead

        rec = measure_recording_overhead(trace)
        wall = out["episode"]["median_wall_seconds"]
        rec["episode_wall_s"] = wall
        rec["overhead_fraction"] = rec["send_columns_s"] / wall
        rec["within_budget"] = rec["overhead_fraction"] <= 0.05
        out["recording"] = rec
        if not args.json:
            print(
                f"episode recording:            {1e3 * rec['send_columns_s']:.1f} ms to write "
                f"{rec['frames']} frames = {100 * rec['overhead_fraction']:.1f} % of a median "
                f"episode (target <= 5 %); per-frame rr.log would take "
                f"{1e3 * rec['per_frame_log_s']:.0f} ms"
            )
    if "ssl" in parts:
        from fkmujoco.ssl.bench import bench_ssl, format_ssl

        out["ssl"] = bench_ssl()
        if not args.json:
            print(format_ssl(out["ssl"]))
    if args.json or args.out:
        from fkmujoco.provenance import environment

        out["environment"] = environment()  # which MuJoCo, numpy, numba and CPU made these
        text = json.dumps(out, indent=2, default=float)
        if args.json:
            print(text)
        if args.out:
            from fkmujoco.files import write_atomic

            write_atomic(args.out, text + "\n")
    return 0
