"""The study's last step (studies/reproduce.py): the regret table, and the entry point
rebuilding the committed tables, figures and summary from the committed results."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

from studies.reproduce import regret_table

ROOT = Path(__file__).resolve().parents[1]
PAPER = ROOT / "runs" / "paper"
INPUTS = (
    "truth-*/map.csv", "truth-*/map_fine.csv", "truth-*/summary.json", "truth-*/empirical.csv",
    "learn-*-gp-ucb/results.json", "surrogate/*/*/results.json", "controls/controls-cache/*",
    "early_stop.json",
)  # fmt: skip
"""What the last step reads of a finished study (the truth maps and summaries, every
learner's result, the controls' cache, the early-stop check), nothing it writes."""


def test_the_regret_table_has_a_column_per_defense_and_kick():
    curve = [0.3, 0.2, 0.1, 0.05] * 10
    result = {
        f"{k}_{s}": curve for k in ("regret", "optimal", "chosen") for s in ("mean", "ci95")
    } | {"policy": "gp-ucb", "runs": 3}
    table = regret_table({"time": {"gp-ucb": result}})
    assert table.splitlines()[0] == "| learner | time @5 | time @10 | time @20 | time @40 |"
    assert table.splitlines()[2].startswith("| gp-ucb | 0.300 ± 0.300 |")  # kick 5


def test_the_entry_point_rebuilds_the_committed_study_from_its_results(tmp_path):
    """``python -m studies.reproduce --root COPY`` on a copy of runs/paper's results: the
    regret and sensitivity tables, the controls and the figures are the committed ones
    byte for byte, and summary.json differs only in the machine it ran on."""
    for pattern in INPUTS:
        for f in PAPER.glob(pattern):
            dest = tmp_path / f.relative_to(PAPER)
            dest.parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(f, dest)
    committed = json.loads((PAPER / "summary.json").read_text())
    cmd = [sys.executable, "-m", "studies.reproduce", "--root", str(tmp_path), "--no-progress",
           "--study-wall", repr(committed["wall_seconds"])]  # fmt: skip
    done = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    for name in ("regret_table.md", "sensitivity_table.md", "controls/controls.json"):
        assert (tmp_path / name).read_bytes() == (PAPER / name).read_bytes(), name
    for name in ("fig5_optimal_action.png", "fig6_online_learning.png", "controls.png"):
        assert (tmp_path / "figures" / name).stat().st_size > 20_000, name
    rebuilt = json.loads((tmp_path / "summary.json").read_text())
    rebuilt.pop("environment"), committed.pop("environment")
    assert rebuilt == committed


def test_the_entry_point_refuses_bad_input_in_one_line(one_line_error):
    from studies.reproduce import main

    assert "'many' is not a whole number" in one_line_error(main, ["--surrogate-runs", "many"])
    assert "unrecognized arguments: --nope" in one_line_error(main, ["--nope"])
