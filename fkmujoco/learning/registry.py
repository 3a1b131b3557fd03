"""Learners by name: what ``--policy`` accepts, and how each is built and described.

A learner is registered as a name, a builder (a :class:`~fkmujoco.learning.policies.Policy`
subclass, or any callable taking ``(plans, field, rules, **parameters)``), a help line,
the library it rests on, and which of its parameters the command line's ``--beta`` sets.
Its defaults are not written here: they are its ``__init__``'s (read with
:mod:`inspect`), the one place, so the registry, the help and the run description
agree. The built-ins are registered below; a user registers their own from a script::

    register_policy("my-ucb", MyUCB, help="UCB with my prior", library="numpy")

and then ``make_policy("my-ucb", plans)`` builds it, taking from the
:class:`~fkmujoco.learning.policies.PolicyConfig` every setting its ``__init__`` names
(``gp``, ``epsilon``, ``delta``, ``rho``, ``n_spots``, ``truth``, and ``--beta`` for the
parameter it names). This module imports no learner until one is built.
"""

from __future__ import annotations

import dataclasses
import importlib
import inspect
import math
import re
from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from fkmujoco.constants import FIELD_2015, RULES, FieldGeometry, Rules
from fkmujoco.errors import UserError

if TYPE_CHECKING:
    from fkmujoco.learning.policies import Policy, PolicyConfig
    from fkmujoco.learning.reward_map import RewardMap

_PROBLEM = ("self", "plans", "field", "rules")
_NAME = re.compile(r"[a-z0-9][a-z0-9_.-]*\Z")


@dataclass(frozen=True)
class PolicySpec:
    """One registered learner.

    ``builder`` is the policy class (or callable), or for the built-ins its import path
    ("module:Class"), loaded when first needed; ``beta`` names the parameter that
    ``--beta`` sets ("" if none); ``uses_beta`` says in words what it is for the help.
    """

    name: str
    builder: Callable[..., Policy] | str
    help: str
    library: str = ""
    beta: str = ""
    uses_beta: str = ""

    def load(self) -> Callable[..., Policy]:
        """The builder itself (importing a built-in's module)."""
        if isinstance(self.builder, str):
            module, _, attr = self.builder.partition(":")
            return getattr(importlib.import_module(module), attr)
        return self.builder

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


_SPECS: dict[str, PolicySpec] = {}


def register_policy(
    name: str,
    builder: Callable[..., Policy] | str,
    *,
    help: str = "",
    library: str = "",
    beta: str | None = None,
    uses_beta: str = "",
    replace: bool = False,
) -> PolicySpec:
    """Register ``builder`` as the learner ``name`` (lower case, digits, '.', '-', '_').

    ``beta`` is the parameter that ``--beta`` sets; by default "beta" if the builder
    has one. A taken name is refused unless ``replace``.
    """
    if not isinstance(name, str) or not _NAME.match(name):
        raise UserError(f"policy name {name!r} must be lower case letters, digits, '.', '-', '_'")
    if not (callable(builder) or isinstance(builder, str)):
        raise UserError(f"policy builder {builder!r} for {name!r} is not callable")
    if name in _SPECS and not replace:
        raise UserError(f"policy {name!r} is already registered (pass replace=True)")
    spec = PolicySpec(name, builder, help, library, "" if beta is None else beta, uses_beta)
    if beta is None and not isinstance(builder, str):
        has_beta = any(p.name == "beta" for p in spec.parameters())
        spec = dataclasses.replace(spec, beta="beta" if has_beta else "")
    if spec.beta and not spec.uses_beta:
        spec = dataclasses.replace(spec, uses_beta=spec.beta)
    _SPECS[name] = spec
    return spec


def unregister_policy(name: str) -> None:
    """Forget the learner called ``name`` (a script cleaning up after itself)."""
    del _SPECS[policy_spec(name).name]


def policy_spec(name: object) -> PolicySpec:
    """The registered learner ``name``, or a UserError naming it and the known ones."""
    spec = _SPECS.get(name) if isinstance(name, str) else None
    if spec is None:
        raise UserError(f"unknown policy {name!r} (known: {', '.join(_SPECS)})")
    return spec


def policy_names() -> tuple[str, ...]:
    """The registered names, built-ins first, then in the order they were registered."""
    return tuple(_SPECS)


def beta_help() -> str:
    """What ``--beta`` sets for each learner that has it, with its default
    ("gp-ucb: 1.0; gp-ucb-schedule: scale of beta_t, 1.0; ...")."""
    parts = []
    for spec in _SPECS.values():
        if spec.beta:
            what = "" if spec.uses_beta == spec.beta == "beta" else f"{spec.uses_beta}, "
            parts.append(f"{spec.name}: {what}{spec.beta_for(None)}")
    return "; ".join(parts)


def make_policy(
    name: str,
    plans: Sequence[str],
    config: PolicyConfig | None = None,
    truth: RewardMap | None = None,
    field: FieldGeometry = FIELD_2015,
    rules: Rules = RULES,
) -> Policy:
    """A fresh learner by name, given what of ``config`` (and ``truth``) its ``__init__``
    asks for by name; a UserError names a bad name or value."""
    from fkmujoco.learning.policies import PolicyConfig

    spec = policy_spec(name)
    c = config or PolicyConfig()
    if c.beta is not None and not (math.isfinite(c.beta) and c.beta >= 0):
        raise UserError(f"beta {c.beta!r} must be a number >= 0")
    if spec.needs_truth and truth is None:
        raise UserError(f"policy {name!r} needs the true reward map (--truth)")
    kwargs: dict[str, Any] = {}
    for p in spec.parameters():
        if p.name == spec.beta:
            if c.beta is not None:
                kwargs[p.name] = c.beta
        elif p.name == "truth":
            kwargs[p.name] = truth
        elif p.name != "beta" and hasattr(c, p.name):
            kwargs[p.name] = getattr(c, p.name)
    return spec.load()(plans, field, rules, **kwargs)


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


class _Specs(Mapping[str, PolicySpec]):
    """The registry as a live, read-only mapping name -> :class:`PolicySpec`
    (``POLICIES``: ``name in POLICIES``, ``", ".join(POLICIES)``)."""

    def __getitem__(self, name: str) -> PolicySpec:
        return _SPECS[name]

    def __iter__(self) -> Iterator[str]:
        return iter(tuple(_SPECS))

    def __len__(self) -> int:
        return len(_SPECS)

    def __repr__(self) -> str:
        return f"POLICIES{policy_names()!r}"


POLICIES: Mapping[str, PolicySpec] = _Specs()
"""Every registered learner by name, as the registry holds them now."""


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
    register_policy(_name, _P + _cls, help=_help, library=_library, beta=_beta, uses_beta=_uses)
register_policy("ideal", "fkmujoco.learning.ideal:IdealLearner", help="map known up to labels")
