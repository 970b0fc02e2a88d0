"""The exact length of a CDR-serialized ROS 2 message.

Why: with rmw_fastrtps, ``rclpy.serialization.serialize_message`` returns a buffer of the
*estimated* serialized size, which for messages with empty sequences is larger than the data
and ends in uninitialized memory (measured: an empty ``sensor_msgs/JointState`` gives 44 bytes,
36 of them data; an empty ``AfferentSignals`` 140 bytes, 96 of them data). What a subscription
receives is the exact data. Strict readers (rosbags) reject the longer form, so the writer cuts
serialized messages to the length this module computes by walking the CDR stream.

CDR rules (XCDR1, as ROS 2 Jazzy and Fast DDS use them; alignment counted from the byte after
the 4-byte encapsulation header): a primitive of size n is aligned to n; a string is a uint32
length (including the NUL) and its bytes; a sequence is a uint32 count and its elements, the
elements aligned only when there is at least one; a fixed array is its elements; a nested
message is its fields in order; a message without fields is one byte.
"""
from __future__ import annotations

import functools
import re
import struct

from . import definitions

_SIZES = {
    "boolean": 1, "octet": 1, "char": 1, "int8": 1, "uint8": 1, "byte": 1,
    "int16": 2, "uint16": 2, "int32": 4, "uint32": 4, "float": 4,
    "int64": 8, "uint64": 8, "double": 8,
}
_U32 = struct.Struct("<I")
_SEQ_RE = re.compile(r"^sequence<(.+?)(?:,\s*\d+)?>$")
_ARRAY_RE = re.compile(r"^(.+)\[(\d+)\]$")


class UnsupportedType(ValueError):
    """A field type this walker does not know (the data is then kept as serialized)."""


def _align(pos: int, n: int) -> int:
    return pos + (-pos % n)


def _element(type_str: str):
    """A function (buf, pos) -> pos that skips one value of ``type_str``."""
    if type_str in _SIZES:
        n = _SIZES[type_str]
        return lambda buf, pos: _align(pos, n) + n
    if type_str == "string" or type_str.startswith("string<"):  # rclpy spells bounded ones string<N>
        def skip_string(buf, pos):
            pos = _align(pos, 4)
            return pos + 4 + _U32.unpack_from(buf, pos)[0]
        return skip_string
    if "/" in type_str:
        return _struct(definitions.normalize_type(type_str))
    raise UnsupportedType(f"CDR field type {type_str!r} is not supported")


def _field(type_str: str):
    m = _SEQ_RE.match(type_str)
    if m:
        inner = m.group(1)
        if inner in _SIZES:
            n = _SIZES[inner]

            def skip_seq(buf, pos):
                pos = _align(pos, 4)
                count = _U32.unpack_from(buf, pos)[0]
                pos += 4
                return _align(pos, n) + count * n if count else pos
            return skip_seq
        elem = _element(inner)

        def skip_seq_of(buf, pos):
            pos = _align(pos, 4)
            count = _U32.unpack_from(buf, pos)[0]
            pos += 4
            for _ in range(count):
                pos = elem(buf, pos)
            return pos
        return skip_seq_of
    m = _ARRAY_RE.match(type_str)
    if m:
        inner, count = m.group(1), int(m.group(2))
        if inner in _SIZES:
            n = _SIZES[inner]
            return lambda buf, pos: _align(pos, n) + count * n
        elem = _element(inner)

        def skip_array(buf, pos):
            for _ in range(count):
                pos = elem(buf, pos)
            return pos
        return skip_array
    return _element(type_str)


@functools.lru_cache(maxsize=None)
def _struct(type_name: str):
    cls = definitions.message_class(type_name)
    steps = [_field(t) for t in cls.get_fields_and_field_types().values()]
    if not steps:
        return lambda buf, pos: pos + 1  # rosidl's structure_needs_at_least_one_member

    def skip_struct(buf, pos):
        for step in steps:
            pos = step(buf, pos)
        return pos
    return skip_struct


def cdr_length(data: bytes, type_name: str) -> int:
    """Bytes of ``data`` (CDR with its 4-byte header) that the message of ``type_name`` occupies.

    Raises UnsupportedType for field types it does not know and ValueError when ``data`` is
    shorter than the message it should hold.
    """
    skip = _struct(definitions.normalize_type(type_name))
    try:
        end = 4 + skip(memoryview(data)[4:], 0)
    except struct.error:
        raise ValueError(f"CDR data of {type_name} ends early ({len(data)} bytes)") from None
    if end > len(data):
        raise ValueError(f"CDR data of {type_name} ends early ({len(data)} bytes, needs {end})")
    return end
