"""Figures of a plan search: its history, and designed plans beside hand-drawn ones
(written whole, :func:`fkmujoco.files.save_figure`)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np

from fkmujoco.constants import FIELD_2015, FieldGeometry
from fkmujoco.experiments.design_config import SPOT_X, SPOT_Y
from fkmujoco.experiments.figures import PLAN_COLOURS, pyplot
from fkmujoco.files import save_figure
from fkmujoco.game.plans import Plan


def history_figure(
    values: Sequence[float],
    kicks_per_trial: int,
    starts: Mapping[str, float],
    out: str | Path,
    title: str = "",
) -> Path:
    """Each finished trial's goal rate and the best so far, against kicks spent (in the
    order the trials finished); the start plans' rates as lines."""
    plt = pyplot()
    v = np.asarray(values, dtype=float)
    kicks = kicks_per_trial * np.arange(1, len(v) + 1)
    fig, ax = plt.subplots(figsize=(7.0, 4.0))
    ax.scatter(kicks, v, s=12, color="0.6", label="trial (search kicks)", zorder=2)
    ax.step(kicks, np.maximum.accumulate(v), where="post", color="#e41a1c", lw=2,
            label="best so far", zorder=3)  # fmt: skip
    for k, (pid, val) in enumerate(starts.items()):
        ax.axhline(val, color=PLAN_COLOURS[(k + 1) % len(PLAN_COLOURS)], ls="--", lw=1,
                   label=f"start {pid}")  # fmt: skip
    ax.set_xlabel("kicks spent")
    ax.set_ylabel("goal rate on the search's kicks")
    ax.set_title(title or "plan search", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    path = save_figure(fig, out, dpi=120)
    plt.close(fig)
    return path


def _half_field(ax, f: FieldGeometry = FIELD_2015) -> None:
    """The attacking half with the project's field lines (recording/field.py's geometry)."""
    from fkmujoco.recording.field import defense_area_outline, field_line_strips

    for strip in field_line_strips(f):
        ax.plot(strip[:, 0], strip[:, 1], color="white", lw=0.8)
    area = defense_area_outline(f, 1)
    ax.plot(area[:, 0], area[:, 1], color="white", lw=0.8)
    gw, gd = f.goal_width / 2, f.goal_depth
    ax.plot([f.half_length, f.half_length + gd, f.half_length + gd, f.half_length],
            [gw, gw, -gw, -gw], color="0.85", lw=1.5)  # fmt: skip
    ax.fill_between(SPOT_X, SPOT_Y[0], SPOT_Y[1], color="white", alpha=0.12, lw=0)
    ax.set_facecolor("#206e30")
    ax.set_xlim(-0.7, f.half_length + gd + 0.1)
    ax.set_ylim(-f.half_width - 0.1, f.half_width + 0.1)
    ax.set_aspect("equal")
    ax.set_xticks([0, 1, 2, 3, 4])
    ax.set_yticks([-3, -2, -1, 0, 1, 2, 3])
    ax.tick_params(labelsize=6)


def draw_plan(ax, plan: Plan, colour: str) -> None:
    """Setup points (circles, numbered) with arrows to their targets (crosses)."""
    for k, (s, t) in enumerate(zip(np.asarray(plan.setups), np.asarray(plan.targets), strict=True)):
        ax.annotate("", xy=t, xytext=s,
                    arrowprops=dict(arrowstyle="->", color=colour, lw=1.4))  # fmt: skip
        ax.plot(*s, "o", ms=7, mfc=colour, mec="black", mew=0.6)
        ax.plot(*t, "x", ms=6, color=colour, mew=2)
        ax.text(s[0], s[1], str(k + 1), fontsize=5, ha="center", va="center", color="black")


def plans_figure(
    groups: Mapping[str, Sequence[Plan]],
    out: str | Path,
    title: str = "",
    under: Mapping[str, Plan] | None = None,
) -> Path:
    """One row per group ("designed", "hand-drawn"), one field per plan: setup points
    (numbered circles) and targets (crosses) for a ball in the quadrant (shaded);
    ``under[plan id]``, if given, is drawn in grey beneath it (a designed plan's base)."""
    plt = pyplot()
    cols = max(len(v) for v in groups.values())
    rows = len(groups)
    fig, axes = plt.subplots(rows, cols, figsize=(2.5 * cols, 3.0 * rows), squeeze=False)
    for r, (label, plans) in enumerate(groups.items()):
        for c in range(cols):
            ax = axes[r, c]
            if c >= len(plans):
                ax.axis("off")
                continue
            _half_field(ax)
            if under and plans[c].id in under:
                draw_plan(ax, under[plans[c].id], "0.75")
            draw_plan(ax, plans[c], PLAN_COLOURS[c % len(PLAN_COLOURS)])
            ax.set_title(f"{label}: {plans[c].id}", fontsize=8)
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    path = save_figure(fig, out, dpi=130)
    plt.close(fig)
    return path
