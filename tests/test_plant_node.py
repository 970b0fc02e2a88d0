"""The plant node alone: it publishes /clock and its topics at the declared rates, received by a
test in another process (here: this test process; the node runs as its own process)."""
import subprocess
import time

import numpy as np
import pytest

from conftest import TICK_S
from flexgait_bringup.graph import executable

pytestmark = pytest.mark.ros


def test_plant_node_publishes_its_topics_at_the_declared_rates(tmp_path):
    import rclpy
    from geometry_msgs.msg import WrenchStamped
    from rosgraph_msgs.msg import Clock
    from sensor_msgs.msg import JointState
    from visualization_msgs.msg import MarkerArray

    from flexgait_msgs.msg import AfferentSignals, BodyState
    from flexgait_common.ros.qos import DATA_QOS, HEARTBEAT_QOS
    from flexgait_common.topics import TOPICS

    duration = 1.0
    # standalone: no spinal cord; the body holds a constant stimulation and falls. Declared rates:
    # afferent every 1 ms tick, body state every 10 ticks, joint states and wrenches every 10,
    # markers every 33 (the node's defaults)
    proc = subprocess.Popen([executable("flexgait_sim", "plant"), "--ros-args", "-p", f"duration_s:={duration}",
                             "-p", "standalone_stimulation:=0.05", "-p", "pace:=realtime",
                             "-p", "afferent_subscribers:=1"],
                            stdout=open(tmp_path / "plant.log", "wb"), stderr=subprocess.STDOUT)
    got = {k: [] for k in ("clock", "afferent", "body", "js", "wl", "markers")}
    rclpy.init()
    try:
        node = rclpy.create_node("plant_probe")
        node.create_subscription(Clock, TOPICS["clock"], lambda m: got["clock"].append(m), DATA_QOS)
        node.create_subscription(AfferentSignals, TOPICS["afferent"], lambda m: got["afferent"].append(m), DATA_QOS)
        node.create_subscription(BodyState, TOPICS["body_state"], lambda m: got["body"].append(m), DATA_QOS)
        node.create_subscription(JointState, TOPICS["joint_states"], lambda m: got["js"].append(m), DATA_QOS)
        node.create_subscription(WrenchStamped, TOPICS["wrench_left"], lambda m: got["wl"].append(m), DATA_QOS)
        node.create_subscription(MarkerArray, TOPICS["markers"], lambda m: got["markers"].append(m), DATA_QOS)
        t0 = time.monotonic()
        while proc.poll() is None and time.monotonic() - t0 < 60:
            rclpy.spin_once(node, timeout_sec=0.02)
        for _ in range(50):
            rclpy.spin_once(node, timeout_sec=0.02)
        node.destroy_node()
    finally:
        rclpy.shutdown()
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 0, (tmp_path / "plant.log").read_text()
    log = (tmp_path / "plant.log").read_text()
    # the falling body may end the run early: rates are counted over the simulated time it covered
    stamps = np.array([m.header.stamp.sec + m.header.stamp.nanosec * 1e-9 for m in got["afferent"]])
    assert np.all(np.diff(stamps) > 0)                             # in order, no repeats
    n_samples = sum(m.n_samples for m in got["afferent"])
    t_end = stamps[-1] + got["afferent"][-1].n_samples * TICK_S
    assert t_end > 0.2, log
    assert n_samples == round(t_end / TICK_S)                       # one afferent sample per tick
    # the other topics: no gap within each stream (one message per declared period between its first
    # and its last stamp: reliable delivery), and the stream covers the run to within one period at
    # the end. The plant waits only for /afferent's reader (afferent_subscribers): a topic whose
    # subscription of the probe matched a few ms later may have lost its first messages, as DDS
    # drops samples published before a reader matches
    def stamps_of(msgs, get=lambda m: m.header.stamp):
        return np.array([get(m).sec + get(m).nanosec * 1e-9 for m in msgs])

    clocks = stamps_of(got["clock"], lambda m: m.clock)
    # a body-state message carries every 10 ms sample of its batch
    body = np.concatenate([s + 0.010 * np.arange(m.n_samples) for s, m in zip(stamps_of(got["body"]), got["body"])])
    for name, st, period in (("clock", clocks, 0.010), ("body", body, 0.010),
                             ("js", stamps_of(got["js"]), 0.010), ("wl", stamps_of(got["wl"]), 0.010),
                             ("markers", stamps_of(got["markers"], lambda m: m.markers[0].header.stamp), 0.033)):
        assert len(st) >= 3, name
        assert len(st) == round((st[-1] - st[0]) / period) + 1, name            # every period, no gap
        assert np.allclose(np.diff(st), period, atol=1.5e-3), name
        assert st[0] < 0.1 and t_end - st[-1] <= period + 2e-3, (name, st[0], st[-1], t_end)
    assert max(clocks) <= t_end + 1e-9
    assert len(got["js"][0].name) == 8 and got["body"][0].nq == 15
