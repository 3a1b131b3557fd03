"""Speed of fkmujoco as an SSL simulator, as ``fkmujoco bench --only ssl`` reports it.

A lockstep server process (:func:`serve_for_bench`, the library's :class:`Server`
around an :class:`SSLWorld`, as ``fkmujoco serve --time-mode lockstep`` runs them) and
this process as its client (:class:`~fkmujoco.ssl.client.Client`), both pinned to the
same one core, so that the figures are what one core gives, the two taking turns as
lockstep makes them. Each run plays :data:`WARMUP` frames first (numba's cache, the
first free kick's set-up) and measures the ``frames`` after them. Times are CPU times
(``time.process_time``: every thread of the process, user and kernel), not wall time:
on a shared machine the wall clock counts the other processes' turns.

* ``lockstep_both``: both teams on the network from one client process (six robots
  each, commanded every frame, the four camera packets read and merged, the referee
  read): simulated seconds per CPU second of the two processes together. Target
  >= 20x real time.
* ``protocol_share``: a network attack against the built-in Combined defense. The
  frame's physics is the server's CPU time in ``Simulator.step`` (the wheel
  firmware, roller and kicker controls, the frame's MuJoCo steps). The protocol's cost
  is the rest of the server's CPU time, less the built-in team and the referee's rule
  monitor (which an in-process episode runs too): receiving and decoding the commands,
  turning them into the robots' orders and those into the frame's commands, building
  and sending vision, referee and answers, waiting on the sockets, the loop. Target
  < 10 % of the physics. The client's CPU time (the Python ``Client``: encoding,
  sending, receiving, decoding, merging) is reported beside it: it is the team's
  AI's, in whatever language the team writes it, not the simulator's.
* ``bare_exchange``: the same server loop and sockets around a :class:`CannedWorld`
  (packets made beforehand): what the datagrams cost before anything is decoded,
  simulated or encoded, the floor under the protocol's cost.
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

WARMUP = 120
"""Frames played before the measured ones (2 s: past the first free kick's set-up)."""
BUILT_IN = {"blue": "combined", "free_kicks": 1000, "setup_time": 0.5}
"""The built-in opponent's run: the study's free kicks against the Combined defense."""


def _free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _one_core() -> int:
    return min(os.sched_getaffinity(0))


def _counters(world) -> dict[str, float]:
    stats = world.stats
    return {
        "frames": stats.frames,
        "cpu": time.process_time(),
        "physics": stats.physics_seconds,
        "ai": stats.ai_seconds,
    }


class CannedWorld:
    """The server's loop and sockets with nothing behind them: each frame sends packets
    made beforehand by a real world (its four cameras, the geometry once a second, the
    referee ten times a second, the answer with six robots' feedback) and takes the
    commands unread. What serving the protocol costs on this machine before anything
    is decoded, simulated or encoded: the system calls, the switches between the two
    processes, the server's loop."""

    def __init__(self, world, frames: int):
        from fkmujoco.ssl import messages

        self.time_mode = world.time_mode
        self.network_teams = world.network_teams
        self.geometry_packet = world.geometry_packet
        self.vision_port, self.speed, self.done, self.frame = None, 1.0, False, 0
        self.stats = type(world.stats)()
        s = world.snap
        args = (s.robot_pose, world.orders.present, s.ball_pos, world.realism, None)
        self._vision = [world.encoder.packets(k, k / 60, k / 60, *args) for k in range(frames + 1)]
        self._referee = world.referee.packet(0.0, 0)
        team = self.network_teams[0]
        six = messages.RobotControl(robot_commands=[messages.RobotCommand(id=i) for i in range(6)])
        self._answer = world.add_feedback(team, *world.robot_control(team, six.SerializeToString()))

    def robot_control(self, team: int, data: bytes) -> tuple[list, list[int]]:
        return [], []

    def add_feedback(self, team: int, errors: list, ids: list[int]) -> bytes:
        return self._answer

    def step(self) -> tuple[list[bytes], bytes | None]:
        self.frame += 1
        self.stats.frames += 1
        out = [self.geometry_packet] if (self.frame - 1) % 60 == 0 else []
        return out + self._vision[self.frame], self._referee if self.frame % 6 == 0 else None

    def current_packets(self) -> list[bytes]:
        return [self.geometry_packet, *self._vision[self.frame]]


def serve_for_bench(spec: dict) -> dict:
    """The server side of one run (in its own process): ``spec["warmup"]`` frames, then
    ``spec["frames"]`` measured; the measured frames' CPU times (s)."""
    from fkmujoco.experiments.store import write_config
    from fkmujoco.ssl.server import Addresses, Server
    from fkmujoco.ssl.world import SSLWorld, WorldConfig

    world = SSLWorld(WorldConfig(**spec["config"]), time_mode="lockstep")
    if spec.get("canned"):
        world = CannedWorld(world, spec["warmup"] + spec["frames"])
    addresses = Addresses(
        control_port=0,
        blue_port=0,
        yellow_port=0,
        vision=("127.0.0.1", spec["vision"]),
        referee=("127.0.0.1", spec["referee"]),
    )
    with Server(world, addresses) as server:
        write_config(Path(spec["ready"]), server.ports)
        server.serve(frames=spec["warmup"])
        before = _counters(world)
        server.serve(frames=spec["frames"])
        after = _counters(world)
    return {k: after[k] - before[k] for k in after}


def _server_command(spec: dict) -> list[str]:
    return [sys.executable, "-m", "fkmujoco.ssl.bench", json.dumps(spec)]


def _run(frames: int, config: dict, yellow: bool, blue: bool, canned: bool = False) -> dict:
    """A lockstep server process and this process as its client, both on one core; the
    server's CPU split and the client's CPU and wall time over ``frames`` frames."""
    from fkmujoco.ssl.client import Client, local_velocity

    core = _one_core()
    before = os.sched_getaffinity(0)
    vision, referee = _free_port(), _free_port()
    with tempfile.TemporaryDirectory() as tmp:
        ready = Path(tmp) / "ports.json"
        spec = {"config": config, "vision": vision, "referee": referee, "ready": str(ready)}
        spec |= {"warmup": WARMUP, "frames": frames, "canned": canned}
        proc = subprocess.Popen(
            _server_command(spec),
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
            preexec_fn=lambda: os.sched_setaffinity(0, {core}),
        )
        try:
            t_end = time.monotonic() + 300
            while not ready.exists():
                if proc.poll() is not None or time.monotonic() > t_end:
                    raise RuntimeError(f"the bench's server did not start: {proc.stderr.read()}")
                time.sleep(0.05)
            os.sched_setaffinity(0, {core})
            info = json.loads(ready.read_text())
            with Client(
                control_port=info["control"],
                blue_port=info["blue"],
                yellow_port=info["yellow"],
                vision_port=vision,
                referee_port=referee,
                timeout=300.0,  # a cold numba cache compiles during the warm-up
            ) as c:
                team = [local_velocity(i, forward=0.5, angular=1.0) for i in range(6)]
                args = {"yellow": team if yellow else None, "blue": team if blue else None}
                seen = 0
                for k in range(WARMUP + frames):
                    if k == WARMUP:
                        cpu0, t0 = time.process_time(), time.perf_counter()
                    frame, _ = c.step(**args)
                    c.referee()
                    if frame is not None:
                        seen += len(frame.yellow) + len(frame.blue)  # read, as an AI would
                wall = time.perf_counter() - t0
                cpu = time.process_time() - cpu0
            out, err = proc.communicate(timeout=120)
        finally:
            os.sched_setaffinity(0, before)
            if proc.poll() is None:
                proc.kill()
                proc.wait()
    if proc.returncode != 0:
        raise RuntimeError(f"the bench's server failed: {err.strip()}")
    server = json.loads(out.splitlines()[-1])
    if server["frames"] != frames:
        raise RuntimeError(f"the server stepped {server['frames']} frames, not {frames}")
    return {"server": server, "wall": wall, "client_cpu": cpu, "robots_seen": seen}


def bench_ssl(frames: int = 1200) -> dict:
    """Both figures of the module docstring, measured now."""
    both = _run(frames, {}, yellow=True, blue=True)
    share = _run(frames, BUILT_IN, yellow=True, blue=False)
    bare = _run(frames, BUILT_IN, yellow=True, blue=False, canned=True)
    sim = frames * CONTROL_DT
    s = share["server"]
    physics = s["physics"] / frames
    protocol = (s["cpu"] - s["physics"] - s["ai"]) / frames
    client = share["client_cpu"] / frames
    b = both["server"]
    return {
        "frames": frames,
        "warmup_frames": WARMUP,
        "lockstep_both_sim_over_cpu": sim / (b["cpu"] + both["client_cpu"]),
        "lockstep_both_sim_over_wall": sim / both["wall"],
        "lockstep_both_physics_ms": 1e3 * b["physics"] / frames,
        "lockstep_both_server_ms": 1e3 * b["cpu"] / frames,
        "lockstep_both_client_ms": 1e3 * both["client_cpu"] / frames,
        "target_lockstep_both": ">= 20",
        "protocol_share_of_physics": protocol / physics,
        "protocol_server_ms": 1e3 * protocol,
        "bare_exchange_ms": 1e3 * bare["server"]["cpu"] / frames,
        "physics_ms": 1e3 * physics,
        "builtin_ai_ms": 1e3 * s["ai"] / frames,
        "client_ms": 1e3 * client,
        "protocol_and_client_share_of_physics": (protocol + client) / physics,
        "builtin_sim_over_wall": sim / share["wall"],
        "target_protocol_share": "< 0.10",
        "core": _one_core(),
        "load_average": os.getloadavg()[0],
    }


def format_ssl(r: dict) -> str:
    return (
        f"ssl lockstep, both teams on the network: {r['lockstep_both_sim_over_cpu']:.1f}x real "
        f"time per CPU second of both processes (target >= 20x; server "
        f"{r['lockstep_both_server_ms']:.3f} ms a frame of which physics "
        f"{r['lockstep_both_physics_ms']:.3f} ms, client {r['lockstep_both_client_ms']:.3f} ms; "
        f"on the clock {r['lockstep_both_sim_over_wall']:.1f}x)\n"
        f"ssl protocol vs built-in Combined: {100 * r['protocol_share_of_physics']:.1f} % of the "
        f"frame's physics (target < 10 %: server {r['protocol_server_ms']:.3f} ms over physics "
        f"{r['physics_ms']:.3f} ms; "
        f"the bare exchange of the same packets {r['bare_exchange_ms']:.3f} ms, "
        f"{100 * r['bare_exchange_ms'] / r['physics_ms']:.0f} %; "
        f"the defense and referee {r['builtin_ai_ms']:.3f} ms; the "
        f"Python client {r['client_ms']:.3f} ms more, "
        f"{100 * r['protocol_and_client_share_of_physics']:.0f} % with it; load "
        f"{r['load_average']:.1f})"
    )


def main(argv: list[str] | None = None) -> None:
    """The server process of a run (see :func:`_run`): prints its CPU times as JSON."""
    import argparse

    parser = argparse.ArgumentParser(
        prog="python -m fkmujoco.ssl.bench",
        description="The server side of one run of fkmujoco bench --only ssl.",
    )
    parser.add_argument("spec", help="the run as JSON (see fkmujoco/ssl/bench.py)")
    args = parser.parse_args(argv)
    print(json.dumps(serve_for_bench(json.loads(args.spec))))


if __name__ == "__main__":
    main()
