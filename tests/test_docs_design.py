"""docs/design.md: its example against a user's own defense runs as written (a real
search and held-out verdict with a tiny budget), in a folder of the test's own."""

import re
from pathlib import Path

from fkmujoco.game.defenses.registry import DEFENSES
from fkmujoco.game.plans import load_plans

DOC = Path(__file__).resolve().parents[1] / "docs" / "design.md"


def test_the_own_defense_example_runs(tmp_path, monkeypatch, capsys):
    blocks = re.findall(r"^```python\n(.*?)^```", DOC.read_text(), flags=re.S | re.M)
    example = next(b for b in blocks if "DEFENSES.register" in b)
    monkeypatch.chdir(tmp_path)
    saved = DEFENSES.snapshot()
    try:
        exec(compile(example, str(DOC), "exec"), {"__name__": "design_doc"})
    finally:
        DEFENSES.restore(saved)
    printed = capsys.readouterr().out.split()
    assert len(printed) == 3 and all(-1 <= float(v) <= 1 for v in printed)
    designed = load_plans(tmp_path / "runs/design-low-block-held-out/plans.toml")
    assert [p.id for p in designed] == ["d-low-block-from-fk1"]
