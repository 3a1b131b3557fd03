"""The one exception type that reaches the user as a one-line message."""

from __future__ import annotations


class UserError(ValueError):
    """Bad input from a user (a value, a file, an option).

    The command line prints ``fkmujoco: error: <message>`` and exits with 2,
    without a traceback, so the message must name the bad value.
    """


class SimulationError(RuntimeError):
    """MuJoCo went unstable (NaN, warning); the episode's result is void."""
