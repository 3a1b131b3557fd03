"""Reward maps: the expected reward rbar(s, a) of every plan at a set of spots.

A map is the ground truth for regret (Eq. 2 of the paper), the surrogate
reward source, or an informative prior for the GP bank. It is stored as a CSV
file with the header ``x,y,plan,reward`` (extra columns such as a trial count
are allowed and ignored), one row per (spot, plan), every spot having a row for
every plan. Coordinates are metres in the field frame of
:mod:`fkmujoco.constants`; ``reward`` is rbar in [0, 1].

Lookup rule (documented in ``docs/learning.md``): a spot that is one of the
map's points (to 1 micrometre) gets that point's value; otherwise its mirror
image about the x axis is tried, because plans are mirrored for y < 0; a spot
that is neither is linearly interpolated (inside the convex hull of the
points, trying the spot and then its mirror) or takes the nearest point's
value.
"""

from __future__ import annotations

import csv
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from scipy.interpolate import LinearNDInterpolator
from scipy.spatial import Delaunay, QhullError, cKDTree

from fkmujoco.constants import FIELD_2015, RULES, FieldGeometry, Rules
from fkmujoco.errors import UserError
from fkmujoco.geometry import free_kick_spot_problem
from fkmujoco.values import number

REQUIRED_COLUMNS = ("x", "y", "plan", "reward")
_KEY_DIGITS = 6  # spots closer than 1 micrometre are the same grid point


def _key(x: float, y: float) -> tuple[float, float]:
    return (round(float(x), _KEY_DIGITS) + 0.0, round(float(y), _KEY_DIGITS) + 0.0)


