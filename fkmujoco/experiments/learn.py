"""Online-learning experiments as a library: ``LearnConfig`` and ``run_learning``.

R independent runs of K free kicks of one policy against a reward source (the
surrogate Bernoulli draws from a true map, or the MuJoCo simulator), scored by
the regret against the true map. ``fkmujoco learn`` is a thin adapter over this
module, and the study script and ``fkmujoco demo`` call it directly::

    from fkmujoco.experiments.learn import LearnConfig, run_learning

    result = run_learning(LearnConfig(policy="gp-ucb", runs=4, kicks=20, seed=1))
    result.result["regret_mean"]

Every option has one default, here (the learner's own constants where the
learner has one). A folder given as ``out`` is one result store
(:mod:`fkmujoco.experiments.store`): ``run.json`` (the configuration, with the
environment), ``records.csv`` (every kick, flushed as it happens), then
``results.json`` and ``per_kick.csv``. A folder that exists is resumed when its
options match and refused, naming the option, when they do not: nothing is
ever overwritten.
"""

from __future__ import annotations

import json
import os
import signal
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from fkmujoco.constants import FIELDS, RULES
from fkmujoco.errors import UserError
from fkmujoco.experiments.learn_config import BUILTIN_TRUTH, LearnConfig
from fkmujoco.experiments.runner import Backend, LocalBackend
from fkmujoco.experiments.store import (
    FolderLock,
    Table,
    check_config,
    prepare_folder,
    write_config,
)
from fkmujoco.geometry import forward_left_grid
from fkmujoco.learning.gp_bank import (
    DEFAULT_PRIOR_MEAN,
)
from fkmujoco.learning.loop import FIELDS as RECORD_FIELDS
from fkmujoco.learning.loop import (
    ContinuousSpots,
    Experiment,
    GridSpots,
    KickRecord,
    run_experiment,
    run_online,
)
from fkmujoco.learning.policies import (
    GPSettings,
    PolicyConfig,
    make_policy,
)
from fkmujoco.learning.reward_map import RewardMap, load_reward_map
from fkmujoco.learning.sources import SurrogateSource
from fkmujoco.learning.synthetic import synthetic_map
from fkmujoco.provenance import environment


# ---------------------------------------------------------------- building the run
@dataclass
class Built:
    """What a run needs, built from a config: the map, source, spots, plans, policies."""

    truth: RewardMap | None
    source: Any
    spots: Any
    plans: tuple[str, ...]
    factory: Callable[[], Any]


def build(cfg: LearnConfig) -> Built:
    """Truth, source, spots, plans and the policy factory; bad values fail here, in one line."""
    field_ = FIELDS[cfg.field]
    truth: RewardMap | None
    if cfg.truth:
        truth = load_reward_map(cfg.truth, field_, RULES)
    elif cfg.source == "surrogate":
        truth = synthetic_map()
    else:
        truth = None
    if cfg.source == "sim":
        # imported here: the surrogate path (and the learner) never loads MuJoCo
        from fkmujoco.experiments.sim_source import make_sim_source

        sim_kw = dict(cfg.sim)
        if cfg.record_episodes:
            sim_kw["record_dir"] = cfg.record_episodes
        source = make_sim_source(cfg.defense, cfg.seed, **sim_kw)
    else:
        source = SurrogateSource(truth)
    if truth is not None:
        plans = truth.plans
    elif cfg.plans:
        plans = tuple(p.strip() for p in cfg.plans.split(",") if p.strip())
    else:
        plans = tuple(getattr(source, "plans", ()))
    if not plans:
        raise UserError("no plan ids: give --truth MAP or --plans fk1,fk2,...")
    if truth is not None:
        spots = GridSpots(truth.points) if cfg.spots == "grid" else ContinuousSpots(truth, field_)
    else:
        if cfg.spots == "continuous":
            raise UserError("--spots continuous needs a --truth map to draw inside")
        spots = GridSpots(forward_left_grid(field=field_))
    prior: Any = DEFAULT_PRIOR_MEAN if cfg.prior_mean is None else cfg.prior_mean
    if cfg.prior_map is not None:
        prior = load_reward_map(cfg.prior_map, field_, RULES, check_spots=False)
    gp = GPSettings(cfg.length_scale, cfg.amplitude, cfg.noise, prior, cfg.fit_hyperparameters)
    n_spots = len(getattr(spots, "points", [])) or 32
    pcfg = PolicyConfig(cfg.beta, gp, cfg.epsilon, cfg.delta, cfg.plan_correlation, n_spots)

    def factory():
        return make_policy(cfg.policy, plans, pcfg, truth=truth, field=field_)

    factory()  # bad values fail now, with one line, not in run 1 kick 1
    return Built(truth, source, spots, tuple(plans), factory)


