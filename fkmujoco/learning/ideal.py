"""The ideal learner: it knows the true map exactly, except which plan is which.

What a learner could at best get out of a map in the first kicks, when what it has to
learn is only the labelling: the hypotheses are the P! assignments of the map's P
columns (rbar as a function of the spot) to the P plans, the prior is uniform over
them, and the posterior given the 0/1 rewards seen at their spots is the Bernoulli
likelihood of :class:`~fkmujoco.learning.library_prior.MapPosterior` (the library
learners' own, not a second copy), with the true map's rbar at the spot, interpolated as
the surrogate source interpolates it. For six plans that is 720 hypotheses, a (720, 6)
table per kick.

It is the bound beside the controls (docs/reports/reproduction.md): a map whose plans differ
enough for learning to pay lets this learner's regret fall to about 0 within a few
kicks; a map where it stays high leaves nothing for any learner that does not already
know the labels.

The choice rule, and which is "ideal":

* ``greedy`` (the default, the bound quoted): the plan of highest posterior expected
  rbar at the kick's spot. It minimises the expected regret of every kick given the
  rewards seen so far (the regret of Eq. 2 is linear in the chosen plan's rbar, so the
  posterior mean decides it), which is what the criterion's window averages. It is not
  a proof that no learner does better in the window: a learner that explores early
  could in principle buy information for later kicks; the exact Bayes-optimal plan for
  a horizon (a POMDP over 720 states and 32 spots) is not computed.
* ``thompson``: the best plan of one labelling drawn from the posterior, reported as a
  check of that caveat (it explores more; where it ends below greedy in the window,
  exploration pays on that map).

The likelihood floor is 1e-9, not the library's 0.05: the map is known exactly, so a
reward it calls impossible rules a labelling out (for ever, in effect: it costs about
21 nats); the floor only keeps every weight finite when rewards do not come from the
map itself (simulated kicks, where the map is an estimate).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence

import numpy as np

from fkmujoco.constants import FieldGeometry, Rules
from fkmujoco.errors import UserError
from fkmujoco.learning.library_prior import PosteriorMapLearner
from fkmujoco.learning.reward_map import RewardMap

DEFAULT_IDEAL_FLOOR = 1e-9
"""Likelihood clip of the true map's rbar (see the module docstring)."""
MAX_PLANS = 8
"""8! = 40 320 labellings; 9 plans would be 362 880 (a 2.9 M-entry table per kick)."""


def labellings(n: int) -> np.ndarray:
    """(n!, n) every permutation of the columns 0..n-1, in lexicographic order."""
    return np.array(list(itertools.permutations(range(n))), dtype=np.intp).reshape(-1, n)


class IdealLearner(PosteriorMapLearner):
    """Bayes over the labellings of the true map (see the module docstring): hypothesis
    k says plan j plays like the map's column ``perm_k[j]``. Needs the true map
    (``truth``, as ``best-fixed`` and ``oracle`` do)."""

    name = "ideal"

    def __init__(
        self,
        plans: Sequence[str],
        field: FieldGeometry,
        rules: Rules,
        truth: RewardMap,
        rule: str = "greedy",
        floor: float = DEFAULT_IDEAL_FLOOR,
    ) -> None:
        super().__init__(plans, field, rules)
        if len(self.plans) > MAX_PLANS:
            raise UserError(
                f"the ideal learner enumerates every labelling of the plans: {len(self.plans)} "
                f"plans are {math.factorial(len(self.plans))}, more than {MAX_PLANS} plans allow"
            )
        self.truth = truth
        self.rule = rule
        self.floor = floor
        self._cols = [truth.plan_index(p) for p in self.plans]
        self.labellings_ = labellings(len(self.plans))
        self._start(len(self.labellings_), floor, rule)
        self._spot: tuple[float, float] | None = None
        self._table = np.empty((0, len(self.plans)))

    def hypotheses(self, spot: np.ndarray) -> np.ndarray:
        """(P!, P): row k is the true map's rbar at ``spot`` under labelling k."""
        key = (float(spot[0]), float(spot[1]))
        if key != self._spot:  # select and update ask for the same spot one after the other
            r = self.truth.rbar(spot)[self._cols]
            self._table = r[self.labellings_]
            self._spot = key
        return self._table

    def most_likely_labelling(self) -> tuple[dict[str, str], float]:
        """The labelling of highest posterior weight, as plan -> the true map's plan it
        plays like (the identity when the learner has found the map), and its weight."""
        k = int(np.argmax(self.weights_))
        perm = self.labellings_[k]
        like = {p: self.truth.plans[self._cols[perm[j]]] for j, p in enumerate(self.plans)}
        return like, float(self.weights_[k])
