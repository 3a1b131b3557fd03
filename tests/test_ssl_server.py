"""The SSL server over real UDP on 127.0.0.1 (ports the system picks), against clients
in other processes, a vision decoder this project did not write, and multicast inside a
network namespace the test makes."""

from __future__ import annotations

import json
import os
import re
import shutil
import socket
import subprocess
import sys
import textwrap
import threading
import time
from pathlib import Path

import numpy as np
import pytest

from fkmujoco.ssl import messages as m
from fkmujoco.ssl.client import Client, local_velocity
from fkmujoco.ssl.server import Addresses, Server
from fkmujoco.ssl.world import SSLWorld, WorldConfig

ROOT = Path(__file__).resolve().parents[1]
DOC = ROOT / "docs" / "ssl.md"


def free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Running:
    """A server in a thread of this process (its world inspectable), stopped on exit."""

    def __init__(self, world: SSLWorld, addresses: Addresses, **kw):
        self.world = world
        self.server = Server(world, addresses, **kw)
        self.thread = threading.Thread(target=self.server.serve, daemon=True)

    def __enter__(self):
        self.thread.start()
        return self

    def __exit__(self, *exc):
        self.server.stop()
        self.thread.join(10)
        self.server.close()
        assert not self.thread.is_alive()


def addresses(vision_port: int, referee_port: int | None = None) -> Addresses:
    return Addresses(
        control_port=0,
        blue_port=0,
        yellow_port=0,
        vision=("127.0.0.1", vision_port),
        referee=None if referee_port is None else ("127.0.0.1", referee_port),
    )


def client_for(run: Running, **kw) -> Client:
    p = run.server.ports
    return Client(control_port=p["control"], blue_port=p["blue"], yellow_port=p["yellow"], **kw)


# --------------------------------------------------------------------- round trip
def test_commands_and_teleports_round_trip_over_udp():
    world = SSLWorld(WorldConfig(), time_mode="lockstep")
    vision = free_port()
    with Running(world, addresses(vision)) as run, client_for(run, vision_port=vision) as c:
        assert list(c.teleport_robot("blue", 2, 1.0, -1.0, 0.5).errors) == []
        assert list(c.teleport_ball(0.5, 0.5).errors) == []
        for _ in range(60):
            frame, answers = c.step(yellow=[local_velocity(3, forward=1.0)], blue=[])
        assert frame is not None and frame.cameras == {0, 1, 2, 3}
        assert [f.id for f in answers["yellow"].feedback] == [3]
        s = world.snap
        assert frame.blue[2][:2] == pytest.approx((1.0, -1.0), abs=1e-3)
        assert frame.ball[:2] == pytest.approx((0.5, 0.5), abs=1e-3)
        assert frame.yellow[3][:2] == pytest.approx(s.robot_pose[3, :2], abs=1e-3)
        assert s.robot_vel[3, 0] == pytest.approx(1.0, abs=0.05)
        assert frame.t_capture == pytest.approx(world.clock)
        assert c.geometry is not None and len(c.geometry.calib) == 4


DECODER = textwrap.dedent(
    """
    import json, socket, sys
    from sslclient import messages_robocup_ssl_wrapper_pb2 as wrapper
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.bind(("127.0.0.1", 0))
    print(s.getsockname()[1], flush=True)
    s.settimeout(float(sys.argv[1]))
    frames = {}
    try:
        while True:
            p = wrapper.SSL_WrapperPacket.FromString(s.recv(65535))
            if p.HasField("detection"):
                d = p.detection
                f = frames.setdefault(d.frame_number, {"balls": [], "yellow": {}, "blue": {}})
                f["balls"] += [[b.x, b.y, b.z] for b in d.balls]
                for team in ("yellow", "blue"):
                    for r in getattr(d, "robots_" + team):
                        f[team][r.robot_id] = [r.x, r.y, r.orientation]
    except socket.timeout:
        pass
    last = max(frames)
    print(json.dumps({"frame": last, **frames[last]}))
    """
)


