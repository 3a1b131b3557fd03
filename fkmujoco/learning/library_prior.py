"""GP-UCB whose prior mean is learned from a library of known opponents' maps.

A team in a tournament has measured the reward maps of the opponents it has met.
Against a new opponent it does not know which (if any) of them this one resembles,
so the GP prior mean is a mixture of the library's maps,

    r0(s, a) = sum_k w_k rbar_k(s, a),    w_k ∝ pi_k prod_i p_k(r_i | s_i, a_i),

with the weights the posterior over "the opponent plays like map k" given every
reward seen so far (Bernoulli likelihood of each 0/1 reward under map k). The GP of
each plan then models the residual between the rewards and that mixture, exactly as
the project's GP-UCB models the residual from its constant prior (:class:`GPBank`),
so where the opponent differs from every known map the data still win, at the speed
the kernel allows. With a single map and no data it is GP-UCB with that map as prior.

Two choices, both from the maps' own precision, not from any regret:

* ``floor``: each map's rbar is clipped to [floor, 1 - floor] in the likelihood. The
  library maps are estimates (about 96 kicks per spot and plan in runs/paper), whose
  binomial standard error is up to 0.05, so a map value of 0 means "below about
  0.05", and a single goal must not rule a map out for ever.
* the kernel, noise and beta are the project's GP-UCB defaults (docs/learning.md), so
  that the prior mean is the only difference from the baseline. The GPs are scikit-learn's,
  fitted as :class:`~fkmujoco.learning.gp_bank.GPBank` fits them (fixed kernel, the noise as
  ``alpha``, spots folded to y >= 0), but on several targets at once (see ``_fit``): the
  posterior is that of a GPBank whose prior mean is the current mixture (tested).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from sklearn.gaussian_process import GaussianProcessRegressor

from fkmujoco.constants import FIELD_2015, RULES, FieldGeometry, Rules
from fkmujoco.errors import UserError
from fkmujoco.learning.gp_bank import (
    DEFAULT_AMPLITUDE,
    DEFAULT_LENGTH_SCALE,
    DEFAULT_NOISE,
    default_kernel,
    fold,
)
from fkmujoco.learning.policies import DEFAULT_BETA, Policy, argmax_tie
from fkmujoco.learning.reward_map import RewardMap

DEFAULT_FLOOR = 0.05
"""Likelihood clip of a library map's rbar: the maps' binomial standard error (see above)."""
RULES_OF_CHOICE = ("greedy", "thompson")
"""How a learner over a posterior of maps picks a plan (:class:`PosteriorMapLearner`)."""


class MapPosterior:
    """The posterior over K hypotheses "the opponent's map is map k", from 0/1 rewards.

    w_k ∝ pi_k prod_i p_k,i^r_i (1 - p_k,i)^(1 - r_i), with p_k,i hypothesis k's rbar of
    the plan played at kick i clipped to [floor, 1 - floor]. One place for the
    likelihood that :class:`LibraryPriorGPUCB`, :class:`BayesMapLearner` and
    :class:`~fkmujoco.learning.ideal.IdealLearner` share."""

    def __init__(self, prior_weights: np.ndarray, floor: float) -> None:
        pw = np.asarray(prior_weights, dtype=float)
        self.floor = floor
        self._log_prior = np.log(pw / pw.sum())
        self.log_likelihood_ = np.zeros(len(pw))
        self.weights_ = np.exp(self._log_prior)

    def update(self, rbar: np.ndarray, reward: int) -> None:
        """Weigh in one reward; ``rbar`` (K,) is each hypothesis' rbar of the plan played."""
        p = np.clip(rbar, self.floor, 1.0 - self.floor)
        with np.errstate(divide="ignore"):  # floor 0: a hypothesis the reward rules out
            self.log_likelihood_ = self.log_likelihood_ + np.log(p if reward else 1.0 - p)
        post = self._log_prior + self.log_likelihood_
        w = np.exp(post - post.max())
        self.weights_ = w / w.sum()


