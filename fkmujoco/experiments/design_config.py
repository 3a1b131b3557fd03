"""The options of a plan search (``DesignConfig``) and of its held-out verdict
(``HeldOutConfig``): one default each, field metadata driving flags, help and TOML.

Written in the style of :mod:`fkmujoco.experiments.learn_config` (its ``_opt`` field
metadata and converters, imported from there, so that there is one machinery), and
light on purpose: ``fkmujoco design --help`` builds its flags from these fields without
loading numpy, MuJoCo or Optuna.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from fkmujoco.errors import UserError
from fkmujoco.experiments.config import config_path, read_toml
from fkmujoco.experiments.learn_config import _bool, _float, _opt, _str, _whole, flag

SAMPLERS = ("cmaes", "tpe")
MAX_TRIALS = 100_000
MAX_KICKS = 100_000
"""Kicks per defense per trial (and per held-out cell): more is a typo."""
MAX_SEED = 2**63 - 1
SPOT_X = (0.5, 4.0)
SPOT_Y = (0.5, 2.5)
"""m: the quadrant the objective averages over, the hull of the study's 32-spot grid (the
learning study's continuous spots, docs/free-kick-plans.md), legal spots only."""


def _opt_int(text: Any) -> int | None:
    return None if text is None else _whole(text)


@dataclass(frozen=True)
class DesignConfig:
    """A plan search: its objective, its space, its budget, its optimiser and its store."""

    defense: str | None = _opt(
        None,
        _str,
        "the objective's defense D, or a weighted mixture D=W,D=W (goal rate weighted by W); "
        "required",
        "D",
    )
    base: str | None = _opt(
        None,
        _str,
        "the plan the search starts from and is centred on (an id of --plans); required",
        "ID",
    )
    plans: str | None = _opt(
        None, _str, "plans file of --base and --start (default: the built-in six)", "FILE",
        path=True,
    )  # fmt: skip
    start: str | None = _opt(
        None,
        _str,
        "comma-separated plan ids played first, as the search's starting points (default: "
        "the base); each must lie in the space",
        "IDS",
    )
    reach: float = _opt(
        1.0,
        _float,
        "m: every setup and target coordinate moves within this of the base plan's "
        "(CMA-ES starts at the base with a step of reach/3)",
        "M",
    )
    kicks: int = _opt(48, _whole, "kicks per defense per trial (the same spots and seeds for "
                      "every trial: common random numbers)", "K")  # fmt: skip
    trials: int = _opt(
        100,
        _whole,
        "trials to finish (the start plans included); more extends the same search",
        "N",
    )
    seed: int = _opt(0, _whole, "seed of the kicks' spots and seeds and of the sampler", "S")
    sampler: str = _opt(
        "cmaes",
        _str,
        "Optuna sampler: CMA-ES (default, see docs/design.md) or TPE (multivariate)",
        choices=SAMPLERS,
    )
    popsize: int | None = _opt(
        None, _opt_int, "CMA-ES population (default Optuna's, 4 + 3 ln 16 = 12)", "P"
    )
    parallel: int | None = _opt(
        None,
        _opt_int,
        "trials in flight at once (default: enough for 4 kicks per worker)",
        "T",
    )
    storage: str | None = _opt(
        None,
        _str,
        "Optuna RDB storage URL (default sqlite:///OUT/study.db; postgresql+psycopg://... or "
        "mysql+pymysql://... for a store shared by several machines)",
        "URL",
    )
    study_name: str | None = _opt(
        None, _str, "the study's name in the store (default: derived from the objective)", "NAME"
    )
    out: str | None = _opt(
        None,
        _str,
        "folder of the search's kicks, report and figures (default runs/design-NAME); one "
        "that exists is resumed if its options match, else refused",
        "DIR",
        path=True,
    )
    workers: int | None = _opt(None, _opt_int, "processes (default: all cores)", "K")
    backend: str = _opt(
        "local",
        _str,
        "where the kicks run: local processes or Ray (docs/scaling.md)",
        "NAME",
        choices=("local", "ray"),
    )
    address: str | None = _opt(
        None, _str, "with --backend ray: the cluster to join (host:port, or auto)", "ADDR"
    )
    pass_score: str = _opt(
        "heuristic", _str, "how the kicker rates its passes (fkmujoco truth --help)", "NAME"
    )
    json: bool = _opt(False, _bool, "print the report as JSON", switch=True)

    # ------------------------------------------------------------ making one
    @classmethod
    def from_options(
        cls, options: Mapping[str, Any] | None = None, config_file: str | Path | None = None
    ) -> DesignConfig:
        """Defaults < ``config_file`` (TOML, keys as the long flags) < ``options``."""
        return cls(**_given(cls, options, config_file, "design"))

    def replace(self, **changes: Any) -> DesignConfig:
        return dataclasses.replace(self, **changes)

    def objective(self) -> tuple[tuple[str, float], ...]:
        """((defense, weight), ...), weights summing to 1, checked."""
        return parse_objective(self.defense)

    def start_ids(self) -> tuple[str, ...]:
        if not self.start:
            return (self.base,) if self.base else ()
        return tuple(s.strip() for s in self.start.split(",") if s.strip())

    def default_study_name(self) -> str:
        return self.study_name or f"{self.defense.replace(',', '+')}-from-{self.base}"

    def validate(self) -> None:
        """Every value in its meaning, before anything is built or written."""
        self.objective()
        if not self.base:
            raise UserError("--base ID is required (the plan the search starts from)")
        for name, lo, hi in (
            ("kicks", 1, MAX_KICKS),
            ("trials", 1, MAX_TRIALS),
            ("seed", 0, MAX_SEED),
        ):
            v = getattr(self, name)
            if not lo <= v <= hi:
                raise UserError(f"{flag(name)} {v!r} must be in [{lo}, {hi}]")
        if self.popsize is not None and not 4 <= self.popsize <= 10_000:
            # below 4 CMA-ES has one parent and no rank-mu update (cmaes divides by zero)
            raise UserError(f"--popsize {self.popsize!r} must be in [4, 10000]")
        if self.popsize is not None and self.sampler != "cmaes":
            raise UserError("--popsize is CMA-ES's; it needs --sampler cmaes")
        if self.parallel is not None and not 1 <= self.parallel <= 10_000:
            raise UserError(f"--parallel {self.parallel!r} must be in [1, 10000]")
        if not math.isfinite(self.reach) or self.reach <= 0:
            raise UserError(f"--reach {self.reach!r} must be a finite number > 0 (m)")
        _check_run_options(self)
        if self.study_name is not None and not self.study_name.strip():
            raise UserError("--study-name must not be empty")
        if self.storage is not None and "://" not in self.storage:
            raise UserError(
                f"--storage {self.storage!r} is not a database URL "
                "(sqlite:///FILE, postgresql+psycopg://USER@HOST/DB, mysql+pymysql://...)"
            )
        from fkmujoco.game.pass_scores import pass_score_name

        pass_score_name(self.pass_score)


