"""Plan-selection policies behind one interface: ``select(spot, rng)`` and ``update``.

``gp-ucb`` is the paper's learner (Eq. 1 over the GP bank); the rest are the
baselines a reviewer asks for. Every policy validates its input the same way
(legal spot, known plan, 0/1 reward) and breaks ties with the generator it is
given, so a run is a pure function of its seed.

The non-GP baselines (UCB1, Beta-Bernoulli Thompson sampling, LinUCB) are
written here rather than taken from mabwiser or contextualbandits: each is a
dozen lines; mabwiser pulls in pandas and seaborn and draws from one generator
it seeds itself at construction, so it cannot take the per-kick generator the
loop hands out (which makes runs resumable and gives every policy the same
random numbers); contextualbandits needs pandas and a Cython build. See
``docs/learning.md``.
"""

from __future__ import annotations

import inspect
import math
from abc import ABC, abstractmethod
from collections.abc import Sequence
from dataclasses import dataclass, field, fields
from typing import Any, ClassVar

import numpy as np
from sklearn.gaussian_process import GaussianProcessClassifier, GaussianProcessRegressor
from sklearn.gaussian_process.kernels import RBF, ConstantKernel, Kernel

from fkmujoco.constants import FIELD_2015, LEARNER, RULES, FieldGeometry, Rules
from fkmujoco.errors import UserError
from fkmujoco.learning.gp_bank import (
    DEFAULT_AMPLITUDE,
    DEFAULT_LENGTH_SCALE,
    DEFAULT_NOISE,
    DEFAULT_PRIOR_MEAN,
    GPBank,
    Prior,
    check_reward,
    check_spot,
    fold,
    prior_functions,
)
from fkmujoco.learning.registry import POLICIES
from fkmujoco.learning.reward_map import RewardMap

DEFAULT_BETA = 1.0
"""Exploration weight of Eq. 1 for gp-ucb (see docs/learning.md for the sweep). Each
policy's ``__init__`` takes its defaults from here (constants.LEARNER), and the
registry and the run description read them from the signature."""
DEFAULT_EPSILON = LEARNER.epsilon
DEFAULT_DELTA = LEARNER.delta
DEFAULT_PLAN_CORRELATION = LEARNER.plan_correlation
DEFAULT_LINUCB_ALPHA = 1.0
DEFAULT_GPC_BETA = 1.0


def argmax_tie(values: np.ndarray, rng: np.random.Generator) -> int:
    """Index of the maximum, ties (to 1e-12) broken uniformly by ``rng``."""
    v = np.asarray(values, dtype=float)
    best = np.flatnonzero(v >= v.max() - 1e-12)
    return int(best[0]) if len(best) == 1 else int(rng.choice(best))


@dataclass(frozen=True)
class GPSettings:
    """GP prior shared by the GP-based policies (CLI: --length-scale, --noise, ...)."""

    length_scale: float = DEFAULT_LENGTH_SCALE
    amplitude: float = DEFAULT_AMPLITUDE
    noise: float = DEFAULT_NOISE
    prior_mean: Prior = DEFAULT_PRIOR_MEAN
    fit_hyperparameters: bool = False
    kernel: Kernel | None = None

    def get_params(self, deep: bool = True) -> dict[str, Any]:
        """The settings by name, as scikit-learn's estimators give theirs."""
        return {f.name: getattr(self, f.name) for f in fields(self)}

    def bank(self, plans: Sequence[str], field: FieldGeometry, rules: Rules) -> GPBank:
        return GPBank(
            plans,
            length_scale=self.length_scale,
            amplitude=self.amplitude,
            noise=self.noise,
            prior_mean=self.prior_mean,
            kernel=self.kernel,
            fit_hyperparameters=self.fit_hyperparameters,
            field=field,
            rules=rules,
        )


