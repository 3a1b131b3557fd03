"""Transects: the lines, common random numbers, the replayed defense log, resuming."""

from __future__ import annotations

import numpy as np
import pytest

from fkmujoco.errors import UserError
from fkmujoco.experiments.transects import (
    Line,
    read_transect_kicks,
    run_transects,
    static_lines,
    transect_tasks,
)


def test_line_points_keep_legal_spots_only():
    pts = Line("y=1.0", "x", 1.0, 0.5, 4.3, 0.2).points()
    assert pts[0].tolist() == [0.5, 1.0]
    assert pts[:, 0].max() < 3.1  # spots too near the defense area are dropped
    with pytest.raises(UserError, match="axis 'z'"):
        Line("bad", "z", 1.0, 0.5, 1.0, 0.1).points()
    with pytest.raises(UserError, match="step"):
        Line("bad", "x", 1.0, 0.5, 1.0, 0.0).points()


def test_tasks_use_common_random_numbers_seed_major():
    lines = (Line("a", "x", 1.0, 0.5, 1.5, 0.5), Line("b", "y", 2.0, 0.5, 1.5, 0.5))
    tasks = transect_tasks(lines, ("fk1", "fk4"), ("time", "angle"), 3, 0)
    per_point = len(tasks) // 3
    for rep in range(3):
        block = tasks[rep * per_point : (rep + 1) * per_point]
        assert {t[5] for t in block} == {rep}  # seed-major
        assert len({t[6] for t in block}) == 1  # one seed at every point and plan
    assert len({t[6] for t in tasks}) == 3


def test_run_logs_the_episodes_own_roles_and_resumes(tmp_path):
    line = Line("t", "x", 1.0, 2.0, 2.2, 0.2)
    table = run_transects(tmp_path, 1, lines=(line,), plans=("fk1",), defenses=("time",))
    rows = read_transect_kicks(table)
    assert len(rows) == 2
    for r in rows:
        # the defense replayed over the recording made the recording's roles
        assert r["roles_match"] == "1"
        assert r["blockers_setup"] in ("1", "2") and r["phase"]
    before = table.read_text()
    run_transects(tmp_path, 1, lines=(line,), plans=("fk1",), defenses=("time",))
    assert table.read_text() == before  # nothing replayed twice


def test_grid_neighbours_splits_pairs_by_what_differs():
    from fkmujoco.experiments.transects import grid_neighbours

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


def test_the_fine_transect_crosses_the_second_blocker_switch():
    """Its stated ground: one and two blockers both occur along the fine line, and its
    points are legal, 0.25 m apart."""
    from fkmujoco.experiments.transects import FINE_DEFENSES, FINE_LINES, FINE_PLANS

    pts = FINE_LINES[0].points()
    assert len(pts) == 10 and np.allclose(np.diff(pts[:, 0]), 0.25)
    rows = static_lines(FINE_LINES, FINE_PLANS, FINE_DEFENSES, 0.25)
    assert {int(r["blockers_setup"]) for r in rows} == {1, 2}


def test_receiver_split_separates_the_goal_rate_by_receiver():
    from fkmujoco.experiments.transects import MIN_SPLIT, receiver_split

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
    import csv
    import json

    from fkmujoco.experiments.transects import TRANSECT_FIELDS, report_transects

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
    import subprocess
    import sys

    (tmp_path / "summary.json").unlink()
    cmd = [sys.executable, "-m", "fkmujoco.experiments.transects", str(tmp_path), "--report",
           str(tmp_path / "img")]  # fmt: skip
    subprocess.run(cmd, check=True, capture_output=True)
    assert "pass_calibration" in json.loads((tmp_path / "summary.json").read_text())


def test_the_table_before_the_pass_terms_is_still_read(tmp_path):
    import csv

    from fkmujoco.experiments.transects import TRANSECT_FIELDS, TRANSECT_FIELDS_V1

    path = tmp_path / "kicks.csv"
    with open(path, "w", newline="") as fh:
        w = csv.DictWriter(fh, TRANSECT_FIELDS_V1)
        w.writeheader()
        row = dict.fromkeys(TRANSECT_FIELDS_V1, "1")
        row.update(defense="time", plan="fk1", line="y=1.0", x=1.0, y=1.0, rep=0, reward=1)
        w.writerow(row)
    [r] = read_transect_kicks(path)
    assert set(TRANSECT_FIELDS) <= set(r) and r["pass_score"] == "" and r["reward"] == 1


