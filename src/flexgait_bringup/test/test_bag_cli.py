"""The `flexgait bag` verbs: info, export, play (pacing logic and a real replay over DDS)."""
from __future__ import annotations

import csv
import json
import os
import signal
import statistics
import subprocess
import sys
import time

import numpy as np
import pytest

from flexgait_bringup import cli
from flexgait_bringup.recording import BagReader, BagWriter
from flexgait_bringup.recording.player import play


@pytest.fixture()
def small_bag(tmp_path):
    """/bagtest/chatter: String 'm<i>' at i * 10 ms, i < 100; /bagtest/status: latched String at 0.

    Topic names of their own: another test run that drew the same ROS domain must not feed them.
    """
    from std_msgs.msg import String

    with BagWriter(tmp_path, run_id="small", manifest={"seed": 42, "code_version": "v-test"}) as w:
        w.add_topic("/bagtest/status", "std_msgs/msg/String", latched=True)
        w.add_topic("/bagtest/chatter", "std_msgs/msg/String")
        w.write("/bagtest/status", 0, String(data="ready"))
        for i in range(100):
            w.write("/bagtest/chatter", i * 10_000_000, String(data=f"m{i}"))
    return w.path


# ------------------------------------------------------------------------------------ help, info
@pytest.mark.parametrize("action, option", [("info", "--json"), ("play", "--start-offset"), ("export", "--out")])
def test_each_action_has_help(action, option, capsys):
    with pytest.raises(SystemExit) as exc:
        cli.main(["bag", action, "--help"])
    assert exc.value.code == 0
    assert option in capsys.readouterr().out


def test_info_names_topics_counts_and_run(small_bag, capsys):
    assert cli.main(["bag", "info", str(small_bag)]) == 0
    out = capsys.readouterr().out
    # 100 chatter + 1 status; last message at 99 * 10 ms
    assert "Messages:          101" in out
    assert "Duration:          0.990000000 s" in out
    assert "Topic: /bagtest/chatter | Type: std_msgs/msg/String | Count: 100" in out
    assert "Topic: /bagtest/status | Type: std_msgs/msg/String | Count: 1 | Serialization Format: cdr | latched" in out
    assert "Run id:            small" in out and "Seed:              42" in out and "v-test" in out


