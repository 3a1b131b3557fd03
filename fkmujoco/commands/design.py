"""``fkmujoco design`` (search plans by simulation) and ``fkmujoco held-out`` (their
verdict on fresh kicks): thin adapters over :mod:`fkmujoco.experiments.design` and
:mod:`fkmujoco.experiments.design_verdict`. Every option is a field of
``DesignConfig`` / ``HeldOutConfig`` (flag, help and default come from there) and may
come from ``--config FILE.toml``; the command line wins.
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
    "kicks.csv, trials.csv, report.json, history.png and best.toml into --out. "
    "See docs/design.md."
)
HELD_OUT_DESCRIPTION = (
    "The honest measure of finished searches: each one's best designed plan played on "
    "fresh spots and seeds (a stream apart from every search's), paired on the same kicks "
    "with the search's base plan, with 95 % intervals of the paired difference; and a cross "
    "table (each designed plan against every defense). Writes kicks.csv, verdicts.json, "
    "verdicts.md, plans.toml (the designed plans, for kick, truth and learn) and plans.png."
)


def _add_fields(p: argparse.ArgumentParser, cls: type) -> None:
    from fkmujoco.experiments.design_config import option_fields
    from fkmujoco.experiments.learn_config import flag

    p.add_argument("--config", metavar="FILE.toml", help="TOML file of options (flags win)")
    for f in option_fields(cls):
        m = f.metadata
        shown = f.default is None or m["switch"]
        help_ = m["help"] if shown else f"{m['help']} (default {f.default})"
        if m["switch"]:
            p.add_argument(flag(f.name), action="store_true", default=None, help=help_)
        else:
            p.add_argument(
                flag(f.name), dest=f.name, default=None, metavar=m["metavar"], help=help_,
                choices=m["choices"],
            )  # fmt: skip
    p.add_argument("--no-progress", action="store_true", help="no progress bar")


def register(subparsers: argparse._SubParsersAction) -> None:
    from fkmujoco.experiments.design_config import DesignConfig, HeldOutConfig

    p = subparsers.add_parser(
        "design",
        help="search free-kick plans by simulation against a defense (Optuna)",
        description=DESIGN_DESCRIPTION,
    )
    _add_fields(p, DesignConfig)
    p.set_defaults(func=run_design_command)
    h = subparsers.add_parser(
        "held-out",
        help="the held-out verdict of finished plan searches (fresh kicks, paired)",
        description=HELD_OUT_DESCRIPTION,
    )
    _add_fields(h, HeldOutConfig)
    h.set_defaults(func=run_held_out_command)


def _options(args: argparse.Namespace, cls: type) -> dict:
    from fkmujoco.experiments.design_config import option_fields

    return {f.name: getattr(args, f.name, None) for f in option_fields(cls)}


def run_design_command(args: argparse.Namespace) -> int:
    from fkmujoco.experiments.design import report_text, run_design
    from fkmujoco.experiments.design_config import DesignConfig

    cfg = DesignConfig.from_options(_options(args, DesignConfig), args.config)
    report = run_design(cfg, progress=not args.no_progress)
    if cfg.json:
        print(json.dumps(report, indent=2))
    else:
        print(report_text(report))
    return 0


def run_held_out_command(args: argparse.Namespace) -> int:
    from fkmujoco.experiments.design_config import HeldOutConfig
    from fkmujoco.experiments.design_verdict import run_held_out, verdict_text

    cfg = HeldOutConfig.from_options(_options(args, HeldOutConfig), args.config)
    res = run_held_out(cfg, progress=not args.no_progress)
    if cfg.json:
        print(json.dumps(res, indent=2))
    else:
        print(verdict_text(res))
        print(f"wrote {cfg.out}/verdicts.json, verdicts.md, plans.toml, plans.png", file=sys.stderr)
    return 0
