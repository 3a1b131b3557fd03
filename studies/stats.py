"""The statistics several studies report: a mean with its 95 % half-width, and ROC AUC
with a bootstrap interval."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

Z95 = 1.96


def mean_ci(v: Sequence[float]) -> tuple[float, float]:
    """The mean and its normal 95 % half-width (nan for fewer than two values)."""
    a = np.asarray(v, dtype=float)
    if len(a) < 2:
        return (float(a.mean()) if len(a) else float("nan")), float("nan")
    return float(a.mean()), float(Z95 * a.std(ddof=1) / math.sqrt(len(a)))


def roc_auc(y: np.ndarray, s: np.ndarray) -> float:
    """ROC AUC of score ``s`` for binary ``y`` (Mann-Whitney, ties counted half): the
    same number as ``sklearn.metrics.roc_auc_score`` (a test holds it to that), without
    its per-call validation, which a bootstrap of a thousand calls would pay for."""
    from scipy.stats import rankdata

    pos = y == 1
    n1, n0 = int(pos.sum()), int((~pos).sum())
    ranks = rankdata(s)
    return float((ranks[pos].sum() - n1 * (n1 + 1) / 2) / (n1 * n0))


def auc_ci(y: np.ndarray, s: np.ndarray, seed: int = 0, n_boot: int = 1000) -> dict:
    """:func:`roc_auc` of score ``s`` for outcome ``y`` with a 95 % bootstrap interval."""
    if len(set(y.tolist())) < 2:
        return {"auc": None, "ci95": None, "n": len(y)}
    rng = np.random.default_rng(seed)
    boots = []
    for _ in range(n_boot):
        i = rng.integers(0, len(y), len(y))
        if 0 < y[i].sum() < len(i):
            boots.append(roc_auc(y[i], s[i]))
    lo, hi = np.percentile(boots, [2.5, 97.5])
    return {"auc": round(roc_auc(y, s), 4),
            "ci95": [round(float(lo), 4), round(float(hi), 4)], "n": len(y)}  # fmt: skip
