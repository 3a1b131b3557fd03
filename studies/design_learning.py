"""The learning part of the design study (issue 30, item 4): GP-UCB, random, best-fixed
and the ideal-learner bound on the truth maps of the plan set the simulator designed
(runs/design/README.md, "The learning study", written before this was run).

The protocol is the reproduction report's continuous-spot one (the paper's, as
``runs/paper/surrogate`` and ``studies.ideal_bounds``' ``paper-continuous`` set run it):
the surrogate source (a 0/1 reward drawn from the map's rbar at the spot), ball
positions drawn uniformly from the legal part of the grid's hull with the map
interpolated there, seed 11, 100 runs x 40 kicks, common random numbers (every learner
sees the same spot at the same kick of the same run). The learners are the library's,
unchanged, built as ``studies.ideal_bounds`` builds them; the criteria are
``studies.window``'s (kicks 16-20 over 1-3, paired bootstrap intervals over runs).

Beside the regret, the leads of the set's maps (spatial means of the plans, the best
plan's lead over the next, the per-spot lead of the best plan over the second) and the
positive-control family's thresholds with as many plans
(``runs/paper/controls/positive-family/family.json``): the lead at which GP-UCB and the
ideal bound halve and near 0 there.

    nice -n 19 .venv/bin/python -m studies.design_learning [OUT]

Reads ROOT/truth-<defense>/map.csv (ROOT: runs/design); writes OUT/learning.json,
OUT/regret.npz (every learner's (runs, kicks) regret per defense) and OUT/learning.png
(OUT: runs/design/learning).
"""

from __future__ import annotations

import argparse
import json
import time
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np

from fkmujoco.constants import FIELD_2015, RULES
from fkmujoco.errors import UserError
from fkmujoco.experiments.figures import PLAN_COLOURS, pyplot
from fkmujoco.files import atomic_path, save_figure
from fkmujoco.learning.reward_map import RewardMap, load_reward_map
from fkmujoco.provenance import environment
from studies._cli import REPO, run_study, shown, study_parser, whole, write_result
from studies.controls import DEFENSES, map_contrast
from studies.ideal_bounds import ideal_factory, policy_factory, regret
from studies.window import FIRST, HALVES, LATE, NEAR_ZERO, difference, resamples, spot_corrected
from studies.window import window as window_of

ROOT = Path("runs/design")
OUT = ROOT / "learning"
FAMILY = Path("runs/paper/controls/positive-family/family.json")
SPOTS = "continuous"
SEED = 11
"""The continuous-spot protocol's seed (runs/paper/surrogate, studies.ideal_bounds)."""
RUNS = 100
KICKS = 40
LEARNERS = ("gp-ucb", "random", "best-fixed", "ideal")
"""The learners of the verdict (issue 30, item 4)."""
CHECKS = ("ideal-thompson",)
"""Run beside them as the bound's check (does exploring beat the greedy bound?)."""


def load_maps(root: Path) -> dict[str, RewardMap]:
    """The set's truth maps by defense (every defense the same plans)."""
    maps = {}
    for d in DEFENSES:
        path = root / f"truth-{d}" / "map.csv"
        if not path.is_file():
            raise UserError(f"{path}: no truth map (run the plan set's truth studies first)")
        maps[d] = load_reward_map(path, FIELD_2015, RULES, False)
    plans = {tuple(m.plans) for m in maps.values()}
    if len(plans) != 1:
        raise UserError(f"{root}: the truth maps are of different plans ({sorted(plans)})")
    return maps


def factory(name: str, truth: RewardMap):
    """A fresh learner of ``name`` on ``truth`` (the bound and its check, or a library
    policy), as studies.ideal_bounds makes them."""
    return ideal_factory(name, truth) if name.startswith("ideal") else policy_factory(name, truth)


def leads(truth: RewardMap) -> dict:
    """What a learner has to find on the map: each plan's spatial mean (over the grid
    spots), the best plan's lead over the next by those means, the share of spots
    where each plan is best, and the per-spot lead of the best plan over the second
    (median and quartiles, ``studies.controls.map_contrast``)."""
    means = truth.values.mean(axis=0)
    order = np.argsort(-means, kind="stable")
    best = truth.values.argmax(axis=1)
    return {
        "spatial_mean": {p: round(float(m), 4) for p, m in zip(truth.plans, means, strict=True)},
        "best_plan": truth.plans[order[0]],
        "next_plan": truth.plans[order[1]],
        "lead_of_the_best_mean": round(float(means[order[0]] - means[order[1]]), 4),
        "share_of_spots_best": {
            p: round(float(np.mean(best == j)), 4) for j, p in enumerate(truth.plans)
        },
        "per_spot_lead": map_contrast(truth),
    }


