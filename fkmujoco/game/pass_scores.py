"""How the kicker rates a candidate pass: the pass score, as an object a user can replace.

The paper's kicker "passes to the best potential target robot at the best computed
location"; what *best* means is left to the implementation. The receiver choice
(:mod:`fkmujoco.game.receiver_choice`) computes four terms per candidate point (the
lane margin, the receiver's slack, the open goal angle from the point and the shot's
distance) and takes the argmax of a score of them. A score is an object with a
``name``, ``score(lane, slack, angle, shot, shot_quality) -> array`` (higher is
better; every argument an array over the candidates) and
``start_episode(rng) -> PassScore`` (the score used for one episode: stateless scores
return themselves). The built-ins:

* ``heuristic``: the hand-made product of soft time margins and shot quality
  (``receiver_choice``'s docstring). The default, and the game of every study up to
  2026-12-17; the episode computes it inline (bit for bit as before) when no score is
  given.
* ``calibrated``: a logistic model of the goal given the four terms
  (:class:`LogisticPassScore`), fitted to kicks whose pass was drawn at random
  (``fkmujoco/data/pass_score.json``, written by
  :mod:`fkmujoco.experiments.pass_calibration`).
* ``uniform``: every legal candidate equally likely, drawn once per episode: the
  exploring kicker of the calibration sample (not a player).

A user registers their own like a defense::

    register_pass_score("greedy-angle", lambda: MyScore())
"""

from __future__ import annotations

import json
import math
import re
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Protocol, runtime_checkable

import numpy as np

from fkmujoco.errors import UserError

HEURISTIC = "heuristic"
"""The default score's name: the one a study that names no score was played with."""
CALIBRATED_PATH = Path(__file__).resolve().parent.parent / "data" / "pass_score.json"
FEATURES = ("lane", "slack", "open_angle", "shot_distance")
"""The calibrated model's inputs, in its coefficients' order (the logged ``pass_*`` terms)."""
TIME_CLIP = 0.5
"""s: the lane and slack margins enter the fitted model clipped to +-0.5 s. Beyond it a
defender (or the receiver) is a metre or more off its mark and more margin changes
nothing (the heuristic's own sigmoids are within 1 % of 0 or 1 there); unclipped, the
infinite lane of a pass no defender can reach would have no value."""


@runtime_checkable
class PassScore(Protocol):
    """What the receiver choice asks of a pass score (see the module docstring)."""

    name: str

    def score(
        self,
        lane: np.ndarray,
        slack: np.ndarray,
        angle: np.ndarray,
        shot: np.ndarray,
        shot_quality: np.ndarray,
    ) -> np.ndarray: ...

    def start_episode(self, rng: np.random.Generator) -> PassScore: ...


class HeuristicPassScore:
    """The hand-made score (receiver_choice's docstring): the same product, in the same
    order, as the episode's inline default, so either gives the same bits."""

    name = HEURISTIC

    def score(self, lane, slack, angle, shot, shot_quality) -> np.ndarray:
        from fkmujoco.game.receiver_choice import ANGLE_HALF, TIME_SCALE, _sigmoid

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


# ----------------------------------------------------------------------- registry
PassScoreFactory = Callable[[], PassScore]
_NAME = re.compile(r"[a-z0-9][a-z0-9_-]*\Z")
_FACTORIES: dict[str, PassScoreFactory] = {
    HEURISTIC: HeuristicPassScore,
    "calibrated": LogisticPassScore.from_json,
    "uniform": UniformPassScore,
}


def register_pass_score(name: str, factory: PassScoreFactory, *, replace: bool = False) -> None:
    """Make ``factory`` (no arguments, returns a :class:`PassScore`) the score ``name``."""
    if not isinstance(name, str) or not _NAME.match(name):
        raise UserError(f"pass score name {name!r} must be lower case letters, digits, '-' or '_'")
    if not callable(factory):
        raise UserError(f"pass score factory {factory!r} for {name!r} is not callable")
    if name in _FACTORIES and not replace:
        raise UserError(f"pass score {name!r} is already registered (pass replace=True)")
    _FACTORIES[name] = factory


def pass_score_names() -> tuple[str, ...]:
    return tuple(_FACTORIES)


def pass_score_name(name: object) -> str:
    """``name`` as registered, or a UserError naming it and the known names."""
    key = str(name).strip().lower()
    if key not in _FACTORIES:
        raise UserError(f"unknown pass score {name!r} (choose from {', '.join(_FACTORIES)})")
    return key


def make_pass_score(name: str) -> PassScore:
    return _checked(_FACTORIES[pass_score_name(name)](), name)


def as_pass_score(score: str | PassScore | None) -> PassScore | None:
    """A score from a name or the object; None (and "heuristic") stay None: the episode's
    inline default, so that a study naming no score plays exactly as before."""
    if score is None:
        return None
    if isinstance(score, str):
        if pass_score_name(score) == HEURISTIC and _FACTORIES[HEURISTIC] is HeuristicPassScore:
            return None
        return make_pass_score(score)
    return _checked(score, getattr(score, "name", type(score).__name__))


def _checked(score: Any, name: object) -> PassScore:
    missing = [m for m in ("score", "start_episode") if not callable(getattr(score, m, None))]
    if missing or not isinstance(getattr(score, "name", None), str):
        what = ", ".join(missing) if missing else "a str name"
        raise UserError(f"pass score {name!r} ({type(score).__name__}) has no {what}")
    return score


def describe_pass_scores(names: Sequence[str] | None = None) -> str:
    return ", ".join(names or _FACTORIES)
