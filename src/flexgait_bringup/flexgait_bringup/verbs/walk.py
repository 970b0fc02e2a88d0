"""``flexgait walk``: the main job. Start the node set (or the in-process runner), walk, apply the
scheduled gait switches, record the run, and report per stride and in summary.

    flexgait walk --duration 30 --switch 15 115 0.75
    flexgait walk --runner inprocess --gait 110 0.8 --json
"""
from __future__ import annotations

import json
import math
import pathlib
import sys


def add_arguments(p) -> None:
    p.add_argument("--duration", type=float, default=30.0, help="simulated seconds (default 30)")
    p.add_argument("--gait", nargs=2, type=float, metavar=("CADENCE", "STEP_LENGTH"),
                   help="start at this target gait [steps/min, m] (interpolated from the gait library)")
    p.add_argument("--switch", nargs=3, type=float, action="append", default=[], metavar=("T", "CADENCE", "STEP_LENGTH"),
                   help="at simulated time T [s] switch to this target gait (repeatable)")
    p.add_argument("--switch-to", nargs=2, action="append", default=[], metavar=("T", "SET"),
                   help="at simulated time T [s] switch to the control parameters of a walking parameter set "
                        "(a shipped name such as original_row_91, or a .yaml path; repeatable)")
    p.add_argument("--runner", choices=["graph", "inprocess"], default="graph",
                   help="graph: the ROS 2 node set as separate processes (default); inprocess: one process")
    p.add_argument("--pace", choices=["realtime", "fast"], default="fast", help="graph pacing (default fast)")
    p.add_argument("--record", default=None, metavar="DIR", help="bag directory (default: bags/ of the repository)")
    p.add_argument("--no-record", action="store_true", help="do not record a bag")
    p.add_argument("--threads", type=int, choices=[1, 2], default=1,
                   help="inprocess with --no-record: 2 runs the planner and spinal cord on a second thread beside "
                        "the plant (the same bits, about 1.3x faster here, two cores busy; default 1)")
    p.add_argument("--exact-links", action="store_true",
                   help="inprocess: no descending and no efferent delay (the original has neither; the node graph "
                        "needs a tick on every link), the reflex loops' delays kept (Pathways.exact)")
    p.add_argument("--seed", type=int, default=0, help="recorded with the run (the model itself is deterministic)")
    p.add_argument("--params", default=None, metavar="FILE",
                   help="walking parameter set (default: the shipped self-selected set)")
    p.add_argument("--run-id", default=None, help="name of the run (default: UTC time + random suffix)")
    p.add_argument("--json", action="store_true", help="print the summary as one JSON object")
    p.add_argument("--video", action="store_true", help="render the run's video next to its bag")
    p.add_argument("--timeout", type=float, default=None, help="wall-clock limit of a graph run [s]")
    p.add_argument("--model", default="human_3d", help="model parameter file (name or path)")
    from .graph import add_live_arguments

    add_live_arguments(p)


def _fail(msg: str) -> int:
    print(f"flexgait walk: {msg}", file=sys.stderr)
    return 2


def _label(cadence: float, step_length: float) -> str:
    """How a switch is named in a run's list of applied switches."""
    return f"{cadence:g} steps/min, {step_length:g} m"


def default_parameter_set() -> str:
    from ..parameter_set import shipped_path

    return "self_selected" if shipped_path("self_selected").exists() else "reference"


