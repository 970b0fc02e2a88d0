"""``flexgait graph up``: start the node set and keep it running for an operator (what `ros2 run`
of each node, or a launch file, would do). Ctrl-C, SIGTERM or SIGHUP (the terminal closing)
stops every child cleanly (the recorder finalizes its bag), also when the launcher was started
with SIGINT ignored; if the launcher itself is killed or crashes, the nodes get SIGTERM from the
kernel (the parent-death signal) and stop the same way. A recorded run's node logs are in its
bag folder (logs/), whatever ended it.

    flexgait graph up --pace realtime            # then, in another shell: flexgait gait set ...
    flexgait graph params --out DIR              # the nodes' parameter files, for `ros2 run` by hand
"""
from __future__ import annotations

import pathlib
import sys
import tempfile


def add_arguments(p) -> None:
    sub = p.add_subparsers(dest="action", metavar="ACTION", required=True)
    up = sub.add_parser("up", help="start the node set and keep it running until Ctrl-C")
    up.add_argument("--pace", choices=["realtime", "fast"], default="realtime")
    up.add_argument("--duration", type=float, default=0.0, help="simulated seconds (0 = until Ctrl-C)")
    up.add_argument("--params", default=None, help="walking parameter set (default: the shipped one)")
    up.add_argument("--record", default=None, metavar="DIR", help="bag directory (default bags/)")
    up.add_argument("--no-record", action="store_true")
    up.add_argument("--seed", type=int, default=0)
    up.add_argument("--model", default="human_3d")
    add_live_arguments(up)
    pp = sub.add_parser("params", help="write each node's ROS 2 parameter file (for ros2 run ... --params-file)")
    pp.add_argument("--out", required=True, metavar="DIR")
    pp.add_argument("--params", default=None, help="walking parameter set (default: the shipped one)")
    pp.add_argument("--pace", choices=["realtime", "fast"], default="realtime")
    pp.add_argument("--duration", type=float, default=0.0, help="simulated seconds (0 = until stopped)")
    pp.add_argument("--record", default=None, metavar="DIR", help="bag directory (default bags/)")
    pp.add_argument("--model", default="human_3d")


def add_live_arguments(p) -> None:
    """--live and its options (graph up, walk)."""
    g = p.add_argument_group("live view (docs/LIVE.md)")
    g.add_argument("--live", action="store_true", help="serve the running graph over the Foxglove WebSocket "
                   "protocol, and the gait picker page")
    g.add_argument("--port", type=int, default=8765, help="Foxglove WebSocket port (default 8765)")
    g.add_argument("--http-port", type=int, default=None, help="gait picker page port (default: --port + 1; "
                   "-1: no page)")
    g.add_argument("--live-host", default="127.0.0.1", help="address to bind both to (default 127.0.0.1, "
                   "this machine only; anything else exposes the graph to the network)")


def live_options(args) -> dict | None:
    """The launcher's ``live`` argument from the parsed options (None without --live)."""
    if not getattr(args, "live", False):
        return None
    http = args.port + 1 if args.http_port is None else args.http_port
    for name, v, low in (("--port", args.port, 0), ("--http-port", http, -1)):
        if not low <= v <= 65535:
            raise ValueError(f"{name} {v}: a port in 0..65535" + (" (or -1)" if low < 0 else ""))
    for name, v in (("--port", args.port), ("--http-port", http)):
        if v > 0:
            _check_port_free(args.live_host, v, name)
    if args.port > 0 and args.port == http:
        raise ValueError(f"--port and --http-port are both {http}: give two ports")
    return {"host": args.live_host, "port": args.port, "http_port": http}


def _check_port_free(host: str, port: int, option: str) -> None:
    """Refuse a port that another program holds, before any node starts."""
    import socket

    try:
        with socket.socket(socket.AF_INET6 if ":" in host else socket.AF_INET) as s:
            s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)     # a listener, not TIME_WAIT, is in use
            s.bind((host, port))
    except OSError as exc:
        raise ValueError(f"{option} {port}: cannot listen on {host}:{port} ({exc.strerror}); another "
                         f"`--live` graph may hold it: choose another port") from None


def say_live(launcher, who: str) -> None:
    """Print where the live bridge serves (or that it did not start)."""
    if launcher.live is None:
        return
    info = launcher.live_info()
    if not info:
        _say(f"{who}: the live bridge did not start: see {launcher.log_path('live')}")
        return
    _say(f"{who}: live: Foxglove on {info['ws_url']} (layout: src/flexgait_bringup/flexgait_bringup/live/"
         f"flexgait.layout.json); gait picker on {info['page_url']}")


def main(args) -> int:
    from flexgait_sim.params import load_model

    from .. import report
    from ..graph import GraphLauncher
    from ..parameter_set import ParameterSet
    from .walk import default_parameter_set

    try:
        ps = ParameterSet.load(args.params or default_parameter_set())
        model = load_model(args.model)
        live = live_options(args) if args.action == "up" else None
    except ValueError as exc:      # ParameterSetError, ModelFileError, a bad port
        print(f"flexgait graph: {exc}", file=sys.stderr)
        return 2
    if args.action == "params":
        return _write_params(args, ps, model)
    bag_dir, run_id = report.bag_folder(args.record), report.new_run_id()
    args.runner = "graph"
    manifest = report.run_manifest(ps, model, args, run_id, [])
    work = pathlib.Path(tempfile.mkdtemp(prefix=f"flexgait-{run_id}-"))
    launcher = GraphLauncher(work, ps, duration_s=args.duration, pace=args.pace, seed=args.seed,
                             record=not args.no_record, bag_dir=bag_dir, run_id=run_id, manifest=manifest,
                             model=str(model.path), handle_signals=True, live=live)
    try:
        launcher.start()
        pids = " ".join(f"{n}={p.pid}" for n, p in launcher.procs.items())
        _say(f"flexgait graph: nodes started (pace {args.pace}; pids {pids}); "
             f"logs in {launcher.logs_dir if args.no_record else bag_dir / run_id / 'logs'}; "
             f"bag {bag_dir / run_id if not args.no_record else 'not recorded'}. Ctrl-C stops them.")
        say_live(launcher, "flexgait graph")
        res = launcher.wait()
    finally:
        # a crash of the launcher's own code still stops the nodes (a kill: the parent-death signal)
        if any(p.poll() is None for p in launcher.procs.values()):
            launcher.stop()
        launcher.restore_signal_handlers()
    logs = launcher.collect_logs()
    _say(f"flexgait graph: {res.message}; exit codes {res.exit_codes}; logs in {logs}")
    return 0 if res.ok or res.message.startswith("interrupted") else 1


def _say(text: str) -> None:
    """Print, unless the terminal is gone (a hang-up): the run's end must not fail on it."""
    try:
        print(text, flush=True)
    except (OSError, ValueError):
        pass


def _write_params(args, ps, model) -> int:
    from .. import report
    from ..graph import NODES, GraphLauncher

    launcher = GraphLauncher(pathlib.Path(args.out), ps, duration_s=args.duration, pace=args.pace, record=True,
                             bag_dir=report.bag_folder(args.record), run_id=report.new_run_id(),
                             model=str(model.path))
    for name, pfile in launcher.write_params_files().items():    # in start order: recorder first
        pkg, exe = NODES[name]
        print(f"ros2 run {pkg} {exe} --ros-args --params-file {pfile}")
    return 0
