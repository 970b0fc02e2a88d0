"""Generalization: walk gaits no optimization learned, interpolated from a library (paper 3.3, figs. 3-4).

    flexgait experiment generalization --grid coarse|fine|basis --library original [--duration 20]
                                       [--method original|simplex] [--switch-from SET [--switch-at T]]
                                       [--write-library FILE] [--out DIR] [--workers N]

Targets: a lattice over the normal human walking region widened by 10 % of each of its three
interval widths (cadence 91-135 steps/min, step length 0.625-0.925 m, speed 1.105-1.80 m/s), the
points inside all three widened intervals. ``coarse``: 5 x 5 over the widened cadence and step
length ranges, 19 points inside, the paper's 19. ``fine``: 20 x 20, 329 inside; the paper's 340
comes from a lattice it does not describe, and no evenly spaced lattice under this rule gives 340.
``basis``: the library's own gait points (where both methods give a basis point its own set), to
tell a basis set that falls when switched into from one that falls from rest.
Each target's control parameters are the library's five-nearest-neighbour combination (the
original's ``LinearCombinationsNN``, library method ``original``, extrapolating where the target
lies outside the library's points; ``--method simplex``: barycentric weights on the triangle of
basis points that holds it), walked from rest with the reference spinal parameters and
gains, in-process. Success: ``duration_s`` without a fall (the paper: 20 s). The error is realized
minus target gait for the walks that succeed, realized by the original's measures (10 s moving
averages at the walk's end, cadence = 60 v / s, MODEL_REFERENCE 6.1), the measures the
libraries' gaits are labelled with; the per-step means over the last 10 s (60 / mean step time,
heel-to-heel step length at each heel strike) are in the table too.
``--switch-from SET --switch-at T``: each target is reached by a live switch instead, from the
walk of SET at T s (SET's initial speed kept), the way a gait command reaches it.
``--write-library FILE`` (grid ``basis`` only): the library of the basis points whose walk did
not fall, each row as it was (its gait label and provenance), the check it passed added to its
notes; e.g. with ``--switch-from self_selected --duration 25``, the points that walk on when a
gait command switches to them (docs/GAIT_LIBRARY.md).
"""
from __future__ import annotations

import math
import pathlib
import statistics
import time

import numpy as np

from . import METHOD_HELP, check_method, interpolated, library_and_duration, method_suffix, output_folder, report, run_jobs, run_settings, write_summary, write_table
from .transfer import LIBRARY_HELP

GRIDS = {"coarse": 5, "fine": 20, "basis": None}
# the paper's names of the two grids, by their number of targets
GRID_ALIASES = {"19": "coarse", "340": "fine"}
MARGIN = 0.10
COLUMNS = ("target", "cadence_target", "step_length_target", "fell", "fall_time_s", "cadence_steps_per_min",
           "step_length_m", "error_cadence", "error_step_length_m", "refused", "per_step_cadence_steps_per_min",
           "per_step_step_length_m")
PAPER = {"coarse": "12 of 19 stable", "fine": "179 of 340 stable; errors 0.0297 +- 0.0520 m and 0.96 +- 1.76 steps/min",
         "basis": "each basis set walks 100 s from rest (its acceptance)"}


class GeneralizationInputError(ValueError):
    """A refused argument; the message names what was wrong and what is allowed."""


def grid_name(grid: str) -> str:
    """``coarse`` or ``fine`` for a grid given by its name or by the paper's count (19, 340)."""
    grid = GRID_ALIASES.get(str(grid), str(grid))
    if grid not in GRIDS:
        raise GeneralizationInputError(f"--grid {grid!r}: allowed {', '.join(GRIDS)} "
                                       f"(or the paper's counts {', '.join(GRID_ALIASES)})")
    return grid


def targets(grid: str, library=None) -> list[tuple[float, float]]:
    """The lattice's (cadence [steps/min], step length [m]) points inside the widened region; for
    ``basis`` the gait points of ``library`` (a GaitLibrary) in its row order."""
    from flexgait_supraspinal.gait_region import HUMAN_CADENCE_STEPS_PER_MIN, HUMAN_SPEED_M_S, HUMAN_STEP_LENGTH_M

    grid = grid_name(grid)
    if grid == "basis":
        if library is None:
            raise GeneralizationInputError("--grid basis: the targets are a library's points; name the library")
        return [(float(c), float(s)) for c, s in library.gait]
    n = GRIDS[grid]
    (c0, c1), (s0, s1), (v0, v1) = HUMAN_CADENCE_STEPS_PER_MIN, HUMAN_STEP_LENGTH_M, HUMAN_SPEED_M_S
    dc, ds, dv = MARGIN * (c1 - c0), MARGIN * (s1 - s0), MARGIN * (v1 - v0)
    out = []
    for s in np.linspace(s0 - ds, s1 + ds, n):
        for c in np.linspace(c0 - dc, c1 + dc, n):
            v = c * s / 60.0
            if v0 - dv - 1e-12 <= v <= v1 + dv + 1e-12:
                out.append((float(c), float(s)))
    return out


