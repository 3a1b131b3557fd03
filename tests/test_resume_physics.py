"""A study is resumed only under the physics it was made with (docs/robustness.md, "One
physics"): same seeds give other episodes on another MuJoCo or CPU, so kicks of two
physics under one record would be a mixed study that says it is one. Refused in one
line before anything is written; with ``allow_mixed`` the new kick rows say what played
them and the record keeps the environment the study was made under before."""

from __future__ import annotations

import csv
import json
import re
from dataclasses import replace
from pathlib import Path

import pytest

from fkmujoco.errors import UserError
from fkmujoco.experiments.learn import LearnConfig, run_learning
from fkmujoco.experiments.store import EARLIER
from fkmujoco.experiments.truth import TruthConfig, run_truth
from fkmujoco.provenance import environment, worker_versions

GRID = dict(grid_step=1.0, x_range=(2.0, 3.0), y_range=(2.0, 2.0))


def _elsewhere(record: Path) -> dict:
    """Make the study's record say it was made on another MuJoCo and CPU; that record."""
    saved = json.loads(record.read_text())
    saved["environment"]["packages"]["mujoco"] = "9.9.9"
    saved["environment"]["cpu"] = "Another CPU"
    record.write_text(json.dumps(saved, indent=2) + "\n")
    return saved["environment"]


def _rows(path: Path) -> list[dict]:
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


@pytest.fixture
def truth_study(two_plans_file, tmp_path) -> tuple[TruthConfig, Path]:
    cfg = TruthConfig(defense="none", kicks_per_plan=2, plans_file=str(two_plans_file), **GRID)
    out = tmp_path / "study"
    run_truth(cfg, out, workers=1, progress=False)
    return cfg, out


def test_a_truth_study_of_another_physics_is_not_grown(truth_study, folder_bytes):
    cfg, out = truth_study
    _elsewhere(out / "truth.json")
    before = folder_bytes(out)
    with pytest.raises(UserError) as err:
        run_truth(replace(cfg, kicks_per_plan=4), out, workers=1, progress=False)
    line = str(err.value)
    assert "\n" not in line and "was made under another physics" in line
    assert re.search(r"mujoco: 9\.9\.9 -> .*; cpu: Another CPU -> ", line), line
    assert "--allow-mixed" in line
    assert folder_bytes(out) == before  # nothing written


def test_a_finished_study_of_another_physics_is_still_read(truth_study, folder_bytes):
    """Nothing to add, nothing mixed: its maps are read as they are (a warning only)."""
    cfg, out = truth_study
    _elsewhere(out / "truth.json")
    before = folder_bytes(out)
    assert run_truth(cfg, out, workers=1, progress=False)["maps_written"] is False
    assert folder_bytes(out) == before


def test_allow_mixed_grows_it_and_every_new_kick_says_what_played_it(truth_study, folder_bytes):
    cfg, out = truth_study
    old = _elsewhere(out / "truth.json")
    mixed = replace(cfg, kicks_per_plan=4, allow_mixed=True)
    assert run_truth(mixed, out, workers=1, progress=False)["new_kicks"] == 4
    rows = _rows(out / "kicks.csv")
    here = worker_versions(environment())
    assert [r["worker_versions"] for r in rows if r["rep"] == "0"] == ["", "", "", ""]
    assert [r["worker_versions"] for r in rows if r["rep"] == "1"] == [here] * 4
    record = json.loads((out / "truth.json").read_text())
    assert record[EARLIER] == [old]  # the environment the first kicks were played under
    assert record["environment"]["packages"]["mujoco"] == environment()["packages"]["mujoco"]
    # resumed again here: the same physics as the record now, and the history is kept
    before = folder_bytes(out)
    assert run_truth(replace(cfg, kicks_per_plan=4), out, workers=1, progress=False)[
        "maps_written"
    ] is False  # fmt: skip
    assert folder_bytes(out) == before
    run_truth(replace(cfg, kicks_per_plan=6), out, workers=1, progress=False)
    record = json.loads((out / "truth.json").read_text())
    assert record[EARLIER] == [old]
    assert [r["worker_versions"] for r in _rows(out / "kicks.csv") if r["rep"] == "2"] == [""] * 4


