"""``flexgait bag``: inspect (info), replay (play) or export (export) a recorded run.

Bags are rosbag2-style MCAP directories written by flexgait_bringup.recording (docs/RECORDING.md).
"""
from __future__ import annotations

import datetime as _dt
import json
import signal
import sys
import time

# --wait-for-subscriber: how long discovery may take before playing starts anyway
WAIT_FOR_SUBSCRIBER_S = 30.0


def _action(sub, name: str, run, help: str):
    """The parser of the action ``name`` (``help``: its one-line help), done by ``run(reader, args)``
    and described by run's docstring; every action reads one bag, given as PATH."""
    p = sub.add_parser(name, help=help, description=run.__doc__)
    p.add_argument("path", metavar="PATH", help="bag directory or .mcap file")
    p.set_defaults(bag_run=run)
    return p


def add_arguments(p) -> None:
    sub = p.add_subparsers(dest="bag_action", metavar="ACTION", required=True)
    info = _action(sub, "info", _info, help="what a bag holds: duration, topics, counts, run manifest")
    info.add_argument("--json", action="store_true", help="print one JSON object instead of text")

    play = _action(sub, "play", _play, help="republish a bag's messages, paced by their recorded times")
    play.add_argument("--rate", type=float, default=1.0, help="playback speed factor (default 1.0)")
    play.add_argument("--topics", nargs="+", metavar="T", help="republish only these topics")
    play.add_argument("--loop", action="store_true", help="start over at the end until stopped")
    play.add_argument("--start-offset", type=float, default=0.0, metavar="S",
                      help="start S seconds (of bag time) after the first message")
    play.add_argument("--clock-hz", type=float, default=200.0, metavar="HZ",
                      help="most /clock messages per second of bag time (0: no /clock; default 200)")
    play.add_argument("--delay", type=float, default=0.5, metavar="S",
                      help="wall seconds to wait after creating the publishers, for subscribers to "
                      "match (default 0.5)")
    play.add_argument("--wait-for-subscriber", action="append", default=[], metavar="TOPIC",
                      help="after --delay, also wait until TOPIC (one of those played) has a matched "
                      "subscriber, at most %g s; repeatable" % WAIT_FOR_SUBSCRIBER_S)
    play.add_argument("--quiet", action="store_true", help="print nothing but errors")

    export = _action(sub, "export", _export, help="one CSV per topic (flattened fields, a stamp column in s)")
    export.add_argument("--out", required=True, metavar="DIR", help="directory for the CSV files")
    export.add_argument("--topics", nargs="+", metavar="T", help="export only these topics")
    export.add_argument("--force", action="store_true", help="replace CSV files that already exist")


def main(args) -> int:
    from flexgait_bringup.recording import BagError, BagReader

    try:
        with BagReader(args.path) as reader:
            return args.bag_run(reader, args)
    except BagError as exc:
        print(f"flexgait bag {args.bag_action}: {exc}", file=sys.stderr)
        return 2


# ---------------------------------------------------------------------------- info
def _time_text(ns: int) -> str:
    text = f"{ns / 1e9:.9f} s"
    if ns > 10 ** 18:  # a wall-clock epoch stamp, not simulated time
        text += " (" + _dt.datetime.fromtimestamp(ns / 1e9, _dt.timezone.utc).strftime("%b %d %Y %H:%M:%S UTC") + ")"
    return text


def _size_text(n: int) -> str:
    for unit in ("B", "KiB", "MiB", "GiB"):
        if n < 1024 or unit == "GiB":
            return f"{n:.1f} {unit}" if unit != "B" else f"{n} B"
        n /= 1024
    return f"{n} B"


def info_dict(reader) -> dict:
    """What `flexgait bag info` prints, as a dict."""
    m = reader.manifest
    return {
        "path": str(reader.path), "file": str(reader.mcap_path), "size_bytes": reader.size_bytes,
        "storage": "mcap", "ros_distro": (reader.metadata or {}).get("ros_distro")
        or reader.rosbag2_metadata.get("ROS_DISTRO"),
        "complete": reader.complete, "truncated": reader.truncated,
        "duration_s": reader.duration_s, "start_ns": reader.start_ns, "end_ns": reader.end_ns,
        "message_count": reader.message_count,
        "topics": {name: {"type": t.type, "count": t.count, "latched": t.latched}
                   for name, t in sorted(reader.topics().items())},
        "run_id": m.get("run_id"), "seed": m.get("seed"),
        "code_version": m.get("code_version"), "git_commit": m.get("git_commit"),
        "problems": list(reader.problems),
    }


