"""The pass score fitted to outcomes: a randomized sample of kicks, and a logistic model.

The fine transect (docs/diagnostics.md) found that the heuristic pass score barely
ranks passes by their outcome (ROC AUC 0.53 for a goal), and that where it switches
between receivers of near-equal score their goal rates differ by 0.12-0.43. The
paper's text leaves the score open ("passes to the best potential target robot"), so
a score that predicts the goal is the faithful choice. It is measured, not tuned:

* **The sample** (written down before its first kick, ``DESIGN``): the kicker plays a
  pass drawn uniformly from *all* legal candidate points of *all* its receivers
  (pass score ``uniform``), so every candidate the kicker compares has a chance to be
  played and the terms' effect on the goal is not confounded by the kicker's own
  choice. Spots uniform over the forward-left quadrant (the paper's protocol), each
  of the 12 plans (the draft six and the principled six) against each of the three
  defenses, ``KICKS_PER_CELL`` kicks a cell, seeds from ``SEED``.
* **The model** (fixed before the fit): P(goal) = sigmoid(b0 + b . [lane, slack,
  open angle, shot distance]) with the two time margins clipped to +-0.5 s
  (:class:`~fkmujoco.game.pass_scores.LogisticPassScore`), fitted by maximum
  likelihood (no penalty: 5 parameters, thousands of kicks). One model for every
  plan and defense: the kicker does not know the defense.
* **The checks**: 5-fold cross-validated log loss and ROC AUC of the model against
  the heuristic score's on the same kicks, bootstrap intervals of the coefficients,
  and the AUC of both on the fine transect's kicks (the heuristic kicker's own
  choices, a sample the model was not fitted to).

``python -m fkmujoco.experiments.pass_calibration run OUT [WORKERS]`` plays the sample
(resumable, kick by kick); ``... fit OUT [MODEL.json]`` fits and writes the model
(by default ``fkmujoco/data/pass_score.json``, the ``calibrated`` score).
"""

from __future__ import annotations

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
from fkmujoco.game.pass_score_models import LogisticPassScore
from fkmujoco.game.pass_scores import CALIBRATED_PATH, FEATURES, TIME_CLIP
from fkmujoco.geometry import is_legal_free_kick_spot
from fkmujoco.provenance import environment

PLAN_FILES = (None, "runs/plans-principled/plans.toml")
"""The draft six (the package's) and the principled six (issue 16, item 3)."""
DEFENSES = ("time", "angle", "combined")
KICKS_PER_CELL = 100
"""Kicks per (plan, defense): 3600 in all, about 15 minutes on two cores; enough for a
5-parameter logistic model (some 1500 goals) with room for the cross-validation."""
SEED = 20261217
X_RANGE = (0.5, 4.0)
Y_RANGE = (0.5, 2.5)
"""m: the forward-left quadrant of the truth maps and the learning runs."""
FOLDS = 5
BOOTSTRAP = 200

