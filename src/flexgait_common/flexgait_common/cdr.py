"""Plain CDR (XCDR1, the encoding rmw_fastrtps uses for ROS 2 messages), with struct and numpy:
the project's one CDR module. No ROS import: the caller hands in what needs the message classes.

    CdrWriter, CdrReader    primitives in order (the reader takes either byte order)
    BatchCdr                the batched signal messages, written and read through numpy templates
    cdr_length              the exact length of any serialized message, walking its fields
    cdr_header_stamp_ns     the stamp of a message whose first field is a Header or a Time

Why BatchCdr: a node publishes about 330 batches a second per pathway; building an rclpy message,
converting it to C and serializing it costs about 90 us for an AfferentSignals batch, and the
reverse about 85 us in every subscriber (measured on the 2-core machine, bench/message_cost.py).
Its writers produce the message that ``rclpy.serialization.serialize_message`` produces
(test_cdr.py compares them), which the node publishes with ``Publisher.publish(bytes)``;
subscribers take them with ``raw=True``. Nothing changes on the wire: the ROS tools see the same
typed topics.

Why cdr_length: with rmw_fastrtps, ``serialize_message`` returns a buffer of the *estimated*
serialized size, which for messages with empty sequences is larger than the data and ends in
uninitialized memory (measured: an empty ``sensor_msgs/JointState`` gives 44 bytes, 36 of them
data; an empty ``AfferentSignals`` 140 bytes, 96 of them data). What a subscription receives is the
exact data. Strict readers (rosbags) reject the longer form, so the bag writer cuts serialized
messages to the length cdr_length computes.

Layout rules (OMG CDR, as Fast CDR implements them for ROS 2 Jazzy): after a 4-byte encapsulation
header (0x00 0x01 = little endian plain CDR), every primitive of size n is aligned to n relative to
the end of that header; a string is a uint32 length including the terminating NUL, then the bytes;
a sequence is a uint32 element count, then the elements (aligned to the element size only when
there is at least one); a fixed array is its elements; a nested message is its fields in order; a
message without fields is one byte.
"""
from __future__ import annotations

import functools
import re
import struct
from typing import NamedTuple

import numpy as np

ENCAPSULATION_LE = b"\x00\x01\x00\x00"


class CdrWriter:
    """Appends primitives to a little-endian CDR buffer."""

    __slots__ = ("buf",)

    def __init__(self):
        self.buf = bytearray(ENCAPSULATION_LE)

    def _align(self, n: int) -> None:
        pad = (-(len(self.buf) - 4)) % n
        if pad:
            self.buf += b"\x00" * pad

    def u32(self, v: int) -> None:
        self._align(4)
        self.buf += struct.pack("<I", v)

    def i32(self, v: int) -> None:
        self._align(4)
        self.buf += struct.pack("<i", v)

    def f64(self, v: float) -> None:
        self._align(8)
        self.buf += struct.pack("<d", v)

    def string(self, s: str) -> None:
        b = s.encode()
        self.u32(len(b) + 1)
        self.buf += b
        self.buf += b"\x00"

    def seq_f64(self, values: np.ndarray) -> None:
        a = np.ascontiguousarray(values, dtype="<f8").ravel()
        self.u32(a.size)
        if a.size:              # no alignment without an element (Fast CDR's reader and writer agree)
            self._align(8)
            self.buf += a.tobytes()

    def seq_u8(self, values: np.ndarray) -> None:
        a = np.ascontiguousarray(values, dtype=np.uint8).ravel()
        self.u32(a.size)
        self.buf += a.tobytes()

    def data(self) -> bytes:
        return bytes(self.buf)


