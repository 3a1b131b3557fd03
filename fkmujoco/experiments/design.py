"""``fkmujoco design``: search free-kick plans by simulation (Optuna, ask and tell).

A trial is a plan: 16 numbers of a :class:`~fkmujoco.game.plan_space.PlanSpace`
centred on a base plan. Its value is the goal rate against the objective's defense
(or the weighted mean over a mixture's defenses) on a fixed design of kicks: the
same spots (a scrambled Sobol sequence over the legal quadrant) and the same seeds
for every trial, so that candidates are compared on common random numbers. The kicks
go through the project's backends (local pool or Ray): the kicks of ``parallel``
trials at a time, so that every worker stays busy.

Stores: the Optuna study (:mod:`fkmujoco.experiments.design_store`, SQLite in the
``--out`` folder by default) holds trials, values and settings; the folder holds
``design.json`` (the options), ``kicks.csv`` (every kick, flushed as it finishes),
``trials.csv`` (each trial's optimiser and kick time), ``report.json``,
``history.png`` and ``best.toml`` (the best designed plan as a plans file), each
written whole (:mod:`fkmujoco.files`). An interrupted search loses only the kicks in
flight: its own unfinished trials are still RUNNING in the store, and the next run
plays their missing kicks and tells them. A search started from a git checkout whose
tracked files differ from the commit is refused unless ``--allow-dirty``; a finished
search run again plays nothing and changes no file.
"""

from __future__ import annotations

