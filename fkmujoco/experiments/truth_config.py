"""The options of a truth study: ``TruthConfig``, one default each.

Declared with :mod:`fkmujoco.experiments.config`, which derives from the fields the
flags and help of ``fkmujoco truth``, its config-file keys (a flat file, or a
``[truth]`` table; ``grid``, ``plans`` and ``record`` are the flags' names of
``grid_step``, ``plans_file`` and ``record_dir``), the checks at construction and the
record: ``truth.json`` holds the options that decide the kicks (not where they are
written, how many processes play them or whether they are recorded). Light on
purpose, so that ``fkmujoco truth --help`` loads no numpy.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, ClassVar

from fkmujoco.constants import FIELD_2015
from fkmujoco.errors import UserError
from fkmujoco.experiments.config import NUMBER, PAIR, PATH, SWITCH, TEXT, WHOLE, Config, option
from fkmujoco.experiments.runner import (
    MAX_WORKERS,
    address_option,
    allow_mixed_option,
    backend_option,
    check_address,
    connect_timeout_option,
)
from fkmujoco.game.defenses.registry import DEFENSES
from fkmujoco.game.pass_scores import HEURISTIC, PASS_SCORES
from fkmujoco.game.plan_sets import PLAN_SETS

if TYPE_CHECKING:
    import numpy as np

MIN_GRID_STEP = 0.05
"""m: a finer grid than about a ball's width (43 mm) resolves nothing the kicks differ in."""
MAX_KICKS_PER_PLAN = 10**7
"""More kicks than a study can play (about 0.4 s each on one core) is a typo."""
MAX_SEED = 2**63 - 1
HALF_LENGTH, HALF_WIDTH = FIELD_2015.half_length, FIELD_2015.half_width


@dataclass(frozen=True)
class TruthConfig(Config):
    """The options of a truth study; its defaults are the command's defaults."""

    SECTION: ClassVar[str] = "truth"

    defense: str = option(None, TEXT, "defense: {choices}", "D", choices=DEFENSES, required=True)
    kicks_per_plan: int = option(
        1000, WHOLE, "kicks per plan", "N", at_least=1, at_most=MAX_KICKS_PER_PLAN
    )
    grid_step: float = option(
        0.5, NUMBER, "grid step in m (a step beyond the half field spans one spot)", "STEP",
        flag="--grid", at_least=MIN_GRID_STEP, at_most=HALF_LENGTH,
    )  # fmt: skip
    x_range: tuple[float, float] = option(
        (0.5, 4.0), PAIR, "the grid's x range, m", ("LO", "HI"), at_least=-HALF_LENGTH,
        at_most=HALF_LENGTH,
    )  # fmt: skip
    y_range: tuple[float, float] = option(
        (0.5, 2.5), PAIR, "the grid's y range, m", ("LO", "HI"), at_least=-HALF_WIDTH,
        at_most=HALF_WIDTH,
    )  # fmt: skip
    seed: int = option(0, WHOLE, "base seed", at_least=0, at_most=MAX_SEED)
    plans_file: str | None = option(
        None, PATH, "plan set ({names}) or plan file (default: the draft set, fk1-fk6)",
        "NAME|FILE", choices=PLAN_SETS, flag="--plans",
    )  # fmt: skip
    record_dir: str | None = option(
        None, PATH, "record the first episode of every (plan, spot) here", "DIR",
        flag="--record", record=None,
    )  # fmt: skip
    pass_score: str = option(
        HEURISTIC, TEXT, "how the kicker rates its passes: {choices}", "NAME",
        choices=PASS_SCORES, omit_default=True,
    )  # fmt: skip
    """Left out of ``truth.json`` while it is the default, so that every study made
    before the option existed is the same study still."""
    workers: int | None = option(
        None, WHOLE, "processes (default: all cores)", "K", at_least=1, at_most=MAX_WORKERS,
        record=None,
    )  # fmt: skip
    backend: str = backend_option("the kicks")
    address: str | None = address_option()
    connect_timeout: float = connect_timeout_option()
    allow_mixed: bool = allow_mixed_option()
    out: str | None = option(None, PATH, "output folder (default runs/truth-D)", "DIR", record=None)
    json: bool = option(False, SWITCH, "print the summary as JSON", record=None)
    allow_dirty: bool = option(
        False, SWITCH, "start even if tracked files of the git checkout differ from its "
        "commit (truth.json then names them)", record=None,
    )  # fmt: skip

    def check(self) -> None:
        """The rules between options (each was checked alone before)."""
        for flag, (lo, hi) in (("--x-range", self.x_range), ("--y-range", self.y_range)):
            if lo > hi:
                raise UserError(f"{flag} {lo!r} {hi!r}: LO must be <= HI")
        check_address(self.backend, self.address)
        if not len(self.spots()):
            raise UserError(
                f"the grid (step {self.grid_step}, x {self.x_range}, y {self.y_range}) has no "
                "legal free-kick spot"
            )

    def validate(self) -> None:
        """What depends on the file system, before anything is written."""
        if self.record_dir is not None and Path(self.record_dir).exists():
            if not Path(self.record_dir).is_dir():
                raise UserError(f"--record {self.record_dir!r} is a file, not a folder")

    def spots(self) -> np.ndarray:
        """The study's spots: the legal points of its grid, (N, 2)."""
        from fkmujoco.geometry import forward_left_grid

        return forward_left_grid(self.grid_step, self.x_range, self.y_range)

    def reps(self) -> int:
        """Repetitions per (plan, spot): ``kicks_per_plan`` spread over the spots."""
        return max(1, math.ceil(self.kicks_per_plan / len(self.spots())))
