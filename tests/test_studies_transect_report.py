"""The transects' report (studies/transect_report.py): the summary's measures, the
comparison of two kickers, the figures, and its entry point."""

from __future__ import annotations

import csv
import json
import subprocess
import sys
from pathlib import Path

import pytest

from fkmujoco.errors import UserError
from studies.transect_report import compare_transects, report_transects
from studies.transects import TRANSECT_FIELDS, read_transect_kicks

ROOT = Path(__file__).resolve().parents[1]


def test_grid_neighbours_splits_pairs_by_what_differs():
    from studies.transect_report import grid_neighbours

    def kicks(x, y, goals, receiver):
        return [
            {"plan": "fk1", "x": x, "y": y, "reward": int(k < goals), "receiver": receiver}
            for k in range(10)
        ]

    rows = kicks(2.0, 1.5, 2, "3") + kicks(2.5, 1.5, 7, "3") + kicks(2.5, 2.0, 7, "2")
    out = grid_neighbours(rows, "time")
    assert out["all"]["pairs"] == 2
    assert out["all"]["mean_abs_change"] == pytest.approx((0.5 + 0.0) / 2)
    assert out["same modal receiver"]["pairs"] == 1
    assert out["modal receiver differs"]["mean_abs_change"] == 0.0
    # one blocker at (2.0, 1.5) and (2.5, 2.0), two at (2.5, 1.5): the settled decisions
    assert out["blockers differ"]["pairs"] == 2 and "same blockers" not in out
    assert 0 < out["all"]["noise_expectation"] < 0.3


def test_receiver_split_separates_the_goal_rate_by_receiver():
    from studies.transect_report import MIN_SPLIT, receiver_split

    rows = []
    for rep in range(3 * MIN_SPLIT):
        rec = 2 if rep % 3 else 3  # receiver 2 in two thirds of the kicks, always scoring
        rows.append({"defense": "time", "plan": "fk1", "line": "y=1.0", "x": 1.0, "y": 1.0,
                     "rep": rep, "receiver": rec, "reward": int(rec == 2)})  # fmt: skip
    rows.append({"defense": "time", "plan": "fk1", "line": "y=1.0", "x": 1.0, "y": 1.0,
                 "rep": 999, "receiver": "", "reward": 0})  # fmt: skip
    [pt] = receiver_split(rows)["time/fk1/y=1.0"]
    assert pt["n"] == 3 * MIN_SPLIT + 1
    assert pt["receivers"]["2"]["goal_rate"] == 1.0 and pt["receivers"]["3"]["goal_rate"] == 0.0
    assert pt["receivers"]["2"]["n"] == 2 * MIN_SPLIT and "none" not in pt["receivers"]


