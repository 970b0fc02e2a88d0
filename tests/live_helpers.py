"""What the live tests and the live bench share: free loopback ports, `flexgait graph up --live`
as a process, and a small Foxglove WebSocket client (websockets, sync)."""
from __future__ import annotations

import json
import os
import pathlib
import signal
import socket
import struct
import subprocess
import sys
import time

ROOT = pathlib.Path(__file__).resolve().parents[1]
SUBPROTOCOL = "foxglove.sdk.v1"


def free_ports(n: int) -> list[int]:
    """``n`` distinct ports free on 127.0.0.1 now."""
    socks = []
    for _ in range(n):
        s = socket.socket()
        s.bind(("127.0.0.1", 0))
        socks.append(s)
    ports = [s.getsockname()[1] for s in socks]
    for s in socks:
        s.close()
    return ports


def listening_addresses(port: int) -> set[str]:
    """The local addresses (dotted IPv4, or "::" forms) with a TCP socket listening on ``port``."""
    out = set()
    for name in ("/proc/net/tcp", "/proc/net/tcp6"):
        try:
            rows = pathlib.Path(name).read_text().splitlines()[1:]
        except OSError:
            continue
        for row in rows:
            local, state = row.split()[1], row.split()[3]
            addr, p = local.split(":")
            if int(p, 16) != port or state != "0A":
                continue
            if len(addr) == 8:
                out.add(socket.inet_ntoa(struct.pack("<I", int(addr, 16))))
            else:
                out.add(addr)
    return out


class LiveGraph:
    """``flexgait graph up --live`` in a process of its own (stopped with SIGINT, as Ctrl-C)."""

    def __init__(self, tmp: pathlib.Path, duration_s: float, *extra: str, pace: str = "fast"):
        self.port, self.http_port = free_ports(2)
        self.log_path = tmp / "graph_up.log"
        cmd = [sys.executable, "-m", "flexgait_bringup.cli", "graph", "up", "--live", "--port", str(self.port),
               "--http-port", str(self.http_port), "--no-record", "--duration", str(duration_s), "--pace", pace,
               *extra]
        self.log = open(self.log_path, "w")
        self.proc = subprocess.Popen(cmd, stdout=self.log, stderr=subprocess.STDOUT, env=os.environ.copy(),
                                     cwd=ROOT, start_new_session=True)
        self.ws_url = f"ws://127.0.0.1:{self.port}"
        self.page_url = f"http://127.0.0.1:{self.http_port}/"

    def text(self) -> str:
        return self.log_path.read_text(errors="replace")

    def wait_serving(self, timeout_s: float = 90.0) -> None:
        end = time.monotonic() + timeout_s
        while time.monotonic() < end:
            if "live: Foxglove on" in self.text():
                return
            if self.proc.poll() is not None:
                raise AssertionError(f"graph up exited ({self.proc.returncode}):\n{self.text()[-3000:]}")
            time.sleep(0.1)
        raise AssertionError(f"the live bridge did not come up within {timeout_s} s:\n{self.text()[-3000:]}")

    def stop(self, timeout_s: float = 20.0) -> int:
        if self.proc.poll() is None:
            os.kill(self.proc.pid, signal.SIGINT)
            try:
                self.proc.wait(timeout=timeout_s)
            except subprocess.TimeoutExpired:
                os.killpg(self.proc.pid, signal.SIGKILL)
                self.proc.wait()
        self.log.close()
        return self.proc.returncode


class FoxgloveClient:
    """The client side of the Foxglove WebSocket protocol, enough for the tests: channels,
    subscriptions, message data and time, client channels."""

    def __init__(self, url: str, timeout_s: float = 10.0):
        from websockets.sync.client import connect

        self.ws = connect(url, subprotocols=[SUBPROTOCOL], open_timeout=timeout_s, max_size=None)
        self.channels: dict[int, dict] = {}          # id -> the advertised channel
        self.by_topic: dict[str, dict] = {}
        self.statuses: list[dict] = []
        self.time_ns: int | None = None
        self.server_info: dict = {}
        self._subs: dict[int, str] = {}               # subscription id -> topic
        self.received: dict[str, list] = {}           # topic -> [(log time ns, payload bytes)]
        self.closed = False                           # the server closed the connection

    def close(self) -> None:
        self.ws.close()

    def pump(self, duration_s: float, until=None) -> None:
        """Receive for ``duration_s`` (or until ``until()`` is true, or the server closes)."""
        from websockets.exceptions import ConnectionClosed

        end = time.monotonic() + duration_s
        while time.monotonic() < end and not self.closed:
            if until is not None and until():
                return
            try:
                m = self.ws.recv(timeout=0.1)
            except TimeoutError:
                continue
            except ConnectionClosed:
                self.closed = True
                return
            if isinstance(m, str):
                d = json.loads(m)
                if d["op"] == "serverInfo":
                    self.server_info = d
                elif d["op"] == "advertise":
                    for c in d["channels"]:
                        self.channels[c["id"]] = c
                        self.by_topic[c["topic"]] = c
                elif d["op"] == "status":
                    self.statuses.append(d)
            elif m[0] == 1:
                sid, ts = struct.unpack_from("<IQ", m, 1)
                self.received.setdefault(self._subs.get(sid, "?"), []).append((ts, m[13:]))
            elif m[0] == 2:
                self.time_ns = struct.unpack_from("<Q", m, 1)[0]

    def subscribe(self, *topics: str) -> None:
        subs = []
        for t in topics:
            cid = self.by_topic[t]["id"]
            self._subs[cid] = t
            subs.append({"id": cid, "channelId": cid})
        self.ws.send(json.dumps({"op": "subscribe", "subscriptions": subs}))

    def json_messages(self, topic: str) -> list:
        return [(ts, json.loads(p)) for ts, p in self.received.get(topic, [])]

    def advertise(self, channel_id: int, topic: str = "/gait_command", encoding: str = "json") -> None:
        self.ws.send(json.dumps({"op": "advertise", "channels": [
            {"id": channel_id, "topic": topic, "encoding": encoding, "schemaName": "flexgait.GaitTarget"}]}))

    def publish(self, channel_id: int, payload: bytes | dict) -> None:
        if isinstance(payload, dict):
            payload = json.dumps(payload).encode()
        self.ws.send(b"\x01" + struct.pack("<I", channel_id) + payload)
