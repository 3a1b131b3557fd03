"""The game's decisions read without physics: what a defense decides against a plan's
setup, what it decided in a recorded episode, and whom it marks while a pass flies.

A free kick's outcome can only jump where a rule of the game switches (how many
blockers, which attackers are marked, which receiver the kicker picks). These
functions evaluate those rules on chosen states, at any resolution and in
milliseconds: the defense settled against the attack as the episode's start settles
it (:func:`settled_decision`), the world before the kick (:func:`setup_snapshot`),
the marking of the receiver in flight (:func:`flight_marking`), and, for a recorded
episode, the defense replayed over its frames (:func:`replay_defense`), which is
checked against the recording's own role labels. The transect and audit studies
(``studies/``) are built on them.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from fkmujoco.constants import N_ROBOTS
from fkmujoco.errors import UserError
from fkmujoco.game.attack import RECEIVERS, FreeKickAttack
from fkmujoco.game.defenses import make_defense
from fkmujoco.game.pass_scores import HEURISTIC, as_pass_score
from fkmujoco.game.receiver_choice import choose_receiver
from fkmujoco.state import Snapshot

SETTLE_FRAME_TIME = 0.5
"""s: the setup decision is read at the last frame of the setup (episode.SETTLE_TIME)."""
SETTLE_PASSES = 3
"""Rounds of deciding and moving every defender onto its target: the settled state of
the episode's start (two moves, then the decision read on the settled defenders)."""


def decision_marks(decision) -> tuple[list[int], list[int], int]:
    """(marked attackers sorted, the threat order, the number of blockers) of a defense
    decision: the three things a threshold of the defense would flip."""
    a = decision.assignments
    marks = sorted(r.marked for r in a.values() if r.marked is not None)
    ranked = sorted((r.threat_rank, r.marked) for r in a.values() if r.threat_rank is not None)
    blockers = sum(r.role == "blocker" for r in a.values())
    return marks, [m for _, m in ranked], blockers


def _join(v: Sequence[int]) -> str:
    return ";".join(str(int(i)) for i in v)


def replay_defense(trace, defense: str) -> dict:
    """The defense's roles at the end of the setup and at the kick, recovered by running a
    fresh defense over the recorded frames exactly as the episode fed it (``latency``
    frames late, ``kicked`` from the frame after the referee saw the kick).

    ``roles_match`` says whether every replayed frame's blue role labels equal the
    recording's, i.e. whether the log is the episode's own decision."""
    info = trace.info
    lat = int(info["defense_latency_frames"])
    kick_t = info["kick_time"]
    dfn = make_defense(defense)
    out: dict = {"roles_match": 1}
    n = len(trace.t) - 1  # the last frame is appended after the loop
    setup_done = kick_done = False
    for k in range(n):
        j = max(0, k - lat)
        snap = Snapshot(
            float(trace.t[j]), trace.robot_pose[j], trace.robot_vel[j],
            trace.ball_pos[j], trace.ball_vel[j],
        )  # fmt: skip
        kicked = kick_t is not None and trace.t[k] >= kick_t - 1e-9
        dec = dfn.assign(snap, kicked)
        labels = dec.labels()
        rec = {i: r for i, r in trace.roles[k].items() if i >= 6}
        if labels != rec:
            out["roles_match"] = 0
        if not setup_done and trace.t[k] >= SETTLE_FRAME_TIME - 1e-9:
            marks, _, blockers = decision_marks(dec)
            out.update(blockers_setup=blockers, marks_setup=_join(marks))
            setup_done = True
        if not kick_done and kicked:
            marks, order, blockers = decision_marks(dec)
            out.update(blockers_kick=blockers, marks_kick=_join(marks), threats_kick=_join(order))
            kick_done = True
    for key in ("blockers_setup", "marks_setup", "blockers_kick", "marks_kick", "threats_kick"):
        out.setdefault(key, "")
    return out


