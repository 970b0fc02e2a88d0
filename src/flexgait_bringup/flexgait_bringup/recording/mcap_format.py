"""MCAP record layout shared by the writer and the reader (https://mcap.dev/spec).

The records that are written rarely (header, schema, channel, metadata, summary) are built with
the ``mcap`` package's record classes; the three on the hot path (message, chunk, message index)
are packed here with ``struct`` because the generic builder costs several microseconds a call.
"""
from __future__ import annotations

import io
import struct

from mcap.data_stream import ReadDataStream, RecordBuilder
from mcap.opcode import Opcode

MAGIC = b"\x89MCAP0\r\n"
PROFILE = "ros2"

# opcode (uint8) + record length (uint64)
RECORD_PREFIX = struct.Struct("<BQ")
# message record: prefix, channel id (u16), sequence (u32), log time (u64), publish time (u64)
MESSAGE_HEAD = struct.Struct("<BQHIQQ")
MESSAGE_FIXED = 2 + 4 + 8 + 8
# chunk record up to (not including) the compression string: start, end, size, crc
CHUNK_HEAD = struct.Struct("<QQQI")
U32 = struct.Struct("<I")
U64 = struct.Struct("<Q")


def encode(record) -> bytes:
    """Serialize one ``mcap.records`` record."""
    builder = RecordBuilder()
    record.write(builder)
    return builder.end()


def decode(record_cls, payload: bytes):
    """Parse the payload (after opcode and length) of one record with its ``mcap.records`` class."""
    return record_cls.read(ReadDataStream(io.BytesIO(payload)))


def provisional_tail() -> bytes:
    """A DataEnd and a Footer without summary, then the closing magic.

    The writer keeps these 50 bytes at the end of the file while it records, so that a file
    whose writer was killed still ends like a complete MCAP file: readers that require the
    footer (rosbags) scan the data section, which then holds every chunk written so far.
    """
    from mcap.records import DataEnd, Footer

    return encode(DataEnd(0)) + encode(Footer(0, 0, 0)) + MAGIC


TAIL = provisional_tail()


def chunk_record(records: bytes, compressed: bytes, compression: str, start: int, end: int,
                 crc: int) -> list[bytes]:
    """The pieces of a Chunk record (joined or handed to ``pwritev`` as they are)."""
    comp = compression.encode()
    length = CHUNK_HEAD.size + 4 + len(comp) + 8 + len(compressed)
    head = (RECORD_PREFIX.pack(Opcode.CHUNK, length) + CHUNK_HEAD.pack(start, end, len(records), crc)
            + U32.pack(len(comp)) + comp + U64.pack(len(compressed)))
    return [head, compressed]


def message_index_record(channel_id: int, entries: bytes) -> bytes:
    """A MessageIndex record; ``entries`` are packed (log time u64, offset u64) pairs."""
    return (RECORD_PREFIX.pack(Opcode.MESSAGE_INDEX, 2 + 4 + len(entries))
            + struct.pack("<HI", channel_id, len(entries)) + entries)
