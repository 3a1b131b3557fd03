"""Speed of fkmujoco as an SSL simulator, as ``fkmujoco bench --only ssl`` reports it.

Two figures, each from a server process and a client process pinned to the same one
core (so that the figure is what one core gives, the two taking turns as lockstep makes
them):

* ``lockstep_both``: both teams on the network from one client process (six robots
  each, commanded every frame, the frame's vision read and merged): simulated seconds
  per wall second. Target >= 20x real time.
* ``protocol_share``: a network attack against the built-in Combined defense, in
  lockstep: the protocol's cost per frame (the server decoding commands, building and
  sending vision, referee and answers, reading its sockets; the client's whole CPU time,
  which is encoding, sending, receiving and decoding) over the frame's physics (the
  simulator's step). Target < 10 %.
"""

from __future__ import annotations

import json
import os
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from fkmujoco.constants import CONTROL_DT


def _free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _one_core() -> int:
    return min(os.sched_getaffinity(0))


def _run(frames: int, server_args: list[str], yellow: bool, blue: bool) -> dict:
    """A lockstep server process and this process as its client, both on one core, for
    ``frames`` frames; the server's summary plus the client's wall and CPU time."""
    from fkmujoco.ssl.client import Client, local_velocity

    core = _one_core()
    before = os.sched_getaffinity(0)
    vision = _free_port()
    with tempfile.TemporaryDirectory() as tmp:
        ready = Path(tmp) / "ports.json"
        cmd = [sys.executable, "-m", "fkmujoco", "serve", "--time-mode", "lockstep", "--quiet"]
        cmd += ["--control-port", "0", "--blue-port", "0", "--yellow-port", "0", "--json"]
        cmd += ["--vision-address", f"127.0.0.1:{vision}", "--no-referee"]
        cmd += ["--ready-file", str(ready), "--frames", str(frames + 1), *server_args]
        proc = subprocess.Popen(
            cmd,
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
            preexec_fn=lambda: os.sched_setaffinity(0, {core}),
        )
        try:
            t_end = time.monotonic() + 300
            while not ready.exists():
                if proc.poll() is not None or time.monotonic() > t_end:
                    raise RuntimeError(f"fkmujoco serve did not start: {proc.stderr.read()}")
                time.sleep(0.05)
            os.sched_setaffinity(0, {core})
            info = json.loads(ready.read_text())
            with Client(
                control_port=info["control"],
                blue_port=info["blue"],
                yellow_port=info["yellow"],
                vision_port=vision,
                timeout=10.0,
            ) as c:
                team = [local_velocity(i, forward=0.5, angular=1.0) for i in range(6)]
                c.step(yellow=team if yellow else None, blue=team if blue else None)  # warm
                cpu0, t0 = time.process_time(), time.perf_counter()
                seen = 0
                for _ in range(frames):
                    frame, _ = c.step(yellow=team if yellow else None, blue=team if blue else None)
                    if frame is not None:
                        seen += len(frame.yellow) + len(frame.blue)  # read it, as an AI would
                wall = time.perf_counter() - t0
                cpu = time.process_time() - cpu0
            out, err = proc.communicate(timeout=120)
        finally:
            os.sched_setaffinity(0, before)
            if proc.poll() is None:
                proc.kill()
                proc.wait()
    if proc.returncode != 0:
        raise RuntimeError(f"fkmujoco serve failed: {err.strip()}")
    summary = json.loads(out)
    return {"server": summary, "wall": wall, "client_cpu": cpu, "robots_seen": seen}


def bench_ssl(frames: int = 1200) -> dict:
    """Both figures of the module docstring, measured now."""
    both = _run(frames, [], yellow=True, blue=True)
    sim = frames * CONTROL_DT
    share = _run(
        frames,
        ["--blue", "combined", "--free-kicks", "1000", "--setup-time", "0.5"],
        yellow=True,
        blue=False,
    )
    s = share["server"]
    n = s["frames"]
    physics = s["physics_seconds"] / n
    protocol_server = s["protocol_seconds"] / n
    protocol_client = share["client_cpu"] / frames
    cpu_both = both["server"]["cpu_seconds"] + both["client_cpu"]
    return {
        "frames": frames,
        "lockstep_both_sim_over_cpu": sim / cpu_both,
        "lockstep_both_sim_over_wall": sim / both["wall"],
        "lockstep_both_physics_ms": 1e3
        * both["server"]["physics_seconds"]
        / both["server"]["frames"],
        "target_lockstep_both": ">= 20",
        "protocol_share_of_physics": (protocol_server + protocol_client) / physics,
        "protocol_server_ms": 1e3 * protocol_server,
        "protocol_client_ms": 1e3 * protocol_client,
        "physics_ms": 1e3 * physics,
        "builtin_ai_ms": 1e3 * s["ai_seconds"] / n,
        "builtin_sim_over_wall": sim / share["wall"],
        "target_protocol_share": "< 0.10",
        "core": _one_core(),
    }


def format_ssl(r: dict) -> str:
    return (
        f"ssl lockstep, both teams on the network: {r['lockstep_both_sim_over_cpu']:.1f}x real "
        f"time per core-second of both processes (target >= 20x; on the clock "
        f"{r['lockstep_both_sim_over_wall']:.1f}x, physics {r['lockstep_both_physics_ms']:.2f} "
        f"ms a frame)\nssl protocol vs built-in Combined: "
        f"{100 * r['protocol_share_of_physics']:.0f} % "
        f"of the frame's physics (target < 10 %: server {r['protocol_server_ms']:.3f} ms + "
        f"client {r['protocol_client_ms']:.3f} ms over physics {r['physics_ms']:.3f} ms; the "
        f"defense {r['builtin_ai_ms']:.3f} ms; {r['builtin_sim_over_wall']:.1f}x real time)"
    )
