"""Transfer: walk each basis gait of a gait library on this body and compare with the recorded gait.

    flexgait experiment transfer --library original [--rows 1,5,7-9] [--duration 20] [--out DIR]
                                 [--workers N] [--write-library FILE]

A library row holds control parameters and the gait (cadence, step length) they produced on the
body the library was recorded on. Each row here walks from rest on the reference parameter set
with its control replaced by the row's, in-process, for ``duration_s``; the realized gait is measured
as the recorded one was, with the original's measures at the end (10 s moving means of the heel
distance held at each double-support onset and of the heading speed, cadence = 60 speed / step
length; gait_measures), the per-step means over the last 10 s beside it. Rows are numbered from 1
as in the file (the library itself counts from 0). Even rows are marked ``held_out``: the
calibration rule reports odd and even rows apart, so a fit to the odd rows can be judged on the
even ones.

``--write-library FILE``: the rows that walk the whole duration and keep their heading, as a gait
library of this body: the same control parameters, each with the gait measured here.
"""
from __future__ import annotations

import csv
import dataclasses
import json
import math
import pathlib
import re
import statistics
import sys
import time

from . import map_jobs

# "near the recorded gait": within these of the recorded cadence and step length
NEAR_CADENCE_STEPS_PER_MIN = 2.0
NEAR_STEP_LENGTH_M = 0.05
# names accepted besides a path: the original model's 98 basis gaits, and this body's own library
# (the one the shipped default set's target commands use)
LIBRARIES = {"original": "basis_library_original.csv", "own": None}
LIBRARY_HELP = "'original' (the original model's 98 basis gaits), 'own' (this body's library) or a library CSV"
EXIT_REFUSED = 2
# a row "keeps its heading" when its speed along +x is at least this share of cadence x step length
HEADING_SPEED_SHARE = 0.9

COLUMNS = ("row", "fell", "fall_time_s", "fall_reason", "cadence_steps_per_min", "step_length_m", "speed_m_s",
           "recorded_cadence_steps_per_min", "recorded_step_length_m", "near_recorded", "held_out",
           "per_step_cadence_steps_per_min", "per_step_step_length_m")


class TransferInputError(ValueError):
    """A refused argument; the message names what was wrong and what is allowed."""


# --- inputs --------------------------------------------------------------------------------------
def load(library: str):
    """(name, GaitLibrary) for a library name (``original``) or the path of a library CSV."""
    from flexgait_supraspinal.library import LibraryFileError, default_library_path, load_library

    if library == "own":
        from ..parameter_set import ParameterSet
        from ..verbs.walk import default_parameter_set

        ps = ParameterSet.load(default_parameter_set())
        if not ps.library:
            raise TransferInputError(f"--library own: the default set {ps.name!r} names no library")
        path, name = pathlib.Path(ps.library), "own"
    elif library in LIBRARIES:
        path = default_library_path().with_name(LIBRARIES[library])
        name = library
    else:
        path = pathlib.Path(library)
        if path.suffix.lower() != ".csv" and not path.exists():
            raise TransferInputError(f"--library {library!r}: not a known library name and no such file; allowed: "
                                     f"{', '.join(LIBRARIES)} or the path of a library CSV")
        name = path.stem
    try:
        return name, load_library(path)
    except LibraryFileError as e:
        raise TransferInputError(f"--library {library!r}: {e}") from None


def parse_rows(spec: str | None, n_rows: int) -> list[int]:
    """1-based row numbers from ``"1,5,7-9"`` (None or ``"all"``: every row), ascending and each
    once; TransferInputError for a malformed item or a row outside 1..n_rows."""
    allowed = f"rows 1-{n_rows} of this library"
    if spec is None or spec.strip().lower() == "all":
        return list(range(1, n_rows + 1))
    rows: set[int] = set()
    for item in spec.split(","):
        m = re.fullmatch(r"\s*(\d+)\s*(?:-\s*(\d+)\s*)?", item)
        if not m:
            raise TransferInputError(f"--rows {spec!r}: {item.strip()!r} is not a row number or a range; expected "
                                     f"comma-separated numbers and ranges such as 1,5,7-9 ({allowed})")
        lo = int(m.group(1))
        hi = int(m.group(2)) if m.group(2) is not None else lo
        if lo > hi:
            raise TransferInputError(f"--rows {spec!r}: range {lo}-{hi} runs backwards; write it {hi}-{lo}")
        for r in (lo, hi):
            if not 1 <= r <= n_rows:
                raise TransferInputError(f"--rows {spec!r}: row {r} is out of range; allowed {allowed}")
        rows.update(range(lo, hi + 1))
    return sorted(rows)


