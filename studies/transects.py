"""Reward transects, the runner: kicks along lines of free-kick spots, with the
defense's decisions logged kick by kick (the report is :mod:`studies.transect_report`).

The truth maps are rough at the 0.5 m scale (issue 16): a free kick's outcome
should change smoothly with the ball unless a rule of the simulated game
switches there. The transects look for those switches two ways:

* **static decisions** (no physics, any resolution): the defense settled
  against the plan's setup and against its targets, as the episode's start
  settles it, at every point of a fine line (:mod:`fkmujoco.game.static_decisions`).
  What is logged is what a threshold would flip: how many blockers, which
  attackers are marked, the threat order, and which receiver the kicker would
  pick at the targets.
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

    python -m studies.transects OUT REPS [--workers N] [--pass-score NAME]
    python -m studies.transects OUT REPS --fine [--cell PLAN/DEFENSE] [--line NAME]
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import signal
import sys
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from fkmujoco.errors import UserError
from fkmujoco.game.episode import PASS_TERMS
from fkmujoco.game.pass_scores import HEURISTIC, PASS_SCORES
from fkmujoco.game.static_decisions import replay_defense, settled_decision
from fkmujoco.geometry import is_legal_free_kick_spot
from fkmujoco.values import argument
from studies._cli import run_study, study_parser, whole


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
    limit: int | None = None,
) -> Path:
    """Play every missing transect kick into ``out_dir/kicks.csv`` (resumable), the kicker
    rating its passes with ``pass_score`` (a registered name). A score other than the
    default is recorded in ``out_dir/transect.json``, and a run that would resume a
    table with another score is refused: one table, one kicker. ``limit`` plays only
    the design's first kicks (a quick check; a later run without it completes them)."""
    if reps < 1:
        raise UserError(f"reps {reps} must be >= 1")
    if workers < 1:
        raise UserError(f"workers {workers} must be >= 1")
    pass_score = PASS_SCORES.key(pass_score)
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
        t for t in transect_tasks(lines, plans, defenses, reps, seed)[:limit]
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
    f = Path(out_dir) / "transect.json"
    if not f.exists():
        return HEURISTIC
    try:
        return str(json.loads(f.read_text())["pass_score"])
    except (ValueError, KeyError, TypeError):
        raise UserError(f"{f}: not a transect settings file (no pass_score)") from None


def _check_kicker(out: Path, pass_score: str) -> None:
    have = transect_pass_score(out)
    if (out / "kicks.csv").exists() and have != pass_score:
        raise UserError(
            f"{out}: its kicks were played with pass score {have!r}, not {pass_score!r}"
        )
    if pass_score != HEURISTIC:
        (out / "transect.json").write_text(json.dumps({"pass_score": pass_score}) + "\n")


def run_fine(
    out_dir: str | Path,
    reps: int = FINE_REPS,
    workers: int = 1,
    pass_score: str = HEURISTIC,
    cell: tuple[str, str] | None = None,
    lines: Sequence[Line] = FINE_LINES,
    limit: int | None = None,
) -> Path:
    """The fine transect (``FINE_*``; another ``cell`` PLAN, DEFENSE or line joins the same
    table): its settled decisions every 0.05 m into ``out_dir/static.csv``, then its
    kicks (:func:`run_transects`)."""
    plans, defenses = ((cell[0],), (cell[1],)) if cell else (FINE_PLANS, FINE_DEFENSES)
    pass_score = PASS_SCORES.key(pass_score)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    _check_kicker(out, pass_score)
    write_static(out / "static.csv", static_lines(lines, plans, defenses, 0.05, pass_score))
    return run_transects(out, reps, lines, plans, defenses, FINE_SEED, workers, pass_score, limit)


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
    from fkmujoco.game.defenses.registry import DEFENSES
    from fkmujoco.game.plans import default_plans, get_plan

    plan, sep, defense = str(text).partition("/")
    if not sep:
        raise UserError(f"fine transect cell {text!r} must be PLAN/DEFENSE, e.g. fk4/angle")
    return get_plan(default_plans(), plan.strip()).id, DEFENSES.key(defense.strip())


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


def build_parser() -> argparse.ArgumentParser:
    p = study_parser("studies.transects", __doc__)
    p.add_argument("out", metavar="OUT", help="the transect folder (kicks.csv; resumed)")
    p.add_argument(
        "reps",
        metavar="REPS",
        type=whole(1),
        help=f"kicks a point (the fine transect's design: {FINE_REPS})",
    )
    p.add_argument("--workers", type=whole(1), default=1, help="processes")
    p.add_argument(
        "--fine",
        action="store_true",
        help="the fine transect (FINE_*), with its settled decisions every 0.05 m "
        "in OUT/static.csv",
    )
    p.add_argument(
        "--cell",
        metavar="PLAN/DEFENSE",
        type=argument(fine_cell),
        help="another cell of the fine transect (needs --fine)",
    )
    p.add_argument(
        "--line",
        metavar="NAME",
        type=argument(fine_line),
        help="another line of the fine transect (needs --fine): "
        + ", ".join(line.name for line in (*FINE_LINES, FINE_SECOND_AXIS)),
    )
    p.add_argument(
        "--pass-score",
        metavar="NAME",
        type=argument(PASS_SCORES.key),
        default=HEURISTIC,
        help="the kicker's pass score (a registered name)",
    )
    p.add_argument(
        "--limit",
        metavar="N",
        type=whole(1),
        default=None,
        help="play only the design's first N kicks (a quick check)",
    )
    return p


def _run(a: argparse.Namespace) -> None:
    if (a.cell is not None or a.line is not None) and not a.fine:
        raise UserError("--cell and --line choose a cell or line of the fine transect: add --fine")
    if a.fine:
        lines = (a.line,) if a.line is not None else FINE_LINES
        print(run_fine(a.out, a.reps, a.workers, a.pass_score, a.cell, lines, a.limit))
    else:
        print(run_transects(a.out, a.reps, workers=a.workers, pass_score=a.pass_score,
                            limit=a.limit))  # fmt: skip


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m studies.transects``: the default transects, or the fine one."""
    return run_study(build_parser(), _run, argv)


if __name__ == "__main__":
    raise SystemExit(main())