def setup_snapshot(plan, ball: Sequence[float], at_targets: bool = True) -> Snapshot:
    """The world before the kick, as the decision logic sees it with no physics: the
    ball resting at ``ball``, the attack at its start (the receivers at their targets,
    facing the ball, with ``at_targets``), the defenders in a neutral line in front of
    their area with the goalie on its line."""
    b = np.array([float(ball[0]), float(ball[1])])
    concrete = plan.for_ball(b)
    yellow = FreeKickAttack(concrete, np.random.default_rng(0)).initial_pose()
    if at_targets:
        for k, r in enumerate(RECEIVERS):
            tx, ty = concrete.targets[k]
            yellow[r] = (tx, ty, math.atan2(b[1] - ty, b[0] - tx))
    blue = np.zeros((6, 3))
    blue[:, 0] = 3.6
    blue[:, 1] = np.linspace(-1.5, 1.5, 6)
    blue[0] = (4.3, 0.0, math.pi)
    z = np.zeros((N_ROBOTS, 3))
    return Snapshot(0.0, np.r_[yellow, blue], z, np.array([b[0], b[1], 0.0]), np.zeros(3))


def _settle(defense, start: Snapshot) -> tuple[Snapshot, object]:
    """The defenders moved onto their own targets (``SETTLE_PASSES`` decisions, no
    jitter) from ``start``: the settled world and the last decision, made on it."""
    yellow, blue = start.robot_pose[:6].copy(), start.robot_pose[6:].copy()
    zeros = np.zeros((N_ROBOTS, 3))
    for _ in range(SETTLE_PASSES):
        snap = Snapshot(0.0, np.r_[yellow, blue], zeros, start.ball_pos, np.zeros(3))
        dec = defense.assign(snap, False)
        for i, a in dec.assignments.items():
            blue[i - 6] = a.target
    return Snapshot(0.0, np.r_[yellow, blue], zeros, start.ball_pos, np.zeros(3)), dec


def settled_decision(
    defense: str, plan, ball: Sequence[float], at: str = "setup", pass_score: str = HEURISTIC
) -> dict:
    """The defense's decision against the plan's receivers standing at their setup points
    (``at="setup"``) or at their targets (``"targets"``), the kicker behind the ball; the
    defenders settled on their own targets as the episode's start settles them. For
    ``"targets"`` also the receiver the kicker would pick then, rating its passes with
    ``pass_score`` (a registered name; one that draws, such as ``uniform``, is started
    with seed 0)."""
    if at not in ("setup", "targets"):
        raise UserError(f"settled decision at {at!r}: choose 'setup' or 'targets'")
    settled, dec = _settle(make_defense(defense), setup_snapshot(plan, ball, at == "targets"))
    marks, order, blockers = decision_marks(dec)
    out = {"blockers": blockers, "marks": _join(marks), "threats": _join(order)}
    if at == "targets":
        scorer = as_pass_score(pass_score)
        if scorer is not None:
            scorer = scorer.start_episode(np.random.default_rng(0))
        concrete = plan.for_ball(np.array([float(ball[0]), float(ball[1])]))
        choice = choose_receiver(settled, RECEIVERS, concrete.targets, pass_score=scorer)
        out["receiver"] = "" if choice is None else int(choice.robot)
    return out


def flight_marking(defense: str, plan, ball: Sequence[float], fraction: float = 0.5) -> dict:
    """Whether the defense marks the pass's receiver while the ball is in flight.

    The receivers stand at their targets, the defense is settled against them before the
    kick; then the ball is put ``fraction`` of the way to the receiver the kicker picks,
    moving toward it at the pass speed (kicked). Returns the receiver, whether it was
    marked before the kick and whether it is marked in flight. No physics: the decision
    logic alone, on the state the defense would see."""
    b = np.array([float(ball[0]), float(ball[1])])
    concrete = plan.for_ball(b)
    dfn = make_defense(defense)
    settled, dec = _settle(dfn, setup_snapshot(plan, b))
    before, _, _ = decision_marks(dec)
    choice = choose_receiver(settled, RECEIVERS, concrete.targets)
    if choice is None:
        return {"receiver": None, "marked_before": False, "marked_in_flight": False}
    d = choice.point - b
    p = b + fraction * d
    v = d / max(float(np.hypot(*d)), 1e-9) * choice.pass_speed
    flight = Snapshot(
        0.1, settled.robot_pose, settled.robot_vel, np.array([p[0], p[1], 0.0]),
        np.array([v[0], v[1], 0.0]),
    )  # fmt: skip
    during, _, _ = decision_marks(dfn.assign(flight, True))
    return {
        "receiver": int(choice.robot),
        "marked_before": choice.robot in before,
        "marked_in_flight": choice.robot in during,
    }