def effective_beta(policy: Any) -> float | None:
    """The exploration weight a built policy uses (its own default if none was given)."""
    for name in ("beta", "alpha"):
        if isinstance(getattr(policy, name, None), (int, float)):
            return getattr(policy, name)
    return None


def describe(cfg: LearnConfig, built: Built) -> dict[str, Any]:
    """The configuration part of results.json (and of the resume check): the options
    the config records (:meth:`~fkmujoco.experiments.config.Config.describe`), with
    what the run made of the ones it resolves."""
    return cfg.describe(
        truth=cfg.truth or (BUILTIN_TRUTH if cfg.source == "surrogate" else None),
        plans=list(built.plans),
        beta=effective_beta(built.factory()),
        prior_mean=DEFAULT_PRIOR_MEAN if cfg.prior_mean is None else cfg.prior_mean,
    )


# ---------------------------------------------------------------- the record table
def _opt_float(text: str) -> float | None:
    return None if text == "" else float(text)


def _parse_record(row: dict) -> KickRecord:
    return KickRecord(
        int(row["run"]),
        int(row["kick"]),
        float(row["x"]),
        float(row["y"]),
        row["plan"],
        int(row["reward"]),
        _opt_float(row["regret"]),
        _opt_float(row["rbar_optimal"]),
        _opt_float(row["rbar_chosen"]),
        row["optimal_plan"] or None,
    )


TABLE_FIELDS = (*RECORD_FIELDS, "worker_versions")
"""``records.csv``'s columns: a kick record, and the versions and CPU of the Ray worker
that played it when a run admits mixed workers (``--allow-mixed``; empty otherwise)."""


def record_table(path: str | Path, parse: Callable[[dict], Any] = _parse_record) -> Table:
    """``records.csv``: every kick of every run, one row each (the header before
    ``worker_versions`` still read)."""
    return Table(path, TABLE_FIELDS, parse, legacy=(RECORD_FIELDS,))


def _parse_row(row: dict) -> tuple[KickRecord, dict]:
    """A row checked as a record, and kept as written (its ``worker_versions`` too)."""
    return _parse_record(row), row


def load_records(path: str | Path) -> dict[int, list[KickRecord]]:
    """Saved kicks by run; a torn last line (the crash) is dropped, other damage named."""
    out: dict[int, list[KickRecord]] = {}
    for rec in record_table(path).read():
        out.setdefault(rec.run, []).append(rec)
    return out


# ---------------------------------------------------------------- parallel runs
_WORKER: dict[str, Any] = {}


def init_worker(cfg: LearnConfig) -> None:
    """A learning worker process: the run's map, source and policy factory, built once
    from the config object itself (a frozen dataclass, pickled as it is)."""
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the parent handles Ctrl-C
    from threadpoolctl import threadpool_limits

    _WORKER["limits"] = threadpool_limits(1)  # kept for the life of the process
    _WORKER["built"], _WORKER["config"] = build(cfg), cfg


