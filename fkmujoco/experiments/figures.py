"""The paper's Figures 5 and 6 from the study's outputs, as PNG.

Figure 5: the optimal-action map (colour = best plan, intensity = sqrt(rbar)).
Figure 6: regret, optimal reward and chosen reward over kicks, mean with 95 %
intervals, one panel per defense.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np

from fkmujoco.constants import FIELD_2015, FieldGeometry
from fkmujoco.files import save_figure

PLAN_COLOURS = ("#e41a1c", "#377eb8", "#4daf4a", "#984ea3", "#ff7f00", "#a6cee3", "#f781bf")


def pyplot():
    """matplotlib's pyplot on the Agg backend (no display needed), for the package's figures."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _field_quadrant(ax, f: FieldGeometry = FIELD_2015) -> None:
    """Lines of the forward-left quadrant: goal line, half-way line, defense area, goal."""
    hx, hy = f.half_length, f.half_width
    ax.plot([0, hx, hx, 0, 0], [0, 0, hy, hy, 0], color="white", lw=1)
    gw, gd = f.goal_width / 2, f.goal_depth
    ax.plot([hx, hx + gd, hx + gd], [gw, gw, 0], color="0.8", lw=2)
    if f.defense_area == "quarter_circles":
        a = np.linspace(0, math.pi / 2, 40)
        ax.plot(
            np.r_[hx - f.defense_radius, hx - f.defense_radius * np.cos(a)],
            np.r_[0, f.defense_stretch / 2 + f.defense_radius * np.sin(a)],
            color="white",
            lw=1,
        )
    else:
        d, w = f.defense_depth, f.defense_width / 2
        ax.plot([hx, hx - d, hx - d], [w, w, 0], color="white", lw=1)
    ax.set_xlim(-0.05, hx + f.goal_depth + 0.05)
    ax.set_ylim(-0.05, hy + 0.05)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m] (toward the goal)")
    ax.set_ylabel("y [m]")


def optimal_action_image(
    points: np.ndarray, values: np.ndarray, plans: Sequence[str], step: float
) -> tuple[np.ndarray, tuple[float, float, float, float]]:
    """RGB image of the best plan per point, darkened to sqrt(rbar) (paper's Fig. 5)."""
    from matplotlib.colors import to_rgb

    xs = np.round(points[:, 0] / step).astype(int)
    ys = np.round(points[:, 1] / step).astype(int)
    img = np.zeros((ys.max() + 1, xs.max() + 1, 3))
    best = np.argmax(values, axis=1)
    for k in range(len(points)):
        colour = np.array(to_rgb(PLAN_COLOURS[best[k] % len(PLAN_COLOURS)]))
        img[ys[k], xs[k]] = colour * math.sqrt(max(values[k, best[k]], 0.0))
    extent = (-step / 2, xs.max() * step + step / 2, -step / 2, ys.max() * step + step / 2)
    return img, extent


def figure5(
    maps: Mapping[str, tuple[np.ndarray, np.ndarray, Sequence[str]]],
    out: str | Path,
    step: float = 0.1,
) -> Path:
    """``maps``: defense -> (points (N, 2), rbar (N, plans), plan ids)."""
    plt = pyplot()
    n = len(maps)
    fig, axes = plt.subplots(1, n, figsize=(4.6 * n, 4.3), squeeze=False)
    plans: Sequence[str] = ()
    for ax, (defense, (pts, vals, plans)) in zip(axes[0], maps.items(), strict=True):
        img, extent = optimal_action_image(pts, vals, plans, step)
        ax.set_facecolor("black")
        ax.imshow(img, origin="lower", extent=extent, interpolation="nearest")
        _field_quadrant(ax)
        best = np.argmax(vals, axis=1)
        share = ", ".join(
            f"{p} {100 * np.mean(best == j):.0f}%" for j, p in enumerate(plans) if np.any(best == j)
        )
        ax.set_title(f"{defense} defense\n{share}", fontsize=9)
    handles = [
        plt.Line2D([], [], marker="s", ls="", color=PLAN_COLOURS[j % len(PLAN_COLOURS)], label=p)
        for j, p in enumerate(plans)
    ]
    fig.legend(
        handles=handles,
        loc="lower center",
        ncol=len(plans),
        frameon=False,
        bbox_to_anchor=(0.5, -0.01),
    )
    fig.suptitle("Optimal free-kick plan by ball position (intensity = sqrt(expected reward))")
    fig.tight_layout(rect=(0, 0.12, 1, 0.95))
    path = save_figure(fig, out, dpi=120)
    plt.close(fig)
    return path


def figure6(results: Mapping[str, Mapping], out: str | Path, title: str = "") -> Path:
    """``results``: defense -> the learner's results.json (regret/optimal/chosen curves)."""
    plt = pyplot()
    n = len(results)
    fig, axes = plt.subplots(1, n, figsize=(4.6 * n, 3.6), squeeze=False, sharey=True)
    top = 0.0
    for ax, (defense, r) in zip(axes[0], results.items(), strict=True):
        k = np.arange(1, len(r["regret_mean"]) + 1)
        for key, label, colour in (
            ("optimal", "optimal reward", "tab:green"),
            ("chosen", "chosen reward", "tab:blue"),
            ("regret", "regret", "tab:red"),
        ):
            m = np.array(r[f"{key}_mean"], dtype=float)
            ci = np.array(r[f"{key}_ci95"], dtype=float)
            ax.plot(k, m, color=colour, label=label)
            ax.fill_between(k, m - ci, m + ci, color=colour, alpha=0.2, lw=0)
            top = max(top, float(np.nanmax(m + ci)))
        ax.set_title(f"{defense} defense ({r.get('policy', '')}, {r.get('runs', '?')} runs)")
        ax.set_xlabel("free kick")
        ax.grid(alpha=0.3)
    # one range for the shared axis, set after every panel is drawn: a limit set
    # inside the loop would freeze the first panel's range and clip the others
    axes[0][0].set_ylim(0.0, 1.05 * top if top > 0 else 1.0)
    axes[0][0].set_ylabel("expected reward / regret")
    axes[0][0].legend(fontsize=8)
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    path = save_figure(fig, out, dpi=120)
    plt.close(fig)
    return path


def read_map(path: str | Path) -> tuple[np.ndarray, np.ndarray, list[str]]:
    """A reward-map CSV as (points, rbar (N, plans), plans), points in file order."""
    import csv

    rows = list(csv.DictReader(open(path, newline="")))
    plans: list[str] = []
    pts: dict[tuple[float, float], dict[str, float]] = {}
    for r in rows:
        key = (float(r["x"]), float(r["y"]))
        pts.setdefault(key, {})[r["plan"]] = float(r["reward"])
        if r["plan"] not in plans:
            plans.append(r["plan"])
    points = np.array(list(pts))
    values = np.array([[pts[p][a] for a in plans] for p in pts])
    return points, values, plans