def main(args) -> int:
    from flexgait_sim.params import ModelFileError, load_model
    from flexgait_supraspinal.control_parameters import GaitRequestError
    from flexgait_supraspinal.gait_commands import GaitRequest, ScheduledCommand, resolve
    from flexgait_supraspinal.library import LibraryFileError

    from .. import report
    from ..parameter_set import ParameterSet, ParameterSetError

    if not (math.isfinite(args.duration) and args.duration > 0):
        return _fail(f"--duration: {args.duration} is not allowed (a positive number of seconds)")
    if args.live:
        from .graph import live_options

        if args.runner != "graph":
            return _fail("--live serves the node graph: it needs --runner graph")
        try:
            live_options(args)
        except ValueError as exc:
            return _fail(str(exc))
    if args.exact_links and (args.runner != "inprocess" or args.threads == 2):
        return _fail("--exact-links is for the in-process runner on one thread (a node graph's links and the "
                     "two-thread loop need a tick each): add --runner inprocess")
    if args.threads == 2 and (args.runner != "inprocess" or not args.no_record):
        # the graph's nodes are processes already, and a recorded in-process run steps tick by tick in Python
        return _fail("--threads 2 is for the in-process runner without recording: add --runner inprocess --no-record")
    if args.threads == 2:
        from ..inprocess import usable_cpus

        if usable_cpus() < 2:
            return _fail(f"--threads 2 needs two processors; this process may use {usable_cpus()}")
        from flexgait_common.delays import Pathways

        from ..inprocess import two_thread_refusal

        why = two_thread_refusal(Pathways.load())
        if why:
            return _fail(f"--threads 2 is not possible: {why}")
    try:
        model = load_model(args.model)
        ps = ParameterSet.load(args.params or default_parameter_set())
    except (ModelFileError, ParameterSetError) as exc:
        return _fail(str(exc))
    schedule = []
    try:
        library = ps.gait_library() if (args.gait or args.switch) else None
        if args.gait:
            ps.control = resolve(GaitRequest.target(*args.gait), library, ps.library_method).control
        for t, c, s in sorted(args.switch):
            if not (math.isfinite(t) and 0 <= t < args.duration):
                return _fail(f"--switch: time {t} is not inside the run (0 to {args.duration} s)")
            schedule.append(ScheduledCommand.build(GaitRequest.target(c, s, apply_at_s=t), library,
                                                   label=_label(c, s), method=ps.library_method,
                                                   keep_initial_speed=ps.control.initial_speed_m_s))
    except GaitRequestError as exc:
        return _fail(f"gait target refused ({exc.field}): {exc.reason}")
    except LibraryFileError as exc:
        return _fail(f"gait library: {exc}")
    for t_text, name in args.switch_to:
        try:
            t = float(t_text)
        except ValueError:
            return _fail(f"--switch-to: time {t_text!r} is not a number of seconds")
        if not (math.isfinite(t) and 0 <= t < args.duration):
            return _fail(f"--switch-to: time {t_text} is not inside the run (0 to {args.duration} s)")
        try:
            other = ParameterSet.load(name)
        except ParameterSetError as exc:
            return _fail(f"--switch-to: {exc}")
        # only the control section switches live; a set learned for other spinal parameters or
        # gains would be switched into a body it was not optimized for
        if not ps.same_body_and_gains(other):
            return _fail(f"--switch-to: set {name} has other spinal parameters or balance gains than the running "
                         f"set {ps.name}; only sets optimized from it (flexgait optimize --stage target --from "
                         f"{ps.name}) can be switched to live")
        tgt = (other.provenance.get("target") or {})
        target = (float(tgt.get("cadence_steps_per_min") or math.nan), float(tgt.get("step_length_m") or math.nan))
        schedule.append(ScheduledCommand.explicit(
            t, other.control.replace(initial_speed_m_s=ps.control.initial_speed_m_s), _label(*target),
            source=f"set:{other.name}", target=target))
    schedule.sort(key=lambda c: c.t_s)
    bag_dir = report.bag_folder(args.record)
    run_id = args.run_id or report.new_run_id()
    manifest = report.run_manifest(ps, model, args, run_id, schedule)
    if args.runner == "graph":
        result = _run_graph(args, ps, model, bag_dir, run_id, manifest, schedule)
    else:
        result = _run_inprocess(args, ps, model, bag_dir, run_id, manifest, schedule)
    if result is None:
        return 1
    summary, bag, ok, message = result
    summary["bag"] = str(bag) if bag else None
    summary["runner"] = args.runner
    if bag:
        try:
            from ..visual import plot_targets

            summary["stride_plot"] = str(plot_targets(bag))
        except Exception as exc:  # a figure must not lose the run's result
            print(f"flexgait walk: could not write the stride figure: {exc}", file=sys.stderr)
        report.append_manifest(bag, {"result": {k: v for k, v in summary.items() if k not in ("steps", "samples")}})
    if args.video and bag:
        try:
            from ..visual import render_bag

            # --fast quality: about 25 frames/s with software GL, so a 30 s walk renders in ~40 s
            summary["video"] = str(render_bag(bag, quality="fast"))
        except Exception as exc:
            print(f"flexgait walk: could not render the video: {exc}", file=sys.stderr)
    if args.json:
        print(json.dumps({k: v for k, v in summary.items() if k not in ("steps", "samples")}, default=report.json_default))
    else:
        print(report.stride_table(summary.get("steps", [])))
        print(report.summary_text(summary))
    if not ok:
        print(f"flexgait walk: {message}", file=sys.stderr)
        return 1
    return 0