def test_the_command_line_refuses_it_in_one_line_with_exit_2(truth_study, two_plans_file):
    import subprocess
    import sys

    cfg, out = truth_study
    _elsewhere(out / "truth.json")
    args = [sys.executable, "-m", "fkmujoco", "truth", "--defense", "none", "--plans",
            str(two_plans_file), "--grid", "1.0", "--x-range", "2.0", "3.0", "--y-range",
            "2.0", "2.0", "--kicks-per-plan", "4", "--out", str(out), "--no-progress",
            "--allow-dirty"]  # fmt: skip
    done = subprocess.run(args, capture_output=True, text=True, timeout=600)
    errors = [x for x in done.stderr.splitlines() if "warning" not in x]
    assert done.returncode == 2 and len(errors) == 1, done.stderr
    assert "was made under another physics" in errors[0]


def _learn(tmp_path: Path, name: str, **kw) -> LearnConfig:
    return LearnConfig(policy="gp-ucb", runs=2, kicks=5, seed=3, out=str(tmp_path / name), **kw)


def test_a_learning_run_of_another_physics_is_not_resumed(tmp_path, folder_bytes):
    whole = run_learning(_learn(tmp_path, "whole"))
    part = tmp_path / "part"
    run_learning(_learn(tmp_path, "part"))
    lines = (part / "records.csv").read_text().splitlines(keepends=True)
    (part / "records.csv").write_text("".join(lines[:7]))  # as if stopped after 6 kicks
    (part / "results.json").unlink()
    old = _elsewhere(part / "run.json")
    before = folder_bytes(part)
    with pytest.raises(UserError, match=r"run\.json was made under another physics"):
        run_learning(_learn(tmp_path, "part"))
    assert folder_bytes(part) == before
    resumed = run_learning(_learn(tmp_path, "part", allow_mixed=True))
    assert resumed.result == whole.result  # (the physics did not really change here)
    tags = [r["worker_versions"] for r in _rows(part / "records.csv")]
    assert tags == [""] * 6 + [worker_versions(environment())] * 4
    assert json.loads((part / "run.json").read_text())[EARLIER] == [old]


def test_a_plan_search_of_another_physics_is_not_resumed(tmp_path, folder_bytes):
    """A search's trials are estimates from kicks: those of two physics in one store
    would be compared as if of one game."""
    from fkmujoco.experiments.design import run_design
    from fkmujoco.experiments.design_config import DesignConfig

    small = dict(defense="none", base="fk1", kicks=2, popsize=4, workers=1, parallel=1)
    out = tmp_path / "search"
    run_design(DesignConfig(**small, trials=2, out=str(out)), progress=False)
    old = _elsewhere(out / "design.json")
    before = folder_bytes(out)
    run_design(DesignConfig(**small, trials=2, out=str(out)), progress=False)  # nothing left
    assert folder_bytes(out) == before  # not refused: it adds no kick (as truth and learn)
    with pytest.raises(UserError, match=r"design\.json was made under another physics"):
        run_design(DesignConfig(**small, trials=4, out=str(out)), progress=False)
    assert folder_bytes(out) == before
    grown = DesignConfig(**small, trials=4, out=str(out), allow_mixed=True)
    run_design(grown, progress=False)
    assert len(_rows(out / "trials.csv")) == 4
    assert json.loads((out / "design.json").read_text())[EARLIER] == [old]

    # its held-out verdict: the same rule for the fresh kicks
    from fkmujoco.experiments.design_config import HeldOutConfig
    from fkmujoco.experiments.design_verdict import run_held_out

    held = tmp_path / "held"
    opts = dict(designs=str(out), cross_kicks=0, workers=1, out=str(held))
    run_held_out(HeldOutConfig(**opts, kicks=4), progress=False)
    lines = (held / "kicks.csv").read_text().splitlines(keepends=True)
    (held / "kicks.csv").write_text("".join(lines[:3]))  # as if stopped after 2 kicks
    old = _elsewhere(held / "held-out.json")
    before = folder_bytes(held)
    with pytest.raises(UserError, match=r"held-out\.json was made under another physics"):
        run_held_out(HeldOutConfig(**opts, kicks=4), progress=False)
    assert folder_bytes(held) == before
    run_held_out(HeldOutConfig(**opts, kicks=4, allow_mixed=True), progress=False)
    assert len(_rows(held / "kicks.csv")) == len(lines) - 1
    assert json.loads((held / "held-out.json").read_text())[EARLIER] == [old]
