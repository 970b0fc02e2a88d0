"""Random transitions: how far the gait can jump at once (paper 3.4, fig. 7).

    flexgait experiment random-transitions --library original [--walks 12] [--duration 120] [--unchecked-starts]
                                           [--seed 7] [--out DIR] [--workers N]

Walks of up to ``duration_s`` from three start points of similar speed (of the library's basis
points nearest its median speed, the first three whose own set walks ``duration_s`` without a
switch; ``--unchecked-starts``: the three nearest), a new target every 20 s drawn uniformly from +-I steps/min and
+-I cm around the current target, for I = 1, 3, 5, 7.5, 10 (the paper's five intervals), control
parameters by the library's five-nearest-neighbour combination. A draw outside the library's
covered region is drawn again (up to 1000 times, then the walk is refused). ``walks`` per start
and interval (the paper: 180 walks in all, 12 per start and interval). Success: the whole
duration without a fall. Each walk has its own seed from (seed, interval, start, walk), so every
walk is reproducible alone.
"""
from __future__ import annotations

import json
import math
import time

import numpy as np

from . import METHOD_HELP, check_method, interpolated, library_and_duration, method_suffix, output_folder, report, run_jobs, run_settings, write_summary, write_table
from .transfer import LIBRARY_HELP

INTERVALS = (1.0, 3.0, 5.0, 7.5, 10.0)      # steps/min and cm
SEGMENT_S = 20.0
COLUMNS = ("interval", "start_row", "walk", "seed", "fell", "fall_time_s", "switches", "targets")


class RandomTransitionsInputError(ValueError):
    """A refused argument; the message names what was wrong and what is allowed."""


def start_rows(library, n: int | None = 3) -> list[int]:
    """The ``n`` (None: all) 0-based rows whose speed (cadence x step length / 60) is nearest the
    median, nearest first."""
    v = library.gait[:, 0] * library.gait[:, 1] / 60.0
    order = [int(i) for i in np.argsort(np.abs(v - np.median(v)), kind="stable")]
    return order if n is None else order[:n]


def _stands(job) -> tuple[int, float | None]:
    """(row, fall time or None): the row's own set walked ``duration_s`` from rest, no switch."""
    import dataclasses

    from ..inprocess import InProcessRunner
    from ..parameter_set import ParameterSet

    library, row, duration_s = job
    res = InProcessRunner(dataclasses.replace(ParameterSet.reference(), control=library.points[row].parameters)
                          ).run(duration_s, [])
    return row, (float(res.fall_time_s) if res.fell else None)


def walking_start_rows(library, duration_s: float, workers: int | None) -> tuple[list[int], list[tuple[int, float]]]:
    """(the three start rows, the rows passed over with their fall times): of the rows nearest the
    median speed, nearest first, the first three whose own set walks the whole ``duration_s``
    without a switch. The paper's start points walk in the original; a point that falls here
    without any switch says nothing about transitions (on the original library row 42, third
    nearest, falls at 33 s). The choice does not depend on ``workers``: candidates are taken in
    order, in batches."""
    from ..inprocess import usable_cpus

    order = start_rows(library, None)
    batch = max(1, workers or usable_cpus())
    chosen, skipped = [], []
    for k in range(0, len(order), batch):
        for row, fall in run_jobs(_stands, [(library, r, duration_s) for r in order[k:k + batch]], batch):
            if fall is not None:
                skipped.append((row, fall))
                continue
            chosen.append(row)
            if len(chosen) == 3:          # candidates after the third in the batch are not looked at
                return chosen, skipped
    raise RandomTransitionsInputError(f"library {library.name}: fewer than three basis points walk {duration_s:g} s "
                                      f"without a switch ({len(chosen)} do)")


def commandable(library, c: float, s: float, method: str = "original") -> bool:
    """Whether a target can be commanded: inside the library's cover, and its interpolation a valid
    set (five neighbours that do not surround a target may extrapolate a swing target out of range)."""
    return library.covers(c, s) and interpolated(library, c, s, method)[0] is not None


def schedule(library, start: int, interval: float, n_switches: int, seed: int,
             method: str = "original") -> list[tuple[float, float]]:
    """The targets after the start gait: each drawn around the previous within +-interval, and
    drawn again until it is commandable."""
    rng = np.random.default_rng(seed)
    c, s = (float(x) for x in library.gait[start])
    out = []
    for _ in range(n_switches):
        for _try in range(1000):
            c2 = c + rng.uniform(-interval, interval)
            s2 = s + rng.uniform(-interval, interval) / 100.0
            if commandable(library, c2, s2, method):
                break
        else:
            raise RandomTransitionsInputError(f"no target within +-{interval:g} of ({c:.1f}, {s:.3f}) inside the "
                                              f"library's covered region with a valid interpolation in 1000 draws")
        c, s = c2, s2
        out.append((c, s))
    return out


