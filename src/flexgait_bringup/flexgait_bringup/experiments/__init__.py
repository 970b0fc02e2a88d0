"""Experiments: scripted studies on the in-process runner (each module runs with ``python -m``)."""
from __future__ import annotations

import argparse
import concurrent.futures as cf
import csv
import hashlib
import json
import pathlib
import subprocess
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


JOURNAL = "jobs.jsonl"      # a run's finished jobs, in its folder: what makes an experiment resumable


def run_jobs(fn, jobs, workers: int | None, folder: pathlib.Path | None = None, settings: dict | None = None) -> list:
    """``[fn(job) for job in jobs]`` on at most ``workers`` processes (default: the usable CPUs).

    With ``folder``, resumable: each job's result is appended to folder/jobs.jsonl as it finishes
    (after a first line holding ``settings``, which must say everything the results depend on); a
    rerun with the same settings walks only the jobs missing there, and returns what an
    uninterrupted run returns (every walk is deterministic). A journal of other settings, or of a
    different number of jobs, is started afresh. Results must survive JSON (floats do, exactly).
    """
    from ..inprocess import usable_cpus

    jobs = list(jobs)
    n = max(1, min(workers or usable_cpus(), len(jobs)))
    if folder is None:
        return map_jobs(fn, jobs, n)
    head = {"settings": settings or {}, "jobs": len(jobs)}
    path = pathlib.Path(folder) / JOURNAL
    done = _read_journal(path, head)
    todo = [i for i in range(len(jobs)) if i not in done]
    with path.open("a" if done else "w") as f:
        if not done:
            f.write(json.dumps(head) + "\n")
        elif not path.read_bytes().endswith(b"\n"):
            f.write("\n")          # after a line cut off mid-write, so the next record stands alone
        for i, result in _each_as_done(fn, jobs, todo, n):
            f.write(json.dumps({"job": i, "result": result}) + "\n")
            f.flush()
            done[i] = result
    return [done[i] for i in range(len(jobs))]


def _read_journal(path: pathlib.Path, head: dict) -> dict:
    """The results a journal holds by job index, if its first line is ``head``; else none. A line
    cut off by an interruption is skipped (its job runs again)."""
    if not path.is_file():
        return {}
    lines = path.read_text().splitlines()
    try:
        if not lines or json.loads(lines[0]) != json.loads(json.dumps(head)):
            return {}
    except ValueError:
        return {}
    done = {}
    for line in lines[1:]:
        try:
            rec = json.loads(line)
            done[int(rec["job"])] = rec["result"]
        except (ValueError, KeyError, TypeError):
            continue
    return {i: r for i, r in done.items() if 0 <= i < head["jobs"]}


def _each_as_done(fn, jobs, todo, workers: int):
    """(index, fn(jobs[index])) for each index of ``todo``, as each finishes."""
    if workers > 1 and len(todo) > 1:
        with cf.ProcessPoolExecutor(min(workers, len(todo))) as ex:
            futures = {ex.submit(fn, jobs[i]): i for i in todo}
            for fut in cf.as_completed(futures):
                yield futures[fut], fut.result()
    else:
        for i in todo:
            yield i, fn(jobs[i])


def file_sha256(path) -> str:
    """The SHA-256 of a file's bytes (hex), or '' if there is no file: a library in run settings."""
    try:
        return hashlib.sha256(pathlib.Path(path).read_bytes()).hexdigest()
    except (OSError, TypeError):
        return ""


def run_settings(experiment: str, library, name: str, **settings) -> dict:
    """What an experiment's results depend on, for its journal (run_jobs): the experiment, its
    settings, the library (name and file hash) and the code version."""
    return {"experiment": experiment, **settings, "library": name,
            "library_sha256": file_sha256(getattr(library, "path", None)), "code": code_version()}


def code_version() -> str:
    """``git describe --always --dirty`` of the code, or 'unknown' outside a checkout."""
    try:
        out = subprocess.run(["git", "describe", "--always", "--dirty"], capture_output=True, text=True, timeout=10,
                             cwd=pathlib.Path(__file__).resolve().parent)
        return out.stdout.strip() or "unknown"
    except (OSError, subprocess.SubprocessError):
        return "unknown"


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
    """``summary`` as folder/summary.json, with the code version it came from (``code``); returns it
    with ``out`` (the folder) added for the caller."""
    summary.setdefault("code", code_version())
    (folder / "summary.json").write_text(json.dumps(summary, indent=1))
    summary["out"] = str(folder)
    return summary


METHOD_HELP = ("how a target's control parameters come from the library: original (default, the paper's "
               "five-neighbour recombination) or simplex (barycentric weights on the triangle of basis points "
               "that holds the target; never a negative weight inside the library's cover)")
EXPERIMENT_METHODS = ("original", "simplex")


def check_method(method: str, refused: type) -> str:
    """``method`` if it is one of :data:`EXPERIMENT_METHODS`; raise ``refused`` naming them otherwise."""
    if method not in EXPERIMENT_METHODS:
        raise refused(f"--method {method!r}: not allowed; expected one of {', '.join(EXPERIMENT_METHODS)}")
    return method


def method_suffix(method: str) -> str:
    """The suffix of a run's folder and name for an interpolation method: none for the paper's."""
    return "" if method == "original" else f"-{method}"


def interpolated(library, c: float, s: float, method: str = "original", **options):
    """(control parameters, '') for the target (c [steps/min], s [m]) by the library's
    recombination ``method`` (``options`` go to GaitLibrary.interpolate), or (None, why) where it
    gives no valid set: five neighbours that do not surround a target extrapolate, and a swing
    target may then leave its range. The experiments refuse such targets."""
    from flexgait_supraspinal.control_parameters import ControlParameterError

    try:
        return library.interpolate(c, s, method=method, **options).parameters, ""
    except (ControlParameterError, ValueError) as e:
        return None, str(e)


def library_and_duration(library: str, duration_s: float, refused: type):
    """(name, GaitLibrary, duration [s]) for an experiment, its refusal re-raised as ``refused``."""
    from .transfer import TransferInputError, check_duration, load

    try:
        name, lib = load(library)
        return name, lib, check_duration(duration_s)
    except TransferInputError as e:
        raise refused(str(e)) from None
