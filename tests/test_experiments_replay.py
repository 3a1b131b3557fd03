"""Replaying a truth study: the same seeds give the same kicks, and a changed kick is caught."""

import csv
import json
import shutil

import pytest

from fkmujoco.cli import main
from fkmujoco.errors import UserError
from fkmujoco.experiments.replay import replay_study
from fkmujoco.experiments.truth import TruthConfig, run_truth


@pytest.fixture(scope="module")
def study(two_plans_file, tmp_path_factory):
    # 2 plans x 1 spot x 1 repetition = 2 kicks
    cfg = TruthConfig(
        defense="time",
        kicks_per_plan=1,
        grid_step=1.0,
        x_range=(2.5, 2.5),
        y_range=(1.5, 1.5),
        plans_file=str(two_plans_file),
    )
    out = tmp_path_factory.mktemp("study")
    run_truth(cfg, out, workers=1, progress=False)
    return out


def test_replayed_kicks_come_out_the_same(study):
    report = replay_study(study, kicks=5, workers=1)
    assert (report.kicks_in_study, report.replayed, report.differing) == (2, 2, [])
    assert report.defense == "time"
    assert report.sim_over_wall_per_kick_median > 0


def test_a_kick_that_changed_is_reported_and_fails_the_command(study, tmp_path, capsys):
    changed = tmp_path / "changed"
    shutil.copytree(study, changed)
    table = changed / "kicks.csv"
    with open(table, newline="") as fh:
        rows = list(csv.DictReader(fh))
    rows[1]["end_time"] = repr(float(rows[1]["end_time"]) + 1e-9)  # off in the last digits
    with open(table, "w", newline="") as fh:
        w = csv.DictWriter(fh, list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    assert main(["replay", str(changed), "--kicks", "2", "--workers", "1", "--json"]) == 1
    out = json.loads(capsys.readouterr().out)
    assert out["replayed"] == 2 and out["identical"] == 1
    (diff,) = out["differing"]
    assert diff["seed"] == rows[1]["seed"] and set(diff) - {"plan", "x", "y", "rep", "seed"} == {
        "end_time"
    }


def test_a_folder_that_is_not_a_study_is_refused(tmp_path):
    with pytest.raises(UserError, match="not a truth study folder"):
        replay_study(tmp_path)
