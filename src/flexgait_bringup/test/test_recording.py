"""BagWriter / BagReader: rosbag2-style MCAP that the project's reader, rosbags and mcap all read.

Expected values are derived in the comments next to each check; messages are filled with
values generated from their field types, so every field of every type is compared.
"""
from __future__ import annotations

import json
import math
import os
import signal
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest
import yaml

from flexgait_bringup.recording import BagError, BagReader, BagWriter, definitions, time_to_ns
from flexgait_common.cdr import cdr_length

# ------------------------------------------------------------------------------------ helpers
_INT_RANGES = {"int8": 100, "uint8": 200, "int16": 1000, "uint16": 1000, "int32": 10 ** 6,
               "uint32": 10 ** 6, "int64": 10 ** 9, "uint64": 10 ** 9, "octet": 200, "byte": 200}


def _value(elem: str, k: int, depth: int):
    if elem in ("double", "float"):
        return 0.25 + k          # exactly representable in float32 too
    if elem == "boolean":
        return k % 2 == 1
    if elem == "octet":
        return bytes([k % 200])
    if elem in _INT_RANGES:
        return k % _INT_RANGES[elem]
    if elem.startswith("string"):
        return f"s{k}"
    return fill(definitions.message_class(elem), k, depth + 1)


def fill(cls, k: int = 1, depth: int = 0):
    """A message of ``cls`` whose every field holds a value derived from its type and ``k``.

    Sequences get two elements (one below depth 2, to keep nested sequences small), fixed arrays
    their size; nested messages recurse. Different fields get different values (k grows).
    """
    msg = cls()
    for i, (name, tstr) in enumerate(cls.get_fields_and_field_types().items()):
        kk = k + 7 * i
        if tstr.startswith("sequence<"):
            elem = tstr[len("sequence<"):-1].split(",")[0].strip()
            n = 2 if depth < 2 else 1
            vals = [_value(elem, kk + j, depth) for j in range(n)]
        elif tstr.endswith("]"):
            elem, size = tstr[:-1].split("[")
            vals = [_value(elem, kk + j, depth) for j in range(int(size))]
        else:
            vals = None
        setattr(msg, name, _value(tstr, kk, depth) if vals is None else vals)
    return msg


def assert_same(ros_msg, other, path="msg"):
    """``other`` (rosbags dataclass or rclpy message) holds the values of ``ros_msg``, field by field."""
    for name in ros_msg.get_fields_and_field_types():
        a, b = getattr(ros_msg, name), getattr(other, name)
        where = f"{path}.{name}"
        if hasattr(a, "get_fields_and_field_types"):
            assert_same(a, b, where)
        elif isinstance(a, (list, tuple, np.ndarray)) or type(a).__name__ == "array":
            la = [x for x in a]
            lb = [x for x in b]
            if la and isinstance(la[0], bytes):           # octet sequences: bytes vs uint8
                la = [x[0] for x in la]
            assert len(la) == len(lb), where
            for j, (x, y) in enumerate(zip(la, lb)):
                if hasattr(x, "get_fields_and_field_types"):
                    assert_same(x, y, f"{where}[{j}]")
                else:
                    assert x == y, f"{where}[{j}]: {x!r} != {y!r}"
        elif isinstance(a, bytes):
            assert a[0] == b, where
        elif isinstance(a, float) and math.isnan(a):
            assert math.isnan(b), where
        else:
            assert a == b, f"{where}: {a!r} != {b!r}"


def flexgait_types() -> list[str]:
    share = definitions._share_dir("flexgait_msgs") / "msg"
    return sorted(f"flexgait_msgs/msg/{p.stem}" for p in share.glob("*.msg"))


STANDARD_TYPES = ["std_msgs/msg/String", "std_msgs/msg/Float64MultiArray", "std_msgs/msg/Empty",
                  "sensor_msgs/msg/JointState", "sensor_msgs/msg/Imu", "sensor_msgs/msg/Image",
                  "geometry_msgs/msg/PoseStamped", "geometry_msgs/msg/WrenchStamped",
                  "visualization_msgs/msg/MarkerArray", "rosgraph_msgs/msg/Clock"]


