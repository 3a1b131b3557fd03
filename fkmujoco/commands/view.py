"""``fkmujoco view FILE.rrd [--web]``: open a recording in Rerun's viewer, or serve it to
a web browser (docs/recording.md, "Viewing in a browser")."""

from __future__ import annotations

import argparse
import os
import signal
import subprocess
import sys

from fkmujoco.errors import UserError
from fkmujoco.values import whole_arg


def register(subparsers: argparse._SubParsersAction) -> None:
    from fkmujoco.recording.viewer import GRPC_PORT, LOOPBACK, WEB_PORT

    p = subparsers.add_parser(
        "view",
        help="open a Rerun recording (.rrd) in the viewer, or serve it to a web browser",
        description="Open a recording in the Rerun viewer installed with rerun-sdk "
        "(`rerun FILE.rrd`), or with --web serve it to a browser (`rerun --serve-web`): the "
        f"page on --web-port (default {WEB_PORT}), the recording on --grpc-port (default "
        f"{GRPC_PORT}), both on --bind (default {LOOPBACK}: this machine only; from another "
        "machine forward both ports with ssh -L). Runs until Ctrl-C.",
    )
    p.add_argument("file", metavar="FILE", help="a .rrd written by kick/truth/learn --record")
    p.add_argument("--web", action="store_true", help="serve to a web browser, not a window")
    p.add_argument("--bind", default=LOOPBACK, help=f"address to listen on (default {LOOPBACK})")
    p.add_argument("--web-port", type=whole_arg, default=WEB_PORT, help="port of the viewer's page")
    p.add_argument("--grpc-port", type=whole_arg, default=GRPC_PORT, help="port of the recording")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from fkmujoco.recording.reader import read_recording
    from fkmujoco.recording.viewer import check_port, viewer_command, web_url

    read_recording(args.file)  # a missing, truncated or foreign file: one line, exit 2
    if args.web:
        check_port("--web-port", args.web_port, args.bind)
        check_port("--grpc-port", args.grpc_port, args.bind)
        if args.web_port == args.grpc_port:
            raise UserError(f"--web-port and --grpc-port are both {args.web_port}")
    elif sys.platform.startswith("linux") and not (
        os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")
    ):
        raise UserError("no display for the viewer's window (DISPLAY is not set): use --web")
    cmd = viewer_command(args.file, args.web, args.bind, args.web_port, args.grpc_port)
    if args.web:
        url = web_url(args.bind, args.web_port, args.grpc_port)
        print(f"serving {args.file}: open {url}", flush=True)
        print(
            f"(from another machine: ssh -L {args.web_port}:localhost:{args.web_port} "
            f"-L {args.grpc_port}:localhost:{args.grpc_port} THIS_HOST, then open the same "
            "address there; Ctrl-C stops)",
            flush=True,
        )
    viewer = subprocess.Popen(cmd)
    # stopped with SIGTERM (a test, a service manager): unwind so the viewer stops too
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(128 + signal.SIGTERM))
    try:
        return viewer.wait()
    finally:
        if viewer.poll() is None:  # Ctrl-C, or an error here: the viewer goes too
            viewer.terminate()
            viewer.wait(timeout=20)
