"""``fkmujoco physics``: run the validation studies and print the report."""

from __future__ import annotations

import argparse
import json

from fkmujoco.errors import UserError

STUDY_NAMES = ("rollout", "kick", "drive", "dribbler", "bounce")
"""The studies' names for --help, which must not load MuJoCo to show them; a test
holds them equal to ``fkmujoco.physics.studies.STUDIES``."""


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "physics",
        help="validate the physics: ball roll-out, kicks, omni drive, dribbler, bounces",
        description="Run the physics validation studies and print, for each measurement, "
        "its value, target and pass/fail. Exit code 1 if any fails.",
    )
    p.add_argument("--json", action="store_true", help="print a JSON list of items")
    p.add_argument(
        "--study",
        action="append",
        metavar="NAME",
        help=f"run only these studies (repeatable): {', '.join(STUDY_NAMES)}",
    )
    p.add_argument(
        "--plots", metavar="DIR", help="also write PNG plots (ball speed, kick calibration)"
    )
    p.add_argument(
        "--calibrate",
        action="store_true",
        help="refit the kicker's force tables and write them to the package's "
        "fkmujoco/data/kicker_calibration.json (the simulator reads it from there)",
    )
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from fkmujoco.physics.studies import STUDIES, calibrate_kicker, run_studies

    if args.calibrate:
        from fkmujoco.physics.calibration import write_kicker_calibration

        cal, err = calibrate_kicker()
        print(f"plain:     {cal.plain}")
        print(f"dribbling: {cal.dribbling}")
        for mode, e in err.items():
            print(f"last residual {mode}: " + ", ".join(f"{x:+.3f}" for x in e))
        print(f"wrote {write_kicker_calibration(cal, residuals=err)}")
        return 0
    names = args.study or list(STUDIES)
    for n in names:
        if n not in STUDIES:
            raise UserError(f"unknown study {n!r} (choose from {', '.join(STUDIES)})")
    items, series = run_studies(names)
    if args.plots:
        from fkmujoco.physics.plots import write_physics_plots

        for path in write_physics_plots(series, args.plots):
            if not args.json:
                print(f"wrote {path}")
    if args.json:
        print(json.dumps([i.as_json() for i in items], indent=1))
    else:
        width = max(len(i.name) for i in items)
        print(f"{'measurement':{width}s}  {'value':>10s}  {'target':16s}  result")
        for i in items:
            verdict = "pass" if i.passed else "FAIL"
            unit = f" {i.unit}" if i.unit and i.unit != "fraction" else ""
            print(f"{i.name:{width}s}  {i.value:10.4f}  {i.target + unit:16s}  {verdict}")
        print(f"{sum(i.passed for i in items)} passed, {sum(not i.passed for i in items)} failed")
    return 0 if all(i.passed for i in items) else 1