FIELDS = (
    "defense", "plan", "k", "x", "y", "seed", "reward", "outcome", "phase", "receiver",
    "pass_x", "pass_y", *(f"pass_{t}" for t in FEATURES), "wall_seconds",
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


def all_plans() -> list[tuple[str | None, str]]:
    from fkmujoco.game.plans import load_plans

    return [(pf, p.id) for pf in PLAN_FILES for p in load_plans(pf)]


_WORKER: dict = {}


def init_worker() -> None:
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    from fkmujoco.game.plans import load_plans
    from fkmujoco.physics.simulator import Simulator

    _WORKER.update(sim=Simulator(), plans={pf: load_plans(pf) for pf in PLAN_FILES})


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
        **{f"pass_{t}": info[f"pass_{t}"] for t in FEATURES},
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
def terms(rows: Sequence[dict]) -> tuple[np.ndarray, np.ndarray]:
    """The four terms (N, 4) and the goals (N,) of the rows that played a pass.

    An empty lane is a pass no defender can reach (+inf, logged as empty: it enters the
    model clipped); a row with an empty slack made no reachable pass and is dropped."""
    x, y = [], []
    for r in rows:
        if r["pass_slack"] in ("", None):
            continue
        lane = math.inf if r["pass_lane"] in ("", None) else float(r["pass_lane"])
        x.append([lane, float(r["pass_slack"]), float(r["pass_open_angle"]),
                  float(r["pass_shot_distance"])])  # fmt: skip
        y.append(int(r["reward"]))
    return np.array(x, dtype=float).reshape(-1, 4), np.array(y, dtype=int)


def heuristic(x: np.ndarray) -> np.ndarray:
    """The heuristic score of terms (N, 4), by the game's own formula."""
    from fkmujoco.game.pass_score_models import HeuristicPassScore
    from fkmujoco.game.receiver_choice import SHOT_SCALE

    lane, slack, angle, shot = x.T
    return HeuristicPassScore().score(lane, slack, angle, shot, np.exp(-shot / SHOT_SCALE))


def fit_model(x: np.ndarray, y: np.ndarray) -> LogisticPassScore:
    """Maximum-likelihood logistic model of the goal on the clipped terms."""
    from sklearn.linear_model import LogisticRegression

    design_x = LogisticPassScore(0.0, (0.0,) * 4).features(*x.T)
    lr = LogisticRegression(C=np.inf, max_iter=1000).fit(design_x, y)
    return LogisticPassScore(float(lr.intercept_[0]), tuple(float(c) for c in lr.coef_[0]))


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


def evaluate(x: np.ndarray, y: np.ndarray, seed: int = 0) -> dict:
    """Cross-validated log loss and AUC of the model, the heuristic and a constant."""
    from sklearn.metrics import roc_auc_score
    from sklearn.model_selection import StratifiedKFold

    p_model, p_heur, p_const = (np.zeros(len(y)) for _ in range(3))
    h = heuristic(x)
    for tr, te in StratifiedKFold(FOLDS, shuffle=True, random_state=seed).split(x, y):
        p_model[te] = fit_model(x[tr], y[tr]).score(*x[te].T)
        p_heur[te] = _platt(h[tr], y[tr], h[te])
        p_const[te] = y[tr].mean()
    return {
        "kicks": int(len(y)),
        "goal_rate": float(y.mean()),
        "cv_log_loss": {
            "calibrated": _log_loss(y, p_model),
            "heuristic": _log_loss(y, p_heur),
            "constant": _log_loss(y, p_const),
        },
        "cv_auc": {
            "calibrated": float(roc_auc_score(y, p_model)),
            "heuristic": float(roc_auc_score(y, h)),
        },
    }


def bootstrap(x: np.ndarray, y: np.ndarray, seed: int = 0) -> dict:
    """95 % bootstrap intervals of the intercept and the four weights."""
    rng = np.random.default_rng(seed)
    draws = []
    for _ in range(BOOTSTRAP):
        i = rng.integers(0, len(y), len(y))
        m = fit_model(x[i], y[i])
        draws.append([m.intercept, *m.coef])
    lo, hi = np.percentile(np.array(draws), [2.5, 97.5], axis=0)
    names = ("intercept", *FEATURES)
    return {n: [float(a), float(b)] for n, a, b in zip(names, lo, hi, strict=True)}


def check_on(rows: Sequence[dict], model: LogisticPassScore) -> dict:
    """AUC for a goal of the model and of the heuristic on other kicks' logged terms."""
    from sklearn.metrics import roc_auc_score

    x, y = terms(rows)
    if len(set(y.tolist())) < 2:
        return {"kicks": int(len(y))}
    return {
        "kicks": int(len(y)),
        "auc_calibrated": float(roc_auc_score(y, model.score(*x.T))),
        "auc_heuristic": float(roc_auc_score(y, heuristic(x))),
    }


HOLDOUT = "runs/diagnostics/transect-fine/kicks.csv"
"""The fine transect's kicks: the heuristic kicker's own passes, not in the sample."""


def fit(
    out_dir: str | Path, model_path: str | Path = CALIBRATED_PATH, holdout: str | None = HOLDOUT
) -> dict:
    """Fit the model to the sample in ``out_dir``, check it, write ``model_path``."""
    out = Path(out_dir)
    rows = table(out).read()
    x, y = terms(rows)
    if len(y) < 10 * (len(FEATURES) + 1) or len(set(y.tolist())) < 2:
        raise UserError(f"{out}: {len(y)} kicks with a pass are too few to fit 5 parameters")
    model = fit_model(x, y)
    report = {
        "model": {
            "features": list(FEATURES),
            "intercept": model.intercept,
            "coef": list(model.coef),
            "clip": TIME_CLIP,
        },
        "sample": {**design(), "folder": str(out), "kicks_played": len(rows)},
        "fit": evaluate(x, y),
        "coef_95": bootstrap(x, y),
        "shares": {
            "lane_clipped_high": float(np.mean(x[:, 0] >= TIME_CLIP)),
            "slack_clipped_high": float(np.mean(x[:, 1] >= TIME_CLIP)),
            "slack_clipped_low": float(np.mean(x[:, 1] <= -TIME_CLIP)),
        },
        "environment": environment(),
    }
    if holdout is not None and Path(holdout).exists():
        from fkmujoco.experiments.transects import read_transect_kicks

        report["holdout"] = {
            "table": str(holdout),
            **check_on(read_transect_kicks(Path(holdout)), model),
        }
    Path(model_path).write_text(json.dumps(report, indent=2) + "\n")
    return report


def main(argv: Sequence[str] | None = None) -> None:
    """``run OUT [WORKERS]`` or ``fit OUT [MODEL.json]`` (see the module docstring)."""
    args = list(sys.argv[1:] if argv is None else argv)
    try:
        if len(args) in (2, 3) and args[0] == "run":
            try:
                workers = int(args[2]) if len(args) == 3 else 1
            except ValueError:
                raise UserError(f"WORKERS {args[2]!r} is not a whole number") from None
            print(run(args[1], workers))
        elif len(args) in (2, 3) and args[0] == "fit":
            rep = fit(args[1], *(args[2:] or [CALIBRATED_PATH]))
            print(json.dumps({k: rep[k] for k in ("model", "fit", "coef_95")}, indent=2))
        else:
            raise SystemExit(
                "usage: python -m fkmujoco.experiments.pass_calibration run OUT [WORKERS] | "
                "fit OUT [MODEL.json]"
            )
    except UserError as e:
        raise SystemExit(f"pass_calibration: {e}") from None


if __name__ == "__main__":
    main()
