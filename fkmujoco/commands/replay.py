"""``fkmujoco replay``: replay kicks of a finished truth study; exit 1 if any differs."""

from __future__ import annotations

import argparse
import json
import os
import sys

from fkmujoco.values import whole_arg


def _cell(v: str) -> str:
    """A table cell as shown: an empty one (no receiver, no violation) as "-"."""
    return "-" if v == "" else v


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "replay",
        help="replay kicks of a truth study and check they come out the same",
        description="Replay a random sample of the kicks in a truth study folder (its "
        "truth.json and kicks.csv) at their seeds, and check that each comes out with "
        "the same reward, outcome, kick time, end time, receiver and violations. Also "
        "prints the replay's speed per kick. Exit code 1 if any kick differs.",
    )
    p.add_argument("folder", help="a truth study folder, e.g. runs/paper/truth-time")
    p.add_argument("--kicks", type=whole_arg, default=100, metavar="N", help="kicks (default 100)")
    p.add_argument("--seed", type=whole_arg, default=0, help="which kicks are drawn (default 0)")
    p.add_argument(
        "--workers", type=whole_arg, default=os.cpu_count() or 1, metavar="K",
        help="processes (default: all cores)",
    )  # fmt: skip
    p.add_argument("--json", action="store_true", help="print the report as one JSON object")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from fkmujoco.experiments.replay import replay_study

    report = replay_study(
        args.folder, args.kicks, args.seed, args.workers, progress=not args.no_progress
    )
    if report.environment_differences is None:
        print(
            f"fkmujoco: warning: {args.folder} recorded no environment; the study may have "
            "been made with other versions",
            file=sys.stderr,
        )
    elif report.environment_differences:
        print(
            f"fkmujoco: warning: {args.folder} was made in another environment: "
            + "; ".join(report.environment_differences),
            file=sys.stderr,
        )
    if args.json:
        print(json.dumps(report.as_json()))
    else:
        print(
            f"{report.folder} ({report.defense}): {report.identical} of {report.replayed} "
            f"replayed kicks identical (of {report.kicks_in_study} in the study), "
            f"{report.wall_seconds:.0f} s on {report.workers} worker(s)"
        )
        for d in report.differing:
            fields = ", ".join(
                f"{k} {_cell(str(v['study']))} -> {_cell(v['replay'])}"
                for k, v in d.items()
                if isinstance(v, dict)
            )
            print(f"  differs: {d['plan']} at ({d['x']:g}, {d['y']:g}) seed {d['seed']}: {fields}")
        print(
            f"  speed: median {report.sim_over_wall_per_kick_median:.1f}x real time per kick "
            f"and worker (10th percentile {report.sim_over_wall_per_kick_p10:.1f}x)"
        )
    return 1 if report.differing else 0
