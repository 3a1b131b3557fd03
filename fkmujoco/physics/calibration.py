"""Kicker calibration: find the force table that makes kicks come out at the
commanded speed. The result is pasted into ``constants.KICKER``; the kick
study then checks it."""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from fkmujoco.constants import KICKER, KickerCalibration
from fkmujoco.physics.scene import SceneOptions
from fkmujoco.physics.simulator import Simulator
from fkmujoco.physics.studies import measure_kick


def calibrate_kicker(
    options: SceneOptions | None = None, iterations: int = 4
) -> tuple[KickerCalibration, dict[str, np.ndarray]]:
    """Fixed-point iteration u <- u * v_wanted / v_measured, per table entry."""
    sim = Simulator(options)
    cal = KICKER
    speeds = np.array(cal.speeds)
    errors: dict[str, np.ndarray] = {}
    for _ in range(iterations):
        sim.kicker = sim.kicker.with_calibration(cal)
        new = {}
        for mode, dribble in (("plain", False), ("dribbling", True)):
            table = np.array(getattr(cal, mode))
            measured = np.array([measure_kick(sim, float(v), dribble)[1] for v in speeds])
            errors[mode] = measured / speeds - 1.0
            new[mode] = tuple(round(float(u), 4) for u in table * speeds / measured)
        cal = replace(cal, **new)
    return cal, errors
