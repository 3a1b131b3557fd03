"""fkmujoco as an SSL simulator: the league's simulation protocol, vision and referee.

``fkmujoco serve`` runs :class:`Server` around an :class:`SSLWorld`; :class:`Client`
speaks the same protocol from a team's side (docs/ssl.md). One module a job:
``messages`` (the protocol's classes, from the package's own ``.proto`` files),
``wire`` (the bytes of the packets sent every frame, written directly),
``robot_control`` (RobotControl packets as numbers, fast for layouts seen before),
``errors`` (every SimulatorError code), ``commands`` (robot commands onto the
actuators), ``control`` (teleports and configuration), ``vision`` (detection and
geometry packets), ``realism`` (noise, delay, loss profiles), ``referee`` (Referee
messages), ``freekicks`` (the study's free kicks with either team on the network),
``world`` (all of it without sockets), ``server`` (UDP and the time modes), ``client``,
``bench`` (``fkmujoco bench --only ssl``).

Names are imported when first asked for: ``from fkmujoco.ssl import Client`` loads the
protobuf runtime only, not MuJoCo.
"""

from __future__ import annotations

import importlib
from typing import Any

_EXPORTS = {
    "client": ("Client", "VisionFrame", "global_velocity", "local_velocity", "wheel_velocity"),
    "server": ("Addresses", "Server"),
    "world": ("SSLWorld", "WorldConfig"),
    "realism": ("PROFILES", "Realism"),
    "errors": ("ERROR_CODES",),
}
_MODULE_OF = {name: module for module, names in _EXPORTS.items() for name in names}
__all__ = sorted(_MODULE_OF)


def __getattr__(name: str) -> Any:
    if name not in _MODULE_OF:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(f"{__name__}.{_MODULE_OF[name]}"), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_MODULE_OF))
