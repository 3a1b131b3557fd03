"""Reward transects, the report: ``summary.json`` and the figures of a transect table
(made by :mod:`studies.transects`).

Per (defense, plan, line): the goal rate along the line, the paired step between
neighbouring points (the same seeds) split by which logged decision changed, the
static switches of the settled decisions; pooled: how often paired kicks end
differently, the reward on either side of the second blocker's switch, the goal rate
split by the kicker's receiver, and how well the committed pass's score predicts the
outcome (:func:`studies.pass_calibration.score_calibration`). Each (defense, plan)
cell is also measured alone, and where two lines meet the same seeds must replay the
same episodes. With another table of the same lines and seeds (another kicker), the
two are compared kick for kick.

    python -m studies.transect_report OUT FIGDIR [--against OTHER]
"""

from __future__ import annotations

import argparse
import csv
import json
import math
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from fkmujoco.errors import UserError
from fkmujoco.game.pass_scores import HEURISTIC
from fkmujoco.game.plans import default_plans, get_plan
from fkmujoco.game.static_decisions import settled_decision
from studies._cli import run_study, shown, study_parser, write_result
from studies.pass_calibration import score_calibration
from studies.stats import Z95, mean_ci
from studies.transects import DEFAULT_DEFENSES, read_transect_kicks, transect_pass_score

DECISIONS = ("blockers_setup", "marks_setup", "blockers_kick", "marks_kick", "receiver")
RULE_OF = {
    "blockers_setup": "second angle blocker (defenses.second_blocker_angle, from x^b)",
    "blockers_kick": "second angle blocker (defenses.second_blocker_angle, from x^b)",
    "marks_setup": "threat ranking and marking (the defense's measure, markers on the top threats)",
    "marks_kick": "threat ranking and marking at the kick",
    "receiver": "the kicker's receiver choice (receiver_choice.choose_receiver, CHOICE_MARGIN)",
}


def _axis(line: str) -> str:
    """The coordinate that varies along a line named "y=..." (x varies) or "x=..."."""
    return "x" if line.startswith("y") else "y"


def _groups(rows: Sequence[dict]) -> dict[tuple, dict[float, dict[int, dict]]]:
    """rows by (defense, plan, line) -> position along the line -> rep -> row."""
    out: dict = {}
    for r in rows:
        pos = float(r[_axis(r["line"])])
        out.setdefault((r["defense"], r["plan"], r["line"]), {}).setdefault(pos, {})[
            int(r["rep"])
        ] = r
    return out


def _modal(values: Sequence) -> object:
    """The most frequent value; ties go to the smallest (deterministic, unlike a set's order)."""
    return min(sorted(set(values), key=str), key=lambda v: -values.count(v))


def _step_by_change(
    at_a: dict, at_b: dict, common: Sequence, diff: Sequence[float]
) -> dict[str, dict[str, dict]]:
    """The paired step split by whether decision ``k`` changed in the pair: the mean
    difference (95 % half-width, pairs) of the pairs where it changed and of those where it
    stayed. A step made by a switching rule sits in the changed pairs (the same-decision
    pairs near 0); one made by the play's geometry shows in both alike."""
    out: dict = {}
    for k in DECISIONS:
        flags = [str(at_a[c][k]) != str(at_b[c][k]) for c in common]
        out[k] = {}
        for label, want in (("changed", True), ("same", False)):
            v = [d for d, f in zip(diff, flags, strict=True) if f == want]
            m, h = mean_ci(v)
            out[k][label] = {"mean_diff": round(m, 4) if v else None,
                             "ci95": round(h, 4) if len(v) > 1 else None, "n": len(v)}  # fmt: skip
    return out


