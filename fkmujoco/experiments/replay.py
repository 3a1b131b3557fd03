"""Replay kicks of a finished truth study and check that they come out the same.

Every kick of a study is fixed by its seed (:func:`~fkmujoco.experiments.truth.kick_seed`),
so the same code, plans and defense must play it to the same reward, outcome,
kick time and end time, bit for bit (the table keeps Python's shortest exact
repr of each time). A kick that differs means that something under it changed:
the code, MuJoCo, numpy, or the machine's floating point. This is how a speed
change that claims to leave episodes alone is checked against the study it
would otherwise have to rerun, and how a user checks that a machine
reproduces the committed figures. The replay's own speed (sim-time / wall-time
per kick, per worker) is reported too: with ``workers`` equal to the cores it
is the per-core speed under the study's load.

Elsewhere (another CPU, or other versions than the study's ``truth.json`` records,
:func:`~fkmujoco.provenance.same_physics`) kicks are not expected to replay bit for
bit, and the replay also answers whether the study reproduces within noise: the
replayed goal rates per (plan, spot) against the study's
(:mod:`fkmujoco.experiments.agreement`). ``per_cell`` replays that many kicks of every
cell, for a test with power in each.
"""

from __future__ import annotations

import json
import random
import time
from dataclasses import asdict, dataclass
from pathlib import Path
from statistics import median

from fkmujoco.errors import UserError
from fkmujoco.experiments.agreement import Agreement, agreement
from fkmujoco.experiments.progress import progress_bar
from fkmujoco.experiments.runner import Backend, LocalBackend
from fkmujoco.experiments.truth import init_worker, kick_key, play_kick, read_kicks
from fkmujoco.game.pass_scores import HEURISTIC, PASS_SCORES
from fkmujoco.game.plan_sets import is_plan_set
from fkmujoco.provenance import differences, environment, same_physics

COMPARED = ("reward", "outcome", "kick_time", "end_time", "receiver", "violations")
"""The kick table's fields a replay must reproduce exactly (wall time aside)."""


@dataclass
class ReplayReport:
    """What ``fkmujoco replay --json`` prints (with ``identical``)."""

    folder: str
    defense: str
    kicks_in_study: int
    replayed: int
    differing: list[dict]
    """One entry per kick that came out differently: its place, then ``study`` and
    ``replay`` values of the fields that differ."""
    sim_over_wall_per_kick_median: float
    """Of the replayed kicks, each on one worker (warmed up)."""
    sim_over_wall_per_kick_p10: float
    workers: int
    wall_seconds: float
    environment_differences: list[str] | None = None
    """What differs between the study's recorded environment and this one
    (``provenance.differences``); None when the study recorded none."""
    same_physics: bool = True
    """Whether the study was made on this CPU model and these versions, so that every
    kick must replay bit for bit (:func:`~fkmujoco.provenance.same_physics`)."""
    agreement: Agreement | None = None
    """The statistical comparison, made elsewhere or when asked for."""
    environment: dict | None = None
    """Where the replay ran (``provenance.environment``)."""

    @property
    def identical(self) -> int:
        return self.replayed - len(self.differing)

    def as_json(self) -> dict:
        out = {**asdict(self), "identical": self.identical}
        if self.agreement is not None:
            out["agreement"] = self.agreement.as_json()
        return out


def _init_replay_worker(
    defense: str, plans_file: str | None, warm_up: tuple, pass_score: str = HEURISTIC
) -> None:
    """The study's worker, warmed up by one kick (loading the compiled kernels takes
    about a second, which would otherwise count against each worker's first kick)."""
    init_worker(defense, plans_file, None, pass_score)
    play_kick(warm_up)


def _text(v: object) -> str:
    """A value as the kick table writes it (None as an empty cell)."""
    return "" if v is None else str(v)


def study_plans(plans_file: str | None, conf: dict, folder: Path) -> str | None:
    """The study's plans as this process finds them: a relative plan file is relative to
    the folder the study was run from (recorded in its environment), else to the study
    folder or the current one; a UserError naming it when none holds it."""
    if plans_file is None or is_plan_set(plans_file) or Path(plans_file).is_absolute():
        return plans_file
    ran_in = (conf.get("environment") or {}).get("cwd")
    bases = [Path(ran_in)] if isinstance(ran_in, str) else []
    for base in (*bases, folder, Path.cwd()):
        if (base / plans_file).is_file():
            return str(base / plans_file)
    where = f"the folder it was run from ({ran_in}), " if bases else ""
    raise UserError(
        f"{folder / 'truth.json'}: its plans file {plans_file!r} is found neither in "
        f"{where}the study folder nor here; run the replay from the folder the study "
        "was run from"
    )


