"""CSV export of a bag: one file per topic, ``<topic with '/' -> '.'>.csv``.

Rule for the columns (docs/RECORDING.md):
  * ``stamp_s``: the message's header stamp [s] (``clock`` for rosgraph_msgs/Clock; the log time
    when the message has neither), then ``log_time_s``: the bag's log time [s].
  * Nested messages flatten to dotted names (``header.stamp.sec``, ``pose.position.x``).
  * Arrays expand into indexed columns ``name[i]`` (arrays of messages: ``markers[0].pose.position.x``),
    except byte arrays (uint8/octet/char) of unbatched messages, which are one hex column
    (image or blob data).
  * Batched flexgait messages (fields ``n_samples`` and ``sample_period_s``) give one row per
    sample k, with a ``sample`` column and ``stamp_s`` = header stamp + k * sample_period_s; an
    array whose length is a multiple of n_samples holds n_samples rows of ``len / n_samples``
    channels, and row k gets channels ``name[0..c-1]`` from elements ``k*c .. k*c+c-1``
    (row-major [sample][channel], as the .msg files define). Other arrays repeat whole on each row.
  * When messages of one topic differ in array lengths, the header is the union of all columns
    (in order of first appearance) and absent cells are empty.
"""
from __future__ import annotations

import csv
from pathlib import Path

from .writer import BagError

_BYTE_TYPES = ("octet", "uint8", "char", "byte")


def _is_array(tstr: str) -> bool:
    return tstr.startswith("sequence<") or tstr.endswith("]")


def _elem_type(tstr: str) -> str:
    if tstr.startswith("sequence<"):
        return tstr[len("sequence<"):-1].split(",")[0].strip()
    return tstr.rsplit("[", 1)[0]


def _flatten(msg, prefix: str, out: list, hex_bytes: bool = True) -> None:
    for name, tstr in msg.get_fields_and_field_types().items():
        value = getattr(msg, name)
        key = prefix + name
        if _is_array(tstr):
            _flatten_array(key, tstr, value, out, hex_bytes)
        elif hasattr(value, "get_fields_and_field_types"):
            _flatten(value, key + ".", out, hex_bytes)
        else:
            out.append((key, value))


def _flatten_array(key: str, tstr: str, value, out: list, hex_bytes: bool) -> None:
    elem = _elem_type(tstr)
    if hex_bytes and elem in _BYTE_TYPES:
        blob = b"".join(value) if len(value) and isinstance(value[0], bytes) else bytes(value)
        out.append((key, blob.hex()))
        return
    for i, v in enumerate(value):
        if hasattr(v, "get_fields_and_field_types"):
            _flatten(v, f"{key}[{i}].", out, hex_bytes)
        else:
            out.append((f"{key}[{i}]", v.hex() if isinstance(v, bytes) else v))


def _stamp_ns(msg, log_ns: int) -> int:
    stamp = getattr(getattr(msg, "header", None), "stamp", None)
    if stamp is None:
        stamp = getattr(msg, "clock", None)
    if stamp is None or not hasattr(stamp, "nanosec"):
        return log_ns
    return int(stamp.sec) * 1_000_000_000 + int(stamp.nanosec)


def _is_batched(msg) -> bool:
    fields = msg.get_fields_and_field_types()
    return "n_samples" in fields and "sample_period_s" in fields


def rows(msg, log_ns: int) -> list[list[tuple[str, object]]]:
    """The CSV rows of one message, each a list of (column, value), by the module's rule."""
    stamp_ns = _stamp_ns(msg, log_ns)
    if not _is_batched(msg):
        row: list = [("stamp_s", stamp_ns / 1e9), ("log_time_s", log_ns / 1e9)]
        _flatten(msg, "", row)
        return [row]
    n = int(msg.n_samples)
    period = float(msg.sample_period_s)
    out = []
    fields = msg.get_fields_and_field_types()
    for k in range(n):
        row = [("stamp_s", stamp_ns / 1e9 + k * period), ("log_time_s", log_ns / 1e9), ("sample", k)]
        for name, tstr in fields.items():
            value = getattr(msg, name)
            if _is_array(tstr) and len(value) and len(value) % n == 0 and not hasattr(value[0], "get_fields_and_field_types"):
                c = len(value) // n
                row.extend((f"{name}[{i}]", value[k * c + i]) for i in range(c))
            elif _is_array(tstr):
                _flatten_array(name, tstr, value, row, hex_bytes=False)
            elif hasattr(value, "get_fields_and_field_types"):
                _flatten(value, name + ".", row)
            else:
                row.append((name, value))
        out.append(row)
    return out


def csv_name(topic: str) -> str:
    """File name of a topic's CSV: ``/gait/events`` -> ``gait.events.csv``."""
    return topic.strip("/").replace("/", ".") + ".csv"


def _cell(v):
    return int(v) if isinstance(v, bool) else v


def export_csv(reader, out_dir, topics=None, *, overwrite: bool = False) -> dict[str, tuple[Path, int]]:
    """Write one CSV per topic into ``out_dir``; returns topic -> (path, rows written).

    Reads each topic twice: once to find the union of its columns, once to write the rows.
    """
    out_dir = Path(out_dir)
    info = reader.topics()
    selected = sorted(info) if topics is None else list(topics)
    unknown = [t for t in selected if t not in info]
    if unknown:
        raise BagError(f"no topic {', '.join(unknown)} in {reader.path}; it has {', '.join(sorted(info))}")
    targets = {t: out_dir / csv_name(t) for t in selected}
    existing = [str(p) for p in targets.values() if p.exists()]
    if existing and not overwrite:
        raise BagError(f"{', '.join(existing)} already exist; choose another --out directory or pass --force")
    out_dir.mkdir(parents=True, exist_ok=True)
    result = {}
    for topic, path in targets.items():
        columns: dict[str, None] = {}
        for _, log, msg in reader.messages([topic]):
            for row in rows(msg, log):
                for key, _ in row:
                    columns.setdefault(key)
        if not columns:
            columns = {"stamp_s": None, "log_time_s": None}
        n = 0
        tmp = path.with_name(f".{path.name}.tmp")
        with tmp.open("w", newline="", encoding="utf-8") as f:
            writer = csv.DictWriter(f, fieldnames=list(columns), restval="")
            writer.writeheader()
            for _, log, msg in reader.messages([topic]):
                for row in rows(msg, log):
                    writer.writerow({k: _cell(v) for k, v in row})
                    n += 1
        tmp.replace(path)
        result[topic] = (path, n)
    return result
