"""Controls for the learning study, on the committed truth maps, without simulation.

Rewards come from the surrogate source (Bernoulli draws from a true map), spots are
drawn from the map's 32 grid points (exact regret), and every learner sees the same
spots and, for the same plan, the same outcome (common random numbers, see
:mod:`fkmujoco.learning.loop`). What each control settles:

* **positive control**: the project's GP-UCB, unchanged, on synthetic maps over the
  same 32 spots and 6 plans in which the best plan leads by a contrast ``c`` (0.2,
  0.4, 0.6). It shows for which contrast the pipeline produces the paper's curve,
  i.e. that a flat curve on the game's maps is the maps', not the learner's.
* **idealized bound**: :class:`~fkmujoco.learning.library_prior.BayesMapLearner`,
  told the map is one of the three defenses' maps.
* **noise floor**: the regret, against the committed map, of always playing the best
  plan of a map re-estimated from a bootstrap replicate of the truth study's kicks.
  Regret below this band cannot be told from zero with maps of this precision.
* **random, best-fixed, oracle**: the baselines of Figure 6.
* **learning from known opponents** (issue 16, item 7): GP-UCB with the library
  mixture prior, with the defense's own map in the library and leave-one-out; and,
  when the shot-blocking variants' maps exist (``runs/variants``), leave-one-out with
  the variants added (``library-loo-variants``): a library of five known opponents.

Per learner and defense: the regret at kick 1, the mean regret at kicks 16-25, and
their ratio with a paired 95 % bootstrap interval (runs resampled, both numbers of a
run kept together).

    python -m studies.controls [--root runs/paper] [--out runs/diagnostics] [--workers N]

The same controls on another study's maps (the calibrated kicker's, say) name its
root, leave out the variants (``--no-variants``: they were played by another kicker)
and may take the synthetic maps' regret arrays from another study's cache
(``--synthetic-cache``: they depend only on the grid and the plan ids).
"""

from __future__ import annotations

import argparse
import json
import shutil
from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np

from fkmujoco.constants import FIELD_2015, RULES
from fkmujoco.errors import UserError
from fkmujoco.learning.library_prior import BayesMapLearner, LibraryPriorGPUCB
from fkmujoco.learning.loop import GridSpots, run_experiment
from fkmujoco.learning.policies import Policy, make_policy
from fkmujoco.learning.reward_map import RewardMap, load_reward_map
from fkmujoco.learning.sources import SurrogateSource
from studies._cli import REPO, names, run_study, shown, study_parser, whole, write_result

DEFENSES = ("time", "angle", "combined")
LIBRARY = ("time", "angle", "combined", "none")
"""The known opponents' maps: the three defenses and the goalie-only one (runs/paper)."""
VARIANTS = tuple(f"{d}-shotblock" for d in DEFENSES)
"""The shot-blocking variants (docs/reports/defense-audit.md, change 4): more known opponents
for the leave-one-out library, never the defense a control runs against."""
VARIANTS_ROOT = REPO / "runs" / "variants"
"""Where the variants' truth maps are (runs/variants/README.md)."""
ROOT = REPO / "runs" / "paper"
"""The study whose truth maps the controls run on."""
OUT = REPO / "runs" / "diagnostics"
FIGURE = REPO / "docs" / "img" / "controls.png"
RUNS = 100
"""Runs per learner and map: the study's surrogate runs (experiments/reproduce.py)."""
KICKS = 40
SEED = 11
"""The seed of the study's surrogate runs, so the spot sequences are theirs."""
FIRST = slice(0, 1)
"""Kick 1."""
LATE = slice(15, 25)
"""Kicks 16-25 (issue 16's window for the paper's "within the first 10-20 free kicks")."""
CONTRASTS = (0.2, 0.4, 0.6)
SYNTHETIC_MEAN = 0.40
"""Mean rbar of a synthetic map: the study's goal rate (0.38-0.43), so the Bernoulli
noise per kick is the study's."""
SYNTHETIC_WIDTH = 0.5
"""m: how fast a plan's lead fades past the edge of its region (half the GP's 1 m
length scale: the regions are learnable by the kernel, the edges are not smeared)."""
SYNTHETIC_CENTRES = np.array(
    [(3.0, 2.3), (1.0, 0.7), (2.9, 0.6), (1.2, 2.3), (2.2, 1.5), (3.9, 2.4)]
)
"""Where each plan is best: the built-in synthetic map's centres
(:mod:`fkmujoco.learning.synthetic`), one region per plan over the quadrant."""
BOOTSTRAP = 2000
NOISE_FLOOR_REPLICATES = 20


