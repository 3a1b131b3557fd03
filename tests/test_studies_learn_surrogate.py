"""GP-UCB on the principled set's maps (studies/learn_surrogate.py): the entry point rebuilds
the committed learning.json from the committed maps and regret arrays."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.parametrize("study", ["plans-principled", "calibrated/plans-principled"])
def test_the_committed_learning_is_rebuilt_from_its_cache(tmp_path, study):
    src = ROOT / "runs" / study
    for f in (*src.glob("truth-*/map.csv"), *src.glob("controls-cache/*.npy")):
        dest = tmp_path / f.relative_to(src)
        dest.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(f, dest)
    cmd = [sys.executable, "-m", "studies.learn_surrogate", str(tmp_path)]
    done = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    assert (tmp_path / "learning.json").read_bytes() == (src / "learning.json").read_bytes()
    assert len(done.stdout.splitlines()) == 2 + 3 * 3  # head, rule, 3 defenses x 3 learners


def test_the_entry_point_refuses_a_missing_draft_in_one_line(tmp_path, one_line_error):
    from studies.learn_surrogate import main

    err = one_line_error(main, ["--draft", str(tmp_path / "none.json")])
    assert "no such controls.json" in err
