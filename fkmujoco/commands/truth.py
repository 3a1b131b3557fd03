"""``fkmujoco truth``: the true expected reward of every plan against one defense.

A thin adapter over :func:`fkmujoco.experiments.truth.run_truth`: every option is a
field of :class:`~fkmujoco.experiments.truth_config.TruthConfig` (its flag, help and
default come from there) and may also come from ``--config FILE.toml`` (keys mirror
the long flags, at the top level or in a ``[truth]`` table); the command line
overrides the file.
"""

from __future__ import annotations

import argparse
import json
import sys


def register(subparsers: argparse._SubParsersAction) -> None:
    from fkmujoco.experiments.config import add_arguments
    from fkmujoco.experiments.truth_config import TruthConfig

    p = subparsers.add_parser(
        "truth",
        help="simulate many kicks per plan on a grid and model the true reward map",
        description="Simulated free kicks for every plan against defense D on a grid of the "
        "forward-left quadrant (about 1000 per plan by default), modelled with one GP per "
        "plan, written as a reward map (map.csv: x,y,plan,reward, the learner's format) plus "
        "the table of every kick (kicks.csv). Uses every core; interrupted and run again with "
        "the same options, it resumes without losing or repeating a finished kick. Relative "
        "paths in --config are relative to the config file's folder.",
    )
    add_arguments(p, TruthConfig)
    p.add_argument(
        "--take-over", action="append", metavar="DIR", default=None,
        help="start a new study with the kicks that the truth study DIR played of its plans "
        "(the same game and seed; each plan's definition and the physics checked; "
        "repeatable, the first DIR holding a plan gives it), then play the rest; on a "
        "study composed so, resume it",
    )  # fmt: skip
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from fkmujoco.experiments.truth import TruthConfig, run_truth

    cfg = TruthConfig.from_args(args)
    out = cfg.out or f"runs/truth-{cfg.defense}"
    if args.take_over:
        from fkmujoco.experiments.truth_compose import compose_once

        composed = compose_once(cfg, out, args.take_over)
        for plan, t in (composed or {}).get("taken", {}).items():
            print(f"took over {t['kicks']} kicks of {plan} from {t['from']}", file=sys.stderr)
    summary = run_truth(cfg, out, progress=not args.no_progress)
    if cfg.json:
        print(json.dumps(summary, indent=2))
    else:
        print(
            f"truth for {cfg.defense}: {summary['kicks']} kicks ({summary['new_kicks']} new) "
            f"on {summary['spots']} spots, {summary['wall_seconds']:.0f} s"
        )
        for p, r in summary["goal_rate_per_plan"].items():
            share = summary["optimal_plan_share"][p]
            print(f"  {p}: goal rate {r:.2f}, best at {100 * share:.0f}% of the spots")
        if summary["maps_written"]:
            print(f"wrote {out}/map.csv, map_fine.csv, empirical.csv, kicks.csv, summary.json")
        else:
            print(f"nothing new to play: {out}/ is as it was (no file written)")
    return 0
