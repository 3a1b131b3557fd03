"""The early-stop check (studies/early_stop.py) through its entry point, on two kicks."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_two_paired_kicks_are_the_committed_checks_first_two(tmp_path):
    """``--episodes 2``: the committed 300-kick check's first two kicks (plan, defense,
    spot, seed), each played stopped and in full; the report lists every disagreement."""
    out = tmp_path / "early_stop.json"
    cmd = [sys.executable, "-m", "studies.early_stop", "--episodes", "2", "--workers", "1",
           "--out", str(out)]  # fmt: skip
    done = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    assert done.stdout.startswith("2 episodes: ")
    r = json.loads(out.read_text())
    committed = json.loads((ROOT / "runs/paper/early_stop.json").read_text())["rows"][:2]
    keys = ("plan", "defense", "ball", "seed")
    assert [[row[k] for k in keys] for row in r["rows"]] == [
        [c[k] for k in keys] for c in committed
    ]
    assert r["episodes"] == 2
    assert r["disagreements"] == sum(x["reward_early"] != x["reward_full"] for x in r["rows"])
    assert all(x["full_end"] >= x["early_end"] for x in r["rows"])


def test_the_entry_point_refuses_bad_input_in_one_line(one_line_error):
    from studies.early_stop import main

    assert "0 must be >= 1" in one_line_error(main, ["--episodes", "0"])