def _run_graph(args, ps, model, bag_dir, run_id, manifest, schedule):
    import shutil
    import tempfile

    from ..graph import GraphLauncher
    from .graph import live_options, say_live

    work = pathlib.Path(tempfile.mkdtemp(prefix=f"flexgait-{run_id}-"))
    launcher = GraphLauncher(work, ps, duration_s=args.duration, pace=args.pace, seed=args.seed,
                             record=not args.no_record, bag_dir=bag_dir, run_id=run_id, manifest=manifest,
                             model=str(model.path), handle_signals=True, live=live_options(args))
    with launcher:
        try:
            # each command goes out as it was asked: a library target as a target, so the planner
            # resolves it in its library (the same one, giving the same set) and reports it in
            # /gait/active; a set as its parameters. Given to start, the planner has them all
            # before simulated time starts
            launcher.start(schedule)
        except FileNotFoundError as exc:
            print(f"flexgait walk: {exc}", file=sys.stderr)
            return None
        say_live(launcher, "flexgait walk")
        res = launcher.wait(timeout_s=args.timeout)
    bag = res.bag
    if not res.ok:
        for name in launcher.procs:
            tail = launcher.log_tail(name, 8)
            if tail:
                print(f"--- {name} (last lines of its log) ---\n{tail}", file=sys.stderr)
    # a recorded run's logs are in its bag already (also had the walk been killed); the others
    # go next to where the bag would be
    logs = launcher.collect_logs()
    if logs.parent == work:
        dest = bag_dir / f"{run_id}-logs"
        dest.parent.mkdir(parents=True, exist_ok=True)
        shutil.move(str(logs), str(dest))
    # the nodes' ROS parameter files (what `ros2 run ... --params-file` would take) go next to the
    # logs, and the temporary work folder goes (every walk used to leave one behind in /tmp)
    params = (bag / "params") if bag and bag.exists() else (bag_dir / f"{run_id}-params")
    params.mkdir(exist_ok=True)
    for f in work.glob("*.yaml"):
        shutil.move(str(f), str(params / f.name))
    shutil.rmtree(work, ignore_errors=True)
    summary = dict(res.summary)
    summary.setdefault("fell", None)
    summary["wall_s"] = res.wall_s
    summary["exit_codes"] = res.exit_codes
    return summary, (bag if bag and bag.exists() else None), res.ok, res.message


def _run_inprocess(args, ps, model, bag_dir, run_id, manifest, schedule):
    from flexgait_supraspinal.gait_commands import schedule_messages

    from ..inprocess import InProcessRunner
    from ..inprocess_record import InProcessRecorder
    from ..recording import BagWriter

    from flexgait_common.delays import Pathways

    runner = InProcessRunner(ps, model, threads=args.threads, pathways=Pathways.exact() if args.exact_links else None)
    writer = None if args.no_record else BagWriter(bag_dir, run_id=run_id, manifest=manifest)
    rec = InProcessRecorder(writer, runner) if writer else None
    start_target = (args.gait[0], args.gait[1]) if args.gait else (float("nan"), float("nan"))

    def on_switch(tick, c):
        if rec:
            r = c.resolved
            rec.active_gait(tick, r.control, r.source, (r.target_cadence, r.target_step_length),
                            command_id=1 + schedule.index(c))

    def start_hook():
        # what the graph records at start-up: the scheduled commands, then the gait in force
        for m in schedule_messages(schedule):
            rec.write_message("/gait_command", m, 0)
        rec.active_gait(0, ps.control, "library target" if args.gait else "default", start_target)

    try:
        if rec:
            rec.start_hook = start_hook
        res = runner.run(args.duration, schedule, recorder=rec, on_switch=on_switch)
    finally:
        if writer:
            writer.close()
    s = res.summary()
    s["steps"] = [vars(x) for x in res.measures.steps]
    return s, (writer.path if writer else None), True, "run complete"
