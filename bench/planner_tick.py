#!/usr/bin/env python3
"""Wall time of one planner tick, with the force-sharing network and with the exact QP, and the
planner's share of the in-process loop.

A 5 s in-process walk records the ascending stream; the planner then replays it alone: every
tick (state machine; the heavy part every planner period and at every phase switch).

Usage: python bench/planner_tick.py [--params FILE] [--duration 5]
"""
import argparse
import time

import numpy as np

from flexgait_bringup.inprocess import InProcessRunner
from flexgait_bringup.parameter_set import ParameterSet
from flexgait_bringup.verbs.walk import default_parameter_set


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--params", default=None)
    ap.add_argument("--duration", type=float, default=5.0)
    args = ap.parse_args()
    ps = ParameterSet.load(args.params or default_parameter_set())
    r = InProcessRunner(ps)
    aff = []
    res = r.run(args.duration, on_tick=lambda run, s: aff.append(s.copy()))
    # the loop's time: the best of three runs (the first after the recording run still warms caches)
    t_loop = min(r.run(args.duration).wall_s for _ in range(3))
    n = len(aff)
    out = []
    for method in ("network", "exact"):
        p2 = ParameterSet.load(args.params or default_parameter_set())
        p2.planner = p2.planner.with_constants(force_sharing=method)
        pl = InProcessRunner(p2).planner
        pl.reset(aff[0])
        heavy = 0
        t0 = time.perf_counter()
        for k in range(n):
            last = pl._last_heavy_tick
            pl.step(k)
            pl.push_afferent(k, aff[k])
            heavy += pl._last_heavy_tick != last
        dt = time.perf_counter() - t0
        out.append((method, dt, heavy))
    print(f"parameter set {ps.name}; planner period {ps.planner.constants['planner_period_s'] * 1e3:g} ms; "
          f"{n} ticks replayed")
    print("| force sharing | us per 1 ms tick (average) | heavy ticks | us per heavy tick (approx.) | share of the in-process loop |")
    print("|---|---|---|---|---|")
    for method, dt, heavy in out:
        print(f"| {method} | {dt / n * 1e6:.1f} | {heavy} | {dt / heavy * 1e6:.1f} | "
              f"{dt / t_loop * 100:.0f} % of {t_loop / n * 1e6:.1f} us |")


if __name__ == "__main__":
    main()
