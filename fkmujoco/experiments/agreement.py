"""Does a replayed study agree with the study, statistically? (``fkmujoco replay``)

On the machine and versions that made a study, every kick replays bit for bit. On
another CPU, or under other versions of MuJoCo, dm-control or numba, floating point
rounds differently and a chaotic game amplifies it: some kicks come out differently
(between a Xeon and an AMD EPYC, 80 of 120 replayed kicks were identical). What can
then be asked is whether the goal rates are the same, within noise: whether the maps
hold.

The replay plays the study's own kicks (same seeds), so each replayed kick is paired
with the study's. Per (plan, spot) cell the test is **McNemar's exact test**: of the
kicks whose reward changed, ``lost`` went from a goal to no goal and ``gained`` the
other way; if the two machines play the same game up to chaos, a changed kick is as
likely to go either way, so ``lost ~ Binomial(lost + gained, 1/2)``. Kicks that came
out the same carry no evidence either way (they are what pairing buys: a test that
ignored it, such as Fisher's on the two rates, would count them as noise and lose
power).

The verdict combines three tests, each at a third of the level (Bonferroni), so
that a consistent replay is called inconsistent with probability at most ``alpha``:

* **sign**: all ``lost`` against all ``gained`` (exact binomial, two-sided): catches a
  goal rate that moved the same way everywhere (a change of friction, of the kicker),
  and has power even when each cell holds one replayed kick (``--kicks``);
* **pooled**: ``T = sum over cells of (lost - gained)^2 / (lost + gained)``, the sum
  of the per-cell McNemar statistics, with its exact null distribution (each cell's
  ``lost`` Binomial(n, 1/2), independent) estimated from ``draws`` seeded draws:
  catches many cells that moved a little, in either direction (``--per-cell``);
* **Holm** over the N per-cell p-values: catches one cell that moved a lot.

``K of N cells within their 95 % interval`` counts the cells whose own test does not
reject at 5 % (unadjusted: about 5 % of the cells of a consistent replay fall outside,
fewer since the exact test is conservative).
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import asdict, dataclass, field

ALPHA = 0.05
"""The level of the verdict: a consistent replay is called inconsistent at most this often."""
DRAWS = 20_000
"""Draws of the pooled statistic's null distribution (its p-value to about +-0.003)."""


@dataclass
class CellAgreement:
    """One (plan, spot) cell: its replayed kicks paired with the study's."""

    plan: str
    x: float
    y: float
    kicks: int
    study_goals: int
    replay_goals: int
    lost: int
    """Goals in the study that the replay did not score."""
    gained: int
    """Goals of the replay that the study did not score."""
    p_value: float
    """McNemar's exact test, two-sided (1 when no reward changed)."""


@dataclass
class Agreement:
    """The statistical comparison of a replay with its study (see the module)."""

    cells: list[CellAgreement]
    alpha: float
    within: int
    """Cells whose own test does not reject at 5 %."""
    holm_differing: list[dict]
    """Cells that differ after Holm's correction at alpha / 3: plan, x, y, p-value."""
    pooled_statistic: float
    pooled_p_value: float
    lost: int
    gained: int
    sign_p_value: float
    """All lost against all gained: whether the goal rate moved overall."""
    consistent: bool
    test: str = field(
        default="McNemar's exact test per (plan, spot) cell on the paired kicks; verdict: "
        "the sign test of all changed kicks, the pooled sum of McNemar statistics (exact "
        "null by simulation) and Holm over the cells, each at alpha/3"
    )

    @property
    def verdict(self) -> str:
        n = len(self.cells)
        head = "statistically consistent" if self.consistent else "statistically INCONSISTENT"
        return (
            f"{head}: {self.within} of {n} cells within their 95 % interval; "
            f"{self.lost} replayed kicks lost a goal, {self.gained} gained one (sign test "
            f"p = {self.sign_p_value:.3g}), pooled test p = {self.pooled_p_value:.3g}, "
            f"{len(self.holm_differing)} cell(s) differ after Holm (each test at "
            f"{self.alpha / 3:.3g}, overall {self.alpha:g})"
        )

    def as_json(self) -> dict:
        return {**asdict(self), "verdict": self.verdict}


