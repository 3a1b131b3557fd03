"""The plan search's store: an Optuna study in an RDB storage (SQLite file, PostgreSQL
or MySQL server), checked before anything is written.

A search's settings (its objective, space, kicks and sampler) are the study's user
attribute ``fkmujoco.settings``; a study of that name made with other settings is
refused, naming the first setting that differs. Opening is in two steps so that bad
input writes nothing: :func:`probe_storage` only reads (an SQLite file that does not
exist is not created; a server's empty database gets no tables), then
:func:`open_study` creates what is missing. Each trial a process asks carries that
process's runner token (``fkmujoco.runner``, the ``--out`` folder's), so that a
resumed search finishes its own interrupted trials and leaves other machines' alone.
"""

from __future__ import annotations

import json
import warnings
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any
from urllib.parse import urlsplit

import optuna

from fkmujoco.errors import UserError

SETTINGS_ATTR = "fkmujoco.settings"
RUNNER_ATTR = "fkmujoco.runner"
START_ATTR = "fkmujoco.start"
"""On a start trial: the id of the plan it plays."""
PLAN_ATTR = "fkmujoco.plan"
"""On a played trial: its plan's 16 numbers as played (after the projection)."""
RATES_ATTR = "fkmujoco.rates"
ILLEGAL_ATTR = "fkmujoco.illegal"
CONNECT_TIMEOUT = 10
"""s to wait for a database server before its URL counts as one that cannot be opened."""


def masked(url: str) -> str:
    """``url`` without its password (for reports and messages)."""
    parts = urlsplit(url)
    if parts.password is None:
        return url
    netloc = parts.netloc.replace(f":{parts.password}@", ":***@")
    return parts._replace(netloc=netloc).geturl()


def _sqlite_path(url: str) -> Path | None:
    if not url.startswith("sqlite:"):
        return None
    rest = url[len("sqlite:") :]
    if not rest.startswith("///"):
        raise UserError(f"--storage {url!r}: an SQLite store is sqlite:///FILE")
    path = rest[3:]
    if path in ("", ":memory:"):
        raise UserError(f"--storage {url!r}: an in-memory store does not survive the search")
    return Path(path)


def _engine_kwargs(url: str) -> dict[str, Any]:
    scheme = url.split(":", 1)[0]
    if scheme.startswith(("postgresql", "mysql")):
        return {"connect_args": {"connect_timeout": CONNECT_TIMEOUT}}
    return {}


def _first_line(exc: BaseException) -> str:
    text = str(exc).strip()
    return text.splitlines()[0] if text else type(exc).__name__


def probe_storage(url: str, will_create: Path | None = None) -> Any | None:
    """The storage at ``url`` if it holds Optuna's tables (opened without writing), None
    if it holds no study yet; a UserError if it cannot be opened. ``will_create`` is a
    folder the search will create (an SQLite file in it needs no existing parent)."""
    path = _sqlite_path(url)
    if path is not None:
        if path.is_dir():
            raise UserError(f"--storage {url!r} cannot be opened: {path} is a folder")
        if not path.exists():
            parent = path.resolve().parent
            if not parent.is_dir() and not (
                will_create is not None and parent == will_create.resolve()
            ):
                raise UserError(
                    f"--storage {url!r} cannot be opened: its folder {parent} does not exist"
                )
            return None
    try:
        import sqlalchemy

        engine = sqlalchemy.create_engine(url, **_engine_kwargs(url))
        with engine.connect() as conn:
            tables = set(sqlalchemy.inspect(conn).get_table_names())
        engine.dispose()
    except ImportError as exc:
        hint = " (pip install 'fkmujoco[postgres]')" if url.startswith("postgres") else ""
        raise UserError(
            f"--storage {masked(url)!r} cannot be opened: its database driver "
            f"{exc.name} is not installed{hint}"
        ) from None
    except Exception as exc:  # SQLAlchemy's ArgumentError, OperationalError, ...
        raise UserError(f"--storage {masked(url)!r} cannot be opened: {_first_line(exc)}") from None
    if "studies" not in tables:
        return None
    return _rdb(url)


def _sqlite_pragmas(dbapi_connection: Any, _record: Any) -> None:
    """Write-ahead log, synced at checkpoints: a commit costs about 1 ms instead of an
    fsync each (28 ms per parameter on this machine, measured: 16 parameters a trial
    would take 0.45 s), and a killed process still loses no committed trial (only an
    operating-system crash could lose the last commits)."""
    cur = dbapi_connection.cursor()
    cur.execute("PRAGMA journal_mode=WAL")
    cur.execute("PRAGMA synchronous=NORMAL")
    cur.close()


def _rdb(url: str) -> Any:
    import sqlalchemy

    try:
        storage = optuna.storages.RDBStorage(url, engine_kwargs=_engine_kwargs(url))
    except Exception as exc:  # an old schema, a server gone since the probe, ...
        raise UserError(f"--storage {masked(url)!r} cannot be opened: {_first_line(exc)}") from None
    if url.startswith("sqlite:"):
        sqlalchemy.event.listen(storage.engine, "connect", _sqlite_pragmas)
        storage.engine.dispose()  # connections made before the listener are dropped
    return storage


def close_storage(storage: Any) -> None:
    """Close the store's connections (an SQLite file then folds its write-ahead log in)."""
    storage.remove_session()
    storage.engine.dispose()