def _info(reader, args) -> int:
    """Print what a bag holds, like `ros2 bag info`: duration, start and end (log time = simulated
    time), message count, each topic's type and count, and the run id, seed and code version of
    the run manifest."""
    d = info_dict(reader)
    if args.json:
        print(json.dumps(d, indent=2))
        return 0
    rows = [
        ("Files", reader.mcap_path.name),
        ("Bag size", _size_text(d["size_bytes"])),
        ("Storage id", "mcap" + ("" if d["complete"] else " (not finalized: read by scanning)")),
        ("ROS Distro", d["ros_distro"] or "unknown"),
        ("Duration", f"{d['duration_s']:.9f} s"),
        ("Start", _time_text(d["start_ns"])),
        ("End", _time_text(d["end_ns"])),
        ("Messages", str(d["message_count"])),
    ]
    for label, value in rows:
        print(f"{label + ':':<19}{value}")
    first = True
    for name, t in d["topics"].items():
        label = "Topic information:" if first else ""
        latched = " | latched" if t["latched"] else ""
        print(f"{label:<19}Topic: {name} | Type: {t['type']} | Count: {t['count']} | "
              f"Serialization Format: cdr{latched}")
        first = False
    if first:
        print(f"{'Topic information:':<19}(no topics)")
    dirty = " (modified)" if reader.manifest.get("git_dirty") else ""
    print(f"{'Run id:':<19}{d['run_id'] or 'unknown (no manifest)'}")
    print(f"{'Seed:':<19}{d['seed'] if d['seed'] is not None else 'not recorded'}")
    print(f"{'Code version:':<19}{d['code_version'] or 'not recorded'}"
          + (f", git {d['git_commit']}{dirty}" if d["git_commit"] else ""))
    for problem in d["problems"]:
        print(f"{'Note:':<19}{problem}")
    return 0


# ---------------------------------------------------------------------------- play
def _qos(profiles: list, latched: bool):
    from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

    p = profiles[0] if profiles else {}
    reliability = (ReliabilityPolicy.BEST_EFFORT if str(p.get("reliability", "")).lower() in ("best_effort", "2")
                   else ReliabilityPolicy.RELIABLE)
    depth = int(p.get("depth") or 10)
    if latched:
        return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=max(depth, 1), reliability=reliability,
                          durability=DurabilityPolicy.TRANSIENT_LOCAL)
    # a deeper publisher history than recorded absorbs bursts when --rate > 1; it changes nothing
    # for subscribers
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=max(depth, 100), reliability=reliability,
                      durability=DurabilityPolicy.VOLATILE)


def changed_definitions(topics: dict, selected) -> list[str]:
    """The selected topics recorded with another definition of their type than the installed one
    (definitions.changed_since_recording; e.g. flexgait_msgs/msg/Heartbeat gained pid and host_id
    on 2026-12-14)."""
    from flexgait_bringup.recording import definitions

    return [t for t in selected if definitions.changed_since_recording(topics[t].type, topics[t].type_hash)]