def test_info_json_and_errors(small_bag, tmp_path, capsys):
    assert cli.main(["bag", "info", "--json", str(small_bag)]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["message_count"] == 101 and d["complete"] and d["topics"]["/bagtest/status"]["latched"]
    bad = tmp_path / "bad.mcap"
    bad.write_bytes(b"\x89MCAP0\r\n" + b"garbage: not a header record")  # magic, then no Header
    assert cli.main(["bag", "info", str(bad)]) == 2
    err = capsys.readouterr().err
    assert str(bad) in err and "Header" in err


# ------------------------------------------------------------------------------------ export
def _read_csv(path):
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        return reader.fieldnames, list(reader)


def test_export_follows_the_column_rule(tmp_path):
    from flexgait_msgs.msg import ActiveGait, AfferentSignals
    from sensor_msgs.msg import Image, Imu
    from std_msgs.msg import String

    with BagWriter(tmp_path, run_id="exp") as w:
        for topic, t in [("/afferent", "flexgait_msgs/msg/AfferentSignals"), ("/imu", "sensor_msgs/msg/Imu"),
                         ("/camera/image", "sensor_msgs/msg/Image"), ("/gait/active", "flexgait_msgs/msg/ActiveGait"),
                         ("/note", "std_msgs/msg/String")]:
            w.add_topic(topic, t)
        a = AfferentSignals(layout_id="L", sample_period_s=0.001, n_samples=2,
                            muscle_force_n=[0.0, 1.0, 2.0, 3.0, 4.0, 5.0], foot_contact=[1, 0, 0, 1])
        a.header.stamp.sec, a.header.stamp.nanosec = 1, 500_000_000
        w.write("/afferent", 1_500_000_000, a)
        w.write("/imu", 2_000_000_000, Imu(orientation_covariance=[float(i) for i in range(9)]))
        w.write("/camera/image", 2_000_000_000, Image(data=[1, 2, 255]))
        w.write("/gait/active", 3_000_000_000, ActiveGait(neighbour_rows=[1]))
        w.write("/gait/active", 4_000_000_000, ActiveGait(neighbour_rows=[1, 2, 3]))
        w.write("/note", 5_000_000_000, String(data="hi"))
    out = tmp_path / "csv"
    assert cli.main(["bag", "export", str(w.path), "--out", str(out)]) == 0

    cols, rows = _read_csv(out / "afferent.csv")
    # two samples of 3 muscles / 2 feet: row k holds elements k*c .. k*c+c-1; its stamp is the
    # header stamp (1.5 s) plus k * 1 ms
    assert cols[:3] == ["stamp_s", "log_time_s", "sample"]
    assert [(float(r["stamp_s"]), r["muscle_force_n[0]"], r["muscle_force_n[2]"], r["foot_contact[0]"],
             r["foot_contact[1]"]) for r in rows] == [(1.5, "0.0", "2.0", "1", "0"), (1.501, "3.0", "5.0", "0", "1")]
    assert "muscle_force_n[3]" not in cols and "muscle_length_m[0]" not in cols  # empty arrays: no column

    cols, rows = _read_csv(out / "imu.csv")
    # a fixed array of 9 becomes 9 indexed columns; no header stamp set -> 0
    assert [rows[0][f"orientation_covariance[{i}]"] for i in range(9)] == [f"{float(i)}" for i in range(9)]
    assert rows[0]["stamp_s"] == "0.0" and rows[0]["log_time_s"] == "2.0"

    _, rows = _read_csv(out / "camera.image.csv")
    assert rows[0]["data"] == "0102ff"  # byte arrays of unbatched messages: one hex column

    cols, rows = _read_csv(out / "gait.active.csv")
    # the header is the union of both messages' columns; the short one leaves cells empty
    assert [c for c in cols if c.startswith("neighbour_rows")] == [f"neighbour_rows[{i}]" for i in range(3)]
    assert [rows[0]["neighbour_rows[2]"], rows[1]["neighbour_rows[2]"]] == ["", "3"]

    _, rows = _read_csv(out / "note.csv")
    assert rows == [{"stamp_s": "5.0", "log_time_s": "5.0", "data": "hi"}]  # no header: log time

    # existing files are kept unless --force
    assert cli.main(["bag", "export", str(w.path), "--out", str(out), "--topics", "/note"]) == 2
    assert cli.main(["bag", "export", str(w.path), "--out", str(out), "--topics", "/note", "--force"]) == 0


# ------------------------------------------------------------------------------------ play logic
class FakeClock:
    """A monotonic clock that only sleep() advances: publish times are then exactly the schedule."""

    def __init__(self):
        self.t = 100.0

    def now(self):
        return self.t

    def sleep(self, s):
        self.t += s


def test_play_schedule_rate_offset_loop_and_clock(small_bag):
    r = BagReader(small_bag)
    clock = FakeClock()
    events = []
    stats = play(r, lambda t, d: events.append((clock.t, t, d)), lambda ns: events.append((clock.t, "/clock", ns)),
                 rate=2.0, clock_hz=50.0, now=clock.now, sleep=clock.sleep, read_ahead=False)
    pubs = [(t, topic) for t, topic, _ in events if topic == "/bagtest/chatter"]
    # at rate 2 the 10 ms recorded spacing becomes 5 ms: message i at 100 s + i * 5 ms
    assert [topic for _, topic in pubs] == ["/bagtest/chatter"] * 100
    assert all(abs(t - (100.0 + i * 0.005)) < 1e-9 for i, (t, _) in enumerate(pubs))
    # /clock at most 50 per bag second: every 20 ms of bag time = every 2nd message, 0 .. 980 ms
    clocks = [ns for _, topic, ns in events if topic == "/clock"]
    assert clocks == [i * 20_000_000 for i in range(50)]
    assert stats.published == 101 and stats.loops == 1 and not stats.stopped

    # start 0.5 s in: the latched status (at 0) comes first, then chatter from message 50 on
    events.clear()
    play(r, lambda t, d: events.append((clock.t, t, d)), None, start_offset_s=0.5, now=clock.now,
         sleep=clock.sleep, read_ahead=False)
    assert [topic for _, topic, _ in events[:2]] == ["/bagtest/status", "/bagtest/chatter"]
    assert len(events) == 1 + 50

    # --loop: two passes when the stop request comes during the second
    events.clear()
    stats = play(r, lambda t, d: events.append(t), None, loop=True, rate=10.0, now=clock.now, sleep=clock.sleep,
                 should_stop=lambda: len(events) >= 150, read_ahead=False)
    assert stats.loops == 2 and stats.stopped and len(events) == 150


def test_play_read_ahead_gives_the_same_stream(small_bag):
    r = BagReader(small_bag)
    got = []
    play(r, lambda t, d: got.append((t, d)), None, rate=1000.0, read_ahead=True)
    # the order and bytes of raw_messages (latched /status at 0 first)
    assert got == [(t, d) for t, _, d, _ in r.raw_messages()]


# ------------------------------------------------------------------------------------ play over DDS
@pytest.mark.ros
def test_play_republishes_in_order_with_the_recorded_spacing(small_bag):
    import rclpy
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.qos import DurabilityPolicy, QoSProfile
    from rosgraph_msgs.msg import Clock
    from std_msgs.msg import String

    recorded = {d: log for _, log, d, _ in BagReader(small_bag).raw_messages(["/bagtest/chatter"])}
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    node = rclpy.create_node("bag_play_test", context=ctx)
    ex = SingleThreadedExecutor(context=ctx)
    ex.add_node(node)
    chatter, clocks, status = [], [], []
    node.create_subscription(String, "/bagtest/chatter", lambda raw: chatter.append((time.monotonic(), raw)),
                             1000, raw=True)
    node.create_subscription(Clock, "/clock", lambda m: clocks.append(m.clock.sec * 10 ** 9 + m.clock.nanosec), 1000)
    late = None
    # --wait-for-subscriber: DDS discovery matches our subscriber before the first (volatile)
    # message, however long it takes on a loaded machine (a fixed --delay 2 lost messages there)
    proc = subprocess.Popen([sys.executable, "-m", "flexgait_bringup.cli", "bag", "play", str(small_bag),
                             "--rate", "2", "--delay", "0.2", "--wait-for-subscriber", "/bagtest/chatter"],
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                            text=True, env=os.environ.copy())
    try:
        deadline = time.monotonic() + 30
        exited = None
        while time.monotonic() < deadline:
            ex.spin_once(timeout_sec=0.01)
            if late is None and len(chatter) >= 20:
                # a late joiner: transient-local durability still hands it the latched /status
                late = node.create_subscription(String, "/bagtest/status", lambda m: status.append(m.data),
                                                QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL))
            if exited is None and proc.poll() is not None:
                exited = time.monotonic()
            if (len(chatter) >= 100 and status) or (exited and time.monotonic() - exited > 2.0):
                break
        end = time.monotonic() + 0.5  # what is still queued on other topics (/clock)
        while time.monotonic() < end:
            ex.spin_once(timeout_sec=0.01)
        out = proc.communicate(timeout=10)[0]
    finally:
        if proc.poll() is None:
            proc.kill()
        ex.shutdown()
        node.destroy_node()
        rclpy.shutdown(context=ctx)
    assert proc.returncode == 0, out
    # every message once, in recorded order, byte for byte
    assert [recorded[raw] for _, raw in chatter] == [i * 10_000_000 for i in range(100)]
    assert status == ["ready"]
    # spacing: recorded 10 ms / rate 2 = 5 ms. The arrivals' straight-line fit against the index
    # has that slope within 10 %; each arrival lies within 25 ms of the line (two busy processes
    # on two cores), the median within 2 ms. A fit, not the first arrival as the origin: one
    # early first message would shift every later error by a constant that is no spacing error
    arrival = np.array([t for t, _ in chatter])
    slope, offset = np.polyfit(np.arange(len(arrival)), arrival, 1)
    errors = np.abs(arrival - (offset + slope * np.arange(len(arrival))))
    assert 0.0045 < slope < 0.0055, slope
    assert errors.max() < 0.025 and np.median(errors) < 0.002, (errors.max(), np.median(errors))
    # /clock: the recorded times, never going back, up to the last message (990 ms)
    assert clocks and clocks == sorted(clocks) and clocks[-1] == 990_000_000
    assert set(clocks) <= set(recorded.values()) | {0}