def summarize_transects(rows: Sequence[dict], static: Sequence[dict] = ()) -> dict:
    """Per (defense, plan, line): the goal rate at each point with its 95 % half-width, the
    modal decisions, and for each pair of neighbouring points the paired reward
    difference (same seeds), the share of paired kicks whose decisions differ, and the
    step split by whether each decision changed (:func:`_step_by_change`), with
    the rule that makes each decision. Also the static decision switches along the line,
    and the failed phase per defense."""
    out: dict = {"series": {}, "phases": {}, "half_widths": []}
    for (d, p, line), by_pos in sorted(_groups(rows).items()):
        pos = sorted(by_pos)
        points = []
        for x in pos:
            reps = by_pos[x]
            rew = [r["reward"] for r in reps.values()]
            m, h = mean_ci(rew)
            out["half_widths"].append(h)
            modal = {}
            for k in DECISIONS:
                vals = [str(r[k]) for r in reps.values()]
                top = _modal(vals)
                modal[k] = {"value": top, "share": round(vals.count(top) / len(vals), 3)}
            points.append(
                {"at": x, "n": len(rew), "goal_rate": round(m, 4), "ci95": round(h, 4),
                 "modal": modal}
            )  # fmt: skip
        steps = []
        for a, b in zip(pos[:-1], pos[1:], strict=True):
            common = sorted(set(by_pos[a]) & set(by_pos[b]))
            diff = [by_pos[b][k]["reward"] - by_pos[a][k]["reward"] for k in common]
            m, h = mean_ci(diff)
            changed = {
                k: round(
                    float(np.mean([str(by_pos[a][c][k]) != str(by_pos[b][c][k]) for c in common])),
                    3,
                )
                for k in DECISIONS
            }
            steps.append(
                {"from": a, "to": b, "n": len(common), "paired_diff": round(m, 4),
                 "ci95": round(h, 4), "decision_changed": changed,
                 "by_change": _step_by_change(by_pos[a], by_pos[b], common, diff)}
            )  # fmt: skip
        sw = []
        st = [s for s in static if s["defense"] == d and s["plan"] == p and s["line"] == line]
        ax = _axis(line)
        for s0, s1 in zip(st[:-1], st[1:], strict=False):
            for k in ("blockers_setup", "marks_setup", "marks_targets", "receiver_targets"):
                if s0[k] != s1[k]:
                    sw.append({"at": float(s1[ax]), "decision": k, "from": s0[k], "to": s1[k]})
        out["series"][f"{d}/{p}/{line}"] = {"points": points, "steps": steps, "static_switches": sw}
    for d in sorted({r["defense"] for r in rows}):
        ph = [r["phase"] for r in rows if r["defense"] == d]
        out["phases"][d] = {k: round(ph.count(k) / len(ph), 3) for k in sorted(set(ph))}
        out["phases"][d]["kicks"] = len(ph)
    hw = [h for h in out["half_widths"] if math.isfinite(h)]
    out["half_width_median"] = round(float(np.median(hw)), 3) if hw else None
    out.pop("half_widths")
    out["blocker_boundary"] = blocker_boundary(rows, static)
    out["discordance"] = discordance(rows)
    return out


IDENTITY_FIELDS = (
    "seed",
    "reward",
    "outcome",
    "phase",
    "receiver",
    "kick_time",
    "pass_x",
    "pass_y",
)
"""What two kicks of the same point and seed must share to count as the same episode."""


def shared_point_identity(rows: Sequence[dict]) -> dict:
    """Where two lines meet, the same (defense, plan, point, repetition) is played once per
    line with the same seed: per (defense, plan, point) the repetitions played on more
    than one line and how many of them came out the same episode (``IDENTITY_FIELDS``).
    On one machine every one must; across CPUs the chaotic kick may not
    (docs/reports/reproduction.md)."""
    by: dict[tuple, dict[str, list[dict]]] = {}
    for r in rows:
        pt = (r["defense"], r["plan"], round(float(r["x"]), 6), round(float(r["y"]), 6))
        by.setdefault(pt, {}).setdefault(str(r["rep"]), []).append(r)
    out = {}
    for (d, p, x, y), reps in sorted(by.items()):
        multi = [v for v in reps.values() if len({str(r["line"]) for r in v}) > 1]
        if not multi:
            continue
        same = sum(
            all(str(r[f]) == str(v[0][f]) for r in v for f in IDENTITY_FIELDS) for v in multi
        )
        out[f"{d}/{p}/({x:g}, {y:g})"] = {"repetitions": len(multi), "identical": same}
    return out


