"""``fkmujoco held-out``: the honest measure of finished plan searches.

A search's best plan is the best of many noisy estimates on the same kicks, so its own
goal rate is biased upward. Here each search's best designed plan (its ``best.toml``)
is played on fresh kicks: spots and seeds from a stream of their own
(:data:`~fkmujoco.experiments.design.HELD_OUT_STREAM`), the same kicks for every plan,
so that each comparison is paired. Against each defense of a search's objective the
best plan plays ``kicks`` kicks beside the search's base plan (and any further
comparators named); against every other defense ``cross_kicks`` (the first of that
defense's held-out kicks), the cross table.

Outputs in ``out``: ``held-out.json`` (what is played), ``kicks.csv`` (every kick,
flushed; an interrupted verdict resumes), ``verdicts.json`` and ``verdicts.md`` (rates,
paired differences with 95 % intervals, the search's own estimate beside them),
``plans.toml`` (the designed plans, for ``kick``, ``truth`` and ``learn``),
``plan-set.toml`` (each search's winner: its designed plan if it beats every comparator
on the held-out kicks, else the best comparator), and ``plans.png``, each written whole
(:mod:`fkmujoco.files`). A verdict started from a git checkout whose tracked files
differ from the commit is refused unless ``--allow-dirty``; a finished verdict run
again plays nothing and changes no file.
"""

from __future__ import annotations

import json
import math
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from fkmujoco.errors import UserError
from fkmujoco.experiments.design import (
    HELD_OUT_STREAM,
    KICK_FIELDS,
    init_design_worker,
    kick_design,
    play_design_kick,
)
from fkmujoco.experiments.design_config import HeldOutConfig
from fkmujoco.experiments.progress import progress_bar
from fkmujoco.experiments.runner import Backend, default_workers, make_backend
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
from fkmujoco.game.defenses.registry import DEFENSES
from fkmujoco.game.plan_space import plan_from_vector, plan_vector
from fkmujoco.game.plans import Plan, get_plan, load_plans, plans_toml

HELD_OUT_FIELDS = ("plan",) + KICK_FIELDS[1:]
Z95 = 1.959963984540054


@dataclass(frozen=True)
class Searched:
    """One finished search, as the verdict needs it."""

    folder: Path
    name: str
    objective: tuple[tuple[str, float], ...]
    best: Plan
    base: Plan
    search_value: float
    pass_score: str


def read_search(folder: str | Path) -> Searched:
    """The search in ``folder`` (its design.json, report.json and best.toml)."""
    f = Path(folder)
    try:
        conf = json.loads((f / "design.json").read_text())
        report = json.loads((f / "report.json").read_text())
    except (OSError, ValueError) as exc:
        raise UserError(f"--designs {str(f)!r} is not a finished search ({exc})") from None
    if not (f / "best.toml").exists() or not report.get("best_designed"):
        raise UserError(f"--designs {str(f)!r} has no designed plan yet (best.toml)")
    best = load_plans(f / "best.toml")[0]
    b = conf["base"]
    base = plan_from_vector(b["plan"], b["id"])
    objective = tuple((str(d), float(w)) for d, w in conf["objective"])
    return Searched(
        f, conf["study_name"], objective, best, base, float(report["best_designed"]["value"]),
        conf.get("pass_score", "heuristic"),
    )  # fmt: skip


def parse_compare(text: str | None, plans: Sequence[Plan]) -> dict[str, list[Plan]]:
    """ "angle=pr3,time=fk4" as {defense: [plans]} from ``plans``."""
    out: dict[str, list[Plan]] = {}
    for part in (text or "").split(","):
        if not part.strip():
            continue
        d, sep, pid = part.partition("=")
        if not sep or not pid.strip():
            raise UserError(f"--compare {text!r}: {part!r} is not DEFENSE=PLAN")
        out.setdefault(DEFENSES.key(d), []).append(get_plan(list(plans), pid.strip()))
    return out


@dataclass(frozen=True)
class Cell:
    plan: Plan
    defense: str
    kicks: int


def _cells(
    searches: Sequence[Searched], compare: dict[str, list[Plan]], kicks: int, cross: int
) -> list[Cell]:
    cells: dict[tuple[str, str], Cell] = {}
    numbers: dict[str, np.ndarray] = {}

    def add(plan: Plan, defense: str, n: int) -> None:
        v = plan_vector(plan)
        if plan.id in numbers and not np.array_equal(numbers[plan.id], v):
            raise UserError(f"two different plans are called {plan.id!r}")
        numbers[plan.id] = v
        old = cells.get((plan.id, defense))
        if n > 0 and (old is None or old.kicks < n):
            cells[(plan.id, defense)] = Cell(plan, defense, n)

    defenses = list(dict.fromkeys(d for s in searches for d, _ in s.objective))
    defenses += [d for d in compare if d not in defenses]
    for s in searches:
        own = [d for d, _ in s.objective]
        for d in own:
            add(s.best, d, kicks)
            add(s.base, d, kicks)
        for d in defenses:
            if d not in own:
                add(s.best, d, cross)
    for d, plans in compare.items():
        for p in plans:
            add(p, d, kicks)
    return list(cells.values())


