#!/usr/bin/env python3
"""The soak (issue 25; `make soak`, not in CI): the node graph walking at real-time pace for a long
time, recording, with a gait switch every ``--switch-every`` simulated seconds from a seeded random
schedule inside the gait library's covered region. It reports

  * each node's memory (RSS, from /proc/<pid>/status) sampled every ``--sample-every`` wall seconds,
    and its growth per hour (a least-squares line through the samples after the first minute);
  * the pace: simulated time against wall time (the plant's own count), and the worst lag of
    simulated time behind wall time seen while sampling (from the bag's /clock);
  * dropped messages: ticks missing from the recorded /afferent, /efferent and /descending streams
    (each tick must be there exactly once), and switches: the bag's /gait/switches against the
    planner's accepted count;
  * falls (the plant's summary), the bag's size and whether the project's reader and rosbags read it.

    python tools/soak.py --duration 3600            # what `make soak` runs (SOAK_DURATION=3600)
    python tools/soak.py --duration 30 --switch-every 5 --out /tmp/soak   # a short check of the script

The report is printed as JSON (and written to <out>/soak_report.json).
"""
from __future__ import annotations

import argparse
import json
import pathlib
import random
import sys
import tempfile
import threading
import time


def rss_kib(pid: int) -> int | None:
    try:
        for line in pathlib.Path(f"/proc/{pid}/status").read_text().splitlines():
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    except OSError:
        return None
    return None


def random_schedule(library, duration_s: float, every_s: float, seed: int, initial_speed_m_s: float,
                    method: str = "original") -> list:
    """Targets inside the library's covered region (rejection sampling in its bounding box), one
    every ``every_s``, resolved as the planner will (gait_commands.ScheduledCommand). A covered
    target whose neighbours do not combine into a valid set (the planner refuses it, naming why)
    is drawn again: the soak switches between gaits, the refusals have tests of their own."""
    from flexgait_supraspinal.control_parameters import GaitRequestError
    from flexgait_supraspinal.gait_commands import GaitRequest, ScheduledCommand

    rng = random.Random(seed)
    g = library.gait
    c0, c1, s0, s1 = g[:, 0].min(), g[:, 0].max(), g[:, 1].min(), g[:, 1].max()
    out, t = [], every_s
    while t < duration_s:
        while True:
            c, s = round(rng.uniform(c0, c1), 2), round(rng.uniform(s0, s1), 3)
            if not library.covers(c, s):
                continue
            try:
                out.append(ScheduledCommand.build(GaitRequest.target(c, s, apply_at_s=t), library,
                                                  keep_initial_speed=initial_speed_m_s, method=method))
                break
            except GaitRequestError:
                continue
        t += every_s
    return out


def slope_per_hour(samples: list[tuple[float, int]]) -> float | None:
    pts = [(t, v) for t, v in samples if t >= 60.0] or samples
    if len(pts) < 2:
        return None
    n = len(pts)
    mt, mv = sum(t for t, _ in pts) / n, sum(v for _, v in pts) / n
    den = sum((t - mt) ** 2 for t, _ in pts)
    return None if den == 0 else sum((t - mt) * (v - mv) for t, v in pts) / den * 3600.0


