"""The numpy CDR codecs of the signal batches (flexgait_common.cdr) against rclpy's own serializer.

rclpy's serializer is the independent reference here: the nodes publish our bytes, so a ROS tool
(ros2 topic echo, rosbag2, the recorder) must read them as the message that ``to_msg`` builds, and
our decoder must read rclpy's bytes as ``from_msg`` does. Byte equality is not the criterion:
rclpy leaves the alignment padding uninitialised (whatever was in memory), ours is zero.
"""
import numpy as np
import pytest
from rclpy.serialization import deserialize_message, serialize_message

from flexgait_common.cdr import CdrReader, CdrWriter
from flexgait_common.layout import Layout
from flexgait_common.ros.ros_io import AfferentCodec, DescendingCodec, StimulationCodec
from flexgait_common.signals import AfferentLayout, DescendingLayout
from flexgait_sim.params import load_model


@pytest.fixture(scope="module")
def codecs():
    layout = Layout.from_params(load_model("human_3d"))
    al, dl = AfferentLayout(layout), DescendingLayout(layout)
    return {"afferent": (AfferentCodec(al, 0.001), al.size),
            "efferent": (StimulationCodec(layout, 0.001), layout.n_muscles),
            "descending": (DescendingCodec(dl, 0.001), dl.size)}


def _batch(codec, size, n, rng):
    x = rng.normal(size=(n, size))
    if hasattr(codec, "al"):
        x[:, codec.al.contact] = rng.integers(0, 2, (n, 2))
        x[0, codec.al.fields["cop"]] = np.nan          # the centre of pressure while airborne
    if hasattr(codec, "dl"):
        x[:, codec.dl.phase] = rng.integers(0, 3, (n, 2))
    return x


@pytest.mark.parametrize("name", ["afferent", "efferent", "descending"])
@pytest.mark.parametrize("n", [1, 3, 50])
def test_our_bytes_are_the_message_and_rclpys_bytes_read_back(codecs, name, n):
    codec, size = codecs[name]
    rng = np.random.default_rng(n)
    x = _batch(codec, size, n, rng)
    k0 = 1_234_567 + n                              # > 1 s, so that sec and nanosec both matter
    ours, theirs = codec.encode(k0, x), serialize_message(codec.to_msg(k0, x))
    assert len(ours) == len(theirs)
    msg = deserialize_message(ours, codec.msg_type)
    ref = codec.to_msg(k0, x)
    # NaN != NaN, so compare the bytes of every field rather than the messages
    for field in ref.get_fields_and_field_types():
        a, b = getattr(msg, field), getattr(ref, field)
        if field == "header":
            assert (a.stamp.sec, a.stamp.nanosec, a.frame_id) == (b.stamp.sec, b.stamp.nanosec, b.frame_id)
        else:
            assert np.asarray(a).tobytes() == np.asarray(b).tobytes(), field
    k_ref, x_ref = codec.from_msg(deserialize_message(theirs, codec.msg_type))
    for data in (ours, theirs):
        k, y = codec.decode(data)
        assert k == k_ref == k0
        np.testing.assert_array_equal(y, x_ref)


def test_a_receiver_reads_our_shape_through_the_template(codecs):
    # a receiver has never encoded (so never built a template for) the batch size it receives:
    # the first message makes the template, and messages of our shape then take the template path
    # (the field-by-field reader is not called), with the same samples
    from flexgait_common.cdr import CdrReader as Reader

    codec, size = codecs["afferent"]
    fresh = type(codec)(codec.al, 0.001)
    x = _batch(codec, size, 4, np.random.default_rng(3))
    data = codec.encode(9, x)
    calls = []
    orig = Reader.seq_f64
    Reader.seq_f64 = lambda self, *a, **k: calls.append(1) or orig(self, *a, **k)
    try:
        for _ in range(2):
            k, y = fresh.decode(data)
            assert k == 9
            np.testing.assert_array_equal(y, codec.decode(data)[1])
    finally:
        Reader.seq_f64 = orig
    assert calls == []


def test_a_foreign_shape_is_read_field_by_field(codecs):
    # a sender that sets frame_id (e.g. a hand-made message) shifts every offset: the template
    # does not apply and the generic reader must give the same samples
    codec, size = codecs["efferent"]
    x = _batch(codec, size, 2, np.random.default_rng(0))
    m = codec.to_msg(5, x)
    m.header.frame_id = "world"
    k, y = codec.decode(serialize_message(m))
    assert k == 5
    np.testing.assert_array_equal(y, x)


@pytest.mark.parametrize("cut", [3, 20, 100, -1])
def test_truncated_messages_raise_a_clear_error(codecs, cut):
    codec, size = codecs["afferent"]
    data = codec.encode(0, _batch(codec, size, 3, np.random.default_rng(1)))
    with pytest.raises(ValueError, match="AfferentSignals"):
        codec.decode(data[:cut])


def test_a_message_of_another_layout_is_refused(codecs):
    codec, size = codecs["descending"]
    m = codec.to_msg(0, _batch(codec, size, 1, np.random.default_rng(2)))
    m.layout_id = "fg1-0000000000"
    with pytest.raises(ValueError, match="layout"):
        codec.decode(serialize_message(m))


def test_writer_and_reader_follow_the_cdr_alignment():
    # the worked layout (offsets after the 4-byte encapsulation): int32 at 0, string "ab" (length
    # word 3 at 4, bytes 8..10), float64 aligned up to 16..24, an empty float64 sequence (count at
    # 24..28, no alignment since no element follows), a uint8 sequence (count 28..32, 2 bytes)
    w = CdrWriter()
    w.i32(-7)
    w.string("ab")
    w.f64(2.5)
    w.seq_f64(np.empty(0))
    w.seq_u8(np.array([1, 2]))
    data = w.data()
    assert data[:4] == b"\x00\x01\x00\x00"
    assert len(data) == 4 + 34
    r = CdrReader(data, "worked")
    assert (r.i32(), r.string(), r.f64(), r.seq_f64().size, list(r.seq_u8())) == (-7, "ab", 2.5, 0, [1, 2])


def test_empty_and_odd_sequences_match_rclpy():
    # empty float64 sequences and a 2-character string, read by Fast CDR's own deserializer. (rclpy's
    # buffer is its size estimate, which assumes alignment after an empty sequence: 8 bytes longer
    # here, the tail unused; the fields end where ours end.)
    from flexgait_msgs.msg import DescendingCommand

    m = DescendingCommand(layout_id="ab", stance_hip_reference_rad=[1.0])
    theirs = serialize_message(m)
    w = CdrWriter()
    w.i32(0)
    w.u32(0)
    w.string("")
    w.string("ab")
    w.f64(0.0)
    w.u32(0)
    for values in (np.empty(0), np.empty(0), np.array([1.0])):
        w.seq_f64(values)
    w.seq_u8(np.empty(0))
    assert len(w.data()) == len(theirs) - 8
    assert deserialize_message(w.data(), DescendingCommand) == m
