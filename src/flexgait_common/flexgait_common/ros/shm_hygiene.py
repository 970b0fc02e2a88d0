"""Stale Fast DDS shared-memory segments: find and remove the ones no live process holds.

Under ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST every rmw_fastrtps participant creates a segment
``/dev/shm/fastrtps_<16 hex digits>`` (about 0.5 MB) and holds an exclusive ``flock`` on its
companion ``..._el`` while it lives. A participant that exits normally removes both; one that is
killed (SIGKILL, a crash) leaves them behind for good, in RAM-backed /dev/shm, and nothing in the
pip-installed ROS wheels cleans them (Fast DDS's own `fastdds shm clean` is not among them).
The project's kill tests leave three a run.

A segment is stale when its ``_el`` lock can be taken (no process holds it) and it is older than
``min_age_s`` (a participant being created takes the lock a moment after creating the file).
Segments are removed while the lock is held. Only participant segments are touched: the port
segments (``fastrtps_port<N>``) are shared by every participant of a domain and small.
This module does not import rclpy.
"""
from __future__ import annotations

import fcntl
import os
import pathlib
import re
import time

SEGMENT = re.compile(r"^fastrtps_[0-9a-f]{16}$")


def remove_stale_segments(shm_dir: str | os.PathLike = "/dev/shm", min_age_s: float = 60.0,
                          dry_run: bool = False) -> tuple[int, int]:
    """Remove (or with ``dry_run`` only count) stale participant segments; returns (count, bytes)."""
    root = pathlib.Path(shm_dir)
    count = size = 0
    try:
        names = os.listdir(root)
    except OSError:
        return 0, 0
    now = time.time()
    for name in names:
        if not SEGMENT.match(name):
            continue
        seg, lock = root / name, root / f"{name}_el"
        try:
            st = seg.stat()
            fd = os.open(lock, os.O_RDONLY)
        except OSError:          # no lock file: not one of ours to judge
            continue
        try:
            if now - st.st_mtime < min_age_s:
                continue
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                continue         # a live participant holds it
            if not dry_run:
                for p in (seg, lock):
                    try:
                        p.unlink()
                    except FileNotFoundError:
                        pass
            count += 1
            size += st.st_size
        finally:
            os.close(fd)
    return count, size
