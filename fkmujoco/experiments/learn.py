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
    EARLIER,
    FolderLock,
    Table,
    check_clean_tree,
    check_config,
    check_physics,
    keep_earlier,
    prepare_folder,
    record_of,
    write_config,
)
from fkmujoco.files import write_atomic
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
    "ray", for any number of runs; local processes when ``config.workers > 1`` and
    there is more than one run). Everything is checked before anything is written: the
    options, the cluster (one line within ``config.connect_timeout``), the git tree when
    the run records anything (``config.allow_dirty``), the saved records (each kick
    once, in order, of this experiment) and an existing ``--record`` file
    (:func:`recording_wanted`). A run with nothing to play changes no file; its
    recording, if asked for, is written only when the file does not hold every kick yet."""
    from threadpoolctl import threadpool_limits

    from fkmujoco.experiments.progress import progress_bar

    if not isinstance(config, LearnConfig):
        raise UserError(f"run_learning needs a LearnConfig, not {config!r}")
    cfg = config
    cfg.validate()
    built = build(cfg)
    conf = describe(cfg, built)
    writes = bool(cfg.out or cfg.record or cfg.record_episodes)
    outputs = [cfg.out] if cfg.out else []
    changes = check_clean_tree(cfg.allow_dirty, outputs, "a learning experiment") if writes else []
    runner = backend
    if runner is None and cfg.backend == "ray":
        from fkmujoco.experiments.runner import make_backend

        runner = make_backend("ray", cfg.workers, cfg.address, cfg.connect_timeout, cfg.allow_mixed)
    if runner is not None:
        runner.connect()  # a cluster that does not answer: one line, nothing written yet
    out = prepare_folder(cfg.out) if cfg.out else None
    lock = FolderLock(out) if out is not None else None
    if lock is not None:
        lock.__enter__()
    total = cfg.runs * cfg.kicks
    log = None
    try:
        history: dict[int, list[KickRecord]] = {}
        saved_rows: dict[int, list[dict]] = {}
        table = None
        saved: dict[str, Any] | None = None
        record = {**conf, "environment": record_of(changes)}
        if out is not None:
            run_json, records = out / "run.json", out / "records.csv"
            if records.exists() and not run_json.exists():
                raise UserError(f"--out {str(out)!r} holds records.csv but no run.json")
            saved = check_config(run_json, record, growable=(EARLIER,))
            table = record_table(records, _parse_row)
            pairs = table.read() if saved is not None else []
            check_records(table, [rec for rec, _ in pairs], cfg.runs, cfg.kicks, built.plans)
            for rec, row in pairs:
                history.setdefault(rec.run, []).append(rec)
                saved_rows.setdefault(rec.run, []).append(row)  # as written: worker_versions
        had = sum(len(v) for v in history.values())
        mixed = ""
        if out is not None and saved is not None and had < total:
            mixed = check_physics(out / "run.json", saved, cfg.allow_mixed)
        keep_earlier(record, saved, mixed)
        held = recording_held(cfg, conf, had, total) if cfg.record else None  # checked first
        if out is not None and (saved is None or had < total):
            write_config(out / "run.json", record)
        if held is not None:
            from fkmujoco.experiments.learn_log import ExperimentLog

            log = ExperimentLog(
                cfg.record, cfg.policy, cfg.defense, built, FIELDS[cfg.field], study=conf,
                floor=held,
            )  # fmt: skip
            for r in sorted(history):  # the saved kicks first: the file holds every kick
                for rec in history[r]:
                    log(rec)
        if table is not None and had < total:
            table.open(row for r in sorted(saved_rows) for row in saved_rows[r])
        bar = progress_bar(total, f"learn {cfg.policy}", "kick", progress, had)

        def on_kick(rec: KickRecord, worker_versions: str = "") -> None:
            if table is not None:
                table.append({**rec.as_dict(), "worker_versions": worker_versions or mixed})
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
        result = {**conf, **exp.summary()}
        if runner is not None and runner.environments:  # a cluster's: what actually ran
            result["worker_environments"] = runner.environments
        if log is not None:
            log.finish(result)
            log = None
        if out is not None:
            write_atomic(out / "results.json", json.dumps(result, indent=2) + "\n", if_changed=True)
            write_per_kick(out / "per_kick.csv", result)
    finally:
        if log is not None:  # interrupted: keep what it holds if that is no less than before
            log.abort()
        if lock is not None:
            lock.__exit__(None, None, None)
    return LearnResult(cfg, result, exp, out, total - had)


def check_records(
    table: Table, rows: list[KickRecord], runs: int, kicks: int, plans: tuple[str, ...]
) -> None:
    """Every saved kick is one of this experiment's, once and in order: run and kick
    within the options, each run's kicks 0, 1, 2, ... (a duplicate, a conflicting or a
    missing row would make the resumed policy learn from the wrong history), its plan
    one of the experiment's. A UserError naming the file and the row."""
    nxt: dict[int, int] = {}
    for line, rec in zip(table.lines, rows, strict=True):
        where = f"{table.path}:{line}"
        if not 0 <= rec.run < runs:
            raise UserError(f"{where}: run {rec.run} is outside the experiment's {runs} runs")
        if rec.plan not in plans:
            raise UserError(f"{where}: plan {rec.plan!r} is not one of {', '.join(plans)}")
        expected = nxt.get(rec.run, 0)
        if rec.kick != expected:
            what = "a duplicate or conflicting row" if rec.kick < expected else "a gap"
            raise UserError(
                f"{where}: run {rec.run} kick {rec.kick} where kick {expected} is due ({what})"
            )
        if rec.kick >= kicks:
            raise UserError(f"{where}: kick {rec.kick} is beyond the experiment's {kicks} kicks")
        nxt[rec.run] = expected + 1


