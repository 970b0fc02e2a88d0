"""Transitions: walk paths of gaits switched in real time (paper 3.4, figs. 5-6).

    flexgait experiment transitions --library original [--segment 20] [--runner inprocess|graph]
        [--points basis|interpolated [--method M]] [--blend S] [--paths 1,2,...] [--out DIR] [--workers N]

Six paths of seven gaits each, ``segment_s`` per gait (the paper: 20 s, 140 s a path),
switched irrespective of the gait phase by the planner's scheduled commands; the first gait walks
from rest with its interpolated initial speed, later ones keep the running gait (v_init acts at
t = 0 only). Three paths change speed at a constant cadence/step-length ratio (the ratios of the
human region's centre and of its two quarter points along its cadence range), three keep a constant speed
(the region's centre speed and the two quarter speeds) while the ratio changes. Each path runs
through the part of its line inside the library's covered region, seven evenly spaced targets.
The paper shows its paths only in figures; these are this project's, by that rule. ``--points
basis`` (default): the paper walks basis points ("we initialize the model with the parameter
vector of the first basis point ... switch the control parameters to the subsequent set"; its
random transitions are where recombined sets are switched), so each of the seven targets is
replaced by the nearest basis point not yet on the path, walked with its own set, its gait label
the target. ``--points interpolated``: the evenly spaced targets themselves, their parameters by
the library's recombination ``--method`` (default ``original``, five nearest neighbours), a
harder test than the paper's. Reference spinal parameters and gains throughout. Per segment: the realized gait at its end by the original's
measures (10 s moving averages, the measures the libraries are labelled with) against the target,
the per-step means of its last 10 s beside them; a path that falls ends there. ``--runner graph`` walks each path through the ROS 2 node
graph instead, one path after the other, the switches sent over /gait_command and every path
recorded to a bag under DIR/bags; it gives the same rows as the in-process runner
(test_experiment_transitions.py), the cost being wall time (the graph runs at about real time).
"""
from __future__ import annotations

import math
import pathlib
import time

import numpy as np

from . import METHOD_HELP, check_method, interpolated, method_suffix, output_folder, report, run_jobs, run_settings, write_summary, write_table
from .transfer import LIBRARY_HELP

N_PATHS, N_GAITS = 6, 7
COLUMNS = ("path", "kind", "segment", "t_start_s", "cadence_target", "step_length_target", "fell", "fall_time_s",
           "cadence_steps_per_min", "step_length_m", "error_cadence", "error_step_length_m", "refused",
           "per_step_cadence_steps_per_min", "per_step_step_length_m")
STEP_COLUMNS = ("path", "t_s", "cadence_steps_per_min", "step_length_m")
PAPER = "six paths, no falls; mean (max) error 0.53 (4.60) cm and 0.25 (1.08) steps/min"


class TransitionsInputError(ValueError):
    """A refused argument; the message names what was wrong and what is allowed."""


def paths(library) -> list[dict]:
    """The six paths: ``{"kind", "targets": [(cadence, step length), ...] x 7}`` inside ``library``."""
    from flexgait_supraspinal.gait_region import HUMAN_CADENCE_STEPS_PER_MIN, HUMAN_STEP_LENGTH_M

    (c0, c1), (s0, s1) = HUMAN_CADENCE_STEPS_PER_MIN, HUMAN_STEP_LENGTH_M
    cm, sm = (c0 + c1) / 2, (s0 + s1) / 2
    out = []
    # constant ratio r = c / s (speed changes): c = r s over the step lengths
    for c_ref in (cm - (c1 - c0) / 4, cm, cm + (c1 - c0) / 4):
        r = c_ref / sm
        line = [(r * s, s) for s in np.linspace(s0 - 0.2, s1 + 0.2, 400)]
        out.append({"kind": f"ratio {r:.1f} steps/min per m", "targets": _inside(library, line)})
    # constant speed v = c s / 60 (ratio changes): s = 60 v / c over the cadences
    for v in (cm * sm / 60 * f for f in (0.85, 1.0, 1.15)):
        line = [(c, 60 * v / c) for c in np.linspace(c0 - 20, c1 + 20, 400)]
        out.append({"kind": f"speed {v:.2f} m/s", "targets": _inside(library, line)})
    return out


