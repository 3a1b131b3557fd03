"""The options of a learning experiment: ``LearnConfig``, one default each.

Declared with :mod:`fkmujoco.experiments.config`, which derives from the fields the
flags and help of ``fkmujoco learn``, its config-file keys (a flat file, or a
``[learn]`` table), the checks at construction and the record (``run.json``,
:meth:`~fkmujoco.experiments.config.Config.describe`). Light on purpose (the standard
library, :mod:`fkmujoco.constants` and the registries only): ``fkmujoco learn --help``
builds its flags from these fields without loading numpy or scikit-learn. The
learner's numbers come from :data:`fkmujoco.constants.LEARNER`, the same the GP bank
and the policies read.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, ClassVar

from fkmujoco.constants import FIELDS, LEARNER
from fkmujoco.errors import UserError
from fkmujoco.experiments.config import (
    NUMBER,
    PATH,
    SWITCH,
    TABLE,
    TEXT,
    WHOLE,
    Config,
    option,
)
from fkmujoco.experiments.runner import (
    MAX_WORKERS,
    address_option,
    allow_mixed_option,
    backend_option,
    check_address,
    connect_timeout_option,
)
from fkmujoco.files import check_writable_folder
from fkmujoco.game.defenses.registry import DEFENSES
from fkmujoco.learning.registry import POLICIES

BUILTIN_TRUTH = "builtin:synthetic"
MAX_RUNS = 100_000
MAX_KICKS = 10_000
"""More kicks per run than a GP bank can take (its fit is cubic in the kicks)."""
MAX_SEED = 2**63 - 1


@dataclass(frozen=True)
class LearnConfig(Config):
    """The options of a learning experiment: one default each (the order of ``--help``
    and of ``run.json``)."""

    SECTION: ClassVar[str] = "learn"

    policy: str = option(
        "gp-ucb", TEXT, "policy: {names} (gp-ucb is the paper's; docs/learning.md)", "P",
        choices=POLICIES,
    )  # fmt: skip
    source: str = option(
        "surrogate",
        TEXT,
        "reward source: Bernoulli(rbar) from the map, or the MuJoCo simulator (needs --defense)",
        choices=("surrogate", "sim"),
    )
    defense: str | None = option(
        None, TEXT, "defense team for --source sim: {names}", "D", choices=DEFENSES
    )
    truth: str | None = option(
        None,
        PATH,
        "true reward map, CSV x,y,plan,reward (default: the built-in "
        "synthetic 6-plan map on the 32-point forward-left grid)",
        "MAP",
    )
    runs: int = option(20, WHOLE, "independent runs", "R", at_least=1, at_most=MAX_RUNS)
    kicks: int = option(50, WHOLE, "free kicks per run", "K", at_least=1, at_most=MAX_KICKS)
    seed: int = option(
        0, WHOLE, "seed of everything, >= 0 (same seed, same results)", "S", at_least=0,
        at_most=MAX_SEED,
    )  # fmt: skip
    spots: str = option(
        "grid",
        TEXT,
        "draw spots from the map's points (exact regret) or "
        "uniformly inside them (interpolated rbar)",
        choices=("grid", "continuous"),
    )
    field: str = option("2015", TEXT, "field geometry for spot legality", choices=tuple(FIELDS))
    plans: str | None = option(
        None,
        TEXT,
        "comma-separated plan ids for --source sim without --truth (--plans, the old "
        "spelling, still works; kick and truth's --plans is a plan set or file)",
        "IDS",
        aliases=("--plan-ids",),
    )
    beta: float | None = option(
        None,
        NUMBER,
        "exploration weight (default: the policy's own; gp-ucb, cgp-ucb, gpc-ucb 1.0, linucb "
        "alpha 1.0, gp-ucb-schedule: scale of Srinivas beta_t, 1); must be >= 0",
        "B",
        at_least=0,
        record="settings",
    )
    length_scale: float = option(
        LEARNER.length_scale, NUMBER, "GP RBF length scale, m", "L", above=0, record="settings"
    )
    amplitude: float = option(
        LEARNER.amplitude, NUMBER, "GP prior standard deviation of rbar", "A", above=0,
        record="settings",
    )  # fmt: skip
    noise: float = option(
        LEARNER.noise, NUMBER, "GP noise variance of one 0/1 reward", "V", above=0,
        record="settings",
    )  # fmt: skip
    prior_mean: float | None = option(
        None, NUMBER, f"GP prior mean r0 in [0, 1], a constant (default {LEARNER.prior_mean})",
        "M", at_least=0, at_most=1, record="settings",
    )  # fmt: skip
    prior_map: str | None = option(
        None, PATH, "informative prior: r0(s, a) = this reward map interpolated", "FILE",
        record="settings",
    )  # fmt: skip
    fit_hyperparameters: bool = option(
        False,
        SWITCH,
        "fit the GP kernel by marginal likelihood after every kick (slower)",
        record="settings",
    )
    epsilon: float = option(
        LEARNER.epsilon, NUMBER, "exploration probability of eps-greedy", "E", at_least=0,
        at_most=1, record="settings",
    )  # fmt: skip
    delta: float = option(
        LEARNER.delta, NUMBER, "confidence delta of gp-ucb-schedule", "D", record="settings"
    )
    plan_correlation: float = option(
        LEARNER.plan_correlation,
        NUMBER,
        "cgp-ucb: prior correlation of two plans at one spot",
        "RHO",
        record="settings",
    )
    json: bool = option(False, SWITCH, "print the results as JSON", record=None)
    out: str | None = option(
        None,
        PATH,
        "write run.json, records.csv, results.json and per_kick.csv here; a folder that "
        "exists is resumed if its options match, else refused",
        "DIR",
        record=None,
    )
    resume: bool = option(
        False, SWITCH, "continue the runs saved in --out DIR (the default for a folder that "
        "exists)", record=None,
    )  # fmt: skip
    record: str | None = option(
        None, PATH, "write the experiment as a Rerun recording (.rrd): every kick of the "
        "store, rebuilt whole when it grows, never rewritten smaller", "FILE", record=None,
    )  # fmt: skip
    force: bool = option(
        False, SWITCH, "replace a --record file that holds another experiment or more kicks",
        record=None,
    )  # fmt: skip
    record_episodes: str | None = option(
        None,
        PATH,
        "with --source sim: write every simulated kick as DIR/kick_NNNN.rrd",
        "DIR",
        record=None,
    )
    workers: int = option(
        1, WHOLE, "processes the runs are spread over (for --source sim: one simulator each)",
        "K", at_least=1, at_most=MAX_WORKERS, record=None,
    )  # fmt: skip
    backend: str = backend_option("the runs (with --workers > 1 or on a cluster)")
    address: str | None = address_option()
    connect_timeout: float = connect_timeout_option()
    allow_mixed: bool = allow_mixed_option()
    allow_dirty: bool = option(
        False, SWITCH, "with --out or --record: start even if tracked files of the git "
        "checkout differ from its commit (run.json then names them)", record=None,
    )  # fmt: skip
    sim: Mapping[str, Any] = option(
        {},
        TABLE,
        "the [sim] table of a config file: keyword arguments of the simulator source",
        flag="",
        record=None,
    )

    # ------------------------------------------------------------ checking it
    def check(self) -> None:
        """The rules between options (each was checked alone before)."""
        check_address(self.backend, self.address)
        if self.prior_map is not None and self.prior_mean is not None:
            raise UserError("give --prior-mean or --prior-map, not both")
        if self.source == "sim" and not self.defense:
            raise UserError("--source sim needs --defense D")
        if self.record_episodes and self.source != "sim":
            raise UserError("--record-episodes needs --source sim")
        if self.resume and not self.out:
            raise UserError("--resume needs --out DIR")

    def validate(self) -> None:
        """What depends on the file system, before anything is built or written."""
        if self.out and Path(self.out).exists() and not Path(self.out).is_dir():
            raise UserError(f"--out {self.out!r} is a file, not a folder")
        if self.record_episodes and Path(self.record_episodes).is_file():
            raise UserError(f"--record-episodes {self.record_episodes!r} is a file, not a folder")
        if self.record:
            if Path(self.record).is_dir():
                raise UserError(f"--record {self.record!r} is a folder, not a file")
            if not Path(self.record).resolve().parent.is_dir():
                raise UserError(f"folder for --record {self.record!r} does not exist")
            check_writable_folder(Path(self.record).resolve().parent, f"--record {self.record!r}")
        if self.source == "sim":
            _check_sim_options(self.sim)


def _check_sim_options(sim: Mapping[str, Any]) -> None:
    """[sim] keys must be the simulator source's own (named in the error otherwise)."""
    import inspect

    from fkmujoco.experiments.sim_source import SimSource

    params = inspect.signature(SimSource.__init__).parameters
    allowed = [p for p in params if p not in ("self", "defense", "record_dir")]
    for key in sim:
        if key not in allowed:
            raise UserError(f"[sim]: unknown key {key!r} (known: {', '.join(allowed)})")
    if "vision_noise" in sim:
        v = sim["vision_noise"]
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or v < 0:
            raise UserError(f"[sim]: vision_noise {v!r} must be a finite number >= 0 (m)")
    if "plans_file" in sim and not isinstance(sim["plans_file"], str):
        raise UserError(f"[sim]: plans_file {sim['plans_file']!r} must be a path")
