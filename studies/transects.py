"""Reward transects: where along a line of free-kick spots a plan's reward jumps, and why.

The truth maps are rough at the 0.5 m scale (issue 16): a free kick's outcome
should change smoothly with the ball unless a rule of the simulated game
switches there. This module looks for those switches two ways:

* **static decisions** (no physics, any resolution): the defense settled
  against the plan's setup and against its targets, as the episode's start
  settles it, at every point of a fine line. What is logged is what a
  threshold would flip: how many blockers, which attackers are marked, the
  threat order, and which receiver the kicker would pick at the targets.
* **simulated transects**: kicks at every point of the line with **common
  random numbers** (the same seeds at every point and for every plan), so that
  neighbouring points are paired and a threshold shows as a jump in
  deterministic decisions. Per kick: the reward, the outcome and the failed
  phase (``info["phase"]``), the receiver and pass point, and the defense's
  role assignment at the end of the setup and at the kick, recovered by
  replaying a fresh defense over the recorded frames with the episode's own
  latency (checked against the recording's role labels, ``roles_match``).

The kick table is appended and flushed kick by kick, seed-major (every point
has the same number of kicks at any moment), so an interrupted run keeps its
kicks and resumes.
"""

from __future__ import annotations

import csv
import math
import os
import signal
import sys
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from fkmujoco.errors import UserError
from fkmujoco.game.episode import PASS_TERMS
from fkmujoco.game.pass_scores import HEURISTIC, as_pass_score, pass_score_name
from fkmujoco.geometry import is_legal_free_kick_spot

SETTLE_FRAME_TIME = 0.5
"""s: the setup decision is read at the last frame of the setup (episode.SETTLE_TIME)."""


@dataclass(frozen=True)
class Line:
    """A straight line of spots: ``axis`` varies from ``start`` to ``stop`` by ``step``,
    the other coordinate is ``fixed``. Illegal spots are dropped."""

    name: str
    axis: str  # "x" or "y"
    fixed: float
    start: float
    stop: float
    step: float

    def points(self, step: float | None = None) -> np.ndarray:
        if self.axis not in ("x", "y"):
            raise UserError(f"transect {self.name!r}: axis {self.axis!r} must be 'x' or 'y'")
        h = self.step if step is None else step
        if not h > 0:
            raise UserError(f"transect {self.name!r}: step {h!r} must be > 0")
        vals = np.round(np.arange(self.start, self.stop + 1e-9, h), 6)
        pts = [(v, self.fixed) if self.axis == "x" else (self.fixed, v) for v in vals]
        return np.array([p for p in pts if is_legal_free_kick_spot(p)], dtype=float)


DEFAULT_LINES = (
    Line("y=1.0", "x", 1.0, 0.5, 3.3, 0.2),
    Line("x=2.0", "y", 2.0, 0.5, 2.5, 0.2),
)
"""Through the suspected switching lines: along x at y = 1.0 crosses the x = 2.5 edge of the
two-blocker region the code gives (defense-sources.md) and the x = 1.5 one the docstring
says; along y at x = 2.0 crosses its y = 1.0 edge and the documented y = 1.5 one."""
DEFAULT_PLANS = ("fk1", "fk4")
"""The plans that are best at the most spots of the committed truth maps (fk1 against Time,
fk4 against Angle and Combined): the roughness of the best-plan map is theirs."""
DEFAULT_DEFENSES = ("time", "angle", "combined")

FINE_LINES = (Line("y=1.0-fine", "x", 1.0, 0.5, 3.0, 0.25),)
"""The fine transect (issue 16, item 1: +-0.05 a point), chosen 2026-12-17 before any of
its kicks: along x at y = 1.0, the line that crosses the second blocker's switch (at
x = 1.85 for fk1 against Time, settled statically on the audited game) and the most
receiver switches of the coarse run (``static.csv``), at 0.25 m, the issue's
coarsest step (10 legal points; x = 3.0 is too near the defense area): the budget of
one session after the variants' maps (about 45 core-minutes) affords one line, one
plan and one defense at this precision."""
FINE_SECOND_AXIS = Line("x=2.0-fine", "y", 2.0, 0.5, 2.5, 0.25)
"""The fine transect's second axis (``--line x=2.0-fine``), chosen 2026-12-17 before any of
its kicks: along y at x = 2.0, the coarse transects' other line, through the second
blocker's switch (two blockers up to y = 1.0, one from y = 1.25 on the audited game,
settled statically) and a switch of the kicker's receiver for both plans against every
defense, at the same 0.25 m step (9 legal points). It crosses the first line at
(2.0, 1.0), where the same seeds replay the same kicks."""
FINE_PLANS = ("fk1",)
"""The best plan at the most spots of the committed map against Time (runs/paper)."""
FINE_DEFENSES = ("time",)
"""The hardest defense here, and the one the paper's learner nearly solved."""
FINE_REPS = 384
"""Kicks a point for a 95 % half-width of 0.05 at a goal rate of 0.5:
1.96^2 x 0.25 / 0.05^2 = 384. Seed-major, so a stopped run has as many at every point."""
FINE_SEED = 1
"""Not the coarse run's 0: its seeds would replay the coarse kicks where points coincide."""

TRANSECT_FIELDS_V1 = (
    "defense", "plan", "line", "x", "y", "rep", "seed", "reward", "outcome", "phase",
    "receiver", "pass_x", "pass_y", "kick_time", "latency", "blockers_setup", "marks_setup",
    "blockers_kick", "marks_kick", "threats_kick", "roles_match", "wall_seconds",
)  # fmt: skip
"""The table before the pass terms were logged (runs/diagnostics/transects): read, its
rows' pass terms empty."""
TRANSECT_FIELDS = (
    TRANSECT_FIELDS_V1[:-1] + tuple(f"pass_{t}" for t in PASS_TERMS) + ("wall_seconds",)
)


def transect_seed(base: int, rep: int) -> int:
    """Common random numbers: one seed per repetition, the same at every point and plan."""
    return int(np.random.SeedSequence([base, 16, rep]).generate_state(1)[0])


# ------------------------------------------------------------------ decisions
def _marks(decision) -> tuple[list[int], list[int], int]:
    """(marked yellow robots sorted, threat order, blockers) of a defense decision."""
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
    from fkmujoco.game.defenses import make_defense
    from fkmujoco.state import Snapshot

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
            marks, _, blockers = _marks(dec)
            out.update(blockers_setup=blockers, marks_setup=_join(marks))
            setup_done = True
        if not kick_done and kicked:
            marks, order, blockers = _marks(dec)
            out.update(blockers_kick=blockers, marks_kick=_join(marks), threats_kick=_join(order))
            kick_done = True
    for key in ("blockers_setup", "marks_setup", "blockers_kick", "marks_kick", "threats_kick"):
        out.setdefault(key, "")
    return out