def _sample(rows: list[dict], kicks: int, per_cell: int | None, seed: int) -> list[dict]:
    """``kicks`` kicks drawn from the study, or ``per_cell`` of every (plan, spot)."""
    rng = random.Random(seed)
    if per_cell is None:
        return rng.sample(rows, min(kicks, len(rows)))
    cells: dict[tuple, list[dict]] = {}
    for r in rows:
        cells.setdefault(kick_key(r["plan"], r["x"], r["y"], 0)[:3], []).append(r)
    out = []
    for key in sorted(cells):
        out += rng.sample(cells[key], min(per_cell, len(cells[key])))
    return out


def replay_study(
    folder: str | Path,
    kicks: int = 100,
    seed: int = 0,
    workers: int = 1,
    progress: bool = False,
    backend: Backend | None = None,
    per_cell: int | None = None,
    statistics: bool | None = None,
) -> ReplayReport:
    """Replay ``kicks`` kicks drawn (by ``seed``) from the study in ``folder`` (or
    ``per_cell`` kicks of each (plan, spot)). ``statistics``: compare the goal rates
    statistically (None: when the study was made on another CPU or versions)."""
    out = Path(folder)
    conf_path, table = out / "truth.json", out / "kicks.csv"
    if not conf_path.is_file() or not table.is_file():
        raise UserError(f"{folder!r} is not a truth study folder (needs truth.json and kicks.csv)")
    if isinstance(kicks, bool) or not isinstance(kicks, int) or kicks < 1:
        raise UserError(f"--kicks {kicks!r} must be a whole number >= 1")
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise UserError(f"--seed {seed!r} must be a whole number >= 0")
    if per_cell is not None and (
        isinstance(per_cell, bool) or not isinstance(per_cell, int) or per_cell < 1
    ):
        raise UserError(f"--per-cell {per_cell!r} must be a whole number >= 1")
    try:
        conf = json.loads(conf_path.read_text())
        defense, plans_file = conf["defense"], conf.get("plans_file")
        pass_score = PASS_SCORES.key(conf.get("pass_score", HEURISTIC))
        recorded = conf.get("environment")
        plans_file = study_plans(plans_file, conf, out)
    except (ValueError, KeyError, TypeError, AttributeError, UnicodeDecodeError) as exc:
        raise UserError(f"{conf_path}: not a truth study configuration ({exc})") from None
    from fkmujoco.game.plans import load_plans

    load_plans(plans_file)  # a plan file that does not load is one line, before any worker
    same = recorded is not None and same_physics(recorded)
    rows = read_kicks(table)
    if not rows:
        raise UserError(f"{table} has no finished kick to replay")
    runner = backend or LocalBackend(workers)
    chosen = _sample(rows, kicks, per_cell, seed)
    tasks = [(r["plan"], r["x"], r["y"], r["rep"], int(r["seed"])) for r in chosen]
    t0 = time.perf_counter()
    by_task: dict[tuple, dict] = {}
    bar = progress_bar(len(tasks), f"replay {defense}", "kick", progress)
    try:
        init_args = (defense, plans_file, tasks[0], pass_score)
        for row in runner.run(_init_replay_worker, init_args, play_kick, tasks):
            by_task[(row["plan"], row["x"], row["y"], row["rep"], row["seed"])] = row
            bar.update(1)
    finally:
        bar.close()
    results = [by_task[t] for t in tasks]
    wall = time.perf_counter() - t0
    differing, speeds = [], []
    for old, new in zip(chosen, results, strict=True):
        diff = {f: {"study": old[f], "replay": _text(new[f])} for f in COMPARED}
        diff = {f: d for f, d in diff.items() if _text(d["study"]) != d["replay"]}
        if diff:
            where = {k: old[k] for k in ("plan", "x", "y", "rep", "seed")}
            differing.append({**where, **diff})
        speeds.append(new["sim_seconds"] / max(new["wall_seconds"], 1e-9))
    speeds.sort()
    compared = None
    if statistics or (statistics is None and not same):
        compared = agreement(
            (old["plan"], old["x"], old["y"], old["reward"], new["reward"])
            for old, new in zip(chosen, results, strict=True)
        )
    return ReplayReport(
        str(folder), defense, len(rows), len(results), differing,
        median(speeds), speeds[len(speeds) // 10], workers, wall,
        None if recorded is None else differences(recorded), same, compared, environment(),
    )  # fmt: skip
