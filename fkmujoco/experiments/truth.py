"""True expected reward per plan: many simulated kicks on a grid, modelled with a GP.

The paper "ran extensive simulation free kicks from a fine grid of
locations x^b, and used GPs to model the expected reward", about 1000 kicks
per plan. Here every (plan, spot, repetition) is one seeded episode; the
table of kicks (``kicks.csv``) is appended and flushed kick by kick, so an
interrupted study loses no finished kick and, run again with the same
options, resumes where it stopped without repeating one. The map
(``map.csv``, the learner's ``x,y,plan,reward`` format) is the GP posterior
mean at the grid points; ``map_fine.csv`` the same on a 0.1 m grid for
figures; ``empirical.csv`` the raw goal rate per (spot, plan) with its count.

The folder is checked before a kick is added (:mod:`fkmujoco.experiments.truth_folder`:
kicks without their ``truth.json``, of another plan definition or seed, duplicated or
conflicting are refused), every file but the append-only table is written atomically
(:mod:`fkmujoco.files`), and a run that has nothing to play changes no file.
"""

from __future__ import annotations

import contextlib
import csv
import json
import os
import signal
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from fkmujoco.errors import UserError
from fkmujoco.experiments.grids import FINE_STEP, image_grid
from fkmujoco.experiments.progress import progress_bar
from fkmujoco.experiments.runner import Backend, LocalBackend, default_workers, make_backend
from fkmujoco.experiments.store import (
    IGNORED,
    FolderLock,
    Table,
    check_clean_tree,
    check_physics,
    keep_earlier,
    prepare_folder,
    record_of,
    write_config,
)
from fkmujoco.experiments.truth_config import TruthConfig
from fkmujoco.experiments.truth_folder import (
    check_record,
    check_recorded_before_hashes,
    check_rows,
    kick_key,
    kick_seed,
    seed_indices,
)
from fkmujoco.files import atomic_files
from fkmujoco.game.pass_scores import HEURISTIC
from fkmujoco.learning.reward_map import RewardMap

if TYPE_CHECKING:
    from fkmujoco.game.plans import Plan

KICK_FIELDS = (
    "plan",
    "x",
    "y",
    "rep",
    "seed",
    "reward",
    "outcome",
    "phase",
    "kick_time",
    "end_time",
    "receiver",
    "violations",
    "double_touch",
    "min_defender_distance",
    "sim_seconds",
    "wall_seconds",
    "worker_versions",
)
"""``worker_versions``: empty, or (with ``--allow-mixed``: a Ray study, or a study
resumed under another physics than it was made with) the versions and CPU of the
process that played the kick (``provenance.worker_versions``)."""
LEGACY_KICK_FIELDS = (
    tuple(f for f in KICK_FIELDS if f not in ("phase", "worker_versions")),
    tuple(f for f in KICK_FIELDS if f != "worker_versions"),
)
"""The table's older headers, still read (a missing field is empty): before ``phase``
(runs/paper/) and before ``worker_versions``."""


# ------------------------------------------------------------------ workers
_WORKER: dict = {}


def init_worker(
    defense: str, plans_file: str | None, record_dir: str | None, pass_score: str = HEURISTIC
) -> None:
    """Set up a study process: one simulator and the plans, kept for all its kicks
    (compiling the model per kick would cost more than most kicks). Shared with
    :mod:`fkmujoco.experiments.replay`, so that a replay plays kicks exactly as the
    study did."""
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the parent handles Ctrl-C
    from fkmujoco.game.plans import load_plans
    from fkmujoco.physics.simulator import Simulator

    _WORKER.update(
        defense=defense,
        plans=load_plans(plans_file),
        sim=Simulator(),
        record_dir=record_dir,
        pass_score=pass_score,
    )


def play_kick(task: tuple[str, float, float, int, int]) -> dict:
    """One study kick, (plan, x, y, rep, seed), as its row of the kick table."""
    return kick_result(task, **_WORKER)