def settled_decision(
    defense: str, plan, ball: Sequence[float], at: str = "setup", pass_score: str = HEURISTIC
) -> dict:
    """The defense's decision against the plan's receivers standing at their setup points
    (``at="setup"``) or at their targets (``"targets"``), the kicker behind the ball; the
    defenders settled on their own targets as the episode's start settles them (two
    passes, no jitter). For ``"targets"`` also the receiver the kicker would pick then,
    rating its passes with ``pass_score`` (a registered name; one that draws, such as
    ``uniform``, is started with seed 0)."""
    from fkmujoco.constants import N_ROBOTS
    from fkmujoco.game.attack import RECEIVERS, FreeKickAttack
    from fkmujoco.game.defenses import make_defense
    from fkmujoco.game.receiver_choice import choose_receiver
    from fkmujoco.state import Snapshot

    b = np.array([float(ball[0]), float(ball[1])])
    concrete = plan.for_ball(b)
    attack = FreeKickAttack(concrete, np.random.default_rng(0))
    yellow = attack.initial_pose()
    if at == "targets":
        for k, r in enumerate(RECEIVERS):
            tx, ty = concrete.targets[k]
            yellow[r] = (tx, ty, math.atan2(b[1] - ty, b[0] - tx))
    elif at != "setup":
        raise UserError(f"settled decision at {at!r}: choose 'setup' or 'targets'")
    blue = np.zeros((6, 3))
    blue[:, 0] = 3.6
    blue[:, 1] = np.linspace(-1.5, 1.5, 6)
    blue[0] = (4.3, 0.0, math.pi)
    ball3 = np.array([b[0], b[1], 0.0])
    dfn = make_defense(defense)
    zeros = np.zeros((N_ROBOTS, 3))
    for _ in range(3):
        snap = Snapshot(0.0, np.r_[yellow, blue], zeros, ball3, np.zeros(3))
        dec = dfn.assign(snap, False)
        for i, a in dec.assignments.items():
            blue[i - 6] = a.target
    marks, order, blockers = _marks(dec)
    out = {"blockers": blockers, "marks": _join(marks), "threats": _join(order)}
    if at == "targets":
        snap = Snapshot(0.0, np.r_[yellow, blue], zeros, ball3, np.zeros(3))
        scorer = as_pass_score(pass_score)
        if scorer is not None:
            scorer = scorer.start_episode(np.random.default_rng(0))
        choice = choose_receiver(snap, RECEIVERS, concrete.targets, pass_score=scorer)
        out["receiver"] = "" if choice is None else int(choice.robot)
    return out


def setup_snapshot(plan, ball: Sequence[float], at_targets: bool = True):
    """The world before the kick, as the decision logic sees it with no physics: the
    ball resting at ``ball``, the attack at its start (the receivers at their targets,
    facing the ball, with ``at_targets``), the defenders in a neutral line in front of
    their area with the goalie on its line."""
    from fkmujoco.constants import N_ROBOTS
    from fkmujoco.game.attack import RECEIVERS, FreeKickAttack
    from fkmujoco.state import Snapshot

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


def flight_marking(defense: str, plan, ball: Sequence[float], fraction: float = 0.5) -> dict:
    """Whether the defense marks the pass's receiver while the ball is in flight.

    The receivers stand at their targets, the defense is settled against them before the
    kick; then the ball is put ``fraction`` of the way to the receiver the kicker picks,
    moving toward it at the pass speed (kicked). Returns the receiver, whether it was
    marked before the kick and whether it is marked in flight. No physics: the decision
    logic alone, on the state the defense would see."""
    from fkmujoco.constants import N_ROBOTS
    from fkmujoco.game.attack import RECEIVERS
    from fkmujoco.game.defenses import make_defense
    from fkmujoco.game.receiver_choice import choose_receiver
    from fkmujoco.state import Snapshot

    b = np.array([float(ball[0]), float(ball[1])])
    concrete = plan.for_ball(b)
    start = setup_snapshot(plan, b)
    yellow, blue = start.robot_pose[:6].copy(), start.robot_pose[6:].copy()
    zeros = np.zeros((N_ROBOTS, 3))
    ball3 = start.ball_pos
    dfn = make_defense(defense)
    for _ in range(3):
        dec = dfn.assign(Snapshot(0.0, np.r_[yellow, blue], zeros, ball3, np.zeros(3)), False)
        for i, a in dec.assignments.items():
            blue[i - 6] = a.target
    before, _, _ = _marks(dec)
    snap = Snapshot(0.0, np.r_[yellow, blue], zeros, ball3, np.zeros(3))
    choice = choose_receiver(snap, RECEIVERS, concrete.targets)
    if choice is None:
        return {"receiver": None, "marked_before": False, "marked_in_flight": False}
    d = choice.point - b
    p = b + fraction * d
    v = d / max(float(np.hypot(*d)), 1e-9) * choice.pass_speed
    flight = Snapshot(
        0.1, np.r_[yellow, blue], zeros, np.array([p[0], p[1], 0.0]), np.array([v[0], v[1], 0.0])
    )
    during, _, _ = _marks(dfn.assign(flight, True))
    return {
        "receiver": int(choice.robot),
        "marked_before": choice.robot in before,
        "marked_in_flight": choice.robot in during,
    }


def static_lines(
    lines: Sequence[Line],
    plans: Sequence[str],
    defenses: Sequence[str],
    step: float,
    pass_score: str = HEURISTIC,
) -> list[dict]:
    """Settled decisions (setup and targets) along every line at ``step``: no physics.
    The receiver at the targets is the one ``pass_score`` picks."""
    from fkmujoco.game.plans import default_plans, get_plan

    plan_set = default_plans()
    rows = []
    for line in lines:
        for p in line.points(step):
            for d in defenses:
                for pid in plans:
                    plan = get_plan(plan_set, pid)
                    s = settled_decision(d, plan, p, "setup")
                    t = settled_decision(d, plan, p, "targets", pass_score)
                    rows.append(
                        {
                            "line": line.name, "x": float(p[0]), "y": float(p[1]),
                            "defense": d, "plan": pid,
                            "blockers_setup": s["blockers"], "marks_setup": s["marks"],
                            "threats_setup": s["threats"],
                            "blockers_targets": t["blockers"], "marks_targets": t["marks"],
                            "threats_targets": t["threats"], "receiver_targets": t["receiver"],
                        }
                    )  # fmt: skip
    return rows


# ------------------------------------------------------------------ kicks
_WORKER: dict = {}


def _init_worker(pass_score: str = HEURISTIC) -> None:
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    from fkmujoco.game.plans import default_plans
    from fkmujoco.physics.simulator import Simulator

    _WORKER.update(sim=Simulator(), plans=default_plans(), pass_score=pass_score)