def _walk(job) -> dict:
    """One target (in a worker process): interpolate, walk, measure."""
    import dataclasses

    from ..inprocess import InProcessRunner
    from ..parameter_set import ParameterSet

    k, (c, s), library, duration_s, method, switch = job
    out = {"target": k, "cadence_target": c, "step_length_target": s, "fell": None, "fall_time_s": None,
           "cadence_steps_per_min": None, "step_length_m": None, "error_cadence": None,
           "error_step_length_m": None, "refused": "", "per_step_cadence_steps_per_min": None,
           "per_step_step_length_m": None}
    # a live switch keeps the running set's initial speed (v_init acts only at t = 0)
    v0 = switch[2].control.initial_speed_m_s if switch else None
    control, out["refused"] = interpolated(library, c, s, method, allow_extrapolation=True, initial_speed_m_s=v0)
    if control is None:
        return out
    if switch is None:
        res = InProcessRunner(dataclasses.replace(ParameterSet.reference(), control=control)).run(duration_s)
    else:
        from flexgait_supraspinal.gait_commands import ScheduledCommand

        res = InProcessRunner(switch[2]).run(duration_s, [ScheduledCommand.explicit(switch[1], control, "target")])
    sm = res.summary()
    om = sm["original_measures"]
    fin = lambda x: float(x) if x is not None and math.isfinite(x) else None  # noqa: E731
    out.update(fell=bool(res.fell), fall_time_s=float(res.fall_time_s) if res.fell else None,
               cadence_steps_per_min=fin(om["cadence_steps_per_min"]), step_length_m=fin(om["mean_step_length_m"]),
               per_step_cadence_steps_per_min=fin(sm["cadence_steps_per_min"]),
               per_step_step_length_m=fin(sm["step_length_m"]))
    if not res.fell and out["cadence_steps_per_min"] is not None and out["step_length_m"] is not None:
        out["error_cadence"] = out["cadence_steps_per_min"] - c
        out["error_step_length_m"] = out["step_length_m"] - s
    return out


def summarize(results: list[dict]) -> dict:
    """Stable count, and mean +- SD of the absolute errors of the stable walks (the paper's form)."""
    ok = [r for r in results if r["fell"] is False]
    err_c = [abs(r["error_cadence"]) for r in ok if r["error_cadence"] is not None]
    err_s = [abs(r["error_step_length_m"]) for r in ok if r["error_step_length_m"] is not None]
    stat = lambda x: (statistics.fmean(x), statistics.pstdev(x)) if x else (None, None)  # noqa: E731
    return {"targets": len(results), "stable": len(ok), "refused": sum(bool(r["refused"]) for r in results),
            "abs_error_cadence_mean_sd": stat(err_c), "abs_error_step_length_m_mean_sd": stat(err_s)}


def run(library: str, grid: str, duration_s: float, out: str | None, workers: int | None,
        method: str = "original", switch_from: str | None = None, switch_at_s: float = 10.0,
        write_library: str | None = None) -> dict:
    name, lib, duration_s = library_and_duration(library, duration_s, GeneralizationInputError)
    method = check_method(method, GeneralizationInputError)
    switch = _check_switch(switch_from, switch_at_s, duration_s)
    grid = grid_name(grid)
    if write_library and grid != "basis":
        raise GeneralizationInputError(f"--write-library {write_library}: allowed with --grid basis only (a library "
                                       f"of the basis points that walked); got --grid {grid}")
    pts = targets(grid, lib)
    t0 = time.monotonic()
    jobs = [(k + 1, p, lib, duration_s, method, switch) for k, p in enumerate(pts)]
    label = name + method_suffix(method) + (f"-from-{switch[0]}" if switch else "")
    folder = output_folder(out, f"generalization-{grid}-{label}")
    results = run_jobs(_walk, jobs, workers, folder, run_settings("generalization", lib, name, grid=grid,
                                                                  duration_s=duration_s, method=method,
                                                                  switch=list(switch[:2]) if switch else None))
    s = summarize(results)
    write_table(folder / "generalization.csv", COLUMNS, results)
    _plot(results, folder / "generalization.png", f"{name} ({method}), {grid} grid: {s['stable']} of {s['targets']} stable")
    ec, es = s["abs_error_cadence_mean_sd"], s["abs_error_step_length_m_mean_sd"]
    err = (f"; errors {es[0]:.4f} +- {es[1]:.4f} m and {ec[0]:.2f} +- {ec[1]:.2f} steps/min" if ec[0] is not None
           else "")
    how = f", switched at {switch[1]:g} s from {switch[0]}" if switch else ""
    s["line"] = (f"generalization {label}, {grid} grid: {s['stable']} of {s['targets']} stable over {duration_s:g} s{how}"
                 f"{err}; paper: {PAPER[grid]}; wall {time.monotonic() - t0:.0f} s")
    s.update(library=name, method=method, grid=grid, duration_s=duration_s,
             switch_from=switch[0] if switch else None, switch_at_s=switch[1] if switch else None)
    if write_library:
        s.update(library_written=str(_write_walking(lib, results, write_library, duration_s, switch)))
    return write_summary(folder, s)