def basis_paths(library) -> list[dict]:
    """The six paths through basis points (the paper's: "we initialize the model with the parameter
    vector of the first basis point ... switch the control parameters to the subsequent set"; its
    random transitions are the experiment that recombines): for each of a path's seven targets
    (:func:`paths`), the nearest basis point not yet on the path (normalized gait space), in the
    path's order; each walked with its own set, its target its own gait label. ``rows``: 0-based."""
    out = []
    for p in paths(library):
        rows = []
        for c, s in p["targets"]:
            order, _ = library.nearest(c, s, k=len(library))
            rows.append(next(int(r) for r in order if int(r) not in rows))
        out.append({"kind": p["kind"], "rows": rows,
                    "targets": [(float(library.gait[r][0]), float(library.gait[r][1])) for r in rows]})
    return out


POINTS = ("basis", "interpolated")


def _inside(library, line) -> list[tuple[float, float]]:
    """Seven evenly spaced points of the longest run of ``line`` inside the library's cover."""
    inside = [library.covers(c, s) for c, s in line]
    best, cur = (0, -1), None
    for i, ok in enumerate(inside + [False]):
        if ok and cur is None:
            cur = i
        elif not ok and cur is not None:
            if i - 1 - cur > best[1] - best[0]:
                best = (cur, i - 1)
            cur = None
    if best[1] < best[0] + 1:
        raise TransitionsInputError(f"library {library.name}: a transition path has no stretch inside the "
                                    f"library's covered region")
    pts = np.array(line[best[0]:best[1] + 1])
    idx = np.linspace(0, len(pts) - 1, N_GAITS).round().astype(int)
    return [(float(c), float(s)) for c, s in pts[idx]]


def _path_run(path: dict, library, seg_s: float, method: str = "original"):
    """(the parameter set the path starts with, its schedule of switches, the targets it walks, the
    refusal of the next target or ''): a path ends before the first target that the library's
    interpolation turns into an invalid set (five neighbours that do not surround it extrapolate)."""
    import dataclasses

    from flexgait_supraspinal.gait_commands import ScheduledCommand

    from ..parameter_set import ParameterSet

    ctrl, refused = [], ""
    if "rows" in path:                        # basis points: their own sets
        ctrl = [library.points[r].parameters for r in path["rows"]]
    else:
        for c, s in path["targets"]:
            control, refused = interpolated(library, c, s, method, allow_extrapolation=True)
            if control is None:
                break
            ctrl.append(control)
    if not ctrl:
        return None, [], 0, refused
    v0 = ctrl[0].initial_speed_m_s
    ps = dataclasses.replace(ParameterSet.reference(), control=ctrl[0])
    if path.get("blend_s") is not None:      # --blend: the planner's switch blend instead of its own
        ps = dataclasses.replace(ps, planner=ps.planner.with_constants(gait_transition_s=float(path["blend_s"])))
    sched = [ScheduledCommand.explicit(i * seg_s, cp.replace(initial_speed_m_s=v0), f"gait {i + 1}")
             for i, cp in enumerate(ctrl) if i > 0]
    return ps, sched, len(ctrl), refused


def _walk(job) -> dict:
    """One path in one in-process run (in a worker process): the segments' rows and the steps."""
    from ..inprocess import InProcessRunner

    k, path, library, seg_s, method = job
    ps, sched, n, refused = _path_run(path, library, seg_s, method)
    if n == 0:
        return {"rows": _rows(k, path, seg_s, False, math.nan, None, 0, refused), "steps": []}
    res = InProcessRunner(ps).run(seg_s * n, sched)
    return {"rows": _rows(k, path, seg_s, res.fell, res.fall_time_s, res.measures, n, refused),
            "steps": _steps(k, res.measures)}


def _steps(k: int, measures) -> list[dict]:
    """Each step of path ``k``: its heel strike's time, cadence (60 / step time) and step length."""
    return [{"path": k, "t_s": st.t_s, "cadence_steps_per_min": 60.0 / st.step_time_s, "step_length_m": st.step_length_m}
            for st in measures.steps if math.isfinite(st.step_time_s) and st.step_time_s > 0]