def check_duration(duration_s: float) -> float:
    """``duration_s`` as a float if it is a finite positive number of seconds."""
    if not (isinstance(duration_s, (int, float)) and math.isfinite(duration_s) and duration_s > 0):
        raise TransferInputError(f"--duration {duration_s}: not allowed; expected a finite positive number of "
                                 f"seconds (20 s is the optimization's walk)")
    return float(duration_s)


# --- walking -------------------------------------------------------------------------------------
def near_recorded(result: dict) -> bool | None:
    """Whether a walking row realized its recorded gait (within 2 steps/min and 0.05 m); None
    for a row that fell, False where the realized gait is missing (no steps measured)."""
    if result["fell"]:
        return None
    c, s = result["cadence_steps_per_min"], result["step_length_m"]
    if c is None or s is None:
        return False
    return (abs(c - result["recorded_cadence_steps_per_min"]) <= NEAR_CADENCE_STEPS_PER_MIN
            and abs(s - result["recorded_step_length_m"]) <= NEAR_STEP_LENGTH_M)


def _finite(x) -> float | None:
    # a walk too short for a step in its window measures NaN; None writes as an empty CSV cell
    return float(x) if x is not None and math.isfinite(x) else None


def _walk(job) -> dict:
    """Walk one library row (runs in a worker process). For a row that falls the realized gait
    is the measures at the fall."""
    from ..inprocess import InProcessRunner
    from ..parameter_set import ParameterSet

    row, point, duration_s, pathways = job
    ps = dataclasses.replace(ParameterSet.reference(), control=point.parameters)
    res = InProcessRunner(ps, pathways=pathways).run(duration_s)
    s = res.summary()
    om = s["original_measures"]
    out = {"row": row, "fell": bool(res.fell), "fall_time_s": float(res.fall_time_s) if res.fell else None,
           "fall_reason": res.fall_reason if res.fell else None,
           "cadence_steps_per_min": _finite(om["cadence_steps_per_min"]),
           "step_length_m": _finite(om["mean_step_length_m"]), "speed_m_s": _finite(s["speed_m_s"]),
           "per_step_cadence_steps_per_min": _finite(s["cadence_steps_per_min"]),
           "per_step_step_length_m": _finite(s["step_length_m"]),
           "recorded_cadence_steps_per_min": float(point.cadence_steps_per_min),
           "recorded_step_length_m": float(point.step_length_m), "held_out": row % 2 == 0}
    out["near_recorded"] = near_recorded(out)
    return {c: out[c] for c in COLUMNS}


def transfer_rows(library, rows: list[int], duration_s: float, workers: int = 1, pathways=None) -> list[dict]:
    """One result dict (keys :data:`COLUMNS`) per 1-based row of ``library`` walked for
    ``duration_s``, in the order of ``rows`` whatever the number of worker processes; ``pathways``:
    the delay table (default: the shipped one)."""
    jobs = [(r, library.points[r - 1], duration_s, pathways) for r in rows]
    return map_jobs(_walk, jobs, max(1, min(workers, len(jobs))))


def walking_library(lib, results: list[dict], measurement: str, date: str):
    """A GaitLibrary of the rows in ``results`` that walked the whole run and kept their heading
    (speed along +x >= HEADING_SPEED_SHARE of cadence x step length / 60: a walk that turned
    back measures a step length but no forward speed): each row's control parameters from ``lib``
    with the cadence and step length measured here. None if fewer than three rows qualify (a
    library needs an area of gaits)."""
    from flexgait_supraspinal.library import BasisPoint, GaitLibrary

    points = []
    for r in results:
        c, sl, v = r["cadence_steps_per_min"], r["step_length_m"], r["speed_m_s"]
        if r["fell"] or c is None or sl is None or v is None or v < HEADING_SPEED_SHARE * c * sl / 60.0:
            continue
        src = lib.points[r["row"] - 1]
        points.append(BasisPoint(src.parameters, c, sl, source=f"{src.source} (row {r['row']})",
                                 measurement=measurement, date=date,
                                 notes=f"recorded {src.cadence_steps_per_min:.1f} steps/min, {src.step_length_m:.3f} m"))
    return GaitLibrary(points) if len(points) >= 3 else None