def test_vision_decoded_by_a_third_party_decoder_is_mujocos_world():
    """sslclient's generated code (PyPI; it needs protobuf's pure-Python implementation
    and its package-less messages would collide with ours in one process) decodes the
    packets in a process of its own: positions within 1 mm of MuJoCo's."""
    env = {**os.environ, "PROTOCOL_BUFFERS_PYTHON_IMPLEMENTATION": "python"}
    proc = subprocess.Popen(
        [sys.executable, "-c", DECODER, "2.0"], stdout=subprocess.PIPE, text=True, env=env
    )
    try:
        port = int(proc.stdout.readline())
        world = SSLWorld(WorldConfig(), time_mode="lockstep")
        with Running(world, addresses(port)) as run, client_for(run, vision_port=0) as c:
            c.teleport_ball(1.2, -0.7)
            for _ in range(30):
                c.step(
                    yellow=[local_velocity(i, forward=0.3, angular=0.5) for i in range(6)],
                    blue=[local_velocity(i, left=0.4) for i in range(6)],
                )
            snap, frame_number = world.snap, world.frame
        out, _ = proc.communicate(timeout=30)
    finally:
        proc.kill()
    got = json.loads(out.splitlines()[-1])
    assert got["frame"] == frame_number
    assert np.allclose(got["balls"][0][:2], snap.ball_pos[:2] * 1000, atol=1.0)
    for team, first in (("yellow", 0), ("blue", 6)):
        assert sorted(got[team]) == [str(i) for i in range(6)]
        for i in range(6):
            x, y, yaw = got[team][str(i)]
            assert np.allclose((x, y), snap.robot_pose[first + i, :2] * 1000, atol=1.0)
            d = (yaw - snap.robot_pose[first + i, 2] + np.pi) % (2 * np.pi) - np.pi
            assert abs(d) < 1e-3


# --------------------------------------------------------------------- bad input
def test_garbage_truncated_and_floods_are_answered_or_counted_and_the_server_runs_on(caplog):
    world = SSLWorld(WorldConfig(), time_mode="realtime")
    vision = free_port()
    with Running(world, addresses(vision)) as run, client_for(run, vision_port=vision) as c:
        r = c.command_bytes(b"\xff\x00garbage\x13")
        assert [e.code for e in r.errors] == ["FKMUJOCO_UNREADABLE"]
        good = m.RobotControl(robot_commands=[local_velocity(1, forward=0.5)])
        c.send_bytes("yellow", good.SerializeToString()[:-2])
        assert [e.code for e in c.response("yellow").errors] == ["FKMUJOCO_UNREADABLE"]
        c.send("yellow", [local_velocity(1, forward=float("inf"))])
        assert [e.code for e in c.response("yellow").errors] == ["FKMUJOCO_NOT_FINITE"]
        before = world.stats.frames
        for _ in range(5000):  # a flood, far more than 64 a frame
            c.send_bytes("blue", b"\x00junk")
        time.sleep(0.3)
        assert sum(run.server.dropped.values()) > 0
        assert world.stats.frames > before  # frames went on
        r = c.control("yellow", [local_velocity(1, forward=0.5)])
        assert list(r.errors) == [] and [f.id for f in r.feedback] == [1]
        assert np.isfinite(world.snap.robot_pose).all()
    assert any("packet flood" in rec.message for rec in caplog.records)
    assert any("FKMUJOCO_UNREADABLE" in rec.message for rec in caplog.records)


# --------------------------------------------------------------------- time modes
def test_real_time_is_paced_to_the_wall_clock():
    world = SSLWorld(WorldConfig(), time_mode="realtime")
    server = Server(world, addresses(free_port()))
    try:
        t0 = time.monotonic()
        frames = server.serve(seconds=1.0)
        wall = time.monotonic() - t0
    finally:
        server.close()
    assert frames / 60 == pytest.approx(wall, rel=0.1)


# --------------------------------------------------------------------- docs example
def example_script(tmp_path: Path) -> Path:
    blocks = re.findall(r"^```python\n(.*?)^```", DOC.read_text(), flags=re.S | re.M)
    assert len(blocks) == 1
    script = tmp_path / "free_kick.py"
    script.write_text(blocks[0])
    return script


