"""BagReader: read a flexgait (or any rosbag2-style MCAP) bag, complete or cut off by a kill.

A finalized file is read through its summary (schemas, channels, statistics, chunk indexes).
A file without summary -- a run that was killed, or one still being written -- is scanned record
by record from the start; the scan stops cleanly at the provisional DataEnd the writer keeps at
the end, or at the first record that the file ends inside of. Messages come out in log-time
order (chunks are merged by their time ranges).
"""
from __future__ import annotations

import bisect
import json
import os
import struct
import zlib
from pathlib import Path
from typing import Iterator, NamedTuple

from mcap.opcode import Opcode
from mcap.records import Channel, ChunkIndex, Footer, Metadata, MetadataIndex, Schema, Statistics

from ..closing import ClosedOnExit
from . import definitions, rosbag2_meta
from .mcap_format import CHUNK_HEAD, MAGIC, RECORD_PREFIX, decode
from .writer import MANIFEST_RECORD, BagError

_MSG_FIELDS = struct.Struct("<HIQQ")
_FOOTER_LEN = 9 + 20  # opcode + length + summary_start, summary_offset_start, crc
_MAX_TIME_NS = 2 ** 63 - 1


class TopicInfo(NamedTuple):
    """One recorded topic."""

    type: str            # pkg/msg/Type
    count: int           # messages in the file
    latched: bool        # offered as transient-local (re-offered to late joiners on play)
    qos: list            # offered QoS profiles (rosbag2 v9 dicts)
    type_hash: str       # RIHS01 hash recorded with the channel ('' when absent)


class _Chunk:
    __slots__ = ("offset", "start", "end", "compression", "data_offset", "size", "raw_size",
                 "counts", "loose")

    def __init__(self, offset, start, end, compression, data_offset, size, raw_size, loose=None):
        self.offset, self.start, self.end = offset, start, end
        self.compression, self.data_offset, self.size = compression, data_offset, size
        self.raw_size = raw_size
        self.counts: dict[int, int] | None = None   # channel id -> messages, when known
        self.loose = loose                           # (channel id, log time, data) of an unchunked message


def _decompress(compression: str, data: bytes, size: int) -> bytes:
    if compression == "":
        return data
    if compression == "zstd":
        import zstandard
        return zstandard.ZstdDecompressor().decompress(data, max_output_size=size)
    if compression == "lz4":
        import lz4.frame
        return lz4.frame.decompress(data)
    raise ValueError(f"chunk compression {compression!r} is not supported (zstd, lz4 or none)")