def kick_result(
    task: tuple[str, float, float, int, int],
    defense: str,
    plans: list[Plan],
    sim: object,
    record_dir: str | None = None,
    pass_score: str = HEURISTIC,
) -> dict:
    """The kick ``task`` played on ``sim`` as a study worker plays it: its table row
    (and its recording in ``record_dir`` for a first repetition)."""
    from fkmujoco.game.episode import run_episode

    plan, x, y, rep, seed = task
    record = record_dir is not None and rep == 0
    res = run_episode(
        plan, defense, (x, y), seed, plans=plans, sim=sim, record=record, pass_score=pass_score
    )  # fmt: skip
    if record:
        from fkmujoco.recording.episode import write_episode_recording

        name = f"{defense}_{plan}_{x:.2f}_{y:.2f}.rrd"
        write_episode_recording(res.trace, Path(record_dir) / name)  # type: ignore[arg-type]
    return kick_row(plan, x, y, rep, seed, res.info)


def kick_row(plan: str, x: float, y: float, rep: int, seed: int, r: dict) -> dict:
    """The kick table's row (``KICK_FIELDS``) of one played kick, from its episode
    ``info`` (:func:`~fkmujoco.game.episode.run_episode`'s keys); the SSL server's free
    kicks (:mod:`fkmujoco.ssl.freekicks`) write theirs with it too."""
    dist = [v["distance"] for v in r["violations"] if v["kind"] == "defender_distance"]
    return {
        "plan": plan,
        "x": x,
        "y": y,
        "rep": rep,
        "seed": seed,
        "reward": r["reward"],
        "outcome": r["outcome"],
        "phase": r["phase"],
        "kick_time": r["kick_time"],
        "end_time": r["end_time"],
        "receiver": r["receiver"],
        "violations": ";".join(v["kind"] for v in r["violations"]),
        "double_touch": int(any(v["kind"] == "double_touch" for v in r["violations"])),
        "min_defender_distance": min(dist) if dist else "",
        "sim_seconds": round(r["sim_seconds"], 4),
        "wall_seconds": round(r["wall_seconds"], 4),
        "worker_versions": "",
    }


# ------------------------------------------------------------------ table
def _parse_kick(row: dict) -> dict:
    if row["wall_seconds"] == "":
        raise ValueError("no wall time: the row was cut short")
    row["x"], row["y"] = float(row["x"]), float(row["y"])
    row["rep"], row["reward"] = int(row["rep"]), int(row["reward"])
    return row


def kick_table(path: str | Path) -> Table:
    """The study's table of kicks, one row per finished kick (``KICK_FIELDS``)."""
    return Table(path, KICK_FIELDS, _parse_kick, legacy=LEGACY_KICK_FIELDS)


def read_kicks(path: str | Path) -> list[dict]:
    """Finished kicks of a (possibly interrupted) table; a torn last line is dropped."""
    return kick_table(path).read()


# ------------------------------------------------------------------ study
def study_config(
    cfg: TruthConfig, plans: Sequence[str | Plan], changes: Sequence[str] = ()
) -> dict:
    """What ``truth.json`` holds: the options that decide the kicks (the config's
    record, :meth:`~fkmujoco.experiments.config.Config.describe`), the plan ids, the
    hash of each plan's definition (:meth:`~fkmujoco.game.plans.Plan.digest`) and the
    environment (with the changed files of a dirty checkout, ``changes``, and the folder
    the study was run from: a relative ``--plans`` is relative to it, so ``fkmujoco
    replay`` finds the plans from anywhere). ``plans`` are the study's plans, or their
    ids in ``cfg.plans_file``."""
    from fkmujoco.game.plans import get_plan, load_plans

    if any(isinstance(p, str) for p in plans):
        known = load_plans(cfg.plans_file)
        plans = [get_plan(known, p) if isinstance(p, str) else p for p in plans]
    chosen: list[Plan] = list(plans)  # type: ignore[arg-type]
    return {
        **cfg.describe(
            plans=[p.id for p in chosen], plan_hashes={p.id: p.digest() for p in chosen}
        ),
        "environment": {**record_of(changes), "cwd": os.getcwd()},
    }