# ------------------------------------------------------------------ maps
def load_maps(root: str | Path, names: Sequence[str] = LIBRARY) -> dict[str, RewardMap]:
    """The committed truth maps ``root/truth-NAME/map.csv``."""
    return {
        n: load_reward_map(Path(root) / f"truth-{n}" / "map.csv", FIELD_2015, RULES, False)
        for n in names
    }


def variant_maps(variants_root: str | Path | None) -> dict[str, RewardMap]:
    """The variants' maps under ``variants_root``, all or none (None, or not yet run:
    the controls then run without ``library-loo-variants`` and their settings say so).
    A partial set is an error: a library with some variants would be a different one."""
    if variants_root is None:
        return {}
    have = [(Path(variants_root) / f"truth-{n}" / "map.csv").exists() for n in VARIANTS]
    if not any(have):
        return {}
    if not all(have):
        missing = [n for n, h in zip(VARIANTS, have, strict=True) if not h]
        raise UserError(f"variant maps missing under {variants_root}: {', '.join(missing)}")
    return load_maps(variants_root, VARIANTS)


def contrast_map(c: float, points: np.ndarray, plans: Sequence[str]) -> RewardMap:
    """A synthetic map over ``points`` in which each plan leads in its own region by ``c``.

    rbar_j(s) = base + c exp(-(d_j^2 - d_min^2) / (2 w^2)), d_j the distance from s to
    plan j's centre: inside its region (nearest centre) plan j has base + c, the others
    fall toward base; base is chosen so the map's mean is SYNTHETIC_MEAN."""
    s = np.asarray(points, dtype=float).reshape(-1, 2)
    n = len(plans)
    d2 = ((s[:, None, :] - SYNTHETIC_CENTRES[None, :n, :]) ** 2).sum(axis=2)
    lead = np.exp(-(d2 - d2.min(axis=1, keepdims=True)) / (2 * SYNTHETIC_WIDTH**2))
    base = SYNTHETIC_MEAN - c * lead.mean()
    return RewardMap(s, tuple(plans), base + c * lead, source=f"contrast-{c:g}")


def map_contrast(m: RewardMap) -> dict:
    """Best minus second-best rbar over the map's spots (median and quartiles)."""
    v = np.sort(m.values, axis=1)
    gap = v[:, -1] - v[:, -2]
    return {
        "median": round(float(np.median(gap)), 4),
        "q25": round(float(np.quantile(gap, 0.25)), 4),
        "q75": round(float(np.quantile(gap, 0.75)), 4),
    }


# ------------------------------------------------------------------ runs
def regret_runs(
    factory: Callable[[], Policy], truth: RewardMap, runs: int = RUNS, kicks: int = KICKS,
    seed: int = SEED, cache: Path | None = None,
) -> np.ndarray:  # fmt: skip
    """(runs, kicks) regret of fresh policies from ``factory`` on the surrogate of ``truth``;
    kept in ``cache`` (an .npy file) once computed, so an interrupted run loses no learner."""
    if cache is not None and cache.exists():
        reg = np.load(cache)
        # runs and kicks are independent of one another (learning.loop): the first R runs
        # and K kicks of a larger experiment are the smaller experiment, exactly
        if reg.shape[0] >= runs and reg.shape[1] >= kicks:
            return reg[:runs, :kicks]
    reg = _regret_runs(factory, truth, runs, kicks, seed)
    if cache is not None:
        cache.parent.mkdir(parents=True, exist_ok=True)
        np.save(cache, reg)
    return reg


