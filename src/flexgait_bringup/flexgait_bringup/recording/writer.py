"""BagWriter: rosbag2-compatible MCAP recording that survives being killed.

Layout of one run (docs/RECORDING.md)::

    <directory>/<run-id>/
        <run-id>_0.mcap     MCAP, profile ros2, zstd chunks, schemas ros2msg, channels cdr
        metadata.yaml       rosbag2 BagMetadata version 9 (what `ros2 bag info/play` read)
        manifest.json       the run manifest (parameters, seed, code version, host, git commit)

Crash safety: messages are collected in memory and written as one chunk (followed by its
message indexes) when the chunk holds ``chunk_bytes`` or spans ``chunk_span_s`` of log time or
has been open ``chunk_wall_s`` of wall time. Every write goes straight to the kernel
(``os.pwritev``), and the file always ends with a provisional DataEnd + Footer + magic, so after
SIGKILL the file holds every completed chunk and still opens in MCAP readers that need a
footer. metadata.yaml is rewritten atomically every ``metadata_interval_s``. ``close()``
replaces the provisional tail by the summary (schemas, channels, statistics, chunk and metadata
indexes) and writes the final metadata.yaml and manifest.

Interruption safety: the bookkeeping of written data is one immutable record replaced by a
single assignment after the bytes are on disk, so a KeyboardInterrupt (or a signal handler that
calls ``close()``) anywhere in ``write()`` leaves a state that ``close()`` can finish.
"""
from __future__ import annotations

import atexit
import datetime as _dt
import json
import os
import re
import secrets
import signal
import socket
import subprocess
import threading
import time
import weakref
import zlib
from collections import defaultdict
from pathlib import Path
from typing import NamedTuple

from mcap.opcode import Opcode
from mcap.records import (Channel, ChunkIndex, DataEnd, Footer, Header, Metadata, MetadataIndex,
                          Schema, Statistics, SummaryOffset)

from flexgait_common.cdr import UnsupportedType, cdr_length

from ..closing import ClosedOnExit
from . import definitions, rosbag2_meta
from .mcap_format import (MAGIC, MESSAGE_FIXED, MESSAGE_HEAD, PROFILE, TAIL, chunk_record, encode,
                          message_index_record)

# bounds of one chunk, i.e. of what a SIGKILL can lose (docs/RECORDING.md)
CHUNK_BYTES = 4 * 1024 * 1024      # uncompressed [B]: a few MB keeps zstd efficient
CHUNK_SPAN_S = 1.0                 # of log (simulated) time [s]
CHUNK_WALL_S = 1.0                 # of wall time since the chunk's first message [s]
METADATA_INTERVAL_S = 2.0          # wall time between metadata.yaml rewrites [s]
ZSTD_LEVEL = 1                     # plant streams (full-precision doubles) shrink ~1.2x at ~150 MB/s; level 3 is 2x slower for no gain
MANIFEST_RECORD = "flexgait_manifest"
_RUN_ID_RE = re.compile(r"^[A-Za-z0-9][A-Za-z0-9._-]*$")
_MAX_TIME_NS = 2 ** 63 - 1

_open_writers: "weakref.WeakSet[BagWriter]" = weakref.WeakSet()


class BagError(RuntimeError):
    """A bag that cannot be written or read; the message names the path and the problem."""


class _Topic(NamedTuple):
    id: int
    name: str
    type: str
    type_hash: str
    qos: list


class _OpenChunk:
    """Messages not yet on disk; only ever appended to."""

    __slots__ = ("msgs", "nbytes", "first_log", "opened")

    def __init__(self):
        self.msgs: list = []
        self.nbytes = 0
        self.first_log = 0
        self.opened = 0.0


class _Committed(NamedTuple):
    """What is on disk; replaced as a whole after each successful write."""

    data_end: int          # file offset of the provisional tail
    n_chunks: int          # valid prefix of BagWriter._chunk_indexes
    n_meta: int            # valid prefix of BagWriter._metadata_indexes
    counts: dict           # channel id -> messages on disk
    message_count: int
    start: int             # log-time range on disk [ns]
    end: int
    pending: _OpenChunk


