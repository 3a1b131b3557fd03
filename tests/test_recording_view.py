"""``fkmujoco view FILE.rrd --web``: Rerun's web viewer, headless on loopback, serves the page,
its WebAssembly and the recording; bad input is one line; Ctrl-C/SIGTERM stops the viewer."""

from __future__ import annotations

import http.client
import os
import signal
import socket
import subprocess
import sys
import time
from urllib.parse import unquote

import numpy as np
import pytest

from fkmujoco.cli import main
from fkmujoco.recording.episode import write_episode_recording
from fkmujoco.recording.reader import read_recording
from fkmujoco.recording.synthetic import synthetic_trace
from fkmujoco.recording.viewer import check_port, stream_path, web_url

READ_MESSAGES = "/rerun.sdk_comms.v1alpha1.MessageProxyService/ReadMessages"
"""The gRPC method the web viewer reads the recording with (gRPC-web over HTTP/1.1)."""


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


@pytest.fixture(scope="module")
def episode(tmp_path_factory):
    path = tmp_path_factory.mktemp("view") / "episode.rrd"
    write_episode_recording(synthetic_trace(120), path)
    return path


def _get(port: int, path: str, limit: int | None = None) -> tuple[int, str, bytes]:
    c = http.client.HTTPConnection("127.0.0.1", port, timeout=20)
    try:
        c.request("GET", path)
        r = c.getresponse()
        return r.status, r.getheader("content-type", ""), r.read(limit) if limit else r.read()
    finally:
        c.close()


def _stream(port: int, wanted: list[bytes], timeout: float = 60.0) -> bytes:
    """What the gRPC server streams to a viewer (a gRPC-web call, as the browser makes it),
    read until every one of ``wanted`` has been seen or ``timeout`` s have passed."""
    c = http.client.HTTPConnection("127.0.0.1", port, timeout=5)
    headers = {"content-type": "application/grpc-web+proto", "x-grpc-web": "1"}
    c.request("POST", READ_MESSAGES, body=b"\x00\x00\x00\x00\x00", headers=headers)
    r = c.getresponse()
    assert r.status == 200 and r.getheader("content-type") == "application/grpc-web+proto"
    data, deadline = b"", time.monotonic() + timeout
    try:
        while time.monotonic() < deadline and not all(w in data for w in wanted):
            try:
                chunk = r.read1(1 << 16)
            except TimeoutError:
                continue
            if not chunk:
                break
            data += chunk
    finally:
        c.close()
    return data


