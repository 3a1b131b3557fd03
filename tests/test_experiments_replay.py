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


def test_the_recorded_environment_is_compared_and_warned_about(study, tmp_path, capsys):
    assert "environment" in json.loads((study / "truth.json").read_text())
    assert "environment" in json.loads((study / "summary.json").read_text())
    assert main(["replay", str(study), "--kicks", "1", "--workers", "1", "--no-progress"]) == 0
    assert "warning" not in capsys.readouterr().err  # made here, now
    other = tmp_path / "other"
    shutil.copytree(study, other)
    conf = json.loads((other / "truth.json").read_text())
    conf["environment"]["packages"]["mujoco"] = "4.0.1"
    (other / "truth.json").write_text(json.dumps(conf))
    assert main(["replay", str(other), "--kicks", "1", "--workers", "1", "--no-progress"]) == 0
    err = capsys.readouterr().err
    assert "another environment" in err and "mujoco: 4.0.1 -> " in err  # and still compared
    del conf["environment"]
    (other / "truth.json").write_text(json.dumps(conf))
    assert main(["replay", str(other), "--kicks", "1", "--workers", "1", "--no-progress"]) == 0
    assert "recorded no environment" in capsys.readouterr().err


def test_a_zero_reward_is_shown_as_zero(study, tmp_path, capsys):
    changed = tmp_path / "zero"
    shutil.copytree(study, changed)
    table = changed / "kicks.csv"
    with open(table, newline="") as fh:
        rows = list(csv.DictReader(fh))
    for r in rows:
        r["reward"] = "1" if r["reward"] == "0" else "0"
    with open(table, "w", newline="") as fh:
        w = csv.DictWriter(fh, list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    assert main(["replay", str(changed), "--kicks", "2", "--workers", "1", "--no-progress"]) == 1
    out = capsys.readouterr().out
    assert "reward 0 -> 1" in out or "reward 1 -> 0" in out


def test_a_second_study_into_a_locked_folder_is_refused(study, two_plans_file):
    from fkmujoco.experiments.store import FolderLock

    cfg = TruthConfig(
        defense="time", kicks_per_plan=1, grid_step=1.0, x_range=(2.5, 2.5),
        y_range=(1.5, 1.5), plans_file=str(two_plans_file),
    )  # fmt: skip
    with FolderLock(study), pytest.raises(UserError, match="in use by another run"):
        run_truth(cfg, study, workers=1, progress=False)


def test_other_options_are_named(study, two_plans_file):
    cfg = TruthConfig(
        defense="time", kicks_per_plan=1, grid_step=1.0, x_range=(2.5, 2.5),
        y_range=(1.5, 1.5), plans_file=str(two_plans_file), seed=7,
    )  # fmt: skip
    with pytest.raises(UserError, match="seed was 0, now 7"):
        run_truth(cfg, study, workers=1, progress=False)


def _made_elsewhere(folder, cpu="Another CPU @ 1.00GHz"):
    conf = json.loads((folder / "truth.json").read_text())
    conf["environment"]["cpu"] = cpu
    (folder / "truth.json").write_text(json.dumps(conf))


def test_elsewhere_the_replay_says_whether_the_goal_rates_agree(study, tmp_path, capsys):
    """A study made on another CPU: kicks need not replay bit for bit; the replay
    compares the goal rates per (plan, spot) and passes when they agree."""
    other = tmp_path / "other"
    shutil.copytree(study, other)
    _made_elsewhere(other)
    argv = ["replay", str(other), "--per-cell", "5", "--workers", "1", "--no-progress"]
    assert main([*argv, "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["same_physics"] is False and out["replayed"] == 2
    agree = out["agreement"]
    assert agree["consistent"] and len(agree["cells"]) == 2
    assert agree["verdict"].startswith("statistically consistent: 2 of 2 cells within their 95 %")
    assert "McNemar" in agree["test"] and out["environment"]["cpu"] != "Another CPU @ 1.00GHz"
    assert main(argv) == 0
    text = capsys.readouterr().out
    assert "made on another CPU or other versions" in text and "goal rates: statistically" in text


@pytest.fixture(scope="module")
def study16(two_plans_file, tmp_path_factory):
    # 2 plans x 1 spot x 8 repetitions = 16 kicks: enough for a verdict
    cfg = TruthConfig(
        defense="time", kicks_per_plan=8, grid_step=1.0, x_range=(2.5, 2.5),
        y_range=(1.5, 1.5), plans_file=str(two_plans_file),
    )  # fmt: skip
    out = tmp_path_factory.mktemp("study16")
    run_truth(cfg, out, workers=2, progress=False)
    return out


def test_goal_rates_that_moved_are_inconsistent_exit_4_and_kicks_that_differ_here_exit_1(
    study16, tmp_path, capsys
):
    """The study's rewards changed all one way (as a physics that scores more would):
    made here, a differing kick is exit 1 as always; made elsewhere, the goal rates are
    statistically inconsistent, exit 4."""
    moved = tmp_path / "moved"
    shutil.copytree(study16, moved)
    table = moved / "kicks.csv"
    with open(table, newline="") as fh:
        rows = list(csv.DictReader(fh))
    goals = sum(r["reward"] == "1" for r in rows)
    to = "1" if goals <= len(rows) / 2 else "0"  # at least 8 kicks change, the same way
    for r in rows:
        r["reward"] = to
    with open(table, "w", newline="") as fh:
        w = csv.DictWriter(fh, list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    argv = ["replay", str(moved), "--per-cell", "8", "--workers", "2", "--json"]
    assert main(argv) == 1  # here: every kick must come out the same
    capsys.readouterr()
    _made_elsewhere(moved)
    assert main(argv) == 4
    agree = json.loads(capsys.readouterr().out)["agreement"]
    assert not agree["consistent"] and agree["sign_p_value"] < 0.05 / 3
    assert agree["verdict"].startswith("statistically INCONSISTENT")
    assert main([*argv, "--statistics"]) == 4  # asked for, and still elsewhere
