"""Kicker calibration: the force table that makes kicks come out at the
commanded speed, kept as data (``fkmujoco/data/kicker_calibration.json``).

:func:`kicker_calibration` reads the file (the simulator's kicker takes its
table from it); :func:`fkmujoco.physics.studies.calibrate_kicker` measures a new
table with the simulator (it lives beside the kick study it iterates, so that this
module, which the kicker reads, never imports the simulator) and
:func:`write_kicker_calibration` writes it back with what measured it (the
environment, the last residuals), which is what ``fkmujoco physics
--calibrate`` does. The kick study then checks the table.
"""

from __future__ import annotations

import functools
import json
import math
from importlib import resources
from pathlib import Path

import numpy as np

from fkmujoco.constants import KickerCalibration
from fkmujoco.errors import UserError
from fkmujoco.files import write_atomic

SCHEMA = 1
TABLES = ("speeds", "plain", "dribbling")


def calibration_path() -> Path:
    """The package's calibration file."""
    return Path(str(resources.files("fkmujoco") / "data" / "kicker_calibration.json"))


def read_kicker_calibration(path: str | Path) -> KickerCalibration:
    """The table in ``path``; a missing or malformed file is a one-line UserError."""
    path = Path(path)
    try:
        data = json.loads(path.read_text())
    except FileNotFoundError:
        raise UserError(f"no kicker calibration file {path}") from None
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise UserError(f"kicker calibration {path} is not readable JSON ({exc})") from None
    if not isinstance(data, dict) or data.get("schema") != SCHEMA:
        raise UserError(f"kicker calibration {path}: expected an object with schema = {SCHEMA}")
    tables = {}
    for key in TABLES:
        values = data.get(key)
        if (
            not isinstance(values, list)
            or not values
            or not all(isinstance(v, (int, float)) and math.isfinite(v) and v > 0 for v in values)
        ):
            raise UserError(
                f"kicker calibration {path}: {key!r} must be a list of positive numbers, "
                f"got {values!r}"
            )
        tables[key] = tuple(float(v) for v in values)
    n = len(tables["speeds"])
    if any(len(tables[k]) != n for k in TABLES) or list(tables["speeds"]) != sorted(
        set(tables["speeds"])
    ):
        raise UserError(
            f"kicker calibration {path}: speeds must increase and every table have {n} entries"
        )
    return KickerCalibration(**tables)


@functools.cache
def kicker_calibration() -> KickerCalibration:
    """The package's table (read once per process)."""
    return read_kicker_calibration(calibration_path())


def write_kicker_calibration(
    cal: KickerCalibration,
    path: str | Path | None = None,
    residuals: dict[str, np.ndarray] | None = None,
    note: str = "",
) -> Path:
    """Write ``cal`` with what measured it (the environment and the residuals of
    the last iteration, measured/commanded - 1 per speed); returns the path."""
    from fkmujoco.provenance import environment

    path = calibration_path() if path is None else Path(path)
    if path.is_dir():
        raise UserError(f"cannot write the kicker calibration to {path}: it is a folder")
    old = json.loads(path.read_text()) if path.is_file() else {}
    data = {
        "schema": SCHEMA,
        "what": old.get("what", "The kicker's force table (fkmujoco.physics.calibration)."),
        **{k: list(getattr(cal, k)) for k in TABLES},
        "measured": {
            "by": "fkmujoco physics --calibrate (fixed-point iteration on the kick study)",
            "note": note,
            "environment": environment(),
            "residuals": None
            if residuals is None
            else {k: [round(float(x), 5) for x in v] for k, v in residuals.items()},
        },
    }
    write_atomic(path, json.dumps(data, indent=2) + "\n")
    kicker_calibration.cache_clear()
    return path