def family_thresholds(family: Mapping, plans: int) -> dict:
    """For the positive-control family with ``plans`` plans (one and two dominant
    plans): per learner, the smallest lead c from which the point estimate halves and
    nears 0 at every larger lead of the family (``*_from``; None: at no lead up to the
    largest), the same with the criterion decided (``*_decided_from``: its interval
    wholly below the threshold), and each lead's ratio and kicks 16-20 regret."""
    leads_ = family["settings"]["leads"]
    out: dict = {}
    for fam in family["settings"]["families"]:
        out[fam] = {}
        for name in ("gp-ucb", "ideal"):
            rows = [family["maps"][f"{fam}_p{plans}_c{c:g}"]["learners"][name] for c in leads_]
            entry: dict = {}
            for crit in ("halves", "near_zero"):
                holds = [r[crit] for r in rows]
                sure = [r[crit] and r[f"{crit}_decided"] for r in rows]
                entry[f"{crit}_from"] = _from(leads_, holds)
                entry[f"{crit}_decided_from"] = _from(leads_, sure)
            entry["by_lead"] = {
                f"{c:g}": {
                    "ratio": r["ratio"], "kicks16_20": r["kicks16_20"],
                    "halves": r["halves"], "halves_decided": r["halves_decided"],
                    "near_zero": r["near_zero"], "near_zero_decided": r["near_zero_decided"],
                }
                for c, r in zip(leads_, rows, strict=True)
            }  # fmt: skip
            out[fam][name] = entry
    return out


def _from(leads_: Sequence[float], holds: Sequence[bool]) -> float | None:
    """The smallest lead from which ``holds`` is true at every larger lead too."""
    return next((c for k, c in enumerate(leads_) if all(holds[k:])), None)


def verdict(by_defense: Mapping[str, Mapping]) -> dict:
    """The pre-registered rule (runs/design/README.md): the paper's curve appears if
    GP-UCB halves against every defense and nears 0 against at least one (point
    estimates; whether each is decided is given beside); the same read for the bound."""
    out: dict = {}
    for name in ("gp-ucb", "ideal"):
        w = {d: by_defense[d]["learners"][name] for d in by_defense}
        out[name] = {
            "halves": {d: w[d]["halves"] for d in w},
            "halves_decided": {d: w[d]["halves_decided"] for d in w},
            "near_zero": {d: w[d]["near_zero"] for d in w},
            "near_zero_decided": {d: w[d]["near_zero_decided"] for d in w},
            "halves_against_every_defense": all(w[d]["halves"] for d in w),
            "near_zero_against_one": any(w[d]["near_zero"] for d in w),
        }
    g = out["gp-ucb"]
    out["curve_appears"] = g["halves_against_every_defense"] and g["near_zero_against_one"]
    return out


def run(root: Path = ROOT, out: Path = OUT, family: Path = FAMILY, runs: int = RUNS) -> dict:
    """Every learner on every map, the windows, the leads and the verdict, into ``out``."""
    maps = load_maps(root)
    if not family.is_file():
        raise UserError(f"--family {str(family)!r}: no such family.json")
    fam = json.loads(family.read_text())
    plans = len(next(iter(maps.values())).plans)
    t0 = time.process_time()
    arrays: dict[str, np.ndarray] = {}
    by_defense: dict[str, dict] = {}
    for d, truth in maps.items():
        regs = {}
        for name in LEARNERS + CHECKS:
            regs[name] = regret(factory(name, truth), truth, SPOTS, SEED, runs, KICKS)
            arrays[f"{d}/{name}"] = regs[name]
        idx = resamples(runs)
        by_defense[d] = {
            "leads": leads(truth),
            "learners": {n: window_of(r, idx) for n, r in regs.items()},
            "gp_ucb_minus_ideal": difference(regs["gp-ucb"], regs["ideal"], idx),
            "gp_ucb_minus_best_fixed": difference(regs["gp-ucb"], regs["best-fixed"], idx),
            "gp_ucb_spot_corrected": spot_corrected(regs["gp-ucb"], regs["random"], idx),
            "thompson_minus_ideal": difference(regs["ideal-thompson"], regs["ideal"], idx),
            "regret_kicks31_40": {n: round(float(r[:, 30:40].mean()), 4) for n, r in regs.items()},
        }
        g, i = by_defense[d]["learners"]["gp-ucb"], by_defense[d]["learners"]["ideal"]
        print(
            f"{d:9s} gp-ucb {g['kicks1_3']:.3f} -> {g['kicks16_20']:.3f} ({g['ratio']}) "
            f"ideal {i['kicks1_3']:.3f} -> {i['kicks16_20']:.3f} ({i['ratio']})",
            flush=True,
        )
    result = {
        "settings": {
            "maps": {d: shown(root / f"truth-{d}" / "map.csv") for d in maps},
            "plans": list(next(iter(maps.values())).plans),
            "learners": list(LEARNERS),
            "checks": list(CHECKS),
            "source": "surrogate (Bernoulli draws from the map)",
            "spots": "continuous (uniform on the legal part of the grid's hull, rbar interpolated)",
            "seed": SEED,
            "runs": runs,
            "kicks": KICKS,
            "first": f"kicks {FIRST.start + 1}-{FIRST.stop}",
            "late": f"kicks {LATE.start + 1}-{LATE.stop}",
            "halves": f"late <= {HALVES} x first",
            "near_zero": f"late <= {NEAR_ZERO}",
            "bootstrap": "studies.window (2000 resamplings of the runs, paired)",
            "design": "runs/design/README.md, 'The learning study'",
        },  # fmt: skip
        "defenses": by_defense,
        "positive_family": {
            "file": shown(family),
            "plans": plans,
            "thresholds": family_thresholds(fam, plans),
        },  # fmt: skip
        "verdict": verdict(by_defense),
        "cpu_seconds": round(time.process_time() - t0, 1),
        "environment": environment(),
    }
    write_outputs(out, arrays, result, plot)
    return result