def default_run_id() -> str:
    """UTC timestamp plus a short random suffix, e.g. ``20261213T101530Z_3fa9c1``."""
    return _dt.datetime.now(_dt.timezone.utc).strftime("%Y%m%dT%H%M%SZ") + "_" + secrets.token_hex(3)


def time_to_ns(stamp) -> int:
    """Nanoseconds of a ``builtin_interfaces/Time`` (or of a Header, through its stamp)."""
    stamp = getattr(stamp, "stamp", stamp)
    return int(stamp.sec) * 1_000_000_000 + int(stamp.nanosec)


def _git_info() -> dict:
    """The commit of the repository this code runs from, and whether its tracked files changed."""
    root = os.environ.get("FLEXGAIT_ROOT") or str(Path(__file__).resolve().parent)
    try:
        commit = subprocess.run(["git", "-C", root, "rev-parse", "HEAD"], capture_output=True,
                                text=True, timeout=5).stdout.strip()
        if not commit:
            return {"git_commit": None}
        dirty = subprocess.run(["git", "-C", root, "status", "--porcelain", "--untracked-files=no"],
                               capture_output=True, text=True, timeout=5).stdout.strip()
        return {"git_commit": commit, "git_dirty": bool(dirty)}
    except (OSError, subprocess.SubprocessError):
        return {"git_commit": None}


def _json_default(value):
    # numpy scalars and arrays, paths and sets turn up in parameter dicts
    if hasattr(value, "tolist"):
        return value.tolist()
    if isinstance(value, (Path, set, frozenset, tuple)):
        return str(value) if isinstance(value, Path) else list(value)
    raise TypeError(f"manifest value {value!r} of type {type(value).__name__} is not JSON-serializable")


def _write_json_atomic(path: Path, doc: dict) -> None:
    tmp = path.with_name(f".{path.name}.tmp")
    tmp.write_text(json.dumps(doc, indent=2, sort_keys=False, default=_json_default) + "\n", encoding="utf-8")
    os.replace(tmp, path)


