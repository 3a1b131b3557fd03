"""The study's controls on the calibrated kicker's truth maps (runs/calibrated/truth-*).

Written 2026-12-17 before those maps existed. The same controls, learners, runs, kicks,
seed and windows as runs/paper/controls (fkmujoco.experiments.controls), with two
differences that follow from what exists:

* the library learners' known opponents are this game's maps only: the three defenses,
  and the goalie-only map if runs/calibrated/truth-none is finished (the shot-blocking
  variants were played by the heuristic kicker, so they are left out);
* the positive control's synthetic maps depend only on the grid and the plan ids, which
  are the study's, so their cached regret arrays are copied from runs/paper/controls
  rather than computed again (the same arrays either way).

    .venv/bin/python runs/calibrated/controls.py [WORKERS]     (from the repository root)

Writes runs/calibrated/controls/controls.json and docs/img/controls-calibrated.png.
"""

import json
import shutil
import sys
from pathlib import Path

from fkmujoco.experiments.controls import DEFENSES, LIBRARY, plot_controls, run_controls

HERE = Path(__file__).parent
BASE = HERE.parent / "paper" / "controls" / "controls-cache"


def main() -> None:
    workers = int(sys.argv[1]) if len(sys.argv) > 1 else 1
    cache = HERE / "controls" / "controls-cache"
    cache.mkdir(parents=True, exist_ok=True)
    for f in BASE.glob("c0.*_*.npy"):
        if not (cache / f.name).exists():
            shutil.copy2(f, cache / f.name)
    library = LIBRARY if (HERE / "truth-none" / "map.csv").exists() else DEFENSES
    res = run_controls(HERE, HERE / "controls", workers=workers, variants_root=None,
                       library=library)  # fmt: skip
    plot_controls(res, HERE.parents[1] / "docs" / "img" / "controls-calibrated.png")
    print(json.dumps({d: e["learners"] for d, e in res["defenses"].items()}, indent=1))


if __name__ == "__main__":
    main()
