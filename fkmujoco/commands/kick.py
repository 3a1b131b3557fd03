"""``fkmujoco kick``: one offensive free kick in the simulation."""

from __future__ import annotations

import argparse
import json
import re

from fkmujoco.files import check_output_file
from fkmujoco.game.defenses.registry import DEFENSES
from fkmujoco.game.pass_scores import PASS_SCORES
from fkmujoco.game.plan_sets import PLAN_SETS
from fkmujoco.values import argument, number_arg, whole


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "kick",
        help="play one free kick (plan against defense from a ball spot) in the simulation",
        description="Play one offensive free kick in the MuJoCo scene and report its result: "
        "reward 1 if the kicking team scores within 10 s of the kick.",
    )
    p.add_argument("--plan", required=True, help="plan id (fk1..fk6 by default)")
    p.add_argument("--defense", required=True, help=DEFENSES.describe())
    p.add_argument(
        "--ball", required=True, nargs=2, type=number_arg, metavar=("X", "Y"), help="ball spot (m)"
    )
    p.add_argument(
        "--seed", type=argument(whole, "seed", at_least=0, at_most=2**63 - 1), default=0,
        help="random seed (default 0)",
    )  # fmt: skip
    p.add_argument(
        "--plans", metavar="NAME|FILE",
        help=f"plan set ({', '.join(PLAN_SETS)}) or plan file (TOML); default: the draft set",
    )  # fmt: skip
    p.add_argument("--record", metavar="FILE.rrd", help="write the episode as a Rerun recording")
    p.add_argument("--force", action="store_true", help="replace the --record file if it exists")
    p.add_argument(
        "--pass-score",
        metavar="NAME",
        default=None,
        help=f"how the kicker rates its passes: {PASS_SCORES.describe()} (default heuristic)",
    )
    p.add_argument(
        "--vision-noise", type=number_arg, default=0.0, metavar="SIGMA", help="position noise (m)"
    )
    p.add_argument(
        "--full",
        action="store_true",
        help="run on to 10 s after the kick instead of stopping once decided "
        "(adds reward_full: a goal at any time in that window)",
    )
    p.add_argument("--json", action="store_true", help="print the result as one JSON object")
    # "-inf" and "-nan" are values here, not options (argparse knows only -1.5 and the like)
    p._negative_number_matcher = re.compile(
        r"^-(\d+\.?\d*(e[-+]?\d+)?|\.\d+|inf|infinity|nan)$", re.I
    )
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from fkmujoco.game.episode import run_episode
    from fkmujoco.game.plans import load_plans

    if args.record:  # before the kick is played: a refused file costs nothing
        check_output_file(args.record, "--record", force=args.force)
    plans = load_plans(args.plans)
    result = run_episode(
        args.plan,
        args.defense,
        tuple(args.ball),
        args.seed,
        plans=plans,
        record=bool(args.record),
        early_stop=not args.full,
        vision_noise=args.vision_noise,
        pass_score=args.pass_score,
    )
    if args.record:
        from fkmujoco.recording.episode import write_episode_recording

        write_episode_recording(result.trace, args.record, durable=True)
    info = result.info
    if args.json:
        print(json.dumps(info))
        return 0
    print(
        f"{info['plan']} vs {info['defense']} from ({info['ball'][0]:g}, {info['ball'][1]:g}), "
        f"seed {info['seed']}: {info['outcome']} (reward {info['reward']})"
    )
    print(f"  {info['reason']}")
    if info["kick_time"] is not None:
        print(f"  kick at {info['kick_time']:.2f} s, receiver yellow {info['receiver']}")
    print(
        f"  {info['sim_seconds']:.2f} s simulated in {info['wall_seconds']:.2f} s "
        f"({info['sim_seconds'] / max(info['wall_seconds'], 1e-9):.1f}x real time)"
    )
    for v in info["violations"]:
        print(f"  violation: {v['text']}")
    if args.record:
        print(f"  recording: {args.record} (open with: rerun {args.record})")
    return 0