def _walk_graph(k: int, path: dict, library, seg_s: float, method: str, folder) -> dict:
    """One path through the ROS 2 node graph, recorded to ``folder/bags/path<k>``: its rows and steps."""
    import shutil

    from flexgait_common.delays import Pathways
    from flexgait_sim.gait_measures import GaitMeasures, StepRecord

    from ..graph import GraphLauncher

    ps, sched, n, refused = _path_run(path, library, seg_s, method)
    if n == 0:
        return {"rows": _rows(k, path, seg_s, False, math.nan, None, 0, refused), "steps": []}
    duration = seg_s * n
    work = folder / "work" / f"path{k}"
    launcher = GraphLauncher(work, ps, duration_s=duration, pace="fast", bag_dir=folder / "bags", run_id=f"path{k}",
                             manifest={"experiment": "transitions", "path": k, "kind": path["kind"]})
    with launcher:
        launcher.start(sched)
        res = launcher.wait(timeout_s=120.0 + 20.0 * duration)
    launcher.collect_logs()
    if not res.ok or not res.summary:
        raise RuntimeError(f"transitions: path {k} in the node graph did not finish: {res.message} "
                           f"(logs: {folder / 'bags' / f'path{k}'})")
    shutil.rmtree(folder / "work", ignore_errors=True)
    # the plant node's per-step records are the measures' own (the same GaitMeasures): the window
    # statistics below are computed from them exactly as the in-process runner computes its own
    measures = GaitMeasures(tick_s=Pathways.load().tick_s)
    measures.steps = [StepRecord(**s) for s in res.summary["steps"]]
    measures.restore_samples(res.summary["samples"])
    fell = bool(res.summary.get("fell"))
    t_fall = res.summary.get("fall_time_s")
    return {"rows": _rows(k, path, seg_s, fell, float(t_fall) if t_fall is not None else math.nan, measures, n,
                          refused), "steps": _steps(k, measures)}


def _rows(k: int, path: dict, seg_s: float, fell: bool, fall_time_s: float, measures, walked: int,
          refused: str = "") -> list[dict]:
    """Per segment: the realized gait at its end against its target, by the original's measures
    (the 10 s moving averages, GaitMeasures.original_window; the per-step means of its last 10 s
    beside them), up to a fall; after
    the ``walked`` segments, a row for the target that was refused (``refused``: why), if any."""
    rows = []
    for i, (c, s) in enumerate(path["targets"]):
        t0, t1 = i * seg_s, (i + 1) * seg_s
        row = {"path": k, "kind": path["kind"], "segment": i + 1, "t_start_s": t0, "cadence_target": c,
               "step_length_target": s, "fell": bool(fell and fall_time_s <= t1),
               "fall_time_s": float(fall_time_s) if fell else None, "cadence_steps_per_min": None,
               "step_length_m": None, "error_cadence": None, "error_step_length_m": None, "refused": "",
               "per_step_cadence_steps_per_min": None, "per_step_step_length_m": None}
        if i >= walked:
            row.update(fell=None, fall_time_s=None, refused=refused)
            rows.append(row)
            break
        if not fell or fall_time_s > t1:
            o = measures.original_window(t1)
            if math.isfinite(o["cadence_steps_per_min"]) and math.isfinite(o["mean_step_length_m"]):
                row.update(cadence_steps_per_min=o["cadence_steps_per_min"], step_length_m=o["mean_step_length_m"],
                           error_cadence=o["cadence_steps_per_min"] - c, error_step_length_m=o["mean_step_length_m"] - s)
            w = measures.window_stats(max(t0, t1 - 10.0), t1)
            row.update(per_step_cadence_steps_per_min=_finite(w["cadence_steps_per_min"]),
                       per_step_step_length_m=_finite(w["step_length_m"]))
        rows.append(row)
        if row["fell"]:
            break
    return rows


def _finite(x: float):
    return float(x) if math.isfinite(x) else None


