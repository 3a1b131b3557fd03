"""Regret (Eq. 2 of the paper) and its summary across independent runs.

R(a | s) = max_a' rbar(s, a') - rbar(s, a), with rbar from the true map by the
map's lookup rule (exact value at a grid point, interpolated between). It is
the expected goals lost by the choice, not the realised 0/1 outcome, so it
needs no simulation and has far less variance than the reward itself.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from fkmujoco.learning.reward_map import RewardMap

Z95 = 1.96


def regret(truth: RewardMap, spot: Sequence[float] | np.ndarray, plan: str) -> dict[str, float]:
    """Regret of one choice with the optimal and chosen rbar and the optimal plan."""
    r = truth.rbar(spot)
    j = int(np.argmax(r))
    chosen = float(r[truth.plan_index(plan)])
    return {
        "regret": float(r[j]) - chosen,
        "rbar_optimal": float(r[j]),
        "rbar_chosen": chosen,
        "optimal_plan": truth.plans[j],
    }


def mean_ci95(values: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Mean over runs (axis 0) and the 95 % half-width 1.96 s / sqrt(R).

    s is the sample standard deviation (ddof = 1); with a single run the
    half-width is 0 rather than undefined.
    """
    v = np.asarray(values, dtype=float)
    mean = v.mean(axis=0)
    if v.shape[0] < 2:
        return mean, np.zeros_like(mean)
    return mean, Z95 * v.std(axis=0, ddof=1) / np.sqrt(v.shape[0])


def summarize(table: dict[str, np.ndarray]) -> dict[str, list[float | None]]:
    """Per-kick means and CI half-widths from (runs, kicks) arrays.

    ``table`` holds ``regret``, ``reward``, ``rbar_optimal`` and ``rbar_chosen``;
    the regret entries are NaN (reported as None) when there is no true map.
    """
    out: dict[str, list[float | None]] = {}
    names = {
        "regret": "regret",
        "reward": "reward",
        "rbar_optimal": "optimal",
        "rbar_chosen": "chosen",
    }
    for key, label in names.items():
        mean, ci = mean_ci95(table[key])
        out[f"{label}_mean"] = _clean(mean)
        out[f"{label}_ci95"] = _clean(ci)
    cum = np.cumsum(table["regret"], axis=1)
    mean, ci = mean_ci95(cum)
    out["cumulative_regret_mean"] = _clean(mean)
    out["cumulative_regret_ci95"] = _clean(ci)
    return out


def _clean(a: np.ndarray) -> list[float | None]:
    return [None if not np.isfinite(x) else round(float(x), 6) for x in a]
