"""The largest-lead plan sets of the 14 mapped plans, and the learning study on them
(runs/plan-sets/README.md, written and committed before this was run).

No kick is played. The pool is the 14 plans with full truth maps of the same game
against Time, Angle and Combined (fk1-fk6, pr1-pr6 and the two designed plans); a set's
map is its columns of those maps. The **robust** set of k plans has the largest
smallest lead over the three defenses (the paper's setting: one set against a defense
the learner does not know); the **per-defense** set of k plans has the largest lead
against one defense (a positive control on real maps). The learning protocol, the
learners, the windows, the verdict rule and the positive-control thresholds are the
design study's, by its code (:mod:`studies.design_learning`).

    nice -n 19 .venv/bin/python -m studies.plan_sets [OUT]

Writes OUT/sets.json, OUT/learning.json, OUT/regret.npz and OUT/learning.png (OUT:
runs/plan-sets).
"""

from __future__ import annotations

import argparse
import itertools
import json
import time
from collections.abc import Mapping, Sequence
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

from fkmujoco.constants import FIELD_2015, RULES
from fkmujoco.errors import UserError
from fkmujoco.experiments.figures import PLAN_COLOURS, pyplot
from fkmujoco.files import save_figure
from fkmujoco.learning.reward_map import RewardMap, load_reward_map
from fkmujoco.provenance import environment
from studies._cli import REPO, run_study, shown, whole, write_result
from studies.controls import DEFENSES
from studies.design_learning import (
    CHECKS,
    FAMILY,
    KICKS,
    LEARNERS,
    RUNS,
    SEED,
    SPOTS,
    factory,
    family_thresholds,
    leads,
    learning_parser,
    verdict,
    write_outputs,
)
from studies.ideal_bounds import regret
from studies.positive_family import KICKS as FAMILY_KICKS
from studies.positive_family import RUNS as FAMILY_RUNS
from studies.window import FIRST, LATE, NEAR_ZERO, difference, resamples
from studies.window import window as window_of

OUT = Path("runs/plan-sets")
POOL: tuple[tuple[str, tuple[str, ...]], ...] = (
    ("runs/paper", ("fk1", "fk2", "fk3", "fk4", "fk5", "fk6")),
    ("runs/plans-principled", ("pr1", "pr2", "pr3", "pr4", "pr5", "pr6")),
    ("runs/design", ("d-time-from-fk1", "d-combined-from-pr1")),
)
"""Where each pool plan's maps are (its study's ``truth-<defense>/map.csv``), in the
pool's order; runs/design's fk4 column is runs/paper's kicks and is not taken twice."""
SIZES = (2, 3, 6)


def pool_maps(root: Path = REPO, pool=POOL) -> dict[str, RewardMap]:
    """Per defense, one map of every pool plan (columns in the pool's order); the studies'
    spots must be the same grid."""
    out: dict[str, RewardMap] = {}
    for d in DEFENSES:
        points, plans, columns = None, [], []
        for study, ids in pool:
            path = root / study / f"truth-{d}" / "map.csv"
            m = load_reward_map(path, FIELD_2015, RULES, False)
            if points is None:
                points = m.points
            elif m.points.shape != points.shape or not np.array_equal(m.points, points):
                raise UserError(f"{path}: its spots are not those of {pool[0][0]}'s maps")
            for p in ids:
                plans.append(p)
                columns.append(m.values[:, m.plan_index(p)])
        out[d] = RewardMap(points, tuple(plans), np.column_stack(columns), f"pool/{d}")
    return out


def subset(m: RewardMap, plans: Sequence[str]) -> RewardMap:
    """``m``'s columns of ``plans`` (in the order given) as a map of its own."""
    cols = [m.plan_index(p) for p in plans]
    return RewardMap(m.points, tuple(plans), m.values[:, cols], f"{m.source}[{','.join(plans)}]")


def lead(means: np.ndarray) -> float:
    """The best of ``means`` minus the next (the design study's lead of the best mean)."""
    top = np.sort(means)[::-1]
    return float(top[0] - top[1])


def best_set(means: Mapping[str, np.ndarray], plans: Sequence[str], k: int, against) -> tuple:
    """The plan ids of the k-plan subset (in the pool's order) whose smallest lead over
    the defenses ``against`` is largest; the first in ``itertools.combinations`` order on
    a tie."""
    best, best_value = None, -np.inf
    for combo in itertools.combinations(range(len(plans)), k):
        value = min(lead(means[d][list(combo)]) for d in against)
        if value > best_value + 1e-12:
            best, best_value = combo, value
    return tuple(plans[i] for i in best)