def topic_of(type_name: str) -> str:
    return "/" + type_name.replace("/msg/", "/").lower()


@pytest.fixture(scope="module")
def full_bag(tmp_path_factory):
    """A closed bag with one filled and one default (all-empty) message per type.

    Per type: the filled message at log time 1 ms * (2 i + 1), the default one at 2 ms * (i + 1),
    so log times are distinct and the order is known.
    """
    types = flexgait_types() + STANDARD_TYPES
    expected = []
    w = BagWriter(tmp_path_factory.mktemp("bags"), run_id="full", manifest={"seed": 1234, "code_version": "test"})
    with w:
        w.add_topic("/latched_status", "flexgait_msgs/msg/ActiveGait", latched=True)
        for i, t in enumerate(types):
            w.add_topic(topic_of(t), t)
        for i, t in enumerate(types):
            cls = definitions.message_class(t)
            filled, empty = fill(cls, 1 + i), cls()
            for log, msg in ((1_000_000 * (2 * i + 1), filled), (2_000_000 * (i + 1), empty)):
                w.write(topic_of(t), log, msg)
                expected.append((topic_of(t), log, t, msg))
        gait = fill(definitions.message_class("flexgait_msgs/msg/ActiveGait"), 99)
        w.write("/latched_status", 0, gait)
        expected.insert(0, ("/latched_status", 0, "flexgait_msgs/msg/ActiveGait", gait))
    return w, types, expected


# ------------------------------------------------------------------------------------ definitions
def test_definition_appends_each_dependency_once():
    text = definitions.message_definition("flexgait_msgs/msg/ActiveGait")
    own = definitions.msg_text("flexgait_msgs/msg/ActiveGait").rstrip("\n")
    # ActiveGait names std_msgs/Header (-> builtin_interfaces/Time) and ControlParameters
    # (primitives only): three dependencies, each after a separator and its MSG: line
    assert text.startswith(own + "\n" + "=" * 80 + "\nMSG: ")
    names = [line[5:] for line in text.splitlines() if line.startswith("MSG: ")]
    assert sorted(names) == ["builtin_interfaces/msg/Time", "flexgait_msgs/msg/ControlParameters",
                             "std_msgs/msg/Header"]
    assert text.count("=" * 80 + "\n") == 3


def test_type_hash_is_the_rosidl_rihs01():
    h = definitions.type_hash("std_msgs/msg/Header")
    doc = json.loads((definitions._share_dir("std_msgs") / "msg" / "Header.json").read_text())
    # the first entry of type_hashes is the type itself
    assert h == doc["type_hashes"][0]["hash_string"]
    assert h.startswith("RIHS01_") and len(h) == len("RIHS01_") + 64


def test_bad_type_names_are_rejected_clearly():
    with pytest.raises(definitions.InterfaceError, match="pkg/msg/Type"):
        definitions.normalize_type("AfferentSignals")
    with pytest.raises(definitions.InterfaceError, match="not installed"):
        definitions.message_definition("no_such_pkg/msg/Thing")
    assert definitions.normalize_type("std_msgs/String") == "std_msgs/msg/String"


def test_a_msg_file_edited_since_the_build_is_refused():
    # std_msgs/String is built with one field `string data`; a .msg text with one more field
    # describes data the built class does not produce
    definitions.check_against_class("std_msgs/msg/String", "string data\n")
    definitions.check_against_class("std_msgs/msg/String", "# comment\nint32 LIMIT = 3\nstring data  # x\n")
    with pytest.raises(definitions.InterfaceError, match=r"fields differ: extra.*rebuild"):
        definitions.check_against_class("std_msgs/msg/String", "string data\nint32 extra\n")
    with pytest.raises(definitions.InterfaceError, match="fields differ: data"):
        definitions.check_against_class("std_msgs/msg/String", "float64 data\n")