def _options(record: dict | None) -> dict | None:
    """A record without what says where it was made (to tell whether it changed)."""
    return None if record is None else {k: v for k, v in record.items() if k not in IGNORED}


def _current_summary(out: Path, rows: Sequence[dict], plans: Sequence[str]) -> dict | None:
    """The folder's summary.json when it and the maps are of exactly these kicks (then
    a run with nothing to play rewrites nothing); None when they must be made again
    (missing, of fewer kicks: a run stopped between its last kick and its maps)."""
    try:
        summary = json.loads((out / "summary.json").read_text())
    except (OSError, ValueError):
        return None
    if not isinstance(summary, dict):
        return None
    if summary.get("kicks") != len(rows) or summary.get("plans") != list(plans):
        return None
    if not all((out / name).is_file() for name in ("map.csv", "map_fine.csv", "empirical.csv")):
        return None
    return summary


def run_truth(
    cfg: TruthConfig,
    out_dir: str | Path | None = None,
    workers: int | None = None,
    progress: bool = True,
    backend: Backend | None = None,
) -> dict:
    """Play every missing kick of the study into ``out_dir`` (default ``cfg.out``),
    then model the map.

    ``workers`` (default ``cfg.workers``, else every core) and ``backend`` (default:
    the one ``cfg.backend`` names) say where the kicks run. Everything is checked
    before anything is written: the options, the git tree (``cfg.allow_dirty``), the
    folder (:mod:`fkmujoco.experiments.truth_folder`: a folder holding another study,
    or kicks that are not this study's, is refused; more kicks per plan grow it). The
    folder is locked for the run. A run with nothing to play writes nothing (the
    returned summary says ``maps_written`` False)."""
    from fkmujoco.game.plans import load_plans

    if not isinstance(cfg, TruthConfig):
        raise UserError(f"run_truth needs a TruthConfig, not {cfg!r}")
    cfg.validate()
    out_dir = out_dir if out_dir is not None else cfg.out
    if out_dir is None:
        raise UserError("no output folder: give out_dir or TruthConfig(out=...)")
    workers = workers if workers is not None else cfg.workers
    if workers is not None:
        LocalBackend(workers)  # the same check of --workers for every backend
    plan_set = load_plans(cfg.plans_file)
    plans = [p.id for p in plan_set]
    spots = cfg.spots()
    changes = check_clean_tree(cfg.allow_dirty, [out_dir], "a truth study")
    made = backend is None  # made here: its workers end with the sweep
    runner = backend or make_backend(
        cfg.backend, workers or default_workers(), cfg.address, cfg.connect_timeout,
        cfg.allow_mixed,
    )  # fmt: skip
    runner.connect()  # a cluster that does not answer: one line, before anything is written
    out = prepare_folder(out_dir)
    t0 = time.perf_counter()
    with FolderLock(out), contextlib.closing(runner) if made else contextlib.nullcontext():
        conf_path = out / "truth.json"
        table = kick_table(out / "kicks.csv")
        done = table.read()
        saved, record = check_record(conf_path, study_config(cfg, plan_set, changes), table, done)
        check_rows(table, done, cfg.seed, plans, spots, cfg.reps(), saved)
        have = {kick_key(r["plan"], r["x"], r["y"], r["rep"]) for r in done}
        index = seed_indices(plans, saved)
        tasks = [
            (p, float(s[0]), float(s[1]), rep, kick_seed(cfg.seed, index[p], si, rep))
            for rep in range(cfg.reps())
            for p in plans
            for si, s in enumerate(spots)
            if kick_key(p, s[0], s[1], rep) not in have
        ]
        mixed = check_physics(conf_path, saved, cfg.allow_mixed) if tasks else ""
        keep_earlier(record, saved, mixed)
        if saved is not None and "plan_hashes" not in saved:
            if tasks:  # kicks would be added: the plans must be those of the kicks there
                from fkmujoco.physics.simulator import Simulator

                sim = Simulator()

                def again(task: tuple) -> dict:
                    return kick_result(task, cfg.defense, plan_set, sim, None, cfg.pass_score)

                check_recorded_before_hashes(conf_path, table, done, plans, again)
            else:  # a finished study recorded before hashes: read as it is
                record = {k: v for k, v in record.items() if k != "plan_hashes"}
        if tasks or _options(record) != _options(saved):
            write_config(conf_path, record)
        rows = done
        if tasks:
            rows = _play(cfg, tasks, table, done, len(have), progress, runner, mixed)
            if made:
                runner.close()  # its workers are not needed for the maps
        summary = None if tasks else _current_summary(out, rows, plans)
        if summary is not None:
            return {**summary, "new_kicks": 0, "wall_seconds": time.perf_counter() - t0,
                    "maps_written": False}  # fmt: skip

        def describe(maps: dict) -> dict:
            described = {
                **maps, "defense": cfg.defense, "kicks": len(rows), "new_kicks": len(tasks),
                "wall_seconds": time.perf_counter() - t0, "environment": record_of(changes),
            }  # fmt: skip
            if runner.environments:  # a cluster's workers: what actually played the kicks
                described["worker_environments"] = runner.environments
            return described

        summary = write_maps(rows, plans, spots, out, describe)
    return {**summary, "maps_written": True}


