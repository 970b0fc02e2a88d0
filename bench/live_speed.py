#!/usr/bin/env python3
"""The graph's speed with the live bridge and a viewer, in one run: simulated seconds per wall second.

  no bridge        the node set alone (pace fast)
  bridge           the same with the live bridge (graph up --live), no client connected
  bridge + viewer  a WebSocket client subscribed to every channel, reading everything
  bridge + stalled a client subscribed to every channel that never reads (a frozen viewer)

Usage: python bench/live_speed.py [--duration 10] [--repeats 3] [--record]
Configurations are interleaved, --repeats times each; each row is the median run. The wall time
counts from the plant's first tick to its last. The target (issue 24): bridge + viewer at least
90 % of no bridge.
"""
import argparse
import pathlib
import sys
import tempfile
import threading
import time

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "tests"))

from flexgait_bringup.graph import GraphLauncher  # noqa: E402
from flexgait_bringup.parameter_set import ParameterSet  # noqa: E402
from flexgait_bringup.verbs.walk import default_parameter_set  # noqa: E402
from live_helpers import FoxgloveClient, free_ports  # noqa: E402

CONFIGS = ("no bridge", "bridge", "bridge + viewer", "bridge + stalled")


def viewer(url: str, stop: threading.Event, read: bool, counts: dict) -> None:
    """Connect, subscribe to every channel, then read until ``stop`` (or never read)."""
    c = FoxgloveClient(url)
    try:
        c.pump(5, until=lambda: "/scene" in c.by_topic and "/gait/metrics" in c.by_topic)
        c.pump(0.5)
        c.subscribe(*c.by_topic)
        while not stop.is_set() and not c.closed:
            if read:
                c.pump(0.2)
            else:
                time.sleep(0.05)
        counts["messages"] = sum(len(v) for v in c.received.values())
        counts["scenes"] = len(c.received.get("/scene", []))
    finally:
        c.close()


def run(ps, config: str, duration: float, record: bool) -> tuple:
    tmp = pathlib.Path(tempfile.mkdtemp(prefix="fg-live-bench-"))
    live = None
    if config != "no bridge":
        port, http = free_ports(2)
        live = {"port": port, "http_port": http}
    g = GraphLauncher(tmp / "work", ps, duration_s=duration, pace="fast", record=record, bag_dir=tmp / "bags",
                      run_id="bench", live=live)
    stop, counts, th = threading.Event(), {}, None
    g.start()
    if config.startswith("bridge +"):
        info = g.live_info()
        th = threading.Thread(target=viewer, args=(info["ws_url"], stop, config == "bridge + viewer", counts))
        th.start()
    res = g.wait(timeout_s=600)
    stop.set()
    if th is not None:
        th.join(timeout=10)
    s = res.summary
    return (s.get("duration_s") or 0.0), (s.get("wall_s") or float("nan")), res.ok, counts


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--duration", type=float, default=10.0)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--record", action="store_true", help="with the recorder (default: without)")
    args = ap.parse_args()
    ps = ParameterSet.load(default_parameter_set())
    runs = {c: [] for c in CONFIGS}
    for _ in range(args.repeats):
        for c in CONFIGS:
            runs[c].append(run(ps, c, args.duration, args.record))
    speed = {}
    print(f"graph, pace fast, {args.duration:g} s simulated, recorder {'on' if args.record else 'off'}, "
          f"{args.repeats} runs each (interleaved)")
    print(f"{'configuration':18s} {'sim s / wall s':>15s}   runs")
    for c in CONFIGS:
        got = sorted(runs[c], key=lambda r: r[0] / r[1])
        speed[c] = got[len(got) // 2][0] / got[len(got) // 2][1]
        extra = ""
        if got[0][3]:
            extra = f"; the viewer got {', '.join(str(r[3].get('messages', 0)) for r in runs[c])} messages " \
                    f"({', '.join(str(r[3].get('scenes', 0)) for r in runs[c])} scenes)"
        print(f"{c:18s} {speed[c]:15.3f}   {', '.join(f'{r[0] / r[1]:.3f}' for r in runs[c])}"
              f"{'' if all(r[2] for r in runs[c]) else ' (a run FAILED)'}{extra}")
    base = speed["no bridge"]
    for c in CONFIGS[1:]:
        print(f"ratio {c} / no bridge: {100 * speed[c] / base:.1f} %")


if __name__ == "__main__":
    main()
