"""Is the kicker's receiver marked (studies/receiver_marking.py): the entry point's table is
the one runs/plans-principled/README.md records, for both plan sets."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _recorded() -> dict[str, str]:
    """The README's rows: ``| fk1 near post | 0.78 / 0.78 | ... |`` by plan id."""
    text = (ROOT / "runs/plans-principled/README.md").read_text()
    rows = re.findall(r"^\| ((?:fk|pr)\d [^|]+)\|((?: [\d.]+ / [\d.]+ \|){3})$", text, re.M)
    return {name.split()[0]: f"| {name.strip()} |{cells}" for name, cells in rows}


@pytest.mark.parametrize("plans", [None, "runs/plans-principled/plans.toml"])
def test_the_recorded_marking_table_is_rebuilt(plans):
    cmd = [sys.executable, "-m", "studies.receiver_marking", *([plans] if plans else [])]
    done = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    rows = done.stdout.splitlines()
    assert len(rows) == 6
    recorded = _recorded()
    for row in rows:
        plan = row.split()[1]
        assert re.sub(r"\| (time|angle|combined) ", "| ", row) == recorded[plan]


def test_the_entry_point_refuses_a_missing_plan_file_in_one_line(tmp_path, one_line_error):
    from studies.receiver_marking import main

    assert "cannot read plans file" in one_line_error(main, [str(tmp_path / "none.toml")])