def choose_sets(maps: Mapping[str, RewardMap], sizes: Sequence[int] = SIZES) -> list[dict]:
    """The robust and per-defense sets of the pre-registration, with their leads."""
    plans = next(iter(maps.values())).plans
    means = {d: m.values.mean(axis=0) for d, m in maps.items()}
    sets = []
    for k in sizes:
        chosen = best_set(means, plans, k, list(maps))
        sets.append({"name": f"robust-{k}", "kind": "robust", "plans": list(chosen),
                     "against": list(maps)})  # fmt: skip
    for d in maps:
        for k in sizes:
            chosen = best_set(means, plans, k, [d])
            sets.append({"name": f"{d}-{k}", "kind": "per-defense", "plans": list(chosen),
                         "against": [d]})  # fmt: skip
    for s in sets:
        s["leads"] = {d: round(lead(subset(maps[d], s["plans"]).values.mean(axis=0)), 4)
                      for d in maps}  # fmt: skip
    return sets


def predicted_table(sets: Sequence[Mapping], results: Mapping, thresholds: Mapping) -> list:
    """One row per (set, defense played): its lead, the family's GP-UCB ``halves_from``
    for its size (one dominant plan), the prediction and what GP-UCB did."""
    rows = []
    for s in sets:
        k = len(s["plans"])
        c = thresholds[k]["one"]["gp-ucb"]["halves_from"]
        for d in s["against"]:
            w = results[s["name"]][d]["learners"]["gp-ucb"]
            predicted = c is not None and s["leads"][d] >= c - 1e-9
            rows.append({
                "set": s["name"], "defense": d, "plans": k, "lead": s["leads"][d],
                "family_halves_from": c, "predicted_halves": predicted,
                "gp_ucb_ratio": w["ratio"], "gp_ucb_ratio_ci95": w["ratio_ci95"],
                "halves": w["halves"], "halves_decided": w["halves_decided"],
                "agrees": predicted == w["halves"],
            })  # fmt: skip
    return rows


PROTOCOLS = {
    "study": {"spots": SPOTS, "runs": RUNS, "kicks": KICKS},
    "family": {"spots": "grid", "runs": FAMILY_RUNS, "kicks": FAMILY_KICKS},
}
"""The pre-registered protocol (the design study's learning protocol) and, by amendment
1 of runs/plan-sets/README.md, the positive-control family's own."""


def _pair(job: tuple) -> tuple[str, str, dict[str, np.ndarray], float]:
    """Every learner's regret on one (set, defense): a pool worker's task."""
    name, d, truth, spots, runs, kicks = job
    t0 = time.process_time()
    regs = {n: regret(factory(n, truth), truth, spots, SEED, runs, kicks)
            for n in LEARNERS + CHECKS}  # fmt: skip
    return name, d, regs, time.process_time() - t0


def run(
    out: Path = REPO / OUT,
    family: Path = REPO / FAMILY,
    runs: int | None = None,
    root: Path = REPO,
    pool=POOL,
    sizes: Sequence[int] = SIZES,
    protocol: str = "study",
    workers: int = 1,
) -> dict:
    """Choose the sets, run every learner on every (set, defense) under ``protocol``
    (:data:`PROTOCOLS`; ``runs``: its own unless given), on ``workers`` processes, and
    write the results (``root``, ``pool`` and ``sizes``: the pre-registration's unless a
    test says). Each (set, defense) is seeded alike, so the workers change no number."""
    if protocol not in PROTOCOLS:
        raise UserError(f"--protocol {protocol!r} must be one of {', '.join(PROTOCOLS)}")
    spots, kicks = PROTOCOLS[protocol]["spots"], PROTOCOLS[protocol]["kicks"]
    runs = PROTOCOLS[protocol]["runs"] if runs is None else runs
    maps = pool_maps(root, pool)
    if not family.is_file():
        raise UserError(f"--family {str(family)!r}: no such family.json")
    fam = json.loads(family.read_text())
    sets = choose_sets(maps, sizes)
    jobs = [(s["name"], d, subset(maps[d], s["plans"]), spots, runs, kicks)
            for s in sets for d in s["against"]]  # fmt: skip
    if workers > 1:
        with ProcessPoolExecutor(workers) as ex:
            done = list(ex.map(_pair, jobs))
    else:
        done = [_pair(j) for j in jobs]
    arrays: dict[str, np.ndarray] = {}
    results: dict[str, dict] = {s["name"]: {} for s in sets}
    idx = resamples(runs)
    lead_of = {s["name"]: s["leads"] for s in sets}
    for (name, d, regs, _), job in zip(done, jobs, strict=True):
        for n, r in regs.items():
            arrays[f"{name}/{d}/{n}"] = r
        results[name][d] = {
            "leads": leads(job[2]),
            "learners": {n: window_of(r, idx) for n, r in regs.items()},
            "gp_ucb_minus_ideal": difference(regs["gp-ucb"], regs["ideal"], idx),
        }
        if kicks >= 40:
            results[name][d]["regret_kicks31_40"] = {
                n: round(float(r[:, 30:40].mean()), 4) for n, r in regs.items()
            }
        g, i = (results[name][d]["learners"][n] for n in ("gp-ucb", "ideal"))
        print(f"{name:12s} {d:9s} lead {lead_of[name][d]:.3f} gp-ucb {g['ratio']} "
              f"ideal {i['ratio']}", flush=True)  # fmt: skip
    thresholds = {k: family_thresholds(fam, k) for k in sizes}
    verdicts = {name: verdict(by_defense) for name, by_defense in results.items()}
    robust = [s["name"] for s in sets if s["kind"] == "robust"]
    result = {
        "settings": {
            "pool": [{"study": st, "plans": list(ids)} for st, ids in pool],
            "sizes": list(sizes),
            "learners": list(LEARNERS),
            "checks": list(CHECKS),
            "protocol": protocol,
            "spots": spots,
            "seed": SEED,
            "runs": runs,
            "kicks": kicks,
            "protocol_of": {
                "study": "runs/design/README.md, 'The learning study' (studies.design_learning)",
                "family": "studies.positive_family (runs/plan-sets/README.md, amendment 1)",
            }[protocol],
            "design": "runs/plan-sets/README.md",
        },  # fmt: skip
        "sets": sets,
        "results": results,
        "verdicts": verdicts,
        "question_1_curve_on_a_robust_set": any(verdicts[n]["curve_appears"] for n in robust),
        "prediction": predicted_table(sets, results, thresholds),
        "family": {"file": shown(family), "thresholds": thresholds},
        "cpu_seconds": round(sum(c for *_, c in done), 1),
        "environment": environment(),
    }
    out.mkdir(parents=True, exist_ok=True)
    spatial = {d: dict(zip(m.plans, np.round(m.values.mean(axis=0), 4).tolist(), strict=True))
               for d, m in maps.items()}  # fmt: skip
    write_result(out / "sets.json", json.dumps({"spatial_means": spatial, "sets": sets},
                                               indent=1) + "\n")  # fmt: skip
    write_outputs(out, arrays, result, plot)
    return result


