"""QoS profiles of the flexgait topics (rclpy objects: for the node shells and the CLI, never a
model core). The numbers they are built from are in flexgait_common.topics."""
from __future__ import annotations

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from flexgait_common.topics import COMMAND_DEPTH, HEARTBEAT_DEPTH, LATCHED_TOPICS, STATUS_DEPTH, TOPICS

# signal streams: nothing may be lost (a gap would stall the receiver's delay line)
DATA_QOS = QoSProfile(reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_ALL,
                      durability=DurabilityPolicy.VOLATILE)
# the active gait: late joiners get the current one
LATCHED_QOS = QoSProfile(reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST, depth=1,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL)
# gait commands and the answers to them: late joiners get them (depths: flexgait_common.topics)
COMMAND_QOS = QoSProfile(reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST, depth=COMMAND_DEPTH,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL)
STATUS_QOS = QoSProfile(reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST, depth=STATUS_DEPTH,
                        durability=DurabilityPolicy.TRANSIENT_LOCAL)
HEARTBEAT_QOS = QoSProfile(reliability=ReliabilityPolicy.BEST_EFFORT, history=HistoryPolicy.KEEP_LAST,
                           depth=HEARTBEAT_DEPTH, durability=DurabilityPolicy.VOLATILE)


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
