"""The reproduction report's criterion window and its statistics, in one place.

issue 30, item 1: *halves* = mean regret at kicks 16-20 <= 0.5 x the mean at kicks 1-3;
*near 0* = mean regret at kicks 16-20 <= 0.05. Every ratio the report quotes is this
window's, with a paired 95 % bootstrap interval over runs: the runs are resampled, and
both numbers of a run (its kicks 1-3 and 16-20), and every learner's run of the same
index on the same map (common random numbers: the same spots and, for the same plan,
the same outcome), are kept together.

Input is a (runs, kicks) regret array, as the controls cache them
(``runs/*/controls-cache/*.npy``, ``studies.controls.regret_runs``).
"""

from __future__ import annotations

import numpy as np

FIRST = slice(0, 3)
"""Kicks 1-3."""
LATE = slice(15, 20)
"""Kicks 16-20."""
HALVES = 0.5
"""*halves*: late <= HALVES x first."""
NEAR_ZERO = 0.05
"""*near 0*: late <= NEAR_ZERO."""
BOOTSTRAP = 2000
"""Resamplings of the runs (the controls' number)."""


def resamples(runs: int, n_boot: int = BOOTSTRAP, seed: int = 0) -> np.ndarray:
    """(n_boot, runs) run indices drawn with replacement: one set for every learner of
    a map, so that intervals of differences between learners are paired too."""
    return np.random.default_rng(seed).integers(runs, size=(n_boot, runs))


def _ci(boot: np.ndarray) -> list[float | None]:
    boot = boot[np.isfinite(boot)]
    if not len(boot):
        return [None, None]
    return [round(float(x), 4) for x in np.quantile(boot, [0.025, 0.975])]


def _r(x: float) -> float | None:
    return round(float(x), 4) if np.isfinite(x) else None


def window(reg: np.ndarray, idx: np.ndarray | None = None) -> dict:
    """Mean regret at kicks 1-3 and 16-20 with 95 % intervals, their ratio with its
    paired interval, and the two criteria (``halves``, ``near_zero``: the point
    estimate's verdict; ``*_decided``: whether the interval lies wholly on one side)."""
    reg = np.asarray(reg, dtype=float)
    if reg.shape[1] < LATE.stop:
        raise ValueError(f"regret array of {reg.shape[1]} kicks: the window needs {LATE.stop}")
    idx = resamples(len(reg)) if idx is None else idx
    first, late = reg[:, FIRST].mean(axis=1), reg[:, LATE].mean(axis=1)
    bf, bl = first[idx].mean(axis=1), late[idx].mean(axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = late.mean() / first.mean()
        bratio = bl / bf
    rci = _ci(bratio)
    lci = _ci(bl)
    return {
        "runs": int(len(reg)),
        "kicks1_3": _r(first.mean()),
        "kicks1_3_ci95": _ci(bf),
        "kicks16_20": _r(late.mean()),
        "kicks16_20_ci95": lci,
        "ratio": _r(ratio),
        "ratio_ci95": rci,
        "halves": bool(np.isfinite(ratio) and ratio <= HALVES),
        "halves_decided": rci[0] is not None and (rci[1] <= HALVES or rci[0] > HALVES),
        "near_zero": bool(late.mean() <= NEAR_ZERO),
        "near_zero_decided": lci[0] is not None and (lci[1] <= NEAR_ZERO or lci[0] > NEAR_ZERO),
    }


def difference(a: np.ndarray, b: np.ndarray, idx: np.ndarray | None = None) -> dict:
    """Paired difference a - b of the mean regret at kicks 16-20 (same map, runs of the
    same index), with its 95 % interval and the +- half-width the report quotes."""
    la, lb = a[:, LATE].mean(axis=1), b[:, LATE].mean(axis=1)
    d = la - lb
    idx = resamples(len(d)) if idx is None else idx
    ci = _ci(d[idx].mean(axis=1))
    return {
        "difference": _r(d.mean()),
        "ci95": ci,
        "half_width": None if ci[0] is None else round((ci[1] - ci[0]) / 2, 4),
    }


def spot_corrected(learner: np.ndarray, random: np.ndarray, idx: np.ndarray | None = None) -> dict:
    """The learner's window ratio over random's on the same runs: every learner of a map
    sees the same spot at the same kick, so a spot sequence that happens to be easier at
    kicks 16-20 than at 1-3 lowers every learner's ratio; random's ratio measures that
    (its choice does not depend on the past) and this divides it out. ``drop`` = 1 -
    the corrected ratio, with its paired interval."""
    idx = resamples(len(learner)) if idx is None else idx

    def boot(reg):
        f, lt = reg[:, FIRST].mean(axis=1), reg[:, LATE].mean(axis=1)
        return lt[idx].mean(axis=1) / f[idx].mean(axis=1), lt.mean() / f.mean()

    bl, pl = boot(learner)
    br, pr = boot(random)
    ci = _ci(1.0 - bl / br)
    return {
        "corrected_ratio": _r(pl / pr),
        "drop": _r(1.0 - pl / pr),
        "drop_ci95": ci,
        "uncorrected_drop": _r(1.0 - pl),
    }
