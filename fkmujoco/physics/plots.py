"""PNG plots of the physics studies for docs/physics.md."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from fkmujoco.errors import UserError
from fkmujoco.files import save_figure


def write_physics_plots(series: dict[str, np.ndarray], folder: str | Path) -> list[Path]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = Path(folder)
    if not out.is_dir():
        raise UserError(f"plot folder {str(out)!r} does not exist")
    written = []
    if "rollout_5_t" in series:
        fig, ax = plt.subplots(figsize=(6.4, 3.6))
        for v0 in ("3", "5"):
            t, v = series[f"rollout_{v0}_t"], series[f"rollout_{v0}_v"]
            ax.plot(t, v, label=f"kick {v0} m/s (simulated)")
        # the two-phase reference it should follow (TIGERs/ER-Force numbers)
        t = np.linspace(0, 3, 300)
        for v0 in (3.0, 5.0):
            vs = v0 * 0.66
            ts = (v0 - vs) / 3.0
            ref = np.where(t < ts, v0 - 3.0 * t, np.maximum(vs - 0.26 * (t - ts), 0))
            ax.plot(t, ref, "k:", lw=1)
        ax.plot([], [], "k:", lw=1, label="reference -3.0 / 0.66 / -0.26 m/s^2")
        ax.set_xlabel("time after kick [s]")
        ax.set_ylabel("ball speed [m/s]")
        ax.set_title("Ball roll-out: sliding then rolling (MuJoCo contact, no velocity rule)")
        ax.grid(alpha=0.3)
        ax.legend()
        fig.tight_layout()
        p = out / "ball_speed_profile.png"
        save_figure(fig, p, dpi=110)
        plt.close(fig)
        written.append(p)
    if "kick_plain" in series:
        fig, ax = plt.subplots(figsize=(5.0, 4.0))
        for mode in ("plain", "dribbling"):
            cmd, meas = series[f"kick_{mode}_cmd"], series[f"kick_{mode}"]
            ax.plot(
                cmd,
                meas,
                "o-",
                label=f"{mode} (ball {'held by roller' if mode == 'dribbling' else 'resting'})",
            )
        ax.plot([0, 8.5], [0, 8.5], "k:", lw=1, label="commanded")
        ax.fill_between([0, 8.5], [0, 8.5 * 0.95], [0, 8.5 * 1.05], color="0.85", label="±5 %")
        ax.set_xlabel("commanded kick speed [m/s]")
        ax.set_ylabel("measured ball speed [m/s]")
        ax.set_title("Kick calibration")
        ax.grid(alpha=0.3)
        ax.legend()
        fig.tight_layout()
        p = out / "kick_calibration.png"
        save_figure(fig, p, dpi=110)
        plt.close(fig)
        written.append(p)
    return written
