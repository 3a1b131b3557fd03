"""The positive-control family (issue 30, item 1): maps with ONE dominant plan, and with
TWO, at a lead c = 0.2, 0.3, ..., 0.7, for 2, 3 and 6 plans; the project's GP-UCB with
the study's settings, random, best-fixed and the ideal-learner bound on each.

The design (docs/reports/reproduction.md, "The positive-control family") was written and
committed before the first run of this module; nothing here is chosen from a regret.

* **Spots**: the study's 32 grid points (``geometry.forward_left_grid``, the truth maps'
  points), drawn uniformly per kick, so the regret is exact, as in the controls.
* **Maps**: every spot has mean rbar ``MEAN`` (0.40, the controls' ``SYNTHETIC_MEAN``:
  the study's goal rate, hence its Bernoulli noise). At each spot one plan is best and
  leads every other plan by exactly c; the others are equal. *one*: fk1 is best
  everywhere (the shape of the committed Time map, fk1 best at 72 % of the spots, made
  pure). *two*: fk1 is best at the spots nearer the controls' first region centre
  (3.0, 2.3), fk2 at those nearer the second, (1.0, 0.7) (15 and 17 of the 32 spots):
  a map where which plan to play depends on where the kick is. The best plan's rbar is
  MEAN + c (P - 1) / P, the others' MEAN - c / P (P plans), within [0.05, 0.99] for
  every map of the family.
* **Learners**: ``gp-ucb`` (make_policy's defaults: one GP per plan, constant prior
  0.3, beta 1, RBF length scale 1 m, amplitude 0.3, noise 0.2: the study's), ``random``,
  ``best-fixed``, ``ideal`` (:class:`fkmujoco.learning.ideal.IdealLearner`, greedy: the
  bound) and ``ideal-thompson`` (the same posterior, Thompson's rule: the check that
  exploring does not beat the greedy bound in the window).
* **Runs**: ``RUNS`` of ``KICKS`` = 20 kicks (the window needs 1-20), seed 11 (the
  controls'), common random numbers (``learning.loop``): every learner and every map
  see the same spot at the same kick of the same run.
* **What counts**: studies/window.py (halves: kicks 16-20 <= 0.5 x kicks 1-3; near 0:
  kicks 16-20 <= 0.05), paired bootstrap intervals over runs (2000 resamplings, one set
  of indices for every learner of a map).

    nice -n 19 .venv/bin/python -m studies.positive_family [OUT] [WORKERS] [RUNS]

Writes OUT/family.json, OUT/family.png and OUT/regret.npz (every (map, learner)'s
(runs, kicks) regret array, compressed; OUT: runs/paper/controls/positive-family). Each
(map, learner) is cached in OUT/cache/ as it finishes, so a stopped run resumes; the
cache is packed into regret.npz at the end and removed.
"""

from __future__ import annotations

import argparse
import json
import time
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

from fkmujoco.constants import FIELD_2015, RULES
from fkmujoco.files import atomic_path
from fkmujoco.geometry import forward_left_grid
from fkmujoco.learning.ideal import IdealLearner
from fkmujoco.learning.policies import Policy, make_policy
from fkmujoco.learning.reward_map import RewardMap
from fkmujoco.provenance import environment
from studies._cli import REPO, run_study, study_parser, whole, write_result
from studies.controls import SEED, SYNTHETIC_CENTRES, SYNTHETIC_MEAN, regret_runs
from studies.window import BOOTSTRAP, HALVES, NEAR_ZERO, difference, resamples, window

FAMILIES = ("one", "two")
N_PLANS = (2, 3, 6)
LEADS = (0.2, 0.3, 0.4, 0.5, 0.6, 0.7)
LEARNERS = ("gp-ucb", "random", "best-fixed", "ideal", "ideal-thompson")
RUNS = 800
"""From the precision target (docs/reports/reproduction.md): the 95 % half-width of GP-UCB's
window ratio at most 0.03, of its kicks 16-20 regret at most 0.01."""
KICKS = 20
MEAN = SYNTHETIC_MEAN
OUT = Path("runs/paper/controls/positive-family")


def family_map(family: str, n_plans: int, lead: float) -> RewardMap:
    """One map of the family over the study's 32 grid spots (see the module docstring)."""
    if family not in FAMILIES:
        raise ValueError(f"family {family!r} must be one of {FAMILIES}")
    if family == "two" and n_plans < 2:
        raise ValueError("the two-plan family needs at least 2 plans")
    pts = forward_left_grid()
    plans = tuple(f"fk{j + 1}" for j in range(n_plans))
    if family == "one":
        best = np.zeros(len(pts), dtype=int)
    else:
        d2 = ((pts[:, None, :] - SYNTHETIC_CENTRES[None, :2, :]) ** 2).sum(axis=2)
        best = d2.argmin(axis=1)
    values = np.full((len(pts), n_plans), MEAN - lead / n_plans)
    values[np.arange(len(pts)), best] = MEAN + lead * (n_plans - 1) / n_plans
    return RewardMap(pts, plans, values, source=f"{family}-{n_plans}-c{lead:g}")