class Policy(ABC):
    """Chooses a plan for a spot; learns from (spot, plan, reward).

    scikit-learn's estimator convention: every parameter is an ``__init__`` argument
    (after the problem: ``plans``, ``field``, ``rules``) stored under its own name, so
    that :meth:`get_params` can list them and the registry can build a policy from the
    command line's settings by name (:mod:`fkmujoco.learning.registry`); learned state
    is everything else.
    """

    name = "?"
    _PROBLEM: ClassVar[tuple[str, ...]] = ("self", "plans", "field", "rules")

    def __init__(self, plans: Sequence[str], field: FieldGeometry, rules: Rules) -> None:
        self.plans = tuple(plans)
        if not self.plans:
            raise UserError("no plans to choose from")
        self.field, self.rules = field, rules
        self._index = {p: j for j, p in enumerate(self.plans)}
        self.t = 0  # number of updates seen

    @classmethod
    def _get_param_names(cls) -> list[str]:
        """The ``__init__`` parameters after the problem (plans, field, rules)."""
        sig = inspect.signature(cls.__init__)
        return [
            p.name
            for p in sig.parameters.values()
            if p.name not in cls._PROBLEM and p.kind not in (p.VAR_POSITIONAL, p.VAR_KEYWORD)
        ]

    def get_params(self, deep: bool = True) -> dict[str, Any]:
        """The policy's parameters by name (``deep``: also ``gp__length_scale`` etc. of
        the parameters that have their own), as scikit-learn's ``get_params``."""
        out: dict[str, Any] = {}
        for name in self._get_param_names():
            value = getattr(self, name)
            out[name] = value
            if deep and hasattr(value, "get_params") and not isinstance(value, type):
                out.update((f"{name}__{k}", v) for k, v in value.get_params().items())
        return out

    def plan_index(self, plan: str) -> int:
        try:
            return self._index[plan]
        except (KeyError, TypeError):
            raise UserError(f"unknown plan {plan!r} (known: {', '.join(self.plans)})") from None

    def select(self, spot: Sequence[float] | np.ndarray, rng: np.random.Generator) -> str:
        s = check_spot(spot, self.field, self.rules)
        return self.plans[self._select(s, rng)]

    def update(self, spot: Sequence[float] | np.ndarray, plan: str, reward: object) -> None:
        s = check_spot(spot, self.field, self.rules)
        j = self.plan_index(plan)
        self._update(s, j, check_reward(reward))
        self.t += 1

    @abstractmethod
    def _select(self, spot: np.ndarray, rng: np.random.Generator) -> int: ...

    @abstractmethod
    def _update(self, spot: np.ndarray, j: int, reward: int) -> None: ...


# ---------------------------------------------------------------- GP bank family
class _BankPolicy(Policy):
    def __init__(self, plans, field, rules, gp: GPSettings) -> None:
        super().__init__(plans, field, rules)
        self.gp = gp
        self.bank = gp.bank(self.plans, field, rules)

    def _update(self, spot: np.ndarray, j: int, reward: int) -> None:
        self.bank.update(spot, self.plans[j], reward)


class GPUCB(_BankPolicy):
    """The paper: a = argmax mu(s, a) + beta sigma(s, a) (Eq. 1), fixed beta."""

    name = "gp-ucb"

    def __init__(self, plans, field, rules, gp: GPSettings, beta: float = DEFAULT_BETA) -> None:
        super().__init__(plans, field, rules, gp)
        self.beta = beta

    def current_beta(self) -> float:
        return self.beta

    def _select(self, spot, rng):
        mu, sd = self.bank.predict(spot)
        return argmax_tie(mu + self.current_beta() * sd, rng)


class GPUCBSchedule(GPUCB):
    """GP-UCB with Srinivas et al.'s beta_t (Theorem 1, finite D), times ``beta``.

    sqrt(beta_t) = sqrt(2 ln(|D| t^2 pi^2 / (6 delta))), t = 1, 2, ...; the
    paper's Eq. 1 multiplies sigma by beta, so the schedule's beta is that
    square root. |D| is the number of candidate spots.
    """

    name = "gp-ucb-schedule"

    def __init__(self, plans, field, rules, gp, beta=1.0, n_spots=32, delta=DEFAULT_DELTA):
        super().__init__(plans, field, rules, gp, beta)
        if not 0 < delta < 1:
            raise UserError(f"delta {delta!r} must be in (0, 1)")
        self.n_spots, self.delta = max(int(n_spots), 1), delta

    def current_beta(self) -> float:
        t = self.t + 1
        return self.beta * math.sqrt(
            2 * math.log(self.n_spots * t**2 * math.pi**2 / (6 * self.delta))
        )


