"""Two kickers' truth maps side by side: the calibrated kicker's (runs/calibrated) beside
the heuristic kicker's (runs/paper), per defense.

Written 2026-12-17 before the calibrated maps existed; it measures the game only (no
learner): the goal rate and the phase that failed, the maps' plan contrast (best-plan
share, the best plan's lead over the second, best-fixed regret), the roughness the
issue measured (the spot-by-plan component's correlation at the same spot between
independent halves of the kicks, and between grid neighbours 0.5 m apart), and how
often the same seeded kick ends the same in both games. With a ``controls.json`` in
``runs/calibrated/controls`` it adds the learners' criterion beside the study's.

    python -m studies.compare_kickers

Writes runs/calibrated/compare.json and prints Markdown tables. The same measures of
another pair of studies (added 2026-12-17 07:15 UTC, before the principled set's
calibrated maps existed; the draft set's output is unchanged):

    python -m studies.compare_kickers CALIBRATED_ROOT HEURISTIC_ROOT

e.g. ``runs/calibrated/plans-principled runs/plans-principled``; it writes
``CALIBRATED_ROOT/compare.json``, and uses the defenses whose maps both roots have.
"""

import argparse
import json
from collections import Counter
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from fkmujoco.errors import UserError
from fkmujoco.experiments.truth import read_kicks
from studies._cli import REPO, run_study, study_parser, write_result

HERE = REPO / "runs" / "calibrated"
"""The calibrated kicker's study."""
BASE = REPO / "runs" / "paper"
"""The heuristic kicker's study."""
DEFENSES = ("time", "angle", "combined", "none")
PHASES = ("none", "pass", "reception", "shot", "goalie")


def matrix(rows, parity=None):
    """Goal rate (spots x plans) of the rows (of one rep parity, if given)."""
    spots = sorted({(r["x"], r["y"]) for r in rows})
    plans = sorted({r["plan"] for r in rows})
    g = np.zeros((len(spots), len(plans)))
    n = np.zeros_like(g)
    si = {s: i for i, s in enumerate(spots)}
    pi = {p: j for j, p in enumerate(plans)}
    for r in rows:
        if parity is not None and r["rep"] % 2 != parity:
            continue
        i, j = si[(r["x"], r["y"])], pi[r["plan"]]
        g[i, j] += r["reward"]
        n[i, j] += 1
    return np.array(spots), plans, g / np.maximum(n, 1)


def interaction(m):
    return m - m.mean(1, keepdims=True) - m.mean(0, keepdims=True) + m.mean()


def roughness(rows):
    """Correlation of the spot-by-plan component: same spot (halves), neighbours (halves)."""
    spots, _, a = matrix(rows, 0)
    _, _, b = matrix(rows, 1)
    ia, ib = interaction(a), interaction(b)
    same = float(np.corrcoef(ia.ravel(), ib.ravel())[0, 1])
    d = np.hypot(*(spots[:, None, :] - spots[None, :, :]).transpose(2, 0, 1))
    pairs = np.argwhere(np.isclose(d, 0.5))
    nb = float(np.corrcoef(ia[pairs[:, 0]].ravel(), ib[pairs[:, 1]].ravel())[0, 1])
    return {"same_spot": round(same, 3), "neighbours": round(nb, 3), "pairs": len(pairs)}


def contrast(rows):
    spots, plans, m = matrix(rows)
    srt = np.sort(m, 1)
    best = m.argmax(1)
    fixed = m.mean(0).argmax()
    return {
        "per_plan": {p: round(float(m[:, j].mean()), 3) for j, p in enumerate(plans)},
        "best_share": {p: round(float(np.mean(best == j)), 3) for j, p in enumerate(plans)},
        "best_plan_mean": round(float(srt[:, -1].mean()), 3),
        "lead_median": round(float(np.median(srt[:, -1] - srt[:, -2])), 3),
        "best_fixed_regret": round(float((srt[:, -1] - m[:, fixed]).mean()), 3),
        "regions": int(regions(spots, m)),
    }


def regions(spots, m):
    """Separate best-plan regions on the 0.5 m grid (4-neighbour connected components)."""
    best = m.argmax(1)
    key = {tuple(np.round(s, 3)): i for i, s in enumerate(spots)}
    seen, count = set(), 0
    for i in range(len(spots)):
        if i in seen:
            continue
        count += 1
        stack = [i]
        while stack:
            k = stack.pop()
            if k in seen:
                continue
            seen.add(k)
            x, y = spots[k]
            for dx, dy in ((0.5, 0), (-0.5, 0), (0, 0.5), (0, -0.5)):
                j = key.get((round(x + dx, 3), round(y + dy, 3)))
                if j is not None and j not in seen and best[j] == best[k]:
                    stack.append(j)
    return count


