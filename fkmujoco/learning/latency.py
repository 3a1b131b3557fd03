"""Decision latency of gp-ucb: how long a robot waits for a plan at a free kick.

The paper's learner must decide within a frame or two of the referee's
command. Measured here with 6 plans and 200 past kicks (the paper's scale of
a tournament): ``decide`` is update (kick n-1's reward) + refit of that plan's
GP + UCB over all plans at the new spot; ``predict`` is the UCB step alone.
Run ``python -m fkmujoco.learning.latency``; the ``bench`` command calls
:func:`measure_decision_latency`.
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np
from threadpoolctl import threadpool_limits

from fkmujoco.geometry import forward_left_grid
from fkmujoco.learning.policies import GPSettings, PolicyConfig, make_policy
from fkmujoco.values import argument, whole


def measure_decision_latency(
    n_plans: int = 6,
    n_past: int = 200,
    repeats: int = 200,
    policy: str = "gp-ucb",
    seed: int = 0,
    fit_hyperparameters: bool = False,
) -> dict:
    """Median and 95th-percentile milliseconds per decision, single BLAS thread."""
    rng = np.random.default_rng(seed)
    spots = forward_left_grid()
    plans = [f"fk{j + 1}" for j in range(n_plans)]
    with threadpool_limits(1):
        gp = GPSettings(fit_hyperparameters=fit_hyperparameters)
        pol = make_policy(policy, plans, PolicyConfig(gp=gp))
        for _ in range(n_past):
            s = spots[rng.integers(len(spots))]
            pol.update(s, plans[rng.integers(n_plans)], int(rng.random() < 0.3))
        pol.select(spots[0], rng)  # fit every GP once
        decide, predict = [], []
        for _ in range(repeats):
            s = spots[rng.integers(len(spots))]
            plan = plans[rng.integers(n_plans)]
            t0 = time.perf_counter()
            pol.update(s, plan, int(rng.random() < 0.3))
            pol.select(spots[rng.integers(len(spots))], rng)
            t1 = time.perf_counter()
            pol.select(spots[rng.integers(len(spots))], rng)
            t2 = time.perf_counter()
            decide.append(t1 - t0)
            predict.append(t2 - t1)
    ms = 1e3
    return {
        "policy": policy,
        "fit_hyperparameters": fit_hyperparameters,
        "n_plans": n_plans,
        "n_past": n_past,
        "n_past_end": n_past + repeats,
        "repeats": repeats,
        "decide_median_ms": float(np.median(decide) * ms),
        "decide_p95_ms": float(np.percentile(decide, 95) * ms),
        "predict_median_ms": float(np.median(predict) * ms),
        "predict_p95_ms": float(np.percentile(predict, 95) * ms),
    }


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m fkmujoco.learning.latency", description=__doc__)
    count = argument(whole, at_least=1)
    p.add_argument("--plans", type=count, default=6)
    p.add_argument("--past", type=argument(whole, at_least=0), default=200)
    p.add_argument("--repeats", type=count, default=200)
    p.add_argument("--policy", default="gp-ucb")
    p.add_argument("--fit-hyperparameters", action="store_true")
    p.add_argument("--json", action="store_true")
    a = p.parse_args(argv)
    r = measure_decision_latency(
        a.plans, a.past, a.repeats, a.policy, fit_hyperparameters=a.fit_hyperparameters
    )
    if a.json:
        print(json.dumps(r, indent=2))
        return 0
    print(
        f"{r['policy']}: {r['n_plans']} plans, {r['n_past']} past kicks, {r['repeats']} decisions"
    )
    print(
        f"  update + refit + decide: median {r['decide_median_ms']:.2f} ms, "
        f"p95 {r['decide_p95_ms']:.2f} ms"
    )
    print(
        f"  decide only (predict):   median {r['predict_median_ms']:.2f} ms, "
        f"p95 {r['predict_p95_ms']:.2f} ms"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
