"""``recorder`` node: records every topic of the flexgait graph to a rosbag2 MCAP bag.

Raw subscriptions (the CDR bytes as they arrive, nothing re-serialized). Log time = the
message's simulated stamp (stamped topics) or the latest /clock (the others), so playback
follows simulated time. On SIGINT/SIGTERM the bag is finalized; on SIGKILL everything up to
the last written chunk stays readable (flexgait_bringup.recording).

    ros2 run flexgait_bringup recorder --ros-args -p bag_dir:=bags -p run_id:=my-run
"""
from __future__ import annotations

import json
import os
import pathlib
import time

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from flexgait_common.cdr import cdr_header_stamp_ns
from flexgait_common.ros.node_base import ModelNode, run_node
from flexgait_common.ros.qos import qos_for
from flexgait_common.topics import LATCHED_TOPICS, SIM_STAMPED, TOPIC_TYPES, TOPICS
from flexgait_supraspinal.switch_record import SWITCH_DEPTH, SWITCH_TOPIC, SWITCH_TYPE

from .recording import BagWriter
from .recording.definitions import message_class

# /gait/switches (switch_record.py): reliable, transient-local, SWITCH_DEPTH deep
SWITCH_QOS = QoSProfile(reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST, depth=SWITCH_DEPTH,
                        durability=DurabilityPolicy.TRANSIENT_LOCAL)


class RecorderNode(ModelNode):
    def __init__(self):
        super().__init__("recorder")
        self.declare_parameter("bag_dir", "bags")
        self.declare_parameter("run_id", "")
        self.declare_parameter("manifest_path", "")
        # the recorder is off the simulation's critical path (plant -> cord -> plant every 3 ms):
        # at a lower priority it takes the CPU the model nodes leave instead of delaying their
        # messages; it keeps up on average (measured: bench/graph_speed.py, docs/TIMING.md)
        self.declare_parameter("nice_increment", 10)
        self.declare_parameter("drain_period_s", 0.02)
        g = lambda n: self.get_parameter(n).value  # noqa: E731
        self.drain_period_s = float(g("drain_period_s"))
        if int(g("nice_increment")) > 0:
            os.nice(int(g("nice_increment")))
        manifest = json.loads(pathlib.Path(g("manifest_path")).read_text()) if g("manifest_path") else {}
        self.writer = BagWriter(g("bag_dir"), run_id=g("run_id") or None, manifest=manifest)
        self.clock_ns = 0
        self.count = 0
        # the model's topics, and the planner's record of every gait switch (a stream, stamped)
        topics = [(t, ty, qos_for(t), t in SIM_STAMPED) for t, ty in TOPIC_TYPES.items()]
        topics.append((SWITCH_TOPIC, SWITCH_TYPE, SWITCH_QOS, True))
        for topic, type_name, qos, stamped in topics:
            self.writer.add_topic(topic, type_name, latched=topic in LATCHED_TOPICS)
            cls = message_class(type_name)
            self.create_subscription(cls, topic, self._callback(topic, stamped), qos, raw=True)
        self.heartbeat.state = self.heartbeat.msg_type.STATE_RUNNING
        self.get_logger().info(f"recording {len(topics)} topics to {self.writer.path}")

    def _callback(self, topic: str, stamped: bool):
        is_clock = topic == TOPICS["clock"]

        def cb(data: bytes) -> None:
            if stamped:
                t = cdr_header_stamp_ns(data)
                if is_clock:
                    self.clock_ns = max(self.clock_ns, t)
            else:
                t = self.clock_ns
            self.writer.write(topic, t, data)
            self.count += 1

        return cb

    def advance(self) -> bool:
        return False

    def idle_wait(self, ex) -> None:
        """Take the messages in bursts: sleep ``drain_period_s``, then take what has arrived
        (DDS holds it meanwhile: reliable, keep-all). Waking once per message instead (about
        1,600 a simulated second) costs the model nodes a context switch each on a 2-core machine."""
        if self.drain_period_s <= 0:
            return super().idle_wait(ex)
        time.sleep(self.drain_period_s)
        quiet = 0
        while quiet < 3:     # a timer or a heartbeat may be the event taken: stop after 3 without data
            before = self.count
            ex.spin_once(timeout_sec=0.0)
            quiet = quiet + 1 if self.count == before else 0

    def finish(self) -> None:
        self.writer.close()
        self.get_logger().info(f"bag closed: {self.writer.path} ({self.count} messages)")


def main(args=None) -> int:
    return run_node(RecorderNode, args)


if __name__ == "__main__":
    raise SystemExit(main())
