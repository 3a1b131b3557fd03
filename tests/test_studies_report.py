"""The reproduction report's study code: the criterion window's statistics
(studies/window.py) and the positive-control family's maps (studies/positive_family.py)
are what their docstrings and docs/reports/reproduction.md's design say."""

from __future__ import annotations

import numpy as np
import pytest

from studies.positive_family import FAMILIES, LEADS, MEAN, N_PLANS, family_map
from studies.window import difference, resamples, spot_corrected, window


def _runs(first: float, late: float, runs: int = 200, seed: int = 0) -> np.ndarray:
    """(runs, 20) regret: Bernoulli draws of 0.5 scaled so kicks 1-3 and 16-20 have the
    given means in expectation."""
    rng = np.random.default_rng(seed)
    reg = np.zeros((runs, 20))
    reg[:, 0:3] = first * 2 * (rng.random((runs, 3)) < 0.5)
    reg[:, 15:20] = late * 2 * (rng.random((runs, 5)) < 0.5)
    return reg


def test_window_is_the_ratio_of_the_two_means_with_a_paired_interval():
    reg = _runs(0.3, 0.12)
    w = window(reg)
    assert w["kicks1_3"] == pytest.approx(reg[:, 0:3].mean(), abs=1e-4)
    assert w["kicks16_20"] == pytest.approx(reg[:, 15:20].mean(), abs=1e-4)
    assert w["ratio"] == pytest.approx(reg[:, 15:20].mean() / reg[:, 0:3].mean(), abs=1e-4)
    lo, hi = w["ratio_ci95"]
    assert lo < w["ratio"] < hi and 0.3 < lo and hi < 0.5
    assert w["halves"] and w["halves_decided"]
    assert not w["near_zero"] and w["near_zero_decided"]


def test_a_ratio_at_the_threshold_is_undecided():
    w = window(_runs(0.3, 0.15, runs=60))
    assert not w["halves_decided"] and w["ratio_ci95"][0] < 0.5 < w["ratio_ci95"][1]


def test_window_needs_twenty_kicks():
    with pytest.raises(ValueError, match="needs 20"):
        window(np.zeros((5, 16)))


def test_differences_are_paired_and_the_spot_correction_divides_random_out():
    a, b = _runs(0.3, 0.12, seed=1), _runs(0.3, 0.2, seed=2)
    idx = resamples(len(a))
    assert difference(a, a, idx) == {"difference": 0.0, "ci95": [0.0, 0.0], "half_width": 0.0}
    d = difference(a, b, idx)
    assert d["difference"] == pytest.approx(a[:, 15:20].mean() - b[:, 15:20].mean(), abs=1e-4)
    same = spot_corrected(b, b, idx)
    assert same["corrected_ratio"] == 1.0 and same["drop"] == 0.0
    c = spot_corrected(a, b, idx)
    ra = a[:, 15:20].mean() / a[:, 0:3].mean()
    rb = b[:, 15:20].mean() / b[:, 0:3].mean()
    assert c["corrected_ratio"] == pytest.approx(ra / rb, abs=1e-4)


@pytest.mark.parametrize("family", FAMILIES)
@pytest.mark.parametrize("n_plans", N_PLANS)
@pytest.mark.parametrize("lead", LEADS)
def test_family_maps_lead_by_exactly_c_everywhere(family, n_plans, lead):
    m = family_map(family, n_plans, lead)
    v = np.sort(m.values, axis=1)
    np.testing.assert_allclose(v[:, -1] - v[:, -2], lead)
    np.testing.assert_allclose(m.values.mean(axis=1), MEAN)
    assert len(m.points) == 32 and 0.0 <= m.values.min() and m.values.max() <= 1.0
    best = m.values.argmax(axis=1)
    if family == "one":
        assert (best == 0).all()
    else:
        assert sorted(np.bincount(best, minlength=n_plans)[:2]) == [15, 17]
