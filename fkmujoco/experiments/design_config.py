"""The options of a plan search (``DesignConfig``) and of its held-out verdict
(``HeldOutConfig``), one default each.

Declared with :mod:`fkmujoco.experiments.config`, which derives from the fields the
flags and help of ``fkmujoco design`` and ``fkmujoco held-out``, their config-file keys
(a flat file, or a ``[design]`` / ``[held-out]`` table), the checks at construction and
the record. What a search records is its *settings* (``design.json`` and the Optuna
study's ``fkmujoco.settings``, :func:`fkmujoco.experiments.design.search_settings`):
the options in the ``settings`` group as they are, and the objective, base and start
plans resolved to their numbers (a plan file's path is not what decides a kick, its
numbers are). Light on purpose: ``fkmujoco design --help`` builds its flags from these
fields without loading numpy, MuJoCo or Optuna.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import ClassVar

from fkmujoco.errors import UserError
from fkmujoco.experiments.config import NUMBER, PATH, PATHS, SWITCH, TEXT, WHOLE, Config, option
from fkmujoco.experiments.runner import (
    MAX_WORKERS,
    address_option,
    allow_mixed_option,
    backend_option,
    check_address,
)
from fkmujoco.game.defenses.registry import DEFENSES
from fkmujoco.game.pass_scores import HEURISTIC, PASS_SCORES
from fkmujoco.game.plan_sets import PLAN_SETS

SAMPLERS = ("cmaes", "tpe")
MAX_TRIALS = 100_000
MAX_KICKS = 100_000
"""Kicks per defense per trial (and per held-out cell): more is a typo."""
MAX_SEED = 2**63 - 1
MIN_POPSIZE = 4
"""Below 4 CMA-ES has one parent and no rank-mu update (cmaes divides by zero)."""
MAX_POPSIZE = 10_000
MAX_PARALLEL = 10_000
SPOT_X = (0.5, 4.0)
SPOT_Y = (0.5, 2.5)
"""m: the quadrant the objective averages over, the hull of the study's 32-spot grid (the
learning study's continuous spots, docs/free-kick-plans.md), legal spots only."""


def _workers_option() -> object:
    return option(
        None, WHOLE, "processes (default: all cores)", "K", at_least=1, at_most=MAX_WORKERS,
        record=None,
    )  # fmt: skip


def _allow_dirty_option(record: str) -> object:
    return option(
        False, SWITCH, "start even if tracked files of the git checkout differ from its "
        f"commit ({record} then names them)", record=None,
    )  # fmt: skip