def _play(
    cfg: TruthConfig,
    tasks: list[tuple],
    table: Table,
    done: list[dict],
    had: int,
    progress: bool,
    runner: Backend,
    mixed: str = "",
) -> list[dict]:
    """Play ``tasks`` on ``runner`` into ``table`` (each row flushed as it comes); every
    row after. ``mixed``: the ``worker_versions`` of a row that has none, when the study
    was made under another physics (:func:`~fkmujoco.experiments.store.check_physics`)."""
    table.open(done)  # a torn line is dropped before appending
    try:
        if cfg.record_dir:
            Path(cfg.record_dir).mkdir(parents=True, exist_ok=True)
        bar = progress_bar(had + len(tasks), f"truth {cfg.defense}", "kick", progress, had)
        try:
            init_args = (cfg.defense, cfg.plans_file, cfg.record_dir, cfg.pass_score)
            for row in runner.run(init_worker, init_args, play_kick, tasks):
                if mixed and not row.get("worker_versions"):
                    row = {**row, "worker_versions": mixed}
                table.append(row)
                bar.update(1)
        finally:
            bar.close()
    finally:
        table.close()
    return table.read()


# ------------------------------------------------------------------ maps
def gp_map(spots: np.ndarray, mean: np.ndarray, count: np.ndarray, query: np.ndarray) -> np.ndarray:
    """GP posterior mean of the goal rate at ``query``, from per-spot rates.

    One GP per plan over the spot, fitted to the per-spot goal rates with
    their binomial variance as per-point noise (the same posterior as a GP
    on every 0/1 kick with that noise, at a fraction of the cost), RBF
    length scale and amplitude fitted by marginal likelihood.
    """
    import warnings

    from sklearn.exceptions import ConvergenceWarning
    from sklearn.gaussian_process import GaussianProcessRegressor
    from sklearn.gaussian_process.kernels import RBF, ConstantKernel

    prior = float(np.average(mean, weights=count))
    var = np.clip(mean * (1 - mean), 0.05, None) / np.maximum(count, 1)
    kernel = ConstantKernel(0.05, (1e-4, 1.0)) * RBF(1.0, (0.5, 10.0))
    gp = GaussianProcessRegressor(
        kernel, alpha=var, normalize_y=False, n_restarts_optimizer=2, random_state=0
    )
    with warnings.catch_warnings():
        # a flat map drives the amplitude or length scale to a bound: expected, harmless
        warnings.simplefilter("ignore", ConvergenceWarning)
        gp.fit(spots, mean - prior)
    return np.clip(gp.predict(query) + prior, 0.0, 1.0)