def test_web_viewer_serves_the_page_and_the_recording(episode, tmp_path):
    web, grpc = _free_port(), _free_port()
    # the viewer's settings and analytics stay out of the user's home folder
    env = dict(os.environ, XDG_CONFIG_HOME=str(tmp_path), XDG_DATA_HOME=str(tmp_path))
    env["XDG_CACHE_HOME"] = str(tmp_path)
    cmd = [sys.executable, "-m", "fkmujoco", "view", str(episode), "--web"]
    cmd += ["--web-port", str(web), "--grpc-port", str(grpc)]
    proc = subprocess.Popen(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    try:
        first = proc.stdout.readline().decode()
        assert first.startswith(f"serving {episode}: open http://localhost:{web}/?url="), first
        url = first.split("open ", 1)[1].strip()
        assert url == web_url("127.0.0.1", web, grpc)
        assert unquote(url).endswith(f"?url=rerun+http://localhost:{grpc}{stream_path()}")
        deadline = time.monotonic() + 90
        while True:
            try:
                status, kind, page = _get(web, "/")
                break
            except OSError:
                assert proc.poll() is None, "the viewer exited"
                assert time.monotonic() < deadline, "the web viewer never answered"
                time.sleep(0.5)
        assert status == 200 and kind.startswith("text/html")
        assert b"Rerun Viewer" in page and b"re_viewer_bg.wasm" in page
        status, kind, head = _get(web, "/re_viewer_bg.wasm", limit=4)
        assert status == 200 and kind == "application/wasm" and head == b"\x00asm"
        rec = read_recording(episode)
        from rerun.chunk import RrdReader

        (store,) = RrdReader(episode).recordings()
        wanted = [store.recording_id.encode(), b"/episode/info", b"/world/robots"]
        data = _stream(grpc, wanted)
        for w in wanted:
            assert w in data, (w, len(data))
        assert rec.kind == "episode"  # what was served is an episode the reader knows
    finally:
        proc.send_signal(signal.SIGTERM)
        code = proc.wait(timeout=30)
        proc.stdout.close()
    assert code == 128 + signal.SIGTERM
    # the viewer went with the command: both ports are free again
    deadline = time.monotonic() + 20
    while True:
        try:
            check_port("--web-port", web)
            check_port("--grpc-port", grpc)
            break
        except Exception:
            assert time.monotonic() < deadline, "the viewer outlived the command"
            time.sleep(0.5)


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["/no/such.rrd", "--web"], "no such recording"),
        (["{ep}", "--web", "--web-port", "0"], "--web-port 0 must be in [1, 65535]"),
        (["{ep}", "--web", "--grpc-port", "70000"], "--grpc-port 70000 must be in"),
        (["{ep}", "--web", "--grpc-port", "x"], "'x' is not a whole number"),
        (["{ep}", "--web", "--web-port", "{busy}"], "is taken"),
    ],
)
def test_view_refuses_bad_input_in_one_line(args, message, episode, capsys):
    with socket.socket() as busy:
        busy.bind(("127.0.0.1", 0))
        busy.listen()
        port = busy.getsockname()[1]
        argv = [a.format(ep=episode, busy=port) for a in args]
        assert main(["view", *argv]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1


def test_view_without_a_display_says_use_web(episode, capsys, monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    if not sys.platform.startswith("linux"):
        pytest.skip("the display check is Linux's")
    assert main(["view", str(episode)]) == 2
    assert "use --web" in capsys.readouterr().err


CHROMIUM = "/usr/bin/chromium"


def _screenshot(url: str, port: int, profile, wait: float) -> np.ndarray:
    """The page at ``url`` in headless Chromium, captured after ``wait`` s (DevTools protocol;
    the flags are those that keep Chromium off the closed network of the project machine)."""
    import asyncio
    import base64
    import io
    import json
    import urllib.request

    import matplotlib.pyplot as plt
    import websockets

    chrome = subprocess.Popen(
        [CHROMIUM, "--headless", "--no-sandbox", "--no-first-run", "--disable-quic"]
        + ["--disable-background-networking", "--disable-component-update", "--disable-sync"]
        + ["--enable-unsafe-swiftshader", "--use-angle=swiftshader", "--window-size=1600,900"]
        + [f"--user-data-dir={profile}", f"--remote-debugging-port={port}", "about:blank"],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    try:
        deadline = time.monotonic() + 60
        while True:
            try:
                with urllib.request.urlopen(f"http://127.0.0.1:{port}/json") as r:
                    tabs = json.load(r)
                break
            except OSError:
                assert time.monotonic() < deadline, "Chromium's DevTools never answered"
                time.sleep(0.5)
        ws_url = next(t["webSocketDebuggerUrl"] for t in tabs if t["type"] == "page")

        async def run() -> bytes:
            async with websockets.connect(ws_url, max_size=1 << 28) as ws:

                async def call(n: int, method: str, **params):
                    await ws.send(json.dumps({"id": n, "method": method, "params": params}))
                    while True:
                        msg = json.loads(await ws.recv())
                        if msg.get("id") == n:
                            return msg.get("result")

                await call(1, "Page.navigate", url=url)
                await asyncio.sleep(wait)
                shot = await call(2, "Page.captureScreenshot", format="png")
                return base64.b64decode(shot["data"])

        png = asyncio.run(run())
    finally:
        chrome.terminate()
        chrome.wait(timeout=30)
    return plt.imread(io.BytesIO(png), format="png")[..., :3]


@pytest.mark.slow
def test_web_viewer_renders_the_field_in_headless_chromium(tmp_path):
    """A real render: Debian's Chromium draws the served episode (its green carpet fills a
    fifth of the page). Slow (the software renderer takes a minute or two) and optional:
    skipped where Chromium is not installed."""
    if not os.path.exists(CHROMIUM):
        pytest.skip("needs Debian's chromium (apt-get install chromium)")
    pytest.importorskip("websockets", reason="the DevTools protocol client")
    path = tmp_path / "episode.rrd"
    write_episode_recording(synthetic_trace(120), path)
    web, grpc, devtools = _free_port(), _free_port(), _free_port()
    env = dict(os.environ, XDG_CONFIG_HOME=str(tmp_path), XDG_DATA_HOME=str(tmp_path))
    env["XDG_CACHE_HOME"] = str(tmp_path)
    cmd = [sys.executable, "-m", "fkmujoco", "view", str(path), "--web"]
    cmd += ["--web-port", str(web), "--grpc-port", str(grpc)]
    proc = subprocess.Popen(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    try:
        url = proc.stdout.readline().decode().split("open ", 1)[1].strip()
        img = _screenshot(url, devtools, tmp_path / "chromium", wait=120)
    finally:
        proc.send_signal(signal.SIGTERM)
        proc.wait(timeout=30)
        proc.stdout.close()
    r, g, b = (img[..., k] for k in range(3))
    carpet = (g > 1.5 * r) & (g > 1.5 * b) & (g > 60 / 255)
    assert carpet.mean() > 0.05, f"only {carpet.mean():.1%} of the page is field"
    assert np.isfinite(img).all()
