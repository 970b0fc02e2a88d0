"""Experiments: scripted studies on the in-process runner (each module runs with ``python -m``)."""
from __future__ import annotations

import concurrent.futures as cf
import sys


def map_jobs(fn, jobs, workers: int) -> list:
    """``[fn(job) for job in jobs]``, in worker processes when ``workers`` > 1 (the same rows in
    the same order either way: every walk is deterministic and independent)."""
    jobs = list(jobs)
    if workers > 1:
        with cf.ProcessPoolExecutor(workers) as ex:
            return list(ex.map(fn, jobs))
    return [fn(j) for j in jobs]


def report(name: str, run, refused: type, files: tuple[str, ...]) -> int:
    """A sub-command's ending: ``run()`` returns a summary with ``out`` and ``line``; a ``refused``
    error is printed naming the experiment (exit 2), else the written files and the line (exit 0)."""
    try:
        s = run()
    except refused as e:
        print(f"flexgait experiment {name}: {e}", file=sys.stderr)
        return 2
    print(f"wrote {s['out']}/" + ", ".join(files))
    print(s["line"])
    return 0