class GPThompson(_BankPolicy):
    """GP Thompson sampling: one draw of rbar(s, a) per plan from its posterior.

    The GPs are independent and the decision needs rbar at one spot only, so
    independent normal draws from the marginals are exact posterior samples.
    """

    name = "gp-ts"

    def _select(self, spot, rng):
        mu, sd = self.bank.predict(spot)
        return argmax_tie(mu + sd * rng.standard_normal(len(mu)), rng)


class EpsGreedy(_BankPolicy):
    """Best posterior mean, except a uniformly random plan with probability epsilon."""

    name = "eps-greedy"

    def __init__(self, plans, field, rules, gp, epsilon: float = DEFAULT_EPSILON) -> None:
        super().__init__(plans, field, rules, gp)
        if not 0 <= epsilon <= 1:
            raise UserError(f"epsilon {epsilon!r} must be in [0, 1]")
        self.epsilon = epsilon

    def _select(self, spot, rng):
        if self.epsilon > 0 and rng.random() < self.epsilon:
            return int(rng.integers(len(self.plans)))
        mu, _ = self.bank.predict(spot)
        return argmax_tie(mu, rng)


class Greedy(EpsGreedy):
    name = "greedy"

    def __init__(self, plans, field, rules, gp) -> None:
        super().__init__(plans, field, rules, gp, epsilon=0.0)


# ---------------------------------------------------------------- other GP models
class CGPUCB(Policy):
    """One GP over (spot, plan) sharing data across plans (Krause & Ong's CGP-UCB).

    k((s, a), (s', a')) = k_s(s, s') (1 if a = a' else rho), built as one
    anisotropic RBF over [x, y, one-hot(a)]: two different one-hot vectors are
    sqrt(2) apart, so their length scale 1/sqrt(-ln rho) gives exactly rho.
    """

    name = "cgp-ucb"

    def __init__(
        self, plans, field, rules, gp: GPSettings, beta=DEFAULT_BETA, rho=DEFAULT_PLAN_CORRELATION
    ):
        super().__init__(plans, field, rules)
        if not 0 < rho < 1:
            raise UserError(f"plan correlation {rho!r} must be in (0, 1)")
        self.gp, self.rho = gp, rho
        self.beta, self.noise = beta, gp.noise
        lp = 1.0 / math.sqrt(-math.log(rho))
        ls = [gp.length_scale, gp.length_scale] + [lp] * len(self.plans)
        self.kernel = ConstantKernel(gp.amplitude**2) * RBF(ls)
        self._priors = prior_functions(gp.prior_mean, self.plans)
        self._rows: list[np.ndarray] = []
        self._res: list[float] = []
        self._gp: GaussianProcessRegressor | None = None
        self._eye = np.eye(len(self.plans))

    def _features(self, spot: np.ndarray) -> np.ndarray:
        s = fold(spot)
        return np.hstack([np.repeat(s, len(self.plans), axis=0), self._eye])

    def _update(self, spot, j, reward):
        s = fold(spot)
        self._rows.append(np.concatenate([s[0], self._eye[j]]))
        self._res.append(reward - float(self._priors[j](s)[0]))
        self._gp = None

    def _select(self, spot, rng):
        X = self._features(spot)
        s = fold(spot)
        prior = np.array([float(f(s)[0]) for f in self._priors])
        if not self._rows:
            mu, sd = prior, np.sqrt(self.kernel.diag(X))
        else:
            if self._gp is None:
                self._gp = GaussianProcessRegressor(
                    self.kernel, alpha=self.noise, optimizer=None, copy_X_train=False
                ).fit(np.array(self._rows), np.array(self._res))
            m, sd = self._gp.predict(X, return_std=True)
            mu = prior + m
        return argmax_tie(mu + self.beta * sd, rng)