def mcnemar_p(lost: int, gained: int) -> float:
    """Two-sided exact McNemar p-value: ``lost`` of ``lost + gained`` changed kicks
    against Binomial(n, 1/2); 1 when nothing changed."""
    from scipy.stats import binomtest

    n = lost + gained
    return 1.0 if n == 0 else float(binomtest(lost, n, 0.5).pvalue)


def holm(p_values: list[float], alpha: float) -> list[bool]:
    """Holm's step-down: which hypotheses are rejected at family-wise level ``alpha``."""
    order = sorted(range(len(p_values)), key=lambda i: p_values[i])
    m = len(p_values)
    rejected = [False] * m
    for rank, i in enumerate(order):
        if p_values[i] > alpha / (m - rank):
            break
        rejected[i] = True
    return rejected


def pooled_test(changed: list[tuple[int, int]], draws: int = DRAWS, seed: int = 0) -> tuple:
    """``(T, p)``: the sum of per-cell McNemar statistics over cells with a changed
    kick, and its exact-null p-value estimated from ``draws`` seeded draws."""
    import numpy as np

    cells = [(lo, ga) for lo, ga in changed if lo + ga > 0]
    if not cells:
        return 0.0, 1.0
    n = np.array([lo + ga for lo, ga in cells], dtype=float)
    lost = np.array([lo for lo, _ in cells], dtype=float)
    observed = float(np.sum((2 * lost - n) ** 2 / n))
    rng = np.random.default_rng(seed)
    exceed, chunk = 0, max(1, 2_000_000 // len(n))  # a few MB of draws at a time
    for start in range(0, draws, chunk):
        sim = rng.binomial(n.astype(int), 0.5, size=(min(chunk, draws - start), len(n)))
        null = np.sum((2 * sim - n) ** 2 / n, axis=1)
        exceed += int(np.sum(null >= observed - 1e-9))
    return observed, (1 + exceed) / (1 + draws)


def agreement(
    pairs: Iterable[tuple[str, float, float, int, int]],
    alpha: float = ALPHA,
    seed: int = 0,
    draws: int = DRAWS,
) -> Agreement:
    """Compare replayed kicks with the study's: ``pairs`` of (plan, x, y, study reward,
    replay reward), one per replayed kick."""
    by_cell: dict[tuple, list[tuple[int, int]]] = {}
    for plan, x, y, old, new in pairs:
        by_cell.setdefault((plan, round(float(x), 6), round(float(y), 6)), []).append(
            (int(old), int(new))
        )
    cells = []
    for (plan, x, y), kicks in sorted(by_cell.items()):
        lost = sum(1 for o, n in kicks if o == 1 and n == 0)
        gained = sum(1 for o, n in kicks if o == 0 and n == 1)
        cells.append(
            CellAgreement(
                plan, x, y, len(kicks), sum(o for o, _ in kicks), sum(n for _, n in kicks),
                lost, gained, mcnemar_p(lost, gained),
            )
        )  # fmt: skip
    p = [c.p_value for c in cells]
    level = alpha / 3  # three tests, Bonferroni
    rejected = holm(p, level)
    statistic, pooled_p = pooled_test([(c.lost, c.gained) for c in cells], draws, seed)
    lost, gained = sum(c.lost for c in cells), sum(c.gained for c in cells)
    differing = [
        {"plan": c.plan, "x": c.x, "y": c.y, "p_value": c.p_value}
        for c, r in zip(cells, rejected, strict=True)
        if r
    ]
    sign_p = mcnemar_p(lost, gained)
    return Agreement(
        cells=cells,
        alpha=alpha,
        within=sum(1 for v in p if v >= 0.05),
        holm_differing=differing,
        pooled_statistic=statistic,
        pooled_p_value=pooled_p,
        lost=lost,
        gained=gained,
        sign_p_value=sign_p,
        consistent=not differing and pooled_p >= level and sign_p >= level,
    )
