"""The two kickers' maps compared (studies/compare_kickers.py): the entry point rebuilds the
committed runs/calibrated/compare.json from the committed kicks."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CALIBRATED = ROOT / "runs" / "calibrated"


def test_the_committed_comparison_is_rebuilt_from_the_committed_kicks(tmp_path):
    for f in (*CALIBRATED.glob("truth-*/kicks.csv"), *CALIBRATED.glob("truth-*/map.csv"),
              CALIBRATED / "controls" / "controls.json"):  # fmt: skip
        dest = tmp_path / f.relative_to(CALIBRATED)
        dest.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(f, dest)
    cmd = [sys.executable, "-m", "studies.compare_kickers", str(tmp_path), "runs/paper"]
    done = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    assert (tmp_path / "compare.json").read_bytes() == (CALIBRATED / "compare.json").read_bytes()
    assert done.stdout.startswith("| defense | kicker | goal rate |")


def test_the_entry_point_wants_both_roots_or_neither(one_line_error):
    from studies.compare_kickers import main

    assert "both roots or neither" in one_line_error(main, ["runs/calibrated"])