def test_cdr_length_of_an_empty_joint_state():
    from rclpy.serialization import serialize_message
    from sensor_msgs.msg import JointState

    raw = serialize_message(JointState())
    # 4 (encapsulation) + header: sec 4 + nanosec 4 + frame_id (len 4 + NUL 1) = 13, aligned to
    # 16 for the name count; four empty sequences are 4-byte counts each (no element alignment
    # when empty): 16 + 16 = 32 -> 36 bytes
    assert cdr_length(raw, "sensor_msgs/msg/JointState", definitions.message_class) == 36
    assert len(raw) >= 36


def test_cdr_length_with_bounded_strings_and_sequences():
    from rclpy.serialization import serialize_message
    from rmw_dds_common.msg import NodeEntitiesInfo
    from shape_msgs.msg import SolidPrimitive

    # SolidPrimitive: type uint8 (1) -> 1; dimensions float64[<=3], empty: aligned count -> 8;
    # polygon.points, empty: count -> 12; plus the 4-byte header = 16
    assert cdr_length(serialize_message(SolidPrimitive()), "shape_msgs/msg/SolidPrimitive", definitions.message_class) == 16
    # string<=256 'a': 4 + 2 -> 6; 'b': aligned to 8, 4 + 2 -> 14; two empty sequences: aligned
    # to 16, 4 + 4 -> 24; plus the header = 28
    raw = serialize_message(NodeEntitiesInfo(node_namespace="a", node_name="b"))
    assert cdr_length(raw, "rmw_dds_common/msg/NodeEntitiesInfo", definitions.message_class) == 28


def test_time_to_ns():
    from builtin_interfaces.msg import Time
    from std_msgs.msg import Header

    # 2 s + 5 ns
    assert time_to_ns(Time(sec=2, nanosec=5)) == 2_000_000_005
    assert time_to_ns(Header(stamp=Time(sec=1, nanosec=0))) == 1_000_000_000


# ------------------------------------------------------------------------------------ round trip
def test_reader_returns_every_message_with_its_fields(full_bag):
    w, types, expected = full_bag
    with BagReader(w.path) as r:
        assert r.complete and not r.truncated and r.problems == []
        got = list(r.messages())
    want = sorted(expected, key=lambda e: e[1])          # log-time order
    assert [(t, log) for t, log, _ in got] == [(t, log) for t, log, _, _ in want]
    for (_, _, msg), (topic, _, _, orig) in zip(got, want):
        assert msg == orig, topic


def test_rosbags_reads_every_type_from_the_bag_definitions(full_bag):
    from rosbags.highlevel import AnyReader

    w, types, expected = full_bag
    by_key = {(t, log): orig for t, log, _, orig in expected}
    n = 0
    # AnyReader builds its types from the ros2msg schemas in the bag: no type is registered
    with AnyReader([w.path]) as r:
        assert {c.topic: c.msgtype for c in r.connections} == (
            {topic_of(t): t for t in types} | {"/latched_status": "flexgait_msgs/msg/ActiveGait"})
        for conn, log, raw in r.messages():
            assert_same(by_key[(conn.topic, log)], r.deserialize(raw, conn.msgtype), conn.topic)
            n += 1
    assert n == len(expected)


def test_mcap_reader_sees_rosbag2_schemas_channels_and_records(full_bag):
    from mcap.reader import make_reader

    w, types, expected = full_bag
    with open(w.mcap_path, "rb") as f:
        reader = make_reader(f)
        header, summary = reader.get_header(), reader.get_summary()
        meta = {m.name: m.metadata for m in reader.iter_metadata()}
    assert header.profile == "ros2"
    assert summary.statistics.message_count == len(expected)
    schemas = {s.name: s for s in summary.schemas.values()}
    for t in types:
        s = schemas[t]
        assert s.encoding == "ros2msg"
        assert s.data.decode() == definitions.message_definition(t)
    for ch in summary.channels.values():
        assert ch.message_encoding == "cdr"
        assert set(ch.metadata) == {"offered_qos_profiles", "topic_type_hash"}
        assert ch.metadata["topic_type_hash"] == definitions.type_hash(summary.schemas[ch.schema_id].name)
        qos = yaml.safe_load(ch.metadata["offered_qos_profiles"])
        # latched topics are offered transient-local, streams volatile (rosbag2 v9 names)
        assert qos[0]["durability"] == ("transient_local" if ch.topic == "/latched_status" else "volatile")
    info = yaml.safe_load(meta["rosbag2"]["serialized_metadata"])
    assert meta["rosbag2"]["ROS_DISTRO"] == "jazzy"
    assert info["version"] == 9 and info["message_count"] == len(expected)
    assert json.loads(meta["flexgait_manifest"]["json"])["seed"] == 1234


