"""Screenshots of a recording at chosen moments, made headless, for the docs.

``python -m fkmujoco.recording.screenshots FILE.rrd OUT_PREFIX T1 T2 ...`` starts
the viewer installed with rerun-sdk (``rerun --headless --renderer vulkan``, on
Mesa's software Vulkan driver, as the project's ``rrd-screenshot`` tool does),
opens the file, pauses the ``sim_time`` cursor at each time T (seconds) and
saves ``OUT_PREFIX_Ts.png`` (``--timeline kick``: steps of an experiment's kick
timeline, ``OUT_PREFIX_kickN.png``). It drives the viewer through Rerun's
``rerun.experimental.ViewerClient`` (0.41; experimental upstream): a viewer
started with ``--screenshot-to`` plays from the start and takes its picture
as soon as it can, so it cannot show a chosen moment. The top panel (where
the viewer notes "Software rasterizer" and "Docker") is hidden, so the
pictures show the recording and not the viewer's notices about this machine.
"""

from __future__ import annotations

import argparse
import os
import socket
import subprocess
import tempfile
import time
from pathlib import Path

from fkmujoco.recording import layout as L
from fkmujoco.values import number_arg


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def screenshots(
    rrd: str | Path,
    prefix: str | Path,
    times: list[float],
    size: str = "1600x900",
    settle: float = 6.0,
    timeline: str = L.SIM_TIME,
) -> list[Path]:
    """One PNG per time in ``times``; returns their paths.

    ``times`` are seconds on ``sim_time`` (episodes) or steps on a sequence
    timeline such as ``kick`` (experiments). ``settle`` is how long (s) the
    software renderer is given to draw each moment before the picture is taken.
    """
    from rerun.experimental import ViewerClient

    from fkmujoco.recording.viewer import rerun_binary

    exe = rerun_binary()  # the program itself: terminate() below must reach the viewer
    port = _free_port()
    with tempfile.TemporaryDirectory() as home:
        # the viewer's config and analytics stay out of the user's home folder
        env = dict(os.environ, XDG_CONFIG_HOME=home, XDG_DATA_HOME=home, XDG_CACHE_HOME=home)
        env["WGPU_BACKEND"] = "vulkan"
        log = open(Path(home) / "viewer.log", "w")  # noqa: SIM115 (closed below)
        viewer = subprocess.Popen(
            [exe, "--headless", "--renderer", "vulkan", "--port", str(port)]
            + ["--window-size", size, "--hide-welcome-screen"],
            env=env,
            stdout=log,
            stderr=subprocess.STDOUT,
        )
        try:
            client = _connect(ViewerClient, port)
            client.open(str(Path(rrd).resolve()))
            client.run_command("ui.toggle_top_panel")
            time.sleep(settle)
            out = []
            for t in times:
                if timeline == L.SIM_TIME:
                    client.set_time(timeline, duration=float(t), play_state="paused")
                    path = Path(f"{prefix}_{t:.2f}s.png")
                else:
                    client.set_time(timeline, sequence=int(t), play_state="paused")
                    path = Path(f"{prefix}_{timeline}{int(t)}.png")
                time.sleep(settle)
                _retry(lambda p=path: client.save_screenshot(str(p)))
                out.append(path)
            return out
        finally:
            viewer.terminate()
            viewer.wait(timeout=20)
            log.close()


def _retry(call, attempts: int = 4):
    """The software renderer on a busy machine can miss the client's deadline."""
    for k in range(attempts):
        try:
            return call()
        except TimeoutError:
            if k == attempts - 1:
                raise
            time.sleep(5.0)


def _connect(client_class, port: int, timeout: float = 60.0):
    deadline = time.monotonic() + timeout
    while True:
        try:
            client = client_class.connect(f"rerun+http://127.0.0.1:{port}/proxy")
            client.get_state()
            return client
        except Exception:
            if time.monotonic() > deadline:
                raise
            time.sleep(0.5)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(
        prog="python -m fkmujoco.recording.screenshots", description=__doc__.splitlines()[0]
    )
    p.add_argument("rrd")
    p.add_argument("prefix")
    p.add_argument(
        "times", nargs="+", type=number_arg, help="moments: seconds, or steps of --timeline"
    )
    p.add_argument("--size", default="1600x900")
    p.add_argument("--timeline", default=L.SIM_TIME, help="sim_time (default) or kick")
    args = p.parse_args(argv)
    for path in screenshots(args.rrd, args.prefix, args.times, args.size, timeline=args.timeline):
        print(path)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
