"""``fkmujoco design`` (search plans by simulation) and ``fkmujoco held-out`` (their
verdict on fresh kicks): thin adapters over :mod:`fkmujoco.experiments.design` and
:mod:`fkmujoco.experiments.design_verdict`. Every option is a field of
``DesignConfig`` / ``HeldOutConfig`` (flag, help and default come from there,
:mod:`fkmujoco.experiments.config`) and may come from ``--config FILE.toml`` (keys as the
long flags, at the top level or in a ``[design]`` / ``[held-out]`` table); the command
line wins.
"""

from __future__ import annotations

import argparse
import json
import sys

DESIGN_DESCRIPTION = (
    "Search a free-kick plan (its four receivers' setup and target points, 16 numbers "
    "within --reach of a base plan's) that maximises the goal rate against a defense, or "
    "a weighted mixture, over the forward-left quadrant, each candidate played on the same "
    "spots and seeds. Optuna ask-and-tell (CMA-ES by default) over the local pool or Ray; "
    "the study lives in an RDB store (SQLite in --out by default, --storage URL for a "
    "server shared by several machines) and an interrupted search resumes from it. Writes "
    "kicks.csv, trials.csv, report.json, history.png and best.toml into --out. Relative "
    "paths in --config are relative to the config file's folder. See docs/design.md."
)
HELD_OUT_DESCRIPTION = (
    "The honest measure of finished searches: each one's best designed plan played on "
    "fresh spots and seeds (a stream apart from every search's), paired on the same kicks "
    "with the search's base plan, with 95 % intervals of the paired difference; and a cross "
    "table (each designed plan against every defense). Writes kicks.csv, verdicts.json, "
    "verdicts.md, plans.toml (the designed plans, for kick, truth and learn) and plans.png."
)


def register(subparsers: argparse._SubParsersAction) -> None:
    from fkmujoco.experiments.config import add_arguments
    from fkmujoco.experiments.design_config import DesignConfig, HeldOutConfig

    p = subparsers.add_parser(
        "design",
        help="search free-kick plans by simulation against a defense (Optuna)",
        description=DESIGN_DESCRIPTION,
    )
    add_arguments(p, DesignConfig)
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=run_design_command)
    h = subparsers.add_parser(
        "held-out",
        help="the held-out verdict of finished plan searches (fresh kicks, paired)",
        description=HELD_OUT_DESCRIPTION,
    )
    add_arguments(h, HeldOutConfig)
    h.add_argument("--no-progress", action="store_true", help="no progress bar")
    h.set_defaults(func=run_held_out_command)


def run_design_command(args: argparse.Namespace) -> int:
    from fkmujoco.experiments.design import report_text, run_design
    from fkmujoco.experiments.design_config import DesignConfig

    cfg = DesignConfig.from_args(args)
    report = run_design(cfg, progress=not args.no_progress)
    if cfg.json:
        print(json.dumps(report, indent=2))
    else:
        print(report_text(report))
    return 0


def run_held_out_command(args: argparse.Namespace) -> int:
    from fkmujoco.experiments.design_config import HeldOutConfig
    from fkmujoco.experiments.design_verdict import run_held_out, verdict_text

    cfg = HeldOutConfig.from_args(args)
    res = run_held_out(cfg, progress=not args.no_progress)
    if cfg.json:
        print(json.dumps(res, indent=2))
    else:
        print(verdict_text(res))
        print(f"wrote {cfg.out}/verdicts.json, verdicts.md, plans.toml, plans.png", file=sys.stderr)
    return 0
