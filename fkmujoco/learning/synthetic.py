"""A synthetic true-reward map whose best plan changes with the ball position.

Used by the tests and as the built-in map of ``fkmujoco learn`` when no
``--truth`` is given, so the learners can be exercised without the simulator.
Each plan is good in its own region of the forward-left quadrant (a Gaussian
bump of success probability on a low floor), so a learner that ignores the
position (UCB1, Beta Thompson sampling, the best fixed plan) keeps a regret
that a contextual learner can remove. The bump heights differ, so the best
fixed plan is well defined.
"""

from __future__ import annotations

import numpy as np

from fkmujoco.geometry import forward_left_grid
from fkmujoco.learning.reward_map import RewardMap

# (centre x, centre y, peak rbar) of each plan's good region; the study grid
# spans x 0.5..4 m, y 0.5..2.5 m (32 legal points at 0.5 m).
_BUMPS = (
    (3.0, 2.3, 0.60),
    (1.0, 0.7, 0.45),
    (2.9, 0.6, 0.60),
    (1.2, 2.3, 0.50),
    (2.2, 1.5, 0.55),
    (3.9, 2.4, 0.50),
)
FLOOR = 0.05
WIDTH = 0.7  # m, standard deviation of a bump: about the GP's length scale


def synthetic_rbar(spots: np.ndarray, n_plans: int = 6) -> np.ndarray:
    """rbar (M, n_plans) of the synthetic map at any spots (mirrored for y < 0)."""
    if not 1 <= n_plans <= len(_BUMPS):
        raise ValueError(f"n_plans must be 1..{len(_BUMPS)}, got {n_plans}")
    s = np.asarray(spots, dtype=float).reshape(-1, 2)
    s = np.column_stack([s[:, 0], np.abs(s[:, 1])])
    out = np.empty((len(s), n_plans))
    for j, (cx, cy, peak) in enumerate(_BUMPS[:n_plans]):
        d2 = (s[:, 0] - cx) ** 2 + (s[:, 1] - cy) ** 2
        out[:, j] = FLOOR + (peak - FLOOR) * np.exp(-d2 / (2 * WIDTH**2))
    return out


def synthetic_map(n_plans: int = 6, step: float = 0.5) -> RewardMap:
    """The synthetic map on the legal forward-left grid (32 points at 0.5 m)."""
    pts = forward_left_grid(step=step)
    plans = tuple(f"fk{j + 1}" for j in range(n_plans))
    return RewardMap(pts, plans, synthetic_rbar(pts, n_plans), source=f"synthetic-{n_plans}")