def summarize(rows: list[dict]) -> dict:
    """Falls per path, and the mean (max) absolute errors of the measured segments, as the paper."""
    paths_fell = sorted({r["path"] for r in rows if r["fell"]})
    paths_refused = sorted({r["path"] for r in rows if r.get("refused")} - set(paths_fell))
    ec = [abs(r["error_cadence"]) for r in rows if r["error_cadence"] is not None]
    es = [abs(r["error_step_length_m"]) for r in rows if r["error_step_length_m"] is not None]
    m = lambda x: (float(np.mean(x)), float(np.max(x))) if x else (None, None)  # noqa: E731
    return {"paths": len({r["path"] for r in rows}), "paths_fell": paths_fell, "paths_refused": paths_refused,
            "segments_measured": len(ec),
            "abs_error_cadence_mean_max": m(ec), "abs_error_step_length_m_mean_max": m(es)}


RUNNERS = ("inprocess", "graph")


def parse_paths(text: str | None) -> list[int]:
    """``--paths 1,3``: which of the six paths to walk (1-based); None or '' for all."""
    if not text:
        return list(range(1, N_PATHS + 1))
    try:
        ks = [int(x) for x in str(text).split(",")]
    except ValueError:
        ks = []
    if not ks or any(not 1 <= k <= N_PATHS for k in ks) or len(set(ks)) != len(ks):
        raise TransitionsInputError(f"--paths {text}: not allowed; expected distinct path numbers from 1 to "
                                    f"{N_PATHS}, comma-separated (e.g. 1,4)")
    return sorted(ks)


def run(library: str, segment_s: float, out: str | None, workers: int | None, runner: str = "inprocess",
        which: str | None = None, method: str = "original", points: str = "basis",
        blend_s: float | None = None) -> dict:
    from .transfer import TransferInputError, load

    if not (isinstance(segment_s, (int, float)) and math.isfinite(segment_s) and segment_s > 0):
        raise TransitionsInputError(f"--segment {segment_s}: not allowed; expected a finite positive number of "
                                    f"seconds per gait (the paper: 20)")
    if runner not in RUNNERS:
        raise TransitionsInputError(f"--runner {runner}: not allowed; expected one of {', '.join(RUNNERS)}")
    chosen = parse_paths(which)
    method = check_method(method, TransitionsInputError)
    if blend_s is not None and not (isinstance(blend_s, (int, float)) and math.isfinite(blend_s) and blend_s >= 0):
        raise TransitionsInputError(f"--blend {blend_s}: not allowed; expected seconds >= 0 over which a switch "
                                    f"blends the two sets (0: the paper's jump; default: the planner's own, 2 s)")
    if points not in POINTS:
        raise TransitionsInputError(f"--points {points}: not allowed; expected basis (the paper's: basis points "
                                    f"along each path, their own sets) or interpolated (evenly spaced targets, "
                                    f"recombined by --method)")
    try:
        name, lib = load(library)
    except TransferInputError as e:
        raise TransitionsInputError(str(e)) from None
    ps_ = basis_paths(lib) if points == "basis" else paths(lib)
    if blend_s is not None:
        ps_ = [dict(p, blend_s=float(blend_s)) for p in ps_]
    t0 = time.monotonic()
    label = (name + ("-basis" if points == "basis" else method_suffix(method))
             + (f"-blend{blend_s:g}s" if blend_s is not None else ""))
    folder = output_folder(out, f"transitions-{label}")
    jobs = [(k, ps_[k - 1], lib, segment_s, method) for k in chosen]
    if runner == "graph":
        # one path at a time: the graph's nodes take the machine's cores
        walks = [_walk_graph(*job, folder) for job in jobs]
    else:
        settings = run_settings("transitions", lib, name, segment_s=segment_s, paths=chosen, method=method,
                                points=points, blend_s=blend_s)
        walks = run_jobs(_walk, jobs, workers, folder, settings)
    rows = [r for w in walks for r in w["rows"]]
    steps = [st for w in walks for st in w["steps"]]
    s = summarize(rows)
    write_table(folder / "transitions.csv", COLUMNS, rows)
    write_table(folder / "transitions_steps.csv", STEP_COLUMNS, steps)
    _plot([ps_[k - 1] for k in chosen], chosen, steps, segment_s, folder / "transitions.png", label)
    ec, es = s["abs_error_cadence_mean_max"], s["abs_error_step_length_m_mean_max"]
    err = (f"; mean (max) error {es[0] * 100:.2f} ({es[1] * 100:.2f}) cm and {ec[0]:.2f} ({ec[1]:.2f}) steps/min "
           f"over {s['segments_measured']} segments" if ec[0] is not None else "")
    cut = (f" ({len(s['paths_refused'])} cut short before a target the interpolation turns into an invalid set)"
           if s["paths_refused"] else "")
    whole = s["paths"] - len(s["paths_fell"]) - len(s["paths_refused"])
    s["line"] = (f"transitions {label}: {whole} of {s['paths']} paths walked whole without a fall{cut}"
                 f"{err}; paper: {PAPER}; wall {time.monotonic() - t0:.0f} s")
    s.update(library=name, method=method if points == "interpolated" else None, points=points, blend_s=blend_s,
             segment_s=segment_s,
             runner=runner, paths_walked=chosen, targets=[ps_[k - 1]["targets"] for k in chosen],
             kinds=[ps_[k - 1]["kind"] for k in chosen],
             basis_rows=[[r + 1 for r in ps_[k - 1]["rows"]] for k in chosen] if points == "basis" else None)
    return write_summary(folder, s)