def write_outputs(out: Path, arrays: Mapping[str, np.ndarray], result: Mapping, draw) -> None:
    """A learning study's ``regret.npz`` (every learner's regret arrays),
    ``learning.json`` and ``learning.png`` (``draw(arrays, result, path)``), each whole."""
    out.mkdir(parents=True, exist_ok=True)
    with atomic_path(out / "regret.npz") as tmp, open(tmp, "wb") as f:
        np.savez_compressed(f, **arrays)
    write_result(out / "learning.json", json.dumps(result, indent=1) + "\n")
    draw(arrays, result, out / "learning.png")


def plot(arrays: Mapping[str, np.ndarray], result: Mapping, path: Path) -> Path:
    """Regret per kick, mean over runs with its 95 % band, one panel per defense; the
    window's kicks shaded and the near-0 line."""
    plt = pyplot()
    names = list(result["settings"]["learners"]) + list(result["settings"]["checks"])
    defenses = list(result["defenses"])
    fig, axes = plt.subplots(1, len(defenses), figsize=(4.2 * len(defenses), 3.8), sharey=True)
    for ax, d in zip(np.atleast_1d(axes), defenses, strict=True):
        for k, name in enumerate(names):
            reg = arrays[f"{d}/{name}"]
            x = np.arange(1, reg.shape[1] + 1)
            m = reg.mean(axis=0)
            h = 1.96 * reg.std(axis=0, ddof=1) / np.sqrt(len(reg))
            ls = "--" if name in result["settings"]["checks"] else "-"
            c = PLAN_COLOURS[k % len(PLAN_COLOURS)]
            ax.plot(x, m, ls, color=c, lw=1.4, label=name)
            ax.fill_between(x, m - h, m + h, color=c, alpha=0.15, lw=0)
        for sl in (FIRST, LATE):
            ax.axvspan(sl.start + 0.5, sl.stop + 0.5, color="0.85", zorder=0)
        ax.axhline(NEAR_ZERO, color="k", lw=0.8, ls=":")
        w = result["defenses"][d]["learners"]["gp-ucb"]
        ax.set_title(f"{d}: GP-UCB 16-20 / 1-3 = {w['ratio']:.2f}", fontsize=9)
        ax.set_xlabel("kick")
        ax.grid(alpha=0.3)
    np.atleast_1d(axes)[0].set_ylabel("regret (mean over runs, 95 % band)")
    np.atleast_1d(axes)[-1].legend(fontsize=7)
    s = result["settings"]
    fig.suptitle(
        f"The designed plan set ({', '.join(s['plans'])}): {s['runs']} runs, continuous spots",
        fontsize=10,
    )
    fig.tight_layout()
    save_figure(fig, path, dpi=110)
    plt.close(fig)
    return path


def learning_parser(module: str, doc: str | None, out: Path) -> argparse.ArgumentParser:
    """The options of a learning study on truth maps: OUT, ``--family`` and ``--runs``
    (this study's, and :mod:`studies.plan_sets`')."""
    p = study_parser(module, doc)
    p.add_argument("out", nargs="?", type=Path, default=REPO / out, help="output folder")
    p.add_argument("--family", type=Path, default=REPO / FAMILY,
                   help="the positive-control family's family.json")  # fmt: skip
    p.add_argument("--runs", type=whole(2), default=RUNS, help="runs per learner and map")
    return p


def build_parser() -> argparse.ArgumentParser:
    p = learning_parser("studies.design_learning", __doc__, OUT)
    p.add_argument("--root", type=Path, default=REPO / ROOT,
                   help="the study whose truth-<defense>/map.csv the learners run on")  # fmt: skip
    return p


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m studies.design_learning``: the plan set's learning study, into OUT."""
    return run_study(build_parser(), lambda a: run(a.root, a.out, a.family, a.runs) and None, argv)


if __name__ == "__main__":
    raise SystemExit(main())