def recording_held(cfg: LearnConfig, conf: dict[str, Any], saved: int, total: int) -> int | None:
    """The kicks the experiment's recording ``cfg.record`` holds now (0 for no file)
    when this run is to write it, None when not; checked before any kick. Written
    always when the file does not exist; not when it is this experiment's and holds
    every kick already (a run with nothing to play changes no file); else rebuilt
    whole, saved kicks first, and renamed over the old one at the end. A file that is
    not this experiment's recording (of other options than these, the number of runs
    and kicks aside), or holds more kicks than this run writes (a recording is never
    rewritten smaller), is refused unless ``cfg.force``.

    Rebuilt rather than appended to: an .rrd of rerun-sdk 0.41 ends in a footer and is
    checked by its CRC, so that two files joined end to end do not read (measured:
    "CRC check failed"); parts would make one experiment several files to open."""
    from fkmujoco.recording.reader import read_recording

    path = Path(cfg.record)  # type: ignore[arg-type]
    if not path.exists():
        return 0
    flag = f"--record {str(path)!r}"
    try:
        rec = read_recording(path)
    except UserError as exc:
        if cfg.force:
            return 0
        raise UserError(f"{flag} exists and is not a recording this run can extend ({exc}); "
                        "give --force to replace it, or another file") from None  # fmt: skip
    info = rec.info

    def options(study: dict) -> dict:  # the experiment but its size (runs, kicks)
        return {k: v for k, v in study.items() if k not in ("runs", "kicks")}

    if isinstance(info.get("study"), dict):
        ours = options(info["study"]) == options(json.loads(json.dumps(conf)))
    else:  # written before recordings kept their experiment's record
        ours = [info.get("policy"), info.get("defense"), info.get("plans")] == [
            cfg.policy, cfg.defense or "", list(conf["plans"])
        ]  # fmt: skip
    held = int((rec.document.get("summary") or {}).get("kicks") or 0)
    if not cfg.force:
        if rec.kind != "experiment" or not ours:
            what = f"{info.get('policy', '?')} vs {info.get('defense') or '?'}"
            raise UserError(
                f"{flag} holds another recording ({rec.kind} {what}); give --force to "
                "replace it, or another file"
            )
        if held > total:
            raise UserError(
                f"{flag} holds {held} kicks and this run would write {total}: a recording "
                "is never rewritten smaller; give --force, or another file"
            )
    if ours and saved == total and held == total:
        return None
    return 0 if cfg.force else held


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
    """``per_kick.csv``: the curves per kick; written atomically, and not at all when
    the file holds them already."""
    import csv
    import io

    cols = [k for k in result if k.endswith(("_mean", "_ci95")) and isinstance(result[k], list)]
    buf = io.StringIO(newline="")
    w = csv.writer(buf)
    w.writerow(["kick", *cols])
    for i in range(result["kicks"]):
        w.writerow([i + 1, *("" if result[c][i] is None else result[c][i] for c in cols)])
    write_atomic(path, buf.getvalue(), if_changed=True)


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