def summary(rows):
    n = len(rows)
    ph = Counter(r["phase"] for r in rows)
    return {
        "kicks": n,
        "goal_rate": round(sum(r["reward"] for r in rows) / n, 4),
        "phase": {p: round(ph[p] / n, 3) for p in PHASES},
        "receiver": dict(sorted(Counter(str(r["receiver"]) for r in rows).items())),
        **contrast(rows),
        "roughness": roughness(rows),
    }


def paired(a, b):
    key = lambda r: (r["plan"], r["x"], r["y"], r["rep"])  # noqa: E731
    ra = {key(r): r for r in a}
    both = [(ra[key(r)], r) for r in b if key(r) in ra]
    same = np.mean([x["reward"] == y["reward"] for x, y in both])
    recv = np.mean([x["receiver"] == y["receiver"] for x, y in both])
    return {"pairs": len(both), "same_reward": round(float(same), 3),
            "same_receiver": round(float(recv), 3)}  # fmt: skip


def learners(here=HERE, base=BASE):
    out = {}
    for name, root in (("heuristic", base), ("calibrated", here)):
        f = root / "controls" / "controls.json"
        if f.exists():
            c = json.loads(f.read_text())
            out[name] = {
                d: {k: {"ratio": v["ratio"], "ratio_ci95": v["ratio_ci95"]}
                    for k, v in c["defenses"][d]["learners"].items()}
                for d in c["defenses"]
            }  # fmt: skip
    return out


def build_parser() -> argparse.ArgumentParser:
    p = study_parser("studies.compare_kickers", __doc__)
    p.add_argument(
        "roots",
        metavar="CALIBRATED_ROOT HEURISTIC_ROOT",
        nargs="*",
        help=f"the two studies (default: {HERE.relative_to(REPO)} {BASE.relative_to(REPO)})",
    )
    return p


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m studies.compare_kickers [CALIBRATED_ROOT HEURISTIC_ROOT]``."""
    return run_study(build_parser(), _run, argv)


def _run(a: argparse.Namespace) -> None:
    if len(a.roots) not in (0, 2):
        raise UserError(f"give both roots or neither, not {' '.join(a.roots)!r}")
    here, base_root = (Path(a.roots[0]), Path(a.roots[1])) if a.roots else (HERE, BASE)
    out = {}
    for d in DEFENSES:
        f = here / f"truth-{d}" / "kicks.csv"
        if not all((r / f"truth-{d}" / "map.csv").exists() for r in (here, base_root)):
            continue  # not finished
        cal, base = read_kicks(f), read_kicks(base_root / f"truth-{d}" / "kicks.csv")
        out[d] = {
            "heuristic": summary(base),
            "calibrated": summary(cal),
            "paired": paired(base, cal),
        }
    out["learners"] = learners(here, base_root)
    write_result(here / "compare.json", json.dumps(out, indent=1) + "\n")
    print(
        "| defense | kicker | goal rate | failed: pass / reception / shot / goalie | "
        "best-plan mean | lead (median) | best-fixed regret | regions | rough: same / nb |"
    )
    print("|---|---|---|---|---|---|---|---|---|")
    for d in DEFENSES:
        if d not in out:
            continue
        for k in ("heuristic", "calibrated"):
            s = out[d][k]
            ph = s["phase"]
            r = s["roughness"]
            print(f"| {d} | {k} | {s['goal_rate']:.3f} | {ph['pass']:.2f} / {ph['reception']:.2f}"
                  f" / {ph['shot']:.2f} / {ph['goalie']:.2f} | {s['best_plan_mean']:.3f} | "
                  f"{s['lead_median']:.3f} | {s['best_fixed_regret']:.3f} | {s['regions']} | "
                  f"{r['same_spot']:.2f} / {r['neighbours']:.2f} |")  # fmt: skip
    for d in DEFENSES:
        if d in out:
            print(d, "paired:", out[d]["paired"], "best share:", out[d]["calibrated"]["best_share"])


if __name__ == "__main__":
    raise SystemExit(main())
