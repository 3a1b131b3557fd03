"""The pass-score calibration: its sample's design, the fit, and its entry point."""

import csv
import json
import subprocess
import sys

import numpy as np
import pytest

from fkmujoco.errors import UserError
from fkmujoco.experiments import pass_calibration as pc
from fkmujoco.game.pass_score_models import SplineLogisticPassScore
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


def test_entry_point_errors_in_one_line(tmp_path):
    r = subprocess.run(
        [sys.executable, "-m", "fkmujoco.experiments.pass_calibration", "run", str(tmp_path), "x"],
        capture_output=True, text=True,
    )  # fmt: skip
    assert r.returncode != 0 and r.stderr.strip().count("\n") == 0
    assert "WORKERS 'x'" in r.stderr