def _paired(a: np.ndarray, b: np.ndarray) -> dict[str, float]:
    """Mean of a - b over paired kicks, its 95 % normal interval, and both rates."""
    d = a.astype(float) - b.astype(float)
    n = len(d)
    se = float(d.std(ddof=1) / math.sqrt(n)) if n > 1 else math.nan
    m = float(d.mean())
    return {
        "n": n,
        "rate": float(a.mean()),
        "rate_comparator": float(b.mean()),
        "difference": m,
        "ci95": [m - Z95 * se, m + Z95 * se],
        "se": se,
    }


def _rate(a: np.ndarray) -> dict[str, float]:
    n = len(a)
    p = float(a.mean())
    h = Z95 * math.sqrt(max(p * (1 - p), 1e-12) / n)
    return {"n": n, "rate": p, "ci95": [p - h, p + h]}


def run_held_out(
    cfg: HeldOutConfig, progress: bool = True, backend: Backend | None = None
) -> dict[str, Any]:
    """Play every missing held-out kick into ``cfg.out``, then write the verdicts.

    Every check (options, searches, plans, git tree, folder) comes before anything is
    written; a verdict with nothing left to play writes nothing new (the files are
    rewritten only if what they say changed, keeping the last run's ``new_kicks``,
    ``wall_seconds`` and ``environment``)."""
    if not isinstance(cfg, HeldOutConfig):
        raise UserError(f"run_held_out needs a HeldOutConfig, not {cfg!r}")
    cfg.validate()
    searches, compare, plans, cells = held_out_cells(cfg)
    workers = cfg.workers or default_workers()
    out = Path(cfg.out)
    changes = check_clean_tree(cfg.allow_dirty, [out], "a held-out verdict")
    conf = held_out_record(cfg, searches, cells) | {"environment": record_of(changes)}
    old = check_config(out / "held-out.json", conf, growable=(EARLIER,))
    out = prepare_folder(out)
    design = kick_design(cfg.seed, cfg.kicks, HELD_OUT_STREAM)
    with FolderLock(out):
        table = Table(out / "kicks.csv", HELD_OUT_FIELDS, _parse)
        done = table.read()
        have = {(r["plan"], r["defense"], r["kick"]) for r in done}
        tasks = [
            (c.plan.id, c.plan, c.defense, k, float(design.spots[k][0]),
             float(design.spots[k][1]), int(design.seeds[k]))
            for k in range(cfg.kicks)
            for c in cells
            if k < c.kicks and (c.plan.id, c.defense, k) not in have
        ]  # fmt: skip
        mixed = check_physics(out / "held-out.json", old, cfg.allow_mixed) if tasks else ""
        keep_earlier(conf, old, mixed)
        if tasks or old is None:
            write_config(out / "held-out.json", conf)
        t0 = time.perf_counter()
        rows = done
        if tasks:
            rows = _play(cfg, tasks, table, done, cells, searches, workers, progress, backend)
        result = verdicts(searches, compare, cells, rows)
        last = None if tasks else _read_json(out / "verdicts.json")
        if last is not None:  # nothing played: keep what the last run said of itself
            result.update({k: last.get(k) for k in ("new_kicks", "wall_seconds", "environment")})
        else:
            result.update(
                new_kicks=len(tasks),
                wall_seconds=time.perf_counter() - t0,
                environment=record_of(changes),
            )
        changed = write_config(out / "verdicts.json", result, if_changed=True)
        write_atomic(out / "verdicts.md", verdict_markdown(result), if_changed=True)
        _write_plans(out, searches, result, plans, compare, figure=changed)
    return result


def held_out_record(
    cfg: HeldOutConfig, searches: Sequence[Searched], cells: Sequence[Cell]
) -> dict[str, Any]:
    """What ``held-out.json`` records (the environment aside): the options that decide
    the kicks, the searches as read (folder, study, best plan and its numbers, base) and
    every (plan, defense, kicks) cell played."""
    return cfg.describe(
        stream=HELD_OUT_STREAM,
        pass_score=searches[0].pass_score,
        searches=[
            {
                "folder": str(s.folder),
                "study": s.name,
                "best": s.best.id,
                "best_plan": plan_vector(s.best).tolist(),
                "base": s.base.id,
            }
            for s in searches
        ],
        cells=[[c.plan.id, c.defense, c.kicks] for c in cells],
    )


