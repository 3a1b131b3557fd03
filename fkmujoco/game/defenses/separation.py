"""Before the kick, the waiting defenders' targets are kept DEFENDER_SEPARATION apart.

Applied by the episode to every defense's decision (built-in or not), so that robots
waiting side by side do not push each other into the 0.5 m circle.
"""

from __future__ import annotations

import math

import numpy as np

from fkmujoco.constants import FIELD_2015, N_ROBOTS, RULES, FieldGeometry
from fkmujoco.game.defenses.decision import (
    BLOCKER,
    GOALIE,
    INTERCEPTOR,
    MARKER,
    ROLE_NAMES,
    DefenseDecision,
)
from fkmujoco.jit import kernel
from fkmujoco.skills import defend
from fkmujoco.skills.defend import SEPARATED_ROLES

_SEPARATION_ORDER = {GOALIE: 0, INTERCEPTOR: 1, BLOCKER: 2, MARKER: 3}
_SEPARATION_ROWS = (
    np.array([_SEPARATION_ORDER.get(r, 4) for r in ROLE_NAMES], dtype=np.int64),
    np.array([r in SEPARATED_ROLES for r in ROLE_NAMES]),
    N_ROBOTS + 1,
)
"""By role code: the visiting order, whether a target may step back, and the key's
robot base; for the compiled separation (the same tables as the reference's)."""


_CONSTANTS: list = [None, None]
"""[field, its separation_constants] of the last call."""


def separation_constants(field: FieldGeometry = FIELD_2015) -> tuple:
    """What :func:`separate_rows` takes besides the rows and the ball, for ``field``:
    (visiting order by role code, whether each role's targets may step back, the key's
    robot base, ``defend._legal_params``, DEFENDER_SEPARATION), for callers that run it
    inside their own compiled frame (the episode's). Read when the field changes."""
    if _CONSTANTS[0] is not field:
        order, movable, base = _SEPARATION_ROWS
        _CONSTANTS[:] = [
            field,
            (order, movable, base, defend._legal_params(field, RULES), defend.DEFENDER_SEPARATION),
        ]
    return _CONSTANTS[1]


def separate_defenders(
    decision: DefenseDecision, ball_xy: np.ndarray, field: FieldGeometry = FIELD_2015
) -> None:
    """Before the kick, make the defenders' targets DEFENDER_SEPARATION apart, in place.

    The goalie's and the interceptor's targets stay; blockers, then markers, whose
    target is too close to one already kept step back along their ray from the ball
    (the paper's blocker rule: "further along the ray if that spot overlaps a
    defender already placed"), so they wait beside, not against, the interceptor.
    One compiled call on the decision's rows (:func:`separate_rows`);
    :func:`separate_defenders_reference` is the Python it is held to.
    """
    if len(decision.robots) == 0:
        return
    order, movable, base = _SEPARATION_ROWS
    separate_rows(
        decision.robots, decision.role_codes, decision.target_rows, order, movable, base,
        float(ball_xy[0]), float(ball_xy[1]), defend._legal_params(field, RULES),
        defend.DEFENDER_SEPARATION,
    )  # fmt: skip


@kernel
def separate_rows(
    robots, codes, rows, order, movable, base, bx, by, legal, separation,
) -> None:  # fmt: skip
    """:func:`fkmujoco.skills.defend._separate` on a decision's rows, written back in
    place: visited by (``order`` of the role code, robot), movable where ``movable``
    (``_SEPARATION_ROWS``)."""
    n = robots.shape[0]
    flat = np.empty(5 * n)
    for k in range(n):
        c = codes[k]
        flat[5 * k] = order[c] * base + robots[k]
        flat[5 * k + 1] = 1.0 if movable[c] else 0.0
        for a in range(3):
            flat[5 * k + 2 + a] = rows[k, a]
    out, moved = defend._separate(flat, bx, by, legal, separation)
    for k in range(n):
        if moved[k]:
            for a in range(3):
                rows[k, a] = out[k, a]


def separate_defenders_reference(
    decision: DefenseDecision, ball_xy: np.ndarray, field: FieldGeometry = FIELD_2015
) -> None:
    """:func:`separate_defenders` in Python, as it was in the episode: the reference."""
    order = _SEPARATION_ORDER
    items = sorted(decision.assignments.items(), key=lambda ia: (order.get(ia[1].role, 4), ia[0]))
    kept: list[tuple[float, float]] = []
    bx, by = float(ball_xy[0]), float(ball_xy[1])
    for _, a in items:
        p = a.target
        x, y = float(p[0]), float(p[1])
        if a.role not in SEPARATED_ROLES or not kept or not defend._crowded(x, y, kept):
            kept.append((x, y))
            continue
        x, y = defend._step_back(p, x, y, bx, by, kept, field)
        if (x, y) != (float(p[0]), float(p[1])):
            p[:3] = (x, y, math.atan2(by - y, bx - x))  # the decision's row, in place
        kept.append((x, y))
