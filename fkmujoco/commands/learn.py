"""``fkmujoco learn``: R online-learning runs of K free kicks, regret against a true map.

A thin adapter over :mod:`fkmujoco.experiments.learn`: every option is a field
of ``LearnConfig`` (its flag, help and default come from there,
:mod:`fkmujoco.experiments.config`) and may also come from ``--config FILE.toml``
(keys mirror the long flags, at the top level or in a ``[learn]`` table); the
command line overrides the file. A ``[sim]`` table of the file is passed as
keyword arguments to the simulator source.
"""

from __future__ import annotations

import argparse
import json
import sys

DESCRIPTION = (
    "Run R independent online-learning runs of K free kicks from uniformly drawn legal "
    "spots of a true reward map and report the regret (Eq. 2) per kick, mean and 95% CI "
    "over runs. Reward-map CSV: header x,y,plan,reward (rbar of each plan at each grid "
    "point, field frame, metres). Options may come from --config FILE.toml (same names; "
    "relative paths in it are relative to its folder); the command line wins. An --out "
    "folder that exists is resumed if its options match and refused, naming the option, "
    "if not. See docs/learning.md."
)


def register(subparsers: argparse._SubParsersAction) -> None:
    from fkmujoco.experiments.config import add_arguments
    from fkmujoco.experiments.learn_config import LearnConfig

    p = subparsers.add_parser(
        "learn",
        help="online learning of free-kick plans (GP-UCB and baselines) against a reward map",
        description=DESCRIPTION,
    )
    add_arguments(p, LearnConfig)
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from fkmujoco.experiments.learn import LearnConfig, run_learning, table_text

    cfg = LearnConfig.from_args(args)
    res = run_learning(cfg, progress=not getattr(args, "no_progress", False))
    text = json.dumps(res.result, indent=2)
    if cfg.json:
        print(text)
    else:
        print(table_text(res.result))
        if res.out is not None and res.new_kicks:
            print(f"wrote {res.out}/results.json, per_kick.csv, records.csv", file=sys.stderr)
        elif res.out is not None:
            print(f"nothing new to play: {res.out}/ holds every kick", file=sys.stderr)
    return 0