def test_a_kicks_row_logs_pass_terms_whose_factors_multiply_to_its_score():
    import math

    from fkmujoco.experiments.transects import _factors, play_transect_kick

    row = play_transect_kick(("time", "fk1", "y=1.0", 2.0, 1.0, 0, 7))
    row = {k: str(v) for k, v in row.items()}
    assert float(row["pass_score"]) > 0
    assert math.prod(_factors(row).values()) == pytest.approx(float(row["pass_score"]), abs=1e-4)


def test_pass_calibration_sees_an_informative_and_an_uninformative_score():
    from fkmujoco.experiments.transects import CALIBRATION_BINS, pass_calibration

    rng = np.random.default_rng(0)

    def rows(informative: bool) -> list[dict]:
        out = []
        for _ in range(400):
            s = rng.uniform(0.1, 0.6)
            goal = rng.random() < (s if informative else 0.35)
            out.append({"reward": int(goal), "phase": "none" if goal else "pass",
                        "pass_score": str(s), "pass_runner_up": str(s - 0.05),
                        "pass_lane": "0.1", "pass_slack": "0.2", "pass_open_angle": "0.2",
                        "pass_shot_distance": "2.0"})  # fmt: skip
        return out

    good, flat = pass_calibration(rows(True)), pass_calibration(rows(False))
    assert good["score_auc_goal"]["ci95"][0] > 0.6
    assert flat["score_auc_goal"]["ci95"][0] < 0.5 < flat["score_auc_goal"]["ci95"][1]
    rates = [b["goal_rate"] for b in good["bins"]]
    assert len(rates) == CALIBRATION_BINS and rates[-1] > rates[0]
    assert pass_calibration([{"pass_score": ""}]) == {"kicks": 0}


def test_roc_auc_is_sklearns():
    from sklearn.metrics import roc_auc_score

    from fkmujoco.experiments.transects import roc_auc

    rng = np.random.default_rng(1)
    y = rng.integers(0, 2, 300)
    s = np.round(rng.normal(size=300) + 0.5 * y, 1)  # rounded: ties too
    assert roc_auc(y, s) == pytest.approx(roc_auc_score(y, s), abs=1e-12)


def test_module_main_refuses_bad_input_in_one_line(tmp_path):
    from fkmujoco.experiments.transects import main

    for argv, word in (([str(tmp_path), "many"], "'many'"),
                       ([str(tmp_path), "--report", str(tmp_path)], "no transect kicks"),
                       ([str(tmp_path), "0"], "reps 0")):  # fmt: skip
        with pytest.raises(SystemExit) as e:
            main(argv)
        msg = str(e.value)
        assert word in msg and "\n" not in msg


def test_a_transect_with_another_kicker_plays_its_episodes_and_keeps_to_it(tmp_path):
    from fkmujoco.experiments.transects import transect_pass_score, transect_seed
    from fkmujoco.game.episode import run_episode

    line = Line("t", "x", 1.0, 2.0, 2.0, 0.2)
    table = run_transects(
        tmp_path, 1, lines=(line,), plans=("fk1",), defenses=("time",), pass_score="calibrated"
    )
    (row,) = read_transect_kicks(table)
    assert transect_pass_score(tmp_path) == "calibrated"
    res = run_episode("fk1", "time", (2.0, 1.0), transect_seed(0, 0), pass_score="calibrated")
    assert res.info["pass_scorer"] == "calibrated"
    assert row["reward"] == res.info["reward"] and row["outcome"] == res.info["outcome"]
    assert row["receiver"] == ("" if res.info["receiver"] is None else str(res.info["receiver"]))
    assert row["pass_score"] == str(round(res.info["pass_score"], 5))
    with pytest.raises(UserError, match="'calibrated', not 'heuristic'"):
        run_transects(tmp_path, 1, lines=(line,), plans=("fk1",), defenses=("time",))
    assert transect_pass_score(tmp_path / "elsewhere") == "heuristic"


def test_static_decisions_take_the_kickers_score():
    rows = static_lines(
        (Line("s", "x", 1.0, 2.0, 2.5, 0.5),), ("fk1",), ("time",), 0.5, "calibrated"
    )
    assert [r["receiver_targets"] for r in rows] and all(
        isinstance(r["receiver_targets"], int) for r in rows
    )
    with pytest.raises(UserError, match="unknown pass score 'nope'"):
        static_lines((Line("s", "x", 1.0, 2.0, 2.0, 0.5),), ("fk1",), ("time",), 0.5, "nope")