def plot(arrays: Mapping[str, np.ndarray], result: Mapping, path: Path) -> Path:
    """GP-UCB's and the ideal bound's mean regret per kick, one panel per set, one line
    pair per defense played; the window's kicks shaded, the near-0 line."""
    plt = pyplot()
    sets = result["sets"]
    cols = 3
    rows = -(-len(sets) // cols)
    fig, axes = plt.subplots(rows, cols, figsize=(4.0 * cols, 2.8 * rows), sharey=True)
    axes = np.atleast_1d(axes).ravel()
    for ax, s in zip(axes, sets, strict=False):
        for j, d in enumerate(s["against"]):
            c = PLAN_COLOURS[j % len(PLAN_COLOURS)]
            for name, ls in (("gp-ucb", "-"), ("ideal", "--")):
                m = arrays[f"{s['name']}/{d}/{name}"].mean(axis=0)
                ax.plot(np.arange(1, len(m) + 1), m, ls, color=c, lw=1.2,
                        label=f"{d} {name}")  # fmt: skip
        for sl in (FIRST, LATE):
            ax.axvspan(sl.start + 0.5, sl.stop + 0.5, color="0.88", zorder=0)
        ax.axhline(NEAR_ZERO, color="k", lw=0.8, ls=":")
        leads_ = ", ".join(f"{s['leads'][d]:.2f}" for d in s["against"])
        ax.set_title(f"{s['name']}: {', '.join(s['plans'])}\nlead {leads_}", fontsize=7)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=5)
    for ax in axes[len(sets) :]:
        ax.axis("off")
    st = result["settings"]
    fig.suptitle(f"Largest-lead plan sets: mean regret per kick (solid GP-UCB, dashed the "
                 f"ideal bound), {st['runs']} runs, {st['spots']} spots ({st['protocol']} "
                 "protocol)", fontsize=9)  # fmt: skip
    fig.tight_layout()
    save_figure(fig, path, dpi=100)
    plt.close(fig)
    return path


def build_parser() -> argparse.ArgumentParser:
    p = learning_parser("studies.plan_sets", __doc__, OUT)
    p.set_defaults(runs=None)  # the protocol's own
    p.add_argument("--protocol", choices=tuple(PROTOCOLS), default="study",
                   help="the design study's learning protocol, or the positive-control "
                   "family's (grid spots, 20 kicks, 800 runs)")  # fmt: skip
    p.add_argument("--workers", type=whole(1), default=1, help="processes")
    return p


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m studies.plan_sets``: the sets and their learning study, into OUT."""
    return run_study(
        build_parser(),
        lambda a: run(a.out, a.family, a.runs, protocol=a.protocol, workers=a.workers) and None,
        argv,
    )


if __name__ == "__main__":
    raise SystemExit(main())