def key(family: str, n_plans: int, lead: float) -> str:
    return f"{family}_p{n_plans}_c{lead:g}"


def factory(name: str, truth: RewardMap) -> Callable[[], Policy]:
    plans = truth.plans
    if name == "ideal":
        return lambda: IdealLearner(plans, FIELD_2015, RULES, truth)
    if name == "ideal-thompson":
        return lambda: IdealLearner(plans, FIELD_2015, RULES, truth, rule="thompson")
    return lambda: make_policy(name, plans, truth=truth)


def _job(args: tuple) -> tuple[str, float]:
    family, n_plans, lead, name, runs, cache = args
    t0 = time.process_time()
    truth = family_map(family, n_plans, lead)
    regret_runs(factory(name, truth), truth, runs, KICKS, SEED, cache=Path(cache))
    return cache, time.process_time() - t0


def packed(out: Path, stem: str, runs: int) -> bool:
    """Whether regret.npz already holds this (map, learner) with at least ``runs`` runs."""
    if not (out / "regret.npz").exists():
        return False
    with np.load(out / "regret.npz") as z:
        return stem in z and z[stem].shape[0] >= runs


def jobs(out: Path, runs: int) -> list[tuple]:
    """Every (map, learner) not yet cached with ``runs`` runs; GP-UCB first (the slow one)."""
    todo = []
    for name in sorted(LEARNERS, key=lambda n: n != "gp-ucb"):
        for family in FAMILIES:
            for p in N_PLANS:
                for c in LEADS:
                    f = out / "cache" / f"{key(family, p, c)}_{name}.npy"
                    if packed(out, f.stem, runs):
                        continue
                    if not f.exists() or np.load(f).shape[0] < runs:
                        todo.append((family, p, c, name, runs, str(f)))
    return todo


def starts(out: Path) -> list[dict]:
    f = out / "starts.json"
    return json.loads(f.read_text()) if f.exists() else []


def run(out: Path = OUT, workers: int = 1, runs: int = RUNS) -> None:
    """Play every (map, learner) not yet cached; each start that plays something is
    recorded in OUT/starts.json with its environment (the commit is the code's at that
    start, read before the first job, not at the end when the tree may have moved on)."""
    todo = jobs(out, runs)
    if not todo:
        return
    (out / "cache").mkdir(parents=True, exist_ok=True)
    log = starts(out) + [
        {"utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()), "jobs": len(todo),
         "environment": environment()}
    ]  # fmt: skip
    write_result(out / "starts.json", json.dumps(log, indent=1) + "\n")
    t0 = time.time()
    with ProcessPoolExecutor(workers) as pool:
        for i, (done, cpu) in enumerate(pool.map(_job, todo), 1):
            el = time.time() - t0
            eta = el / i * (len(todo) - i)
            print(
                f"positive-family: {Path(done).name} ({cpu:.0f} s CPU), {i}/{len(todo)}, "
                f"{el / 60:.1f} min, ETA {eta / 60:.1f} min",
                flush=True,
            )


def pack(out: Path = OUT) -> None:
    """The cache's arrays into OUT/regret.npz (keys "MAP_LEARNER"), then the cache removed."""
    files = sorted((out / "cache").glob("*.npy"))
    if not files:
        return
    with atomic_path(out / "regret.npz") as tmp, open(tmp, "wb") as handle:
        np.savez_compressed(handle, **{f.stem: np.load(f) for f in files})
    for f in files:
        f.unlink()
    (out / "cache").rmdir()


def load(out: Path, k: str, name: str) -> np.ndarray:
    f = out / "cache" / f"{k}_{name}.npy"
    if f.exists():
        return np.load(f)
    with np.load(out / "regret.npz") as z:
        return z[f"{k}_{name}"]