class LibraryPriorGPUCB(Policy):
    """GP-UCB (Eq. 1) over a GP bank whose prior mean is the posterior-weighted mixture
    of ``library`` maps. scikit-learn's conventions: parameters in ``__init__`` and
    :meth:`get_params`; learned state in trailing-underscore attributes
    (``log_likelihood_``, ``weights_``, ``history_``)."""

    name = "gp-ucb-library"

    def __init__(
        self,
        plans: Sequence[str],
        library: Sequence[RewardMap],
        *,
        prior_weights: Sequence[float] | None = None,
        beta: float = DEFAULT_BETA,
        length_scale: float = DEFAULT_LENGTH_SCALE,
        amplitude: float = DEFAULT_AMPLITUDE,
        noise: float = DEFAULT_NOISE,
        floor: float = DEFAULT_FLOOR,
        field: FieldGeometry = FIELD_2015,
        rules: Rules = RULES,
    ) -> None:
        super().__init__(plans, field, rules)
        self.library = tuple(library)
        self.prior_weights = None if prior_weights is None else tuple(prior_weights)
        self.beta = beta
        self.length_scale = length_scale
        self.amplitude = amplitude
        self.noise = noise
        self.floor = floor
        self._validate()
        # the library's columns in this policy's plan order, looked up once
        self._cols = [[m.plan_index(p) for p in self.plans] for m in self.library]
        k = len(self.library)
        pw = np.full(k, 1.0 / k) if self.prior_weights is None else np.array(self.prior_weights)
        self.posterior_ = MapPosterior(pw, self.floor)
        self.history_: list[tuple[np.ndarray, int, int]] = []
        self._kernel = default_kernel(self.length_scale, self.amplitude)
        self._gps: list[GaussianProcessRegressor | None] = [None] * len(self.plans)

    def _validate(self) -> None:
        if not self.library:
            raise UserError("the library of known maps is empty")
        for m in self.library:
            missing = [p for p in self.plans if p not in m.plans]
            if missing:
                raise UserError(f"library map {m.source} has no plan {', '.join(missing)}")
        if self.prior_weights is not None:
            w = self.prior_weights
            if len(w) != len(self.library) or not all(math.isfinite(x) and x > 0 for x in w):
                raise UserError(
                    f"prior weights {list(w)!r} must be {len(self.library)} numbers > 0"
                )
        if not (math.isfinite(self.beta) and self.beta >= 0):
            raise UserError(f"beta {self.beta!r} must be a number >= 0")
        if not 0 < self.floor < 0.5:
            raise UserError(f"likelihood floor {self.floor!r} must be in (0, 0.5)")

    def get_params(self, deep: bool = True) -> dict:
        """The constructor's parameters (scikit-learn's estimator API)."""
        return {
            "plans": self.plans,
            "library": self.library,
            "prior_weights": self.prior_weights,
            "beta": self.beta,
            "length_scale": self.length_scale,
            "amplitude": self.amplitude,
            "noise": self.noise,
            "floor": self.floor,
            "field": self.field,
            "rules": self.rules,
        }

    # ------------------------------------------------------------ the mixture
    def library_rbar(self, spot: np.ndarray) -> np.ndarray:
        """(K, P) rbar of every library map at one spot, in this policy's plan order."""
        return library_rbar(self.library, self._cols, spot)

    def prior_mean(self, spots: np.ndarray) -> np.ndarray:
        """(M, P) mixture prior mean at ``spots`` with the current weights."""
        s = fold(spots)
        per_map = np.array(
            [m.rbar_many(s)[:, c] for m, c in zip(self.library, self._cols, strict=True)]
        )
        return np.tensordot(self.weights_, per_map, axes=1)

    @property
    def weights_(self) -> np.ndarray:
        """The posterior weight of each library map."""
        return self.posterior_.weights_

    @property
    def log_likelihood_(self) -> np.ndarray:
        return self.posterior_.log_likelihood_

    def _update(self, spot: np.ndarray, j: int, reward: int) -> None:
        self.posterior_.update(self.library_rbar(spot)[:, j], reward)
        self.history_.append((spot.copy(), j, reward))
        self._gps[j] = None  # this plan's data changed; the other plans' fits stay valid

    def _fit(self, j: int) -> GaussianProcessRegressor:
        """Plan j's GP on the targets [r, rbar_1(X), ..., rbar_K(X)] at once.

        The posterior mean with prior m = sum_k w_k rbar_k is linear in the weights,
        mu(x) = m(x) + k(x, X) A (r - m(X)) = k(x, X) A r + sum_k w_k (rbar_k(x) -
        k(x, X) A rbar_k(X)), A = (K + noise I)^-1: one multi-output fit per new kick of
        the plan serves every later weighting, where refitting the residual would need
        a fit of every plan at every kick. sigma does not depend on the targets."""
        X = np.array([s for s, jj, _ in self.history_ if jj == j]).reshape(-1, 2)
        X = fold(X)
        r = np.array([rr for _, jj, rr in self.history_ if jj == j], dtype=float)
        per_map = np.array(
            [m.rbar_many(X)[:, c[j]] for m, c in zip(self.library, self._cols, strict=True)]
        )
        gp = GaussianProcessRegressor(
            kernel=self._kernel, alpha=self.noise, optimizer=None, normalize_y=False,
            copy_X_train=False,
        ).fit(X, np.column_stack([r, per_map.T]))  # fmt: skip
        self._gps[j] = gp
        return gp

    def predict(self, spot: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Posterior mean and standard deviation of rbar for every plan at one spot."""
        s = fold(spot)
        lib = self.library_rbar(spot)  # (K, P)
        mu = self.weights_ @ lib
        sd = np.full(len(self.plans), math.sqrt(float(self._kernel.diag(s)[0])))
        for j in range(len(self.plans)):
            if not any(jj == j for _, jj, _ in self.history_):
                continue
            gp = self._gps[j] if self._gps[j] is not None else self._fit(j)
            m, sj = gp.predict(s, return_std=True)
            m = np.asarray(m).reshape(-1)  # [k A r, k A rbar_1(X), ...]
            mu[j] = m[0] + self.weights_ @ (lib[:, j] - m[1:])
            sd[j] = float(np.asarray(sj).reshape(-1)[0])
        return mu, sd

    def _select(self, spot: np.ndarray, rng: np.random.Generator) -> int:
        mu, sd = self.predict(spot)
        return argmax_tie(mu + self.beta * sd, rng)


class PosteriorMapLearner(Policy):
    """A learner that knows the opponent's map is one of K hypotheses, keeps the
    posterior over them (:class:`MapPosterior`) and plays, at each kick, either the plan
    of highest posterior-mean rbar (``rule = "greedy"``) or the best plan of one
    hypothesis drawn from the posterior (``"thompson"``). No GP, no exploration bonus.
    A subclass says what the hypotheses' rbar is at a spot (:meth:`hypotheses`)."""

    rule: str
    posterior_: MapPosterior

    def _start(self, k: int, floor: float, rule: str) -> None:
        if rule not in RULES_OF_CHOICE:
            raise UserError(f"rule {rule!r} must be one of {', '.join(RULES_OF_CHOICE)}")
        if not 0 <= floor < 0.5:
            raise UserError(f"likelihood floor {floor!r} must be in [0, 0.5)")
        self.posterior_ = MapPosterior(np.full(k, 1.0 / k), floor)

    def hypotheses(self, spot: np.ndarray) -> np.ndarray:
        """(K, P) rbar of every plan under every hypothesis at one spot."""
        raise NotImplementedError

    @property
    def weights_(self) -> np.ndarray:
        return self.posterior_.weights_

    def posterior_mean(self, spot: np.ndarray) -> np.ndarray:
        """(P,) posterior expected rbar of every plan at one spot."""
        return self.posterior_.weights_ @ self.hypotheses(spot)

    def _update(self, spot: np.ndarray, j: int, reward: int) -> None:
        self.posterior_.update(self.hypotheses(spot)[:, j], reward)

    def _select(self, spot: np.ndarray, rng: np.random.Generator) -> int:
        if self.rule == "thompson":
            w = self.posterior_.weights_
            k = int(rng.choice(len(w), p=w))
            return argmax_tie(self.hypotheses(spot)[k], rng)
        return argmax_tie(self.posterior_mean(spot), rng)


class BayesMapLearner(PosteriorMapLearner):
    """The Bayes learner over known maps: told that the opponent's map is one of
    ``library``, it keeps the posterior over them (the same Bernoulli likelihood and
    floor as :class:`LibraryPriorGPUCB`) and plays the plan of best posterior-mean rbar.
    With the truth in the library this is what knowing the opponents can give at most
    (less only by the few kicks it takes to tell them apart). It knows which plan is
    which in every map; :class:`~fkmujoco.learning.ideal.IdealLearner` does not.
    """

    name = "bayes-maps"

    def __init__(
        self,
        plans: Sequence[str],
        library: Sequence[RewardMap],
        *,
        floor: float = DEFAULT_FLOOR,
        rule: str = "greedy",
        field: FieldGeometry = FIELD_2015,
        rules: Rules = RULES,
    ) -> None:
        super().__init__(plans, field, rules)
        self.library = tuple(library)
        self.floor = floor
        self.rule = rule
        if not self.library:
            raise UserError("the library of known maps is empty")
        for m in self.library:
            missing = [p for p in self.plans if p not in m.plans]
            if missing:
                raise UserError(f"library map {m.source} has no plan {', '.join(missing)}")
        self._start(len(self.library), floor, rule)
        self._cols = [[m.plan_index(p) for p in self.plans] for m in self.library]

    def get_params(self, deep: bool = True) -> dict:
        return {
            "plans": self.plans, "library": self.library, "floor": self.floor,
            "rule": self.rule, "field": self.field, "rules": self.rules,
        }  # fmt: skip

    def hypotheses(self, spot: np.ndarray) -> np.ndarray:
        return library_rbar(self.library, self._cols, spot)


def library_rbar(
    library: Sequence[RewardMap], cols: Sequence[Sequence[int]], spot: np.ndarray
) -> np.ndarray:
    """(K, P) rbar of every library map at one spot (folded to y >= 0), each map's
    columns ``cols[k]`` in the learner's plan order."""
    s = fold(spot)[0]
    return np.array([m.rbar(s)[c] for m, c in zip(library, cols, strict=True)])
