"""Reward-map CSV: round trip, lookup rule, and one-line errors naming the bad value."""

from pathlib import Path

import numpy as np
import pytest

from fkmujoco.errors import UserError
from fkmujoco.learning.reward_map import RewardMap, load_reward_map
from fkmujoco.learning.synthetic import synthetic_map


def write(tmp_path: Path, text: str) -> Path:
    p = tmp_path / "map.csv"
    p.write_text(text)
    return p


def test_round_trip(tmp_path):
    m = synthetic_map()
    m.to_csv(tmp_path / "m.csv")
    back = load_reward_map(tmp_path / "m.csv")
    assert back.plans == m.plans
    np.testing.assert_allclose(back.points, m.points)
    np.testing.assert_allclose(back.values, m.values, atol=1e-6)


def test_extra_columns_and_any_order_allowed(tmp_path):
    p = write(tmp_path, "plan,reward,x,y,n\nfk1,0.2,1,1,10\nfk2,0.4,1,1,10\n")
    m = load_reward_map(p)
    assert m.plans == ("fk1", "fk2")
    np.testing.assert_allclose(m.rbar((1, 1)), [0.2, 0.4])


def test_lookup_mirrors_and_interpolates():
    m = synthetic_map()
    p = m.points[3]
    np.testing.assert_allclose(m.rbar((p[0], -p[1])), m.values[3])
    # midway between two grid points: linear interpolation of their values
    a, b = np.array([1.0, 1.0]), np.array([1.5, 1.0])
    ia = int(np.flatnonzero((m.points == a).all(1))[0])
    ib = int(np.flatnonzero((m.points == b).all(1))[0])
    np.testing.assert_allclose(m.rbar((1.25, 1.0)), (m.values[ia] + m.values[ib]) / 2, atol=1e-9)
    np.testing.assert_allclose(m.rbar((1.25, -1.0)), m.rbar((1.25, 1.0)))


def test_best_fixed_plan_is_best_average():
    m = RewardMap(
        np.array([[1.0, 1.0], [2.0, 1.0]]), ("a", "b"), np.array([[0.9, 0.5], [0.0, 0.5]])
    )
    assert m.best_fixed_plan() == "b"
    assert m.best((1.0, 1.0)) == ("a", 0.9)


@pytest.mark.parametrize(
    "text, needle",
    [
        ("", "empty file"),
        ("x,y,plan\n1,1,fk1\n", "lacks column(s) reward"),
        ("x,y,plan,reward\n", "no data rows"),
        ("x,y,plan,reward\n1,abc,fk1,0.2\n", "y 'abc' is not a number"),
        ("x,y,plan,reward\n1,1,fk1,1.5\n", "reward 1.5 is not an expected reward"),
        ("x,y,plan,reward\n1,1,fk1,nan\n", "reward 'nan' is not a finite number"),
        ("x,y,plan,reward\n9,1,fk1,0.2\n", "(9, 1) is off the field"),
        ("x,y,plan,reward\n1,1,,0.2\n", "empty plan id"),
        (
            "x,y,plan,reward\n1,1,fk1,0.2\n1,1,fk1,0.3\n",
            "second row for spot (1, 1) and plan 'fk1'",
        ),
        ("x,y,plan,reward\n1,1,fk1,0.2\n2,1,fk2,0.3\n", "spot (1, 1) has no row for plan fk2"),
        ("x,y,plan,reward\n1,1\n", ":2: 2 fields"),
    ],
)
def test_malformed_maps_name_the_problem(tmp_path, text, needle):
    with pytest.raises(UserError) as exc:
        load_reward_map(write(tmp_path, text))
    msg = str(exc.value)
    assert needle in msg
    assert "\n" not in msg


def test_missing_file_named(tmp_path):
    with pytest.raises(UserError, match="nothere.csv"):
        load_reward_map(tmp_path / "nothere.csv")


def test_unknown_plan_named():
    with pytest.raises(UserError, match="unknown plan 'fk9'"):
        synthetic_map().plan_index("fk9")


def test_contains_is_the_hull_and_built_once():
    """The triangulation is kept: the same answer as a fresh Delaunay's at every spot,
    and no new one on the second call; collinear points contain nothing."""
    from scipy.spatial import Delaunay

    from fkmujoco.learning.synthetic import synthetic_map

    m = synthetic_map()
    spots = np.random.default_rng(0).uniform([0.0, -0.5], [4.5, 3.0], size=(500, 2))
    fresh = Delaunay(m.points).find_simplex(spots) >= 0
    np.testing.assert_array_equal(m.contains(spots), fresh)
    tri = m._hull[0]
    m.contains(spots[:3])
    assert m._hull == [tri] and fresh.any() and not fresh.all()
    line = RewardMap(np.array([[1.0, 1.0], [2.0, 1.0], [3.0, 1.0]]), ("a",), np.zeros((3, 1)))
    assert not line.contains(np.array([[2.0, 1.0], [1.5, 1.2]])).any()
