#!/usr/bin/env python3
"""Planner-rate study: a 10 s walk with the planner's heavy part every 1, 2 (default) and 4 ms.

Reports the gait measures of each (cadence, step length and speed over the last 5 s, per step
from the heel strikes), their differences from the default, and the wall time per simulated
second, so the rate's cost and its effect on the gait are on one table (docs/PLANNER.md).

Usage: python bench/planner_rate.py [--params FILE] [--duration 10]
"""
import argparse

from flexgait_bringup.inprocess import InProcessRunner
from flexgait_bringup.parameter_set import ParameterSet
from flexgait_bringup.verbs.walk import default_parameter_set


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--params", default=None)
    ap.add_argument("--duration", type=float, default=10.0)
    ap.add_argument("--periods-ms", type=float, nargs="+", default=[1.0, 2.0, 4.0])
    args = ap.parse_args()
    base = ParameterSet.load(args.params or default_parameter_set())
    default_ms = base.planner.constants["planner_period_s"] * 1e3
    rows = {}
    for p_ms in args.periods_ms:
        ps = ParameterSet.load(args.params or default_parameter_set())
        ps.planner = ps.planner.with_constants(planner_period_s=p_ms / 1000.0)
        r = InProcessRunner(ps)
        res = r.run(args.duration)
        w = res.measures.window_stats(args.duration / 2, args.duration)
        rows[p_ms] = (res, w)
    ref = rows.get(default_ms, next(iter(rows.values())))[1]
    print(f"parameter set {base.name}, {args.duration} s walks; measures over the last {args.duration / 2:g} s")
    print("| planner period [ms] | fell | cadence [steps/min] | step length [m] | speed [m/s] | "
          "d cadence | d step length [m] | d speed [m/s] | wall per sim s [s] |")
    print("|---|---|---|---|---|---|---|---|---|")
    for p_ms, (res, w) in rows.items():
        print(f"| {p_ms:g} | {res.fell} | {w['cadence_steps_per_min']:.2f} | {w['step_length_m']:.4f} | "
              f"{w['speed_m_s']:.4f} | {w['cadence_steps_per_min'] - ref['cadence_steps_per_min']:+.2f} | "
              f"{w['step_length_m'] - ref['step_length_m']:+.4f} | {w['speed_m_s'] - ref['speed_m_s']:+.4f} | "
              f"{res.wall_s / res.duration_s:.3f} |")


if __name__ == "__main__":
    main()