def _plot(walked_paths, numbers, steps, seg_s: float, path: pathlib.Path, name: str) -> None:
    """Figs. 5-6: per path, each step's cadence and step length against time, the targets as steps."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(len(numbers), 2, figsize=(10, 1.9 * len(numbers) + 0.6), squeeze=False, sharex=True)
    for row, (p, k) in enumerate(zip(walked_paths, numbers)):
        mine = [st for st in steps if st["path"] == k]
        for col, (key, unit, target) in enumerate((("cadence_steps_per_min", "steps/min", 0),
                                                   ("step_length_m", "m", 1))):
            ax = axes[row][col]
            tt = [i * seg_s for i in range(len(p["targets"]) + 1)]
            vals = [t[target] for t in p["targets"]]
            ax.step(tt, vals + vals[-1:], where="post", color="0.5", lw=1, label="target")
            ax.plot([st["t_s"] for st in mine], [st[key] for st in mine], ".", ms=2, color="tab:blue",
                    label="each step")
            ax.set_ylabel(f"{unit}", fontsize=7)
            ax.tick_params(labelsize=7)
            if col == 0:
                ax.set_title(f"path {k}: {p['kind']}", fontsize=7, loc="left")
    for ax in axes[-1]:
        ax.set_xlabel("time [s]", fontsize=7)
    axes[0][1].legend(fontsize=6, loc="upper right")
    fig.suptitle(f"transitions, library {name}: cadence (left) and step length (right) of each step", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def add_arguments(p) -> None:
    p.add_argument("--library", default="original", help=LIBRARY_HELP)
    p.add_argument("--segment", type=float, default=20.0, help="seconds per gait (the paper: 20)")
    p.add_argument("--out", default=None)
    p.add_argument("--workers", type=int, default=None, help="in-process walks in parallel (the graph runs one at a time)")
    p.add_argument("--runner", default="inprocess", help="inprocess (default) or graph: each path through the ROS 2 "
                   "node graph, switched over /gait_command and recorded to a bag under DIR/bags")
    p.add_argument("--paths", default=None, help="which paths to walk, e.g. 1,4 (default: all six)")
    p.add_argument("--points", default="basis", help="basis (default, the paper's): each path's seven gaits are "
                   "basis points near its line, walked with their own sets; interpolated: seven evenly spaced "
                   "targets on the line, recombined by --method")
    p.add_argument("--method", default="original", help=f"with --points interpolated: {METHOD_HELP}")
    p.add_argument("--blend", type=float, default=None, metavar="S",
                   help="seconds over which a switch blends the two sets (0: the paper's jump; default: the "
                        "planner's constant gait_transition_s, 2 s)")


def main(args) -> int:
    return report("transitions", lambda: run(args.library, args.segment, args.out, args.workers, args.runner,
                                             args.paths, args.method, args.points, args.blend),
                  TransitionsInputError, ("transitions.csv", "transitions_steps.csv", "transitions.png", "summary.json"))
