"""``fkmujoco truth``: the true expected reward of every plan against one defense."""

from __future__ import annotations

import argparse
import json

from fkmujoco.errors import UserError
from fkmujoco.game.defenses.registry import describe_defenses
from fkmujoco.game.pass_scores import describe_pass_scores

_KEYS = {
    "defense": str,
    "kicks_per_plan": int,
    "grid": float,
    "x_range": list,
    "y_range": list,
    "seed": int,
    "workers": int,
    "backend": str,
    "address": str,
    "out": str,
    "plans": str,
    "record": str,
    "pass_score": str,
    "json": bool,
}
_PATHS = ("out", "plans", "record")
_FIELD = {"grid": "grid_step", "plans": "plans_file", "record": "record_dir"}
"""Option names (the flags') that TruthConfig spells otherwise."""


def _number(text: str) -> float:
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None


def _whole(text: str) -> int:
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None


def register(subparsers: argparse._SubParsersAction) -> None:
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
    p.add_argument("--config", metavar="FILE.toml", help="options from a TOML file (flags win)")
    p.add_argument("--defense", help=describe_defenses())
    p.add_argument("--kicks-per-plan", type=_whole, metavar="N", help="default 1000")
    p.add_argument("--grid", type=_number, metavar="STEP", help="grid step in m (default 0.5)")
    p.add_argument("--x-range", type=_number, nargs=2, metavar=("LO", "HI"), help="default 0.5 4.0")
    p.add_argument("--y-range", type=_number, nargs=2, metavar=("LO", "HI"), help="default 0.5 2.5")
    p.add_argument("--seed", type=_whole, help="base seed (default 0)")
    p.add_argument("--workers", type=_whole, metavar="K", help="processes (default: all cores)")
    p.add_argument(
        "--backend",
        choices=("local", "ray"),
        help="where the kicks run: local processes (default) or a Ray cluster (docs/scaling.md)",
    )
    p.add_argument(
        "--address",
        metavar="ADDR",
        help="with --backend ray: the cluster to join (host:port, or auto); default: a Ray "
        "of this machine's own",
    )
    p.add_argument("--out", metavar="DIR", help="output folder (default runs/truth-D)")
    p.add_argument("--plans", metavar="FILE", help="plan file (default: the built-in six)")
    p.add_argument("--record", metavar="DIR", help="record one episode per (plan, spot) here")
    p.add_argument(
        "--pass-score",
        metavar="NAME",
        help=f"how the kicker rates its passes: {describe_pass_scores()} (default heuristic)",
    )
    p.add_argument("--json", action="store_true", default=None, help="print the summary as JSON")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=run)


def _from_config(path: str) -> dict:
    from fkmujoco.experiments.config import config_path, read_toml

    data = read_toml(path)
    data = data.get("truth", data)
    out = {}
    for k, v in data.items():
        key = k.replace("-", "_")
        if key not in _KEYS:
            raise UserError(f"config file {path}: unknown key {k!r}")
        kind = _KEYS[key]
        ok = isinstance(v, kind) and not (kind is int and isinstance(v, bool))
        if not ok and not (kind is float and isinstance(v, int) and not isinstance(v, bool)):
            raise UserError(f"config file {path}: {k} = {v!r} is not a {kind.__name__}")
        out[key] = config_path(path, v) if key in _PATHS else v
    return out


def run(args: argparse.Namespace) -> int:
    from fkmujoco.experiments.truth import TRUTH_DEFAULTS, TruthConfig, run_truth

    o = _from_config(args.config) if args.config else {}
    for k in _KEYS:
        v = getattr(args, k, None)
        if v is not None:
            o[k] = v
    if not o.get("defense"):
        raise UserError(f"--defense is required ({describe_defenses()})")
    local = ("workers", "backend", "address", "out", "json")  # not the study's options
    given = {_FIELD.get(k, k): v for k, v in o.items() if k not in local}
    for k in ("x_range", "y_range"):
        if k in given and isinstance(given[k], list):
            given[k] = tuple(given[k])
    cfg = TruthConfig(**{**TRUTH_DEFAULTS, **given})
    out = o.get("out") or f"runs/truth-{cfg.defense}"
    backend = None
    if o.get("backend") not in (None, "local", "ray"):
        raise UserError(f"backend {o['backend']!r} is not local or ray")
    if o.get("address") is not None and o.get("backend") != "ray":
        raise UserError(f"--address {o['address']!r} needs --backend ray")
    if o.get("backend") == "ray":
        from fkmujoco.experiments.runner import default_workers, make_backend

        workers = o.get("workers") or default_workers()
        backend = make_backend("ray", workers, o.get("address"))
    try:
        summary = run_truth(
            cfg, out, workers=o.get("workers"), progress=not args.no_progress, backend=backend
        )
    finally:
        if backend is not None:
            backend.close()
    if o.get("json"):
        print(json.dumps(summary, indent=2))
    else:
        print(
            f"truth for {cfg.defense}: {summary['kicks']} kicks ({summary['new_kicks']} new) "
            f"on {summary['spots']} spots, {summary['wall_seconds']:.0f} s"
        )
        for p, r in summary["goal_rate_per_plan"].items():
            share = summary["optimal_plan_share"][p]
            print(f"  {p}: goal rate {r:.2f}, best at {100 * share:.0f}% of the spots")
        print(f"wrote {out}/map.csv, map_fine.csv, empirical.csv, kicks.csv, summary.json")
    return 0
