"""Experiments: scripted studies on the in-process runner (each module runs with ``python -m``)."""
from __future__ import annotations

import concurrent.futures as cf


def map_jobs(fn, jobs, workers: int) -> list:
    """``[fn(job) for job in jobs]``, in worker processes when ``workers`` > 1 (the same rows in
    the same order either way: every walk is deterministic and independent)."""
    jobs = list(jobs)
    if workers > 1:
        with cf.ProcessPoolExecutor(workers) as ex:
            return list(ex.map(fn, jobs))
    return [fn(j) for j in jobs]
