"""The last step of ``runs/paper/reproduce.sh``: learners on the true maps, the
sensitivity studies, the early-stop check, the figures and ``summary.json``.

The truth maps and the simulated GP-UCB runs are made by the ``truth`` and
``learn`` commands before this step (see the script). The controls
(:mod:`studies.controls`) run on this study's maps into ``controls/``
and are summarised in ``summary.json`` under ``controls``. Here every other
learner runs on the surrogate source (Bernoulli draws from the true map of the
defense, the same seeded draws for every policy), which is what makes a
13-policy x 3-defense comparison affordable.

    python -m studies.reproduce [--root runs/paper] [--started UNIX_TIME]

Every step is kept where it is made (each learner's folder, the controls' cache,
``early_stop.json``), so a run after an interruption continues, and a run on a
finished study only rebuilds its tables, figures and ``summary.json``.
"""

from __future__ import annotations

import argparse
import json
import time
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from fkmujoco.provenance import environment
from studies._cli import REPO, run_study, study_parser, whole, write_result

DEFENSES = ("time", "angle", "combined")
TABLE_KICKS = (5, 10, 20, 40)
SURROGATE_RUNS = 100
KICKS = 40
BETAS = (0.0, 0.5, 1.0, 2.0, 4.0)
LENGTH_SCALES = (0.5, 1.0, 2.0)
SPOTS = "continuous"
"""The paper's protocol (issue 16, item 4): ball positions drawn at random from the
quadrant (the truth grid's hull), the true map interpolated where the kick is; the
controls keep the 32 grid points (exact regret, studies/controls.py)."""
OTHER = {"time": "angle", "angle": "combined", "combined": "time"}
"""Informative prior of a defense: the true map of another defense (a team's
map from a previous opponent)."""


LEARNERS = (
    "gp-ucb", "gp-ts", "gp-ucb-schedule", "cgp-ucb", "gpc-ucb", "ucb1", "ts", "linucb",
    "eps-greedy", "greedy", "random", "best-fixed", "oracle",
)  # fmt: skip
"""The study's learners, fixed: a learner registered later (the ``ideal`` bound, a
user's own) joins the controls, not the committed study."""


def _surrogate(
    root: Path, defense: str, policy: str, extra: dict, tag: str, runs: int = SURROGATE_RUNS
) -> dict:
    """One learner on the surrogate source of a defense's true map, stored under
    ``surrogate/DEFENSE/TAG`` (done once: a finished folder is read back)."""
    from fkmujoco.experiments.learn import LearnConfig, run_learning

    out = root / "surrogate" / defense / tag
    done = out / "results.json"
    if done.exists():
        return json.loads(done.read_text())
    cfg = LearnConfig(
        truth=str(root / f"truth-{defense}" / "map.csv"), policy=policy, runs=runs,
        kicks=KICKS, seed=11, out=str(out), spots=SPOTS, **extra,
    )  # fmt: skip
    return run_learning(cfg).result


def _job(args: tuple) -> None:
    root, runs, d, policy, extra, tag = args
    _surrogate(Path(root), d, policy, extra, tag, runs)


def _at(result: dict, key: str, k: int) -> tuple[float, float]:
    return result[f"{key}_mean"][k - 1], result[f"{key}_ci95"][k - 1]


def regret_table(rows: dict[str, dict[str, dict]]) -> str:
    """Markdown: regret (mean +- 95% CI) of every learner per defense at kicks 5/10/20/40."""
    head = "| learner | " + " | ".join(
        f"{d} @{k}" for d in rows for k in TABLE_KICKS
    )  # one column per (defense, kick)
    lines = [head + " |", "|---" * (1 + len(rows) * len(TABLE_KICKS)) + "|"]
    names = list(next(iter(rows.values())))
    for name in names:
        cells = []
        for d in rows:
            r = rows[d].get(name)
            for k in TABLE_KICKS:
                if r is None or r["regret_mean"][k - 1] is None:
                    cells.append("")
                else:
                    m, c = _at(r, "regret", k)
                    cells.append(f"{m:.3f} ± {c:.3f}")
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def controls_summary(controls: dict) -> dict:
    """``summary.json``'s ``controls``: per defense and synthetic contrast, each learner's
    regret at kick 1 and kicks 16-25 with their paired ratio, the maps' contrast and the
    noise floor; the curves stay in ``controls/controls.json``."""

    def entry(e: dict) -> dict:
        out = {"contrast": e["contrast"], "learners": e["learners"]}
        if "noise_floor" in e:
            out["noise_floor"] = e["noise_floor"]
        return out

    return {
        "settings": controls["settings"],
        "defenses": {d: entry(e) for d, e in controls["defenses"].items()},
        "positive_control": {c: entry(e) for c, e in controls["positive_control"].items()},
    }