class BagWriter(ClosedOnExit):
    """Record a run to ``<directory>/<run-id>/`` (see the module docstring for the layout).

    ``compression`` is ``"zstd"``, ``"lz4"`` or ``None``. Use as a context manager or call
    ``close()``; a signal handler may call ``close()`` at any time (see ``close_on_signals``).
    """

    def __init__(self, directory, *, run_id: str | None = None, manifest: dict | None = None,
                 compression: str | None = "zstd", chunk_bytes: int = CHUNK_BYTES,
                 chunk_span_s: float = CHUNK_SPAN_S, chunk_wall_s: float = CHUNK_WALL_S,
                 metadata_interval_s: float = METADATA_INTERVAL_S, fsync: bool = False):
        self.run_id = run_id or default_run_id()
        if not _RUN_ID_RE.match(self.run_id):
            raise BagError(f"run id {self.run_id!r} is not allowed: use letters, digits, '.', '_' "
                           "and '-' (it names a directory)")
        self._compression = (compression or "").lower()
        if self._compression == "zstd":
            import zstandard
            self._compress = zstandard.ZstdCompressor(level=ZSTD_LEVEL).compress
        elif self._compression == "lz4":
            import lz4.frame
            self._compress = lz4.frame.compress
        elif self._compression in ("", "none"):
            self._compression, self._compress = "", None
        else:
            raise BagError(f"compression {compression!r} is not supported: use 'zstd', 'lz4' or None")
        if chunk_bytes <= 0 or chunk_span_s <= 0 or chunk_wall_s <= 0:
            raise BagError("chunk_bytes, chunk_span_s and chunk_wall_s must be positive")
        self._chunk_bytes = int(chunk_bytes)
        self._chunk_span_ns = int(chunk_span_s * 1e9)
        self._chunk_wall_s = float(chunk_wall_s)
        self._metadata_interval_s = float(metadata_interval_s)
        self._fsync = fsync

        self.path = Path(directory) / self.run_id
        self.mcap_path = self.path / f"{self.run_id}_0.mcap"
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            self.path.mkdir()
        except FileExistsError:
            raise BagError(f"{self.path} already exists: a bag is never overwritten; choose another "
                           "run id") from None
        except OSError as exc:
            raise BagError(f"cannot create bag directory {self.path}: {exc.strerror}") from None

        self._lock = threading.RLock()
        self._stop_flusher = threading.Event()
        self._fd = None
        self._closed = False
        self._finalized = False
        self._topics: dict[str, _Topic] = {}
        self._schema_ids: dict[str, int] = {}
        self._schemas: list[Schema] = []
        self._channels: list[Channel] = []
        self._chunk_indexes: list[ChunkIndex] = []
        self._metadata_indexes: list[MetadataIndex] = []
        self._class_types: dict[type, str] = {}
        self._meta_written_at = 0.0

        now = time.time_ns()
        self._manifest = dict(manifest or {})
        self._manifest.update({
            "run_id": self.run_id,
            "start_wall_time": _dt.datetime.fromtimestamp(now / 1e9, _dt.timezone.utc).isoformat(),
            "start_wall_time_ns": now,
            "host": socket.gethostname(),
            **_git_info(),
            "bag": {"mcap": self.mcap_path.name, "format": "rosbag2 v9 / MCAP ros2 profile",
                    "log_time": "simulated time of each message (its header stamp) [ns]"},
            "complete": False,
        })
        _write_json_atomic(self.path / "manifest.json", self._manifest)

        self._fd = os.open(self.mcap_path, os.O_WRONLY | os.O_CREAT | os.O_EXCL | os.O_CLOEXEC, 0o644)
        head = MAGIC + encode(Header(PROFILE, f"flexgait-recording (mcap-python {_mcap_version()})"))
        self._pwrite([head, TAIL], 0)
        self._st = _Committed(len(head), 0, 0, {}, 0, _MAX_TIME_NS, 0, _OpenChunk())
        self._write_metadata_yaml()
        _open_writers.add(self)
        # a chunk that stops growing (quiet topics, a paused run) is written after chunk_wall_s
        # anyway, so that a kill loses at most about that much wall time of data
        self._flusher = threading.Thread(target=self._flush_when_idle, name=f"bag-flush-{self.run_id}",
                                         daemon=True)
        self._flusher.start()

    # ------------------------------------------------------------------ topics and messages
    def add_topic(self, topic: str, type_name: str, *, latched: bool = False,
                  qos: list[dict] | None = None) -> None:
        """Declare a topic before writing to it; ``type_name`` like ``flexgait_msgs/msg/AfferentSignals``.

        Latched topics are recorded as transient-local (depth 1), so `play` re-offers them to late
        subscribers; ``qos`` replaces the offered profiles (rosbag2 v9 dicts) altogether.
        """
        if not isinstance(topic, str) or not topic.startswith("/"):
            raise BagError(f"topic name {topic!r} must be an absolute ROS name such as '/afferent'")
        tname = definitions.normalize_type(type_name)
        with self._lock:
            self._check_open()
            if topic in self._topics:
                if self._topics[topic].type != tname:
                    raise BagError(f"topic {topic} was added as {self._topics[topic].type}, not {tname}")
                return
            profiles = qos if qos is not None else [rosbag2_meta.qos_profile(latched=latched)]
            thash = definitions.type_hash(tname)
            records = []
            schema_id = self._schema_ids.get(tname)
            new_schema = None
            if schema_id is None:
                schema_id = len(self._schemas) + 1
                new_schema = Schema(id=schema_id, name=tname, encoding="ros2msg",
                                    data=definitions.message_definition(tname).encode())
                records.append(encode(new_schema))
            channel = Channel(id=len(self._channels) + 1, topic=topic, message_encoding="cdr",
                              schema_id=schema_id,
                              metadata={"offered_qos_profiles": rosbag2_meta.qos_yaml(profiles),
                                        "topic_type_hash": thash})
            records.append(encode(channel))
            # the records go before the pending chunk, which holds no message of this channel yet
            st = self._st
            self._pwrite(records + [TAIL], st.data_end)
            self._st = st._replace(data_end=st.data_end + sum(map(len, records)))
            if new_schema is not None:
                self._schemas.append(new_schema)
                self._schema_ids[tname] = schema_id
            self._channels.append(channel)
            self._topics[topic] = _Topic(channel.id, topic, tname, thash, profiles)
            self._write_metadata_yaml()

    def write(self, topic: str, log_time_ns: int, data) -> None:
        """Record one message: CDR bytes (what a raw subscription delivers) or a ROS message.

        ``log_time_ns`` is the simulated time of the message (its header stamp), so that replay
        follows simulated time.
        """
        t = self._topics.get(topic)
        if t is None:
            raise BagError(f"{self.path}: topic {topic!r} was not added; call add_topic(topic, type) first")
        if not isinstance(data, bytes):
            data = self._to_bytes(topic, t, data)
        log = int(log_time_ns)
        if not 0 <= log <= _MAX_TIME_NS:
            raise BagError(f"log time {log_time_ns!r} ns of {topic} is outside [0, 2^63) ns")
        with self._lock:
            if self._closed:
                raise BagError(f"{self.path}: the writer is closed")
            oc = self._st.pending
            oc.msgs.append((t.id, log, data))
            oc.nbytes += MESSAGE_FIXED + 9 + len(data)
            if len(oc.msgs) == 1:
                oc.first_log, oc.opened = log, time.monotonic()
            elif (oc.nbytes >= self._chunk_bytes or abs(log - oc.first_log) >= self._chunk_span_ns
                  or time.monotonic() - oc.opened >= self._chunk_wall_s):
                self._write_chunk()

    def _flush_when_idle(self) -> None:
        while not self._stop_flusher.wait(self._chunk_wall_s / 4):
            with self._lock:
                if self._closed:
                    return
                oc = self._st.pending
                if oc.msgs and time.monotonic() - oc.opened >= self._chunk_wall_s:
                    try:
                        self._write_chunk()
                    except BagError:
                        return  # the next write() or close() reports it to the caller

    def flush(self) -> None:
        """Write the open chunk now (the writer's timer does it anyway after ``chunk_wall_s``)."""
        with self._lock:
            if not self._closed:
                self._write_chunk()

    def _to_bytes(self, topic: str, t: _Topic, data) -> bytes:
        if isinstance(data, (bytearray, memoryview)):
            return bytes(data)  # the caller may reuse its buffer
        if not hasattr(data, "get_fields_and_field_types"):
            raise BagError(f"message for {topic} must be CDR bytes or a ROS message, not {type(data).__name__}")
        cls = type(data)
        tname = self._class_types.get(cls)
        if tname is None:
            tname = self._class_types[cls] = definitions.type_name_of(data)
        if tname != t.type:
            raise BagError(f"message for {topic} is a {tname}, but the topic was added as {t.type}")
        from rclpy.serialization import serialize_message
        raw = serialize_message(data)
        try:
            # serialize_message pads to an estimated size with uninitialized bytes (see flexgait_common.cdr);
            # keep the data and zero-pad it to 4 bytes, as DDS delivers it to a subscription
            n = cdr_length(raw, tname, definitions.message_class)
        except UnsupportedType:
            return raw
        return raw[:n] + b"\0" * (-n % 4)

    # ------------------------------------------------------------------ manifest
    @property
    def manifest(self) -> dict:
        """A copy of the run manifest as it stands."""
        return json.loads(json.dumps(self._manifest, default=_json_default))

    def write_manifest(self, update: dict) -> None:
        """Merge ``update`` into the manifest (e.g. results at the end of a run) and rewrite it."""
        with self._lock:
            self._manifest.update(update)
            _write_json_atomic(self.path / "manifest.json", self._manifest)

    # ------------------------------------------------------------------ closing
    def close(self) -> Path:
        """Write the open chunk and the summary; final metadata.yaml and manifest. Idempotent."""
        with self._lock:
            if self._closed:
                return self.path
            if not self._finalized:
                self._finalize()
                self._finalized = True
            if self._fd is not None:
                os.close(self._fd)
                self._fd = None
            self._closed = True
            self._stop_flusher.set()
            self._write_metadata_yaml()
            _write_json_atomic(self.path / "manifest.json", self._manifest)
            _open_writers.discard(self)
            return self.path

    def _finalize(self) -> None:
        self._write_chunk()
        st = self._st
        self._manifest.update({"end_wall_time": _dt.datetime.now(_dt.timezone.utc).isoformat(),
                               "message_count": st.message_count, "complete": True})
        if st.n_meta == 0:
            info = self._information(st)
            meta = [Metadata("rosbag2", {"serialized_metadata": rosbag2_meta.dump_information(info),
                                         "ROS_DISTRO": rosbag2_meta.ROS_DISTRO}),
                    Metadata(MANIFEST_RECORD, {"json": json.dumps(self._manifest, default=_json_default)})]
            blobs = [encode(m) for m in meta]
            del self._metadata_indexes[st.n_meta:]
            pos = st.data_end
            for m, b in zip(meta, blobs):
                self._metadata_indexes.append(MetadataIndex(offset=pos, length=len(b), name=m.name))
                pos += len(b)
            self._pwrite(blobs + [TAIL], st.data_end)
            self._st = st = st._replace(data_end=pos, n_meta=len(meta))
        data_end = encode(DataEnd(0))
        summary_start = st.data_end + len(data_end)
        tail = self._summary(st, summary_start)
        self._pwrite([data_end, tail], st.data_end)
        os.ftruncate(self._fd, summary_start + len(tail))
        os.fsync(self._fd)

    @property
    def closed(self) -> bool:
        """True once ``close()`` has finished."""
        return self._closed

    @property
    def messages_on_disk(self) -> int:
        """Messages in completed chunks: what the file keeps if the process is killed now."""
        return self._st.message_count

    @property
    def message_count(self) -> int:
        """Messages written so far (on disk or in the open chunk)."""
        st = self._st
        return st.message_count + len(st.pending.msgs)

    # ------------------------------------------------------------------ internals
    def _check_open(self) -> None:
        if self._closed:
            raise BagError(f"{self.path}: the writer is closed")

    def _pwrite(self, buffers: list, offset: int) -> None:
        if self._closed:
            raise BagError(f"{self.path}: the writer is closed")
        total = sum(len(b) for b in buffers)
        try:
            done = os.pwritev(self._fd, buffers, offset)
            if done < total:  # short write (disk nearly full, signal): finish it byte-exact
                rest = memoryview(b"".join(buffers))[done:]
                while rest:
                    n = os.pwrite(self._fd, rest, offset + done)
                    done, rest = done + n, rest[n:]
        except OSError as exc:
            raise BagError(f"{self.mcap_path}: write failed ({exc.strerror}); the completed chunks "
                           "before it are on disk") from None
        if self._fsync:
            os.fsync(self._fd)

    def _write_chunk(self) -> None:
        st = self._st
        oc = st.pending
        if not oc.msgs:
            return
        del self._chunk_indexes[st.n_chunks:]  # leftovers of an interrupted attempt
        counts = dict(st.counts)
        parts: list[bytes] = []
        index: dict[int, list] = defaultdict(list)
        offset = 0
        start, end = _MAX_TIME_NS, 0
        pack = MESSAGE_HEAD.pack
        for cid, log, data in oc.msgs:
            seq = counts.get(cid, 0) + 1
            counts[cid] = seq
            n = len(data)
            parts.append(pack(Opcode.MESSAGE, MESSAGE_FIXED + n, cid, seq & 0xFFFFFFFF, log, log))
            parts.append(data)
            index[cid].append((log, offset))
            offset += 9 + MESSAGE_FIXED + n
            if log < start:
                start = log
            if log > end:
                end = log
        records = b"".join(parts)
        crc = zlib.crc32(records)
        body = self._compress(records) if self._compress else records
        chunk = chunk_record(records, body, self._compression, start, end, crc)
        chunk_len = sum(map(len, chunk))
        pos = st.data_end + chunk_len
        mindex, offsets = [], {}
        for cid in sorted(index):
            entries = sorted(index[cid])
            flat = [v for e in entries for v in e]
            rec = message_index_record(cid, _pack_u64(flat))
            offsets[cid] = pos
            pos += len(rec)
            mindex.append(rec)
        self._pwrite(chunk + mindex + [TAIL], st.data_end)
        self._chunk_indexes.append(ChunkIndex(
            message_start_time=start, message_end_time=end, chunk_start_offset=st.data_end,
            chunk_length=chunk_len, message_index_offsets=offsets,
            message_index_length=pos - st.data_end - chunk_len, compression=self._compression,
            compressed_size=len(body), uncompressed_size=len(records)))
        self._st = _Committed(pos, st.n_chunks + 1, st.n_meta, counts, st.message_count + len(oc.msgs),
                              min(st.start, start), max(st.end, end), _OpenChunk())
        if time.monotonic() - self._meta_written_at >= self._metadata_interval_s:
            self._write_metadata_yaml()

    def _information(self, st: _Committed) -> dict:
        by_id = {t.id: t for t in self._topics.values()}
        counts = {by_id[cid].name: n for cid, n in st.counts.items() if cid in by_id}
        topics = [{"name": t.name, "type": t.type, "type_hash": t.type_hash, "qos": t.qos}
                  for t in self._topics.values()]
        return rosbag2_meta.bag_information(mcap_name=self.mcap_path.name, topics=topics, counts=counts,
                                            start_ns=st.start, end_ns=st.end, message_count=st.message_count)

    def _write_metadata_yaml(self) -> None:
        # describes what is on disk (completed chunks), never the open chunk
        rosbag2_meta.write_metadata_yaml(self.path, self._information(self._st))
        self._meta_written_at = time.monotonic()

    def _summary(self, st: _Committed, summary_start: int) -> bytes:
        groups: list[tuple[int, list[bytes]]] = [
            (Opcode.SCHEMA, [encode(s) for s in self._schemas]),
            (Opcode.CHANNEL, [encode(c) for c in self._channels]),
            (Opcode.STATISTICS, [encode(Statistics(
                attachment_count=0, channel_count=len(self._channels),
                channel_message_counts=dict(sorted(st.counts.items())), chunk_count=st.n_chunks,
                message_count=st.message_count, message_end_time=st.end if st.message_count else 0,
                message_start_time=st.start if st.message_count else 0, metadata_count=st.n_meta,
                schema_count=len(self._schemas)))]),
            (Opcode.CHUNK_INDEX, [encode(c) for c in self._chunk_indexes[:st.n_chunks]]),
            (Opcode.METADATA_INDEX, [encode(m) for m in self._metadata_indexes[:st.n_meta]]),
        ]
        body, offsets = [], []
        pos = summary_start
        for opcode, records in groups:
            if not records:
                continue
            size = sum(map(len, records))
            offsets.append(encode(SummaryOffset(group_opcode=opcode, group_start=pos, group_length=size)))
            body.extend(records)
            pos += size
        summary_offset_start = pos
        body.extend(offsets)
        summary = b"".join(body)
        footer_fields = encode(Footer(summary_start, summary_offset_start, 0))[:-4]
        crc = zlib.crc32(footer_fields, zlib.crc32(summary))
        return summary + encode(Footer(summary_start, summary_offset_start, crc)) + MAGIC


def _pack_u64(values: list[int]) -> bytes:
    import struct
    return struct.pack(f"<{len(values)}Q", *values)


def _mcap_version() -> str:
    from importlib.metadata import PackageNotFoundError, version
    try:
        return version("mcap")
    except PackageNotFoundError:
        return "unknown"


def close_on_signals(writer: BagWriter, signals=(signal.SIGTERM, signal.SIGINT)) -> None:
    """Install handlers that close ``writer`` and then exit with 128 + signal number.

    For recorders without rclpy's own signal handling; a handler installed earlier keeps
    running after the bag is closed when it is a Python callable.
    """
    for sig in signals:
        previous = signal.getsignal(sig)

        def handler(signum, frame, _previous=previous):
            writer.close()
            if callable(_previous) and _previous not in (signal.default_int_handler,):
                _previous(signum, frame)
            raise SystemExit(128 + signum)

        signal.signal(sig, handler)


@atexit.register
def _close_open_writers() -> None:
    # a program that exits without close() still leaves a finalized bag
    for w in list(_open_writers):
        try:
            w.close()
        except Exception:  # noqa: BLE001 - at exit there is no one left to tell
            pass
