"""Whatever ends `flexgait graph up`, no node of that run outlives it by more than 5 s, the bag is
finalized and reads with rosbags, and the nodes' logs are in the bag folder (issue 25).

The nodes of a run are found by the PIDs the launcher prints, never by name, so that parallel
runs do not interfere.
"""
from __future__ import annotations

import os
import pathlib
import re
import signal
import subprocess
import sys
import threading
import time

import pytest

from flexgait_bringup.recording import BagReader

from conftest import wait_for

pytestmark = pytest.mark.ros

NODE_END_S = 5.0          # every node gone within this of the signal
UP_TIMEOUT_S = 120.0      # start-up on a loaded 2-core machine


def _alive(pid: int) -> bool:
    """Running (a zombie, dead but not yet reaped by whoever inherited it, is not)."""
    try:
        with open(f"/proc/{pid}/stat") as f:
            state = f.read().rsplit(")", 1)[1].split()[0]
    except (FileNotFoundError, ProcessLookupError, IndexError):
        return False
    return state not in ("Z", "X")


class Launcher:
    """`flexgait graph up` in a process of its own, its output collected by a thread."""

    def __init__(self, tmp: pathlib.Path, sigint_ignored: bool):
        cmd = [sys.executable, "-m", "flexgait_bringup.cli", "graph", "up", "--pace", "realtime", "--record",
               str(tmp / "bags")]
        if sigint_ignored:
            # what a script's background job gets: SIGINT ignored, inherited through exec
            cmd = ["bash", "-c", 'trap "" INT; exec "$@"', "bash", *cmd]
        # a session of its own: no signal meant for pytest reaches it, and none sent to it reaches pytest
        self.proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                                     env=os.environ.copy(), start_new_session=True)
        self.lines: list[str] = []
        self._reader = threading.Thread(target=self._read, daemon=True)
        self._reader.start()

    def _read(self):
        for line in self.proc.stdout:
            self.lines.append(line)

    @property
    def output(self) -> str:
        return "".join(self.lines)

    def started(self):
        m = re.search(r"pids ((?:\w+=\d+ ?)+)\); logs in \S+; bag (\S+)\. Ctrl-C", self.output)
        if not m:
            return None
        pids = {k: int(v) for k, v in (x.split("=") for x in m.group(1).split())}
        return pids, pathlib.Path(m.group(2))


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM, signal.SIGHUP, signal.SIGKILL],
                         ids=lambda s: signal.Signals(s).name)
def test_no_node_outlives_the_launcher_and_the_bag_reads(tmp_path, sig):
    from rosbags.highlevel import AnyReader

    # the SIGINT case starts the launcher with SIGINT ignored: it must reset the handler itself
    g = Launcher(tmp_path, sigint_ignored=(sig == signal.SIGINT))
    pids = {}
    try:
        pids, bag = wait_for(g.started, UP_TIMEOUT_S, f"the launcher to start the nodes:\n{g.output}")
        assert set(pids) == {"recorder", "plant", "spinal_cord", "supraspinal"}, pids
        plant_log = bag / "logs" / "plant.log"
        wait_for(lambda: plant_log.exists() and "simulation starts" in plant_log.read_text(errors="replace"),
                 UP_TIMEOUT_S, f"the simulation to start:\n{g.output}")
        wait_for(lambda: (bag / "metadata.yaml").exists() and BagReader(bag).topics().get("/afferent")
                 and BagReader(bag).topics()["/afferent"].count > 20, 60, "the run to be recorded")
        assert all(_alive(p) for p in pids.values()), pids
        t_sig = time.monotonic()
        os.kill(g.proc.pid, sig)
        wait_for(lambda: not any(_alive(p) for p in pids.values()), NODE_END_S,
                 "every node of the run to end", step_s=0.02)
        ended_s = time.monotonic() - t_sig
        g.proc.wait(timeout=NODE_END_S + 5)
    finally:
        if g.proc.poll() is None:
            os.killpg(g.proc.pid, signal.SIGKILL)
            g.proc.wait()
        for p in pids.values():
            if _alive(p):
                os.kill(p, signal.SIGKILL)
    print(f"{signal.Signals(sig).name}: every node ended {ended_s:.2f} s after the signal")
    if sig != signal.SIGKILL:
        assert g.proc.returncode == 0, (g.proc.returncode, g.output[-3000:])
        assert "interrupted" in g.output, g.output[-3000:]
    # the bag is finalized (the recorder stopped cleanly: by the launcher, or by the parent-death
    # signal when the launcher was killed) and both readers open it
    with BagReader(bag) as r:
        assert r.complete, r.problems
        n = r.topics()["/afferent"].count
        assert n > 20 and sum(1 for _ in r.messages(topics=["/afferent"])) == n
    with AnyReader([bag]) as ar:
        assert sum(1 for c, _, _ in ar.messages() if c.topic == "/afferent") == n
    # the nodes' logs are in the bag folder, each with its clean end
    for name in pids:
        log = (bag / "logs" / f"{name}.log").read_text(errors="replace")
        assert "Traceback" not in log, log[-2000:]
    assert "bag closed" in (bag / "logs" / "recorder.log").read_text(errors="replace")
    assert not list((tmp_path / "bags").glob(".*-logs"))
