"""A truth study started from the kicks other studies played of its plans
(fkmujoco/experiments/truth_compose.py, ``fkmujoco truth --take-over``): what it takes,
the seeds it keeps, and what it refuses, each before anything is written."""

from __future__ import annotations

import csv
import dataclasses
import json
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import pytest

from fkmujoco.errors import UserError
from fkmujoco.experiments.truth import TruthConfig, read_kicks, run_truth
from fkmujoco.experiments.truth_compose import compose_truth
from fkmujoco.game.plans import load_plans, plans_toml
from fkmujoco.provenance import environment, same_physics, worker_versions

ROOT = Path(__file__).resolve().parents[1]
GRID = dict(grid_step=1.0, x_range=(2.0, 3.0), y_range=(2.0, 2.0))
PLAYED = ("plan", "x", "y", "rep", "seed", "reward", "outcome", "kick_time", "receiver")


def _cfg(plans_file: Path, **kw) -> TruthConfig:
    return TruthConfig(
        **{"defense": "none", "kicks_per_plan": 2, "plans_file": str(plans_file), **GRID, **kw}
    )


@pytest.fixture(scope="module")
def base(two_plans_file, tmp_path_factory) -> Path:
    """A finished study of the two plans, 2 spots x 2 repetitions (with plan hashes)."""
    out = tmp_path_factory.mktemp("base") / "study"
    run_truth(_cfg(two_plans_file, kicks_per_plan=4), out, workers=1, progress=False)
    return out


@pytest.fixture(scope="module")
def new_set(two_plans_file, tmp_path_factory) -> Path:
    """A plan set of the base's second plan, first now, and a plan of its own."""
    first, second = load_plans(str(two_plans_file))
    own = dataclasses.replace(first, id="own", name="own plan")
    path = tmp_path_factory.mktemp("set") / "set.toml"
    path.write_text(plans_toml([second, own]))
    return path


def test_it_takes_the_plans_kicks_with_their_seeds_and_truth_plays_the_rest(
    base, new_set, tmp_path
):
    out = tmp_path / "new"
    cfg = _cfg(new_set, kicks_per_plan=4)
    answer = compose_truth(cfg, out, [base])
    second = load_plans(str(new_set))[0].id
    assert answer["taken"] == {second: {"from": str(base), "kicks": 4}}
    record = json.loads((out / "truth.json").read_text())
    # its index in the base's file; the own plan's place (1) is taken: the next free one
    assert record["seed_plan_index"] == {second: 1, "own": 2}
    assert record["taken_over"] == {second: str(base)}
    theirs = [r for r in read_kicks(base / "kicks.csv") if r["plan"] == second]
    mine = read_kicks(out / "kicks.csv")
    assert sorted(mine, key=str) == sorted(theirs, key=str)
    summary = run_truth(cfg, out, workers=1, progress=False)
    assert summary["kicks"] == 8 and summary["new_kicks"] == 4  # the own plan's only
    assert {r["plan"] for r in read_kicks(out / "kicks.csv")} == {second, "own"}
    # growing continues the taken plan's seed sequence: the base grown gives the same
    grown = run_truth(replace(cfg, kicks_per_plan=6), out, workers=1, progress=False)
    assert grown["new_kicks"] == 4
    assert json.loads((out / "truth.json").read_text())["taken_over"] == {second: str(base)}


@pytest.mark.parametrize(
    "change, needle",
    [
        ({"defense": "time"}, "defense is 'none', this study's is 'time'"),
        ({"seed": 5}, "seed is 0, this study's is 5"),
        ({"grid_step": 0.5}, "grid_step is 1.0, this study's is 0.5"),
    ],
)
def test_a_source_of_another_game_is_refused(base, new_set, tmp_path, change, needle):
    with pytest.raises(UserError, match=needle):
        compose_truth(_cfg(new_set, kicks_per_plan=4, **change), tmp_path / "new", [base])
    assert not (tmp_path / "new").exists()


def test_an_edited_plan_is_refused(base, two_plans_file, tmp_path):
    first, second = load_plans(str(two_plans_file))
    targets = second.targets.copy()
    targets[0, 0] -= 0.1
    edited = dataclasses.replace(second, targets=targets)
    path = tmp_path / "edited.toml"
    path.write_text(plans_toml([edited]))
    with pytest.raises(UserError, match=rf"plan {second.id} there is not this study's"):
        compose_truth(_cfg(path, kicks_per_plan=4), tmp_path / "new", [base])
    assert not (tmp_path / "new").exists()