@pytest.mark.ros
def test_play_stops_cleanly_on_ctrl_c(small_bag):
    proc = subprocess.Popen([sys.executable, "-m", "flexgait_bringup.cli", "bag", "play", str(small_bag), "--loop",
                             "--delay", "0"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            env=os.environ.copy())
    try:
        line = proc.stdout.readline()  # "playing ...": the loop has started
        assert line.startswith("playing"), line
        time.sleep(0.3)
        proc.send_signal(signal.SIGINT)
        out = proc.communicate(timeout=10)[0]
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 0, out
    assert out.startswith("stopped:") and "Traceback" not in out


def test_play_refuses_a_topic_recorded_with_another_message_definition(tmp_path, monkeypatch, capsys):
    """A bag whose channel carries another RIHS01 hash than the installed type (as every bag does
    whose Heartbeat was recorded before the message gained pid and host_id): its bytes would not
    decode as the installed type, so play skips that topic with a message, or refuses when it was
    asked for by name or is all there is."""
    from std_msgs.msg import String

    from flexgait_bringup.recording import definitions
    from flexgait_bringup.verbs.bag import changed_definitions

    real = definitions.type_hash("std_msgs/msg/String")
    old = "RIHS01_" + "0" * 64
    monkeypatch.setattr(definitions, "type_hash", lambda t: old if t == "std_msgs/msg/String" else real)
    with BagWriter(tmp_path, run_id="old", manifest={}) as w:
        w.add_topic("/bagtest/old", "std_msgs/msg/String")
        w.write("/bagtest/old", 0, String(data="x"))
    monkeypatch.undo()
    topics = BagReader(w.path).topics()
    assert topics["/bagtest/old"].type_hash == old
    assert changed_definitions(topics, ["/bagtest/old"]) == ["/bagtest/old"]
    # a bag recorded with the installed definitions has nothing to skip
    with BagWriter(tmp_path, run_id="new", manifest={}) as w2:
        w2.add_topic("/bagtest/new", "std_msgs/msg/String")
    assert changed_definitions(BagReader(w2.path).topics(), ["/bagtest/new"]) == []
    assert cli.main(["bag", "play", str(w.path)]) == 2
    err = capsys.readouterr().err
    assert "/bagtest/old (std_msgs/msg/String)" in err and "another definition" in err


def test_play_refuses_to_wait_for_a_topic_it_does_not_play(small_bag, capsys):
    code = cli.main(["bag", "play", str(small_bag), "--topics", "/bagtest/chatter",
                     "--wait-for-subscriber", "/bagtest/status"])
    err = capsys.readouterr().err
    assert code == 2 and "--wait-for-subscriber /bagtest/status: not a topic played" in err
    assert "allowed /bagtest/chatter" in err
