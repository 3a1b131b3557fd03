"""Numbers from the command line, for every command: one parser, one-line errors.

:func:`whole` and :func:`number` turn a command-line string (or check a typed value)
into a number or raise a :class:`~fkmujoco.errors.UserError` naming the value;
:func:`bounded` checks a range with the message every command uses ("--runs 0 must be
in [1, 100000]"); :func:`argument` makes either an ``argparse`` ``type=`` (a bad value
is then argparse's one-line usage error, exit 2). The configs of
:mod:`fkmujoco.experiments.config` parse their flags with these too. Standard library
only, so that any layer's entry point can use it.
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Callable
from typing import Any

from fkmujoco.errors import UserError


def whole(value: Any) -> int:
    """A whole number: a command-line string ("12", "-3") or an int (not a bool, not
    3.0, not "1e3"); a UserError naming the value otherwise."""
    if isinstance(value, bool) or not isinstance(value, (int, str)):
        raise UserError(f"{value!r} is not a whole number")
    try:
        return int(value)
    except ValueError:
        raise UserError(f"{value!r} is not a whole number") from None


def number(value: Any) -> float:
    """A finite number: a command-line string ("0.5", "1e-3") or an int or float (not a
    bool, not nan or inf); a UserError naming the value otherwise."""
    if isinstance(value, bool) or not isinstance(value, (int, float, str)):
        raise UserError(f"{value!r} is not a number")
    try:
        v = float(value)
    except (ValueError, OverflowError):
        raise UserError(f"{value!r} is not a number") from None
    if not math.isfinite(v):
        raise UserError(f"{value!r} is not a finite number")
    return v


def bounded(
    value: float,
    label: str = "",
    at_least: float | None = None,
    at_most: float | None = None,
    above: float | None = None,
) -> float:
    """``value`` if it lies within the bounds, else a UserError "LABEL V must be ..."."""
    what = f"{label} {value!r}".lstrip()
    if above is not None and not value > above:
        raise UserError(f"{what} must be > {above}")
    lo_ok = at_least is None or value >= at_least
    hi_ok = at_most is None or value <= at_most
    if not (lo_ok and hi_ok):
        if at_least is not None and at_most is not None:
            raise UserError(f"{what} must be in [{at_least}, {at_most}]")
        if at_least is not None:
            raise UserError(f"{what} must be >= {at_least}")
        raise UserError(f"{what} must be <= {at_most}")
    return value


def argument(
    parse: Callable[[Any], Any], label: str = "", **bounds: float | None
) -> Callable[[str], Any]:
    """``parse`` (:func:`whole`, :func:`number`) with ``bounds`` as an argparse
    ``type=``: a bad value is argparse's one-line usage error, exit 2."""

    def convert(text: str) -> Any:
        try:
            v = parse(text)
            return bounded(v, label, **bounds) if bounds else v
        except UserError as exc:
            raise argparse.ArgumentTypeError(str(exc)) from None

    convert.__name__ = parse.__name__
    return convert


whole_arg = argument(whole)
number_arg = argument(number)
