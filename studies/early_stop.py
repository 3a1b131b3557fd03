"""Does stopping an episode once its outcome is decided ever change the reward?

Plays each sampled free kick twice with the same seed: stopped at the
referee's decision (as every study does), and run on to 10 s after the kick.
The full run reports ``reward_full``, a goal at any time in the window unless
the referee had already stopped play (ball out, violation), i.e. ignoring our
own end-of-play model (defender possession). Any disagreement is listed.

    python -m studies.early_stop --episodes 300 --out runs/paper/early_stop.json
"""

from __future__ import annotations

import argparse
import json
import os
import time
from collections.abc import Sequence
from concurrent.futures import ProcessPoolExecutor

import numpy as np

from fkmujoco.geometry import forward_left_grid
from studies._cli import run_study, study_parser, whole, write_result

DEFENSES = ("time", "angle", "combined", "none")


def _pair(task: tuple[str, str, float, float, int]) -> dict:
    from fkmujoco.game.episode import run_episode

    plan, defense, x, y, seed = task
    early = run_episode(plan, defense, (x, y), seed).info
    full = run_episode(plan, defense, (x, y), seed, early_stop=False).info
    return {
        "plan": plan,
        "defense": defense,
        "ball": [x, y],
        "seed": seed,
        "reward_early": early["reward"],
        "reward_full": full["reward_full"],
        "outcome": early["outcome"],
        "early_end": early["end_time"],
        "full_end": full["end_time"],
        "early_wall": early["wall_seconds"],
        "full_wall": full["wall_seconds"],
    }


def check_early_stop(episodes: int = 300, seed: int = 7, workers: int | None = None) -> dict:
    """``episodes`` free kicks (a plan and a grid spot drawn from ``seed``, the defenses in
    turn, the k-th kick's seed k), each played stopped and in full, and every
    disagreement."""
    rng = np.random.default_rng(seed)
    spots = forward_left_grid()
    plans = [f"fk{i}" for i in range(1, 7)]
    tasks = []
    for k in range(episodes):
        s = spots[rng.integers(len(spots))]
        tasks.append(
            (plans[rng.integers(6)], DEFENSES[k % len(DEFENSES)], float(s[0]), float(s[1]), k)
        )
    t0 = time.perf_counter()
    with ProcessPoolExecutor(workers or os.cpu_count() or 1) as pool:
        rows = list(pool.map(_pair, tasks, chunksize=4))
    differ = [r for r in rows if r["reward_early"] != r["reward_full"]]
    saved = sum(r["full_end"] - r["early_end"] for r in rows)
    return {
        "episodes": len(rows),
        "disagreements": len(differ),
        "disagreeing": differ,
        "goals": sum(r["reward_early"] for r in rows),
        "sim_seconds_saved": saved,
        "mean_early_end": float(np.mean([r["early_end"] for r in rows])),
        "mean_full_end": float(np.mean([r["full_end"] for r in rows])),
        "wall_seconds": time.perf_counter() - t0,
        "rows": rows,
    }


def build_parser() -> argparse.ArgumentParser:
    ap = study_parser("studies.early_stop", __doc__)
    ap.add_argument("--episodes", type=whole(1), default=300, help="paired episodes")
    ap.add_argument("--seed", type=whole(0), default=7, help="draws the kicks' plans and spots")
    ap.add_argument("--workers", type=whole(1), default=None, help="processes (default: cores)")
    ap.add_argument("--out", default=None, help="write the JSON report here")
    return ap


def _run(a: argparse.Namespace) -> None:
    r = check_early_stop(a.episodes, a.seed, a.workers)
    if a.out:
        write_result(a.out, json.dumps(r, indent=1) + "\n")
    print(
        f"{r['episodes']} episodes: {r['disagreements']} where stopping early changed the "
        f"reward; {r['goals']} goals; mean end {r['mean_early_end']:.1f} s (stopped) vs "
        f"{r['mean_full_end']:.1f} s (full); {r['wall_seconds']:.0f} s wall"
    )


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m studies.early_stop``: the paired episodes and their disagreements."""
    return run_study(build_parser(), _run, argv)


if __name__ == "__main__":
    raise SystemExit(main())
