"""The record of gait switches: every accepted gait command that took effect, on /gait/switches.

/gait/active (latched, depth 1) says which set is in force now; a recorder or client keeps only
its last message, so a burst of switches leaves gaps there (25 switches, 11 in a bag). The
supraspinal node therefore also publishes one GaitSwitch per applied command on this topic,
reliable and transient-local with a history deeper than any run needs (``SWITCH_DEPTH``; a
command is applied at most once and the command topic itself keeps 200), and the recorder
records it like a stream. ROS-free: the QoS profile is built from these constants in the node
shells (``supraspinal_node.SWITCH_QOS`` and the recorder's, which a test compares).
"""
from __future__ import annotations

SWITCH_TOPIC = "/gait/switches"
SWITCH_TYPE = "flexgait_msgs/msg/GaitSwitch"
# 1000 switches: an hour's soak with a switch every 30 s has 120; at most this many can wait
# unacknowledged for a slow reliable reader (KEEP_LAST overwrites beyond it)
# (reliable, keep-last, transient-local: a reader that joins late still gets the history)
SWITCH_DEPTH = 1000


def fill_switch(msg, item, sequence: int, stamp, tick_s: float):
    """A GaitSwitch message for ``item`` (a gait_commands.ScheduledSwitch) applied at its tick."""
    r, req = item.command.resolved, item.command.request
    msg.header.stamp = stamp
    msg.sequence = int(sequence)
    msg.command_id = int(req.command_id)
    msg.command_source = str(req.source)
    msg.source = r.source
    msg.accepted_at_s = item.accepted_tick * tick_s
    msg.applied_at_s = item.tick * tick_s
    msg.target_cadence_steps_per_min = float(r.target_cadence)
    msg.target_step_length_m = float(r.target_step_length)
    msg.neighbour_rows = [int(x) for x in r.neighbour_rows]
    r.control.fill_msg(msg.parameters)
    return msg