def check_study(storage: Any | None, name: str, settings: Mapping[str, Any]) -> bool:
    """Whether study ``name`` exists in ``storage``; a UserError if it was made with
    other settings (or not by this program). Reads only."""
    if storage is None:
        return False

    try:
        study_id = storage.get_study_id_from_name(name)
    except KeyError:
        return False
    old = storage.get_study_user_attrs(study_id).get(SETTINGS_ATTR)
    if old is None:
        raise UserError(
            f"study {name!r} in the store was not made by fkmujoco design (no settings); "
            "use another --study-name"
        )
    new = json.loads(json.dumps(dict(settings)))
    for key in sorted(set(old) | set(new)):
        if old.get(key, "<missing>") != new.get(key, "<missing>"):
            raise UserError(
                f"study {name!r} in the store was made with other settings: {key} was "
                f"{old.get(key, '<missing>')!r}, now {new.get(key, '<missing>')!r}; "
                "use another --study-name or the same settings"
            )
    if storage.get_study_directions(study_id) != [optuna.study.StudyDirection.MAXIMIZE]:
        raise UserError(f"study {name!r} in the store does not maximise one value")
    return True


def left_to_play(storage: Any | None, name: str, trials: int, runner: str | None) -> bool:
    """Whether a search for ``trials`` finished trials of study ``name`` in ``storage``
    (as :func:`probe_storage` opened it) has anything left to play: fewer finished
    trials, or one of ``runner``'s interrupted (the trials a resume finishes first).
    Reads only, so that a finished search is checked before anything is written, as a
    resumed one is: a search with nothing left to play adds no kick of any physics."""
    if storage is None:
        return True
    try:
        study_id = storage.get_study_id_from_name(name)
    except KeyError:
        return True
    states = (optuna.trial.TrialState.COMPLETE, optuna.trial.TrialState.RUNNING)
    found = storage.get_all_trials(study_id, deepcopy=False, states=states)
    complete = sum(t.state == optuna.trial.TrialState.COMPLETE for t in found)
    if complete < trials:
        return True
    return runner is not None and any(
        t.state == optuna.trial.TrialState.RUNNING and t.user_attrs.get(RUNNER_ATTR) == runner
        for t in found
    )


MAX_RESAMPLES = 1000
"""Samples a sampler may draw for one trial before the search gives up on its space."""


def make_sampler(
    settings: Mapping[str, Any], rule: Callable[[dict[str, float]], str | None] | None = None
) -> Any:
    """The study's sampler from its settings (see docs/design.md for the choice), drawing
    again while ``rule`` names a broken plan rule (:class:`RuledSampler`)."""
    seed = int(settings["seed"]) % (2**32)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", optuna.exceptions.ExperimentalWarning)
        if settings["sampler"] == "cmaes":
            # the search space is centred on the base plan, so CMA-ES's default mean (the
            # centre) is the base plan and its default step (range / 6) is reach / 3
            inner = optuna.samplers.CmaEsSampler(
                seed=seed, popsize=settings.get("popsize"), warn_independent_sampling=False
            )
        else:
            inner = optuna.samplers.TPESampler(
                seed=seed, multivariate=True, constant_liar=True, warn_independent_sampling=False
            )
    return inner if rule is None else RuledSampler(inner, rule)


class RuledSampler(optuna.samplers.BaseSampler):
    """A sampler whose joint sample keeps the plan rules: the inner sampler draws
    again (resampling, the standard constraint handling of evolution strategies)
    while ``rule(sample)`` names a broken rule, so that a rejected sample costs one
    draw, not a trial in the store (about 0.1 s of Optuna's storage per trial on
    this machine). Drawing again is safe for CMA-ES (a second ``sample_relative`` on
    the same trial restores the same state and draws afresh) and TPE (stateless but
    for its random state). ``rejections[trial number]`` counts the draws thrown away."""

    def __init__(self, inner: Any, rule: Callable[[dict[str, float]], str | None]) -> None:
        self.inner, self.rule = inner, rule
        self.rejections: dict[int, int] = {}
        self.last_problem: str | None = None

    def infer_relative_search_space(self, study, trial):
        return self.inner.infer_relative_search_space(study, trial)

    def sample_relative(self, study, trial, search_space):
        for k in range(MAX_RESAMPLES):
            params = self.inner.sample_relative(study, trial, search_space)
            why = self.rule(params) if params else None
            if why is None:
                self.rejections[trial.number] = k
                return params
            self.last_problem = why
        self.rejections[trial.number] = MAX_RESAMPLES
        return params  # still illegal: the search tells it FAIL and names the rule

    def sample_independent(self, study, trial, param_name, param_distribution):
        return self.inner.sample_independent(study, trial, param_name, param_distribution)

    def before_trial(self, study, trial):
        self.inner.before_trial(study, trial)

    def after_trial(self, study, trial, state, values):
        self.inner.after_trial(study, trial, state, values)

    def reseed_rng(self):
        self.inner.reseed_rng()


def open_study(
    url: str,
    name: str,
    settings: Mapping[str, Any],
    rule: Callable[[dict[str, float]], str | None] | None = None,
) -> tuple[Any, bool, Any]:
    """The study (made if missing, with ``settings`` stored), whether it was made now,
    and its storage (for :func:`close_storage`); its sampler draws again while ``rule``
    names a broken plan rule."""
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    storage = _rdb(url)
    made = not check_study(storage, name, settings)
    study = optuna.create_study(
        storage=storage,
        study_name=name,
        direction="maximize",
        sampler=make_sampler(settings, rule),
        load_if_exists=True,
    )
    if made:
        study.set_user_attr(SETTINGS_ATTR, json.loads(json.dumps(dict(settings))))
    return study, made, storage