def discordance(rows: Sequence[dict]) -> dict:
    """How often two kicks with the same seed at neighbouring points end differently
    (one scores, the other not), split by what changed between them: nothing of the
    logged decisions, or the receiver, the marks at the kick, the blockers. Pooled over
    every (defense, plan, line). If the decisions' switches are what makes the map rough,
    kicks whose decisions agree end alike more often than kicks whose decisions differ."""
    counts: dict[str, list[int]] = {}
    for by_pos in _groups(rows).values():
        pos = sorted(by_pos)
        for a, b in zip(pos[:-1], pos[1:], strict=True):
            for k in set(by_pos[a]) & set(by_pos[b]):
                ra, rb = by_pos[a][k], by_pos[b][k]
                differ = int(ra["reward"] != rb["reward"])
                changed = [c for c in ("receiver", "marks_kick", "blockers_kick")
                           if str(ra[c]) != str(rb[c])]  # fmt: skip
                keys = ["any"] if not changed else [f"{c} changed" for c in changed]
                if not changed:
                    keys = ["no decision changed"]
                for key in keys:
                    counts.setdefault(key, []).append(differ)
    out = {}
    for key, v in sorted(counts.items()):
        m, h = mean_ci(v)
        out[key] = {"p_outcomes_differ": round(m, 3), "ci95": round(h, 3), "pairs": len(v)}
    return out


def blocker_boundary(rows: Sequence[dict], static: Sequence[dict]) -> dict:
    """The reward on either side of the second blocker's switch, paired by seed and pooled
    over plans and defenses: the last simulated point with one blocker against the first
    with two (statically settled), per line. Pooling is what gives the power that one
    point's few kicks cannot."""
    by = _groups(rows)
    diffs: dict[str, list[float]] = {}
    for (d, p, line), by_pos in by.items():
        ax = _axis(line)
        st = {
            float(s[ax]): int(s["blockers_setup"])
            for s in static
            if s["defense"] == d and s["plan"] == p and s["line"] == line
        }
        pos = sorted(by_pos)
        for a, b in zip(pos[:-1], pos[1:], strict=True):
            na, nb = st.get(round(a, 6)), st.get(round(b, 6))
            if na is None or nb is None or na == nb:
                continue
            one, two = (a, b) if na == 1 else (b, a)
            common = set(by_pos[one]) & set(by_pos[two])
            diffs.setdefault(line, []).extend(
                by_pos[two][k]["reward"] - by_pos[one][k]["reward"] for k in common
            )
    out = {}
    for line, v in diffs.items():
        m, h = mean_ci(v)
        out[line] = {"two_minus_one_blocker": round(m, 4), "ci95": round(h, 4), "pairs": len(v)}
    allv = [x for v in diffs.values() for x in v]
    if allv:
        m, h = mean_ci(allv)
        out["pooled"] = {"two_minus_one_blocker": round(m, 4), "ci95": round(h, 4),
                         "pairs": len(allv)}  # fmt: skip
    return out