@dataclass(frozen=True)
class HeldOutConfig:
    """The held-out verdict of finished searches: their best plans on fresh kicks."""

    designs: str | None = _opt(
        None, _str, "comma-separated folders of finished searches (fkmujoco design --out); "
        "required", "DIRS", path=True,
    )  # fmt: skip
    kicks: int = _opt(
        960, _whole, "fresh kicks per defense of each search's objective, for its best plan "
        "and, paired on the same spots and seeds, its base plan", "K",
    )  # fmt: skip
    cross_kicks: int = _opt(
        480, _whole, "fresh kicks for each best plan against each other defense (the first "
        "of that defense's held-out kicks; 0: no cross table)", "K",
    )  # fmt: skip
    seed: int = _opt(0, _whole, "seed of the held-out spots and seeds (a stream of its own, "
                     "apart from every search's)", "S")  # fmt: skip
    compare: str | None = _opt(
        None, _str, "further comparators D=ID,D=ID (plans of --plans) played beside the "
        "searches' base plans on defense D's held-out kicks", "PAIRS",
    )  # fmt: skip
    plans: str | None = _opt(
        None, _str, "plans file of --compare (default: the built-in six)", "FILE", path=True
    )
    out: str | None = _opt(None, _str, "output folder; required", "DIR", path=True)
    workers: int | None = _opt(None, _opt_int, "processes (default: all cores)", "K")
    backend: str = _opt("local", _str, "local processes or Ray", "NAME", choices=("local", "ray"))
    address: str | None = _opt(None, _str, "with --backend ray: the cluster to join", "ADDR")
    json: bool = _opt(False, _bool, "print the verdicts as JSON", switch=True)

    @classmethod
    def from_options(
        cls, options: Mapping[str, Any] | None = None, config_file: str | Path | None = None
    ) -> HeldOutConfig:
        return cls(**_given(cls, options, config_file, "held-out"))

    def design_dirs(self) -> tuple[str, ...]:
        return tuple(s.strip() for s in (self.designs or "").split(",") if s.strip())

    def validate(self) -> None:
        if not self.design_dirs():
            raise UserError("--designs DIRS is required (folders of fkmujoco design --out)")
        if not self.out:
            raise UserError("--out DIR is required")
        for name, lo in (("kicks", 1), ("cross_kicks", 0)):
            v = getattr(self, name)
            if not lo <= v <= MAX_KICKS:
                raise UserError(f"{flag(name)} {v!r} must be in [{lo}, {MAX_KICKS}]")
        if self.cross_kicks > self.kicks:
            raise UserError(
                f"--cross-kicks {self.cross_kicks} must be <= --kicks {self.kicks} "
                "(they are the first of a defense's held-out kicks)"
            )
        if not 0 <= self.seed <= MAX_SEED:
            raise UserError(f"--seed {self.seed!r} must be in [0, {MAX_SEED}]")
        _check_run_options(self)


