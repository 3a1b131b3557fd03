"""The pass-score calibration: its sample's design, the fit, and its entry point."""

import csv
import json
import subprocess
import sys

import numpy as np
import pytest

from fkmujoco.errors import UserError
from fkmujoco.experiments import pass_calibration as pc
from fkmujoco.game.pass_score_models import LogisticPassScore
from fkmujoco.geometry import is_legal_free_kick_spot


def test_spots_are_legal_in_the_quadrant_and_fixed_by_their_index():
    pts = [pc.spot(pc.SEED, k) for k in range(200)]
    assert pts == [pc.spot(pc.SEED, k) for k in range(200)]
    xs, ys = np.array(pts).T
    assert all(is_legal_free_kick_spot(p) for p in pts)
    assert pc.X_RANGE[0] <= xs.min() and xs.max() <= pc.X_RANGE[1]
    assert pc.Y_RANGE[0] <= ys.min() and ys.max() <= pc.Y_RANGE[1]
    assert xs.std() > 0.8 and ys.std() > 0.4  # spread over the quadrant, not a line


def test_tasks_cover_every_cell_k_major():
    plans = [(None, "fk1"), (None, "fk2")]
    ts = pc.tasks(plans)
    cells = len(pc.DEFENSES) * len(plans)
    assert len(ts) == cells * pc.KICKS_PER_CELL
    assert [t[3] for t in ts] == list(range(len(ts)))
    first = {(t[0], t[2]) for t in ts[:cells]}
    assert len(first) == cells  # every cell once before any cell twice
    assert len({t[6] for t in ts}) == len(ts)


def _synthetic(n, coef, intercept, seed=0):
    rng = np.random.default_rng(seed)
    lane = rng.uniform(-0.8, 0.8, n)
    lane[:20] = np.inf  # passes no defender can reach
    slack = rng.uniform(-0.8, 0.8, n)
    angle = rng.uniform(0.0, 0.4, n)
    shot = rng.uniform(1.0, 5.0, n)
    x = np.c_[lane, slack, angle, shot]
    p = LogisticPassScore(intercept, coef).score(*x.T)
    return x, (rng.random(n) < p).astype(int)


def test_fit_recovers_a_known_model_and_beats_the_heuristic_on_its_data():
    coef, intercept = (2.0, 1.5, 4.0, -0.4), 0.2
    x, y = _synthetic(6000, coef, intercept)
    m = pc.fit_model(x, y)
    assert m.coef == pytest.approx(coef, abs=0.5)
    assert m.intercept == pytest.approx(intercept, abs=0.4)
    ev = pc.evaluate(x, y)
    loss = ev["cv_log_loss"]
    assert loss["calibrated"] < loss["heuristic"] < loss["constant"] + 1e-3
    assert ev["cv_auc"]["calibrated"] > 0.6


def _write_table(path, x, y):
    with open(path, "w", newline="") as fh:
        w = csv.DictWriter(fh, pc.FIELDS)
        w.writeheader()
        for k, (row, goal) in enumerate(zip(x, y, strict=True)):
            lane, slack, angle, shot = row
            w.writerow({
                "defense": "time", "plan": "fk1", "k": k, "x": 2.0, "y": 1.0, "seed": k,
                "reward": int(goal), "outcome": "goal" if goal else "intercepted",
                "phase": "none" if goal else "pass", "receiver": 1, "pass_x": 2.5, "pass_y": 1.0,
                "pass_lane": "" if not np.isfinite(lane) else lane, "pass_slack": slack,
                "pass_open_angle": angle, "pass_shot_distance": shot, "wall_seconds": 0.1,
            })  # fmt: skip


def test_fit_writes_a_model_the_game_reads(tmp_path):
    x, y = _synthetic(800, (2.0, 1.5, 4.0, -0.4), 0.2)
    _write_table(tmp_path / "kicks.csv", x, y)
    model = tmp_path / "model.json"
    rep = pc.fit(tmp_path, model, holdout=None)
    m = LogisticPassScore.from_json(model)
    assert m.coef == tuple(rep["model"]["coef"])
    lo, hi = rep["coef_95"]["open_angle"]
    assert lo < m.coef[2] < hi
    assert json.loads(model.read_text())["sample"]["kicks_played"] == 800


def test_fit_refuses_too_few_kicks(tmp_path):
    x, y = _synthetic(30, (2.0, 1.5, 4.0, -0.4), 0.2)
    _write_table(tmp_path / "kicks.csv", x, y)
    with pytest.raises(UserError, match="too few"):
        pc.fit(tmp_path, tmp_path / "m.json", holdout=None)


def test_run_plays_uniform_kicks_and_resumes(tmp_path):
    out = tmp_path / "sample"
    pc.run(out, workers=1, limit=2)
    rows = pc.table(out).read()
    assert [r["k"] for r in rows] == [0, 1]
    assert all(r["pass_slack"] != "" for r in rows)
    pc.run(out, workers=1, limit=3)  # resumes: plays only kick 2
    assert [r["k"] for r in pc.table(out).read()] == [0, 1, 2]


def test_entry_point_errors_in_one_line(tmp_path):
    r = subprocess.run(
        [sys.executable, "-m", "fkmujoco.experiments.pass_calibration", "run", str(tmp_path), "x"],
        capture_output=True, text=True,
    )  # fmt: skip
    assert r.returncode != 0 and r.stderr.strip().count("\n") == 0
    assert "WORKERS 'x'" in r.stderr
