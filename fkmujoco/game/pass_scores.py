"""How the kicker rates a candidate pass: the pass score, as an object a user can replace.

The paper's kicker "passes to the best potential target robot at the best computed
location"; what *best* means is left to the implementation. The receiver choice
(:mod:`fkmujoco.game.receiver_choice`) computes four terms per candidate point (the
lane margin, the receiver's slack, the open goal angle from the point and the shot's
distance) and takes the argmax of a score of them. A score is an object with a
``name``, ``score(terms) -> array`` (higher is better; ``terms`` maps each name of
``TERMS`` to an array over the candidates) and ``start_episode(rng) -> PassScore``
(the score used for one episode: stateless scores return themselves).

The models live in :mod:`fkmujoco.game.pass_score_models`; this module is the
registry and imports nothing heavy (help texts list the names). The built-ins:

* ``heuristic``: the hand-made product of soft time margins and shot quality
  (``receiver_choice``'s docstring). The default, and the game of every study up to
  2026-12-17; the episode computes it inline (bit for bit as before) when no score is
  given.
* ``calibrated``: an additive logistic model of the goal given the pass's terms
  (``SplineLogisticPassScore``), fitted to kicks whose pass was drawn at random
  (``fkmujoco/data/pass_score.json``, written by
  :mod:`fkmujoco.experiments.pass_calibration`).
* ``uniform``: every legal candidate equally likely, drawn once per episode: the
  exploring kicker of the calibration sample (not a player).

A user registers their own like a defense::

    register_pass_score("greedy-angle", lambda: MyScore())
"""

from __future__ import annotations

import re
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any, Protocol, runtime_checkable

from fkmujoco.errors import UserError

if TYPE_CHECKING:
    import numpy as np

HEURISTIC = "heuristic"
"""The default score's name: the one a study that names no score was played with."""
CALIBRATED_PATH = Path(__file__).resolve().parent.parent / "data" / "pass_score.json"
TERMS = (
    "lane", "slack", "open_angle", "shot_distance", "shot_quality", "pass_distance",
    "turn", "point_x", "point_y", "ball_x", "ball_y",
)  # fmt: skip
"""What a score is given per candidate point (arrays of one length): the lane margin (s,
+inf if no defender can reach the path, -inf if the pass cannot arrive), the receiver's
slack (s; -inf: cannot arrive), the open goal angle from the point (rad), the shot's
distance (m) and the heuristic's shot factor exp(-distance / 4 m), the pass's length
(m), the turn the receiver makes from facing the ball to facing the goal centre (rad,
0-pi), and the point and the ball (field frame, m)."""
TIME_TERMS = ("lane", "slack")
TIME_CLIP = 0.5
"""s: the lane and slack margins enter the fitted model clipped to +-0.5 s. Beyond it a
defender (or the receiver) is a metre or more off its mark and more margin changes
nothing (the heuristic's own sigmoids are within 1 % of 0 or 1 there); unclipped, the
infinite lane of a pass no defender can reach would have no value."""


@runtime_checkable
class PassScore(Protocol):
    """What the receiver choice asks of a pass score (see the module docstring)."""

    name: str

    def score(self, terms: Mapping[str, np.ndarray]) -> np.ndarray: ...

    def start_episode(self, rng: np.random.Generator) -> PassScore: ...


# ----------------------------------------------------------------------- registry
PassScoreFactory = Callable[[], PassScore]
_NAME = re.compile(r"[a-z0-9][a-z0-9_-]*\Z")


def _heuristic() -> PassScore:
    from fkmujoco.game.pass_score_models import HeuristicPassScore

    return HeuristicPassScore()


_LOADED: dict[tuple[str, int], PassScore] = {}


def _calibrated() -> PassScore:
    """The packaged model, read once per version of its file (every episode asks for it;
    the model is immutable, so one object serves them all)."""
    from fkmujoco.game.pass_score_models import SplineLogisticPassScore

    try:
        key = (str(CALIBRATED_PATH), CALIBRATED_PATH.stat().st_mtime_ns)
    except FileNotFoundError:
        return SplineLogisticPassScore.from_json(CALIBRATED_PATH)  # its one-line error
    if key not in _LOADED:
        _LOADED.clear()
        _LOADED[key] = SplineLogisticPassScore.from_json(CALIBRATED_PATH)
    return _LOADED[key]


def _uniform() -> PassScore:
    from fkmujoco.game.pass_score_models import UniformPassScore

    return UniformPassScore()


_FACTORIES: dict[str, PassScoreFactory] = {
    HEURISTIC: _heuristic,
    "calibrated": _calibrated,
    "uniform": _uniform,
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
        if pass_score_name(score) == HEURISTIC and _FACTORIES[HEURISTIC] is _heuristic:
            return None
        return make_pass_score(score)
    return _checked(score, getattr(score, "name", type(score).__name__))


def _checked(score: Any, name: object) -> PassScore:
    missing = [m for m in ("score", "start_episode") if not callable(getattr(score, m, None))]
    if missing or not isinstance(getattr(score, "name", None), str):
        what = ", ".join(missing) if missing else "a str name"
        raise UserError(f"pass score {name!r} ({type(score).__name__}) has no {what}")
    return score


def describe_pass_scores() -> str:
    """The registered names, for a help text."""
    return ", ".join(_FACTORIES)