@dataclass(frozen=True)
class DesignConfig(Config):
    """A plan search: its objective, its space, its budget, its optimiser and its store."""

    SECTION: ClassVar[str] = "design"

    defense: str = option(
        None, TEXT, "the objective's defense D (a name fkmujoco truth --defense takes), or a "
        "weighted mixture D=W,D=W (goal rate weighted by W)", "D", required=True, record=None,
    )  # fmt: skip
    """Recorded as the settings' ``objective`` ((defense, weight) pairs summing to 1)."""
    base: str = option(
        None, TEXT, "the plan the search starts from and is centred on (an id of --plans)",
        "ID", required=True, record=None,
    )  # fmt: skip
    """Recorded as the settings' ``base`` (its id and 16 numbers)."""
    plans: str | None = option(
        None, PATH, "plan set ({names}) or plan file of --base and --start (default: the "
        "draft set, fk1-fk6)", "NAME|FILE", choices=PLAN_SETS, record=None,
    )  # fmt: skip
    start: str | None = option(
        None, TEXT, "comma-separated plan ids played first, as the search's starting points "
        "(default: the base); each must lie in the space", "IDS", record=None,
    )  # fmt: skip
    """Recorded as the settings' ``start`` (each plan's id and numbers)."""
    reach: float = option(
        1.0, NUMBER, "m: every setup and target coordinate moves within this of the base "
        "plan's (CMA-ES starts at the base with a step of reach/3)", "M", above=0,
        record="settings",
    )  # fmt: skip
    kicks: int = option(
        48, WHOLE, "kicks per defense per trial (the same spots and seeds for every trial: "
        "common random numbers)", "K", at_least=1, at_most=MAX_KICKS, record="settings",
    )  # fmt: skip
    trials: int = option(
        100, WHOLE, "trials to finish (the start plans included); more extends the same "
        "search", "N", at_least=1, at_most=MAX_TRIALS,
    )  # fmt: skip
    seed: int = option(
        0, WHOLE, "seed of the kicks' spots and seeds and of the sampler", "S", at_least=0,
        at_most=MAX_SEED, record="settings",
    )  # fmt: skip
    sampler: str = option(
        "cmaes", TEXT, "Optuna sampler: CMA-ES (see docs/design.md) or TPE (multivariate)",
        choices=SAMPLERS, record="settings",
    )  # fmt: skip
    popsize: int | None = option(
        None, WHOLE, "CMA-ES population (default Optuna's, 4 + 3 ln 16 = 12)", "P",
        at_least=MIN_POPSIZE, at_most=MAX_POPSIZE, record="settings",
    )  # fmt: skip
    pass_score: str = option(
        HEURISTIC, TEXT, "how the kicker rates its passes: {choices}", "NAME",
        choices=PASS_SCORES, record="settings",
    )  # fmt: skip
    parallel: int | None = option(
        None, WHOLE, "trials in flight at once (default: enough for 4 kicks per worker)", "T",
        at_least=1, at_most=MAX_PARALLEL, record=None,
    )  # fmt: skip
    """Not a setting: it changes which trials run together, not what a trial is."""
    storage: str | None = option(
        None, TEXT, "Optuna RDB storage URL (default sqlite:///OUT/study.db; "
        "postgresql+psycopg://... or mysql+pymysql://... for a store shared by several "
        "machines)", "URL",
    )  # fmt: skip
    """Recorded without its password ("OUT/study.db" for the default)."""
    study_name: str | None = option(
        None, TEXT, "the study's name in the store (default: derived from the objective)",
        "NAME",
    )  # fmt: skip
    """Recorded as the name used (the derived one by default)."""
    out: str | None = option(
        None, PATH, "folder of the search's kicks, report and figures (default "
        "runs/design-NAME); one that exists is resumed if its options match, else refused",
        "DIR", record=None,
    )  # fmt: skip
    workers: int | None = _workers_option()
    backend: str = backend_option("the kicks")
    address: str | None = address_option()
    json: bool = option(False, SWITCH, "print the report as JSON", record=None)
    allow_dirty: bool = _allow_dirty_option("design.json")
    allow_mixed: bool = allow_mixed_option()

    def check(self) -> None:
        """The rules between options (each was checked alone before)."""
        objective = parse_objective(self.defense)
        canonical = ",".join(
            name if "=" not in part else f"{name}={part.partition('=')[2].strip()}"
            for (name, _), part in zip(objective, self.defense.split(","), strict=True)
        )
        object.__setattr__(self, "defense", canonical)
        object.__setattr__(self, "base", self.base.strip())
        if not self.base:
            raise UserError("--base ID must not be empty (the plan the search starts from)")
        if self.popsize is not None and self.sampler != "cmaes":
            raise UserError("--popsize is CMA-ES's; it needs --sampler cmaes")
        if self.study_name is not None and not self.study_name.strip():
            raise UserError("--study-name must not be empty")
        if self.storage is not None and "://" not in self.storage:
            raise UserError(
                f"--storage {self.storage!r} is not a database URL "
                "(sqlite:///FILE, postgresql+psycopg://USER@HOST/DB, mysql+pymysql://...)"
            )
        check_address(self.backend, self.address)
        self.start_ids()

    def validate(self) -> None:
        """What depends on the file system, before anything is written."""
        _check_out(self.out)

    def objective(self) -> tuple[tuple[str, float], ...]:
        """((defense, weight), ...), weights summing to 1."""
        return parse_objective(self.defense)

    def start_ids(self) -> tuple[str, ...]:
        """The start plans' ids (default: the base)."""
        if self.start is None:
            return (self.base,)
        ids = tuple(s.strip() for s in self.start.split(",") if s.strip())
        if not ids:
            raise UserError(f"--start {self.start!r} names no plan")
        return ids

    def default_study_name(self) -> str:
        """The study's name: ``--study-name``, or ``DEFENSE-from-BASE``."""
        return self.study_name or f"{self.defense.replace(',', '+')}-from-{self.base}"


