"""The project's GP-UCB, unchanged, on the principled set's truth maps (surrogate source,
grid spots: the controls' protocol, experiments/controls.py), beside random and
best-fixed, and the draft set's numbers from runs/paper/controls/controls.json.

Written 2026-12-17 before it was run; nothing in it is a parameter of the learner (the
controls' runs, kicks, seed and windows). Run from the repository root:

    .venv/bin/python runs/plans-principled/learn_surrogate.py [ROOT]

Writes runs/plans-principled/learning.json (the cached regret arrays in
runs/plans-principled/controls-cache/) and prints a Markdown table. With ROOT (added
2026-12-17 07:15 UTC, before runs/calibrated/plans-principled's maps existed), the same
for the truth maps in ROOT, written to ROOT/learning.json and ROOT/controls-cache/.
"""

import json
import sys
from pathlib import Path

import numpy as np

from fkmujoco.experiments.controls import DEFENSES, learners, load_maps, ratio_ci, regret_runs

HERE = Path(__file__).parent
NAMES = ("gp-ucb", "random", "best-fixed")


def window(reg: np.ndarray) -> dict:
    """The issue's criterion: regret at kicks 1-3 and 16-20, and their ratio (under its own
    key: ``ratio`` is the controls' 16-25 / 1, the one ``ratio_ci95`` belongs to)."""
    f, late = float(reg[:, 0:3].mean()), float(reg[:, 15:20].mean())
    return {"kicks1_3": round(f, 4), "kicks16_20": round(late, 4),
            "ratio16_20_over_1_3": round(late / f, 3)}  # fmt: skip


def main() -> None:
    root = Path(sys.argv[1]) if len(sys.argv) > 1 else HERE
    maps = load_maps(root, DEFENSES)
    draft = json.loads((HERE.parent / "paper" / "controls" / "controls.json").read_text())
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
    (root / "learning.json").write_text(json.dumps(out, indent=1) + "\n")


if __name__ == "__main__":
    main()