def parse_objective(text: str | None) -> tuple[tuple[str, float], ...]:
    """ "time" or "time=0.5,angle=0.5" as ((defense, weight), ...) with weights summing to
    1; an unknown defense, a weight that is not a number > 0, or a repeat is a UserError."""
    from fkmujoco.game.defenses.registry import defense_name

    if not text or not str(text).strip():
        raise UserError("--defense D (or a mixture D=W,D=W) is required")
    parts = [p.strip() for p in str(text).split(",")]
    out: list[tuple[str, float]] = []
    for p in parts:
        if not p:
            raise UserError(f"--defense {text!r}: an empty part")
        name, _, w = p.partition("=")
        d = defense_name(name)
        try:
            weight = float(w) if w.strip() else 1.0
        except ValueError:
            raise UserError(
                f"--defense {text!r}: weight {w!r} of {name!r} is not a number"
            ) from None
        if not math.isfinite(weight) or weight <= 0:
            raise UserError(f"--defense {text!r}: weight {w!r} of {name!r} must be > 0")
        if d in dict(out):
            raise UserError(f"--defense {text!r}: {d!r} is named twice")
        out.append((d, weight))
    total = sum(w for _, w in out)
    return tuple((d, w / total) for d, w in out)


def _check_run_options(cfg: Any) -> None:
    from fkmujoco.experiments.runner import MAX_WORKERS

    if cfg.workers is not None and not 1 <= cfg.workers <= MAX_WORKERS:
        raise UserError(f"--workers {cfg.workers!r} must be in [1, {MAX_WORKERS}]")
    if cfg.address is not None and cfg.backend != "ray":
        raise UserError(f"--address {cfg.address!r} needs --backend ray")
    if cfg.out and Path(cfg.out).exists() and not Path(cfg.out).is_dir():
        raise UserError(f"--out {cfg.out!r} is a file, not a folder")


PATH_LISTS = ("designs",)
"""Path fields that hold comma-separated paths (each relative to a config file's folder)."""


def option_fields(cls: type) -> tuple[dataclasses.Field, ...]:
    """The fields offered as flags and config keys, in the order of ``--help``."""
    return tuple(f for f in dataclasses.fields(cls) if "conv" in f.metadata)


def _given(
    cls: type, options: Mapping[str, Any] | None, config_file: str | Path | None, table: str
) -> dict[str, Any]:
    """Converted, checked values: defaults < ``config_file`` < ``options`` (None: not
    given); a relative path in the file is relative to its folder; ``[table]`` of the
    file is read if it has one."""
    fields = option_fields(cls)
    known = {f.name for f in fields}
    conf: dict[str, Any] = {}
    if config_file is not None:
        data = read_toml(config_file)
        data = data.get(table, data) if isinstance(data.get(table), dict) else data
        for key, value in data.items():
            dest = key.replace("-", "_")
            if dest not in known:
                raise UserError(f"config file {config_file}: unknown key {key!r}")
            conf[dest] = value
    for key in set(options or {}) - known:
        raise UserError(f"unknown {table} option {key!r}")
    given: dict[str, Any] = {}
    for f in fields:
        value = (options or {}).get(f.name)
        from_file = value is None and f.name in conf
        if from_file:
            value = conf[f.name]
        if value is None:
            continue
        m = f.metadata
        try:
            v = m["conv"](value)
        except UserError as exc:
            raise UserError(f"{flag(f.name)}: {exc}") from None
        if m["choices"] and v not in m["choices"]:
            raise UserError(f"unknown {flag(f.name)} {v!r} (choose from {', '.join(m['choices'])})")
        if from_file and m["path"]:
            if f.name in PATH_LISTS:
                v = ",".join(config_path(config_file, p.strip()) for p in v.split(","))
            else:
                v = config_path(config_file, v)
        given[f.name] = v
    return given
