"""QoS profiles of the flexgait topics and the nodes' heartbeat monitor (these need rclpy; they
belong to the node shells and the CLI, never to a model core)."""
from __future__ import annotations

import time

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from .ros_io import LATCHED_TOPICS, TOPICS

# signal streams: nothing may be lost (a gap would stall the receiver's delay line)
DATA_QOS = QoSProfile(reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_ALL,
                      durability=DurabilityPolicy.VOLATILE)
# the active gait: late joiners get the current one
LATCHED_QOS = QoSProfile(reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST, depth=1,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL)
# gait commands: a schedule sent at start-up must reach a planner or recorder that joins late
COMMAND_QOS = QoSProfile(reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST, depth=200,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL)
# the answers to them: kept for late joiners too, or a recorder that subscribes after the planner
# answered a start-up schedule records none of the answers (a 120 s walk with four --switch-to
# commands recorded 0 statuses); a client that waits for its own answer filters by command_id
STATUS_QOS = QoSProfile(reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST, depth=200,
                        durability=DurabilityPolicy.TRANSIENT_LOCAL)
HEARTBEAT_QOS = QoSProfile(reliability=ReliabilityPolicy.BEST_EFFORT, history=HistoryPolicy.KEEP_LAST, depth=20,
                           durability=DurabilityPolicy.VOLATILE)


def qos_for(topic: str):
    if topic in LATCHED_TOPICS:
        return LATCHED_QOS
    if topic == TOPICS["gait_command"]:
        return COMMAND_QOS
    if topic == TOPICS["gait_status"]:
        return STATUS_QOS
    if topic == TOPICS["heartbeat"]:
        return HEARTBEAT_QOS
    return DATA_QOS



class HeartbeatMonitor:
    """Publishes this node's heartbeat (10 Hz, wall clock) and watches the others'.

    A peer counts as lost when it was seen once and then stays silent for ``timeout_s`` of wall
    time; ``on_lost(name)`` is called once per loss.
    """

    def __init__(self, node, name: str, *, period_s: float = 0.1, timeout_s: float = 1.0, on_lost=None):
        from flexgait_msgs.msg import Heartbeat

        self.node = node
        self.name = name
        self.msg_type = Heartbeat
        self.timeout_s = timeout_s
        self.on_lost = on_lost
        self.state = Heartbeat.STATE_STARTING
        self.detail = ""
        self.sim_time_s = 0.0
        self.last_seen: dict[str, float] = {}
        self.peer_state: dict[str, int] = {}
        self.lost: set[str] = set()
        self.pub = node.create_publisher(Heartbeat, TOPICS["heartbeat"], HEARTBEAT_QOS)
        self.sub = node.create_subscription(Heartbeat, TOPICS["heartbeat"], self._on_beat, HEARTBEAT_QOS)
        self.timer = node.create_timer(period_s, self._tick)

    def _on_beat(self, msg) -> None:
        if msg.node == self.name:
            return
        self.last_seen[msg.node] = time.monotonic()
        self.peer_state[msg.node] = msg.state
        if msg.node in self.lost:
            self.lost.discard(msg.node)

    def _tick(self) -> None:
        m = self.msg_type()
        m.header.stamp = self.node.get_clock().now().to_msg()
        m.node = self.name
        m.sim_time_s = float(self.sim_time_s)
        m.state = self.state
        m.detail = self.detail
        self.pub.publish(m)
        self.check()

    def check(self) -> list[str]:
        now = time.monotonic()
        newly = []
        for peer, seen in self.last_seen.items():
            done = self.peer_state.get(peer) == self.msg_type.STATE_DONE
            if not done and now - seen > self.timeout_s and peer not in self.lost:
                self.lost.add(peer)
                newly.append(peer)
        for peer in newly:
            self.node.get_logger().error(f"node '{peer}' stopped responding (no heartbeat for more than "
                                         f"{self.timeout_s:.1f} s)")
            if self.on_lost is not None:
                self.on_lost(peer)
        return newly

    def seen(self, peer: str) -> bool:
        return peer in self.last_seen and peer not in self.lost