def summarize(out: Path = OUT, runs: int = RUNS) -> dict:
    """family.json: per map its window statistics for every learner, GP-UCB's and the
    ideal-thompson's paired difference from the ideal bound at kicks 16-20."""
    idx = resamples(runs)
    maps: dict = {}
    for family in FAMILIES:
        for p in N_PLANS:
            for c in LEADS:
                k = key(family, p, c)
                regs = {n: load(out, k, n)[:runs, :KICKS] for n in LEARNERS}
                m = family_map(family, p, c)
                entry = {
                    "family": family, "plans": p, "lead": c,
                    "best_rbar": round(float(m.values.max()), 4),
                    "other_rbar": round(float(m.values.min()), 4),
                    "learners": {n: window(r, idx) for n, r in regs.items()},
                    "gp_ucb_minus_ideal": difference(regs["gp-ucb"], regs["ideal"], idx),
                    "thompson_minus_ideal": difference(regs["ideal-thompson"], regs["ideal"], idx),
                }  # fmt: skip
                maps[k] = entry
    result = {
        "settings": {
            "runs": runs, "kicks": KICKS, "seed": SEED, "spots": "grid (the study's 32 points)",
            "source": "surrogate (Bernoulli draws from the map)", "mean_rbar": MEAN,
            "families": list(FAMILIES), "plans": list(N_PLANS), "leads": list(LEADS),
            "learners": list(LEARNERS), "first": "kicks 1-3", "late": "kicks 16-20",
            "halves": f"late <= {HALVES} x first", "near_zero": f"late <= {NEAR_ZERO}",
            "bootstrap": BOOTSTRAP, "two_centres": SYNTHETIC_CENTRES[:2].tolist(),
            "design": "docs/reports/reproduction.md, 'The positive-control family'",
        },
        "starts": starts(out),
        "maps": maps,
    }  # fmt: skip
    write_result(out / "family.json", json.dumps(result, indent=1) + "\n")
    return result


def plot(result: dict, path: Path) -> None:
    """GP-UCB's and the bounds' window ratio (top) and kicks 16-20 regret (bottom)
    against the lead, one column per (family, number of plans)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    cols = [(f, p) for f in FAMILIES for p in N_PLANS]
    fig, axes = plt.subplots(2, len(cols), figsize=(3.0 * len(cols), 6.4), sharey="row")
    style = {
        "gp-ucb": ("C0", "o-"), "random": ("0.5", "s:"), "ideal": ("C3", "^-"),
        "ideal-thompson": ("C1", "v--"), "best-fixed": ("C2", "x--"),
    }  # fmt: skip
    for col, (family, p) in enumerate(cols):
        for row, (stat, ci, line) in enumerate(
            (("ratio", "ratio_ci95", HALVES), ("kicks16_20", "kicks16_20_ci95", NEAR_ZERO))
        ):
            ax = axes[row, col]
            for name, (color, fmt) in style.items():
                if row == 0 and name == "best-fixed" and family == "one":
                    continue  # 0 / 0: best-fixed has no regret on a one-plan map
                es = [result["maps"][key(family, p, c)]["learners"][name] for c in LEADS]
                y = np.array([np.nan if e[stat] is None else e[stat] for e in es])
                lo = np.array([np.nan if e[ci][0] is None else e[ci][0] for e in es])
                hi = np.array([np.nan if e[ci][1] is None else e[ci][1] for e in es])
                ax.errorbar(LEADS, y, yerr=[y - lo, hi - y], fmt=fmt, color=color, ms=4,
                            lw=1.2, capsize=2, label=name)  # fmt: skip
            ax.axhline(line, color="k", lw=0.8, ls="--")
            ax.grid(alpha=0.3)
            if row == 0:
                ax.set_title(f"{family} dominant, {p} plans", fontsize=9)
            else:
                ax.set_xlabel("lead c")
    axes[0, 0].set_ylabel("regret 16-20 / 1-3 (halves: <= 0.5)")
    axes[1, 0].set_ylabel("regret at kicks 16-20 (near 0: <= 0.05)")
    axes[0, len(cols) - 1].legend(fontsize=7)
    axes[0, 0].set_ylim(0, 1.6)
    runs = result["settings"]["runs"]
    fig.suptitle(f"Positive-control family ({runs} runs, grid spots, 95 % paired intervals)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def build_parser() -> argparse.ArgumentParser:
    p = study_parser("studies.positive_family", __doc__)
    p.add_argument("out", nargs="?", type=Path, default=REPO / OUT, help="output folder")
    p.add_argument("--workers", type=whole(1), default=1, help="processes")
    p.add_argument("--runs", type=whole(2), default=RUNS, help="runs per learner and map")
    return p


def _run(args: argparse.Namespace) -> None:
    run(args.out, args.workers, args.runs)
    plot(summarize(args.out, args.runs), args.out / "family.png")
    pack(args.out)


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m studies.positive_family``: the family's runs, summary and figure."""
    return run_study(build_parser(), _run, argv)


if __name__ == "__main__":
    raise SystemExit(main())