def play_run_part(task: tuple[int, list[dict], int]) -> dict:
    """Kicks ``len(past)`` to ``stop`` of run ``run``, after replaying its ``past``.

    The policy is rebuilt from the saved kicks exactly as a resume does, so the
    part comes out as it would in one uninterrupted run."""
    run, past, stop = task
    b: Built = _WORKER["built"]
    cfg: LearnConfig = _WORKER["config"]
    history = [KickRecord(**r) for r in past]
    _number_episodes(b.source, cfg, run, len(history))
    records = run_online(
        b.factory(), b.source, b.spots, stop, seed=cfg.seed, run=run, truth=b.truth,
        history=history,
    )  # fmt: skip
    return {"run": run, "records": [r.as_dict() for r in records[len(history) :]]}


def _number_episodes(source: Any, cfg: LearnConfig, run: int, kick: int) -> None:
    """Name the next recorded episode by its place in the experiment (kick_NNNN.rrd,
    counted over runs), wherever it is played."""
    if hasattr(source, "episodes") and getattr(source, "record_dir", None) is not None:
        source.next_number = run * cfg.kicks + kick + 1


def _run_parallel(
    cfg: LearnConfig,
    history: dict[int, list[KickRecord]],
    on_kick: Callable[[KickRecord, str], None],
    backend: Backend,
) -> dict[int, list[KickRecord]]:
    """Runs spread over processes, in rounds of one part per unfinished run.

    A part is the whole run for the surrogate source (a kick costs microseconds)
    and one kick for the simulator (each finished episode reaches the store at
    once). Each kick's randomness depends only on (seed, run, kick), so the
    result is the same as with one process."""
    per_part = 1 if cfg.source == "sim" else cfg.kicks
    done = {r: list(history.get(r, ())) for r in range(cfg.runs)}
    while True:
        tasks = [
            (r, [k.as_dict() for k in done[r]], min(cfg.kicks, len(done[r]) + per_part))
            for r in range(cfg.runs)
            if len(done[r]) < cfg.kicks
        ]
        if not tasks:
            return done
        for part in backend.run(init_worker, (cfg,), play_run_part, tasks):
            for row in part["records"]:
                rec = KickRecord(**row)
                done[rec.run].append(rec)
                on_kick(rec, part.get("worker_versions", ""))


# ---------------------------------------------------------------- the experiment
@dataclass
class LearnResult:
    """The outcome of ``run_learning``: ``result`` is what results.json holds."""

    config: LearnConfig
    result: dict[str, Any]
    experiment: Experiment
    out: Path | None
    new_kicks: int


