"""``fkmujoco demo``: the main job on a small built-in default (``make run``).

A short online-learning session of the paper's GP-UCB against the Combined
defense with rewards from the simulation, every kick recorded: the study of
``runs/paper`` in miniature, a few minutes on a laptop. Regret is scored against
that study's truth map of the defense, which ships in the package
(``fkmujoco/data/truth/``, see its README), so an installed package needs no
checkout of the repository.
"""

from __future__ import annotations

import argparse
from importlib import resources
from pathlib import Path

from fkmujoco.errors import UserError
from fkmujoco.game.defenses.registry import DEFENSES


def shipped_truth_dir() -> Path:
    """The package's folder of truth maps, one sub-folder per defense."""
    return Path(str(resources.files("fkmujoco") / "data" / "truth"))


def shipped_truth(defense: str) -> Path | None:
    """The shipped truth map (``map.csv``) of ``defense``, or None if none ships."""
    path = shipped_truth_dir() / defense / "map.csv"
    return path if path.is_file() else None


def _make_folder(out: Path) -> list[Path]:
    """Create ``out`` and its missing parents; the folders made, deepest first, so that
    a refused run can remove exactly them."""
    missing = [p for p in (out, *out.parents) if not p.exists()]
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:  # a parent is a file, or not writable
        raise UserError(f"cannot create --out {str(out)!r}: {exc.strerror}") from None
    return missing


def _whole(text: str) -> int:
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "demo",
        help="the main job on a small default: GP-UCB learning against a simulated defense",
        description="Run a short online-learning session (GP-UCB, one run) against a "
        "defense in the MuJoCo simulation, record every kick and the learner's GP maps as "
        "Rerun files, and print the summary and where the outputs are.",
    )
    p.add_argument("--defense", default="combined", help=DEFENSES.describe())
    p.add_argument("--kicks", type=_whole, default=20, help="free kicks (default 20)")
    p.add_argument("--seed", type=_whole, default=0, help="seed, >= 0 (default 0)")
    p.add_argument(
        "--out",
        default="runs/demo",
        help="output folder, made with its parents (default runs/demo)",
    )
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from fkmujoco.experiments.learn import LearnConfig, run_learning, table_text

    if args.kicks < 1:
        raise UserError(f"--kicks {args.kicks} must be >= 1")
    out = Path(args.out)
    defense = DEFENSES.key(args.defense)  # a known defense, or a UserError naming them
    truth = shipped_truth(defense)
    cfg = LearnConfig(
        source="sim", defense=defense, policy="gp-ucb", runs=1, kicks=args.kicks,
        seed=args.seed, out=str(out), record=str(out / "experiment.rrd"),
        record_episodes=str(out / "episodes"), truth=str(truth) if truth else None,
        allow_dirty=True,  # the demo is not a study: it runs from any checkout (and says which)
    )  # fmt: skip
    if out.exists() and not out.is_dir():
        raise UserError(f"--out {str(out)!r} is a file, not a folder")
    made = _make_folder(out)  # the recordings' folder: validate checks it exists
    try:
        cfg.validate()
    except UserError:
        for folder in made:
            folder.rmdir()  # nothing is left behind by a refused run
        raise
    print(f"GP-UCB, {args.kicks} free kicks against the {defense} defense, simulated in MuJoCo")
    if truth:
        print(f"regret against runs/paper's truth map, shipped as fkmujoco/data/truth/{defense}")
    else:
        shipped = ", ".join(sorted(p.parent.name for p in shipped_truth_dir().glob("*/map.csv")))
        print(
            f"no truth map ships for the {defense} defense (only {shipped}): regret is n/a; "
            "make one with `fkmujoco truth` and learn against it with `fkmujoco learn --truth`"
        )
    res = run_learning(cfg, progress=not args.no_progress)
    print(table_text(res.result))
    episodes = sorted((out / "episodes").glob("*.rrd"))
    print()
    print(f"outputs in {out}/:")
    print("  results.json, per_kick.csv, records.csv   the learning curves and every kick")
    print("  experiment.rrd                           spots, plans, rewards, GP maps per kick")
    print(f"  episodes/kick_0001.rrd ... ({len(episodes)} files)  every simulated free kick")
    print(f"look at one: rerun {out}/episodes/kick_0001.rrd")
    print(f"        or:  fkmujoco inspect {out}/experiment.rrd")
    return 0