def _write_walking(lib, results: list[dict], path: str, duration_s: float, switch) -> pathlib.Path:
    """The basis points of ``lib`` whose walk (``results``, in row order) did not fall, as a
    library at ``path``, each with the check it passed in its notes."""
    import dataclasses

    from flexgait_supraspinal.library import MIN_POINTS, library_from_points

    from . import code_version

    how = (f"walks {duration_s:g} s with a live switch into it at {switch[1]:g} s from {switch[0]}" if switch
           else f"walks {duration_s:g} s from rest")
    check = f"kept: {how} (flexgait experiment generalization --grid basis, code {code_version()})"
    kept = [dataclasses.replace(pt, notes=f"{pt.notes}; {check}" if pt.notes else check)
            for pt, r in zip(lib.points, results) if r["fell"] is False]
    if len(kept) < MIN_POINTS:
        raise GeneralizationInputError(f"--write-library {path}: {len(kept)} basis points walked, fewer than the "
                                       f"{MIN_POINTS} a library needs; no library written")
    return library_from_points(kept).write(path)


def _check_switch(switch_from: str | None, switch_at_s: float, duration_s: float):
    """(set name, switch time, the set) for ``--switch-from``, or None; refuses a set that does not
    load and a switch time outside the walk."""
    if not switch_from:
        return None
    from ..parameter_set import ParameterSet, ParameterSetError

    try:
        start = ParameterSet.load(switch_from)
    except ParameterSetError as e:
        raise GeneralizationInputError(f"--switch-from {switch_from}: {e}") from None
    if not (isinstance(switch_at_s, (int, float)) and math.isfinite(switch_at_s) and 0 < switch_at_s < duration_s):
        raise GeneralizationInputError(f"--switch-at {switch_at_s}: not allowed; expected a time inside the walk, "
                                       f"0 < T < {duration_s:g} s")
    return (switch_from, float(switch_at_s), start)


def _plot(results: list[dict], path: pathlib.Path, title: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 4.5))
    for r in results:
        c, s = r["cadence_target"], r["step_length_target"]
        if r["fell"] is False:
            ax.plot(c, s, "o", mfc="none", mec="tab:blue")
            if r["cadence_steps_per_min"] is not None:
                ax.annotate("", (r["cadence_steps_per_min"], r["step_length_m"]), (c, s),
                            arrowprops={"arrowstyle": "->", "color": "tab:blue", "lw": 0.8})
        else:
            ax.plot(c, s, "x", color="tab:red")
    ax.set_xlabel("cadence [steps/min]")
    ax.set_ylabel("step length [m]")
    ax.set_title(f"{title} (o stable: target -> realized; x fell or refused)", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def add_arguments(p) -> None:
    p.add_argument("--grid", default="coarse", help=f"{' or '.join(GRIDS)}, or the paper's 19 or 340 for the first two (default "
                        f"coarse, the paper's 19 targets; fine has 329; basis: the library's own points; see the module "
                        f"docstring)")
    p.add_argument("--library", default="original", help=LIBRARY_HELP)
    p.add_argument("--duration", type=float, default=20.0, help="seconds a walk must last to count as stable")
    p.add_argument("--method", default="original", help=METHOD_HELP)
    p.add_argument("--switch-from", default=None, metavar="SET",
                   help="instead of walking each target from rest, walk the parameter set SET and switch to the "
                        "target's parameters at --switch-at (a live gait switch, initial speed kept)")
    p.add_argument("--switch-at", type=float, default=10.0, metavar="T", help="seconds into the walk (default 10)")
    p.add_argument("--write-library", default=None, metavar="FILE",
                   help="with --grid basis: write the library of the basis points whose walk did not fall")
    p.add_argument("--out", default=None)
    p.add_argument("--workers", type=int, default=None)


def main(args) -> int:
    return report("generalization", lambda: run(args.library, args.grid, args.duration, args.out, args.workers,
                                                args.method, args.switch_from, args.switch_at,
                                                args.write_library), GeneralizationInputError, ("generalization.csv", "generalization.png", "summary.json"))
