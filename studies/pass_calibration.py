"""The pass score fitted to outcomes: a randomized sample of kicks, and a logistic model.

The fine transect (docs/reports/diagnostics.md) found that the heuristic pass score barely
ranks passes by their outcome (ROC AUC 0.53 for a goal), and that where it switches
between receivers of near-equal score their goal rates differ by 0.12-0.43. The
paper's text leaves the score open ("passes to the best potential target robot"), so
a score that predicts the goal is the faithful choice. It is measured, not tuned:

* **The sample** (written down before its first kick, :func:`design`): the kicker plays a
  pass drawn uniformly from *all* legal candidate points of *all* its receivers
  (pass score ``uniform``), so every candidate the kicker compares has a chance to be
  played and the terms' effect on the goal is not confounded by the kicker's own
  choice. Spots uniform over the forward-left quadrant (the paper's protocol), each
  of the 12 plans (the draft six and the principled six) against each of the three
  defenses, ``KICKS_PER_CELL`` kicks a cell, seeds from ``SEED``.
* **The model.** The design first named a linear logistic model on the heuristic's four
  terms. On the sample it predicts the goal hardly better than the heuristic does
  (cross-validated log loss 0.574 against 0.578 on the first 2172 kicks, a constant
  0.584), so, before any kick with a fitted score, the model became an **additive
  logistic model with one cubic B-spline per term** (5 uniform knots over the sample's
  range, held constant beyond it) on eight decision-time quantities: the four terms,
  the receiver's turn from the ball to the goal (what the receive-and-shoot skill
  must do after the trap), the pass's length and the receive point (x, y). Its L2
  penalty is the one of ``C_GRID`` with the lowest cross-validated log loss. One
  model for every plan and defense: the kicker does not know the defense. Each
  term's effect is smooth, and the value is a goal probability
  (:class:`~fkmujoco.game.pass_score_models.SplineLogisticPassScore`).
* **The checks**: 5-fold cross-validated log loss and ROC AUC of the model against the
  linear four-term model, the heuristic score and a constant on the same kicks, and
  the AUC of the model and the heuristic on the fine transect's kicks (the heuristic
  kicker's own choices, a sample the model was not fitted to).

``python -m studies.pass_calibration run OUT [--workers N]`` plays the sample
(resumable, kick by kick); ``... fit OUT [MODEL.json]`` fits and writes the model
(by default ``fkmujoco/data/pass_score.json``, the ``calibrated`` score).
:func:`score_calibration` measures, on any transect table, how well the score the
kicker committed to predicts the outcome.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import signal
import sys
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from fkmujoco.errors import UserError
from fkmujoco.experiments.store import FolderLock, Table, check_config, prepare_folder, write_config
from fkmujoco.game.pass_score_models import SplineLogisticPassScore, bspline_basis
from fkmujoco.game.pass_scores import CALIBRATED_PATH, TIME_CLIP, TIME_TERMS
from fkmujoco.geometry import is_legal_free_kick_spot
from fkmujoco.provenance import environment
from studies._cli import REPO, run_study, shown, study_parser, whole, write_result
from studies.stats import auc_ci, mean_ci
from studies.transects import read_transect_kicks

PLAN_FILES = (None, "runs/plans-principled/plans.toml")
"""The draft six (the package's) and the principled six (issue 16, item 3), as
``calibration.json`` records them: a file relative to the repository root."""
DEFENSES = ("time", "angle", "combined")
KICKS_PER_CELL = 100
"""Kicks per (plan, defense): 3600 in all, about 20 minutes on two cores; with a goal
rate near 0.3 some 1000 goals for a model of a few dozen weights and its
cross-validation."""
SEED = 20261217
X_RANGE = (0.5, 4.0)
Y_RANGE = (0.5, 2.5)
"""m: the forward-left quadrant of the truth maps and the learning runs."""
FOLDS = 5

LOGGED = ("lane", "slack", "open_angle", "shot_distance")
"""The committed pass's terms the table keeps (``info["pass_*"]``)."""
FIELDS = (
    "defense", "plan", "k", "x", "y", "seed", "reward", "outcome", "phase", "receiver",
    "pass_x", "pass_y", *(f"pass_{t}" for t in LOGGED), "wall_seconds",
)  # fmt: skip


def design() -> dict:
    """The sample's design as ``calibration.json`` records it."""
    return {
        "pass_score": "uniform",
        "plan_files": list(PLAN_FILES),
        "defenses": list(DEFENSES),
        "kicks_per_cell": KICKS_PER_CELL,
        "seed": SEED,
        "x_range": list(X_RANGE),
        "y_range": list(Y_RANGE),
    }


def spot(seed: int, k: int) -> tuple[float, float]:
    """The k-th kick's spot: uniform over the quadrant's legal spots (rejection), fixed
    by (seed, k) alone so that a resumed sample draws the same spots."""
    rng = np.random.default_rng([seed, 1, k])
    while True:
        x, y = rng.uniform(*X_RANGE), rng.uniform(*Y_RANGE)
        if is_legal_free_kick_spot((x, y)):
            return round(float(x), 4), round(float(y), 4)


def tasks(plans: Sequence[tuple[str | None, str]], seed: int = SEED) -> list[tuple]:
    """Every kick (defense, plans_file, plan, k, x, y, seed), k-major: a stopped sample
    has (almost) the same number of kicks in every cell."""
    out = []
    k = 0
    for _rep in range(KICKS_PER_CELL):
        for d in DEFENSES:
            for pf, pid in plans:
                x, y = spot(seed, k)
                kick_seed = int(np.random.SeedSequence([seed, 2, k]).generate_state(1)[0])
                out.append((d, pf, pid, k, x, y, kick_seed))
                k += 1
    return out


def plan_set(plan_file: str | None) -> list:
    """The plans of one of ``PLAN_FILES`` (None: the package's)."""
    from fkmujoco.game.plans import load_plans

    return load_plans(None if plan_file is None else REPO / plan_file)


def all_plans() -> list[tuple[str | None, str]]:
    return [(pf, p.id) for pf in PLAN_FILES for p in plan_set(pf)]


_WORKER: dict = {}


def init_worker() -> None:
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    from fkmujoco.physics.simulator import Simulator

    _WORKER.update(sim=Simulator(), plans={pf: plan_set(pf) for pf in PLAN_FILES})


def play(task: tuple) -> dict:
    """One sample kick, with the uniform pass score, as its table row."""
    from fkmujoco.game.episode import run_episode

    if not _WORKER:
        init_worker()
    d, pf, pid, k, x, y, seed = task
    res = run_episode(
        pid, d, (x, y), seed, plans=_WORKER["plans"][pf], sim=_WORKER["sim"], pass_score="uniform"
    )
    info = res.info
    pp = info["pass_point"]
    return {
        "defense": d, "plan": pid, "k": k, "x": x, "y": y, "seed": seed,
        "reward": info["reward"], "outcome": info["outcome"], "phase": info["phase"],
        "receiver": info["receiver"],
        "pass_x": None if pp is None else round(pp[0], 4),
        "pass_y": None if pp is None else round(pp[1], 4),
        **{f"pass_{t}": info[f"pass_{t}"] for t in LOGGED},
        "wall_seconds": round(info["wall_seconds"], 4),
    }  # fmt: skip


def _parse(row: dict) -> dict:
    if row["wall_seconds"] == "":
        raise ValueError("cut short")
    row["k"], row["reward"] = int(row["k"]), int(row["reward"])
    row["x"], row["y"] = float(row["x"]), float(row["y"])
    return row


def table(out: Path) -> Table:
    return Table(out / "kicks.csv", FIELDS, _parse)


def run(out_dir: str | Path, workers: int = 1, limit: int | None = None) -> Path:
    """Play every missing kick of the sample into ``out_dir/kicks.csv`` (the first
    ``limit`` of the design only, for a test)."""
    from fkmujoco.experiments.runner import LocalBackend

    backend = LocalBackend(workers)
    out = prepare_folder(out_dir)
    with FolderLock(out):
        conf = design()
        check_config(out / "calibration.json", conf)
        write_config(out / "calibration.json", {**conf, "environment": environment()})
        tab = table(out)
        done = tab.read()
        have = {int(r["k"]) for r in done}
        todo = [t for t in tasks(all_plans())[:limit] if t[3] not in have]
        tab.open(done)
        try:
            for n, row in enumerate(backend.run(init_worker, (), play, todo), 1):
                tab.append(row)
                if n % 200 == 0:
                    print(f"pass calibration: {len(have) + n} kicks", file=sys.stderr, flush=True)
        finally:
            tab.close()
            backend.close()
    return out / "kicks.csv"


# ------------------------------------------------------------------ the fit
FEATURES = (
    "lane", "slack", "open_angle", "shot_distance", "turn", "pass_distance", "point_x",
    "point_y",
)  # fmt: skip
"""The model's inputs (``pass_scores.TERMS``): the heuristic's four terms, and what the
receive-and-shoot skill and the place make of a pass besides (see the module docstring)."""
N_KNOTS = 5
DEGREE = 3
C_GRID = (0.1, 1.0, 10.0)
"""The inverse L2 penalty, chosen by cross-validated log loss on the sample."""
LINEAR_FOUR = LOGGED
"""The model the design first named, a linear logistic on the four logged terms: reported."""


def row_terms(rows: Sequence[dict]) -> tuple[dict[str, np.ndarray], np.ndarray]:
    """The terms (``pass_scores.TERMS`` but the heuristic's shot factor) of the rows that
    played a pass, and their goals. The kick tables log the four terms, the ball and
    the pass point; the turn and the pass's length follow from those.

    An empty lane is a pass no defender can reach (+inf, logged as empty: it enters the
    model clipped); a row with an empty slack made no reachable pass and is dropped."""
    from fkmujoco.game.receiver_choice import receive_turn

    keep = [r for r in rows if r["pass_slack"] not in ("", None)]

    def col(name: str, empty: float = math.nan) -> np.ndarray:
        return np.array([empty if r[name] in ("", None) else float(r[name]) for r in keep])

    px, py, bx, by = col("pass_x"), col("pass_y"), col("x"), col("y")
    turn = receive_turn(px, py, bx, by)
    terms = {
        "lane": col("pass_lane", math.inf), "slack": col("pass_slack"),
        "open_angle": col("pass_open_angle"), "shot_distance": col("pass_shot_distance"),
        "turn": turn, "pass_distance": np.hypot(px - bx, py - by), "point_x": px,
        "point_y": py, "ball_x": bx, "ball_y": by,
    }  # fmt: skip
    return terms, np.array([int(r["reward"]) for r in keep], dtype=int)


def _matrix(terms: dict[str, np.ndarray], features: Sequence[str]) -> np.ndarray:
    cols = [np.clip(terms[f], -TIME_CLIP, TIME_CLIP) if f in TIME_TERMS else terms[f]
            for f in features]  # fmt: skip
    return np.stack(cols, axis=1)


def _subset(terms: dict[str, np.ndarray], idx: np.ndarray) -> dict[str, np.ndarray]:
    return {k: v[idx] for k, v in terms.items()}


def heuristic(terms: dict[str, np.ndarray]) -> np.ndarray:
    """The heuristic score of the rows' terms, by the game's own formula."""
    from fkmujoco.game.pass_score_models import HeuristicPassScore
    from fkmujoco.game.receiver_choice import SHOT_SCALE

    t = {**terms, "shot_quality": np.exp(-terms["shot_distance"] / SHOT_SCALE)}
    return HeuristicPassScore().score(t)


def fit_model(
    terms: dict[str, np.ndarray], y: np.ndarray, c: float = 1.0, features=FEATURES
) -> SplineLogisticPassScore:
    """The additive spline logistic model (scikit-learn), as the game's score object."""
    from sklearn.linear_model import LogisticRegression
    from sklearn.preprocessing import SplineTransformer

    x = _matrix(terms, features)
    spl = SplineTransformer(n_knots=N_KNOTS, degree=DEGREE, extrapolation="constant").fit(x)
    lr = LogisticRegression(C=c, max_iter=5000).fit(spl.transform(x), y)
    per = len(spl.bsplines_[0].t) - DEGREE - 1
    w = lr.coef_[0].reshape(len(features), per)
    return SplineLogisticPassScore(
        tuple(features),
        tuple(tuple(float(v) for v in b.t) for b in spl.bsplines_),
        tuple(tuple(float(v) for v in row) for row in w),
        float(lr.intercept_[0]),
        DEGREE,
        TIME_CLIP,
    )


def _linear(terms_tr, y_tr, terms_te) -> np.ndarray:
    from sklearn.linear_model import LogisticRegression

    lr = LogisticRegression(C=np.inf, max_iter=2000)
    lr.fit(_matrix(terms_tr, LINEAR_FOUR), y_tr)
    return lr.predict_proba(_matrix(terms_te, LINEAR_FOUR))[:, 1]


def _log_loss(y: np.ndarray, p: np.ndarray) -> float:
    from sklearn.metrics import log_loss

    return float(log_loss(y, np.clip(p, 1e-6, 1 - 1e-6), labels=[0, 1]))


def _platt(s_train, y_train, s_test) -> np.ndarray:
    """The heuristic score made a probability (a logistic on its logit), fitted on the
    training folds: its log loss is then comparable with the model's."""
    from sklearn.linear_model import LogisticRegression

    def logit(s):
        s = np.clip(s, 1e-6, 1 - 1e-6)
        return np.log(s / (1 - s))[:, None]

    lr = LogisticRegression(C=np.inf).fit(logit(s_train), y_train)
    return lr.predict_proba(logit(s_test))[:, 1]


def evaluate(terms: dict[str, np.ndarray], y: np.ndarray, seed: int = 0) -> dict:
    """Cross-validated log loss and AUC: the spline model at every C of ``C_GRID``, the
    linear four-term model, the heuristic (Platt-scaled for its log loss), a constant."""
    from sklearn.metrics import roc_auc_score
    from sklearn.model_selection import StratifiedKFold

    h = heuristic(terms)
    preds = {f"spline C={c:g}": np.zeros(len(y)) for c in C_GRID}
    preds |= {"linear four": np.zeros(len(y)), "heuristic": np.zeros(len(y))}
    const = np.zeros(len(y))
    folds = StratifiedKFold(FOLDS, shuffle=True, random_state=seed)
    for tr, te in folds.split(np.zeros(len(y)), y):
        t_tr, t_te = _subset(terms, tr), _subset(terms, te)
        for c in C_GRID:
            preds[f"spline C={c:g}"][te] = fit_model(t_tr, y[tr], c).score(t_te)
        preds["linear four"][te] = _linear(t_tr, y[tr], t_te)
        preds["heuristic"][te] = _platt(h[tr], y[tr], h[te])
        const[te] = y[tr].mean()
    loss = {k: _log_loss(y, p) for k, p in preds.items()} | {"constant": _log_loss(y, const)}
    auc = {k: float(roc_auc_score(y, p)) for k, p in preds.items()}
    auc["heuristic"] = float(roc_auc_score(y, h))
    best_c = min(C_GRID, key=lambda c: loss[f"spline C={c:g}"])
    return {"kicks": int(len(y)), "goal_rate": float(y.mean()), "cv_log_loss": loss,
            "cv_auc": auc, "c": best_c}  # fmt: skip


def check_on(rows: Sequence[dict], model: SplineLogisticPassScore) -> dict:
    """AUC for a goal of the model and of the heuristic on other kicks' logged terms."""
    from sklearn.metrics import roc_auc_score

    terms, y = row_terms(rows)
    if len(set(y.tolist())) < 2:
        return {"kicks": int(len(y))}
    return {
        "kicks": int(len(y)),
        "auc_calibrated": float(roc_auc_score(y, model.score(terms))),
        "auc_heuristic": float(roc_auc_score(y, heuristic(terms))),
    }


def effects(model: SplineLogisticPassScore, terms: dict[str, np.ndarray]) -> dict:
    """Each feature's partial effect on the log-odds at its 10th, 50th and 90th
    percentile in the sample (the spline's value there minus at the median)."""
    out = {}
    for f, t, c in zip(model.features, model.knots, model.coef, strict=True):
        v = _matrix(terms, [f])[:, 0]
        q = np.percentile(v, [10, 50, 90])
        z = bspline_basis(q, np.asarray(t), model.degree) @ np.asarray(c)
        out[f] = {"p10_p50_p90": [round(float(a), 4) for a in q],
                  "log_odds": [round(float(a - z[1]), 3) for a in z]}  # fmt: skip
    return out


HOLDOUT = REPO / "runs" / "diagnostics" / "transect-fine" / "kicks.csv"
"""The fine transect's kicks: the heuristic kicker's own passes, not in the sample."""


def fit(
    out_dir: str | Path,
    model_path: str | Path = CALIBRATED_PATH,
    holdout: str | Path | None = HOLDOUT,
) -> dict:
    """Fit the model to the sample in ``out_dir``, check it, write ``model_path``."""
    out = Path(out_dir)
    rows = table(out).read()
    terms, y = row_terms(rows)
    if len(y) < 200 or len(set(y.tolist())) < 2:
        raise UserError(f"{out}: {len(y)} kicks with a pass are too few to fit the model")
    ev = evaluate(terms, y)
    model = fit_model(terms, y, ev["c"])
    report = {
        "model": model.as_json(),
        "sample": {**design(), "folder": shown(out), "kicks_played": len(rows)},
        "fit": ev,
        "effects": effects(model, terms),
        "shares": {
            "lane_clipped_high": float(np.mean(terms["lane"] >= TIME_CLIP)),
            "slack_clipped_high": float(np.mean(terms["slack"] >= TIME_CLIP)),
            "slack_clipped_low": float(np.mean(terms["slack"] <= -TIME_CLIP)),
        },
        "environment": environment(),
    }
    if holdout is not None and Path(holdout).exists():
        held = read_transect_kicks(Path(holdout))
        report["holdout"] = {"table": shown(holdout), **check_on(held, model)}
    write_result(model_path, json.dumps(report, indent=2) + "\n")
    return report


CALIBRATION_BINS = 5
"""Quantile bins of the committed pass score in :func:`score_calibration`."""


def _factors(r: dict) -> dict[str, float]:
    """The pass score's four factors (receiver_choice's formula) from a row's terms. An
    empty margin was infinite: +inf (no defender near the path) if the score is positive,
    -inf (the ball never arrives) if it is 0."""
    from fkmujoco.game.receiver_choice import ANGLE_HALF, SHOT_SCALE, TIME_SCALE, sigmoid

    def sig(v: str) -> float:
        if v == "":
            return 1.0 if float(r["pass_score"]) > 0 else 0.0
        return float(sigmoid(np.array(float(v) / TIME_SCALE)))

    a = float(r["pass_open_angle"])
    return {
        "lane": sig(r["pass_lane"]),
        "slack": sig(r["pass_slack"]),
        "angle": a / (a + ANGLE_HALF),
        "shot": math.exp(-float(r["pass_shot_distance"]) / SHOT_SCALE),
    }


def score_calibration(rows: Sequence[dict]) -> dict:
    """How well the committed pass's score predicts the kick's outcome, over the rows of a
    transect table that log it (a pass was committed): the ``pass_calibration`` of a
    transect report (:mod:`studies.transect_report`). A calibrated score makes an argmax's
    switches smooth in reward (both options equally good where they swap); an uninformative
    one makes them coin flips. Reports the score's ROC AUC for a goal and for the pass
    phase succeeding (``phase`` not ``pass``), each factor's AUC for a goal, and the goal
    rate in ``CALIBRATION_BINS`` quantile bins of the score; also ``score - runner_up``
    (how close the choice was) against the goal rate."""
    got = [r for r in rows if r.get("pass_score", "") not in ("", None)]
    if not got:
        return {"kicks": 0}
    y = np.array([int(r["reward"]) for r in got])
    passed = np.array([int(r["phase"] != "pass") for r in got])
    s = np.array([float(r["pass_score"]) for r in got])
    fac = [_factors(r) for r in got]
    out: dict = {
        "kicks": len(got),
        "goal_rate": round(float(y.mean()), 4),
        "score_auc_goal": auc_ci(y, s),
        "score_auc_pass": auc_ci(passed, s),
        "factor_auc_goal": {k: auc_ci(y, np.array([f[k] for f in fac])) for k in fac[0]},
        "bins": [],
    }
    edges = np.quantile(s, np.linspace(0, 1, CALIBRATION_BINS + 1))
    which = np.clip(np.searchsorted(edges, s, side="right") - 1, 0, CALIBRATION_BINS - 1)
    for b in range(CALIBRATION_BINS):
        sel = which == b
        if sel.any():
            m, h = mean_ci(y[sel].tolist())
            out["bins"].append({"score_from": round(float(edges[b]), 4),
                                "score_to": round(float(edges[b + 1]), 4),
                                "mean_score": round(float(s[sel].mean()), 4), "n": int(sel.sum()),
                                "goal_rate": round(m, 4), "ci95": round(h, 4)})  # fmt: skip
    ru = np.array(
        [np.nan if r["pass_runner_up"] == "" else float(r["pass_runner_up"]) for r in got]
    )
    close = np.isfinite(ru)
    if close.any():
        gap = s[close] - ru[close]
        out["gap_auc_goal"] = auc_ci(y[close], gap)
        out["gap_median"] = round(float(np.median(gap)), 4)
        out["kept_below_runner_up"] = round(float(np.mean(gap < 0)), 4)
    return out


def build_parser() -> argparse.ArgumentParser:
    p = study_parser("studies.pass_calibration", __doc__)
    sub = p.add_subparsers(dest="step", metavar="STEP", required=True)
    fmt = {"formatter_class": p.formatter_class}
    r = sub.add_parser("run", help="play the sample's missing kicks into OUT/kicks.csv", **fmt)
    r.add_argument("out", metavar="OUT", help="the sample's folder (resumed)")
    r.add_argument("--workers", type=whole(1), default=1, help="processes")
    r.add_argument(
        "--limit",
        metavar="N",
        type=whole(1),
        default=None,
        help="play only the design's first N kicks (a quick check)",
    )
    f = sub.add_parser("fit", help="fit the model to OUT's kicks and write it", **fmt)
    f.add_argument("out", metavar="OUT", help="the sample's folder")
    f.add_argument(
        "model", metavar="MODEL", nargs="?", default=str(CALIBRATED_PATH),
        help="where the model goes (the calibrated score's file)",
    )  # fmt: skip
    f.add_argument(
        "--holdout", metavar="CSV", default=str(HOLDOUT),
        help="a transect table the model is checked on (skipped if it does not exist)",
    )  # fmt: skip
    f.add_argument("--no-holdout", action="store_true", help="check on no other kicks")
    return p


def _run(a: argparse.Namespace) -> None:
    if a.step == "run":
        print(run(a.out, a.workers, a.limit))
        return
    rep = fit(a.out, a.model, None if a.no_holdout else a.holdout)
    print(json.dumps({k: rep.get(k) for k in ("fit", "effects", "holdout")}, indent=2))


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m studies.pass_calibration run|fit``."""
    return run_study(build_parser(), _run, argv)


if __name__ == "__main__":
    raise SystemExit(main())
