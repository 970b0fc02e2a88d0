"""Replay pacing, kept apart from ROS: ``play()`` calls the functions it is given.

The k-th message is published at wall time ``t0 + (log_k - log_0) / rate``; /clock carries the
log time of the message about to be published, at most ``clock_hz`` times per second of bag time.
Latched topics whose last message lies before the start offset get that message first, so
late joiners see the state in force (e.g. /gait/active) as they would have in the run.
"""
from __future__ import annotations

import queue
import threading
import time
from dataclasses import dataclass
from typing import Callable, Iterable, Iterator

CLOCK_TOPIC = "/clock"
_SLICE_S = 0.05  # longest uninterrupted sleep: how fast a stop request is noticed [s]
# read-ahead: decoding a 1 s chunk of plant streams takes ~15 ms (bench/bag_write.py), so the
# queue holds up to 16 x 256 messages (~1 s of four 1 kHz streams) to publish meanwhile
_BATCH = 256
_QUEUE_BATCHES = 16
_END = object()


def prefetch(items: Iterable, stop: threading.Event) -> Iterator:
    """Iterate ``items`` in a background thread, a few thousand ahead of the consumer.

    Errors of the producer are raised in the consumer; setting ``stop`` ends the producer.
    """
    q: queue.Queue = queue.Queue(maxsize=_QUEUE_BATCHES)

    def put(x) -> bool:
        while not stop.is_set():
            try:
                q.put(x, timeout=0.1)
                return True
            except queue.Full:
                continue
        return False

    def produce() -> None:
        batch = []
        try:
            for item in items:
                batch.append(item)
                if len(batch) >= _BATCH:
                    if not put(batch):
                        return
                    batch = []
            put(batch)
            put(_END)
        except BaseException as exc:  # noqa: BLE001 - handed to the consumer
            put(exc)

    thread = threading.Thread(target=produce, name="bag-prefetch", daemon=True)
    thread.start()
    try:
        while True:
            got = q.get()
            if got is _END:
                return
            if isinstance(got, BaseException):
                raise got
            yield from got
    finally:
        stop.set()


@dataclass
class PlayStats:
    """What one ``play()`` call did."""

    published: int = 0         # messages republished (all loops)
    clock_published: int = 0   # /clock messages
    loops: int = 0             # passes started over the bag
    stopped: bool = False      # ended by the stop request, not by the end of the bag
    max_lateness_s: float = 0.0  # worst publish time behind schedule [s]


def play(reader, publish: Callable[[str, bytes], None], publish_clock: Callable[[int], None] | None = None,
         *, rate: float = 1.0, topics=None, start_offset_s: float = 0.0, loop: bool = False,
         clock_hz: float = 200.0, should_stop: Callable[[], bool] = lambda: False,
         now: Callable[[], float] = time.monotonic, sleep: Callable[[float], None] = time.sleep,
         read_ahead: bool = True) -> PlayStats:
    """Republish the bag's messages through ``publish(topic, cdr_bytes)``, paced by log time.

    ``publish_clock(log_time_ns)`` is called before a message when the bag time has advanced by
    ``1 / clock_hz`` since the last /clock (``clock_hz`` 0 or ``publish_clock`` None: no /clock;
    a recorded /clock topic is then replayed like any other, otherwise it is left out).
    """
    if not rate > 0:
        raise ValueError(f"rate must be positive, got {rate}")
    if start_offset_s < 0:
        raise ValueError(f"start offset must be >= 0 s, got {start_offset_s}")
    info = reader.topics()
    selected = list(info) if topics is None else list(topics)
    unknown = [t for t in selected if t not in info]
    if unknown:
        raise ValueError(f"no topic {', '.join(unknown)} in {reader.path}; it has {', '.join(sorted(info))}")
    clock_on = publish_clock is not None and clock_hz > 0
    if clock_on and CLOCK_TOPIC in selected:
        selected.remove(CLOCK_TOPIC)  # the synthesized /clock replaces the recorded one
    clock_period_ns = int(1e9 / clock_hz) if clock_on else 0
    latched = [t for t in selected if info[t].latched]
    stats = PlayStats()
    start_ns = reader.start_ns + int(round(start_offset_s * 1e9))
    while True:
        stats.loops += 1
        if start_ns > reader.start_ns and latched:
            last: dict[str, bytes] = {}
            for topic, _, data, _ in reader.raw_messages(latched, end_ns=start_ns - 1):
                last[topic] = data
            for topic, data in last.items():
                publish(topic, data)
                stats.published += 1
        last_clock = None
        t0_wall = None
        stop_reading = threading.Event()
        stream = reader.raw_messages(selected, start_ns=start_ns)
        if read_ahead:
            stream = prefetch(stream, stop_reading)
        for topic, log, data, _ in stream:
            if t0_wall is None:
                t0_wall = now()  # after the first chunks are decoded: they do not count as lateness
            target = t0_wall + (log - start_ns) / 1e9 / rate
            while True:
                if should_stop():
                    stats.stopped = True
                    stop_reading.set()
                    return stats
                remaining = target - now()
                if remaining <= 0:
                    break
                sleep(min(remaining, _SLICE_S))
            stats.max_lateness_s = max(stats.max_lateness_s, now() - target)
            if clock_on and (last_clock is None or log - last_clock >= clock_period_ns):
                publish_clock(log)
                last_clock = log
                stats.clock_published += 1
            publish(topic, data)
            stats.published += 1
        if not loop or should_stop():
            stats.stopped = should_stop()
            return stats
