"""``fkmujoco replay``: replay kicks of a finished truth study and say whether it
reproduces: kick for kick on the machine and versions that made it (exit 1 if a kick
differs), statistically elsewhere (exit 4 if the goal rates disagree); exit codes in
:mod:`fkmujoco.errors`."""

from __future__ import annotations

import argparse
import json
import os
import sys

from fkmujoco.errors import Exit
from fkmujoco.values import whole_arg

SHOWN_ELSEWHERE = 10
"""Differing kicks listed when they are expected to differ (another CPU or versions)."""


def _cell(v: str) -> str:
    """A table cell as shown: an empty one (no receiver, no violation) as "-"."""
    return "-" if v == "" else v


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "replay",
        help="replay kicks of a truth study and check they come out the same",
        description="Replay a random sample of the kicks in a truth study folder (its "
        "truth.json and kicks.csv) at their seeds, and check that each comes out with "
        "the same reward, outcome, kick time, end time, receiver and violations. On "
        "another CPU or other versions than the study recorded, kicks need not replay "
        "bit for bit: the replay then also compares the goal rates per plan and spot "
        "with the study's (McNemar's exact test on the paired kicks; a sign test, a "
        "pooled test and Holm over the cells) and says whether the study reproduces "
        "within noise. Also prints the replay's speed per kick. Exit code 1 if a kick "
        "differs where it must not, 4 if the goal rates are statistically inconsistent, 2 "
        "for bad input.",
    )
    p.add_argument("folder", help="a truth study folder, e.g. runs/paper/truth-time")
    p.add_argument("--kicks", type=whole_arg, default=100, metavar="N", help="kicks (default 100)")
    p.add_argument("--seed", type=whole_arg, default=0, help="which kicks are drawn (default 0)")
    p.add_argument(
        "--per-cell", type=whole_arg, default=None, metavar="N",
        help="replay N kicks of every (plan, spot) instead of --kicks drawn from all",
    )  # fmt: skip
    p.add_argument(
        "--statistics", action="store_true",
        help="compare the goal rates statistically even on the machine and versions that "
        "made the study (done anyway elsewhere)",
    )  # fmt: skip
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
        args.folder, args.kicks, args.seed, args.workers, progress=not args.no_progress,
        per_cell=args.per_cell, statistics=True if args.statistics else None,
    )  # fmt: skip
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
        shown = report.differing if report.same_physics else report.differing[:SHOWN_ELSEWHERE]
        for d in shown:
            fields = ", ".join(
                f"{k} {_cell(str(v['study']))} -> {_cell(v['replay'])}"
                for k, v in d.items()
                if isinstance(v, dict)
            )
            print(f"  differs: {d['plan']} at ({d['x']:g}, {d['y']:g}) seed {d['seed']}: {fields}")
        if len(shown) < len(report.differing):
            print(f"  ... and {len(report.differing) - len(shown)} more differing kicks (--json)")
        print(
            f"  speed: median {report.sim_over_wall_per_kick_median:.1f}x real time per kick "
            f"and worker (10th percentile {report.sim_over_wall_per_kick_p10:.1f}x)"
        )
        if not report.same_physics:
            print(
                "  made on another CPU or other versions: kicks need not replay bit for bit, "
                "their goal rates must agree"
            )
        a = report.agreement
        if a is not None:
            print(f"  goal rates: {a.verdict}")
            for c in a.holm_differing:
                print(f"  differs: {c['plan']} at ({c['x']:g}, {c['y']:g}), p = {c['p_value']:.2g}")
    return exit_code(report)


def exit_code(report) -> int:
    """1: a kick differs where every kick must replay (same CPU and versions); 4: the
    goal rates are statistically inconsistent; 0 otherwise (:class:`~fkmujoco.errors.Exit`)."""
    if report.same_physics and report.differing:
        return Exit.DIFFERS
    if report.agreement is not None and not report.agreement.consistent:
        return Exit.INCONSISTENT
    return Exit.OK