def test_report_writes_the_summary_and_a_figure_and_refuses_an_empty_table(tmp_path):
    with pytest.raises(UserError, match="no transect kicks"):
        report_transects(tmp_path, tmp_path / "img")
    with open(tmp_path / "kicks.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, TRANSECT_FIELDS)
        w.writeheader()
        for rep in range(4):
            for x in (1.0, 1.25):
                row = dict.fromkeys(TRANSECT_FIELDS, "1")
                row.update(defense="time", plan="fk1", line="y=1.0", x=x, y=1.0, rep=rep)
                row.update(reward=int(x > 1.1), outcome="goal", phase="none", receiver=3)
                w.writerow(row)
    s = json.loads(report_transects(tmp_path, tmp_path / "img").read_text())
    [step] = s["series"]["time/fk1/y=1.0"]["steps"]
    assert step["paired_diff"] == 1.0 and step["n"] == 4
    assert (tmp_path / "img" / "transect_y1.0.png").exists()
    # and as the module's entry point (every function it calls defined before it runs)
    (tmp_path / "summary.json").unlink()
    cmd = [sys.executable, "-m", "studies.transect_report", str(tmp_path), str(tmp_path / "img")]
    done = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == str(tmp_path / "summary.json")
    assert "pass_calibration" in json.loads((tmp_path / "summary.json").read_text())


def _table(path, reward_of, receiver_of, reps=6):
    path.mkdir(parents=True, exist_ok=True)
    with open(path / "kicks.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, TRANSECT_FIELDS)
        w.writeheader()
        for rep in range(reps):
            for x in (1.0, 1.25, 1.5):
                row = dict.fromkeys(TRANSECT_FIELDS, "1")
                row.update(defense="time", plan="fk1", line="y=1.0", x=x, y=1.0, rep=rep)
                row.update(reward=reward_of(x, rep), outcome="goal", phase="none",
                           receiver=receiver_of(x, rep))  # fmt: skip
                w.writerow(row)


def test_two_kickers_transects_are_compared_kick_for_kick(tmp_path):
    # base: a dip at 1.25 in every repetition; rows: flat, and a goal where base missed
    _table(tmp_path / "base", lambda x, r: int(x != 1.25), lambda x, r: 3)
    _table(tmp_path / "new", lambda x, r: 1, lambda x, r: 2 if x == 1.25 else 3)
    (tmp_path / "new" / "transect.json").write_text('{"pass_score": "calibrated"}\n')
    new, base = (read_transect_kicks(tmp_path / n / "kicks.csv") for n in ("new", "base"))
    c = compare_transects(new, base)["time/fk1/y=1.0"]
    assert [p["paired_diff"] for p in c["points"]] == [0.0, 1.0, 0.0]
    assert [p["same_receiver"] for p in c["points"]] == [1.0, 0.0, 1.0]
    assert [p["same_reward"] for p in c["points"]] == [1.0, 0.0, 1.0]
    assert c["base"]["mean_abs_step"] == 1.0 and c["rows"]["mean_abs_step"] == 0.0
    # a constant paired step has no spread: it exceeds its (zero) interval
    assert c["base"]["steps_beyond_ci"] == 2 and c["rows"]["steps_beyond_ci"] == 0
    s = json.loads(
        report_transects(tmp_path / "new", tmp_path / "img", tmp_path / "base").read_text()
    )
    assert s["pass_score"] == "calibrated" and s["against"]["pass_score"] == "heuristic"
    assert (tmp_path / "img" / "transect-calibrated-vs-heuristic.png").exists()
    assert (tmp_path / "img" / "transect_y1.0-calibrated.png").exists()
    with pytest.raises(UserError, match="no transect kicks to compare"):
        report_transects(tmp_path / "new", tmp_path / "img", tmp_path / "nothing")


def test_cells_that_do_not_fill_a_grid_are_plotted_one_panel_each(tmp_path):
    import matplotlib.image

    from studies.transect_report import plot_transects

    with open(tmp_path / "kicks.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, TRANSECT_FIELDS)
        w.writeheader()
        for d, p in (("time", "fk1"), ("angle", "fk4")):  # the diagonal of a 2 x 2 grid
            for rep in range(3):
                for x in (1.0, 1.25):
                    row = dict.fromkeys(TRANSECT_FIELDS, "1")
                    row.update(defense=d, plan=p, line="y=1.0", x=x, y=1.0, rep=rep, reward=rep % 2,
                               outcome="goal", phase="none", receiver=3)  # fmt: skip
                    w.writerow(row)
    (path,) = plot_transects(read_transect_kicks(tmp_path / "kicks.csv"), (), tmp_path)
    h, w_px = matplotlib.image.imread(path).shape[:2]
    assert (h, w_px) == (660, 900)  # two panels in one column, not a 2 x 2 grid (1100 wide)


def test_a_cells_summary_does_not_change_when_another_cell_joins():
    from studies.transect_report import cell_summaries

    def cell(defense, plan, goal_at):
        rows = []
        for rep in range(40):
            for x in (1.0, 1.25):
                rows.append({"defense": defense, "plan": plan, "line": "y=1.0", "x": x,
                             "y": 1.0, "rep": rep, "reward": int(x > goal_at),
                             "pass_score": 0.3 + 0.01 * (rep % 7), "phase": "none",
                             "receiver": 3, "blockers_kick": 1, "marks_kick": "1;2",
                             "roles_match": "1", "pass_lane": 0.2, "pass_slack": 0.1,
                             "pass_open_angle": 0.3, "pass_shot_distance": 2.0,
                             "pass_runner_up": 0.25})  # fmt: skip
        return rows

    static = [{"line": "y=1.0", "x": x, "y": 1.0, "defense": "time", "plan": "fk1",
               "blockers_setup": b} for x, b in ((1.0, "1"), (1.25, "2"))]  # fmt: skip
    alone = cell_summaries(cell("time", "fk1", 1.1), static)
    both = cell_summaries(cell("time", "fk1", 1.1) + cell("angle", "fk4", 2.0), static)
    assert both["time/fk1"] == alone["time/fk1"] and set(both) == {"time/fk1", "angle/fk4"}
    # the blocker step is measured on its own cell: two blockers score, one does not
    assert alone["time/fk1"]["blocker_boundary"]["pooled"]["two_minus_one_blocker"] == 1.0
    assert both["angle/fk4"]["blocker_boundary"] == {}


def test_a_step_made_by_a_switch_sits_in_the_pairs_where_the_decision_changed():
    from studies.transect_report import summarize_transects

    rows = []
    for rep in range(40):
        switched = rep % 2 == 0  # half the seeds switch receiver over the step, and score
        for x in (1.0, 1.25):
            rec = 2 if (x > 1.1 and switched) else 3
            rows.append({"defense": "time", "plan": "fk1", "line": "y=1.0", "x": x, "y": 1.0,
                         "rep": rep, "reward": int(rec == 2), "receiver": rec,
                         "blockers_setup": 1, "marks_setup": "1", "blockers_kick": 1,
                         "marks_kick": "1", "phase": "none"})  # fmt: skip
    [step] = summarize_transects(rows)["series"]["time/fk1/y=1.0"]["steps"]
    assert step["paired_diff"] == 0.5
    by = step["by_change"]["receiver"]
    assert by["changed"] == {"mean_diff": 1.0, "ci95": 0.0, "n": 20}
    assert by["same"]["mean_diff"] == 0.0 and by["same"]["n"] == 20
    assert step["by_change"]["marks_kick"]["changed"]["n"] == 0  # no pair changed its marks
    assert step["by_change"]["marks_kick"]["same"]["mean_diff"] == 0.5


def test_a_point_two_lines_share_is_checked_for_the_same_episode():
    from studies.transect_report import IDENTITY_FIELDS, shared_point_identity

    def kick(line, rep, reward):
        r = dict.fromkeys(IDENTITY_FIELDS, "0")
        r.update(defense="time", plan="fk1", line=line, x="2.0", y="1.0", rep=rep, reward=reward)
        return r

    rows = [kick("y=1.0", 0, 1), kick("x=2.0", 0, 1), kick("y=1.0", 1, 1), kick("x=2.0", 1, 0)]
    rows.append(kick("y=1.0", 2, 1))  # played on one line only: not compared
    rows.append({**kick("y=1.0", 0, 1), "x": "1.5"})  # another point of one line
    assert shared_point_identity(rows) == {"time/fk1/(2, 1)": {"repetitions": 2, "identical": 1}}


def test_the_entry_point_refuses_bad_input_in_one_line(tmp_path, one_line_error):
    from studies.transect_report import main

    assert "no transect kicks to report" in one_line_error(main, [str(tmp_path), str(tmp_path)])
    assert "FIGDIR" in one_line_error(main, [str(tmp_path)])
    _table(tmp_path / "t", lambda x, r: 1, lambda x, r: 3)
    err = one_line_error(main, [str(tmp_path / "t"), str(tmp_path), "--against", str(tmp_path)])
    assert "no transect kicks to compare with" in err