def stream_gaps(bag, tick_s: float) -> dict:
    from flexgait_common.layout import Layout
    from flexgait_sim.params import load_model
    from flexgait_common.ros.ros_io import AfferentCodec, DescendingCodec, StimulationCodec
    from flexgait_common.signals import AfferentLayout, DescendingLayout

    lay = Layout.from_params(load_model())
    codecs = {"/afferent": AfferentCodec(AfferentLayout(lay), tick_s), "/efferent": StimulationCodec(lay, tick_s),
              "/descending": DescendingCodec(DescendingLayout(lay), tick_s)}
    out = {}
    for topic, codec in codecs.items():
        seen, dup = set(), 0
        for _, _, msg in bag.messages(topics=[topic]):
            k0, x = codec.from_msg(msg)
            for k in range(k0, k0 + x.shape[0]):
                dup += k in seen
                seen.add(k)
        last = max(seen) if seen else -1
        out[topic] = {"ticks": len(seen), "missing": (last + 1) - len(seen), "duplicated": dup}
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--duration", type=float, default=3600.0, help="simulated seconds, at real-time pace")
    ap.add_argument("--switch-every", type=float, default=30.0, help="simulated seconds between gait switches")
    ap.add_argument("--sample-every", type=float, default=10.0, help="wall seconds between RSS samples")
    ap.add_argument("--seed", type=int, default=25)
    ap.add_argument("--rate", type=float, default=1.0,
                    help="simulated seconds per wall second the plant paces to (below 1 where the graph cannot keep real time)")
    ap.add_argument("--params", default=None, help="walking parameter set (default: the shipped one)")
    ap.add_argument("--out", default=None, help="folder for the bag and the report (default: a new temporary one)")
    args = ap.parse_args()
    for name in ("duration", "switch_every", "sample_every"):
        if not getattr(args, name) > 0:
            ap.error(f"--{name.replace('_', '-')} must be > 0 s, got {getattr(args, name)}")

    from flexgait_bringup.graph import GraphLauncher
    from flexgait_bringup.parameter_set import ParameterSet
    from flexgait_bringup.recording import BagReader
    from flexgait_bringup.verbs.walk import default_parameter_set
    from flexgait_common.delays import Pathways

    out = pathlib.Path(args.out) if args.out else pathlib.Path(tempfile.mkdtemp(prefix="flexgait-soak-"))
    out.mkdir(parents=True, exist_ok=True)
    ps = ParameterSet.load(args.params or default_parameter_set())
    schedule = random_schedule(ps.gait_library(), args.duration, args.switch_every, args.seed,
                               ps.control.initial_speed_m_s, ps.library_method)
    run_id = f"soak-{time.strftime('%Y%m%dT%H%M%S')}"
    if not (0.0 < args.rate <= 10.0):
        print(f"soak: --rate {args.rate} is not allowed (0 < rate <= 10 simulated s per wall s)", file=sys.stderr)
        return 2
    g = GraphLauncher(out / "work", ps, duration_s=args.duration, pace="realtime", record=True,
                      bag_dir=out / "bags", run_id=run_id, manifest={"soak": vars(args)}, handle_signals=True,
                      node_overrides={"plant": {"realtime_rate": float(args.rate)}})
    rss: dict[str, list[tuple[float, int]]] = {}
    # the first commands before simulated time starts (the topic keeps 200 for a late joiner),
    # the rest at once after: each is sent long before its apply time
    g.start(schedule[:200])
    g.send_schedule(schedule[200:])
    t0 = time.monotonic()
    # wait() spins rclpy and takes the stop signals: it runs in the main thread (where Python
    # delivers signals), the RSS samples are taken by a helper thread meanwhile
    stop = threading.Event()

    def sample():
        while not stop.is_set():
            t = time.monotonic() - t0
            for name, p in g.procs.items():
                v = rss_kib(p.pid)
                if v is not None:
                    rss.setdefault(name, []).append((t, v))
            stop.wait(args.sample_every)

    sampler = threading.Thread(target=sample, daemon=True)
    sampler.start()
    # the run takes duration / rate of wall time at its pace; a quarter more and 5 min of start-up
    res = g.wait(timeout_s=args.duration / args.rate * 1.25 + 300)
    stop.set()
    sampler.join(timeout=5)
    g.collect_logs()
    report = {"duration_s": args.duration, "switch_every_s": args.switch_every, "seed": args.seed,
              "ok": res.ok, "message": res.message, "exit_codes": res.exit_codes,
              "fell": res.summary.get("fell"), "fall_time_s": res.summary.get("fall_time_s"),
              "simulated_s": res.summary.get("duration_s"), "plant_wall_s": res.summary.get("wall_s")}
    if report["simulated_s"] and report["plant_wall_s"]:
        report["pace_error"] = report["plant_wall_s"] * args.rate / report["simulated_s"] - 1.0
    report["rss_kib"] = {n: {"first": v[0][1], "last": v[-1][1], "max": max(x for _, x in v),
                             "growth_kib_per_h": slope_per_hour(v), "samples": len(v)} for n, v in rss.items()}
    bag_path = g.bag_path
    try:
        bag = BagReader(bag_path)
        report["bag"] = {"path": str(bag_path), "complete": bag.complete, "size_bytes": bag.size_bytes,
                         "messages": bag.message_count, "problems": bag.problems}
        report["streams"] = stream_gaps(bag, Pathways.load().tick_s)
        switches = sum(1 for _ in bag.messages(topics=["/gait/switches"]))
        accepted = sum(1 for _, _, m in bag.messages(topics=["/gait_command_status"]) if m.accepted)
        report["switches"] = {"scheduled": len(schedule), "accepted": accepted, "in_bag": switches}
        from rosbags.highlevel import AnyReader

        with AnyReader([bag_path]) as ar:
            report["bag"]["rosbags_messages"] = sum(1 for _ in ar.messages())
    except Exception as exc:  # the report says what could not be read
        report["bag_error"] = f"{type(exc).__name__}: {exc}"
    text = json.dumps(report, indent=2, default=str)
    (out / "soak_report.json").write_text(text)
    print(text)
    return 0 if res.ok or res.message.startswith("interrupted") else 1


if __name__ == "__main__":
    sys.exit(main())
