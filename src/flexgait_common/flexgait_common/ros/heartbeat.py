"""The nodes' heartbeat monitor: each node publishes its state at 10 Hz of wall time and watches
its peers' (on an rclpy node; the QoS is flexgait_common.ros.qos.HEARTBEAT_QOS)."""
from __future__ import annotations

import os
import time

from flexgait_common.topics import TOPICS

from .qos import HEARTBEAT_QOS


def host_id() -> str:
    """Where a process id means something: the kernel's boot id and this process's pid namespace
    (two processes with the same host_id see each other's pids); "" when /proc cannot tell."""
    try:
        with open("/proc/sys/kernel/random/boot_id") as f:
            boot = f.read().strip()
        return f"{boot}/{os.stat('/proc/self/ns/pid').st_ino}"
    except OSError:
        return ""


def process_exited(pid: int) -> bool:
    """True when no process ``pid`` exists (a pid of 0 or less: unknown, False)."""
    if pid <= 0:
        return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return True
    except PermissionError:      # exists, owned by someone else
        return False
    return False


class HeartbeatMonitor:
    """Publishes this node's heartbeat (10 Hz, wall clock) and watches the others'.

    A peer counts as lost when it was seen once and then either
    * stays silent for ``timeout_s`` of wall time, or
    * stays silent for ``exit_grace_s`` and runs on this host (same ``host_id``) in a process that
      no longer exists: a node killed outright is reported within a few tenths of a second.
    ``on_lost(name)`` is called once per loss.

    A monitor whose own thread was held up (a gap of more than ``timeout_s / 2`` between its
    checks, or a slow call reported with ``note_slow_call``: typically a publish blocked inside
    DDS) reports silence again only after ``timeout_s`` of normal running: the peers' heartbeats
    of the hold-up are still queued, unprocessed, so every live peer would look silent. The
    exited-process test applies throughout.
    """

    def __init__(self, node, name: str, *, period_s: float = 0.1, timeout_s: float = 1.0,
                 exit_grace_s: float = 0.3, on_lost=None):
        from flexgait_msgs.msg import Heartbeat

        self.node = node
        self.name = name
        self.msg_type = Heartbeat
        self.timeout_s = timeout_s
        self.exit_grace_s = exit_grace_s
        self.on_lost = on_lost
        self.state = Heartbeat.STATE_STARTING
        self.detail = ""
        self.sim_time_s = 0.0
        self.pid = os.getpid()
        self.host_id = host_id()
        self.last_seen: dict[str, float] = {}
        self.peer_state: dict[str, int] = {}
        self.peer_pid: dict[str, int] = {}      # only peers on this host (same host_id)
        self.lost: set[str] = set()
        self._last_check: float | None = None
        self._resumed_at = -float("inf")          # end of this thread's last hold-up
        self.pub = node.create_publisher(Heartbeat, TOPICS["heartbeat"], HEARTBEAT_QOS)
        self.sub = node.create_subscription(Heartbeat, TOPICS["heartbeat"], self._on_beat, HEARTBEAT_QOS)
        self.timer = node.create_timer(period_s, self._tick)

    def _on_beat(self, msg) -> None:
        if msg.node == self.name:
            return
        self.last_seen[msg.node] = time.monotonic()
        self.peer_state[msg.node] = msg.state
        if self.host_id and msg.host_id == self.host_id and msg.pid > 0:
            self.peer_pid[msg.node] = msg.pid
        if msg.node in self.lost:
            self.lost.discard(msg.node)

    def _tick(self) -> None:
        m = self.msg_type()
        m.header.stamp = self.node.get_clock().now().to_msg()
        m.node = self.name
        m.sim_time_s = float(self.sim_time_s)
        m.state = self.state
        m.detail = self.detail
        m.pid = self.pid
        m.host_id = self.host_id
        t0 = time.monotonic()
        self.pub.publish(m)
        self._held_up(time.monotonic() - t0)
        self.check()

    def note_slow_call(self, seconds: float) -> None:
        """Called by the node after a call that held its thread for ``seconds`` (a publish to a
        reader whose process died can block for 1 s in Fast DDS's shared-memory transport): check
        at once, so that a peer whose process is gone is reported without waiting for the timer."""
        if self._held_up(seconds):
            self.check()

    def _held_up(self, seconds: float) -> bool:
        """Note a call that held this thread for ``seconds``; True if that counts as a hold-up."""
        if seconds <= 0.2:
            return False
        self._resumed_at = time.monotonic()
        return True

    def check(self) -> list[str]:
        now = time.monotonic()
        if self._last_check is not None and now - self._last_check > self.timeout_s / 2:
            self._resumed_at = now
        self._last_check = now
        settled = now - self._resumed_at > self.timeout_s
        newly = []
        for peer, seen in self.last_seen.items():
            if peer in self.lost or self.peer_state.get(peer) == self.msg_type.STATE_DONE:
                continue
            silent = now - seen
            pid = self.peer_pid.get(peer, 0)
            if silent > self.exit_grace_s and process_exited(pid):
                why = f"no heartbeat for {silent:.1f} s and its process {pid} has exited"
            elif silent > self.timeout_s and settled:
                why = f"no heartbeat for more than {self.timeout_s:.1f} s"
            else:
                continue
            self.lost.add(peer)
            newly.append((peer, why))
        for peer, why in newly:
            self.node.get_logger().error(f"node '{peer}' stopped responding ({why})")
            if self.on_lost is not None:
                self.on_lost(peer)
        return [peer for peer, _ in newly]

    def seen(self, peer: str) -> bool:
        return peer in self.last_seen and peer not in self.lost