# --- reporting -----------------------------------------------------------------------------------
def summarize(results: list[dict]) -> dict:
    """Counts over the results: rows walking the whole duration (all, odd, even), near the
    recorded gait, and the median fall time (None without falls)."""
    walk = [r for r in results if not r["fell"]]
    odd = [r for r in results if not r["held_out"]]
    even = [r for r in results if r["held_out"]]
    falls = [r["fall_time_s"] for r in results if r["fell"]]
    return {"rows": len(results), "walking": len(walk),
            "odd_rows": len(odd), "odd_walking": sum(not r["fell"] for r in odd),
            "even_rows": len(even), "even_walking": sum(not r["fell"] for r in even),
            "near_recorded": sum(bool(r["near_recorded"]) for r in walk),
            "median_fall_time_s": statistics.median(falls) if falls else None}


def summary_line(name: str, s: dict, duration_s: float, wall_s: float | None = None) -> str:
    """The one-line report, e.g. ``transfer original: 37/98 walk 20 s (odd 19/49, even 18/49); ...``."""
    fall = f"median fall {s['median_fall_time_s']:.1f} s" if s["median_fall_time_s"] is not None else "no falls"
    line = (f"transfer {name}: {s['walking']}/{s['rows']} walk {duration_s:g} s (odd {s['odd_walking']}/"
            f"{s['odd_rows']}, even {s['even_walking']}/{s['even_rows']}); {s['near_recorded']} within "
            f"{NEAR_CADENCE_STEPS_PER_MIN:g} steps/min and {NEAR_STEP_LENGTH_M:g} m; {fall}")
    if wall_s is None:
        return line
    return f"{line}; wall {wall_s:.0f} s" if wall_s >= 10 else f"{line}; wall {wall_s:.1f} s"


def write_csv(results: list[dict], path) -> pathlib.Path:
    """The results as CSV (:data:`COLUMNS`; an empty cell where a value does not apply)."""
    p = pathlib.Path(path)
    with p.open("w", encoding="utf-8", newline="") as fh:
        w = csv.writer(fh, lineterminator="\n")
        w.writerow(COLUMNS)
        for r in results:
            w.writerow(["" if r[c] is None else repr(r[c]) if isinstance(r[c], float) else r[c] for c in COLUMNS])
    return p