def test_a_folder_with_a_study_and_sources_without_the_plans_are_refused(
    base, new_set, tmp_path, folder_bytes
):
    before = folder_bytes(base)
    with pytest.raises(UserError, match="holds a study already"):
        compose_truth(_cfg(new_set, kicks_per_plan=4), base, [base])
    assert folder_bytes(base) == before
    alone = tmp_path / "alone.toml"
    alone.write_text(plans_toml([dataclasses.replace(load_plans(str(new_set))[1], id="x1")]))
    with pytest.raises(UserError, match=r"none of the study's plans \(x1\) is in"):
        compose_truth(_cfg(alone, kicks_per_plan=4), tmp_path / "new", [base])


def test_a_source_of_another_physics_is_refused_or_its_rows_say_what_played_them(
    base, new_set, tmp_path
):
    other = tmp_path / "other"
    other.mkdir()
    for name in ("kicks.csv", "truth.json"):
        (other / name).write_bytes((base / name).read_bytes())
    record = json.loads((other / "truth.json").read_text())
    record["environment"]["packages"]["mujoco"] = "9.9.9"
    (other / "truth.json").write_text(json.dumps(record))
    cfg = _cfg(new_set, kicks_per_plan=4)
    with pytest.raises(UserError, match=r"was made under another physics \(mujoco: 9\.9\.9"):
        compose_truth(cfg, tmp_path / "new", [other])
    assert not (tmp_path / "new").exists()
    compose_truth(cfg, tmp_path / "new", [other], allow_mixed=True)
    tags = {r["worker_versions"] for r in read_kicks(tmp_path / "new" / "kicks.csv")}
    assert tags == {worker_versions(record["environment"])}  # the source's, not this one's


def _rows(path: Path) -> list[dict]:
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def test_the_design_studys_composed_folders_are_what_it_composes(tmp_path):
    """runs/design/truth-D took fk4's 960 kicks against D over from runs/paper/truth-D
    (by a script and a seed_plan_index written by hand, before this existed): composing
    them now from the committed studies gives the same rows and the same record."""
    for defense in ("time", "angle", "combined"):
        cfg = TruthConfig.from_options(None, ROOT / f"runs/design/truth-{defense}.toml")
        sources = [
            ROOT / f"runs/paper/truth-{defense}",
            ROOT / f"runs/plans-principled/truth-{defense}",
        ]
        paper_env = json.loads((sources[0] / "truth.json").read_text())["environment"]
        out = tmp_path / defense
        if not same_physics(paper_env, environment()):
            with pytest.raises(UserError, match="was made under another physics"):
                compose_truth(cfg, out, sources)
        answer = compose_truth(cfg, out, sources, allow_mixed=True)
        assert answer["taken"] == {"fk4": {"from": str(sources[0]), "kicks": 960}}
        record = json.loads((out / "truth.json").read_text())
        committed = json.loads((ROOT / f"runs/design/truth-{defense}/truth.json").read_text())
        assert record["seed_plan_index"] == committed["seed_plan_index"] == {"fk4": 3}
        key = lambda r: tuple(r[f] for f in PLAYED)  # noqa: E731
        mine = sorted(map(key, _rows(out / "kicks.csv")))
        kept = [
            r for r in _rows(ROOT / f"runs/design/truth-{defense}/kicks.csv") if r["plan"] == "fk4"
        ]
        assert mine == sorted(map(key, kept))


def test_take_over_on_the_command_line_composes_once_then_resumes(base, new_set, tmp_path):
    out = tmp_path / "cli"
    args = [sys.executable, "-m", "fkmujoco", "truth", "--defense", "none", "--plans",
            str(new_set), "--grid", "1.0", "--x-range", "2.0", "3.0", "--y-range", "2.0",
            "2.0", "--kicks-per-plan", "4", "--out", str(out), "--no-progress",
            "--take-over", str(base)]  # fmt: skip
    first = subprocess.run(args, capture_output=True, text=True, timeout=600)
    assert first.returncode == 0, first.stderr
    assert "took over 4 kicks of fk5 from" in first.stderr and "(4 new)" in first.stdout
    again = subprocess.run(args, capture_output=True, text=True, timeout=600)
    assert again.returncode == 0 and "took over" not in again.stderr
    assert "nothing new to play" in again.stdout
    elsewhere = [*args[:-1], str(tmp_path)]
    refused = subprocess.run(elsewhere, capture_output=True, text=True, timeout=600)
    errors = [x for x in refused.stderr.splitlines() if "warning" not in x]
    assert refused.returncode == 2 and len(errors) == 1
    assert "was not composed from" in errors[0]
