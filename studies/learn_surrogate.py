"""The project's GP-UCB, unchanged, on the principled set's truth maps (surrogate source,
grid spots: the controls' protocol, studies/controls.py), beside random and
best-fixed, and the draft set's numbers from runs/paper/controls/controls.json.

Written 2026-12-17 before it was run; nothing in it is a parameter of the learner (the
controls' runs, kicks, seed and windows):

    python -m studies.learn_surrogate [ROOT]

Writes runs/plans-principled/learning.json (the cached regret arrays in
runs/plans-principled/controls-cache/) and prints a Markdown table. With ROOT (added
2026-12-17 07:15 UTC, before runs/calibrated/plans-principled's maps existed), the same
for the truth maps in ROOT, written to ROOT/learning.json and ROOT/controls-cache/.
"""

import argparse
import json
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from fkmujoco.errors import UserError
from studies._cli import REPO, run_study, study_parser, write_result
from studies.controls import DEFENSES, learners, load_maps, ratio_ci, regret_runs

HERE = REPO / "runs" / "plans-principled"
"""The principled plan set's study."""
DRAFT = REPO / "runs" / "paper" / "controls" / "controls.json"
"""The draft set's controls, whose ratios are printed beside."""
NAMES = ("gp-ucb", "random", "best-fixed")


def window(reg: np.ndarray) -> dict:
    """The issue's criterion: regret at kicks 1-3 and 16-20, and their ratio (under its own
    key: ``ratio`` is the controls' 16-25 / 1, the one ``ratio_ci95`` belongs to)."""
    f, late = float(reg[:, 0:3].mean()), float(reg[:, 15:20].mean())
    return {"kicks1_3": round(f, 4), "kicks16_20": round(late, 4),
            "ratio16_20_over_1_3": round(late / f, 3)}  # fmt: skip


def build_parser() -> argparse.ArgumentParser:
    p = study_parser("studies.learn_surrogate", __doc__)
    p.add_argument("root", metavar="ROOT", nargs="?", default=str(HERE),
                   help="the study whose truth-*/ maps the learners run on")  # fmt: skip
    p.add_argument("--draft", metavar="JSON", default=str(DRAFT),
                   help="the controls.json whose ratios are printed beside")  # fmt: skip
    return p


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m studies.learn_surrogate [ROOT]``: ROOT/learning.json and a table."""
    return run_study(build_parser(), _run, argv)


def _run(a: argparse.Namespace) -> None:
    if not Path(a.draft).is_file():
        raise UserError(f"--draft {a.draft!r}: no such controls.json")
    draft = json.loads(Path(a.draft).read_text())
    root = Path(a.root)
    maps = load_maps(root, DEFENSES)
    out: dict = {}
    print("| defense | learner | principled: 1-3 -> 16-20 | 16-25 / 1 [95 %] | draft: 16-25 / 1 |")
    print("|---|---|---|---|---|")
    for d in DEFENSES:
        made = learners(maps[d], None, maps)
        out[d] = {}
        for name in NAMES:
            reg = regret_runs(
                made[name], maps[d], cache=root / "controls-cache" / f"{d}_{name}.npy"
            )
            r = ratio_ci(reg)
            out[d][name] = {**r, **window(reg)}
            w = out[d][name]
            dr = draft["defenses"][d]["learners"][name]
            print(
                f"| {d} | {name} | {w['kicks1_3']:.3f} -> {w['kicks16_20']:.3f} | "
                f"{r['ratio']:.2f} [{r['ratio_ci95'][0]:.2f}, {r['ratio_ci95'][1]:.2f}] | "
                f"{dr['ratio']:.2f} [{dr['ratio_ci95'][0]:.2f}, {dr['ratio_ci95'][1]:.2f}] |"
            )
    write_result(root / "learning.json", json.dumps(out, indent=1) + "\n")


if __name__ == "__main__":
    raise SystemExit(main())
