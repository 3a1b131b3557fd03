"""The paper's bank of Gaussian processes: one regressor per plan over the ball spot.

scikit-learn's ``GaussianProcessRegressor`` has no prior-mean argument, so each
GP is fitted to the residual ``r - r0(s)`` and ``r0(s)`` is added back to its
mean: far from any data the estimate falls back to the prior, as in the paper.
Rewards are 0/1 draws from Bernoulli(rbar), so the observation noise is large
and known in size (variance rbar (1 - rbar) <= 0.25); it enters as ``alpha``,
which keeps ``sigma`` the uncertainty of rbar itself rather than of one kick.

Spots with y < 0 are mirrored to y > 0 before they reach a GP: plans are
mirrored about the x axis when the ball is in the right half, so the two
halves share their data.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable, Mapping, Sequence

import numpy as np
from sklearn.exceptions import ConvergenceWarning
from sklearn.gaussian_process import GaussianProcessRegressor
from sklearn.gaussian_process.kernels import RBF, ConstantKernel, Kernel, WhiteKernel

from fkmujoco.constants import FIELD_2015, LEARNER, RULES, FieldGeometry, Rules
from fkmujoco.errors import UserError
from fkmujoco.geometry import free_kick_spot_problem
from fkmujoco.learning.reward_map import RewardMap

PriorFn = Callable[[np.ndarray], np.ndarray]
Prior = float | PriorFn | RewardMap | Mapping[str, float | PriorFn]

DEFAULT_LENGTH_SCALE = LEARNER.length_scale
DEFAULT_AMPLITUDE = LEARNER.amplitude
DEFAULT_NOISE = LEARNER.noise
DEFAULT_PRIOR_MEAN = LEARNER.prior_mean
"""The learner's defaults, written once in :data:`fkmujoco.constants.LEARNER`."""


def check_reward(reward: object) -> int:
    """The reward as 0 or 1, or a UserError naming it (the paper's r is binary)."""
    if isinstance(reward, bool | int | float | np.integer | np.floating | np.bool_) and reward in (
        0,
        1,
    ):
        return int(reward)
    raise UserError(f"reward {reward!r} is not 0 or 1")


def check_spot(spot: Sequence[float] | np.ndarray, field: FieldGeometry, rules: Rules):
    """The spot as a float (2,) array, or a UserError naming it."""
    problem = free_kick_spot_problem(spot, field, rules)
    if problem:
        raise UserError(problem)
    return np.array([float(spot[0]), float(spot[1])])


def check_spots(spots: np.ndarray, field: FieldGeometry, rules: Rules) -> np.ndarray:
    arr = np.asarray(spots, dtype=float)
    flat = arr.reshape(-1, 2)
    for s in flat:
        check_spot(s, field, rules)
    return flat


def fold(spots: np.ndarray) -> np.ndarray:
    """Mirror y < 0 onto y > 0 (the paper's symmetry), shape (M, 2)."""
    s = np.array(spots, dtype=float).reshape(-1, 2)
    s[:, 1] = np.abs(s[:, 1])
    return s


def prior_functions(prior: Prior, plans: Sequence[str]) -> list[PriorFn]:
    """One vectorised r0(s) per plan from a constant, a callable, a map or a dict."""
    if isinstance(prior, RewardMap):
        missing = [p for p in plans if p not in prior.plans]
        if missing:
            raise UserError(f"prior map {prior.source} has no plan {', '.join(missing)}")
        cols = [prior.plans.index(p) for p in plans]
        return [lambda s, j=j: prior.rbar_many(s)[:, j] for j in cols]
    if isinstance(prior, Mapping):
        unknown = [k for k in prior if k not in plans]
        if unknown:
            raise UserError(f"prior mean for unknown plan {', '.join(map(str, unknown))}")
        return [_one_prior(prior.get(p, DEFAULT_PRIOR_MEAN)) for p in plans]
    fn = _one_prior(prior)
    return [fn for _ in plans]


def _one_prior(prior: float | PriorFn) -> PriorFn:
    if callable(prior):
        return lambda s: np.asarray(prior(s), dtype=float).reshape(len(s))
    try:
        c = float(prior)
    except (TypeError, ValueError):
        raise UserError(f"prior mean {prior!r} is not a number, a callable or a map") from None
    if not np.isfinite(c):
        raise UserError(f"prior mean {prior!r} is not finite")
    return lambda s: np.full(len(s), c)


MIN_LENGTH_SCALE = 1e-3
"""m: a shorter length scale has no meaning over ball positions (the ball is 43 mm wide)
and makes the RBF's distances overflow into NaN predictions (a 1e-320 m one did)."""


def default_kernel(
    length_scale: float = DEFAULT_LENGTH_SCALE,
    amplitude: float = DEFAULT_AMPLITUDE,
    noise: float | None = None,
) -> Kernel:
    """amplitude^2 * RBF(length_scale) [+ WhiteKernel(noise) when it is to be fitted]."""
    if not MIN_LENGTH_SCALE <= length_scale < math.inf:
        raise UserError(f"length scale {length_scale!r} must be finite and >= {MIN_LENGTH_SCALE} m")
    if not amplitude > 0:
        raise UserError(f"amplitude {amplitude!r} must be > 0")
    try:
        variance = float(amplitude) ** 2
    except OverflowError:
        variance = math.inf
    if not 0 < variance < math.inf:  # the kernel's variance: a huge or tiny amplitude
        raise UserError(f"amplitude {amplitude!r} must square to a finite positive variance")
    k = ConstantKernel(variance, (1e-3, 1.0)) * RBF(length_scale, (0.2, 5.0))
    if noise is not None:
        k = k + WhiteKernel(noise, (1e-3, 0.5))
    return k