def test_module_main_refuses_an_unknown_pass_score_in_one_line(tmp_path):
    from fkmujoco.experiments.transects import main

    for argv in (
        [str(tmp_path), "1", "--pass-score", "nope"],
        [str(tmp_path), "1", "--pass-score"],
    ):
        with pytest.raises(SystemExit) as e:
            main(argv)
        msg = str(e.value)
        assert ("nope" in msg or "usage" in msg) and "\n" not in msg


def _table(path, reward_of, receiver_of, reps=6):
    import csv

    from fkmujoco.experiments.transects import TRANSECT_FIELDS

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
    import json

    from fkmujoco.experiments.transects import compare_transects, report_transects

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


def test_a_fine_cell_is_named_plan_slash_defense_and_its_static_rows_join_the_others(tmp_path):
    from fkmujoco.experiments.transects import fine_cell, main, write_static

    assert fine_cell("fk4/Angle") == ("fk4", "angle")
    for bad, word in (("fk4", "PLAN/DEFENSE"), ("fk9/angle", "'fk9'"), ("fk4/zone", "'zone'")):
        with pytest.raises(UserError, match=word):
            fine_cell(bad)
        with pytest.raises(SystemExit) as e:
            main([str(tmp_path), "1", "--fine", "--cell", bad])
        assert "\n" not in str(e.value)
    with pytest.raises(SystemExit, match="usage"):
        main([str(tmp_path), "1", "--cell", "fk4/angle"])  # a cell is of the fine transect
    line = (Line("s", "x", 1.0, 2.0, 2.5, 0.5),)
    write_static(tmp_path / "static.csv", static_lines(line, ("fk1",), ("time",), 0.5))
    write_static(tmp_path / "static.csv", static_lines(line, ("fk4",), ("angle",), 0.5))
    write_static(tmp_path / "static.csv", static_lines(line, ("fk4",), ("angle",), 0.5))
    import csv

    with open(tmp_path / "static.csv", newline="") as fh:
        cells = [(r["plan"], r["defense"]) for r in csv.DictReader(fh)]
    assert cells == [("fk1", "time")] * 2 + [("fk4", "angle")] * 2


def test_cells_that_do_not_fill_a_grid_are_plotted_one_panel_each(tmp_path):
    import csv

    import matplotlib.image

    from fkmujoco.experiments.transects import TRANSECT_FIELDS, plot_transects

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
    from fkmujoco.experiments.transects import cell_summaries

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


def test_the_fine_second_axis_crosses_the_blocker_switch_and_meets_the_first_line():
    from fkmujoco.experiments.transects import FINE_LINES, FINE_SECOND_AXIS, fine_line, main

    assert fine_line("x=2.0-fine") is FINE_SECOND_AXIS
    with pytest.raises(UserError, match="'x=9-fine' is not one of y=1.0-fine, x=2.0-fine"):
        fine_line("x=9-fine")
    with pytest.raises(SystemExit, match="usage"):
        main(["out", "1", "--line", "x=2.0-fine"])  # a line of the fine transect needs --fine
    pts = FINE_SECOND_AXIS.points()
    assert len(pts) == 9 and np.allclose(np.diff(pts[:, 1]), 0.25)
    # the two lines share the point (2.0, 1.0), where the same seeds replay the same kicks
    assert any(np.allclose(p, (2.0, 1.0)) for p in FINE_LINES[0].points())
    assert any(np.allclose(p, (2.0, 1.0)) for p in pts)
    rows = static_lines((FINE_SECOND_AXIS,), ("fk1",), ("time",), 0.25)
    assert {int(r["blockers_setup"]) for r in rows} == {1, 2}


def test_a_step_made_by_a_switch_sits_in_the_pairs_where_the_decision_changed():
    from fkmujoco.experiments.transects import summarize_transects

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
    from fkmujoco.experiments.transects import IDENTITY_FIELDS, shared_point_identity

    def kick(line, rep, reward):
        r = dict.fromkeys(IDENTITY_FIELDS, "0")
        r.update(defense="time", plan="fk1", line=line, x="2.0", y="1.0", rep=rep, reward=reward)
        return r

    rows = [kick("y=1.0", 0, 1), kick("x=2.0", 0, 1), kick("y=1.0", 1, 1), kick("x=2.0", 1, 0)]
    rows.append(kick("y=1.0", 2, 1))  # played on one line only: not compared
    rows.append({**kick("y=1.0", 0, 1), "x": "1.5"})  # another point of one line
    assert shared_point_identity(rows) == {"time/fk1/(2, 1)": {"repetitions": 2, "identical": 1}}
