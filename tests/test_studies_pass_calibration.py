"""The pass-score calibration (studies/pass_calibration.py): its sample's design, the fit,
the committed score's calibration on transect kicks, and its entry point."""

import csv
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from fkmujoco.errors import UserError
from fkmujoco.game.pass_score_models import SplineLogisticPassScore
from fkmujoco.game.pass_scores import CALIBRATED_PATH
from fkmujoco.geometry import is_legal_free_kick_spot
from studies import pass_calibration as pc

ROOT = Path(__file__).resolve().parents[1]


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


def _synthetic_rows(n, seed=0):
    """Kick-table rows whose goal depends on the lane and on the turn (a U shape no
    linear term can fit), through the logged columns only."""
    rng = np.random.default_rng(seed)
    rows = []
    for k in range(n):
        bx, by = rng.uniform(0.5, 3.0), rng.uniform(0.5, 2.5)
        px, py = bx + rng.uniform(-1.5, 1.0), by + rng.uniform(-1.5, 0.5)
        lane = rng.uniform(-0.8, 0.8) if k >= 20 else np.inf  # no defender can reach
        turn = abs((np.arctan2(by - py, bx - px) - np.arctan2(-py, 4.5 - px) + np.pi)
                   % (2 * np.pi) - np.pi)  # fmt: skip
        z = -0.5 + 3.0 * np.clip(lane, -0.5, 0.5) - 2.0 * (turn - 1.6) ** 2
        goal = int(rng.random() < 1 / (1 + np.exp(-z)))
        rows.append({
            "defense": "time", "plan": "fk1", "k": k, "x": bx, "y": by, "seed": k,
            "reward": goal, "outcome": "goal" if goal else "intercepted",
            "phase": "none" if goal else "pass", "receiver": 1, "pass_x": px, "pass_y": py,
            "pass_lane": "" if not np.isfinite(lane) else lane,
            "pass_slack": rng.uniform(-0.5, 0.5), "pass_open_angle": rng.uniform(0, 0.4),
            "pass_shot_distance": float(np.hypot(4.5 - px, py)), "wall_seconds": 0.1,
        })  # fmt: skip
    return rows


def _write_table(path, rows):
    with open(path, "w", newline="") as fh:
        w = csv.DictWriter(fh, pc.FIELDS)
        w.writeheader()
        w.writerows(rows)


def test_row_terms_derive_the_turn_and_the_length():
    rows = _synthetic_rows(30)
    terms, y = pc.row_terms(rows)
    assert len(y) == 30 and np.isinf(terms["lane"][:20]).all()
    r = rows[25]
    assert terms["pass_distance"][25] == pytest.approx(
        np.hypot(r["pass_x"] - r["x"], r["pass_y"] - r["y"])
    )
    assert 0.0 <= terms["turn"].min() and terms["turn"].max() <= np.pi


def test_fit_finds_a_shape_the_linear_model_misses(tmp_path):
    """The spline model beats the linear four-term model and the heuristic where the
    goal depends on the turn in a U shape; the model written is the one the game reads."""
    _write_table(tmp_path / "kicks.csv", _synthetic_rows(3000))
    model_path = tmp_path / "model.json"
    rep = pc.fit(tmp_path, model_path, holdout=None)
    loss = rep["fit"]["cv_log_loss"]
    best = loss[f"spline C={rep['fit']['c']:g}"]
    assert best < loss["linear four"] - 0.02 and best < loss["heuristic"] - 0.02
    assert best < loss["constant"]
    m = SplineLogisticPassScore.from_json(model_path)
    assert m.features == pc.FEATURES
    turn = rep["effects"]["turn"]["log_odds"]
    assert turn[0] < turn[1] > turn[2]  # the U (inverted in the log-odds) is found
    assert json.loads(model_path.read_text())["sample"]["kicks_played"] == 3000