def test_metadata_yaml_is_rosbag2_v9(full_bag):
    w, types, expected = full_bag
    doc = yaml.safe_load((w.path / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    logs = [log for _, log, _, _ in expected]
    assert doc["version"] == 9 and doc["storage_identifier"] == "mcap" and doc["ros_distro"] == "jazzy"
    assert doc["message_count"] == len(expected)
    # duration = last minus first log time; the latched message is at 0
    assert doc["starting_time"]["nanoseconds_since_epoch"] == min(logs) == 0
    assert doc["duration"]["nanoseconds"] == max(logs) - min(logs)
    assert doc["relative_file_paths"] == ["full_0.mcap"] and (w.path / "full_0.mcap").is_file()
    assert doc["files"][0]["message_count"] == len(expected)
    counts = {t["topic_metadata"]["name"]: t["message_count"] for t in doc["topics_with_message_count"]}
    # two messages per type, one latched ActiveGait
    assert counts == {topic_of(t): 2 for t in types} | {"/latched_status": 1}
    for t in doc["topics_with_message_count"]:
        assert t["topic_metadata"]["serialization_format"] == "cdr"
        assert t["topic_metadata"]["offered_qos_profiles"][0]["reliability"] == "reliable"
        assert t["topic_metadata"]["type_description_hash"].startswith("RIHS01_")


def test_manifest_holds_the_run_and_later_results(tmp_path):
    with BagWriter(tmp_path, manifest={"seed": 7, "parameters": {"gain": np.float64(0.5)}}) as w:
        w.add_topic("/x", "std_msgs/msg/String")
        w.write_manifest({"results": {"distance_m": 1.5}})
    m = json.loads((w.path / "manifest.json").read_text())
    # run id default: UTC timestamp + '_' + 6 hex digits, which also names the directory
    assert m["run_id"] == w.path.name and len(m["run_id"].split("_")[-1]) == 6
    assert m["seed"] == 7 and m["parameters"] == {"gain": 0.5} and m["results"] == {"distance_m": 1.5}
    assert m["complete"] is True and m["message_count"] == 0
    assert {"host", "start_wall_time", "end_wall_time", "git_commit"} <= set(m)
    assert BagReader(w.path).manifest["results"] == {"distance_m": 1.5}


def test_time_window_and_topic_filter(tmp_path):
    from std_msgs.msg import String

    with BagWriter(tmp_path, run_id="win", chunk_span_s=0.01) as w:
        w.add_topic("/a", "std_msgs/msg/String")
        w.add_topic("/b", "std_msgs/msg/String")
        for i in range(100):
            w.write("/a" if i % 2 else "/b", i * 1_000_000, String(data=str(i)))
    with BagReader(w.path) as r:
        # odd i on /a; window [10 ms, 20 ms] inclusive -> i = 11, 13, ..., 19
        got = [int(m.data) for _, _, m in r.messages(["/a"], start_ns=10_000_000, end_ns=20_000_000)]
        assert got == [11, 13, 15, 17, 19]
        assert r.topics()["/a"].count == 50 and r.duration_s == pytest.approx(0.099)
        with pytest.raises(BagError, match="no topic /c"):
            list(r.messages(["/c"]))


def test_out_of_order_writes_come_back_in_log_time_order(tmp_path):
    # chunks of 5 ms span; each message is stamped 3 ms before the previous one's successor
    # would be, so neighbouring chunks overlap in time: the reader must merge them
    logs = [i * 1_000_000 + (3_000_000 if i % 4 == 0 else 0) for i in range(200)]
    with BagWriter(tmp_path, run_id="ooo", chunk_span_s=0.005) as w:
        w.add_topic("/t", "std_msgs/msg/String")
        for log in logs:
            w.write("/t", log, b"\x00\x01\x00\x00\x01\x00\x00\x00\x00")  # CDR of String(data='')
    got = [log for _, log, _, _ in BagReader(w.path).raw_messages()]
    assert got == sorted(logs)


def test_a_quiet_chunk_is_written_after_chunk_wall_s(tmp_path):
    from std_msgs.msg import String

    with BagWriter(tmp_path, run_id="quiet", chunk_wall_s=0.2) as w:
        w.add_topic("/event", "std_msgs/msg/String")
        w.write("/event", 0, String(data="once"))
        assert w.messages_on_disk == 0          # still in the open chunk
        # the writer's own timer writes a chunk open for 0.2 s; it wakes every 0.05 s, so well
        # within 2 s on a busy machine
        deadline = time.monotonic() + 2.0
        while w.messages_on_disk == 0 and time.monotonic() < deadline:
            time.sleep(0.01)
        assert w.messages_on_disk == 1
        # readable now, before close: the scan finds the chunk
        assert [m.data for _, _, m in BagReader(w.path).messages()] == ["once"]


def test_uncompressed_and_lz4_bags_read_back(tmp_path):
    from std_msgs.msg import String

    for comp in (None, "lz4"):
        with BagWriter(tmp_path, run_id=f"c{comp}", compression=comp) as w:
            w.add_topic("/s", "std_msgs/msg/String")
            for i in range(10):
                w.write("/s", i, String(data=f"v{i}"))
        assert [m.data for _, _, m in BagReader(w.path).messages()] == [f"v{i}" for i in range(10)]


# ------------------------------------------------------------------------------------ input errors
def test_writer_rejects_bad_input_clearly(tmp_path):
    from std_msgs.msg import String

    w = BagWriter(tmp_path, run_id="bad")
    with pytest.raises(BagError, match="was not added"):
        w.write("/nope", 0, b"")
    w.add_topic("/s", "std_msgs/msg/String")
    with pytest.raises(BagError, match="is a sensor_msgs/msg/Imu"):
        from sensor_msgs.msg import Imu
        w.write("/s", 0, Imu())
    with pytest.raises(BagError, match="outside"):
        w.write("/s", -1, String())
    with pytest.raises(BagError, match="added as std_msgs/msg/String"):
        w.add_topic("/s", "std_msgs/msg/Header")
    with pytest.raises(BagError, match="absolute"):
        w.add_topic("s", "std_msgs/msg/String")
    w.close()
    with pytest.raises(BagError, match="closed"):
        w.write("/s", 0, String())
    # the directory exists now: a second writer must not touch it
    with pytest.raises(BagError, match="never overwritten"):
        BagWriter(tmp_path, run_id="bad")
    with pytest.raises(BagError, match="not allowed"):
        BagWriter(tmp_path, run_id="../escape")


def test_missing_and_corrupt_bags_give_clear_errors(tmp_path, full_bag):
    with pytest.raises(BagError, match="no such file or directory"):
        BagReader(tmp_path / "missing")
    junk = tmp_path / "junk.mcap"
    junk.write_bytes(b"this is not an mcap file at all")
    with pytest.raises(BagError, match=r"junk\.mcap: does not start with the MCAP magic"):
        BagReader(junk)
    (tmp_path / "empty_dir").mkdir()
    with pytest.raises(BagError, match="no .mcap file"):
        BagReader(tmp_path / "empty_dir")
    # flip bytes inside the first chunk's compressed data: zstd or the CRC must catch it
    w, _, _ = full_bag
    bad = tmp_path / "flipped.mcap"
    data = bytearray(w.mcap_path.read_bytes())
    r = BagReader(w.mcap_path)
    c = min(r._chunks, key=lambda c: c.offset)
    mid = c.data_offset + c.size // 2
    data[mid:mid + 8] = bytes(b ^ 0xFF for b in data[mid:mid + 8])
    bad.write_bytes(bytes(data))
    with pytest.raises(BagError, match=rf"flipped\.mcap: chunk at byte {c.offset} cannot be read"):
        list(BagReader(bad).raw_messages())


# ------------------------------------------------------------------------------------ killed runs
CHILD = textwrap.dedent("""
    import sys, time
    from flexgait_bringup.recording import BagWriter, close_on_signals
    from std_msgs.msg import String
    w = BagWriter(sys.argv[1], run_id="run", chunk_span_s=0.05, chunk_wall_s=10.0, metadata_interval_s=0.0)
    if sys.argv[2] == "term":
        close_on_signals(w)
    w.add_topic("/count", "std_msgs/msg/String")
    committed = -1
    for i in range(100000):
        w.write("/count", i * 1_000_000, String(data=str(i)))
        # what is on disk: the writer's committed count (completed chunks)
        if w.messages_on_disk != committed:
            committed = w.messages_on_disk
            print("committed", committed, "written", i + 1, flush=True)
        time.sleep(0.0005)
""")


def _run_child(tmp_path, mode: str, sig: int, min_committed: int):
    script = tmp_path / "child.py"
    script.write_text(CHILD)
    proc = subprocess.Popen([sys.executable, str(script), str(tmp_path / "bags"), mode],
                            stdout=subprocess.PIPE, text=True, env=os.environ.copy())
    committed = written = 0
    deadline = time.monotonic() + 30
    try:
        while committed < min_committed and time.monotonic() < deadline:
            line = proc.stdout.readline()
            if not line:
                break
            _, committed, _, written = line.split()
            committed, written = int(committed), int(written)
        assert committed >= min_committed, "the child did not write enough chunks"
        time.sleep(0.02)  # land the signal in the middle of the next chunk
        proc.send_signal(sig)
        proc.wait(timeout=10)
    finally:
        if proc.poll() is None:
            proc.kill()
        proc.stdout.close()
    return tmp_path / "bags" / "run", committed, written


def test_sigkill_leaves_a_bag_both_readers_open(tmp_path):
    from rosbags.highlevel import AnyReader

    path, committed, _ = _run_child(tmp_path, "kill", signal.SIGKILL, 300)
    # messages are written with data str(i) at i ms; what survives is every message of every
    # completed chunk: a prefix 0..n-1 with n at least what was committed before the kill
    with BagReader(path) as r:
        assert not r.complete
        ours = [(log, m.data) for _, log, m in r.messages()]
    n = len(ours)
    assert n >= committed
    assert ours == [(i * 1_000_000, str(i)) for i in range(n)]
    # rosbags needs metadata.yaml and a file that ends in a footer: the provisional tail
    assert yaml.safe_load((path / "metadata.yaml").read_text())["rosbag2_bagfile_information"]["version"] == 9
    with AnyReader([path]) as ar:
        theirs = [(log, ar.deserialize(raw, c.msgtype).data) for c, log, raw in ar.messages()]
    assert theirs == ours


def test_sigterm_closes_the_bag(tmp_path):
    path, committed, written = _run_child(tmp_path, "term", signal.SIGTERM, 200)
    with BagReader(path) as r:
        assert r.complete
        n = r.message_count
        data = [m.data for _, _, m in r.messages()]
    # the open chunk is written too: everything written before the signal, which may have
    # come after the last progress line (written) -- but never less than that line says
    assert n >= written >= committed
    assert data == [str(i) for i in range(n)]
    assert json.loads((path / "manifest.json").read_text())["complete"] is True


def test_file_cut_inside_a_chunk_reads_up_to_that_chunk(tmp_path):
    from std_msgs.msg import String

    with BagWriter(tmp_path, run_id="cut", chunk_span_s=0.01) as w:
        w.add_topic("/s", "std_msgs/msg/String")
        for i in range(100):
            w.write("/s", i * 1_000_000, String(data=str(i)))
    r = BagReader(w.path)
    third = sorted(r._chunks, key=lambda c: c.offset)[2]
    cut = tmp_path / "cut.mcap"
    # keep the first two chunks (and their indexes) and half of the third record
    cut.write_bytes(w.mcap_path.read_bytes()[:third.offset + 20])
    with BagReader(cut) as rc:
        assert rc.truncated and not rc.complete
        got = [int(m.data) for _, _, m in rc.messages()]
    # a chunk closes when it spans 10 ms: messages 0..10 and 11..21 make the first two
    assert got == list(range(22))