def held_out_cells(cfg: HeldOutConfig) -> tuple[list[Searched], dict, list[Plan], list[Cell]]:
    """The searches of ``cfg`` (read from their folders), its comparators, the plans of
    ``--plans`` and the cells to play: everything a verdict needs before a kick."""
    searches = [read_search(f) for f in cfg.design_dirs()]
    if len({s.pass_score for s in searches}) != 1:
        raise UserError("--designs: the searches were played with different pass scores")
    plans = load_plans(cfg.plans)
    compare = parse_compare(cfg.compare, plans)
    return searches, compare, plans, _cells(searches, compare, cfg.kicks, cfg.cross_kicks)


def _play(
    cfg: HeldOutConfig,
    tasks: list[tuple],
    table: Table,
    done: list[dict],
    cells: Sequence[Cell],
    searches: Sequence[Searched],
    workers: int,
    progress: bool,
    backend: Backend | None,
) -> list[dict]:
    """Play ``tasks`` into ``table`` (each row flushed as it comes); every row after."""
    table.open(done)
    try:
        runner = backend or make_backend(
            cfg.backend, workers, cfg.address, allow_mixed=cfg.allow_mixed
        )
        total = sum(c.kicks for c in cells)
        bar = progress_bar(total, "held-out", "kick", progress, total - len(tasks))
        try:
            init = (searches[0].pass_score,)
            for row in runner.run(init_design_worker, init, play_design_kick, tasks):
                row["plan"] = row.pop("trial")
                table.append(row)
                bar.update(1)
        finally:
            bar.close()
            if backend is None:
                runner.close()
    finally:
        table.close()
    return table.read()


def _read_json(path: Path) -> dict[str, Any] | None:
    try:
        data = json.loads(path.read_text())
    except (OSError, ValueError):
        return None
    return data if isinstance(data, dict) else None


def _parse(row: dict) -> dict:
    if row["wall_seconds"] == "":
        raise ValueError("cut short")
    row["kick"], row["reward"] = int(row["kick"]), int(row["reward"])
    return row


def verdicts(
    searches: Sequence[Searched],
    compare: dict[str, list[Plan]],
    cells: Sequence[Cell],
    rows: Sequence[dict],
) -> dict[str, Any]:
    """The verdict of each search and the cross table, from the held-out kick rows."""
    rewards: dict[tuple[str, str], np.ndarray] = {}
    for c in cells:
        rewards[(c.plan.id, c.defense)] = np.full(c.kicks, -1, dtype=int)
    for r in rows:
        arr = rewards.get((r["plan"], r["defense"]))
        if arr is not None and r["kick"] < len(arr):
            arr[r["kick"]] = r["reward"]
    missing = [k for k, a in rewards.items() if (a < 0).any()]
    if missing:
        raise UserError(f"held-out kicks missing for {missing[0]} (run again to finish them)")

    def comparators(d: str) -> list[Plan]:
        cs = [s.base for s in searches if d in dict(s.objective)] + compare.get(d, [])
        return list({p.id: p for p in cs}.values())

    out: dict[str, Any] = {"searches": [], "cross": {}}
    for s in searches:
        entry: dict[str, Any] = {
            "study": s.name,
            "best": s.best.id,
            "objective": [[d, w] for d, w in s.objective],
            "search_estimate": s.search_value,
            "comparisons": {},
        }
        held = 0.0
        for d, w in s.objective:
            held += w * float(rewards[(s.best.id, d)].mean())
        entry["held_out_rate"] = held
        entry["selection_bias"] = s.search_value - held
        for comp in sorted({p.id: p for d, _ in s.objective for p in comparators(d)}.values(),
                           key=lambda p: p.id):  # fmt: skip
            parts = [(d, w) for d, w in s.objective if (comp.id, d) in rewards]
            if len(parts) != len(s.objective):
                continue
            per = {d: _paired(rewards[(s.best.id, d)], rewards[(comp.id, d)]) for d, _ in parts}
            diff = sum(w * per[d]["difference"] for d, w in parts)
            se = math.sqrt(sum((w * per[d]["se"]) ** 2 for d, w in parts))
            entry["comparisons"][comp.id] = {
                "difference": diff,
                "ci95": [diff - Z95 * se, diff + Z95 * se],
                "rate_comparator": sum(w * per[d]["rate_comparator"] for d, w in parts),
                "per_defense": per,
            }
        comps = entry["comparisons"]
        entry["beats_every_comparator"] = bool(comps) and all(
            c["difference"] > 0 for c in comps.values()
        )
        out["searches"].append(entry)
    defenses = list(dict.fromkeys(d for _, d in rewards))
    for pid in dict.fromkeys(p for p, _ in rewards):
        row: dict[str, Any] = {}
        for d in defenses:
            a = rewards.get((pid, d))
            if a is None:
                continue
            cell = _rate(a)
            cell["vs"] = {
                c.id: _paired(a, rewards[(c.id, d)][: len(a)])["difference"]
                for c in comparators(d)
                if c.id != pid and (c.id, d) in rewards
            }
            row[d] = cell
        out["cross"][pid] = row
    return out