def build_parser() -> argparse.ArgumentParser:
    ap = study_parser("studies.reproduce", __doc__)
    ap.add_argument("--root", default=str(REPO / "runs" / "paper"), help="the study's folder")
    ap.add_argument("--started", type=float, default=None, help="unix time the study began")
    ap.add_argument("--skip-early-stop", action="store_true")
    ap.add_argument(
        "--skip-sensitivity",
        action="store_true",
        help="leave out the beta, length-scale and prior studies (sensitivity_table.md)",
    )
    ap.add_argument("--no-progress", action="store_true", help="no progress bar")
    ap.add_argument(
        "--surrogate-runs", type=whole(2), default=SURROGATE_RUNS, help="runs per learner"
    )
    ap.add_argument(
        "--study-wall",
        type=float,
        default=None,
        help="wall seconds of the whole study to report (when only the tables are rebuilt)",
    )
    return ap


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m studies.reproduce``: the study's last step (see the module docstring)."""
    return run_study(build_parser(), reproduce, argv)


def reproduce(a: argparse.Namespace) -> int:
    """The learners, controls, figures, tables and ``summary.json`` of the study in
    ``a.root`` (the parsed command line)."""
    root = Path(a.root)
    t0 = time.time()
    runs = a.surrogate_runs

    def surrogate(d: str, policy: str, extra: dict, tag: str) -> dict:
        return _surrogate(root, d, policy, extra, tag, runs)

    # the controls of issue 16 on this study's maps first (cached per learner under
    # controls/, their controls.json written as soon as they are done)
    from studies.controls import plot_controls, run_controls

    controls = run_controls(root, root / "controls", runs=runs, workers=2)
    (root / "figures").mkdir(exist_ok=True)
    plot_controls(controls, root / "figures" / "controls.png")

    # every surrogate job up front, two at a time (one process each, no spawn per job)
    jobs = []
    for d in DEFENSES:
        jobs += [(d, p, {}, p) for p in LEARNERS]
        if a.skip_sensitivity:
            continue
        jobs += [(d, "gp-ucb", {"beta": b}, f"beta-{b}") for b in BETAS]
        jobs += [(d, "gp-ucb", {"length_scale": x}, f"ls-{x}") for x in LENGTH_SCALES]
        prior = {"prior_map": str(root / f"truth-{OTHER[d]}" / "map.csv")}
        jobs.append((d, "gp-ucb", prior, f"prior-{OTHER[d]}"))
    from concurrent.futures import ProcessPoolExecutor

    from fkmujoco.experiments.progress import progress_bar

    bar = progress_bar(len(jobs), "surrogate learners", "job", not a.no_progress)
    with ProcessPoolExecutor(2) as pool:
        for _ in pool.map(_job, [(str(root), runs, *j) for j in jobs]):
            bar.update(1)
    bar.close()

    from fkmujoco.experiments.figures import figure5, figure6, read_map

    summary: dict = {"defenses": {}, "environment": environment()}
    policies_by_defense: dict[str, dict[str, dict]] = {}
    sensitivity: dict = {}
    for d in DEFENSES:
        truth = json.loads((root / f"truth-{d}" / "summary.json").read_text())
        pol: dict[str, dict] = {}
        sim = root / f"learn-{d}-gp-ucb" / "results.json"
        if sim.exists():
            pol["gp-ucb"] = json.loads(sim.read_text())
        for p in LEARNERS:
            # the paper's learner is reported with simulated rewards under its own
            # name; its surrogate twin is kept beside the other surrogate learners
            name = f"{p} (surrogate)" if p in pol else p
            pol[name] = surrogate(d, p, {}, p)
        policies_by_defense[d] = pol
        sensitivity[d] = (
            {}
            if a.skip_sensitivity
            else {
                "beta": {str(b): surrogate(d, "gp-ucb", {"beta": b}, f"beta-{b}") for b in BETAS},
                "length_scale": {
                    str(ls): surrogate(d, "gp-ucb", {"length_scale": ls}, f"ls-{ls}")
                    for ls in LENGTH_SCALES
                },
                "prior": {
                    "constant 0.3": pol["gp-ucb (surrogate)" if sim.exists() else "gp-ucb"],
                    "another defense's map": surrogate(
                        d,
                        "gp-ucb",
                        {"prior_map": str(root / f"truth-{OTHER[d]}" / "map.csv")},
                        f"prior-{OTHER[d]}",
                    ),
                },
            }
        )
        summary["defenses"][d] = {
            "policies": {
                name: {
                    "regret_mean": r["regret_mean"],
                    "regret_ci95": r["regret_ci95"],
                    "optimal_mean": r["optimal_mean"],
                    "chosen_mean": r["chosen_mean"],
                    "source": r.get("source"),
                    "runs": r.get("runs"),
                }
                for name, r in pol.items()
            },
            "optimal_plan_share": truth["optimal_plan_share"],
            "goal_rate_per_plan": truth["goal_rate_per_plan"],
            "best_plan_goal_rate_mean": truth["best_plan_goal_rate_mean"],
            "kicks": truth["kicks"],
        }
    # figures
    img = root / "figures"
    img.mkdir(exist_ok=True)
    maps = {d: read_map(root / f"truth-{d}" / "map_fine.csv") for d in DEFENSES}
    figure5(maps, img / "fig5_optimal_action.png")
    sims = {d: policies_by_defense[d]["gp-ucb"] for d in DEFENSES}
    figure6(sims, img / "fig6_online_learning.png", "GP-UCB, rewards from the simulation")
    figure6(
        {
            d: policies_by_defense[d].get("gp-ucb (surrogate)", policies_by_defense[d]["gp-ucb"])
            for d in DEFENSES
        },
        img / "fig6_surrogate.png",
        f"GP-UCB, surrogate rewards, {runs} runs",
    )
    # tables
    table = regret_table({d: {k: v for k, v in policies_by_defense[d].items()} for d in DEFENSES})
    write_result(root / "regret_table.md", table + "\n")
    sens_rows = {
        d: {
            f"{kind} {label}": r
            for kind, group in sensitivity[d].items()
            for label, r in group.items()
        }
        for d in DEFENSES
        if sensitivity[d]
    }
    if sens_rows:
        write_result(root / "sensitivity_table.md", regret_table(sens_rows) + "\n")
    # best plan differs between defenses
    best = {d: np.argmax(read_map(root / f"truth-{d}" / "map.csv")[1], axis=1) for d in DEFENSES}
    differ = {
        f"{x}-{y}": float(np.mean(best[x] != best[y]))
        for i, x in enumerate(DEFENSES)
        for y in DEFENSES[i + 1 :]
    }
    summary["best_plan_differs"] = differ
    summary["controls"] = controls_summary(controls)
    if not a.skip_early_stop and not (root / "early_stop.json").exists():
        from studies.early_stop import check_early_stop

        es = check_early_stop(300)
        write_result(root / "early_stop.json", json.dumps(es, indent=1) + "\n")
    if (root / "early_stop.json").exists():
        es = json.loads((root / "early_stop.json").read_text())
        summary["early_stop"] = {k: es[k] for k in ("episodes", "disagreements", "goals")}
    summary["wall_seconds"] = (
        a.study_wall if a.study_wall is not None else time.time() - (a.started or t0)
    )
    write_result(root / "summary.json", json.dumps(summary, indent=1) + "\n")
    print(table)
    tables = "regret_table.md" + ("" if a.skip_sensitivity else ", sensitivity_table.md")
    print(f"wrote {root}/summary.json, {tables}, figures/")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