def plot(results: list[dict], path, title: str = "") -> pathlib.Path:
    """Recorded and realized gaits on the cadence-step-length plane (PNG)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(8, 6))
    rec = [(r["recorded_cadence_steps_per_min"], r["recorded_step_length_m"]) for r in results]
    ax.scatter(*zip(*rec), s=30, facecolors="none", edgecolors="0.4", label="recorded", zorder=2)
    walked = [r for r in results if not r["fell"] and r["cadence_steps_per_min"] is not None]
    for r in walked:
        ax.plot([r["recorded_cadence_steps_per_min"], r["cadence_steps_per_min"]],
                [r["recorded_step_length_m"], r["step_length_m"]], color="tab:blue", lw=0.7, alpha=0.6, zorder=1)
    if walked:
        ax.scatter([r["cadence_steps_per_min"] for r in walked], [r["step_length_m"] for r in walked], s=22,
                   color="tab:blue", label="realized (walks)", zorder=3)
    fell = [r for r in results if r["fell"]]
    if fell:
        ax.scatter([r["recorded_cadence_steps_per_min"] for r in fell], [r["recorded_step_length_m"] for r in fell],
                   marker="x", s=30, color="tab:red", label="falls (at the recorded gait)", zorder=3)
    ax.set_xlabel("cadence [steps/min]")
    ax.set_ylabel("step length [m]")
    ax.grid(alpha=0.3)
    ax.legend(loc="best", fontsize=8)
    # the summary line is long: break it after the first semicolon
    ax.set_title(title.replace("; ", ";\n", 1), fontsize=9)
    fig.tight_layout()
    p = pathlib.Path(path)
    fig.savefig(p, dpi=120)
    plt.close(fig)
    return p


def run(library: str, rows: str | None, duration_s: float, out: str | None, workers: int | None,
        write_library: str | None = None, exact_links: bool = False) -> dict:
    """Check the inputs, walk the rows, write ``transfer.csv``, ``transfer.png`` and
    ``summary.json`` under ``out`` (default ``out/experiments/transfer-<library name>/``) and
    return the summary (its ``line`` the one-line report)."""
    from ..inprocess import usable_cpus
    from ..report import code_version

    duration_s = check_duration(duration_s)
    name, lib = load(library)
    picked = parse_rows(rows, len(lib))
    if workers is None:
        workers = usable_cpus()
    if workers < 1:
        raise TransferInputError(f"--workers {workers}: not allowed; expected at least 1")
    out_dir = pathlib.Path(out) if out else pathlib.Path("out") / "experiments" / f"transfer-{name}"
    out_dir.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    from flexgait_common.delays import Pathways

    results = transfer_rows(lib, picked, duration_s, workers, Pathways.exact() if exact_links else None)
    wall = time.perf_counter() - t0
    s = summarize(results)
    s.update(line=summary_line(name, s, duration_s, wall), library=name, library_path=str(lib.path),
             duration_s=duration_s, requested_rows=picked, workers=workers, wall_s=wall,
             near_cadence_steps_per_min=NEAR_CADENCE_STEPS_PER_MIN, near_step_length_m=NEAR_STEP_LENGTH_M,
             code_version=code_version(), exact_links=bool(exact_links))
    write_csv(results, out_dir / "transfer.csv")
    plot(results, out_dir / "transfer.png", summary_line(name, s, duration_s))
    if write_library:
        import datetime

        walked = walking_library(lib, results, f"flexgait in-process {duration_s:g} s walk from rest, the original's measures "
                                 f"at its end, code {s['code_version']}", datetime.date.today().isoformat())
        if walked is None:
            raise TransferInputError(f"--write-library {write_library}: fewer than three rows walked and kept their "
                                     "heading; no library written")
        walked.write(write_library)
        s.update(library_written=str(write_library), library_points=len(walked))
    (out_dir / "summary.json").write_text(json.dumps(s, indent=1) + "\n", encoding="utf-8")
    s["out"] = str(out_dir)
    return s


# --- the `flexgait experiment transfer` sub-command ----------------------------------------------
def add_arguments(p) -> None:
    p.add_argument("--library", default="original", metavar="NAME|FILE",
                   help=LIBRARY_HELP + " (default original)")
    p.add_argument("--rows", default=None, metavar="SPEC",
                   help="1-based rows to walk, e.g. 1,5,7-9 (default: all)")
    p.add_argument("--duration", type=float, default=20.0, help="simulated seconds per row (default 20; the gait "
                   "is measured over the last 10 s)")
    p.add_argument("--out", default=None, metavar="DIR",
                   help="output folder (default out/experiments/transfer-<library name>/)")
    p.add_argument("--workers", type=int, default=None, help="worker processes (default: the usable CPUs)")
    p.add_argument("--exact-links", action="store_true",
                   help="no descending and no efferent delay (Pathways.exact: the loops as the original's "
                        "continuous model has them, as near as a tick allows; in-process only)")
    p.add_argument("--write-library", default=None, metavar="FILE",
                   help="write the rows that walk the whole duration and keep their heading as a gait library "
                        "of this body (their gait as measured here) to FILE (CSV)")


def main(args) -> int:
    try:
        s = run(args.library, args.rows, args.duration, args.out, args.workers, args.write_library, args.exact_links)
    except TransferInputError as e:
        print(f"flexgait experiment transfer: {e}", file=sys.stderr)
        return EXIT_REFUSED
    print(f"wrote {s['out']}/transfer.csv, transfer.png, summary.json")
    print(s["line"])
    if s.get("library_written"):
        print(f"wrote {s['library_written']}: {s['library_points']} basis points of this body")
    return 0