class CdrReader:
    """Reads primitives in order from a CDR buffer of either byte order; every read checks that
    the buffer holds it, so a truncated or corrupt message raises ValueError naming ``what``."""

    __slots__ = ("data", "pos", "end", "little", "what")

    def __init__(self, data: bytes, what: str):
        if len(data) < 4 or data[0] != 0 or data[1] not in (0, 1):
            raise ValueError(f"{what}: not a plain CDR message (encapsulation {bytes(data[:4]).hex() or 'missing'}; "
                             "expected 0001 or 0000)")
        self.data = data
        self.pos = 4
        self.end = len(data)
        self.little = data[1] == 1
        self.what = what

    def _take(self, align: int, size: int) -> int:
        p = self.pos + (-(self.pos - 4)) % align
        if p + size > self.end:
            raise ValueError(f"{self.what}: message truncated ({self.end} bytes; a field at byte {p} needs {size})")
        self.pos = p + size
        return p

    def u32(self) -> int:
        return struct.unpack_from("<I" if self.little else ">I", self.data, self._take(4, 4))[0]

    def i32(self) -> int:
        return struct.unpack_from("<i" if self.little else ">i", self.data, self._take(4, 4))[0]

    def f64(self) -> float:
        return struct.unpack_from("<d" if self.little else ">d", self.data, self._take(8, 8))[0]

    def string(self) -> str:
        n = self.u32()
        p = self._take(1, n)
        if n == 0 or self.data[p + n - 1] != 0:
            raise ValueError(f"{self.what}: malformed string at byte {p}")
        return bytes(self.data[p:p + n - 1]).decode()

    def seq_f64(self, expected: int | None = None, field: str = "") -> np.ndarray:
        n = self.u32()
        if expected is not None and n != expected:
            raise ValueError(f"{self.what}: {field} has {n} values, expected {expected}")
        if n == 0:
            return np.empty(0)
        p = self._take(8, 8 * n)
        return np.frombuffer(self.data, dtype="<f8" if self.little else ">f8", count=n, offset=p)

    def seq_u8(self, expected: int | None = None, field: str = "") -> np.ndarray:
        n = self.u32()
        if expected is not None and n != expected:
            raise ValueError(f"{self.what}: {field} has {n} values, expected {expected}")
        p = self._take(1, n)
        return np.frombuffer(self.data, dtype=np.uint8, count=n, offset=p)


class _Template(NamedTuple):
    """One batch size's message: zeroed bytes with every constant in place, and where each value goes."""
    buf: np.ndarray          # uint8, padded to whole float64 words after the 4-byte encapsulation
    length: int              # bytes of the message
    head_end: int            # end of n_samples
    words: np.ndarray        # byte positions of the sequences' length words
    f_pos: np.ndarray        # float64 word index (counted from byte 4) of each float value
    f_src: np.ndarray        # its index in the flattened samples
    u_pos: np.ndarray        # byte position of each uint8 value
    u_src: np.ndarray        # its index in the flattened samples
    u_round: np.ndarray      # rounded (True) or thresholded at 0.5 (False)
    head: bytes              # bytes 12 .. head_end (after the stamp), to recognise our shape
    word_bytes: bytes        # the length words' bytes