def test_a_free_kick_from_another_process_ends_as_the_same_commands_in_process(tmp_path):
    """docs/ssl.md's script plays a free kick against the Combined defense through UDP
    from its own process, in lockstep; the packets the server took, fed in-process to a
    world of the same options frame by frame, give the same kick-table row and the same
    vision bytes."""
    config = WorldConfig(blue="combined", free_kicks=1, ball_spots="2.5,1.5", setup_time=6.0)
    rows: list[dict] = []
    world = SSLWorld(config, time_mode="lockstep", on_kick=rows.append)
    log: list = []
    sent: list[bytes] = []
    control, step = world.robot_control, world.step

    def recorded_control(team, data):
        log.append(("control", team, data))
        return control(team, data)

    def recorded_step():
        log.append(("step",))
        vision, referee = step()
        sent.extend(vision)
        return vision, referee

    world.robot_control, world.step = recorded_control, recorded_step
    vision, referee = free_port(), free_port()
    with Running(world, addresses(vision, referee)) as run:
        ready = tmp_path / "ports.json"
        ready.write_text(
            json.dumps(
                {
                    **run.server.ports,
                    "vision": ["127.0.0.1", vision],
                    "referee": ["127.0.0.1", referee],
                }  # fmt: skip
            )
        )
        out = subprocess.run(
            [sys.executable, str(example_script(tmp_path)), str(ready)],
            capture_output=True,
            text=True,
            timeout=300,
        )
        run.thread.join(30)
    assert out.returncode == 0, out.stderr
    assert len(rows) == 1 and world.done
    assert out.stdout.strip().startswith(rows[0]["outcome"])
    assert rows[0]["kick_time"] is not None  # the script's robot kicked

    replay: list[dict] = []
    again = SSLWorld(config, time_mode="lockstep", on_kick=replay.append)
    resent: list[bytes] = []
    for event in log:
        if event[0] == "control":
            again.robot_control(event[1], event[2])
        else:
            resent.extend(again.step()[0])
    strip = [{k: v for k, v in r.items() if k != "wall_seconds"} for r in (rows[0], replay[0])]
    assert strip[0] == strip[1]
    assert resent == sent
    assert np.array_equal(again.snap.robot_pose, world.snap.robot_pose)


# --------------------------------------------------------------------- multicast
MULTICAST = textwrap.dedent(
    """
    import threading
    from fkmujoco.ssl.client import Client, local_velocity
    from fkmujoco.ssl.server import Addresses, Server
    from fkmujoco.ssl.world import SSLWorld, WorldConfig
    world = SSLWorld(WorldConfig(), time_mode="lockstep")
    server = Server(world, Addresses.multicast(multicast_interface="127.0.0.1"))
    t = threading.Thread(target=server.serve, daemon=True)
    t.start()
    with Client(vision_group="224.5.23.2", referee_port=10003, referee_group="224.5.23.1") as c:
        for _ in range(20):
            frame, answers = c.step(yellow=[local_velocity(0, forward=1.0)], blue=[])
        referee = c.referee()
        assert frame is not None and frame.cameras == {0, 1, 2, 3}, frame
        assert referee is not None and referee.command == referee.FORCE_START
        assert abs(frame.yellow[0][0] - world.snap.robot_pose[0, 0]) < 1e-3
    server.stop()
    t.join(10)
    server.close()
    print("multicast ok")
    """
)


def test_multicast_vision_and_referee_inside_a_network_namespace():
    """In a network namespace of its own (unshare -rn: a user and a network namespace,
    loopback only, given the multicast flag and a 224.0.0.0/4 route), at the league's
    fixed groups and ports; nothing leaves the namespace."""
    if shutil.which("unshare") is None or shutil.which("ip") is None:
        pytest.skip("unshare or ip not installed")
    probe = subprocess.run(["unshare", "-rn", "true"], capture_output=True)
    if probe.returncode != 0:
        pytest.skip(f"this sandbox forbids network namespaces ({probe.stderr.decode().strip()})")
    setup = "ip link set lo up && ip link set lo multicast on && ip route add 224.0.0.0/4 dev lo"
    out = subprocess.run(
        ["unshare", "-rn", "sh", "-c", f'{setup} && exec "$0" -c "$1"', sys.executable, MULTICAST],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert out.returncode == 0, out.stderr
    assert "multicast ok" in out.stdout
