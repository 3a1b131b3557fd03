"""The built-in pass scores (:mod:`fkmujoco.game.pass_scores` is their registry, which
names them by import path: this module imports it, never the other way round)."""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from fkmujoco.errors import UserError
from fkmujoco.game.pass_scores import CALIBRATED_PATH, HEURISTIC, TIME_CLIP, TIME_TERMS
from fkmujoco.game.receiver_choice import ANGLE_HALF, TIME_SCALE, sigmoid


class HeuristicPassScore:
    """The hand-made score (receiver_choice's docstring): the same product, in the same
    order, as the episode's inline default, so either gives the same bits."""

    name = HEURISTIC

    def score(self, terms: Mapping[str, np.ndarray]) -> np.ndarray:
        angle = terms["open_angle"]
        return (
            sigmoid(terms["lane"] / TIME_SCALE)
            * sigmoid(terms["slack"] / TIME_SCALE)
            * angle
            / (angle + ANGLE_HALF)
            * terms["shot_quality"]
        )

    def start_episode(self, rng: np.random.Generator) -> HeuristicPassScore:
        return self


def bspline_basis(x: np.ndarray, knots: np.ndarray, degree: int) -> np.ndarray:
    """B-spline basis (N, len(knots) - degree - 1) at ``x`` (N,), Cox-de Boor.

    ``x`` is first held to the base interval [knots[degree], knots[-degree - 1]] (scikit-
    learn's ``SplineTransformer(extrapolation="constant")``: beyond the fitted range the
    model keeps its edge value). The readable form of what a test holds to scikit-learn."""
    t = np.asarray(knots, dtype=float)
    lo, hi = t[degree], t[-degree - 1]
    x = np.clip(np.asarray(x, dtype=float), lo, np.nextafter(hi, lo))
    b = ((t[:-1] <= x[:, None]) & (x[:, None] < t[1:])).astype(float)
    for p in range(1, degree + 1):
        left = (x[:, None] - t[: -p - 1]) / (t[p:-1] - t[: -p - 1])
        right = (t[p + 1 :] - x[:, None]) / (t[p + 1 :] - t[1:-p])
        b = left * b[:, :-1] + right * b[:, 1:]
    return b


@dataclass(frozen=True)
class SplineLogisticPassScore:
    """P(goal | the pass's terms) = sigmoid(intercept + sum_f spline_f(term_f)): an
    additive logistic model, one cubic B-spline per term (``knots[f]``, the weights
    ``coef[f]``), the time margins clipped to +-``clip`` s first; 0 for a point the pass
    cannot reach. Fitted by the repository's ``studies/pass_calibration.py`` (scikit-learn's
    ``SplineTransformer`` and ``LogisticRegression``); each term's effect is smooth, so
    the argmax moves gradually with the play, and the value is a goal probability that
    can be checked against kicks."""

    features: tuple[str, ...]
    knots: tuple[tuple[float, ...], ...]
    coef: tuple[tuple[float, ...], ...]
    intercept: float
    degree: int = 3
    clip: float = TIME_CLIP
    name: str = "calibrated"

    def __post_init__(self) -> None:
        ok = len(self.features) == len(self.knots) == len(self.coef) and self.clip > 0
        for t, c in zip(self.knots, self.coef, strict=False):
            ok = ok and len(c) == len(t) - self.degree - 1 and np.all(np.diff(t) > 0)
            ok = ok and bool(np.all(np.isfinite(t))) and bool(np.all(np.isfinite(c)))
        if not ok or not math.isfinite(self.intercept):
            raise UserError(f"pass score {self.name!r}: its knots and weights do not fit together")

    def inputs(self, terms: Mapping[str, np.ndarray]) -> list[np.ndarray]:
        """Each feature's values, the time margins clipped (infinite lanes included)."""
        out = []
        for f in self.features:
            v = np.asarray(terms[f], dtype=float)
            out.append(np.clip(v, -self.clip, self.clip) if f in TIME_TERMS else v)
        return out

    def score(self, terms: Mapping[str, np.ndarray]) -> np.ndarray:
        z = np.full(len(terms["slack"]), self.intercept)
        for v, t, c in zip(self.inputs(terms), self.knots, self.coef, strict=True):
            z += bspline_basis(v, np.asarray(t), self.degree) @ np.asarray(c)
        p = 1.0 / (1.0 + np.exp(-np.clip(z, -50.0, 50.0)))
        return np.where(np.isfinite(terms["slack"]), p, 0.0)

    def start_episode(self, rng: np.random.Generator) -> SplineLogisticPassScore:
        return self

    def as_json(self) -> dict:
        return {
            "kind": "spline-logistic",
            "features": list(self.features),
            "knots": [list(t) for t in self.knots],
            "coef": [list(c) for c in self.coef],
            "intercept": self.intercept,
            "degree": self.degree,
            "clip": self.clip,
        }

    @classmethod
    def from_json(cls, path: str | Path = CALIBRATED_PATH) -> SplineLogisticPassScore:
        """The model a calibration wrote (its ``model`` entry)."""
        p = Path(path)
        try:
            m = json.loads(p.read_text())["model"]
            if m["kind"] != "spline-logistic":
                raise UserError(f"{p}: model kind {m['kind']!r} is not spline-logistic")
            return cls(
                tuple(str(f) for f in m["features"]),
                _rows(m["knots"]),
                _rows(m["coef"]),
                float(m["intercept"]),
                int(m["degree"]),
                float(m["clip"]),
            )
        except FileNotFoundError as exc:
            raise UserError(
                f"no calibrated pass score at {p}: fit one with "
                "python -m studies.pass_calibration fit (in the repository)"
            ) from exc
        except (KeyError, TypeError, ValueError) as exc:
            raise UserError(f"{p}: not a pass score model ({exc!r})") from exc


def _rows(values: Sequence[Sequence[float]]) -> tuple[tuple[float, ...], ...]:
    return tuple(tuple(float(v) for v in row) for row in values)


_LOADED: dict[tuple[str, int], SplineLogisticPassScore] = {}


def calibrated_pass_score() -> SplineLogisticPassScore:
    """The packaged model ("calibrated"), read once per version of its file (every
    episode asks for it; the model is immutable, so one object serves them all)."""
    try:
        key = (str(CALIBRATED_PATH), CALIBRATED_PATH.stat().st_mtime_ns)
    except FileNotFoundError:
        return SplineLogisticPassScore.from_json(CALIBRATED_PATH)  # its one-line error
    if key not in _LOADED:
        _LOADED.clear()
        _LOADED[key] = SplineLogisticPassScore.from_json(CALIBRATED_PATH)
    return _LOADED[key]


class UniformPassScore:
    """The exploring kicker of the calibration sample: every legal candidate (of every
    receiver) equally likely. A fresh draw per episode (:meth:`start_episode`), kept
    for the episode: the candidates are fixed while the kicker waits (targets and ball
    stand still), so the argmax of a fixed random vector is one fixed candidate."""

    name = "uniform"

    def __init__(self, rng: np.random.Generator | None = None):
        self._rng = rng
        self._u: dict[int, np.ndarray] = {}

    def score(self, terms: Mapping[str, np.ndarray]) -> np.ndarray:
        slack = terms["slack"]
        n = len(slack)
        if n not in self._u:
            if self._rng is None:
                raise UserError("the uniform pass score is drawn per episode: start_episode first")
            self._u[n] = self._rng.random(n)
        return np.where(np.isfinite(slack), self._u[n], -1.0)

    def start_episode(self, rng: np.random.Generator) -> UniformPassScore:
        return UniformPassScore(rng)