def test_fit_refuses_too_few_kicks(tmp_path):
    _write_table(tmp_path / "kicks.csv", _synthetic_rows(50))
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


def test_entry_point_errors_in_one_line(tmp_path, one_line_error):
    r = subprocess.run(
        [sys.executable, "-m", "studies.pass_calibration", "run", str(tmp_path), "--workers", "x"],
        cwd=ROOT, capture_output=True, text=True,
    )  # fmt: skip
    assert r.returncode == 2 and r.stderr.strip().count("\n") == 0
    assert "--workers: 'x' is not a whole number" in r.stderr
    assert "STEP" in one_line_error(pc.main, [])
    _write_table(tmp_path / "kicks.csv", _synthetic_rows(50))
    assert "too few" in one_line_error(pc.main, ["fit", str(tmp_path), str(tmp_path / "m.json")])
    assert not (tmp_path / "m.json").exists()


def test_the_entry_point_plays_the_samples_first_kicks(tmp_path):
    out = tmp_path / "sample"
    cmd = [sys.executable, "-m", "studies.pass_calibration", "run", str(out), "--limit", "2"]
    done = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    rows = pc.table(out).read()
    committed = pc.table(ROOT / "runs/calibrated/sample").read()[:2]
    # the design's first two kicks: the committed sample's cells, spots and seeds
    keys = ("defense", "plan", "k", "x", "y", "seed")
    assert [[r[k] for k in keys] for r in rows] == [[r[k] for k in keys] for r in committed]
    conf = json.loads((out / "calibration.json").read_text())
    assert {k: conf[k] for k in pc.design()} == pc.design()


def test_the_committed_model_is_refitted_from_the_committed_sample(tmp_path):
    """``fit runs/calibrated/sample``, into another file: the cross-validation and the model
    of fkmujoco/data/pass_score.json (to the solver's tolerance: another CPU's BLAS may
    differ in the last digits)."""
    model = tmp_path / "model.json"
    cmd = [sys.executable, "-m", "studies.pass_calibration", "fit", "runs/calibrated/sample",
           str(model), "--no-holdout"]  # fmt: skip
    done = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    new, old = json.loads(model.read_text()), json.loads(Path(CALIBRATED_PATH).read_text())
    assert new["sample"] == old["sample"]  # the folder named as the committed one names it
    assert new["fit"]["c"] == old["fit"]["c"] and new["fit"]["kicks"] == old["fit"]["kicks"]
    for name, loss in old["fit"]["cv_log_loss"].items():
        assert new["fit"]["cv_log_loss"][name] == pytest.approx(loss, abs=1e-6)
    assert new["model"]["intercept"] == pytest.approx(old["model"]["intercept"], abs=1e-6)
    np.testing.assert_allclose(new["model"]["coef"], old["model"]["coef"], atol=1e-5)
    assert "holdout" not in new


def test_pass_calibration_sees_an_informative_and_an_uninformative_score():
    from studies.pass_calibration import CALIBRATION_BINS, score_calibration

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

    good, flat = score_calibration(rows(True)), score_calibration(rows(False))
    assert good["score_auc_goal"]["ci95"][0] > 0.6
    assert flat["score_auc_goal"]["ci95"][0] < 0.5 < flat["score_auc_goal"]["ci95"][1]
    rates = [b["goal_rate"] for b in good["bins"]]
    assert len(rates) == CALIBRATION_BINS and rates[-1] > rates[0]
    assert score_calibration([{"pass_score": ""}]) == {"kicks": 0}


def test_roc_auc_is_sklearns():
    from sklearn.metrics import roc_auc_score

    from studies.stats import roc_auc

    rng = np.random.default_rng(1)
    y = rng.integers(0, 2, 300)
    s = np.round(rng.normal(size=300) + 0.5 * y, 1)  # rounded: ties too
    assert roc_auc(y, s) == pytest.approx(roc_auc_score(y, s), abs=1e-12)