import json
import os
import signal
import time
import uuid
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from fkmujoco.errors import UserError
from fkmujoco.experiments.design_config import SPOT_X, SPOT_Y, DesignConfig
from fkmujoco.experiments.design_store import (
    ILLEGAL_ATTR,
    PLAN_ATTR,
    RATES_ATTR,
    RUNNER_ATTR,
    START_ATTR,
    check_study,
    close_storage,
    left_to_play,
    masked,
    open_study,
    probe_storage,
)
from fkmujoco.experiments.progress import progress_bar
from fkmujoco.experiments.runner import Backend, default_workers, make_backend
from fkmujoco.experiments.store import (
    EARLIER,
    IGNORED,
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
from fkmujoco.game.plan_space import (
    PARAM_NAMES,
    POINT_RESOLUTION,
    SETUP_SEPARATION,
    TARGET_SEPARATION,
    PlanSpace,
    plan_problem,
    plan_vector,
)
from fkmujoco.game.plans import DEFENSE_AREA_CLEARANCE, Plan, get_plan, load_plans, plans_toml

SEARCH_STREAM = 1
HELD_OUT_STREAM = 2
"""Seed streams of the kick designs: a search's and a held-out verdict's kicks never
share spots or seeds, whatever seeds the two are given."""
SETTINGS_SCHEMA = 1
MAX_REJECTIONS = 1000
"""Illegal samples in a row before the search gives up on its space."""
KICK_FIELDS = (
    "trial",
    "defense",
    "kick",
    "x",
    "y",
    "seed",
    "reward",
    "outcome",
    "phase",
    "receiver",
    "sim_seconds",
    "wall_seconds",
)
TRIAL_FIELDS = (
    "trial",
    "value",
    "kicks",
    "rejected",
    "optimizer_seconds",
    "kick_seconds",
    "workers",
)


# ------------------------------------------------------------------ kick design
@dataclass(frozen=True)
class KickDesign:
    """The kicks every candidate plays: spot k with seed k, against each defense."""

    spots: np.ndarray
    seeds: np.ndarray

    def __len__(self) -> int:
        return len(self.seeds)


def kick_design(seed: int, n: int, stream: int = SEARCH_STREAM) -> KickDesign:
    """``n`` legal spots of the quadrant (scrambled Sobol, lower variance than uniform
    draws for the same count) and ``n`` kick seeds, all fixed by (seed, stream)."""
    from scipy.stats import qmc

    from fkmujoco.geometry import is_legal_free_kick_spot

    ss = np.random.SeedSequence([int(seed), int(stream)])
    sobol = qmc.Sobol(d=2, scramble=True, seed=np.random.default_rng(ss.spawn(1)[0]))
    lo, hi = np.array([SPOT_X[0], SPOT_Y[0]]), np.array([SPOT_X[1], SPOT_Y[1]])
    spots: list[np.ndarray] = []
    while len(spots) < n:
        m = max(1, int(np.ceil(np.log2(max(2 * (n - len(spots)), 2)))))
        for u in sobol.random_base2(m):
            p = np.round(lo + u * (hi - lo), 4)
            if is_legal_free_kick_spot(p):
                spots.append(p)
                if len(spots) == n:
                    break
        if sobol.num_generated > 2**30:  # pragma: no cover - the quadrant is mostly legal
            raise UserError("the quadrant has no legal free-kick spot")
    seeds = np.array(
        [int(np.random.SeedSequence([int(seed), int(stream), k]).generate_state(1)[0])
         for k in range(n)],
        dtype=np.int64,
    )  # fmt: skip
    return KickDesign(np.array(spots), seeds)


# ------------------------------------------------------------------ workers
_WORKER: dict = {}


def init_design_worker(pass_score: str) -> None:
    """One simulator per process, kept for all its kicks (the plan comes with each task)."""
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the parent handles Ctrl-C
    from fkmujoco.physics.simulator import Simulator

    _WORKER.update(sim=Simulator(), pass_score=pass_score)


def play_design_kick(task: tuple) -> dict:
    """(tag, plan, defense, kick, x, y, seed) -> the kick's row; tag is a trial number
    or a plan id."""
    from fkmujoco.game.episode import run_episode

    tag, plan, defense, k, x, y, seed = task
    res = run_episode(
        plan, defense, (x, y), int(seed), sim=_WORKER["sim"], pass_score=_WORKER["pass_score"]
    )
    r = res.info
    return {
        "trial": tag,
        "defense": defense,
        "kick": k,
        "x": x,
        "y": y,
        "seed": int(seed),
        "reward": int(r["reward"]),
        "outcome": r["outcome"],
        "phase": r["phase"],
        "receiver": r["receiver"],
        "sim_seconds": round(r["sim_seconds"], 4),
        "wall_seconds": round(r["wall_seconds"], 4),
    }


def _parse_kick(row: dict) -> dict:
    if row["wall_seconds"] == "":
        raise ValueError("cut short")
    row["trial"], row["kick"], row["reward"] = (
        int(row["trial"]),
        int(row["kick"]),
        int(row["reward"]),
    )
    row["wall_seconds"] = float(row["wall_seconds"])
    return row


def _parse_trial(row: dict) -> dict:
    row["trial"], row["workers"] = int(row["trial"]), int(row["workers"])
    for k in ("value", "optimizer_seconds", "kick_seconds"):
        row[k] = float(row[k])
    return row


# ------------------------------------------------------------------ settings
def search_settings(cfg: DesignConfig, base: Plan, starts: Sequence[Plan]) -> dict[str, Any]:
    """What makes two searches the same search: stored in the study and compared on
    resume (the budget may grow; workers, backend and store do not change the trials).
    The options of ``cfg``'s ``settings`` group as they are (``cfg.describe()``), the
    objective and the plans resolved to their numbers, and the rules of the space."""
    return {
        "schema": SETTINGS_SCHEMA,
        "objective": [[d, w] for d, w in cfg.objective()],
        "base": {"id": base.id, "plan": plan_vector(base).tolist()},
        "start": [{"id": p.id, "plan": plan_vector(p).tolist()} for p in starts],
        **cfg.describe()["settings"],
        "spots": {"x": list(SPOT_X), "y": list(SPOT_Y), "design": "sobol"},
        "rules": {
            "target_separation": TARGET_SEPARATION,
            "setup_separation": SETUP_SEPARATION,
            "defense_area_clearance": DEFENSE_AREA_CLEARANCE,
            "resolution": POINT_RESOLUTION,
        },
        "params": list(PARAM_NAMES),
    }


@dataclass
class _Trial:
    handle: Any
    """The optuna.trial.Trial being played."""
    number: int
    plan: Plan
    optimizer_seconds: float
    rejected: int
    goals: dict
    kicks: int = 0
    kick_seconds: float = 0.0
    start: bool = False
    """A start plan (enqueued), not a sample."""


def search_space(cfg: DesignConfig) -> tuple[PlanSpace, Plan, list[Plan]]:
    """The space of ``cfg`` (checked: it admits a legal plan), its base and start plans."""
    plans = load_plans(cfg.plans)
    base = get_plan(plans, cfg.base)
    space = PlanSpace(base, cfg.reach)
    space.check()
    starts = [get_plan(plans, pid) for pid in cfg.start_ids()]
    for p in starts:
        if not space.contains(plan_vector(p)):
            far = np.max(np.abs(plan_vector(p) - space.centre))
            raise UserError(
                f"start plan {p.id!r} lies outside the search space (a coordinate {far:.2f} m "
                f"from base {base.id!r}'s, reach {cfg.reach:g} m)"
            )
        why = plan_problem(p)
        if why:
            raise UserError(f"start plan {p.id!r} breaks a plan rule: {why}")
    return space, base, starts


def run_design(
    cfg: DesignConfig, progress: bool = True, backend: Backend | None = None
) -> dict[str, Any]:
    """Run (or resume) the search of ``cfg`` until its study has ``cfg.trials`` finished
    trials; write its report, figure and best plan; return the report.

    Every check (options, plans, space, git tree, folder, store, study settings) comes
    before anything is written; a search with nothing left to play writes nothing."""
    if not isinstance(cfg, DesignConfig):
        raise UserError(f"run_design needs a DesignConfig, not {cfg!r}")
    cfg.validate()
    objective = cfg.objective()
    space, base, starts = search_space(cfg)
    workers = cfg.workers or default_workers()
    name = cfg.default_study_name()
    out = Path(cfg.out or f"runs/design-{name.replace('=', '')}")
    settings = search_settings(cfg, base, starts)
    url = cfg.storage or f"sqlite:///{out / 'study.db'}"
    conf = design_record(cfg, settings)
    changes = check_clean_tree(cfg.allow_dirty, [out], "a plan search")
    old = check_config(
        out / "design.json", {**conf, "environment": record_of(changes)},
        growable=("trials", "runner", EARLIER),
    )  # fmt: skip
    probed = probe_storage(url, will_create=out)
    try:
        check_study(probed, name, settings)
        left = left_to_play(probed, name, cfg.trials, (old or {}).get("runner"))
    finally:  # a connection left open would keep SQLite's journal files in the folder
        if probed is not None:
            close_storage(probed)
    # the store's trials too; a search with nothing left adds no kick, as truth and learn
    mixed = check_physics(out / "design.json", old, cfg.allow_mixed) if left else ""
    # ---- from here on, things may be written
    out = prepare_folder(out)
    design = kick_design(cfg.seed, cfg.kicks, SEARCH_STREAM)
    with FolderLock(out):
        runner_token = (old or {}).get("runner") or uuid.uuid4().hex
        record = {**conf, "runner": runner_token, "environment": record_of(changes)}
        study, made, storage = open_study(url, name, settings, space.rule)
        try:
            if made or not study.get_trials(deepcopy=False):
                for p in starts:
                    study.enqueue_trial(
                        dict(zip(PARAM_NAMES, plan_vector(p).tolist(), strict=True)),
                        user_attrs={START_ATTR: p.id},
                    )
            search = _Search(cfg, objective, space, design, study, out, runner_token, workers)
            work = search.prepare()
            keep_earlier(record, old, mixed if work else "")
            if work or old is None or _options(old) != _options(record):
                write_config(out / "design.json", record)
            if work:
                owns = backend is None
                runner = backend or make_backend(
                    cfg.backend, workers, cfg.address, allow_mixed=cfg.allow_mixed
                )
                try:
                    search.run(runner, progress)
                finally:
                    if owns:
                        runner.close()
            report = write_report(
                study, cfg, out, search.stats() if work else None, name, url, changes
            )
        finally:
            close_storage(storage)
    return report


def design_record(cfg: DesignConfig, settings: dict[str, Any]) -> dict[str, Any]:
    """What ``design.json`` records of a search (the runner token and the environment
    aside): its ``settings`` and the options recorded at the top level, the study's name
    as used and its store without a password ("OUT/study.db": the default, in --out)."""
    storage = masked(cfg.storage) if cfg.storage else "OUT/study.db"
    recorded = cfg.describe(study_name=cfg.default_study_name(), storage=storage)
    return {**settings, **{k: v for k, v in recorded.items() if k != "settings"}}


def _options(record: dict[str, Any]) -> dict[str, Any]:
    """A record without what says where it was made (compared to decide a rewrite)."""
    return {k: v for k, v in json.loads(json.dumps(record)).items() if k not in IGNORED}


class _Search:
    """The ask-play-tell loop of one process."""

    def __init__(self, cfg, objective, space, design, study, out, token, workers) -> None:
        self.cfg, self.objective, self.space, self.design = cfg, objective, space, design
        self.study, self.out, self.token, self.workers = study, out, token, workers
        self.kicks_per_trial = len(design) * len(objective)
        self.parallel = cfg.parallel or max(1, -(-4 * workers // self.kicks_per_trial))
        self.table = Table(out / "kicks.csv", KICK_FIELDS, _parse_kick)
        self.trials = Table(out / "trials.csv", TRIAL_FIELDS, _parse_trial)
        self.new_kicks = 0
        self.rejected_total = 0
        self.wall = 0.0
        self.kick_seconds = 0.0

    # ------------------------------------------------------------ asking
    def _ask(self) -> _Trial | None:
        """A new legal trial (illegal samples are told FAIL, no kick played)."""
        import optuna

        t0 = time.perf_counter()
        for rejected in range(MAX_REJECTIONS):
            trial = self.study.ask()
            values = {
                n: trial.suggest_float(n, lo, hi) for n, (lo, hi) in self.space.bounds().items()
            }
            plan, why = self.space.propose(values, f"t{trial.number}")
            if why is None:
                trial.set_user_attr(RUNNER_ATTR, self.token)
                trial.set_user_attr(PLAN_ATTR, plan_vector(plan).tolist())
                rejected += getattr(self.study.sampler, "rejections", {}).pop(trial.number, 0)
                self.rejected_total += rejected
                goals = {d: 0 for d, _ in self.objective}
                start = START_ATTR in trial.user_attrs
                return _Trial(
                    trial, trial.number, plan, time.perf_counter() - t0, rejected, goals,
                    start=start,
                )  # fmt: skip
            trial.set_user_attr(ILLEGAL_ATTR, why)
            self.study.tell(trial, state=optuna.trial.TrialState.FAIL)
        raise UserError(
            f"the sampler drew {MAX_REJECTIONS} illegal plans in a row (the last: {why}); "
            "the space is mostly illegal: a smaller --reach or another --base"
        )

    def _resumed(self, done: list[dict]) -> list[tuple[_Trial, set]]:
        """This runner's RUNNING trials, with the kicks each already has."""
        import optuna

        have: dict[int, list[dict]] = {}
        for r in done:
            have.setdefault(r["trial"], []).append(r)
        out = []
        for t in self.study.get_trials(deepcopy=False, states=(optuna.trial.TrialState.RUNNING,)):
            if t.user_attrs.get(RUNNER_ATTR) != self.token:
                continue
            if set(t.params) != set(PARAM_NAMES):
                self.study.tell(t.number, state=optuna.trial.TrialState.FAIL)
                continue
            plan, why = self.space.propose(t.params, f"t{t.number}")
            goals = {d: 0 for d, _ in self.objective}
            # a Trial handle on the stored trial (the id is Optuna's own, kept on FrozenTrial)
            handle = optuna.trial.Trial(self.study, t._trial_id)
            tr = _Trial(handle, t.number, plan, 0.0, 0, goals, start=START_ATTR in t.user_attrs)
            seen = set()
            for r in have.get(t.number, []):
                goals[r["defense"]] += r["reward"]
                tr.kicks += 1
                tr.kick_seconds += r["wall_seconds"]
                seen.add((r["defense"], r["kick"]))
            out.append((tr, seen))
        return out

    def _tasks(self, tr: _Trial, seen: set = frozenset()) -> list[tuple]:
        return [
            (tr.number, tr.plan, d, k, float(s[0]), float(s[1]), int(seed))
            for d, _ in self.objective
            for k, (s, seed) in enumerate(zip(self.design.spots, self.design.seeds, strict=True))
            if (d, k) not in seen
        ]

    def _waiting(self) -> bool:
        import optuna

        waiting = (optuna.trial.TrialState.WAITING,)
        return bool(self.study.get_trials(deepcopy=False, states=waiting))

    def _complete(self) -> int:
        import optuna

        return len(
            self.study.get_trials(deepcopy=False, states=(optuna.trial.TrialState.COMPLETE,))
        )

    # ------------------------------------------------------------ telling
    def _tell(self, tr: _Trial) -> float:
        n = len(self.design)
        rates = {d: tr.goals[d] / n for d, _ in self.objective}
        value = float(sum(w * rates[d] for d, w in self.objective))
        t0 = time.perf_counter()
        tr.handle.set_user_attr(RATES_ATTR, rates)
        self.study.tell(tr.handle, value)
        tr.optimizer_seconds += time.perf_counter() - t0
        self.trials.append(
            {
                "trial": tr.number,
                "value": value,
                "kicks": tr.kicks,
                "rejected": tr.rejected,
                "optimizer_seconds": round(tr.optimizer_seconds, 6),
                "kick_seconds": round(tr.kick_seconds, 4),
                "workers": self.workers,
            }
        )
        return value

    # ------------------------------------------------------------ the loop
    def prepare(self) -> bool:
        """Read the folder's tables and this runner's interrupted trials; whether there is
        anything left to play (an interrupted trial, or fewer finished trials than asked)."""
        self._done = self.table.read()
        self._trial_rows = self.trials.read()
        self._resumed_trials = self._resumed(self._done)
        return bool(self._resumed_trials) or self._complete() < self.cfg.trials

    def run(self, runner: Backend, progress: bool) -> None:
        """Ask, play and tell until the study has ``cfg.trials`` finished trials (call
        :meth:`prepare` first)."""
        self.table.open(self._done)
        self.trials.open(self._trial_rows)
        try:
            resumed = self._resumed_trials
            complete = self._complete()
            total = self.cfg.trials * self.kicks_per_trial
            initial = min(total, complete * self.kicks_per_trial + sum(t.kicks for t, _ in resumed))
            bar = progress_bar(total, f"design {self.cfg.defense}", "kick", progress, initial)
            best = self.study.best_value if complete else None
            try:
                while True:
                    batch = [(tr, self._tasks(tr, seen)) for tr, seen in resumed]
                    resumed = []
                    room = self.cfg.trials - self._complete() - len(batch)
                    if any(tr.start for tr, _ in batch) and not self._waiting():
                        room = 0  # resumed start plans first (see below)
                    while len(batch) < self.parallel and room > 0:
                        tr = self._ask()
                        batch.append((tr, self._tasks(tr)))
                        room -= 1
                        if tr.start and not self._waiting():
                            break  # the sampler's first sample waits for the start plans'
                        # values (asked before them, CMA-ES would draw it at random)
                    if not batch:
                        break
                    by_number = {tr.number: tr for tr, _ in batch}
                    pending = {tr.number for tr, tasks in batch if tasks}
                    for tr, tasks in batch:  # a resumed trial whose kicks were all played
                        if not tasks:
                            self._tell(tr)
                    tasks = [t for _, ts in batch for t in ts]
                    t0 = time.perf_counter()
                    for row in runner.run(
                        init_design_worker, (self.cfg.pass_score,), play_design_kick, tasks
                    ):
                        self.table.append(row)
                        self.new_kicks += 1
                        tr = by_number[row["trial"]]
                        tr.goals[row["defense"]] += row["reward"]
                        tr.kicks += 1
                        tr.kick_seconds += row["wall_seconds"]
                        self.kick_seconds += row["wall_seconds"]
                        bar.update(1)
                        if tr.kicks == self.kicks_per_trial:
                            value = self._tell(tr)
                            pending.discard(tr.number)
                            if best is None or value > best:
                                best = value
                            bar.set_postfix_str(f"best {best:.3f}", refresh=False)
                    self.wall += time.perf_counter() - t0
            finally:
                bar.close()
        finally:
            self.table.close()
            self.trials.close()

    def stats(self) -> dict[str, Any]:
        return {
            "new_kicks": self.new_kicks,
            "kick_wall_seconds": self.wall,
            "kick_seconds": self.kick_seconds,
            "workers": self.workers,
            "parallel": self.parallel,
        }


# ------------------------------------------------------------------ report
def finished_trials(study: Any) -> list[Any]:
    """COMPLETE trials in the order they finished."""
    import optuna

    done = study.get_trials(deepcopy=False, states=(optuna.trial.TrialState.COMPLETE,))
    return sorted(done, key=lambda t: (t.datetime_complete, t.number))


def best_designed(study: Any) -> Any | None:
    """The finished trial with the highest value that is not a start plan (ties: the
    earlier trial)."""
    cands = [t for t in finished_trials(study) if START_ATTR not in t.user_attrs]
    if not cands:
        return None
    return max(cands, key=lambda t: (t.value, -t.number))


def trial_plan(trial: Any, plan_id: str, name: str, description: str = "") -> Plan:
    from fkmujoco.game.plan_space import plan_from_vector

    return plan_from_vector(trial.user_attrs[PLAN_ATTR], plan_id, name, description)


def write_report(
    study: Any,
    cfg: DesignConfig,
    out: Path,
    run_stats: dict | None,
    name: str,
    url: str,
    changes: Sequence[str] = (),
) -> dict[str, Any]:
    """report.json, history.png and best.toml of the search so far (each written whole).

    ``run_stats`` are the kicks this run played (None: it played none; then the report
    keeps the last run's ``this_run`` and ``environment``, and a report that would not
    change is not rewritten, nor its figure and plan file)."""
    import optuna

    from fkmujoco.experiments.design_figures import history_figure

    done = finished_trials(study)
    all_trials = study.get_trials(deepcopy=False)
    states = {s.name.lower(): 0 for s in optuna.trial.TrialState}
    for t in all_trials:
        states[t.state.name.lower()] += 1
    kicks_per_trial = cfg.kicks * len(cfg.objective())
    starts = {t.user_attrs[START_ATTR]: t for t in done if START_ATTR in t.user_attrs}
    best = best_designed(study)
    own = Table(out / "trials.csv", TRIAL_FIELDS, _parse_trial).read()
    ratios = [
        r["optimizer_seconds"] / (r["kick_seconds"] / r["workers"])
        for r in own
        if r["kick_seconds"] > 0
    ]
    opt = [r["optimizer_seconds"] for r in own]
    report: dict[str, Any] = {
        "study_name": name,
        "storage": masked(url),
        "objective": [[d, w] for d, w in cfg.objective()],
        "base": cfg.base,
        "reach": cfg.reach,
        "kicks_per_trial": kicks_per_trial,
        "trials": {"target": cfg.trials, **states},
        "kicks": len(done) * kicks_per_trial,
        "rejected_samples": int(sum(int(r["rejected"]) for r in own)),
        "start": {pid: {"trial": t.number, "value": t.value} for pid, t in starts.items()},
        "best_designed": None
        if best is None
        else {
            "trial": best.number,
            "value": best.value,
            "rates": best.user_attrs.get(RATES_ATTR),
            "plan": best.user_attrs.get(PLAN_ATTR),
            "lead_over_base_on_the_search_kicks": None
            if cfg.base not in starts
            else best.value - starts[cfg.base].value,
        },
        "optimizer": {
            "trials_measured": len(own),
            "median_seconds_per_trial": float(np.median(opt)) if opt else None,
            "max_seconds_per_trial": float(np.max(opt)) if opt else None,
            "median_share_of_trial_kick_time": float(np.median(ratios)) if ratios else None,
            "max_share_of_trial_kick_time": float(np.max(ratios)) if ratios else None,
            "share_of_kick_time_total": (
                float(sum(opt) / (sum(r["kick_seconds"] for r in own) / own[-1]["workers"]))
                if own and sum(r["kick_seconds"] for r in own) > 0
                else None
            ),
            "note": "optimizer_seconds: ask, suggest, plan rules, rejected samples, user "
            "attributes and tell, per trial; kick time: the trial's kicks' wall seconds over "
            "the workers (its share of the pool)",
        },
        "this_run": None if run_stats is None else _run_record(run_stats),
        "environment": record_of(changes),
    }
    old = _read_json(out / "report.json") if run_stats is None else None
    if old is not None:  # nothing played: what this run would say of itself is not news
        report.update(this_run=old.get("this_run"), environment=old.get("environment"))
    written = write_config(out / "report.json", report, if_changed=True)
    if done and (written or not (out / "history.png").exists()):
        history_figure(
            [t.value for t in done],
            kicks_per_trial,
            {pid: t.value for pid, t in starts.items()},
            out / "history.png",
            title=f"design against {cfg.defense}, from {cfg.base} (reach {cfg.reach:g} m)",
        )
    if best is not None:
        plan = trial_plan(
            best,
            f"d-{name}",
            f"designed against {cfg.defense}",
            f"trial {best.number} of study {name!r}, from {cfg.base}, reach {cfg.reach:g} m",
        )
        header = (
            f"The best designed plan of the search {name!r} (fkmujoco design, trial "
            f"{best.number}):\ngoal rate {best.value:.3f} on the search's own kicks, which "
            "overstates it (selection);\nfkmujoco held-out gives the honest measure."
        )
        write_atomic(out / "best.toml", plans_toml([plan], header), if_changed=True)
    return report


def _run_record(run_stats: dict[str, Any]) -> dict[str, Any]:
    wall, busy = run_stats["kick_wall_seconds"], run_stats["kick_seconds"]
    return {
        **run_stats,
        "worker_utilisation": busy / (wall * run_stats["workers"]) if wall > 0 else None,
    }


def _read_json(path: Path) -> dict[str, Any] | None:
    try:
        data = json.loads(path.read_text())
    except (OSError, ValueError):
        return None
    return data if isinstance(data, dict) else None


def report_text(report: dict[str, Any]) -> str:
    """The report as a few lines for the terminal."""
    lines = [
        f"design {report['study_name']}: {report['trials']['complete']} trials finished "
        f"({report['rejected_samples']} samples that broke a plan rule drawn again), "
        f"{report['kicks']} kicks",
    ]
    for pid, s in report["start"].items():
        lines.append(f"  start {pid}: goal rate {s['value']:.3f} (trial {s['trial']})")
    b = report["best_designed"]
    if b:
        lines.append(
            f"  best designed: trial {b['trial']}, goal rate {b['value']:.3f} on the search's "
            "kicks (biased upward by selection: see fkmujoco held-out)"
        )
    o = report["optimizer"]
    if o["median_share_of_trial_kick_time"] is not None:
        lines.append(
            f"  optimizer: {1e3 * o['median_seconds_per_trial']:.1f} ms per trial, "
            f"{100 * o['median_share_of_trial_kick_time']:.2f} % of its kicks' time (median)"
        )
    return "\n".join(lines)