def _walk(job) -> dict:
    import dataclasses

    from flexgait_supraspinal.gait_commands import ScheduledCommand

    from ..inprocess import InProcessRunner
    from ..parameter_set import ParameterSet

    interval, start, k, seed, library, duration_s, method = job
    n = max(0, int(math.ceil(duration_s / SEGMENT_S)) - 1)
    targets = schedule(library, start, interval, n, seed, method)
    cp0 = library.points[start].parameters
    sched = [ScheduledCommand.explicit((i + 1) * SEGMENT_S, library.interpolate(c, s, method=method).parameters
                                       .replace(initial_speed_m_s=cp0.initial_speed_m_s), f"target {i + 1}")
             for i, (c, s) in enumerate(targets)]
    res = InProcessRunner(dataclasses.replace(ParameterSet.reference(), control=cp0)).run(duration_s, sched)
    return {"interval": interval, "start_row": start + 1, "walk": k, "seed": seed, "fell": bool(res.fell),
            "fall_time_s": float(res.fall_time_s) if res.fell else None, "switches": len(res.applied),
            "targets": json.dumps([[round(c, 4), round(s, 5)] for c, s in targets])}


def summarize(rows: list[dict]) -> dict:
    """Success rate per interval."""
    by = {}
    for r in rows:
        by.setdefault(r["interval"], []).append(not r["fell"])
    return {"walks": len(rows), "success_rate": {f"{i:g}": sum(v) / len(v) for i, v in sorted(by.items())},
            "successes": {f"{i:g}": sum(v) for i, v in sorted(by.items())}}


def run(library: str, walks: int, duration_s: float, seed: int, out: str | None, workers: int | None,
        method: str = "original", check_starts: bool = True) -> dict:
    if isinstance(walks, bool) or not isinstance(walks, int) or walks < 1:
        raise RandomTransitionsInputError(f"--walks {walks}: not allowed; expected a whole number >= 1 per start "
                                          f"and interval (the paper: 12)")
    name, lib, duration_s = library_and_duration(library, duration_s, RandomTransitionsInputError)
    method = check_method(method, RandomTransitionsInputError)
    skipped = []
    if check_starts:
        starts, skipped = walking_start_rows(lib, duration_s, workers)
    else:
        starts = start_rows(lib)
    jobs = [(iv, st, k, int(np.random.SeedSequence([seed, int(iv * 10), st, k]).generate_state(1)[0]), lib,
             duration_s, method) for iv in INTERVALS for st in starts for k in range(walks)]
    t0 = time.monotonic()
    label = name + method_suffix(method)
    folder = output_folder(out, f"random-transitions-{label}")
    rows = run_jobs(_walk, jobs, workers, folder, run_settings("random-transitions", lib, name, walks=walks,
                                                               duration_s=duration_s, seed=seed, method=method,
                                                               starts=[x + 1 for x in starts]))
    s = summarize(rows)
    write_table(folder / "random_transitions.csv", COLUMNS, rows)
    _plot(rows, folder / "random_transitions.png", label, duration_s)
    rates = ", ".join(f"+-{i}: {s['successes'][i]}/{len(starts) * walks}" for i in s["success_rate"])
    s["line"] = (f"random transitions {label}: walks lasting {duration_s:g} s per interval {rates}; paper: success "
                 f"falls as the interval grows (fig. 7); wall {time.monotonic() - t0:.0f} s")
    s.update(library=name, method=method, start_rows=[x + 1 for x in starts], duration_s=duration_s, seed=seed,
             start_rows_checked=check_starts,
             start_rows_passed_over=[{"row": r + 1, "fall_time_s": f} for r, f in skipped])
    return write_summary(folder, s)


def _plot(rows: list[dict], path, name: str, duration_s: float) -> None:
    """Fig. 7: the share of walks lasting ``duration_s`` per interval, per start point and in all."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(5, 3.2))
    groups = [("all starts", None)] + [(f"start row {r}", r) for r in sorted({r["start_row"] for r in rows})]
    for label, start in groups:
        sel = [r for r in rows if start is None or r["start_row"] == start]
        ivs = sorted({r["interval"] for r in sel})
        rate = [100.0 * np.mean([not r["fell"] for r in sel if r["interval"] == iv]) for iv in ivs]
        ax.plot(ivs, rate, "o-" if start is None else ".--", lw=2 if start is None else 1, label=label)
    ax.set_xlabel("interval: +- steps/min and +- cm around the current gait")
    ax.set_ylabel(f"walks lasting {duration_s:g} s [%]")
    ax.set_ylim(-5, 105)
    ax.set_title(f"random transitions, library {name}", fontsize=8)
    ax.legend(fontsize=6)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def add_arguments(p) -> None:
    p.add_argument("--library", default="original", help=LIBRARY_HELP)
    p.add_argument("--walks", type=int, default=12, help="walks per start point and interval (the paper: 12)")
    p.add_argument("--duration", type=float, default=120.0, help="seconds a walk must last (the paper: 120)")
    p.add_argument("--seed", type=int, default=7)
    p.add_argument("--method", default="original", help=METHOD_HELP)
    p.add_argument("--unchecked-starts", action="store_true",
                   help="start from the three points nearest the median speed even if one falls without a switch "
                        "(default: the three nearest that walk the whole duration unswitched)")
    p.add_argument("--out", default=None)
    p.add_argument("--workers", type=int, default=None)


def main(args) -> int:
    return report("random-transitions", lambda: run(args.library, args.walks, args.duration, args.seed, args.out,
                                                    args.workers, args.method, not args.unchecked_starts),
                  RandomTransitionsInputError, ("random_transitions.csv", "random_transitions.png", "summary.json"))