class GPBank:
    """One ``GaussianProcessRegressor`` per plan; ``update`` then ``predict``.

    Hyperparameters are fixed by default (``optimizer=None``): with a few
    dozen binary rewards the marginal likelihood is flat and its optimum
    jumps around, and a fixed kernel keeps a decision at about a millisecond.
    ``fit_hyperparameters=True`` turns L-BFGS fitting on (noise then becomes a
    fitted ``WhiteKernel`` whose level is removed from the predicted sigma).
    A GP is refitted lazily, on the first ``predict`` after its plan got data.
    """

    def __init__(
        self,
        plans: Sequence[str],
        *,
        length_scale: float = DEFAULT_LENGTH_SCALE,
        amplitude: float = DEFAULT_AMPLITUDE,
        noise: float = DEFAULT_NOISE,
        prior_mean: Prior = DEFAULT_PRIOR_MEAN,
        kernel: Kernel | None = None,
        fit_hyperparameters: bool = False,
        mirror: bool = True,
        field: FieldGeometry = FIELD_2015,
        rules: Rules = RULES,
    ) -> None:
        self.plans = tuple(plans)
        if not self.plans:
            raise UserError("no plans to learn over")
        if len(set(self.plans)) != len(self.plans):
            raise UserError(f"duplicate plan ids in {', '.join(self.plans)}")
        if not noise > 0:
            raise UserError(f"noise {noise!r} must be > 0 (rewards are noisy 0/1 draws)")
        self.noise = float(noise)
        self.fit_hyperparameters = bool(fit_hyperparameters)
        if kernel is None:
            kernel = default_kernel(
                length_scale, amplitude, noise if self.fit_hyperparameters else None
            )
        self.kernel = kernel
        self.mirror = mirror
        self.field, self.rules = field, rules
        self._priors = prior_functions(prior_mean, self.plans)
        self._index = {p: j for j, p in enumerate(self.plans)}
        self._X: list[list[np.ndarray]] = [[] for _ in self.plans]
        self._r: list[list[int]] = [[] for _ in self.plans]
        self._gps: list[GaussianProcessRegressor | None] = [None] * len(self.plans)
        self._dirty = [False] * len(self.plans)

    # ---------------------------------------------------------------- data
    def plan_index(self, plan: str) -> int:
        try:
            return self._index[plan]
        except (KeyError, TypeError):
            raise UserError(f"unknown plan {plan!r} (known: {', '.join(self.plans)})") from None

    def _fold(self, spots: np.ndarray) -> np.ndarray:
        return fold(spots) if self.mirror else np.asarray(spots, dtype=float).reshape(-1, 2)

    def update(self, spot: Sequence[float] | np.ndarray, plan: str, reward: object) -> None:
        """Add one free kick (s, a, r) to the GP of plan a (Algorithm 1, play_end)."""
        s = check_spot(spot, self.field, self.rules)
        j = self.plan_index(plan)
        r = check_reward(reward)
        self._X[j].append(self._fold(s)[0])
        self._r[j].append(r)
        self._dirty[j] = True

    def n_observations(self, plan: str | None = None) -> int:
        if plan is None:
            return sum(len(r) for r in self._r)
        return len(self._r[self.plan_index(plan)])

    def observations(self, plan: str) -> tuple[np.ndarray, np.ndarray]:
        """The (folded) spots and rewards seen for a plan."""
        j = self.plan_index(plan)
        return np.array(self._X[j]).reshape(-1, 2), np.array(self._r[j], dtype=float)

    def _fit(self, j: int) -> None:
        X = np.array(self._X[j])
        y = np.array(self._r[j], dtype=float) - self._priors[j](X)
        gp = GaussianProcessRegressor(
            kernel=self.kernel,
            alpha=1e-8 if self.fit_hyperparameters else self.noise,
            optimizer="fmin_l_bfgs_b" if self.fit_hyperparameters else None,
            normalize_y=False,
            copy_X_train=False,
        )
        with warnings.catch_warnings():
            # with a few 0/1 rewards the likelihood optimum often sits on a bound:
            # expected, and the bounds keep the kernel sane
            warnings.simplefilter("ignore", ConvergenceWarning)
            gp.fit(X, y)
        self._gps[j] = gp
        self._dirty[j] = False

    # ---------------------------------------------------------------- queries
    def predict(self, spots: Sequence[float] | np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Posterior mean and standard deviation of rbar for every plan.

        One spot (2,) gives two (P,) arrays; spots (M, 2) give two (M, P).
        """
        arr = np.asarray(spots, dtype=float)
        single = arr.ndim == 1
        X = self._fold(check_spots(arr, self.field, self.rules))
        mu = np.empty((len(X), len(self.plans)))
        sd = np.empty_like(mu)
        for j in range(len(self.plans)):
            mu[:, j], sd[:, j] = self._predict_plan(j, X)
        return (mu[0], sd[0]) if single else (mu, sd)

    def _predict_plan(self, j: int, X: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        if self._dirty[j]:
            self._fit(j)
        gp = self._gps[j]
        prior = self._priors[j](X)
        if gp is None:
            return prior, np.sqrt(self.kernel.diag(X))
        m, s = gp.predict(X, return_std=True)
        if self.fit_hyperparameters:
            s = np.sqrt(np.maximum(s**2 - _white_level(gp.kernel_), 0.0))
        return prior + m, s


def _white_level(kernel: Kernel) -> float:
    """The fitted WhiteKernel noise level inside a sum kernel (0 if none)."""
    if isinstance(kernel, WhiteKernel):
        return float(kernel.noise_level)
    total = 0.0
    for name in ("k1", "k2"):
        sub = getattr(kernel, name, None)
        if sub is not None and type(kernel).__name__ == "Sum":
            total += _white_level(sub)
    return total
