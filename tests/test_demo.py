"""``fkmujoco demo`` (``make run``) on a fresh clone or from an installed package: its
output folder does not exist yet, and the truth maps it scores regret against ship in
the package (``fkmujoco/data/truth/``), equal to the committed study's."""

import json
import re
from pathlib import Path

import pytest

from fkmujoco.cli import main
from fkmujoco.commands.demo import shipped_truth, shipped_truth_dir

ROOT = Path(__file__).resolve().parents[1]
STUDY = ROOT / "runs" / "paper"
REGRET_ROW = re.compile(r"^\s+1\s+(\d+\.\d{3}) \+- (\d+\.\d{3})\s", re.MULTILINE)


def test_demo_writes_into_a_folder_it_creates_with_its_parents(tmp_path, capsys):
    out = tmp_path / "not" / "yet" / "demo"
    assert main(["demo", "--kicks", "1", "--out", str(out), "--no-progress"]) == 0
    result = json.loads((out / "results.json").read_text())
    assert result["kicks"] == 1 and result["truth"] == str(shipped_truth("combined"))
    assert result["regret_mean"][0] is not None and result["regret_mean"][0] >= 0
    assert (out / "experiment.rrd").is_file() and (out / "episodes" / "kick_0001.rrd").is_file()
    text = capsys.readouterr().out
    assert "outputs in" in text and "shipped as fkmujoco/data/truth/combined" in text
    row = REGRET_ROW.search(text)
    assert row, text  # a number in the regret column, not "n/a"
    assert float(row.group(1)) == pytest.approx(result["regret_mean"][0], abs=5e-4)


def test_a_refused_demo_leaves_no_folder(tmp_path):
    out = tmp_path / "demo"
    assert main(["demo", "--kicks", "1", "--out", str(out), "--defense", "nobody"]) == 2
    assert not out.exists()


def test_a_demo_refused_after_its_folders_were_made_removes_them_all(tmp_path, capsys):
    """The seed is checked by the config's validation, after the folder (which the
    recordings' check needs) was made: the parents it made go too, the rest stays."""
    out = tmp_path / "a" / "b" / "demo"
    assert main(["demo", "--kicks", "1", "--out", str(out), "--seed", str(2**63)]) == 2
    assert "--seed" in capsys.readouterr().err
    assert not (tmp_path / "a").exists() and tmp_path.is_dir()


def test_a_demo_under_a_file_is_one_line(tmp_path, capsys):
    (tmp_path / "f").write_text("")
    assert main(["demo", "--kicks", "1", "--out", str(tmp_path / "f" / "demo")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "cannot create --out" in err


def test_the_shipped_truth_maps_are_the_committed_studys():
    """Byte for byte, every defense the study has a map of: a study made again and
    committed without copying its maps into the package fails here."""
    studied = {p.parent.name.removeprefix("truth-") for p in STUDY.glob("truth-*/map.csv")}
    shipped = {p.parent.name for p in shipped_truth_dir().glob("*/map.csv")}
    assert studied == shipped == {"none", "time", "angle", "combined"}
    for defense in shipped:
        for name in ("map.csv", "truth.json"):
            copy = shipped_truth_dir() / defense / name
            assert copy.read_bytes() == (STUDY / f"truth-{defense}" / name).read_bytes(), copy


def test_a_demo_against_a_defense_without_a_map_says_why(tmp_path, capsys):
    assert shipped_truth("time-shotblock") is None
    out = tmp_path / "demo"
    args = ["demo", "--kicks", "1", "--defense", "time-shotblock", "--out", str(out)]
    assert main([*args, "--no-progress"]) == 0
    text = capsys.readouterr().out
    assert "no truth map ships for the time-shotblock defense" in text
    assert json.loads((out / "results.json").read_text())["regret_mean"] == [None]