class BatchCdr:
    """CDR of one batched signal message type (header, layout_id, sample_period_s, n_samples,
    then one sequence per field holding ``n_samples x width`` values, sample-major), written and
    read through a per-batch-size template, so that a batch costs a few numpy gathers.

    ``fields``: (name, kind, columns) in message order; ``columns`` index a sample row of width
    ``sample_size``; kind ``"f8"`` (float64[]), ``"bool"`` (uint8[], x > 0.5) or ``"round"``
    (uint8[], rounded). Bytes are those of ``serialize_message`` of the equivalent message, with
    the alignment padding zeroed (rclpy leaves whatever was in memory there).
    """

    def __init__(self, what: str, layout, tick_s: float, tns: int, fields, sample_size: int):
        self.what, self.layout, self.tick_s, self.tns = what, layout, tick_s, tns
        self.fields = [(name, kind, np.asarray(cols, dtype=np.intp)) for name, kind, cols in fields]
        self.size = sample_size
        self._templates: dict[int, _Template] = {}
        self._by_length: dict[int, int] = {}      # message length -> n_samples of our own shape

    def _template(self, n: int) -> _Template:
        t = self._templates.get(n)
        if t is not None:
            return t
        w = CdrWriter()
        w.i32(0)
        w.u32(0)
        w.string("")
        w.string(self.layout.layout_id)
        w.f64(self.tick_s)
        w.u32(n)
        head_end = len(w.buf)
        rows = np.arange(n, dtype=np.intp)[:, None] * self.size
        f_pos, f_src, u_pos, u_src, u_round, len_words = [], [], [], [], [], []
        for name, kind, cols in self.fields:
            src = (rows + cols[None, :]).ravel()
            len_words.append(len(w.buf) + (-(len(w.buf) - 4)) % 4)
            if kind == "f8":
                w.seq_f64(np.zeros(src.size))
                start = (len(w.buf) - 4) // 8 - src.size     # float64 index counted from byte 4
                f_pos.append(np.arange(start, start + src.size))
                f_src.append(src)
            else:
                w.seq_u8(np.zeros(src.size))
                u_pos.append(np.arange(len(w.buf) - src.size, len(w.buf)))
                u_src.append(src)
                u_round.append(np.full(src.size, kind == "round"))
        length = len(w.buf)
        buf = np.zeros(4 + 8 * (-(-(length - 4) // 8)), dtype=np.uint8)
        buf[:length] = np.frombuffer(bytes(w.buf), dtype=np.uint8)
        words = np.concatenate([np.arange(p, p + 4) for p in len_words])
        cat = lambda parts, dt: np.concatenate(parts).astype(dt) if parts else np.empty(0, dt)  # noqa: E731
        t = _Template(buf, length, head_end, words, cat(f_pos, np.intp), cat(f_src, np.intp), cat(u_pos, np.intp),
                      cat(u_src, np.intp), cat(u_round, bool), buf[12:head_end].tobytes(), buf[words].tobytes())
        self._templates[n] = t
        self._by_length[length] = n
        return t

    def encode(self, first_tick: int, samples: np.ndarray) -> bytes:
        samples = np.atleast_2d(samples)
        n = samples.shape[0]
        t = self._template(n)
        out = t.buf.copy()
        flat = np.ascontiguousarray(samples, dtype=np.float64).ravel()
        out[4:].view("<f8")[t.f_pos] = flat[t.f_src]
        if t.u_pos.size:
            u = flat[t.u_src]
            out[t.u_pos] = np.where(t.u_round, np.rint(u), u > 0.5)
        ns = first_tick * self.tns
        struct.pack_into("<iI", out, 4, ns // 1_000_000_000, ns % 1_000_000_000)
        return out[:t.length].tobytes()

    def decode(self, data: bytes) -> tuple[int, np.ndarray]:
        """(first tick, samples [n, sample_size]); channels that no field carries are NaN.
        Raises ValueError naming what is wrong for a truncated, foreign or corrupt message."""
        return self._decode(data, retry=True)

    def _decode(self, data: bytes, retry: bool) -> tuple[int, np.ndarray]:
        n = self._by_length.get(len(data))
        if n is not None and data[:2] == b"\x00\x01":
            # our own shape (the same strings, count and sequence lengths as the template's; the
            # padding too, so rclpy's bytes, whose padding is garbage, take the reader below)
            t = self._templates[n]
            raw = np.frombuffer(data, dtype=np.uint8)
            if data[12:t.head_end] == t.head and raw[t.words].tobytes() == t.word_bytes:
                sec, nsec = struct.unpack_from("<iI", data, 4)
                k, rem = divmod(sec * 1_000_000_000 + nsec, self.tns)
                if not rem:
                    out = np.full(n * self.size, np.nan)
                    out[t.f_src] = np.frombuffer(data, dtype="<f8", count=(t.length - 4) // 8, offset=4)[t.f_pos]
                    out[t.u_src] = raw[t.u_pos]
                    return int(k), out.reshape(n, self.size)
        r = CdrReader(data, self.what)
        sec, nsec = r.i32(), r.u32()
        r.string()
        self.layout.check(r.string(), self.what)
        r.f64()
        n = r.u32()
        k, rem = divmod(sec * 1_000_000_000 + nsec, self.tns)
        if rem:
            raise ValueError(f"{self.what}: stamp is not a whole number of {self.tns} ns ticks")
        if n > 100_000:
            raise ValueError(f"{self.what}: n_samples {n} is implausible (corrupt message?)")
        if retry and n not in self._templates:
            # a receiver that never encoded this batch size: make its template, then read the
            # message the fast way if it has our shape (every later one of this size will)
            self._template(n)
            return self._decode(data, retry=False)
        # another shape than ours (a frame_id, big endian, ...): read field by field
        out = np.full(n * self.size, np.nan)
        rows = np.arange(n, dtype=np.intp)[:, None] * self.size
        for name, kind, cols in self.fields:
            src = (rows + cols[None, :]).ravel()
            out[src] = (r.seq_f64 if kind == "f8" else r.seq_u8)(src.size, name)
        return int(k), out.reshape(n, self.size)


def cdr_header_stamp_ns(data: bytes) -> int:
    """The stamp at the start of a CDR message whose first field is a Header or a Time:
    4 bytes of encapsulation, then int32 sec, uint32 nanosec (little endian in Fast DDS)."""
    little = data[1] == 1
    sec, nsec = struct.unpack_from("<iI" if little else ">iI", data, 4)
    return sec * 1_000_000_000 + nsec


# ----------------------------------------------------------------------------- message length
_SIZES = {
    "boolean": 1, "octet": 1, "char": 1, "int8": 1, "uint8": 1, "byte": 1,
    "int16": 2, "uint16": 2, "int32": 4, "uint32": 4, "float": 4,
    "int64": 8, "uint64": 8, "double": 8,
}
_U32 = struct.Struct("<I")
_SEQ_RE = re.compile(r"^sequence<(.+?)(?:,\s*\d+)?>$")
_ARRAY_RE = re.compile(r"^(.+)\[(\d+)\]$")


class UnsupportedType(ValueError):
    """A field type the length walker does not know (the data is then kept as serialized)."""


def _align(pos: int, n: int) -> int:
    return pos + (-pos % n)


def _element(type_str: str, message_class):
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
        return _struct(type_str, message_class)
    raise UnsupportedType(f"CDR field type {type_str!r} is not supported")


def _field(type_str: str, message_class):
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
        elem = _element(inner, message_class)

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
        elem = _element(inner, message_class)

        def skip_array(buf, pos):
            for _ in range(count):
                pos = elem(buf, pos)
            return pos
        return skip_array
    return _element(type_str, message_class)


@functools.lru_cache(maxsize=None)
def _struct(type_name: str, message_class):
    cls = message_class(type_name)
    steps = [_field(t, message_class) for t in cls.get_fields_and_field_types().values()]
    if not steps:
        return lambda buf, pos: pos + 1  # rosidl's structure_needs_at_least_one_member

    def skip_struct(buf, pos):
        for step in steps:
            pos = step(buf, pos)
        return pos
    return skip_struct


def cdr_length(data: bytes, type_name: str, message_class) -> int:
    """Bytes of ``data`` (CDR with its 4-byte header) that the message of ``type_name`` occupies.

    ``message_class(type_name)`` gives the generated Python class of a message type, for the
    field types of the message and of every message nested in it (the recorder passes
    flexgait_bringup.recording.definitions.message_class). Raises UnsupportedType for field types
    it does not know and ValueError when ``data`` is shorter than the message it should hold.
    """
    skip = _struct(type_name, message_class)
    try:
        end = 4 + skip(memoryview(data)[4:], 0)
    except struct.error:
        raise ValueError(f"CDR data of {type_name} ends early ({len(data)} bytes)") from None
    if end > len(data):
        raise ValueError(f"CDR data of {type_name} ends early ({len(data)} bytes, needs {end})")
    return end
