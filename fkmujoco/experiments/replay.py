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
"""

from __future__ import annotations

import json
import random
import statistics
import time
from dataclasses import asdict, dataclass
from pathlib import Path

from fkmujoco.errors import UserError
from fkmujoco.experiments.progress import progress_bar
from fkmujoco.experiments.runner import Backend, LocalBackend
from fkmujoco.experiments.truth import init_worker, play_kick, read_kicks
from fkmujoco.game.pass_scores import HEURISTIC, PASS_SCORES
from fkmujoco.provenance import differences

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

    @property
    def identical(self) -> int:
        return self.replayed - len(self.differing)

    def as_json(self) -> dict:
        return {**asdict(self), "identical": self.identical}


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


def replay_study(
    folder: str | Path,
    kicks: int = 100,
    seed: int = 0,
    workers: int = 1,
    progress: bool = False,
    backend: Backend | None = None,
) -> ReplayReport:
    """Replay ``kicks`` kicks drawn (by ``seed``) from the study in ``folder``."""
    out = Path(folder)
    conf_path, table = out / "truth.json", out / "kicks.csv"
    if not conf_path.is_file() or not table.is_file():
        raise UserError(f"{folder!r} is not a truth study folder (needs truth.json and kicks.csv)")
    if isinstance(kicks, bool) or not isinstance(kicks, int) or kicks < 1:
        raise UserError(f"--kicks {kicks!r} must be a whole number >= 1")
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise UserError(f"--seed {seed!r} must be a whole number >= 0")
    runner = backend or LocalBackend(workers)
    try:
        conf = json.loads(conf_path.read_text())
        defense, plans_file = conf["defense"], conf.get("plans_file")
        pass_score = PASS_SCORES.key(conf.get("pass_score", HEURISTIC))
        recorded = conf.get("environment")
    except (ValueError, KeyError, TypeError, AttributeError, UnicodeDecodeError) as exc:
        raise UserError(f"{conf_path}: not a truth study configuration ({exc})") from None
    rows = read_kicks(table)
    if not rows:
        raise UserError(f"{table} has no finished kick to replay")
    chosen = random.Random(seed).sample(rows, min(kicks, len(rows)))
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
    return ReplayReport(
        str(folder), defense, len(rows), len(results), differing,
        statistics.median(speeds), speeds[len(speeds) // 10], workers, wall,
        None if recorded is None else differences(recorded),
    )  # fmt: skip