def _play(reader, args) -> int:
    """Republish the recorded CDR messages on publishers of the recorded types, spaced by their
    log-time differences divided by --rate, with /clock (rosgraph_msgs/Clock) carrying the recorded
    time. Latched topics are offered transient-local. Ctrl-C stops cleanly."""
    import rclpy
    from rclpy.qos import QoSProfile
    from rclpy.signals import SignalHandlerOptions

    from flexgait_bringup.recording import definitions
    from flexgait_bringup.recording.player import CLOCK_TOPIC, play

    topics = reader.topics()
    selected = args.topics if args.topics else list(topics)
    missing = [t for t in selected if t not in topics]
    if missing:
        print(f"flexgait bag play: no topic {', '.join(missing)} in {reader.path}; it has "
              f"{', '.join(sorted(topics))}", file=sys.stderr)
        return 2
    unplayed = [t for t in args.wait_for_subscriber if t not in selected]
    if unplayed:
        print(f"flexgait bag play: --wait-for-subscriber {', '.join(unplayed)}: not a topic played; allowed "
              f"{', '.join(selected)}", file=sys.stderr)
        return 2
    if not args.rate > 0:
        print(f"flexgait bag play: --rate must be positive, got {args.rate}", file=sys.stderr)
        return 2
    if args.start_offset < 0:
        print(f"flexgait bag play: --start-offset must be >= 0 s, got {args.start_offset}", file=sys.stderr)
        return 2
    changed = changed_definitions(topics, selected)
    if changed:
        what = "; ".join(f"{t} ({topics[t].type})" for t in changed)
        why = ("recorded with another definition of its message type than the installed one (the type "
               "changed since the recording: its recorded bytes would not decode as the installed type)")
        if args.topics or len(changed) == len(selected):
            print(f"flexgait bag play: cannot republish {what}: {why}", file=sys.stderr)
            return 2
        print(f"flexgait bag play: skipping {what}: {why}", file=sys.stderr)
        selected = [t for t in selected if t not in changed]
    classes = {}
    for t in selected:
        try:
            classes[t] = definitions.message_class(topics[t].type)
        except definitions.InterfaceError as exc:
            print(f"flexgait bag play: cannot publish {t}: {exc}", file=sys.stderr)
            return 2

    stop = {"requested": False}
    # the read-ahead thread decodes chunks in long Python stretches; a 1 ms switch interval
    # (default 5 ms) bounds how long the publishing loop waits for the interpreter
    sys.setswitchinterval(0.001)

    def request_stop(signum, frame):
        stop["requested"] = True

    # our own handlers: a stop request ends the loop between messages, then the node is torn down
    rclpy.init(signal_handler_options=SignalHandlerOptions.NO)
    previous = {s: signal.signal(s, request_stop) for s in (signal.SIGINT, signal.SIGTERM)}
    node = rclpy.create_node("flexgait_bag_player")
    try:
        clock_on = args.clock_hz > 0
        pubs = {t: node.create_publisher(classes[t], t, _qos(topics[t].qos, topics[t].latched))
                for t in selected if not (clock_on and t == CLOCK_TOPIC)}
        publish_clock = None
        if clock_on:
            from rosgraph_msgs.msg import Clock
            clock_pub = node.create_publisher(Clock, CLOCK_TOPIC, QoSProfile(depth=10))
            clock_msg = Clock()

            def publish_clock(ns: int) -> None:
                clock_msg.clock.sec, clock_msg.clock.nanosec = divmod(ns, 1_000_000_000)
                clock_pub.publish(clock_msg)

        def publish(topic: str, data: bytes) -> None:
            pubs[topic].publish(data)

        deadline = time.monotonic() + max(0.0, args.delay)
        while time.monotonic() < deadline and not stop["requested"]:
            time.sleep(0.01)
        # DDS discovery on a loaded machine can take longer than any fixed delay
        deadline = time.monotonic() + WAIT_FOR_SUBSCRIBER_S
        waiting = [t for t in args.wait_for_subscriber if pubs[t].get_subscription_count() == 0]
        while waiting and time.monotonic() < deadline and not stop["requested"]:
            time.sleep(0.01)
            waiting = [t for t in waiting if pubs[t].get_subscription_count() == 0]
        if waiting:
            print(f"flexgait bag play: no subscriber matched on {', '.join(waiting)} within "
                  f"{WAIT_FOR_SUBSCRIBER_S:g} s; playing anyway", file=sys.stderr)
        if not args.quiet:
            print(f"playing {reader.path}: {sum(topics[t].count for t in pubs)} messages on {len(pubs)} "
                  f"topics, {reader.duration_s:.3f} s at rate {args.rate:g}", flush=True)
        stats = play(reader, publish, publish_clock, rate=args.rate, topics=list(pubs),
                     start_offset_s=args.start_offset, loop=args.loop, clock_hz=args.clock_hz,
                     should_stop=lambda: stop["requested"])
        if not args.quiet:
            how = "stopped" if stats.stopped else "done"
            print(f"{how}: {stats.published} messages, {stats.clock_published} /clock, {stats.loops} "
                  f"pass(es), at most {stats.max_lateness_s * 1e3:.1f} ms behind schedule", flush=True)
        # a reliable writer torn down at once can drop its last samples before a subscriber has
        # acknowledged them: wait (at most 2 s in all) until every reader has them
        from rclpy.duration import Duration
        ack_deadline = time.monotonic() + 2.0
        for pub in [*pubs.values(), *([clock_pub] if clock_on else [])]:
            pub.wait_for_all_acked(Duration(seconds=max(0.0, ack_deadline - time.monotonic())))
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
        for s, h in previous.items():
            signal.signal(s, h)
    return 0


# ---------------------------------------------------------------------------- export
def _export(reader, args) -> int:
    """Write one CSV per topic: a header row of flattened field names, stamp_s (header stamp) and
    log_time_s columns, arrays as indexed columns; batched flexgait messages (n_samples) give one
    row per sample. See docs/RECORDING.md for the full rule."""
    from flexgait_bringup.recording.export import export_csv

    result = export_csv(reader, args.out, args.topics, overwrite=args.force)
    for topic, (path, n) in result.items():
        print(f"{topic:<28} {n:>9} rows  {path}")
    return 0