def play_transect_kick(task: tuple[str, str, str, float, float, int, int]) -> dict:
    """One transect kick (defense, plan, line, x, y, rep, seed) as its row of the table."""
    from fkmujoco.game.episode import run_episode

    if not _WORKER:
        _init_worker()
    defense, plan, line, x, y, rep, seed = task
    res = run_episode(
        plan,
        defense,
        (x, y),
        seed,
        plans=_WORKER["plans"],
        sim=_WORKER["sim"],
        record=True,
        pass_score=_WORKER["pass_score"],
    )
    info = res.info
    log = replay_defense(res.trace, defense)
    pp = info["pass_point"]
    return {
        "defense": defense, "plan": plan, "line": line, "x": x, "y": y, "rep": rep,
        "seed": seed, "reward": info["reward"], "outcome": info["outcome"],
        "phase": info["phase"], "receiver": "" if info["receiver"] is None else info["receiver"],
        "pass_x": "" if pp is None else round(pp[0], 4),
        "pass_y": "" if pp is None else round(pp[1], 4),
        "kick_time": "" if info["kick_time"] is None else round(info["kick_time"], 4),
        "latency": info["defense_latency_frames"], **log,
        **{f"pass_{t}": "" if info[f"pass_{t}"] is None else round(info[f"pass_{t}"], 5)
           for t in PASS_TERMS},
        "wall_seconds": round(info["wall_seconds"], 4),
    }  # fmt: skip


def _key(r: dict) -> tuple:
    return (r["defense"], r["plan"], r["line"], round(float(r["x"]), 6),
            round(float(r["y"]), 6), int(r["rep"]))  # fmt: skip


def read_transect_kicks(path: Path) -> list[dict]:
    """Finished rows of a (possibly interrupted) transect table; a torn last line is dropped."""
    if not path.exists():
        return []
    with open(path, newline="") as fh:
        reader = csv.DictReader(fh)
        head = None if reader.fieldnames is None else tuple(reader.fieldnames)
        if head not in (TRANSECT_FIELDS, TRANSECT_FIELDS_V1):
            raise UserError(f"{path}: not a transect table of this version (header differs)")
        rows = [r for r in reader if None not in r.values() and r["wall_seconds"] not in ("",)]
    for r in rows:
        for f in TRANSECT_FIELDS:
            r.setdefault(f, "")  # a V1 table's rows: no pass terms
        r["x"], r["y"], r["rep"], r["reward"] = (
            float(r["x"]),
            float(r["y"]),
            int(r["rep"]),
            int(r["reward"]),
        )
    return rows


def transect_tasks(
    lines: Sequence[Line], plans: Sequence[str], defenses: Sequence[str], reps: int, seed: int
) -> list[tuple]:
    """Every kick, seed-major: repetition r of every point comes before repetition r + 1."""
    return [
        (d, p, line.name, float(pt[0]), float(pt[1]), rep, transect_seed(seed, rep))
        for rep in range(reps)
        for d in defenses
        for p in plans
        for line in lines
        for pt in line.points()
    ]


def run_transects(
    out_dir: str | Path,
    reps: int,
    lines: Sequence[Line] = DEFAULT_LINES,
    plans: Sequence[str] = DEFAULT_PLANS,
    defenses: Sequence[str] = DEFAULT_DEFENSES,
    seed: int = 0,
    workers: int = 1,
    pass_score: str = HEURISTIC,
) -> Path:
    """Play every missing transect kick into ``out_dir/kicks.csv`` (resumable), the kicker
    rating its passes with ``pass_score`` (a registered name). A score other than the
    default is recorded in ``out_dir/transect.json``, and a run that would resume a
    table with another score is refused: one table, one kicker."""
    if reps < 1:
        raise UserError(f"reps {reps} must be >= 1")
    if workers < 1:
        raise UserError(f"workers {workers} must be >= 1")
    pass_score = pass_score_name(pass_score)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    _check_kicker(out, pass_score)
    table = out / "kicks.csv"
    done = read_transect_kicks(table)
    have = {_key(r) for r in done}
    with open(table.with_suffix(".tmp"), "w", newline="") as fh:
        w = csv.DictWriter(fh, TRANSECT_FIELDS)
        w.writeheader()
        w.writerows(done)
    table.with_suffix(".tmp").replace(table)
    keys = ("defense", "plan", "line", "x", "y", "rep")
    tasks = [
        t for t in transect_tasks(lines, plans, defenses, reps, seed)
        if _key(dict(zip(keys, t[:6], strict=True))) not in have
    ]  # fmt: skip
    from fkmujoco.experiments.runner import LocalBackend

    backend = LocalBackend(workers)
    with open(table, "a", newline="") as fh:
        writer = csv.DictWriter(fh, TRANSECT_FIELDS)
        try:
            for n, row in enumerate(
                backend.run(_init_worker, (pass_score,), play_transect_kick, tasks), 1
            ):
                writer.writerow(row)
                fh.flush()
                if n % 50 == 0:
                    print(f"transects: {len(have) + n} kicks", file=sys.stderr, flush=True)
        finally:
            backend.close()
    return table


def transect_pass_score(out_dir: str | Path) -> str:
    """The pass score a transect table was played with (``transect.json``; none: the
    default)."""
    import json

    f = Path(out_dir) / "transect.json"
    if not f.exists():
        return HEURISTIC
    try:
        return str(json.loads(f.read_text())["pass_score"])
    except (ValueError, KeyError, TypeError):
        raise UserError(f"{f}: not a transect settings file (no pass_score)") from None


def _check_kicker(out: Path, pass_score: str) -> None:
    import json

    have = transect_pass_score(out)
    if (out / "kicks.csv").exists() and have != pass_score:
        raise UserError(
            f"{out}: its kicks were played with pass score {have!r}, not {pass_score!r}"
        )
    if pass_score != HEURISTIC:
        (out / "transect.json").write_text(json.dumps({"pass_score": pass_score}) + "\n")


def main(argv: Sequence[str] | None = None) -> None:
    """``python -m fkmujoco.experiments.transects OUT REPS [WORKERS] [--fine]
    [--pass-score NAME]``: the default transects, or with ``--fine`` the fine one (FINE_*;
    its design's REPS is FINE_REPS), with its settled decisions every 0.05 m in
    ``OUT/static.csv``; the kicker rates its passes with NAME (default: heuristic).
    ``python -m fkmujoco.experiments.transects OUT --report FIGDIR [--against OTHER]``:
    the summary and figures of OUT's kicks, and their comparison with OTHER's
    (:func:`report_transects`)."""
    try:
        _main(list(sys.argv[1:] if argv is None else argv))
    except UserError as e:  # one line, no traceback
        raise SystemExit(f"transects: {e}") from None


