"""Experiments: scripted studies on the in-process runner (each module runs with ``python -m``)."""
from __future__ import annotations

import argparse
import concurrent.futures as cf
import csv
import json
import pathlib
import sys


def experiment_parser(module: str, doc: str) -> argparse.ArgumentParser:
    """The argument parser of the experiment run as ``python -m flexgait_bringup.experiments.<module>``:
    the first paragraph of its docstring ``doc`` is the description."""
    return argparse.ArgumentParser(prog=f"python -m flexgait_bringup.experiments.{module}",
                                   description=doc.split("\n\n")[0])


def markdown_head(*columns: str) -> str:
    """The two lines that start a Markdown table of ``columns``: their names and the rule below."""
    return "| " + " | ".join(columns) + " |\n" + "|---" * len(columns) + "|"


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


def run_jobs(fn, jobs, workers: int | None) -> list:
    """:func:`map_jobs` on at most ``workers`` processes (default: the usable CPUs), never more than jobs."""
    from ..inprocess import usable_cpus

    jobs = list(jobs)
    return map_jobs(fn, jobs, max(1, min(workers or usable_cpus(), len(jobs))))


def output_folder(out: str | None, default: str) -> pathlib.Path:
    """``out``, or out/experiments/<default> under the current directory; made if missing."""
    folder = pathlib.Path(out) if out else pathlib.Path("out") / "experiments" / default
    folder.mkdir(parents=True, exist_ok=True)
    return folder


def write_table(path: pathlib.Path, columns, rows) -> pathlib.Path:
    """Rows (dicts) as CSV in ``columns`` order, an empty cell for None."""
    with path.open("w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(columns)
        for r in rows:
            w.writerow(["" if r[c] is None else r[c] for c in columns])
    return path


def write_summary(folder: pathlib.Path, summary: dict) -> dict:
    """``summary`` as folder/summary.json; returns it with ``out`` (the folder) added for the caller."""
    (folder / "summary.json").write_text(json.dumps(summary, indent=1))
    summary["out"] = str(folder)
    return summary


def library_and_duration(library: str, duration_s: float, refused: type):
    """(name, GaitLibrary, duration [s]) for an experiment, its refusal re-raised as ``refused``."""
    from .transfer import TransferInputError, check_duration, load

    try:
        name, lib = load(library)
        return name, lib, check_duration(duration_s)
    except TransferInputError as e:
        raise refused(str(e)) from None