def _regret_runs(factory, truth, runs, kicks, seed) -> np.ndarray:
    exp = run_experiment(
        factory, SurrogateSource(truth), GridSpots(truth.points),
        runs=runs, kicks=kicks, seed=seed, truth=truth,
    )  # fmt: skip
    return exp.table()["regret"]


def ratio_ci(reg: np.ndarray, seed: int = 0, n_boot: int = BOOTSTRAP) -> dict:
    """Regret at kick 1, at kicks 16-25, and late / first with a paired 95 % interval."""
    first = reg[:, FIRST].mean(axis=1)
    late = reg[:, LATE].mean(axis=1)
    rng = np.random.default_rng(seed)
    idx = rng.integers(len(reg), size=(n_boot, len(reg)))
    f, lt = first[idx].mean(axis=1), late[idx].mean(axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        boot = lt / f
        ratio = late.mean() / first.mean() if first.mean() > 0 else float("nan")
    boot = boot[np.isfinite(boot)]
    lo, hi = np.quantile(boot, [0.025, 0.975]) if len(boot) else (np.nan, np.nan)
    return {
        "regret_kick1": round(float(first.mean()), 4),
        "regret_kicks16_25": round(float(late.mean()), 4),
        "ratio": None if not np.isfinite(ratio) else round(float(ratio), 4),
        "ratio_ci95": [None if not np.isfinite(x) else round(float(x), 4) for x in (lo, hi)],
    }


def curve(reg: np.ndarray) -> dict:
    mean = reg.mean(axis=0)
    ci = 1.96 * reg.std(axis=0, ddof=1) / np.sqrt(len(reg))
    return {"mean": [round(float(x), 5) for x in mean], "ci95": [round(float(x), 5) for x in ci]}


# ------------------------------------------------------------------ noise floor
def noise_floor(
    root: str | Path, defense: str, truth: RewardMap, replicates: int = NOISE_FLOOR_REPLICATES,
    seed: int = 0,
) -> dict:  # fmt: skip
    """Regret against ``truth`` of the best plan of maps re-estimated from parametric
    bootstrap replicates of the study's kicks (goals ~ Binomial(n, rate) per spot and
    plan, then the study's own GP map, :func:`fkmujoco.experiments.truth.gp_map`)."""
    import csv

    from fkmujoco.experiments.truth import gp_map

    rows = list(csv.DictReader(open(Path(root) / f"truth-{defense}" / "empirical.csv")))
    pts = truth.points
    index = {(round(float(r["x"]), 3), round(float(r["y"]), 3), r["plan"]): r for r in rows}
    n = np.zeros(truth.values.shape)
    rate = np.zeros(truth.values.shape)
    for i, (x, y) in enumerate(pts):
        for j, p in enumerate(truth.plans):
            r = index[(round(float(x), 3), round(float(y), 3), p)]
            n[i, j], rate[i, j] = float(r["kicks"]), float(r["rate"])
    rng = np.random.default_rng(seed)
    best = truth.values.max(axis=1)
    floors = []
    for _ in range(replicates):
        star = rng.binomial(n.astype(int), rate) / np.maximum(n, 1)
        est = np.column_stack(
            [gp_map(pts, star[:, j], n[:, j], pts) for j in range(len(truth.plans))]
        )
        chosen = truth.values[np.arange(len(pts)), est.argmax(axis=1)]
        floors.append(float((best - chosen).mean()))
    f = np.array(floors)
    return {
        "mean": round(float(f.mean()), 4),
        "band95": [round(float(x), 4) for x in np.quantile(f, [0.025, 0.975])],
        "replicates": replicates,
    }


def cached_noise_floor(
    root: str | Path, defense: str, truth: RewardMap, replicates: int, cache: Path
) -> dict:
    """:func:`noise_floor`, kept in ``cache/noise_DEFENSE.json`` once computed."""
    f = cache / f"noise_{defense}.json"
    if f.exists():
        got = json.loads(f.read_text())
        if got.get("replicates") == replicates:
            return got
    got = noise_floor(root, defense, truth, replicates)
    cache.mkdir(parents=True, exist_ok=True)
    f.write_text(json.dumps(got) + "\n")
    return got


# ------------------------------------------------------------------ all
def learners(
    truth: RewardMap, defense: str | None, maps: dict[str, RewardMap]
) -> dict[str, Callable[[], Policy]]:
    """The learners compared on one map (``defense`` None: a synthetic map)."""
    plans = truth.plans
    out: dict[str, Callable[[], Policy]] = {
        "gp-ucb": lambda: make_policy("gp-ucb", plans),
        "random": lambda: make_policy("random", plans),
        "best-fixed": lambda: make_policy("best-fixed", plans, truth=truth),
        "oracle": lambda: make_policy("oracle", plans, truth=truth),
    }
    if defense is not None:
        bayes_lib = [maps[d] for d in DEFENSES]
        own = [maps[d] for d in LIBRARY if d in maps]  # the library run_controls loaded
        loo = [maps[d] for d in LIBRARY if d in maps and d != defense]
        out["bayes-maps"] = lambda: BayesMapLearner(plans, bayes_lib)
        out["library-own"] = lambda: LibraryPriorGPUCB(plans, own)
        out["library-loo"] = lambda: LibraryPriorGPUCB(plans, loo)
        if all(v in maps for v in VARIANTS):
            loo_v = loo + [maps[v] for v in VARIANTS]
            out["library-loo-variants"] = lambda: LibraryPriorGPUCB(plans, loo_v)
    return out


def _maps_and_truths(
    root: str | Path,
    variants_root: str | Path | None = VARIANTS_ROOT,
    library: Sequence[str] = LIBRARY,
) -> tuple[dict[str, RewardMap], dict[str, RewardMap]]:
    """The library maps (``library``, which must hold the three defenses, with the
    variants' when they exist), and every map a control runs on (the defenses' and the
    synthetic ones)."""
    if not set(DEFENSES) <= set(library) <= set(LIBRARY):
        raise UserError(f"library {tuple(library)} must hold {DEFENSES} and no more than {LIBRARY}")
    maps = {**load_maps(root, library), **variant_maps(variants_root)}
    for n, m in maps.items():
        if set(m.plans) != set(maps["time"].plans):
            raise UserError(f"the map of {n} has plans {', '.join(m.plans)}, not the study's")
    truths = {d: maps[d] for d in DEFENSES}
    pts, plans = maps["time"].points, maps["time"].plans
    for c in CONTRASTS:
        truths[f"c{c:g}"] = contrast_map(c, pts, plans)
    return maps, truths


def _job(args: tuple) -> str:
    """One (map, learner) of the controls into its cache file (a worker process)."""
    root, variants_root, library, key, name, runs, kicks, cache = args
    maps, truths = _maps_and_truths(root, variants_root, library)
    truth = truths[key]
    factory = learners(truth, key if key in DEFENSES else None, maps)[name]
    regret_runs(factory, truth, runs, kicks, cache=Path(cache))
    return cache


def run_controls(
    root: str | Path = ROOT, out: str | Path = OUT,
    runs: int = RUNS, kicks: int = KICKS, replicates: int = NOISE_FLOOR_REPLICATES,
    workers: int = 1, variants_root: str | Path | None = VARIANTS_ROOT,
    library: Sequence[str] = LIBRARY,
) -> dict:  # fmt: skip
    """Every control; writes ``out/controls.json`` and returns it. Each (map, learner) is
    cached as it finishes (``out/controls-cache``), ``workers`` processes at a time.
    ``variants_root`` holds the variants' truth maps (None: leave them out); ``library``
    the known opponents' maps under ``root`` (the three defenses, and "none")."""
    from concurrent.futures import ProcessPoolExecutor

    maps, truths = _maps_and_truths(root, variants_root, library)
    variants = [v for v in VARIANTS if v in maps]
    cache = Path(out) / "controls-cache"
    vroot = None if variants_root is None else str(variants_root)
    jobs = []
    for key, truth in truths.items():
        for name in learners(truth, key if key in DEFENSES else None, maps):
            f = cache / f"{key}_{name}.npy"
            if not f.exists() or np.load(f).shape[0] < runs or np.load(f).shape[1] < kicks:
                jobs.append((str(root), vroot, tuple(library), key, name, runs, kicks, str(f)))
    # the slow learners (GP refits) first, so the pool ends evenly
    jobs.sort(key=lambda j: not (j[3].startswith("library") or j[3] == "gp-ucb"))
    if jobs:
        with ProcessPoolExecutor(workers) as pool:
            for done in pool.map(_job, jobs):
                print(f"controls: {Path(done).name}", flush=True)
    result: dict = {
        "settings": {
            "runs": runs, "kicks": kicks, "seed": SEED, "spots": "grid (the map's 32 points)",
            "source": "surrogate (Bernoulli draws from the map)",
            "first": "kick 1", "late": "kicks 16-25", "bootstrap": BOOTSTRAP,
            "library": [d for d in LIBRARY if d in library], "bayes_library": list(DEFENSES),
            "library_variants": variants,
            "variants_root": None if not variants else shown(variants_root),
            "synthetic_mean": SYNTHETIC_MEAN, "synthetic_width": SYNTHETIC_WIDTH,
        },
        "defenses": {}, "positive_control": {},
    }  # fmt: skip
    for key, truth in truths.items():
        entry: dict = {"contrast": map_contrast(truth), "learners": {}, "curves": {}}
        for name in learners(truth, key if key in DEFENSES else None, maps):
            reg = np.load(cache / f"{key}_{name}.npy")[:runs, :kicks]
            entry["learners"][name] = ratio_ci(reg)
            entry["curves"][name] = curve(reg)
        if key in DEFENSES:
            entry["noise_floor"] = cached_noise_floor(root, key, truth, replicates, cache)
            result["defenses"][key] = entry
        else:
            result["positive_control"][key[1:]] = entry
    o = Path(out)
    o.mkdir(parents=True, exist_ok=True)
    write_result(o / "controls.json", json.dumps(result, indent=1) + "\n")
    return result


def reuse_synthetic(cache_from: str | Path, out: str | Path) -> list[Path]:
    """Copy the synthetic maps' cached regret arrays (``c0.*_*.npy``) from another
    study's ``controls-cache`` into ``out/controls-cache``, those not there yet: they
    depend only on the grid and the plan ids, so a study with the same grid and plans
    has the same arrays, and computing them again would only cost time."""
    src = Path(cache_from)
    if not src.is_dir():
        raise UserError(f"--synthetic-cache {str(src)!r} is not a folder")
    cache = Path(out) / "controls-cache"
    cache.mkdir(parents=True, exist_ok=True)
    copied = []
    for f in sorted(src.glob("c0.*_*.npy")):
        if not (cache / f.name).exists():
            shutil.copy2(f, cache / f.name)
            copied.append(cache / f.name)
    return copied


def plot_controls(result: dict, path: str | Path) -> None:
    """Figure 6 with the controls: one panel per defense and one per synthetic contrast."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    panels = [(f"{d}", result["defenses"][d]) for d in DEFENSES] + [
        (f"synthetic c = {c}", e) for c, e in result["positive_control"].items()
    ]
    fig, axes = plt.subplots(2, 3, figsize=(14, 8), sharey=True)
    style = {
        "gp-ucb": ("C0", "-"), "random": ("0.5", ":"), "best-fixed": ("C2", "--"),
        "oracle": ("k", "-"), "bayes-maps": ("C3", "-."), "library-own": ("C1", "-"),
        "library-loo": ("C4", "-"), "library-loo-variants": ("C6", "-"),
    }  # fmt: skip
    for ax, (title, e) in zip(axes.ravel(), panels, strict=True):
        k = np.arange(1, len(next(iter(e["curves"].values()))["mean"]) + 1)
        for name, cv in e["curves"].items():
            color, ls = style.get(name, ("C5", "-"))
            m, ci = np.array(cv["mean"]), np.array(cv["ci95"])
            ax.plot(k, m, color=color, ls=ls, label=name, lw=1.5)
            if name in ("gp-ucb", "library-loo", "library-own", "library-loo-variants"):
                ax.fill_between(k, m - ci, m + ci, color=color, alpha=0.15, lw=0)
        if "noise_floor" in e:
            lo, hi = e["noise_floor"]["band95"]
            ax.axhspan(lo, hi, color="C7", alpha=0.25, label="noise floor (95 %)")
        ax.axvspan(16, 25, color="C8", alpha=0.08)
        r = e["learners"]["gp-ucb"]
        ax.set_title(
            f"{title}: contrast {e['contrast']['median']:.2f}; gp-ucb 16-25 / 1 = "
            f"{r['ratio']:.2f} [{r['ratio_ci95'][0]:.2f}, {r['ratio_ci95'][1]:.2f}]",
            fontsize=9,
        )
        ax.set_xlabel("free kick")
        ax.grid(alpha=0.3)
    axes[0, 0].set_ylabel("expected regret (Eq. 2)")
    axes[1, 0].set_ylabel("expected regret (Eq. 2)")
    axes[0, 0].legend(fontsize=7, loc="upper right")
    axes[1, 0].legend(fontsize=7, loc="upper right")
    runs = result["settings"]["runs"]
    fig.suptitle(f"Controls on the surrogate source ({runs} runs, common random numbers)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def build_parser() -> argparse.ArgumentParser:
    p = study_parser("studies.controls", __doc__)
    p.add_argument("--root", default=str(ROOT), help="the study whose truth-*/ maps are used")
    p.add_argument("--out", default=str(OUT), help="controls.json and controls-cache/ go here")
    p.add_argument("--figure", default=str(FIGURE), help="the figure (PNG)")
    p.add_argument("--workers", type=whole(1), default=1, help="processes")
    p.add_argument("--runs", type=whole(2), default=RUNS, help="runs per learner and map")
    p.add_argument("--kicks", type=whole(LATE.stop), default=KICKS, help="kicks per run")
    p.add_argument(
        "--library",
        type=names,
        default=LIBRARY,
        help="the known opponents' maps under ROOT, comma-separated: the three defenses, "
        "and 'none' (the goalie-only map)",
    )
    v = p.add_mutually_exclusive_group()
    v.add_argument(
        "--variants", default=str(VARIANTS_ROOT), help="the shot-blocking variants' maps"
    )
    v.add_argument(
        "--no-variants", action="store_true", help="leave the variants out of the library"
    )
    p.add_argument(
        "--synthetic-cache",
        metavar="DIR",
        help="another study's controls-cache/ whose synthetic maps' arrays are copied",
    )
    return p


def _run(a: argparse.Namespace) -> None:
    if a.synthetic_cache is not None:
        reuse_synthetic(a.synthetic_cache, a.out)
    variants = None if a.no_variants else a.variants
    res = run_controls(
        a.root, a.out, runs=a.runs, kicks=a.kicks, workers=a.workers,
        variants_root=variants, library=a.library,
    )  # fmt: skip
    plot_controls(res, a.figure)
    print(json.dumps({d: e["learners"] for d, e in res["defenses"].items()}, indent=1))


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m studies.controls``: every control, its JSON and its figure."""
    return run_study(build_parser(), _run, argv)


if __name__ == "__main__":
    raise SystemExit(main())