class BagReader(ClosedOnExit):
    """Open a bag directory (``metadata.yaml`` + one ``.mcap``) or a single ``.mcap`` file."""

    def __init__(self, path):
        self.path = Path(path)
        self.problems: list[str] = []      # what was odd but readable (shown by `flexgait bag info`)
        self.metadata: dict | None = None  # metadata.yaml's rosbag2_bagfile_information
        self.mcap_path = self._locate()
        self._schemas: dict[int, Schema] = {}
        self._channels: dict[int, Channel] = {}
        self._chunks: list[_Chunk] = []
        self._meta_records: dict[str, dict] = {}
        self._stats: Statistics | None = None
        self.complete = False   # the file has its summary (the writer was closed)
        self.truncated = False  # the file ends inside a record (the writer was killed mid-write)
        try:
            self._file = open(self.mcap_path, "rb")
        except OSError as exc:
            raise BagError(f"{self.mcap_path}: cannot open: {exc.strerror}") from None
        try:
            self._fd = self._file.fileno()
            self._size = os.fstat(self._fd).st_size
            self._open()
        except BaseException:
            self._file.close()
            raise
        self._manifest = self._load_manifest()

    # ------------------------------------------------------------------ public API
    def topics(self) -> dict[str, TopicInfo]:
        """Recorded topics: name -> TopicInfo(type, count, latched, qos, type_hash)."""
        counts = self._channel_counts()
        out: dict[str, TopicInfo] = {}
        for cid, ch in sorted(self._channels.items()):
            schema = self._schemas.get(ch.schema_id)
            qos = rosbag2_meta.parse_qos(ch.metadata.get("offered_qos_profiles", ""))
            prev = out.get(ch.topic)
            n = counts.get(cid, 0) + (prev.count if prev else 0)
            out[ch.topic] = TopicInfo(schema.name if schema else "", n, rosbag2_meta.is_latched(qos), qos,
                                      ch.metadata.get("topic_type_hash", ""))
        return out

    @property
    def message_count(self) -> int:
        """Messages in the file."""
        return sum(self._channel_counts().values())

    @property
    def start_ns(self) -> int:
        """Log time of the first message [ns] (0 for an empty bag)."""
        return self._time_range()[0]

    @property
    def end_ns(self) -> int:
        """Log time of the last message [ns] (0 for an empty bag)."""
        return self._time_range()[1]

    @property
    def duration_s(self) -> float:
        """Last minus first log time [s]."""
        start, end = self._time_range()
        return (end - start) / 1e9

    @property
    def manifest(self) -> dict:
        """The run manifest (manifest.json of the directory, else the copy inside the MCAP)."""
        return dict(self._manifest)

    @property
    def size_bytes(self) -> int:
        """Size of the MCAP file [B]."""
        return self._size

    @property
    def rosbag2_metadata(self) -> dict:
        """The ``rosbag2`` metadata record of the MCAP (empty when the writer did not close)."""
        return dict(self._meta_records.get("rosbag2", {}))

    def raw_messages(self, topics=None, start_ns=None, end_ns=None) -> Iterator[tuple[str, int, bytes, str]]:
        """(topic, log_time_ns, CDR bytes, type name) in log-time order; both time bounds inclusive."""
        cids = self._select(topics)
        lo = -1 if start_ns is None else int(start_ns)
        hi = _MAX_TIME_NS if end_ns is None else int(end_ns)
        chunks = sorted((c for c in self._chunks
                         if c.end >= lo and c.start <= hi
                         and (c.counts is None or any(cid in cids for cid in c.counts))),
                        key=lambda c: (c.start, c.offset))
        # Chunks are visited by start time. Items earlier than the next chunk's start cannot be
        # preceded by anything not yet read, so they are emitted; the rest (the overlap of
        # neighbouring chunks) waits and is merged with the next chunk by a linear Timsort.
        names: dict[int, tuple[str, str]] = {}
        pending: list = []
        seq = 0
        for c in chunks:
            cut = bisect.bisect_left(pending, (c.start,))
            for log, _, cid, data in pending[:cut]:
                topic, tname = names.get(cid) or names.setdefault(cid, self._names(cid))
                yield topic, log, data, tname
            del pending[:cut]
            items = []
            for cid, log, data in self._chunk_messages(c):
                if cid in cids and lo <= log <= hi:
                    items.append((log, seq, cid, data))
                    seq += 1
            pending += items
            pending.sort()
        for log, _, cid, data in pending:
            topic, tname = names.get(cid) or names.setdefault(cid, self._names(cid))
            yield topic, log, data, tname

    def messages(self, topics=None, start_ns=None, end_ns=None) -> Iterator[tuple[str, int, object]]:
        """(topic, log_time_ns, deserialized ROS message) in log-time order."""
        from rclpy.serialization import deserialize_message

        classes: dict[str, type] = {}
        for topic, log, data, tname in self.raw_messages(topics, start_ns, end_ns):
            cls = classes.get(tname)
            if cls is None:
                try:
                    cls = classes[tname] = definitions.message_class(tname)
                except definitions.InterfaceError as exc:
                    raise BagError(f"{self.mcap_path}: cannot deserialize {topic}: {exc} "
                                   "(raw_messages() still gives the CDR bytes)") from None
            try:
                yield topic, log, deserialize_message(data, cls)
            except Exception as exc:  # noqa: BLE001 - rclpy raises plain exceptions for bad CDR
                info = self.topics().get(topic)
                changed = info is not None and definitions.changed_since_recording(tname, info.type_hash)
                why = (f" (the bag recorded {tname} with another definition than the installed one: the "
                       "type changed since the recording; raw_messages() gives the bytes, the bag's ros2msg "
                       "schema their layout)" if changed else "")
                raise BagError(f"{self.mcap_path}: message on {topic} at log time {log} ns does not "
                               f"deserialize as {tname}: {exc}{why}") from None

    def close(self) -> None:
        """Close the file (also done by the ``with`` block)."""
        self._file.close()

    # ------------------------------------------------------------------ locating and opening
    def _locate(self) -> Path:
        p = self.path
        if not p.exists():
            raise BagError(f"{p}: no such file or directory; expected a bag directory (metadata.yaml "
                           "and a .mcap file) or a .mcap file")
        if p.is_file():
            return p
        meta = p / "metadata.yaml"
        if meta.is_file():
            try:
                self.metadata = rosbag2_meta.read_metadata_yaml(meta)
            except ValueError as exc:
                self.problems.append(f"{exc}; reading the MCAP file alone")
        names = []
        if self.metadata:
            names = [n for n in self.metadata.get("relative_file_paths") or [] if (p / Path(n).name).is_file()]
            if self.metadata.get("storage_identifier") not in (None, "mcap"):
                raise BagError(f"{p}: storage {self.metadata.get('storage_identifier')!r} is not supported; "
                               "flexgait reads MCAP bags only")
        if not names:
            names = sorted(f.name for f in p.glob("*.mcap"))
        if not names:
            raise BagError(f"{p}: no .mcap file in this directory; expected <run-id>_0.mcap "
                           "next to metadata.yaml")
        if len(names) > 1:
            raise BagError(f"{p}: holds {len(names)} MCAP files ({', '.join(names)}); flexgait reads "
                           "bags of one file; open each file on its own")
        return p / Path(names[0]).name

    def _read(self, offset: int, n: int) -> bytes:
        return os.pread(self._fd, n, offset)

    def _corrupt(self, what: str) -> BagError:
        return BagError(f"{self.mcap_path}: {what}; the file is corrupt or not an MCAP bag")

    def _open(self) -> None:
        if self._size < len(MAGIC) + 9:
            raise self._corrupt(f"only {self._size} bytes, too short for an MCAP file")
        head = self._read(0, len(MAGIC) + 9)
        if head[:len(MAGIC)] != MAGIC:
            raise self._corrupt(f"does not start with the MCAP magic (starts with {head[:8]!r})")
        op, length = RECORD_PREFIX.unpack_from(head, len(MAGIC))
        if op != Opcode.HEADER or len(MAGIC) + 9 + length > self._size:
            raise self._corrupt("the first record is not a complete MCAP Header")
        from mcap.records import Header
        header = decode(Header, self._read(len(MAGIC) + 9, length))
        if header.profile != "ros2":
            raise BagError(f"{self.mcap_path}: MCAP profile is {header.profile!r}; flexgait reads "
                           "ros2-profile bags (CDR messages)")
        self.library = header.library
        data_start = len(MAGIC) + 9 + length
        if not self._read_summary(data_start):
            self._scan(data_start)

    def _read_summary(self, data_start: int) -> bool:
        """Read the summary section; False when there is none or it is unusable."""
        end = self._size - len(MAGIC)
        if end - _FOOTER_LEN < data_start or self._read(end, len(MAGIC)) != MAGIC:
            return False
        raw = self._read(end - _FOOTER_LEN, _FOOTER_LEN)
        op, length = RECORD_PREFIX.unpack_from(raw)
        if op != Opcode.FOOTER or length != 20:
            return False
        footer = decode(Footer, raw[9:])
        if footer.summary_start == 0:
            return False  # the provisional footer of a writer that has not closed
        if not data_start <= footer.summary_start <= end - _FOOTER_LEN:
            self.problems.append("the footer points outside the file; scanned the data instead")
            return False
        summary = self._read(footer.summary_start, end - _FOOTER_LEN - footer.summary_start)
        if footer.summary_crc and zlib.crc32(raw[:-4], zlib.crc32(summary)) != footer.summary_crc:
            self.problems.append("the summary CRC does not match; scanned the data instead")
            return False
        schemas, channels, chunks, meta_index, stats = {}, {}, [], [], None
        pos = 0
        try:
            while pos + 9 <= len(summary):
                op, length = RECORD_PREFIX.unpack_from(summary, pos)
                body = summary[pos + 9:pos + 9 + length]
                if len(body) != length:
                    raise ValueError("record runs past the summary")
                if op == Opcode.SCHEMA:
                    s = decode(Schema, body)
                    schemas[s.id] = s
                elif op == Opcode.CHANNEL:
                    c = decode(Channel, body)
                    channels[c.id] = c
                elif op == Opcode.STATISTICS:
                    stats = decode(Statistics, body)
                elif op == Opcode.CHUNK_INDEX:
                    chunks.append(decode(ChunkIndex, body))
                elif op == Opcode.METADATA_INDEX:
                    meta_index.append(decode(MetadataIndex, body))
                pos += 9 + length
        except Exception as exc:  # noqa: BLE001 - any parse failure means: do not trust it
            self.problems.append(f"the summary does not parse ({exc}); scanned the data instead")
            return False
        if stats is None or (stats.message_count and not chunks):
            return False  # no statistics, or unchunked messages: only a scan finds everything
        self._schemas, self._channels, self._stats = schemas, channels, stats
        for ci in chunks:
            data_offset = ci.chunk_start_offset + 9 + CHUNK_HEAD.size + 4 + len(ci.compression.encode()) + 8
            c = _Chunk(ci.chunk_start_offset, ci.message_start_time, ci.message_end_time, ci.compression,
                       data_offset, ci.compressed_size, ci.uncompressed_size)
            c.counts = {cid: 1 for cid in ci.message_index_offsets} if ci.message_index_offsets else None
            self._chunks.append(c)
        for mi in meta_index:
            raw = self._read(mi.offset, mi.length)
            if len(raw) == mi.length and raw[0] == Opcode.METADATA:
                m = decode(Metadata, raw[9:])
                self._meta_records[m.name] = m.metadata
        self.complete = True
        return True

    def _chunk_from_record(self, offset: int) -> _Chunk:
        head = self._read(offset, 9 + CHUNK_HEAD.size + 4)
        if len(head) < 9 + CHUNK_HEAD.size + 4 or head[0] != Opcode.CHUNK:
            raise self._corrupt(f"no chunk record at byte {offset}")
        _, length = RECORD_PREFIX.unpack_from(head)
        start, end, raw_size, _ = CHUNK_HEAD.unpack_from(head, 9)
        (clen,) = struct.unpack_from("<I", head, 9 + CHUNK_HEAD.size)
        p = offset + 9 + CHUNK_HEAD.size + 4
        tail = self._read(p, clen + 8)
        if len(tail) < clen + 8:
            raise self._corrupt(f"chunk at byte {offset} is cut off")
        compression = tail[:clen].decode("utf-8", "replace")
        (size,) = struct.unpack_from("<Q", tail, clen)
        data_offset = p + clen + 8
        if data_offset + size > offset + 9 + length:
            raise self._corrupt(f"chunk at byte {offset} claims more data than its record holds")
        return _Chunk(offset, start, end, compression, data_offset, size, raw_size)

    def _scan(self, pos: int) -> None:
        """Index the data section record by record (files without a usable summary)."""
        last_chunk: _Chunk | None = None
        while True:
            if pos + 9 > self._size:
                self.truncated = pos < self._size
                break
            op, length = RECORD_PREFIX.unpack(self._read(pos, 9))
            end = pos + 9 + length
            if end > self._size:
                self.truncated = True
                break
            if op in (Opcode.DATA_END, Opcode.FOOTER):
                break
            if op == Opcode.CHUNK:
                last_chunk = self._chunk_from_record(pos)
                last_chunk.counts = {}
                self._chunks.append(last_chunk)
                pos = end
                continue
            if op == Opcode.MESSAGE_INDEX and last_chunk is not None:
                cid, nbytes = struct.unpack("<HI", self._read(pos + 9, 6))
                last_chunk.counts[cid] = nbytes // 16
            elif op in (Opcode.SCHEMA, Opcode.CHANNEL, Opcode.METADATA, Opcode.MESSAGE):
                body = self._read(pos + 9, length)
                if op == Opcode.SCHEMA:
                    s = decode(Schema, body)
                    self._schemas[s.id] = s
                elif op == Opcode.CHANNEL:
                    c = decode(Channel, body)
                    self._channels[c.id] = c
                elif op == Opcode.METADATA:
                    m = decode(Metadata, body)
                    self._meta_records[m.name] = m.metadata
                else:
                    cid, _, log, _ = _MSG_FIELDS.unpack_from(body)
                    c = _Chunk(pos, log, log, "", 0, 0, 0, loose=(cid, log, body[_MSG_FIELDS.size:]))
                    c.counts = {cid: 1}
                    self._chunks.append(c)
            elif op == 0 or 0x10 <= op < 0x80:
                raise self._corrupt(f"invalid record opcode 0x{op:02x} at byte {pos}")
            if op != Opcode.MESSAGE_INDEX:
                last_chunk = None
            pos = end
        if self.truncated:
            self.problems.append(f"the file ends inside a record at byte {pos} (the writer was killed); "
                                 "everything before it is read")
        # chunks without message indexes (or naming channels defined inside chunks) are counted
        # by decoding them
        for c in self._chunks:
            if c.loose is None and (not c.counts or any(cid not in self._channels for cid in c.counts)):
                counts: dict[int, int] = {}
                for cid, _, _ in self._chunk_messages(c):
                    counts[cid] = counts.get(cid, 0) + 1
                c.counts = counts
        self.problems.insert(0, "the MCAP has no summary (the writer did not close: killed, or still "
                                "recording); read by scanning")

    # ------------------------------------------------------------------ chunks and messages
    def _chunk_messages(self, c: _Chunk) -> list:
        """(channel id, log time, data) of every message of one chunk, in file order."""
        if c.loose is not None:
            return [c.loose]
        # one read for the record's fixed fields (with the CRC) and its data
        skip = c.data_offset - c.offset - 9
        raw = self._read(c.offset + 9, skip + c.size)
        try:
            if len(raw) != skip + c.size:
                raise ValueError("the chunk is cut off")
            _, _, _, crc = CHUNK_HEAD.unpack_from(raw)
            buf = _decompress(c.compression, raw[skip:], c.raw_size)
            if len(buf) != c.raw_size:
                raise ValueError(f"it decompresses to {len(buf)} bytes, not {c.raw_size}")
            if crc and zlib.crc32(buf) != crc:
                raise ValueError("its CRC does not match")
        except Exception as exc:  # noqa: BLE001 - zstd/lz4 raise their own error types
            raise self._corrupt(f"chunk at byte {c.offset} cannot be read: {exc}") from None
        out = []
        view = memoryview(buf)
        pos, n = 0, len(buf)
        unpack_prefix, unpack_msg, msg_op = RECORD_PREFIX.unpack_from, _MSG_FIELDS.unpack_from, Opcode.MESSAGE
        while pos < n:
            if pos + 9 > n:
                raise self._corrupt(f"a record inside the chunk at byte {c.offset} is cut off")
            op, length = unpack_prefix(buf, pos)
            body, end = pos + 9, pos + 9 + length
            if end > n:
                raise self._corrupt(f"a record inside the chunk at byte {c.offset} runs past the chunk")
            if op == msg_op:
                cid, _, log, _ = unpack_msg(buf, body)
                out.append((cid, log, bytes(view[body + 22:end])))
            elif op == Opcode.SCHEMA:
                s = decode(Schema, bytes(view[body:end]))
                self._schemas.setdefault(s.id, s)
            elif op == Opcode.CHANNEL:
                ch = decode(Channel, bytes(view[body:end]))
                self._channels.setdefault(ch.id, ch)
            pos = end
        return out

    def _channel_counts(self) -> dict[int, int]:
        if self._stats is not None:
            return dict(self._stats.channel_message_counts)
        counts: dict[int, int] = {}
        for c in self._chunks:
            for cid, n in (c.counts or {}).items():
                counts[cid] = counts.get(cid, 0) + n
        return counts

    def _time_range(self) -> tuple[int, int]:
        if self._stats is not None:
            if not self._stats.message_count:
                return 0, 0
            return self._stats.message_start_time, self._stats.message_end_time
        full = [c for c in self._chunks if c.counts]
        if not full:
            return 0, 0
        return min(c.start for c in full), max(c.end for c in full)

    def _names(self, cid: int) -> tuple:
        ch = self._channels[cid]
        return ch.topic, self._type_of(ch)

    def _type_of(self, ch: Channel) -> str:
        s = self._schemas.get(ch.schema_id)
        return s.name if s else ""

    def _select(self, topics) -> set[int]:
        if topics is None:
            return set(self._channels)
        if isinstance(topics, str):
            topics = [topics]
        wanted = set(topics)
        known = {ch.topic for ch in self._channels.values()}
        missing = wanted - known
        if missing:
            raise BagError(f"{self.path}: no topic {', '.join(sorted(missing))} in this bag; it has "
                           f"{', '.join(sorted(known)) or 'no topics'}")
        return {cid for cid, ch in self._channels.items() if ch.topic in wanted}

    def _load_manifest(self) -> dict:
        if self.path.is_dir() and (self.path / "manifest.json").is_file():
            try:
                doc = json.loads((self.path / "manifest.json").read_text(encoding="utf-8"))
                if isinstance(doc, dict):
                    return doc
                self.problems.append("manifest.json is not a JSON object")
            except (OSError, ValueError) as exc:
                self.problems.append(f"manifest.json cannot be read ({exc})")
        rec = self._meta_records.get(MANIFEST_RECORD)
        if rec and "json" in rec:
            try:
                return json.loads(rec["json"])
            except ValueError:
                self.problems.append("the manifest record in the MCAP is not valid JSON")
        return {}