def _main(args: list[str]) -> None:
    if len(args) in (3, 5) and args[1] == "--report":
        if len(args) == 5 and args[3] != "--against":
            raise SystemExit(
                "usage: python -m fkmujoco.experiments.transects OUT --report FIGDIR"
                " [--against OTHER_OUT]"
            )
        print(report_transects(args[0], args[2], args[4] if len(args) == 5 else None))
        return
    usage = (
        "usage: python -m fkmujoco.experiments.transects OUT REPS [WORKERS] [--fine"
        " [--cell PLAN/DEFENSE] [--line NAME]] [--pass-score NAME]"
    )
    fine = "--fine" in args
    args = [a for a in args if a != "--fine"]
    score, cell, lines = HEURISTIC, None, None
    for opt in ("--pass-score", "--cell", "--line"):
        if opt in args:
            i = args.index(opt)
            if i + 1 >= len(args):
                raise SystemExit(usage)
            if opt == "--pass-score":
                score = pass_score_name(args[i + 1])
            elif opt == "--cell":
                cell = fine_cell(args[i + 1])
            else:
                lines = (fine_line(args[i + 1]),)
            del args[i : i + 2]
    if len(args) not in (2, 3) or ((cell is not None or lines is not None) and not fine):
        raise SystemExit(usage)
    try:
        reps, workers = int(args[1]), int(args[2]) if len(args) == 3 else 1
    except ValueError:
        raise UserError(f"REPS and WORKERS must be integers, not {' '.join(args[1:])!r}") from None
    if not fine:
        run_transects(args[0], reps, workers=workers, pass_score=score)
        return
    plans, defenses = ((cell[0],), (cell[1],)) if cell else (FINE_PLANS, FINE_DEFENSES)
    lines = lines or FINE_LINES
    out = Path(args[0])
    out.mkdir(parents=True, exist_ok=True)
    _check_kicker(out, score)
    write_static(out / "static.csv", static_lines(lines, plans, defenses, 0.05, score))
    run_transects(out, reps, lines, plans, defenses, FINE_SEED, workers, score)


def fine_line(name: str) -> Line:
    """The fine transect's line called ``name`` (FINE_LINES and FINE_SECOND_AXIS), or a
    UserError naming it and the choices."""
    known = {line.name: line for line in (*FINE_LINES, FINE_SECOND_AXIS)}
    if name not in known:
        raise UserError(f"fine transect line {name!r} is not one of {', '.join(known)}")
    return known[name]


def fine_cell(text: str) -> tuple[str, str]:
    """``PLAN/DEFENSE`` (a plan of the draft set, a registered defense) for another cell of
    the fine transect, or a UserError naming it."""
    from fkmujoco.game.defenses.registry import defense_name
    from fkmujoco.game.plans import default_plans, get_plan

    plan, sep, defense = str(text).partition("/")
    if not sep:
        raise UserError(f"fine transect cell {text!r} must be PLAN/DEFENSE, e.g. fk4/angle")
    return get_plan(default_plans(), plan.strip()).id, defense_name(defense.strip())


def write_static(path: Path, rows: Sequence[dict]) -> None:
    """Write settled-decision rows into ``path``, keeping the rows already there of the
    other (line, defense, plan) cells, so that cells run one after another share one
    ``static.csv``."""
    cells = {(r["line"], r["defense"], r["plan"]) for r in rows}
    kept: list[dict] = []
    if path.exists():
        with open(path, newline="") as fh:
            kept = [
                r for r in csv.DictReader(fh) if (r["line"], r["defense"], r["plan"]) not in cells
            ]
    with open(path, "w", newline="") as fh:
        w = csv.DictWriter(fh, list(rows[0]))
        w.writeheader()
        w.writerows(kept)
        w.writerows(rows)


# ------------------------------------------------------------------ analysis
Z95 = 1.96
DECISIONS = ("blockers_setup", "marks_setup", "blockers_kick", "marks_kick", "receiver")
RULE_OF = {
    "blockers_setup": "second angle blocker (defenses.second_blocker_angle, from x^b)",
    "blockers_kick": "second angle blocker (defenses.second_blocker_angle, from x^b)",
    "marks_setup": "threat ranking and marking (the defense's measure, markers on the top threats)",
    "marks_kick": "threat ranking and marking at the kick",
    "receiver": "the kicker's receiver choice (receiver_choice.choose_receiver, CHOICE_MARGIN)",
}


def _axis(line: str) -> str:
    """The coordinate that varies along a line named "y=..." (x varies) or "x=..."."""
    return "x" if line.startswith("y") else "y"


def _groups(rows: Sequence[dict]) -> dict[tuple, dict[float, dict[int, dict]]]:
    """rows by (defense, plan, line) -> position along the line -> rep -> row."""
    out: dict = {}
    for r in rows:
        pos = float(r[_axis(r["line"])])
        out.setdefault((r["defense"], r["plan"], r["line"]), {}).setdefault(pos, {})[
            int(r["rep"])
        ] = r
    return out


def _modal(values: Sequence) -> object:
    """The most frequent value; ties go to the smallest (deterministic, unlike a set's order)."""
    return min(sorted(set(values), key=str), key=lambda v: -values.count(v))


def _mean_ci(v: Sequence[float]) -> tuple[float, float]:
    a = np.asarray(v, dtype=float)
    if len(a) < 2:
        return (float(a.mean()) if len(a) else float("nan")), float("nan")
    return float(a.mean()), float(Z95 * a.std(ddof=1) / math.sqrt(len(a)))


def _step_by_change(
    at_a: dict, at_b: dict, common: Sequence, diff: Sequence[float]
) -> dict[str, dict[str, dict]]:
    """The paired step split by whether decision ``k`` changed in the pair: the mean
    difference (95 % half-width, pairs) of the pairs where it changed and of those where it
    stayed. A step made by a switching rule sits in the changed pairs (the same-decision
    pairs near 0); one made by the play's geometry shows in both alike."""
    out: dict = {}
    for k in DECISIONS:
        flags = [str(at_a[c][k]) != str(at_b[c][k]) for c in common]
        out[k] = {}
        for label, want in (("changed", True), ("same", False)):
            v = [d for d, f in zip(diff, flags, strict=True) if f == want]
            m, h = _mean_ci(v)
            out[k][label] = {"mean_diff": round(m, 4) if v else None,
                             "ci95": round(h, 4) if len(v) > 1 else None, "n": len(v)}  # fmt: skip
    return out


