"""How the kicker rates a candidate pass: the pass score, as an object a user can replace.

The paper's kicker "passes to the best potential target robot at the best computed
location"; what *best* means is left to the implementation. The receiver choice
(:mod:`fkmujoco.game.receiver_choice`) computes four terms per candidate point (the
lane margin, the receiver's slack, the open goal angle from the point and the shot's
distance) and takes the argmax of a score of them. A score is an object with a
``name``, ``score(terms) -> array`` (higher is better; ``terms`` maps each name of
``TERMS`` to an array over the candidates) and ``start_episode(rng) -> PassScore``
(the score used for one episode: stateless scores return themselves).

The models live in :mod:`fkmujoco.game.pass_score_models`; this module is their
registry, ``PASS_SCORES`` (a :class:`fkmujoco.registry.Registry`, the built-ins by
import path), and imports nothing heavy (help texts list the names). The built-ins:

* ``heuristic``: the hand-made product of soft time margins and shot quality
  (``receiver_choice``'s docstring). The default, and the game of every committed study
  but the calibrated ones; the episode computes it inline (bit for bit as before) when no score is
  given.
* ``calibrated``: an additive logistic model of the goal given the pass's terms
  (``SplineLogisticPassScore``), fitted to kicks whose pass was drawn at random
  (``fkmujoco/data/pass_score.json``, written by
  the repository's ``studies/pass_calibration.py``).
* ``uniform``: every legal candidate equally likely, drawn once per episode: the
  exploring kicker of the calibration sample (not a player).

A user registers their own like a defense::

    PASS_SCORES.register("greedy-angle", MyScore)
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Protocol, runtime_checkable

from fkmujoco.registry import Registry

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
PASS_SCORES: Registry[PassScore] = Registry(
    "pass score", methods=("score", "start_episode"), attributes={"name": str}
)
"""Every pass score by name; what it builds (no arguments) has ``score``,
``start_episode`` and a str ``name``."""
_MODELS = "fkmujoco.game.pass_score_models:"
PASS_SCORES.register(HEURISTIC, _MODELS + "HeuristicPassScore", description="hand-made")
PASS_SCORES.register(
    "calibrated", _MODELS + "calibrated_pass_score", description="fitted to randomized kicks"
)
PASS_SCORES.register(
    "uniform", _MODELS + "UniformPassScore", description="random: the calibration's explorer"
)
_INLINE = PASS_SCORES[HEURISTIC]
"""The built-in default's entry: while it is registered, the episode computes it inline."""


def make_pass_score(name: str) -> PassScore:
    """A pass score by name (its entry's target called without arguments, checked)."""
    return PASS_SCORES.build(name)


def as_pass_score(score: str | PassScore | None) -> PassScore | None:
    """A score from a name or the object; None (and "heuristic") stay None: the episode's
    inline default, so that a study naming no score plays exactly as before."""
    if score is None:
        return None
    if isinstance(score, str):
        if PASS_SCORES[score] is _INLINE:
            return None
        return make_pass_score(score)
    return PASS_SCORES.check(score)
