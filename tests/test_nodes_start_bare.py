"""Each node executable starts bare, as `ros2 run <package> <executable>` with no parameter file
starts it: with the shipped defaults it comes up, stays up waiting for its peers, and stops
cleanly on SIGINT (exit code 0, no traceback)."""
from __future__ import annotations

import signal
import subprocess
import sys
import time

import pytest

pytestmark = pytest.mark.ros

EXECUTABLES = [("flexgait_sim", "plant"), ("flexgait_spinal", "spinal_cord"),
               ("flexgait_supraspinal", "supraspinal"), ("flexgait_bringup", "recorder")]


@pytest.mark.parametrize("package,executable", EXECUTABLES)
def test_a_node_started_bare_comes_up_and_stops_cleanly(package, executable, tmp_path):
    p = subprocess.Popen([sys.executable, "-m", "flexgait_bringup.cli", "run", package, executable],
                         cwd=tmp_path, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                         text=True)
    try:
        time.sleep(6.0)                       # start-up: imports, the model, the compiled kernels from the cache
        alive = p.poll() is None
        p.send_signal(signal.SIGINT)
        out, _ = p.communicate(timeout=30)
    finally:
        if p.poll() is None:
            p.kill()
            p.communicate()
    assert alive, f"{executable} died at start-up:\n{out}"
    assert p.returncode == 0, f"{executable} exited {p.returncode}:\n{out}"
    assert "Traceback" not in out, out
