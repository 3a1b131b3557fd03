"""The learner registry: defaults read from each policy's __init__ (one place), policies
built from the run's settings by parameter name, get_params as scikit-learn's, a user's
learner registered from a script."""

from __future__ import annotations

import inspect
import json
import subprocess
import sys

import numpy as np
import pytest

from fkmujoco.errors import UserError
from fkmujoco.learning import policies as P
from fkmujoco.learning.policies import GPSettings, Policy, PolicyConfig, make_policy
from fkmujoco.learning.registry import POLICIES, PolicyEntry, beta_help, describe_policy
from fkmujoco.learning.synthetic import synthetic_map

TRUTH = synthetic_map()


def test_defaults_are_the_classes_own():
    for name in POLICIES:
        spec = POLICIES[name]
        sig = inspect.signature(spec.load())
        for param, default in spec.defaults().items():
            assert sig.parameters[param].default == default
    assert POLICIES["gp-ucb"].beta_for(None) == P.DEFAULT_BETA
    assert POLICIES["gpc-ucb"].beta_for(None) == P.DEFAULT_GPC_BETA
    assert POLICIES["linucb"].beta_for(None) == P.DEFAULT_LINUCB_ALPHA
    assert POLICIES["gp-ucb"].beta_for(0.3) == 0.3
    assert POLICIES["ucb1"].beta_for(0.3) is None
    assert [n for n in POLICIES if POLICIES[n].needs_truth] == ["best-fixed", "oracle", "ideal"]
    assert "linucb: alpha, 1.0" in beta_help() and "gp-ucb: 1.0" in beta_help()


@pytest.mark.parametrize("name", list(POLICIES))
def test_get_params_returns_what_was_built(name):
    gp = GPSettings(length_scale=0.7, noise=0.2)
    cfg = PolicyConfig(beta=0.4, gp=gp, epsilon=0.25, delta=0.05, rho=0.3, n_spots=9)
    pol = make_policy(name, TRUTH.plans, cfg, truth=TRUTH)
    params = pol.get_params()
    spec = POLICIES[name]
    assert set(params) >= {p.name for p in spec.parameters()}
    expected = {"gp": gp, "epsilon": 0.25, "delta": 0.05, "rho": 0.3, "n_spots": 9}
    for key, value in expected.items():
        if key in params:
            assert params[key] == value, key
    if spec.beta:
        assert params[spec.beta] == 0.4
    if "gp" in params:
        assert params["gp__length_scale"] == 0.7 and params["gp__noise"] == 0.2
    json.dumps(describe_policy(pol))  # the run description is JSON


def test_make_policy_checks_its_input():
    with pytest.raises(UserError, match="unknown policy 'nope'"):
        make_policy("nope", TRUTH.plans)
    with pytest.raises(UserError, match="needs the true reward map"):
        make_policy("oracle", TRUTH.plans)
    with pytest.raises(UserError, match="beta -1"):
        make_policy("gp-ucb", TRUTH.plans, PolicyConfig(beta=-1.0))


class Sticky(Policy):
    """Always the plan it was told to prefer (by index)."""

    name = "sticky"

    def __init__(self, plans, field, rules, beta: float = 2.0, prefer: int = 1, gp=None):
        super().__init__(plans, field, rules)
        self.beta, self.prefer, self.gp = beta, prefer, gp

    def _update(self, spot, j, reward):
        pass

    def _select(self, spot, rng):
        return self.prefer


def test_a_users_policy_is_built_from_the_settings_it_names():
    spec = POLICIES.register("sticky", Sticky, description="always one plan")
    try:
        assert "sticky" in POLICIES and spec.beta == "beta" and spec.help == "always one plan"
        assert isinstance(spec, PolicyEntry) and POLICIES["sticky"] is spec
        assert POLICIES["sticky"].defaults() == {"beta": 2.0, "prefer": 1, "gp": None}
        default = make_policy("sticky", TRUTH.plans)
        assert default.get_params(deep=False) == {"beta": 2.0, "prefer": 1, "gp": GPSettings()}
        pol = make_policy("sticky", TRUTH.plans, PolicyConfig(beta=0.5))
        assert pol.beta == 0.5 and pol.select((2.0, 1.0), np.random.default_rng(0)) == "fk2"
        assert describe_policy(pol)["params"]["beta"] == 0.5
        with pytest.raises(UserError, match="already registered"):
            POLICIES.register("sticky", Sticky)
    finally:
        POLICIES.unregister("sticky")
    assert "sticky" not in POLICIES


def test_the_registry_loads_no_learner():
    code = (
        "import sys; from fkmujoco.learning.registry import POLICIES; list(POLICIES); "
        "print(sorted(m for m in ('sklearn', 'numba', 'fkmujoco.learning.policies') "
        "if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"