@dataclass(frozen=True, eq=False)
class RewardMap:
    """rbar at N grid points for P plans: ``values[i, j]`` = rbar(points[i], plans[j])."""

    points: np.ndarray
    plans: tuple[str, ...]
    values: np.ndarray
    source: str = "<memory>"
    _index: dict[tuple[float, float], int] = field(init=False, repr=False)
    _interp: list = field(init=False, repr=False, default_factory=list)
    _hull: list = field(init=False, repr=False, default_factory=list)

    def __post_init__(self) -> None:
        pts = np.asarray(self.points, dtype=float).reshape(-1, 2)
        vals = np.asarray(self.values, dtype=float).reshape(len(pts), len(self.plans))
        object.__setattr__(self, "points", pts)
        object.__setattr__(self, "values", vals)
        object.__setattr__(self, "plans", tuple(self.plans))
        index = {_key(x, y): i for i, (x, y) in enumerate(pts)}
        if len(index) != len(pts):
            raise UserError(f"reward map {self.source}: two points are the same spot")
        object.__setattr__(self, "_index", index)

    # ------------------------------------------------------------------ lookup
    def plan_index(self, plan: str) -> int:
        try:
            return self.plans.index(plan)
        except ValueError:
            raise UserError(
                f"unknown plan {plan!r} (the map {self.source} has {', '.join(self.plans)})"
            ) from None

    def rbar(self, spot: Sequence[float] | np.ndarray) -> np.ndarray:
        """rbar of every plan at one spot, shape (P,), by the lookup rule above."""
        x, y = float(spot[0]), float(spot[1])
        i = self._index.get(_key(x, y))
        if i is None:
            i = self._index.get(_key(x, -y))
        if i is not None:
            return self.values[i].copy()
        return self.interpolate(np.array([[x, y]]))[0]

    def rbar_many(self, spots: np.ndarray) -> np.ndarray:
        """rbar at many spots, shape (M, P)."""
        spots = np.asarray(spots, dtype=float).reshape(-1, 2)
        return np.array([self.rbar(s) for s in spots]).reshape(len(spots), len(self.plans))

    def interpolate(self, spots: np.ndarray) -> np.ndarray:
        """Piecewise-linear rbar (M, P); mirror, then nearest point, outside the hull.

        Linear rather than a GP or spline so that an interpolated value never
        leaves [0, 1] and never invents a bump between grid points.
        """
        spots = np.asarray(spots, dtype=float).reshape(-1, 2)
        if not self._interp:
            self._interp.append(self._build_interpolator())
        lin, tree = self._interp[0]
        out = np.full((len(spots), len(self.plans)), np.nan)
        mirrored = spots * np.array([1.0, -1.0])
        for cand in (spots, mirrored):
            todo = np.isnan(out[:, 0])
            if lin is not None and todo.any():
                out[todo] = lin(cand[todo])
        todo = np.isnan(out[:, 0])
        if todo.any():
            d0, i0 = tree.query(spots[todo])
            d1, i1 = tree.query(mirrored[todo])
            out[todo] = self.values[np.where(d1 < d0, i1, i0)]
        return out

    def _build_interpolator(self):
        tree = cKDTree(self.points)
        if len(self.points) < 3:
            return None, tree
        try:
            return LinearNDInterpolator(self.points, self.values, fill_value=np.nan), tree
        except QhullError:  # collinear points: only nearest-point lookup
            return None, tree

    def contains(self, spots: np.ndarray) -> np.ndarray:
        """Which spots lie inside the convex hull of the points (continuous spot draws).

        The triangulation is built once per map: ContinuousSpots asks at every draw, and
        a qhull run per draw cost more than the learner's decision."""
        spots = np.asarray(spots, dtype=float).reshape(-1, 2)
        if not self._hull:
            try:
                self._hull.append(Delaunay(self.points))
            except (QhullError, ValueError):
                self._hull.append(None)
        tri = self._hull[0]
        try:
            if tri is not None:
                return tri.find_simplex(spots) >= 0
        except ValueError:
            pass
        return np.zeros(len(spots), dtype=bool)

    def best(self, spot: Sequence[float] | np.ndarray) -> tuple[str, float]:
        r = self.rbar(spot)
        j = int(np.argmax(r))
        return self.plans[j], float(r[j])

    def best_fixed_plan(self) -> str:
        """The single plan with the highest rbar averaged over the map's points."""
        return self.plans[int(np.argmax(self.values.mean(axis=0)))]

    # ------------------------------------------------------------------ files
    def to_csv(
        self, path: str | Path, point_format: str = ".6g", value_format: str = ".6g"
    ) -> None:
        """The map in its CSV format (the one writer of it); formats of x, y and rbar.
        Written atomically (:func:`fkmujoco.files.atomic_open`): a reader or a crash
        sees the old map or the new one, never part of one."""
        from fkmujoco.files import atomic_open

        with atomic_open(path, "w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(REQUIRED_COLUMNS)
            for (x, y), row in zip(self.points, self.values, strict=True):
                for plan, v in zip(self.plans, row, strict=True):
                    w.writerow(
                        [
                            format(x, point_format),
                            format(y, point_format),
                            plan,
                            format(v, value_format),
                        ]
                    )


def _number(text: str, what: str, where: str) -> float:
    """A cell as a number (:func:`fkmujoco.values.number`), its error naming the place."""
    try:
        return number(text)
    except UserError as exc:
        raise UserError(f"{where}: {what} {exc}") from None


def load_reward_map(
    path: str | Path,
    field: FieldGeometry = FIELD_2015,
    rules: Rules = RULES,
    check_spots: bool = True,
) -> RewardMap:
    """Read and validate a reward-map CSV; every problem is a one-line UserError.

    Spots are checked for legality (a map of illegal spots would make the
    learner train where no free kick is ever taken).
    """
    path = Path(path)
    try:
        text = path.read_text()
    except FileNotFoundError:
        raise UserError(f"reward map {str(path)!r} does not exist") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise UserError(f"reward map {str(path)!r} cannot be read: {exc}") from None
    rows = list(csv.reader(text.splitlines()))
    rows = [r for r in rows if any(c.strip() for c in r)]
    if not rows:
        raise UserError(f"reward map {path}: empty file (expected header x,y,plan,reward)")
    header = [c.strip().lower() for c in rows[0]]
    missing = [c for c in REQUIRED_COLUMNS if c not in header]
    if missing:
        raise UserError(
            f"reward map {path}: header {','.join(rows[0])!r} lacks column(s) "
            f"{', '.join(missing)} (expected x,y,plan,reward)"
        )
    col = {c: header.index(c) for c in REQUIRED_COLUMNS}
    plans: list[str] = []
    spots: dict[tuple[float, float], dict[str, float]] = {}
    order: list[tuple[float, float]] = []
    for lineno, row in enumerate(rows[1:], start=2):
        where = f"{path}:{lineno}"
        if len(row) < len(header):
            raise UserError(f"{where}: {len(row)} fields, the header has {len(header)}")
        x = _number(row[col["x"]].strip(), "x", where)
        y = _number(row[col["y"]].strip(), "y", where)
        plan = row[col["plan"]].strip()
        if not plan:
            raise UserError(f"{where}: empty plan id")
        r = _number(row[col["reward"]].strip(), "reward", where)
        if not 0.0 <= r <= 1.0:
            raise UserError(f"{where}: reward {r:g} is not an expected reward in [0, 1]")
        if check_spots:
            problem = free_kick_spot_problem((x, y), field, rules)
            if problem:
                raise UserError(f"{where}: {problem}")
        k = _key(x, y)
        if k not in spots:
            spots[k] = {}
            order.append(k)
        if plan in spots[k]:
            raise UserError(f"{where}: second row for spot ({x:g}, {y:g}) and plan {plan!r}")
        spots[k][plan] = r
        if plan not in plans:
            plans.append(plan)
    if not order:
        raise UserError(f"reward map {path}: no data rows after the header")
    for k in order:
        lacking = [p for p in plans if p not in spots[k]]
        if lacking:
            raise UserError(
                f"reward map {path}: spot ({k[0]:g}, {k[1]:g}) has no row for plan "
                f"{', '.join(lacking)}"
            )
    values = np.array([[spots[k][p] for p in plans] for k in order])
    return RewardMap(np.array(order), tuple(plans), values, source=str(path))