def _winner(entry: dict, searches: Sequence[Searched], compare: dict) -> str:
    """The search's designed plan if it beats every comparator on the held-out kicks,
    else the comparator with the highest held-out rate (the README's rule)."""
    if entry["beats_every_comparator"]:
        return entry["best"]
    comps = entry["comparisons"]
    return max(comps, key=lambda c: (comps[c]["rate_comparator"], c))


def _write_plans(
    out: Path,
    searches: Sequence[Searched],
    result: dict,
    plans: Sequence[Plan],
    compare: dict[str, list[Plan]],
    figure: bool = True,
) -> None:
    """plans.toml, plan-set.toml (each rewritten only if it changes) and, with
    ``figure`` or when it is missing, plans.png."""
    from fkmujoco.experiments.design_figures import plans_figure

    designed = [s.best for s in searches]
    by_id = {p.id: p for p in plans}
    for s in searches:  # a base is its numbers (design.json), named as in --plans if there
        same = s.base.id in by_id and np.array_equal(plan_vector(by_id[s.base.id]),
                                                      plan_vector(s.base))  # fmt: skip
        if not same:
            by_id[s.base.id] = s.base
    by_id.update({p.id: p for p in designed})
    header = (
        "Designed plans (fkmujoco design), one per search, and their held-out goal rates:\n"
        + "\n".join(
            f"{e['best']}: {e['held_out_rate']:.3f} on fresh kicks (search's own "
            f"estimate {e['search_estimate']:.3f})"
            for e in result["searches"]
        )
    )
    write_atomic(out / "plans.toml", plans_toml(designed, header), if_changed=True)
    winners = list(dict.fromkeys(_winner(e, searches, compare) for e in result["searches"]))
    write_atomic(
        out / "plan-set.toml",
        plans_toml(
            [by_id[w] for w in winners],
            "Each search's winner on the held-out kicks: its designed plan if it beats every\n"
            "comparator there (paired difference > 0), else the best comparator.",
        ),
        if_changed=True,
    )
    if not (figure or not (out / "plans.png").exists()):
        return
    comps = list({p.id: p for s in searches for p in [s.base]}.values())
    comps += [p for ps in compare.values() for p in ps if p.id not in {c.id for c in comps}]
    plans_figure(
        {"designed": designed, "hand-drawn": comps},
        out / "plans.png",
        "designed plans (grey: the base each search started from) and the hand-drawn ones",
        under={s.best.id: s.base for s in searches},
    )


def _ci(c: Sequence[float]) -> str:
    return f"[{c[0]:+.3f}, {c[1]:+.3f}]"


def verdict_markdown(result: dict[str, Any]) -> str:
    """The verdicts and the cross table as Markdown tables."""
    lines = [
        "| search | designed plan | search's estimate | held-out rate | comparator | its "
        "held-out rate | difference (95 % CI) |",
        "|---|---|---|---|---|---|---|",
    ]
    for e in result["searches"]:
        for cid, c in e["comparisons"].items():
            lines.append(
                f"| {e['study']} | {e['best']} | {e['search_estimate']:.3f} | "
                f"{e['held_out_rate']:.3f} | {cid} | {c['rate_comparator']:.3f} | "
                f"{c['difference']:+.3f} {_ci(c['ci95'])} |"
            )
    defenses = list(dict.fromkeys(d for row in result["cross"].values() for d in row))
    lines += ["", "| plan | " + " | ".join(defenses) + " |", "|---|" + "---|" * len(defenses)]
    for pid, row in result["cross"].items():
        cells = []
        for d in defenses:
            c = row.get(d)
            if c is None:
                cells.append("")
                continue
            vs = ", ".join(f"{v:+.3f} vs {k}" for k, v in c["vs"].items())
            cells.append(f"{c['rate']:.3f} (n {c['n']}{'; ' + vs if vs else ''})")
        lines.append(f"| {pid} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def verdict_text(result: dict[str, Any]) -> str:
    """The verdicts in a few lines for the terminal."""
    lines = []
    for e in result["searches"]:
        lines.append(
            f"{e['study']}: {e['best']} held-out {e['held_out_rate']:.3f} "
            f"(search's estimate {e['search_estimate']:.3f})"
        )
        for cid, c in e["comparisons"].items():
            lines.append(
                f"  vs {cid} ({c['rate_comparator']:.3f}): {c['difference']:+.3f} {_ci(c['ci95'])}"
            )
    return "\n".join(lines)