def fine_grid(step: float = FINE_STEP) -> np.ndarray:
    """The legal points of the fine grid, by x then y (the rows of ``map_fine.csv``)."""
    return image_grid(step).legal_points_x_major()


def write_maps(
    rows: Sequence[dict],
    plans: Sequence[str],
    spots: np.ndarray,
    out: Path,
    describe: Callable[[dict], dict] | None = None,
) -> dict:
    """map.csv (GP at the grid), map_fine.csv, empirical.csv; returns a summary (with
    ``describe``: what it makes of the maps' summary, written as summary.json too).
    The files are replaced together (:func:`fkmujoco.files.atomic_files`): a write cut
    short leaves the old set whole, the summary counting the kicks its maps are of."""
    idx = {(round(float(s[0]), 6), round(float(s[1]), 6)): i for i, s in enumerate(spots)}
    n_s, n_p = len(spots), len(plans)
    goals = np.zeros((n_s, n_p))
    count = np.zeros((n_s, n_p))
    pi = {p: j for j, p in enumerate(plans)}
    for r in rows:
        i = idx.get((round(r["x"], 6), round(r["y"], 6)))
        if i is None or r["plan"] not in pi:
            continue
        goals[i, pi[r["plan"]]] += r["reward"]
        count[i, pi[r["plan"]]] += 1
    rate = np.divide(goals, count, out=np.zeros_like(goals), where=count > 0)
    fine = fine_grid()
    gp_grid = np.zeros((n_s, n_p))
    gp_fine = np.zeros((len(fine), n_p))
    for j in range(n_p):
        seen = count[:, j] > 0
        if seen.sum() >= 3:
            q = np.r_[spots, fine]
            pred = gp_map(spots[seen], rate[seen, j], count[seen, j], q)
            gp_grid[:, j], gp_fine[:, j] = pred[:n_s], pred[n_s:]
        else:
            gp_grid[:, j] = rate[:, j]
    best = np.argmax(gp_grid, axis=1)
    best_emp = np.argmax(rate, axis=1)
    summary = {
        "plans": list(plans),
        "spots": len(spots),
        "goal_rate_per_plan": {
            p: float(goals[:, j].sum() / max(count[:, j].sum(), 1)) for j, p in enumerate(plans)
        },
        "optimal_plan_share": {p: float(np.mean(best == j)) for j, p in enumerate(plans)},
        "optimal_plan_share_empirical": {
            p: float(np.mean(best_emp == j)) for j, p in enumerate(plans)
        },
        "best_plan_goal_rate_mean": float(gp_grid.max(axis=1).mean()),
        "spots_best_plan_scores_majority": float(np.mean(rate.max(axis=1) >= 0.5)),
    }
    with atomic_files() as files:
        for name, pts, vals in (("map.csv", spots, gp_grid), ("map_fine.csv", fine, gp_fine)):
            path = files.path(out / name)
            RewardMap(pts, tuple(plans), vals, str(out / name)).to_csv(path, ".3f", ".4f")
        with open(files.path(out / "empirical.csv"), "w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(["x", "y", "plan", "goals", "kicks", "rate"])
            for i, s in enumerate(spots):
                for j, p in enumerate(plans):
                    w.writerow(
                        [f"{s[0]:.3f}", f"{s[1]:.3f}", p, int(goals[i, j]), int(count[i, j]),
                         f"{rate[i, j]:.4f}"]
                    )  # fmt: skip
        if describe is not None:
            summary = describe(summary)
            files.path(out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    return summary