def plot_transects(
    rows: Sequence[dict], static: Sequence[dict], out_dir: str | Path, suffix: str = ""
) -> list[Path]:
    """One PNG per line, ``transect_<line><suffix>.png``: goal rate (95 % bars) along it, a
    panel per defense and plan (a grid of defenses by plans when the line has every pair,
    else one column of the pairs it has), the static switches of the defense's decisions
    as vertical lines (blockers bold, marks thin) and the modal receiver of the simulated
    kicks as the marker's number."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    summary = summarize_transects(rows, static)["series"]
    lines = sorted({k.split("/")[2] for k in summary})
    defenses = sorted({k.split("/")[0] for k in summary}, key=DEFAULT_DEFENSES.index)
    plans = sorted({k.split("/")[1] for k in summary})
    paths = []
    for line in lines:
        pairs = [(d, p) for d in defenses for p in plans if f"{d}/{p}/{line}" in summary]
        if len(pairs) == len(defenses) * len(plans):
            shape = (len(defenses), len(plans))
            where = {(d, p): (i, j) for i, d in enumerate(defenses) for j, p in enumerate(plans)}
        else:
            shape = (len(pairs), 1)
            where = {dp: (i, 0) for i, dp in enumerate(pairs)}
        fig, axes = plt.subplots(
            *shape, figsize=(max(9.0, 5.5 * shape[1]), 1.0 + 2.8 * shape[0]),
            sharex=True, sharey=True, squeeze=False,
        )  # fmt: skip
        for (d, p), (i, j) in where.items():
            ax = axes[i, j]
            s = summary[f"{d}/{p}/{line}"]
            xs = [pt["at"] for pt in s["points"]]
            ys = [pt["goal_rate"] for pt in s["points"]]
            es = [pt["ci95"] for pt in s["points"]]
            ax.errorbar(xs, ys, yerr=es, fmt="o-", ms=4, capsize=2, lw=1)
            for pt in s["points"]:
                ax.annotate(
                    str(pt["modal"]["receiver"]["value"]), (pt["at"], pt["goal_rate"]),
                    textcoords="offset points", xytext=(0, 6), fontsize=6, ha="center",
                )  # fmt: skip
            for sw in s["static_switches"]:
                if sw["decision"] == "blockers_setup":
                    ax.axvline(sw["at"] - 0.025, color="C3", lw=2, alpha=0.7)
                elif sw["decision"] == "marks_setup":
                    ax.axvline(sw["at"] - 0.025, color="C2", lw=0.8, alpha=0.6)
                elif sw["decision"] == "marks_targets":
                    ax.axvline(sw["at"] - 0.025, color="C1", lw=0.8, ls=":", alpha=0.8)
                elif sw["decision"] == "receiver_targets":
                    ax.axvline(sw["at"] - 0.025, color="C7", lw=0.8, ls="--", alpha=0.8)
            n = min(pt["n"] for pt in s["points"])
            ax.set_title(f"{d}, {p} (n >= {n} a point)", fontsize=9)
            ax.set_ylim(-0.05, 1.05)
            ax.grid(alpha=0.3)
            axes[i, 0].set_ylabel("goal rate")
        for j in range(shape[1]):
            axes[-1, j].set_xlabel(f"{_axis(line)} (m) along {line}")
        fig.suptitle(
            f"Transect {line}: same seeds at every point; red = second blocker switches,\n"
            "green = marks at setup, orange dotted = marks at targets, grey dashed = receiver at "
            "targets; numbers = modal receiver",
            fontsize=9,
        )
        fig.tight_layout()
        path = Path(out_dir) / f"transect_{line.replace('=', '')}{suffix}.png"
        fig.savefig(path, dpi=100)
        plt.close(fig)
        paths.append(path)
    return paths


def grid_neighbours(rows: Sequence[dict], defense: str, step: float = 0.5) -> dict:
    """The committed truth study's kicks (``kicks.csv`` rows) at neighbouring grid spots
    ``step`` apart, same plan: how much the goal rate changes between them, split by
    whether the modal receiver is the same at both and whether the number of blockers
    (settled from x^b, :func:`settled_decision`) is, and whether any settled decision
    (blockers, marks at setup and at the targets, the receiver at the targets) is. Noise
    alone gives a mean absolute change of about sqrt(2 p (1-p) / n) sqrt(2/pi); the table
    reports that too, so a
    category's excess over it is the map's own change."""
    cells: dict[tuple, list[dict]] = {}
    for r in rows:
        cells.setdefault((r["plan"], round(float(r["x"]), 3), round(float(r["y"]), 3)), []).append(
            r
        )
    plan_set = default_plans()
    static: dict[tuple, tuple] = {}
    stats: dict[str, list[tuple[float, float]]] = {}

    def decisions(p: str, s: tuple) -> tuple:
        """(blockers, marks at setup, marks at targets, receiver at targets), settled."""
        if (p, s) not in static:
            plan = get_plan(plan_set, p)
            a, b = settled_decision(defense, plan, s), settled_decision(defense, plan, s, "targets")
            static[(p, s)] = (a["blockers"], a["marks"], b["marks"], b["receiver"])
        return static[(p, s)]

    def repairs(p: str, s: tuple) -> tuple:
        """Which plan points the ball's position pushes out (Plan.for_ball's repairs)."""
        notes = get_plan(plan_set, p).for_ball(np.array(s)).adjustments
        return tuple(sorted(n.split(" moved")[0] for n in notes))

    for (p, x, y), a in cells.items():
        for dx, dy in ((step, 0.0), (0.0, step)):
            b = cells.get((p, round(x + dx, 3), round(y + dy, 3)))
            if b is None:
                continue
            da, db = decisions(p, (x, y)), decisions(p, (round(x + dx, 3), round(y + dy, 3)))
            ra = float(np.mean([k["reward"] for k in a]))
            rb = float(np.mean([k["reward"] for k in b]))
            pbar = 0.5 * (ra + rb)
            noise = math.sqrt(pbar * (1 - pbar) * (1 / len(a) + 1 / len(b))) * math.sqrt(
                2 / math.pi
            )
            rec_a = [k["receiver"] for k in a]
            rec_b = [k["receiver"] for k in b]
            same_rec = _modal(rec_a) == _modal(rec_b)
            same_blk = da[0] == db[0]
            for key in (
                "all",
                "same modal receiver" if same_rec else "modal receiver differs",
                "same blockers" if same_blk else "blockers differ",
                "no settled decision differs" if da == db else "a settled decision differs",
                "same plan repairs"
                if repairs(p, (x, y)) == repairs(p, (round(x + dx, 3), round(y + dy, 3)))
                else "plan repairs differ",
            ):
                stats.setdefault(key, []).append((abs(ra - rb), noise))
    out = {}
    for key, v in sorted(stats.items()):
        d = np.array(v)
        out[key] = {
            "pairs": len(d),
            "mean_abs_change": round(float(d[:, 0].mean()), 4),
            "noise_expectation": round(float(d[:, 1].mean()), 4),
            "ci95": round(float(Z95 * d[:, 0].std(ddof=1) / math.sqrt(len(d))), 4)
            if len(d) > 1
            else None,
        }
    return out


MIN_SPLIT = 20
"""Kicks a receiver needs at a point to be reported (a 95 % half-width of about 0.2)."""


def receiver_split(rows: Sequence[dict]) -> dict:
    """The goal rate at each point split by the receiver the kicker chose, per (defense,
    plan, line). Where the choice varies between seeds at one point, a receiver scoring
    clearly more than the other says the pass score misranks them there: the switch of
    an argmax changes the reward only if its score is not calibrated (docs/reports/diagnostics.md).
    Receivers chosen in fewer than ``MIN_SPLIT`` kicks of a point are left out."""
    out: dict = {}
    for (d, p, line), by_pos in sorted(_groups(rows).items()):
        pts = []
        for x in sorted(by_pos):
            reps = list(by_pos[x].values())
            split = {}
            for rec in sorted({str(r["receiver"]) for r in reps}):
                rew = [r["reward"] for r in reps if str(r["receiver"]) == rec]
                if len(rew) >= MIN_SPLIT:
                    m, h = mean_ci(rew)
                    split[rec or "none"] = {"n": len(rew), "goal_rate": round(m, 4),
                                            "ci95": round(h, 4)}  # fmt: skip
            pts.append({"at": x, "n": len(reps), "receivers": split})
        out[f"{d}/{p}/{line}"] = pts
    return out


def compare_transects(rows: Sequence[dict], base: Sequence[dict]) -> dict:
    """Two transect tables of the same lines and seeds (two kickers, say) kick for kick,
    per (defense, plan, line): at every point the paired difference ``rows - base`` of
    the reward (same repetition, so the same seed) with its 95 % half-width and the share
    of pairs that end with the same reward and go to the same receiver; and for each
    table how rough the series is: how many steps between neighbouring points exceed
    their own paired 95 % interval, and the mean absolute step."""
    mine, theirs = summarize_transects(rows)["series"], summarize_transects(base)["series"]
    ga, gb = _groups(rows), _groups(base)
    out: dict = {}
    for key in sorted(set(ga) & set(gb)):
        pts = []
        for x in sorted(set(ga[key]) & set(gb[key])):
            a, b = ga[key][x], gb[key][x]
            common = sorted(set(a) & set(b))
            m, h = mean_ci([a[k]["reward"] - b[k]["reward"] for k in common])
            pts.append({
                "at": x, "n": len(common), "paired_diff": round(m, 4), "ci95": round(h, 4),
                "same_reward": round(float(np.mean([a[k]["reward"] == b[k]["reward"]
                                                    for k in common])), 3),
                "same_receiver": round(float(np.mean([str(a[k]["receiver"]) == str(b[k]["receiver"])
                                                      for k in common])), 3),
            })  # fmt: skip
        name = "/".join(key)
        out[name] = {"points": pts}
        for label, series in (("rows", mine), ("base", theirs)):
            steps = series[name]["steps"]
            out[name][label] = {
                "steps": len(steps),
                "steps_beyond_ci": sum(abs(t["paired_diff"]) > t["ci95"] for t in steps),
                "mean_abs_step": round(float(np.mean([abs(t["paired_diff"]) for t in steps])), 4)
                if steps else None,
            }  # fmt: skip
    return out


def plot_transect_pair(
    rows: Sequence[dict], base: Sequence[dict], labels: tuple[str, str], path: str | Path
) -> Path:
    """One PNG: the goal rate along each line of both tables (95 % bars), a panel per
    (defense, plan, line) they share, with the modal receiver of each as the number at
    its marker."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    series = [summarize_transects(t)["series"] for t in (rows, base)]
    keys = sorted(set(series[0]) & set(series[1]))
    if not keys:
        raise UserError("the two transect tables share no line, plan and defense")
    fig, axes = plt.subplots(len(keys), 1, figsize=(8.0, 1.2 + 3.0 * len(keys)), squeeze=False)
    for ax, key in zip(axes[:, 0], keys, strict=True):
        for i, (s, label) in enumerate(zip(series, labels, strict=True)):
            pts = s[key]["points"]
            xs = [pt["at"] + (0.01 if i else -0.01) for pt in pts]
            ys = [pt["goal_rate"] for pt in pts]
            ax.errorbar(xs, ys, yerr=[pt["ci95"] for pt in pts], fmt="o-" if i == 0 else "s--",
                        ms=4, capsize=2, lw=1, color=f"C{i}", label=label)  # fmt: skip
            for x, y, pt in zip(xs, ys, pts, strict=True):
                ax.annotate(str(pt["modal"]["receiver"]["value"]), (x, y), color=f"C{i}",
                            textcoords="offset points", xytext=(0, 6 if i == 0 else -11),
                            fontsize=6, ha="center")  # fmt: skip
        d, p, line = key.split("/")
        ax.set_title(f"{d}, {p}, {line}: same seeds in both", fontsize=9)
        ax.set_xlabel(f"{_axis(line)} (m)")
        ax.set_ylabel("goal rate")
        ax.set_ylim(-0.05, 1.05)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="lower right")
    fig.suptitle("Transects of two kickers (numbers: modal receiver)", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return Path(path)


def report_transects(
    out_dir: str | Path, fig_dir: str | Path, against: str | Path | None = None
) -> Path:
    """``out_dir/summary.json`` (:func:`summarize_transects`, :func:`receiver_split` and
    :func:`~studies.pass_calibration.score_calibration`, under ``pass_calibration``, of
    ``out_dir/kicks.csv`` and ``static.csv``) and the figures into ``fig_dir``. With
    ``against`` (another transect folder of the same lines and seeds), also
    :func:`compare_transects` of the two under ``against`` and their figure,
    ``transect-<score>-vs-<its score>.png``. A table played with another pass score
    than the default names its figures ``transect_<line>-<score>.png``."""
    out = Path(out_dir)
    rows = read_transect_kicks(out / "kicks.csv")
    if not rows:
        raise UserError(f"{out / 'kicks.csv'}: no transect kicks to report")
    static: list[dict] = []
    if (out / "static.csv").exists():
        with open(out / "static.csv", newline="") as fh:
            static = list(csv.DictReader(fh))
    score = transect_pass_score(out)
    summary = summarize_transects(rows, static)
    summary["receiver_split"] = receiver_split(rows)
    summary["pass_calibration"] = score_calibration(rows)
    summary["pass_score"] = score
    summary["cells"] = cell_summaries(rows, static)
    summary["shared_points"] = shared_point_identity(rows)
    Path(fig_dir).mkdir(parents=True, exist_ok=True)
    if against is not None:
        base = read_transect_kicks(Path(against) / "kicks.csv")
        if not base:
            raise UserError(f"{Path(against) / 'kicks.csv'}: no transect kicks to compare with")
        their = transect_pass_score(against)
        summary["against"] = {"root": shown(against), "pass_score": their,
                              "series": compare_transects(rows, base)}  # fmt: skip
        plot_transect_pair(
            rows, base, (score, their), Path(fig_dir) / f"transect-{score}-vs-{their}.png"
        )
    write_result(out / "summary.json", json.dumps(summary, indent=1) + "\n")
    plot_transects(rows, static, fig_dir, "" if score == HEURISTIC else f"-{score}")
    return out / "summary.json"


def cell_summaries(rows: Sequence[dict], static: Sequence[dict]) -> dict:
    """The pooled measures (:func:`blocker_boundary`, :func:`discordance`,
    :func:`~studies.pass_calibration.score_calibration`) of each (defense, plan) cell
    alone, keyed ``defense/plan``:
    pooling helps the coarse transects' few kicks a point, but a fine transect's cells
    are each large enough to answer by itself, and a cell's answer should not change
    when another cell joins the table."""
    out = {}
    for d, p in sorted({(r["defense"], r["plan"]) for r in rows}):
        mine = [r for r in rows if r["defense"] == d and r["plan"] == p]
        st = [s for s in static if s["defense"] == d and s["plan"] == p]
        out[f"{d}/{p}"] = {
            "kicks": len(mine),
            "blocker_boundary": blocker_boundary(mine, st),
            "discordance": discordance(mine),
            "pass_calibration": score_calibration(mine),
        }
    return out


def build_parser() -> argparse.ArgumentParser:
    p = study_parser("studies.transect_report", __doc__)
    p.add_argument("out", metavar="OUT", help="a transect folder (kicks.csv, static.csv)")
    p.add_argument("figures", metavar="FIGDIR", help="where the figures go (created)")
    p.add_argument(
        "--against",
        metavar="OTHER",
        help="another transect folder of the same lines and seeds, compared kick for kick",
    )
    return p


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m studies.transect_report``: OUT/summary.json and the figures."""
    return run_study(
        build_parser(), lambda a: print(report_transects(a.out, a.figures, a.against)), argv
    )


if __name__ == "__main__":
    raise SystemExit(main())