@dataclass(frozen=True)
class HeldOutConfig(Config):
    """The held-out verdict of finished searches: their best plans on fresh kicks."""

    SECTION: ClassVar[str] = "held-out"

    designs: str = option(
        None, PATHS, "comma-separated folders of finished searches (fkmujoco design --out)",
        "DIRS", required=True, record=None,
    )  # fmt: skip
    """Recorded as ``searches`` (each one's folder, study, best plan and base)."""
    kicks: int = option(
        960, WHOLE, "fresh kicks per defense of each search's objective, for its best plan "
        "and, paired on the same spots and seeds, its base plan", "K", at_least=1,
        at_most=MAX_KICKS,
    )  # fmt: skip
    cross_kicks: int = option(
        480, WHOLE, "fresh kicks for each best plan against each other defense (the first "
        "of that defense's held-out kicks; 0: no cross table)", "K", at_least=0,
        at_most=MAX_KICKS,
    )  # fmt: skip
    seed: int = option(
        0, WHOLE, "seed of the held-out spots and seeds (a stream of its own, apart from "
        "every search's)", "S", at_least=0, at_most=MAX_SEED,
    )  # fmt: skip
    compare: str | None = option(
        None, TEXT, "further comparators D=ID,D=ID (plans of --plans) played beside the "
        "searches' base plans on defense D's held-out kicks", "PAIRS", record=None,
    )  # fmt: skip
    """Recorded as the ``cells`` played."""
    plans: str | None = option(
        None, PATH, "plan set ({names}) or plan file of --compare (default: the draft set)",
        "NAME|FILE", choices=PLAN_SETS, record=None,
    )  # fmt: skip
    out: str = option(None, PATH, "output folder", "DIR", required=True, record=None)
    workers: int | None = _workers_option()
    backend: str = backend_option("the kicks")
    address: str | None = address_option()
    json: bool = option(False, SWITCH, "print the verdicts as JSON", record=None)
    allow_dirty: bool = _allow_dirty_option("held-out.json")
    allow_mixed: bool = allow_mixed_option()

    def check(self) -> None:
        """The rules between options (each was checked alone before)."""
        if not self.design_dirs():
            raise UserError(f"--designs {self.designs!r} names no folder")
        if self.cross_kicks > self.kicks:
            raise UserError(
                f"--cross-kicks {self.cross_kicks} must be <= --kicks {self.kicks} "
                "(they are the first of a defense's held-out kicks)"
            )
        check_address(self.backend, self.address)

    def validate(self) -> None:
        """What depends on the file system, before anything is written."""
        _check_out(self.out)

    def design_dirs(self) -> tuple[str, ...]:
        """The searches' folders."""
        return tuple(s.strip() for s in self.designs.split(",") if s.strip())


def parse_objective(text: str) -> tuple[tuple[str, float], ...]:
    """ "time" or "time=0.5,angle=0.5" as ((defense, weight), ...) with weights summing to
    1 (names by :data:`~fkmujoco.game.defenses.registry.DEFENSES`); an unknown defense, a
    weight that is not a number > 0, or a repeat is a UserError."""
    from fkmujoco.values import number

    if not text.strip():
        raise UserError("--defense D (or a mixture D=W,D=W) is required")
    out: list[tuple[str, float]] = []
    for p in text.split(","):
        if not p.strip():
            raise UserError(f"--defense {text!r}: an empty part")
        name, sep, w = p.partition("=")
        d = DEFENSES.key(name)
        try:
            weight = number(w.strip()) if sep else 1.0
        except UserError:
            raise UserError(
                f"--defense {text!r}: weight {w.strip()!r} of {d!r} is not a number"
            ) from None
        if not weight > 0:
            raise UserError(f"--defense {text!r}: weight {w.strip()!r} of {d!r} must be > 0")
        if d in dict(out):
            raise UserError(f"--defense {text!r}: {d!r} is named twice")
        out.append((d, weight))
    total = sum(w for _, w in out)
    return tuple((d, w / total) for d, w in out)


def _check_out(out: str | None) -> None:
    if out and Path(out).exists() and not Path(out).is_dir():
        raise UserError(f"--out {out!r} is a file, not a folder")