class GPCUCB(Policy):
    """GaussianProcessClassifier per plan (Bernoulli likelihood, Laplace), UCB on the latent f.

    scikit-learn refuses to fit before both a goal and a miss are seen, so two
    anchor points (one of each class) sit 1 km off the field: the RBF between
    them and any spot underflows to exactly 0, the Laplace problem splits into
    independent blocks, and the posterior on the field is unchanged. The
    latent prior mean is 0 (rbar = 0.5): sklearn's GPC has no prior mean, so
    ``--prior-mean`` does not apply here.
    """

    name = "gpc-ucb"
    _ANCHORS = np.array([[1000.0, 0.0], [-1000.0, 0.0]])

    def __init__(self, plans, field, rules, gp: GPSettings, beta=DEFAULT_GPC_BETA):
        super().__init__(plans, field, rules)
        self.gp, self.beta = gp, beta
        self.kernel = ConstantKernel(1.0) * RBF(gp.length_scale)
        self._X: list[list[np.ndarray]] = [[] for _ in self.plans]
        self._y: list[list[int]] = [[] for _ in self.plans]
        self._gpc: list[GaussianProcessClassifier | None] = [None] * len(self.plans)

    def _update(self, spot, j, reward):
        self._X[j].append(fold(spot)[0])
        self._y[j].append(reward)
        self._gpc[j] = None

    def _latent(self, j: int, s: np.ndarray) -> tuple[float, float]:
        if not self._y[j]:
            return 0.0, float(np.sqrt(self.kernel.diag(s)[0]))
        if self._gpc[j] is None:
            X = np.vstack([self._ANCHORS, np.array(self._X[j])])
            y = np.concatenate([[1, 0], self._y[j]])
            self._gpc[j] = GaussianProcessClassifier(self.kernel, optimizer=None).fit(X, y)
        m, v = self._gpc[j].latent_mean_and_variance(s)
        return float(m[0]), float(np.sqrt(max(v[0], 0.0)))

    def _select(self, spot, rng):
        s = fold(spot)
        ucb = [m + self.beta * sd for m, sd in (self._latent(j, s) for j in range(len(self.plans)))]
        return argmax_tie(np.array(ucb), rng)


# ---------------------------------------------------------------- position-blind
class UCB1(Policy):
    """Auer et al.'s UCB1, ignoring the spot: each plan once, then mean + sqrt(2 ln t / n)."""

    name = "ucb1"

    def __init__(self, plans, field, rules) -> None:
        super().__init__(plans, field, rules)
        self.n = np.zeros(len(self.plans))
        self.wins = np.zeros(len(self.plans))

    def _update(self, spot, j, reward):
        self.n[j] += 1
        self.wins[j] += reward

    def _select(self, spot, rng):
        if (self.n == 0).any():
            return argmax_tie((self.n == 0).astype(float), rng)
        t = self.n.sum()
        return argmax_tie(self.wins / self.n + np.sqrt(2 * math.log(t) / self.n), rng)


class BetaThompson(UCB1):
    """Beta(1, 1)-Bernoulli Thompson sampling, ignoring the spot."""

    name = "ts"

    def _select(self, spot, rng):
        return argmax_tie(rng.beta(1 + self.wins, 1 + self.n - self.wins), rng)


