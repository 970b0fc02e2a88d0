"""The heartbeat monitor's rules (flexgait_common.ros.heartbeat.HeartbeatMonitor), on a stand-in
node: which silences make a peer lost, and when.

The monitor needs only a node's publisher, subscription, timer, logger and clock; the stand-in
records the log lines so that the tests read what an operator would read. Time is set by moving
the stored receive times back, not by sleeping. The live graph's behaviour (a SIGKILLed node
reported by the others within 2 s) is tests/test_graph_robustness.py."""
import os
import subprocess
import sys
import time

import pytest

from flexgait_msgs.msg import Heartbeat
from flexgait_common.ros.heartbeat import HeartbeatMonitor, host_id, process_exited


class _Logger:
    def __init__(self):
        self.lines = []

    def error(self, text):
        self.lines.append(text)


class _StandInNode:
    def __init__(self):
        self.logger = _Logger()

    def create_publisher(self, *a):
        return type("Pub", (), {"publish": lambda self, m: None})()

    def create_subscription(self, *a):
        return None

    def create_timer(self, *a):
        return None

    def get_logger(self):
        return self.logger


@pytest.fixture
def monitor():
    return HeartbeatMonitor(_StandInNode(), "me", timeout_s=1.0, exit_grace_s=0.3)


def _beat(mon, name, pid, host, silent_s, state=Heartbeat.STATE_RUNNING):
    m = Heartbeat()
    m.node, m.pid, m.host_id, m.state = name, pid, host, state
    mon._on_beat(m)
    mon.last_seen[name] -= silent_s


@pytest.fixture
def exited_pid():
    p = subprocess.Popen([sys.executable, "-c", "pass"])
    p.wait()
    assert process_exited(p.pid)
    return p.pid


@pytest.fixture
def live_pid():
    p = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(60)"])
    yield p.pid
    p.kill()
    p.wait()


def test_host_id_names_this_boot_and_pid_namespace():
    h = host_id()
    assert h == host_id() and h.count("/") == 1
    assert not process_exited(os.getpid()) and not process_exited(0)


def test_a_peer_whose_process_exited_is_lost_after_the_grace_time(monitor, exited_pid):
    _beat(monitor, "plant", exited_pid, monitor.host_id, silent_s=0.2)
    assert monitor.check() == []                      # 0.2 s of silence: a beat may still come
    monitor.last_seen["plant"] -= 0.15
    assert monitor.check() == ["plant"]
    assert f"process {exited_pid} has exited" in monitor.node.logger.lines[0]
    assert monitor.check() == []                      # reported once


def test_a_silent_peer_whose_process_runs_is_lost_only_after_the_timeout(monitor, live_pid):
    _beat(monitor, "plant", live_pid, monitor.host_id, silent_s=0.6)
    assert monitor.check() == []
    monitor.last_seen["plant"] -= 0.5                 # 1.1 s > timeout 1.0 s
    assert monitor.check() == ["plant"]
    assert "no heartbeat for more than 1.0 s" in monitor.node.logger.lines[0]


def test_a_pid_from_another_host_is_not_looked_up(monitor, exited_pid):
    # the same number on another machine (or pid namespace) says nothing about this one's processes
    _beat(monitor, "plant", exited_pid, "elsewhere/1", silent_s=0.6)
    assert monitor.check() == []


def test_after_its_own_hold_up_the_monitor_waits_before_reporting_silence(monitor, live_pid, exited_pid):
    _beat(monitor, "recorder", live_pid, monitor.host_id, silent_s=1.5)
    _beat(monitor, "spinal_cord", exited_pid, monitor.host_id, silent_s=1.5)
    monitor._last_check = time.monotonic() - 1.4      # this thread was held up 1.4 s (> timeout / 2)
    # the live peer's beats of those 1.4 s are queued, not processed: it must not be reported;
    # the peer whose process is gone is reported at once
    assert monitor.check() == ["spinal_cord"]
    monitor.note_slow_call(1.0)                      # e.g. a publish blocked inside DDS
    assert monitor.check() == []
    monitor._resumed_at -= 1.1                        # a full timeout of normal running since
    assert monitor.check() == ["recorder"]


def test_a_peer_that_said_done_is_never_lost(monitor, exited_pid):
    _beat(monitor, "plant", exited_pid, monitor.host_id, silent_s=5.0, state=Heartbeat.STATE_DONE)
    assert monitor.check() == []


def test_a_peer_that_beats_again_is_seen_again(monitor, exited_pid):
    _beat(monitor, "plant", exited_pid, monitor.host_id, silent_s=0.5)
    assert monitor.check() == ["plant"] and not monitor.seen("plant")
    _beat(monitor, "plant", os.getpid(), monitor.host_id, silent_s=0.0)
    assert monitor.seen("plant")