def summarize_transects(rows: Sequence[dict], static: Sequence[dict] = ()) -> dict:
    """Per (defense, plan, line): the goal rate at each point with its 95 % half-width, the
    modal decisions, and for each pair of neighbouring points the paired reward
    difference (same seeds), the share of paired kicks whose decisions differ, and the
    step split by whether each decision changed (:func:`_step_by_change`), with
    the rule that makes each decision. Also the static decision switches along the line,
    and the failed phase per defense."""
    out: dict = {"series": {}, "phases": {}, "half_widths": []}
    for (d, p, line), by_pos in sorted(_groups(rows).items()):
        pos = sorted(by_pos)
        points = []
        for x in pos:
            reps = by_pos[x]
            rew = [r["reward"] for r in reps.values()]
            m, h = _mean_ci(rew)
            out["half_widths"].append(h)
            modal = {}
            for k in DECISIONS:
                vals = [str(r[k]) for r in reps.values()]
                top = _modal(vals)
                modal[k] = {"value": top, "share": round(vals.count(top) / len(vals), 3)}
            points.append(
                {"at": x, "n": len(rew), "goal_rate": round(m, 4), "ci95": round(h, 4),
                 "modal": modal}
            )  # fmt: skip
        steps = []
        for a, b in zip(pos[:-1], pos[1:], strict=True):
            common = sorted(set(by_pos[a]) & set(by_pos[b]))
            diff = [by_pos[b][k]["reward"] - by_pos[a][k]["reward"] for k in common]
            m, h = _mean_ci(diff)
            changed = {
                k: round(
                    float(np.mean([str(by_pos[a][c][k]) != str(by_pos[b][c][k]) for c in common])),
                    3,
                )
                for k in DECISIONS
            }
            steps.append(
                {"from": a, "to": b, "n": len(common), "paired_diff": round(m, 4),
                 "ci95": round(h, 4), "decision_changed": changed,
                 "by_change": _step_by_change(by_pos[a], by_pos[b], common, diff)}
            )  # fmt: skip
        sw = []
        st = [s for s in static if s["defense"] == d and s["plan"] == p and s["line"] == line]
        ax = _axis(line)
        for s0, s1 in zip(st[:-1], st[1:], strict=False):
            for k in ("blockers_setup", "marks_setup", "marks_targets", "receiver_targets"):
                if s0[k] != s1[k]:
                    sw.append({"at": float(s1[ax]), "decision": k, "from": s0[k], "to": s1[k]})
        out["series"][f"{d}/{p}/{line}"] = {"points": points, "steps": steps, "static_switches": sw}
    for d in sorted({r["defense"] for r in rows}):
        ph = [r["phase"] for r in rows if r["defense"] == d]
        out["phases"][d] = {k: round(ph.count(k) / len(ph), 3) for k in sorted(set(ph))}
        out["phases"][d]["kicks"] = len(ph)
    hw = [h for h in out["half_widths"] if math.isfinite(h)]
    out["half_width_median"] = round(float(np.median(hw)), 3) if hw else None
    out.pop("half_widths")
    out["blocker_boundary"] = blocker_boundary(rows, static)
    out["discordance"] = discordance(rows)
    return out


IDENTITY_FIELDS = (
    "seed",
    "reward",
    "outcome",
    "phase",
    "receiver",
    "kick_time",
    "pass_x",
    "pass_y",
)
"""What two kicks of the same point and seed must share to count as the same episode."""


def shared_point_identity(rows: Sequence[dict]) -> dict:
    """Where two lines meet, the same (defense, plan, point, repetition) is played once per
    line with the same seed: per (defense, plan, point) the repetitions played on more
    than one line and how many of them came out the same episode (``IDENTITY_FIELDS``).
    On one machine every one must; across CPUs the chaotic kick may not
    (docs/reproduction.md)."""
    by: dict[tuple, dict[str, list[dict]]] = {}
    for r in rows:
        pt = (r["defense"], r["plan"], round(float(r["x"]), 6), round(float(r["y"]), 6))
        by.setdefault(pt, {}).setdefault(str(r["rep"]), []).append(r)
    out = {}
    for (d, p, x, y), reps in sorted(by.items()):
        multi = [v for v in reps.values() if len({str(r["line"]) for r in v}) > 1]
        if not multi:
            continue
        same = sum(
            all(str(r[f]) == str(v[0][f]) for r in v for f in IDENTITY_FIELDS) for v in multi
        )
        out[f"{d}/{p}/({x:g}, {y:g})"] = {"repetitions": len(multi), "identical": same}
    return out


def discordance(rows: Sequence[dict]) -> dict:
    """How often two kicks with the same seed at neighbouring points end differently
    (one scores, the other not), split by what changed between them: nothing of the
    logged decisions, or the receiver, the marks at the kick, the blockers. Pooled over
    every (defense, plan, line). If the decisions' switches are what makes the map rough,
    kicks whose decisions agree end alike more often than kicks whose decisions differ."""
    counts: dict[str, list[int]] = {}
    for by_pos in _groups(rows).values():
        pos = sorted(by_pos)
        for a, b in zip(pos[:-1], pos[1:], strict=True):
            for k in set(by_pos[a]) & set(by_pos[b]):
                ra, rb = by_pos[a][k], by_pos[b][k]
                differ = int(ra["reward"] != rb["reward"])
                changed = [c for c in ("receiver", "marks_kick", "blockers_kick")
                           if str(ra[c]) != str(rb[c])]  # fmt: skip
                keys = ["any"] if not changed else [f"{c} changed" for c in changed]
                if not changed:
                    keys = ["no decision changed"]
                for key in keys:
                    counts.setdefault(key, []).append(differ)
    out = {}
    for key, v in sorted(counts.items()):
        m, h = _mean_ci(v)
        out[key] = {"p_outcomes_differ": round(m, 3), "ci95": round(h, 3), "pairs": len(v)}
    return out


def blocker_boundary(rows: Sequence[dict], static: Sequence[dict]) -> dict:
    """The reward on either side of the second blocker's switch, paired by seed and pooled
    over plans and defenses: the last simulated point with one blocker against the first
    with two (statically settled), per line. Pooling is what gives the power that one
    point's few kicks cannot."""
    by = _groups(rows)
    diffs: dict[str, list[float]] = {}
    for (d, p, line), by_pos in by.items():
        ax = _axis(line)
        st = {
            float(s[ax]): int(s["blockers_setup"])
            for s in static
            if s["defense"] == d and s["plan"] == p and s["line"] == line
        }
        pos = sorted(by_pos)
        for a, b in zip(pos[:-1], pos[1:], strict=True):
            na, nb = st.get(round(a, 6)), st.get(round(b, 6))
            if na is None or nb is None or na == nb:
                continue
            one, two = (a, b) if na == 1 else (b, a)
            common = set(by_pos[one]) & set(by_pos[two])
            diffs.setdefault(line, []).extend(
                by_pos[two][k]["reward"] - by_pos[one][k]["reward"] for k in common
            )
    out = {}
    for line, v in diffs.items():
        m, h = _mean_ci(v)
        out[line] = {"two_minus_one_blocker": round(m, 4), "ci95": round(h, 4), "pairs": len(v)}
    allv = [x for v in diffs.values() for x in v]
    if allv:
        m, h = _mean_ci(allv)
        out["pooled"] = {"two_minus_one_blocker": round(m, 4), "ci95": round(h, 4),
                         "pairs": len(allv)}  # fmt: skip
    return out