class LinUCB(Policy):
    """Disjoint LinUCB (Li et al. 2010) on Gaussian RBF features of the spot.

    Features: a bias and RBFs of width ``width`` centred on a 1 m grid over
    the attacking half (x 0..4, |y| 0..3), so a linear model can represent a
    plan that is good in one region only. ``alpha`` is the exploration weight.
    """

    name = "linucb"

    def __init__(self, plans, field, rules, alpha=DEFAULT_LINUCB_ALPHA, width=1.0, ridge=1.0):
        super().__init__(plans, field, rules)
        self.alpha, self.width, self.ridge = alpha, width, ridge
        gx, gy = np.meshgrid(np.arange(0.0, 4.01, 1.0), np.arange(0.0, 3.01, 1.0))
        self.centres = np.column_stack([gx.ravel(), gy.ravel()])
        d = len(self.centres) + 1
        self.A_inv = np.array([np.eye(d) / ridge for _ in self.plans])
        self.b = np.zeros((len(self.plans), d))

    def features(self, spot: np.ndarray) -> np.ndarray:
        s = fold(spot)[0]
        d2 = ((self.centres - s) ** 2).sum(axis=1)
        return np.concatenate([[1.0], np.exp(-d2 / (2 * self.width**2))])

    def _update(self, spot, j, reward):
        x = self.features(spot)
        Ax = self.A_inv[j] @ x
        self.A_inv[j] -= np.outer(Ax, Ax) / (1.0 + x @ Ax)  # Sherman-Morrison
        self.b[j] += reward * x

    def _select(self, spot, rng):
        x = self.features(spot)
        theta = np.einsum("pij,pj->pi", self.A_inv, self.b)
        var = np.einsum("i,pij,j->p", x, self.A_inv, x)
        return argmax_tie(theta @ x + self.alpha * np.sqrt(np.maximum(var, 0.0)), rng)


class Random(Policy):
    name = "random"

    def _update(self, spot, j, reward):
        pass

    def _select(self, spot, rng):
        return int(rng.integers(len(self.plans)))


# ---------------------------------------------------------------- need the true map
class BestFixed(Random):
    """Always the plan with the best rbar averaged over the true map's spots.

    What a team without position-dependent learning could at best achieve.
    """

    name = "best-fixed"

    def __init__(self, plans, field, rules, truth: RewardMap) -> None:
        super().__init__(plans, field, rules)
        self.truth = truth
        means = truth.values[:, [truth.plan_index(p) for p in self.plans]].mean(axis=0)
        self.choice = int(np.argmax(means))

    def _select(self, spot, rng):
        return self.choice


class Oracle(Random):
    """argmax_a rbar(s, a) from the true map: zero regret, a sanity check."""

    name = "oracle"

    def __init__(self, plans, field, rules, truth: RewardMap) -> None:
        super().__init__(plans, field, rules)
        self.truth = truth
        self.cols = [truth.plan_index(p) for p in self.plans]

    def _select(self, spot, rng):
        return argmax_tie(self.truth.rbar(spot)[self.cols], rng)


# ---------------------------------------------------------------- settings
@dataclass(frozen=True)
class PolicyConfig:
    """Everything a policy may need; each policy takes what applies to it."""

    beta: float | None = None
    gp: GPSettings = field(default_factory=GPSettings)
    epsilon: float = DEFAULT_EPSILON
    delta: float = DEFAULT_DELTA
    rho: float = DEFAULT_PLAN_CORRELATION
    n_spots: int = 32


# ---------------------------------------------------------------- building by name
def make_policy(
    name: str,
    plans: Sequence[str],
    config: PolicyConfig | None = None,
    truth: RewardMap | None = None,
    field: FieldGeometry = FIELD_2015,
    rules: Rules = RULES,
) -> Policy:
    """A fresh learner by its name in :data:`~fkmujoco.learning.registry.POLICIES`,
    given what of ``config`` (and ``truth``) its ``__init__`` asks for by name; a
    UserError names a bad name or value."""
    entry = POLICIES[name]
    c = config or PolicyConfig()
    if c.beta is not None and not (math.isfinite(c.beta) and c.beta >= 0):
        raise UserError(f"beta {c.beta!r} must be a number >= 0")
    if entry.needs_truth and truth is None:
        raise UserError(f"policy {name!r} needs the true reward map (--truth)")
    kwargs: dict[str, Any] = {}
    for p in entry.parameters():
        if p.name == entry.beta:
            if c.beta is not None:
                kwargs[p.name] = c.beta
        elif p.name == "truth":
            kwargs[p.name] = truth
        elif p.name != "beta" and hasattr(c, p.name):
            kwargs[p.name] = getattr(c, p.name)
    return POLICIES.build(entry.name, plans, field, rules, **kwargs)