def run_learning(
    config: LearnConfig,
    *,
    progress: bool = False,
    backend: Backend | None = None,
) -> LearnResult:
    """Play every missing kick of the experiment; write its store if ``config.out``.

    ``backend`` runs the runs in parallel (default: a Ray cluster with ``config.backend``
    "ray", for any number of runs; local processes when ``config.workers > 1`` and there
    is more than one run). A cluster that does not answer is one line before anything
    is written."""
    from threadpoolctl import threadpool_limits

    from fkmujoco.experiments.progress import progress_bar

    cfg = config
    cfg.validate()
    built = build(cfg)
    conf = describe(cfg, built)
    runner = backend
    if runner is None and cfg.backend == "ray":
        from fkmujoco.experiments.runner import make_backend

        runner = make_backend("ray", cfg.workers, cfg.address, cfg.connect_timeout, cfg.allow_mixed)
    if runner is not None:
        runner.connect()
    out = prepare_folder(cfg.out) if cfg.out else None
    lock = FolderLock(out) if out is not None else None
    if lock is not None:
        lock.__enter__()
    try:
        history: dict[int, list[KickRecord]] = {}
        table = None
        if out is not None:
            run_json, records = out / "run.json", out / "records.csv"
            if records.exists() and not run_json.exists():
                raise UserError(f"--out {str(out)!r} holds records.csv but no run.json")
            saved = check_config(run_json, {**conf, "environment": environment()})
            rows = record_table(records, _parse_row).read() if saved is not None else []
            rows.sort(key=lambda pair: pair[0].run)  # stable: each run's kicks in order
            for rec, _ in rows:
                history.setdefault(rec.run, []).append(rec)
            write_config(run_json, {**conf, "environment": environment()})
            table = record_table(records)
            table.open(row for _, row in rows)
        log = None
        if cfg.record:
            from fkmujoco.experiments.learn_log import ExperimentLog

            log = ExperimentLog(cfg.record, cfg.policy, cfg.defense, built, FIELDS[cfg.field])
            for rec in history.get(0, ()):
                log.replay(rec)
        had = sum(len(v) for v in history.values())
        total = cfg.runs * cfg.kicks
        bar = progress_bar(total, f"learn {cfg.policy}", "kick", progress, had)

        def on_kick(rec: KickRecord, worker_versions: str = "") -> None:
            if table is not None:
                table.append({**rec.as_dict(), "worker_versions": worker_versions})
            if log is not None:
                log(rec)
            bar.update(1)

        try:
            if runner is not None or (cfg.runs > 1 and cfg.workers > 1):
                runner = runner or LocalBackend(cfg.workers, context="spawn")
                try:
                    done = _run_parallel(cfg, history, on_kick, runner)
                finally:
                    if backend is None:  # made here: its workers end with the experiment
                        runner.close()
                exp = Experiment(
                    cfg.policy, cfg.runs, cfg.kicks, [done[r] for r in range(cfg.runs)]
                )
            else:
                with threadpool_limits(1):
                    exp = _run_serial(cfg, built, history, on_kick)
        finally:
            bar.close()
            if table is not None:
                table.close()
        result = {**conf, **exp.summary(), "environment": environment()}
        if runner is not None and runner.environments:  # a cluster's: what actually ran
            result["worker_environments"] = runner.environments
        if log is not None:
            log.finish(result)
        if out is not None:
            (out / "results.json").write_text(json.dumps(result, indent=2) + "\n")
            write_per_kick(out / "per_kick.csv", result)
    finally:
        if lock is not None:
            lock.__exit__(None, None, None)
    return LearnResult(cfg, result, exp, out, total - had)


def _run_serial(cfg, built: Built, history, on_kick) -> Experiment:
    return run_experiment(
        built.factory,
        built.source,
        built.spots,
        runs=cfg.runs,
        kicks=cfg.kicks,
        seed=cfg.seed,
        truth=built.truth,
        on_kick=on_kick,
        history=history,
        policy_name=cfg.policy,
        before_run=lambda run, played: _number_episodes(built.source, cfg, run, played),
    )


# ---------------------------------------------------------------- outputs
def write_per_kick(path: Path, result: dict[str, Any]) -> None:
    import csv

    cols = [k for k in result if k.endswith(("_mean", "_ci95")) and isinstance(result[k], list)]
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["kick", *cols])
        for i in range(result["kicks"]):
            w.writerow([i + 1, *("" if result[c][i] is None else result[c][i] for c in cols)])


def table_text(result: dict[str, Any]) -> str:
    """The human summary: regret, reward, optimal and chosen rbar at a few kicks."""
    K = result["kicks"]
    shown = [k for k in (1, 5, 10, 20) if k <= K]
    k = 40
    while k < K:
        shown.append(k)
        k *= 2
    if shown[-1] != K:
        shown.append(K)
    lines = [
        f"{result['policy']} on {result['truth'] or result['source']}: "
        f"{result['runs']} runs x {K} kicks, seed {result['seed']}",
        f"{'kick':>5}  {'regret (mean +- ci95)':>22}  {'reward':>7}  {'optimal':>7}  {'chosen':>7}",
    ]

    def f(x):
        return "    n/a" if x is None else f"{x:7.3f}"

    for k in shown:
        i = k - 1
        reg = result["regret_mean"][i]
        regs = "n/a" if reg is None else f"{reg:.3f} +- {result['regret_ci95'][i]:.3f}"
        lines.append(
            f"{k:>5}  {regs:>22}  {f(result['reward_mean'][i])}  "
            f"{f(result['optimal_mean'][i])}  {f(result['chosen_mean'][i])}"
        )
    return "\n".join(lines)