def plot_transects(
    rows: Sequence[dict], static: Sequence[dict], out_dir: str | Path, suffix: str = ""
) -> list[Path]:
    """One PNG per line, ``transect_<line><suffix>.png``: goal rate (95 % bars) along it, a
    panel per defense and plan (a grid of defenses by plans when the line has every pair,
    else one column of the pairs it has), the static switches of the defense's decisions
    as vertical lines (blockers bold, marks thin) and the modal receiver of the simulated
    kicks as the marker's number."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    summary = summarize_transects(rows, static)["series"]
    lines = sorted({k.split("/")[2] for k in summary})
    defenses = sorted({k.split("/")[0] for k in summary}, key=DEFAULT_DEFENSES.index)
    plans = sorted({k.split("/")[1] for k in summary})
    paths = []
    for line in lines:
        pairs = [(d, p) for d in defenses for p in plans if f"{d}/{p}/{line}" in summary]
        if len(pairs) == len(defenses) * len(plans):
            shape = (len(defenses), len(plans))
            where = {(d, p): (i, j) for i, d in enumerate(defenses) for j, p in enumerate(plans)}
        else:
            shape = (len(pairs), 1)
            where = {dp: (i, 0) for i, dp in enumerate(pairs)}
        fig, axes = plt.subplots(
            *shape, figsize=(max(9.0, 5.5 * shape[1]), 1.0 + 2.8 * shape[0]),
            sharex=True, sharey=True, squeeze=False,
        )  # fmt: skip
        for (d, p), (i, j) in where.items():
            ax = axes[i, j]
            s = summary[f"{d}/{p}/{line}"]
            xs = [pt["at"] for pt in s["points"]]
            ys = [pt["goal_rate"] for pt in s["points"]]
            es = [pt["ci95"] for pt in s["points"]]
            ax.errorbar(xs, ys, yerr=es, fmt="o-", ms=4, capsize=2, lw=1)
            for pt in s["points"]:
                ax.annotate(
                    str(pt["modal"]["receiver"]["value"]), (pt["at"], pt["goal_rate"]),
                    textcoords="offset points", xytext=(0, 6), fontsize=6, ha="center",
                )  # fmt: skip
            for sw in s["static_switches"]:
                if sw["decision"] == "blockers_setup":
                    ax.axvline(sw["at"] - 0.025, color="C3", lw=2, alpha=0.7)
                elif sw["decision"] == "marks_setup":
                    ax.axvline(sw["at"] - 0.025, color="C2", lw=0.8, alpha=0.6)
                elif sw["decision"] == "marks_targets":
                    ax.axvline(sw["at"] - 0.025, color="C1", lw=0.8, ls=":", alpha=0.8)
                elif sw["decision"] == "receiver_targets":
                    ax.axvline(sw["at"] - 0.025, color="C7", lw=0.8, ls="--", alpha=0.8)
            n = min(pt["n"] for pt in s["points"])
            ax.set_title(f"{d}, {p} (n >= {n} a point)", fontsize=9)
            ax.set_ylim(-0.05, 1.05)
            ax.grid(alpha=0.3)
            axes[i, 0].set_ylabel("goal rate")
        for j in range(shape[1]):
            axes[-1, j].set_xlabel(f"{_axis(line)} (m) along {line}")
        fig.suptitle(
            f"Transect {line}: same seeds at every point; red = second blocker switches,\n"
            "green = marks at setup, orange dotted = marks at targets, grey dashed = receiver at "
            "targets; numbers = modal receiver",
            fontsize=9,
        )
        fig.tight_layout()
        path = Path(out_dir) / f"transect_{line.replace('=', '')}{suffix}.png"
        fig.savefig(path, dpi=100)
        plt.close(fig)
        paths.append(path)
    return paths


def grid_neighbours(rows: Sequence[dict], defense: str, step: float = 0.5) -> dict:
    """The committed truth study's kicks (``kicks.csv`` rows) at neighbouring grid spots
    ``step`` apart, same plan: how much the goal rate changes between them, split by
    whether the modal receiver is the same at both and whether the number of blockers
    (settled from x^b, :func:`settled_decision`) is, and whether any settled decision
    (blockers, marks at setup and at the targets, the receiver at the targets) is. Noise
    alone gives a mean absolute change of about sqrt(2 p (1-p) / n) sqrt(2/pi); the table
    reports that too, so a
    category's excess over it is the map's own change."""
    from fkmujoco.game.plans import default_plans, get_plan

    cells: dict[tuple, list[dict]] = {}
    for r in rows:
        cells.setdefault((r["plan"], round(float(r["x"]), 3), round(float(r["y"]), 3)), []).append(
            r
        )
    plan_set = default_plans()
    static: dict[tuple, tuple] = {}
    stats: dict[str, list[tuple[float, float]]] = {}

    def decisions(p: str, s: tuple) -> tuple:
        """(blockers, marks at setup, marks at targets, receiver at targets), settled."""
        if (p, s) not in static:
            plan = get_plan(plan_set, p)
            a, b = settled_decision(defense, plan, s), settled_decision(defense, plan, s, "targets")
            static[(p, s)] = (a["blockers"], a["marks"], b["marks"], b["receiver"])
        return static[(p, s)]

    def repairs(p: str, s: tuple) -> tuple:
        """Which plan points the ball's position pushes out (Plan.for_ball's repairs)."""
        notes = get_plan(plan_set, p).for_ball(np.array(s)).adjustments
        return tuple(sorted(n.split(" moved")[0] for n in notes))

    for (p, x, y), a in cells.items():
        for dx, dy in ((step, 0.0), (0.0, step)):
            b = cells.get((p, round(x + dx, 3), round(y + dy, 3)))
            if b is None:
                continue
            da, db = decisions(p, (x, y)), decisions(p, (round(x + dx, 3), round(y + dy, 3)))
            ra = float(np.mean([k["reward"] for k in a]))
            rb = float(np.mean([k["reward"] for k in b]))
            pbar = 0.5 * (ra + rb)
            noise = math.sqrt(pbar * (1 - pbar) * (1 / len(a) + 1 / len(b))) * math.sqrt(
                2 / math.pi
            )
            rec_a = [k["receiver"] for k in a]
            rec_b = [k["receiver"] for k in b]
            same_rec = _modal(rec_a) == _modal(rec_b)
            same_blk = da[0] == db[0]
            for key in (
                "all",
                "same modal receiver" if same_rec else "modal receiver differs",
                "same blockers" if same_blk else "blockers differ",
                "no settled decision differs" if da == db else "a settled decision differs",
                "same plan repairs"
                if repairs(p, (x, y)) == repairs(p, (round(x + dx, 3), round(y + dy, 3)))
                else "plan repairs differ",
            ):
                stats.setdefault(key, []).append((abs(ra - rb), noise))
    out = {}
    for key, v in sorted(stats.items()):
        d = np.array(v)
        out[key] = {
            "pairs": len(d),
            "mean_abs_change": round(float(d[:, 0].mean()), 4),
            "noise_expectation": round(float(d[:, 1].mean()), 4),
            "ci95": round(float(Z95 * d[:, 0].std(ddof=1) / math.sqrt(len(d))), 4)
            if len(d) > 1
            else None,
        }
    return out


MIN_SPLIT = 20
"""Kicks a receiver needs at a point to be reported (a 95 % half-width of about 0.2)."""


def receiver_split(rows: Sequence[dict]) -> dict:
    """The goal rate at each point split by the receiver the kicker chose, per (defense,
    plan, line). Where the choice varies between seeds at one point, a receiver scoring
    clearly more than the other says the pass score misranks them there: the switch of
    an argmax changes the reward only if its score is not calibrated (docs/diagnostics.md).
    Receivers chosen in fewer than ``MIN_SPLIT`` kicks of a point are left out."""
    out: dict = {}
    for (d, p, line), by_pos in sorted(_groups(rows).items()):
        pts = []
        for x in sorted(by_pos):
            reps = list(by_pos[x].values())
            split = {}
            for rec in sorted({str(r["receiver"]) for r in reps}):
                rew = [r["reward"] for r in reps if str(r["receiver"]) == rec]
                if len(rew) >= MIN_SPLIT:
                    m, h = _mean_ci(rew)
                    split[rec or "none"] = {"n": len(rew), "goal_rate": round(m, 4),
                                            "ci95": round(h, 4)}  # fmt: skip
            pts.append({"at": x, "n": len(reps), "receivers": split})
        out[f"{d}/{p}/{line}"] = pts
    return out


def compare_transects(rows: Sequence[dict], base: Sequence[dict]) -> dict:
    """Two transect tables of the same lines and seeds (two kickers, say) kick for kick,
    per (defense, plan, line): at every point the paired difference ``rows - base`` of
    the reward (same repetition, so the same seed) with its 95 % half-width and the share
    of pairs that end with the same reward and go to the same receiver; and for each
    table how rough the series is: how many steps between neighbouring points exceed
    their own paired 95 % interval, and the mean absolute step."""
    mine, theirs = summarize_transects(rows)["series"], summarize_transects(base)["series"]
    ga, gb = _groups(rows), _groups(base)
    out: dict = {}
    for key in sorted(set(ga) & set(gb)):
        pts = []
        for x in sorted(set(ga[key]) & set(gb[key])):
            a, b = ga[key][x], gb[key][x]
            common = sorted(set(a) & set(b))
            m, h = _mean_ci([a[k]["reward"] - b[k]["reward"] for k in common])
            pts.append({
                "at": x, "n": len(common), "paired_diff": round(m, 4), "ci95": round(h, 4),
                "same_reward": round(float(np.mean([a[k]["reward"] == b[k]["reward"]
                                                    for k in common])), 3),
                "same_receiver": round(float(np.mean([str(a[k]["receiver"]) == str(b[k]["receiver"])
                                                      for k in common])), 3),
            })  # fmt: skip
        name = "/".join(key)
        out[name] = {"points": pts}
        for label, series in (("rows", mine), ("base", theirs)):
            steps = series[name]["steps"]
            out[name][label] = {
                "steps": len(steps),
                "steps_beyond_ci": sum(abs(t["paired_diff"]) > t["ci95"] for t in steps),
                "mean_abs_step": round(float(np.mean([abs(t["paired_diff"]) for t in steps])), 4)
                if steps else None,
            }  # fmt: skip
    return out


def plot_transect_pair(
    rows: Sequence[dict], base: Sequence[dict], labels: tuple[str, str], path: str | Path
) -> Path:
    """One PNG: the goal rate along each line of both tables (95 % bars), a panel per
    (defense, plan, line) they share, with the modal receiver of each as the number at
    its marker."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    series = [summarize_transects(t)["series"] for t in (rows, base)]
    keys = sorted(set(series[0]) & set(series[1]))
    if not keys:
        raise UserError("the two transect tables share no line, plan and defense")
    fig, axes = plt.subplots(len(keys), 1, figsize=(8.0, 1.2 + 3.0 * len(keys)), squeeze=False)
    for ax, key in zip(axes[:, 0], keys, strict=True):
        for i, (s, label) in enumerate(zip(series, labels, strict=True)):
            pts = s[key]["points"]
            xs = [pt["at"] + (0.01 if i else -0.01) for pt in pts]
            ys = [pt["goal_rate"] for pt in pts]
            ax.errorbar(xs, ys, yerr=[pt["ci95"] for pt in pts], fmt="o-" if i == 0 else "s--",
                        ms=4, capsize=2, lw=1, color=f"C{i}", label=label)  # fmt: skip
            for x, y, pt in zip(xs, ys, pts, strict=True):
                ax.annotate(str(pt["modal"]["receiver"]["value"]), (x, y), color=f"C{i}",
                            textcoords="offset points", xytext=(0, 6 if i == 0 else -11),
                            fontsize=6, ha="center")  # fmt: skip
        d, p, line = key.split("/")
        ax.set_title(f"{d}, {p}, {line}: same seeds in both", fontsize=9)
        ax.set_xlabel(f"{_axis(line)} (m)")
        ax.set_ylabel("goal rate")
        ax.set_ylim(-0.05, 1.05)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="lower right")
    fig.suptitle("Transects of two kickers (numbers: modal receiver)", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return Path(path)


def report_transects(
    out_dir: str | Path, fig_dir: str | Path, against: str | Path | None = None
) -> Path:
    """``out_dir/summary.json`` (:func:`summarize_transects`, :func:`receiver_split` and
    :func:`pass_calibration` of ``out_dir/kicks.csv`` and ``static.csv``) and the
    figures into ``fig_dir``. With ``against`` (another transect folder of the same
    lines and seeds), also :func:`compare_transects` of the two under ``against`` and
    their figure, ``transect-<score>-vs-<its score>.png``. A table played with another
    pass score than the default names its figures ``transect_<line>-<score>.png``."""
    import json

    out = Path(out_dir)
    rows = read_transect_kicks(out / "kicks.csv")
    if not rows:
        raise UserError(f"{out / 'kicks.csv'}: no transect kicks to report")
    static: list[dict] = []
    if (out / "static.csv").exists():
        with open(out / "static.csv", newline="") as fh:
            static = list(csv.DictReader(fh))
    score = transect_pass_score(out)
    summary = summarize_transects(rows, static)
    summary["receiver_split"] = receiver_split(rows)
    summary["pass_calibration"] = pass_calibration(rows)
    summary["pass_score"] = score
    summary["cells"] = cell_summaries(rows, static)
    summary["shared_points"] = shared_point_identity(rows)
    Path(fig_dir).mkdir(parents=True, exist_ok=True)
    if against is not None:
        base = read_transect_kicks(Path(against) / "kicks.csv")
        if not base:
            raise UserError(f"{Path(against) / 'kicks.csv'}: no transect kicks to compare with")
        their = transect_pass_score(against)
        summary["against"] = {"root": str(against), "pass_score": their,
                              "series": compare_transects(rows, base)}  # fmt: skip
        plot_transect_pair(
            rows, base, (score, their), Path(fig_dir) / f"transect-{score}-vs-{their}.png"
        )
    (out / "summary.json").write_text(json.dumps(summary, indent=1) + "\n")
    plot_transects(rows, static, fig_dir, "" if score == HEURISTIC else f"-{score}")
    return out / "summary.json"


def cell_summaries(rows: Sequence[dict], static: Sequence[dict]) -> dict:
    """The pooled measures (:func:`blocker_boundary`, :func:`discordance`,
    :func:`pass_calibration`) of each (defense, plan) cell alone, keyed ``defense/plan``:
    pooling helps the coarse transects' few kicks a point, but a fine transect's cells
    are each large enough to answer by itself, and a cell's answer should not change
    when another cell joins the table."""
    out = {}
    for d, p in sorted({(r["defense"], r["plan"]) for r in rows}):
        mine = [r for r in rows if r["defense"] == d and r["plan"] == p]
        st = [s for s in static if s["defense"] == d and s["plan"] == p]
        out[f"{d}/{p}"] = {
            "kicks": len(mine),
            "blocker_boundary": blocker_boundary(mine, st),
            "discordance": discordance(mine),
            "pass_calibration": pass_calibration(mine),
        }
    return out


CALIBRATION_BINS = 5
"""Quantile bins of the committed pass score in :func:`pass_calibration`."""


def _factors(r: dict) -> dict[str, float]:
    """The pass score's four factors (receiver_choice's formula) from a row's terms. An
    empty margin was infinite: +inf (no defender near the path) if the score is positive,
    -inf (the ball never arrives) if it is 0."""
    from fkmujoco.game.receiver_choice import ANGLE_HALF, SHOT_SCALE, TIME_SCALE, _sigmoid

    def sig(v: str) -> float:
        if v == "":
            return 1.0 if float(r["pass_score"]) > 0 else 0.0
        return float(_sigmoid(np.array(float(v) / TIME_SCALE)))

    a = float(r["pass_open_angle"])
    return {
        "lane": sig(r["pass_lane"]),
        "slack": sig(r["pass_slack"]),
        "angle": a / (a + ANGLE_HALF),
        "shot": math.exp(-float(r["pass_shot_distance"]) / SHOT_SCALE),
    }


def roc_auc(y: np.ndarray, s: np.ndarray) -> float:
    """ROC AUC of score ``s`` for binary ``y`` (Mann-Whitney, ties counted half): the
    same number as ``sklearn.metrics.roc_auc_score`` (a test holds it to that), without
    its per-call validation, which a bootstrap of a thousand calls would pay for."""
    from scipy.stats import rankdata

    pos = y == 1
    n1, n0 = int(pos.sum()), int((~pos).sum())
    ranks = rankdata(s)
    return float((ranks[pos].sum() - n1 * (n1 + 1) / 2) / (n1 * n0))


def _auc_ci(y: np.ndarray, s: np.ndarray, seed: int = 0, n_boot: int = 1000) -> dict:
    """:func:`roc_auc` of score ``s`` for outcome ``y`` with a 95 % bootstrap interval."""
    if len(set(y.tolist())) < 2:
        return {"auc": None, "ci95": None, "n": len(y)}
    rng = np.random.default_rng(seed)
    boots = []
    for _ in range(n_boot):
        i = rng.integers(0, len(y), len(y))
        if 0 < y[i].sum() < len(i):
            boots.append(roc_auc(y[i], s[i]))
    lo, hi = np.percentile(boots, [2.5, 97.5])
    return {"auc": round(roc_auc(y, s), 4),
            "ci95": [round(float(lo), 4), round(float(hi), 4)], "n": len(y)}  # fmt: skip


def pass_calibration(rows: Sequence[dict]) -> dict:
    """How well the committed pass's score predicts the kick's outcome, over the rows that
    log it (a pass was committed). A calibrated score makes an argmax's switches smooth in
    reward (both options equally good where they swap); an uninformative one makes them
    coin flips. Reports the score's ROC AUC for a goal and for the pass phase succeeding
    (``phase`` not ``pass``), each factor's AUC for a goal, and the goal rate in
    ``CALIBRATION_BINS`` quantile bins of the score; also ``score - runner_up`` (how
    close the choice was) against the goal rate."""
    got = [r for r in rows if r.get("pass_score", "") not in ("", None)]
    if not got:
        return {"kicks": 0}
    y = np.array([int(r["reward"]) for r in got])
    passed = np.array([int(r["phase"] != "pass") for r in got])
    s = np.array([float(r["pass_score"]) for r in got])
    fac = [_factors(r) for r in got]
    out: dict = {
        "kicks": len(got),
        "goal_rate": round(float(y.mean()), 4),
        "score_auc_goal": _auc_ci(y, s),
        "score_auc_pass": _auc_ci(passed, s),
        "factor_auc_goal": {k: _auc_ci(y, np.array([f[k] for f in fac])) for k in fac[0]},
        "bins": [],
    }
    edges = np.quantile(s, np.linspace(0, 1, CALIBRATION_BINS + 1))
    which = np.clip(np.searchsorted(edges, s, side="right") - 1, 0, CALIBRATION_BINS - 1)
    for b in range(CALIBRATION_BINS):
        sel = which == b
        if sel.any():
            m, h = _mean_ci(y[sel].tolist())
            out["bins"].append({"score_from": round(float(edges[b]), 4),
                                "score_to": round(float(edges[b + 1]), 4),
                                "mean_score": round(float(s[sel].mean()), 4), "n": int(sel.sum()),
                                "goal_rate": round(m, 4), "ci95": round(h, 4)})  # fmt: skip
    ru = np.array(
        [np.nan if r["pass_runner_up"] == "" else float(r["pass_runner_up"]) for r in got]
    )
    close = np.isfinite(ru)
    if close.any():
        gap = s[close] - ru[close]
        out["gap_auc_goal"] = _auc_ci(y[close], gap)
        out["gap_median"] = round(float(np.median(gap)), 4)
        out["kept_below_runner_up"] = round(float(np.mean(gap < 0)), 4)
    return out


if __name__ == "__main__":
    main()
