"""`--live` options: refused with a clear message before any node starts."""
from __future__ import annotations

import socket
import subprocess
import sys

import pytest

from live_helpers import ROOT


def _cli(*args):
    return subprocess.run([sys.executable, "-m", "flexgait_bringup.cli", *args], cwd=ROOT, capture_output=True,
                          text=True, timeout=60)


@pytest.mark.parametrize("args, says", [
    (["walk", "--live", "--runner", "inprocess", "--duration", "1"], "--live serves the node graph"),
    (["walk", "--live", "--port", "70000", "--duration", "1"], "--port 70000"),
    (["graph", "up", "--live", "--port", "9000", "--http-port", "9000", "--duration", "1"], "give two ports"),
])
def test_bad_live_options_are_refused(args, says):
    r = _cli(*args)
    assert r.returncode == 2 and says in r.stderr, r.stderr
    assert "nodes started" not in r.stdout


def test_a_port_in_use_is_refused_before_any_node_starts():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        s.listen()
        port = s.getsockname()[1]
        r = _cli("graph", "up", "--live", "--port", str(port), "--duration", "1", "--no-record")
    assert r.returncode == 2 and f"cannot listen on 127.0.0.1:{port}" in r.stderr, r.stderr
    assert "nodes started" not in r.stdout
