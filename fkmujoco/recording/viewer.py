"""Open a recording in Rerun's viewer: the native window, or served to a web browser.

Both run the ``rerun`` program that rerun-sdk installs (so the viewer is the version
of the SDK that wrote the file). ``rerun --serve-web FILE.rrd`` hosts the web viewer
over HTTP (``--web-viewer-port``, 9090 by default) and streams the file to it from a
gRPC server (``--port``, 9876): the browser loads the page from the first port and
the recording from the second, so a remote browser needs both (docs/recording.md).
The program is started directly, not through the ``rerun`` script of the venv's
``bin/``, which runs it as a child of a Python process: stopping the script would
leave the viewer serving.
"""

from __future__ import annotations

import os
import shutil
import socket
import sys
from pathlib import Path
from urllib.parse import quote

from fkmujoco.errors import UserError
from fkmujoco.values import bounded, whole

WEB_PORT = 9090
"""Rerun's default port of the web viewer's page (0.41 and 0.47)."""
GRPC_PORT = 9876
"""Rerun's default port of the gRPC server that streams the recording (0.41 and 0.47)."""
LOOPBACK = "127.0.0.1"


def rerun_binary() -> str:
    """The viewer program: ``RERUN_CLI_PATH`` if set (rerun-sdk's own override), else the
    binary inside the installed ``rerun_cli`` package, else ``rerun`` on PATH."""
    if os.environ.get("RERUN_CLI_PATH"):
        return os.environ["RERUN_CLI_PATH"]
    try:
        import rerun_cli

        exe = Path(rerun_cli.__file__).parent / ("rerun.exe" if os.name == "nt" else "rerun")
        if exe.is_file():
            return str(exe)
    except ImportError:
        pass
    exe = shutil.which("rerun", path=os.path.dirname(sys.executable)) or shutil.which("rerun")
    if exe is None:
        raise UserError("no Rerun viewer: install rerun-sdk, which brings the 'rerun' program")
    return exe


def check_port(name: str, port: object, host: str = LOOPBACK) -> int:
    """A TCP port from 1 to 65535 that nothing on ``host`` listens on yet."""
    bounded(whole(port), name, at_least=1, at_most=65535)
    with socket.socket() as s:
        try:
            s.bind((host, port))
        except OSError as exc:
            raise UserError(
                f"{name} {port} on {host} is taken ({exc.strerror}): another viewer? "
                f"choose another with {name}"
            ) from None
    return int(port)  # type: ignore[arg-type]


def stream_path() -> str:
    """The gRPC server's path in the viewer's URL: ``/proxy`` up to rerun 0.46, ``/relay``
    from 0.47 (the "Rerun Relay"), as ``rerun --serve-web`` prints it."""
    from importlib.metadata import version

    major, minor = (int(v) for v in version("rerun-sdk").split(".")[:2])
    return "/relay" if (major, minor) >= (0, 47) else "/proxy"


def web_url(host: str, web_port: int, grpc_port: int) -> str:
    """The address to open in a browser: the viewer's page, told where the data is."""
    shown = "localhost" if host in ("0.0.0.0", "::", LOOPBACK) else host
    data = quote(f"rerun+http://{shown}:{grpc_port}{stream_path()}", safe="")
    return f"http://{shown}:{web_port}/?url={data}"


def viewer_command(
    path: str | Path,
    web: bool = False,
    bind: str = LOOPBACK,
    web_port: int = WEB_PORT,
    grpc_port: int = GRPC_PORT,
) -> list[str]:
    """The ``rerun`` command line that opens ``path`` (natively, or served to browsers)."""
    cmd = [rerun_binary()]
    if web:
        cmd += ["--serve-web", "--bind", bind, "--web-viewer-port", str(web_port)]
        cmd += ["--port", str(grpc_port)]
    return [*cmd, str(Path(path).resolve())]
