"""Learners by name: what ``--policy`` accepts, and how each is built and described.

``POLICIES`` is a :class:`fkmujoco.registry.Registry` of :class:`PolicyEntry`: a name,
a builder (a :class:`~fkmujoco.learning.policies.Policy` subclass, or any callable
taking ``(plans, field, rules, **parameters)``, or its ``"module:Class"`` path), and as
the entry's metadata a help line, the library it rests on, and which of its parameters
the command line's ``--beta`` sets. Its defaults are not written here: they are its
``__init__``'s (read with :mod:`inspect`), the one place, so the registry, the help
and the run description agree. The built-ins are registered below; a user registers
their own from a script::

    POLICIES.register("my-ucb", MyUCB, description="UCB with my prior", library="numpy")

and then :func:`fkmujoco.learning.policies.make_policy` ("my-ucb", plans) builds it,
taking from the :class:`~fkmujoco.learning.policies.PolicyConfig` every setting its
``__init__`` names (``gp``, ``epsilon``, ``delta``, ``rho``, ``n_spots``, ``truth``,
and ``--beta`` for the parameter it names). This module imports no learner until one
is built.
"""

from __future__ import annotations

import inspect
import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from fkmujoco.registry import Entry, Registry

if TYPE_CHECKING:
    from fkmujoco.learning.policies import Policy

_PROBLEM = ("self", "plans", "field", "rules")


@dataclass(frozen=True)
class PolicyEntry(Entry["Policy"]):
    """One registered learner: :class:`~fkmujoco.registry.Entry` with its metadata.

    ``description`` is its help line (also :attr:`help`); ``beta`` names the parameter
    that ``--beta`` sets ("" if none; None at registration: "beta" if the builder has
    one); ``uses_beta`` says in words what it is for the help.
    """

    library: str = ""
    beta: str | None = None
    uses_beta: str = ""

    def __post_init__(self) -> None:
        beta = self.beta
        if beta is None:
            has = not self.lazy and any(p.name == "beta" for p in self.parameters())
            beta = "beta" if has else ""
        object.__setattr__(self, "beta", beta)
        if beta and not self.uses_beta:
            object.__setattr__(self, "uses_beta", beta)

    @property
    def help(self) -> str:
        return self.description

    def parameters(self) -> list[inspect.Parameter]:
        """The builder's parameters after the problem (plans, field, rules)."""
        sig = inspect.signature(self.load())
        return [
            p
            for p in sig.parameters.values()
            if p.name not in _PROBLEM and p.kind not in (p.VAR_POSITIONAL, p.VAR_KEYWORD)
        ]

    def defaults(self) -> dict[str, Any]:
        """Parameter -> default, from the builder's signature (required ones left out)."""
        return {p.name: p.default for p in self.parameters() if p.default is not p.empty}

    @property
    def needs_truth(self) -> bool:
        """Whether it must be given the true reward map (a ``truth`` without default)."""
        return any(p.name == "truth" and p.default is p.empty for p in self.parameters())

    def beta_for(self, beta: float | None) -> float | None:
        """The value its ``--beta`` parameter takes for the command line's ``beta``
        (None: its default), or None if it has no such parameter."""
        if not self.beta:
            return None
        return self.defaults().get(self.beta) if beta is None else beta


POLICIES: Registry[Policy] = Registry(
    "policy", methods=("select", "update"), entry_type=PolicyEntry
)
"""Every learner by name; what it builds has ``select`` and ``update``."""


def beta_help() -> str:
    """What ``--beta`` sets for each learner that has it, with its default
    ("gp-ucb: 1.0; gp-ucb-schedule: scale of beta_t, 1.0; ...")."""
    parts = []
    for entry in POLICIES.values():
        if entry.beta:
            what = "" if entry.uses_beta == entry.beta == "beta" else f"{entry.uses_beta}, "
            parts.append(f"{entry.name}: {what}{entry.beta_for(None)}")
    return "; ".join(parts)


def describe_policy(policy: Policy) -> dict[str, Any]:
    """The learner's name and parameters as JSON values (for a run's description):
    nested settings as objects, a reward map by its source, other objects by ``str``."""
    return {"policy": policy.name, "params": _jsonable(policy.get_params(deep=False))}


def _jsonable(value: Any) -> Any:
    if value is None or isinstance(value, (bool, int, str)):
        return value
    if isinstance(value, float):
        return value if math.isfinite(value) else str(value)
    if hasattr(value, "item") and getattr(value, "ndim", None) == 0:
        return _jsonable(value.item())
    if hasattr(value, "get_params") and not isinstance(value, type):
        return {k: _jsonable(v) for k, v in value.get_params().items()}
    if isinstance(value, Mapping):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_jsonable(v) for v in value]
    if isinstance(getattr(value, "source", None), str):
        return value.source
    return str(value)


# ----------------------------------------------------------------------
# the built-ins (their classes live in fkmujoco.learning.policies)
# ----------------------------------------------------------------------
_P = "fkmujoco.learning.policies:"
for _name, _cls, _help, _library, _beta, _uses in (
    ("gp-ucb", "GPUCB", "the paper: GP bank + UCB, fixed beta (Eq. 1)", "scikit-learn GPR",
     "beta", "beta"),
    ("gp-ts", "GPThompson", "GP bank + Thompson sampling", "scikit-learn GPR", "", ""),
    ("gp-ucb-schedule", "GPUCBSchedule", "GP bank + UCB with Srinivas beta_t",
     "scikit-learn GPR", "beta", "scale of beta_t"),
    ("cgp-ucb", "CGPUCB", "one GP over (spot, plan), UCB", "scikit-learn GPR", "beta", "beta"),
    ("gpc-ucb", "GPCUCB", "GP classifier per plan, UCB on the latent f", "scikit-learn GPC",
     "beta", "beta"),
    ("ucb1", "UCB1", "UCB1, ignores the spot", "numpy (own code)", "", ""),
    ("ts", "BetaThompson", "Beta-Bernoulli Thompson sampling, ignores the spot",
     "numpy (own code)", "", ""),
    ("linucb", "LinUCB", "disjoint LinUCB on RBF features", "numpy (own code)", "alpha",
     "alpha"),
    ("eps-greedy", "EpsGreedy", "GP bank mean, random plan with prob. epsilon",
     "scikit-learn GPR", "", ""),
    ("greedy", "Greedy", "GP bank mean, no exploration", "scikit-learn GPR", "", ""),
    ("random", "Random", "uniformly random plan", "numpy", "", ""),
    ("best-fixed", "BestFixed", "best single plan of the true map", "numpy", "", ""),
    ("oracle", "Oracle", "best plan at each spot from the true map", "numpy", "", ""),
):  # fmt: skip
    POLICIES.register(
        _name, _P + _cls, description=_help, library=_library, beta=_beta, uses_beta=_uses
    )
POLICIES.register(
    "ideal",
    "fkmujoco.learning.ideal:IdealLearner",
    description="the true map known up to the plans' labels (a bound, not a player)",
    library="numpy (own code)",
)
