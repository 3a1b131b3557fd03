"""The built-in pass scores (:mod:`fkmujoco.game.pass_scores` is their registry)."""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from fkmujoco.errors import UserError
from fkmujoco.game.pass_scores import CALIBRATED_PATH, FEATURES, HEURISTIC, TIME_CLIP
from fkmujoco.game.receiver_choice import ANGLE_HALF, TIME_SCALE, _sigmoid


class HeuristicPassScore:
    """The hand-made score (receiver_choice's docstring): the same product, in the same
    order, as the episode's inline default, so either gives the same bits."""

    name = HEURISTIC

    def score(self, lane, slack, angle, shot, shot_quality) -> np.ndarray:
        return (
            _sigmoid(lane / TIME_SCALE)
            * _sigmoid(slack / TIME_SCALE)
            * angle
            / (angle + ANGLE_HALF)
            * shot_quality
        )

    def start_episode(self, rng: np.random.Generator) -> HeuristicPassScore:
        return self


@dataclass(frozen=True)
class LogisticPassScore:
    """P(goal | the four terms) = sigmoid(intercept + coef . features), the lane and
    slack clipped to +-``clip`` s; 0 for a point the pass cannot reach (no finite
    arrival). Parameters as fitted (:func:`fkmujoco.experiments.pass_calibration.fit`);
    the model is smooth and has one weight a term, so its argmax moves gradually with
    the play, and its value is a goal probability that can be checked against kicks."""

    intercept: float
    coef: tuple[float, float, float, float]
    clip: float = TIME_CLIP
    name: str = "calibrated"

    def __post_init__(self) -> None:
        vals = (self.intercept, *self.coef, self.clip)
        if len(self.coef) != len(FEATURES) or not all(math.isfinite(float(v)) for v in vals):
            raise UserError(f"pass score {self.name!r}: coefficients {vals!r} are not 6 numbers")
        if not self.clip > 0:
            raise UserError(f"pass score {self.name!r}: clip {self.clip!r} must be > 0")

    def features(self, lane, slack, angle, shot) -> np.ndarray:
        """The model's design matrix (N, 4) for the four terms (arrays of N)."""
        c = self.clip
        return np.stack(
            [np.clip(lane, -c, c), np.clip(slack, -c, c), np.asarray(angle), np.asarray(shot)],
            axis=-1,
        )

    def score(self, lane, slack, angle, shot, shot_quality=None) -> np.ndarray:
        z = self.intercept + self.features(lane, slack, angle, shot) @ np.asarray(self.coef)
        p = 1.0 / (1.0 + np.exp(-np.clip(z, -50.0, 50.0)))
        return np.where(np.isfinite(slack), p, 0.0)

    def start_episode(self, rng: np.random.Generator) -> LogisticPassScore:
        return self

    @classmethod
    def from_json(cls, path: str | Path = CALIBRATED_PATH) -> LogisticPassScore:
        """The model a calibration wrote (its ``model`` entry)."""
        p = Path(path)
        try:
            m = json.loads(p.read_text())["model"]
            if tuple(m["features"]) != FEATURES:
                raise UserError(f"{p}: features {m['features']!r} are not {FEATURES!r}")
            return cls(float(m["intercept"]), tuple(float(v) for v in m["coef"]), float(m["clip"]))
        except FileNotFoundError as exc:
            raise UserError(
                f"no calibrated pass score at {p}: run "
                "python -m fkmujoco.experiments.pass_calibration"
            ) from exc
        except (KeyError, TypeError, ValueError) as exc:
            raise UserError(f"{p}: not a pass score model ({exc})") from exc


class UniformPassScore:
    """The exploring kicker of the calibration sample: every legal candidate (of every
    receiver) equally likely. A fresh draw per episode (:meth:`start_episode`), kept
    for the episode: the candidates are fixed while the kicker waits (targets and ball
    stand still), so the argmax of a fixed random vector is one fixed candidate."""

    name = "uniform"

    def __init__(self, rng: np.random.Generator | None = None):
        self._rng = rng
        self._u: dict[int, np.ndarray] = {}

    def score(self, lane, slack, angle, shot, shot_quality=None) -> np.ndarray:
        n = len(slack)
        if n not in self._u:
            if self._rng is None:
                raise UserError("the uniform pass score is drawn per episode: start_episode first")
            self._u[n] = self._rng.random(n)
        return np.where(np.isfinite(slack), self._u[n], -1.0)

    def start_episode(self, rng: np.random.Generator) -> UniformPassScore:
        return UniformPassScore(rng)
