#!/usr/bin/env python3
"""Planner-rate study: a 10 s walk with the planner's heavy part every 1, 2 (default) and 4 ms.

Reports the gait measures of each (cadence, step length and speed over the last 5 s, per step
from the heel strikes), their differences from the default, and the wall time per simulated
second, so the rate's cost and its effect on the gait are on one table (docs/PLANNER.md).

Two more rows give the measures' own sensitivity floor: the default period with the initial push's
target speed changed by -0.1 % and +0.1 % (a perturbation that acts only in the first second). A
10 s walk's measures cannot be expected to agree better than that; the largest of those two
differences per measure is printed as the floor.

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
    ap.add_argument("--push-change", type=float, default=0.001, help="relative change of v_init for the floor rows")
    args = ap.parse_args()
    base = ParameterSet.load(args.params or default_parameter_set())
    default_ms = base.planner.constants["planner_period_s"] * 1e3
    rows = {}

    def walk(p_ms, v_scale=1.0):
        ps = ParameterSet.load(args.params or default_parameter_set())
        ps.planner = ps.planner.with_constants(planner_period_s=p_ms / 1000.0)
        if v_scale != 1.0:
            ps.control = ps.control.replace(initial_speed_m_s=ps.control.initial_speed_m_s * v_scale)
        res = InProcessRunner(ps).run(args.duration)
        return res, res.measures.window_stats(args.duration / 2, args.duration)

    for p_ms in args.periods_ms:
        rows[f"{p_ms:g}"] = walk(p_ms)
    for sgn in (-1, 1):
        rows[f"{default_ms:g}, v_init {sgn * args.push_change * 100:+g} %"] = walk(default_ms, 1.0 + sgn * args.push_change)
    ref = rows.get(f"{default_ms:g}", next(iter(rows.values())))[1]
    print(f"parameter set {base.name}, {args.duration} s walks; measures over the last {args.duration / 2:g} s")
    print("| planner period [ms] | fell | cadence [steps/min] | step length [m] | speed [m/s] | "
          "d cadence | d step length [m] | d speed [m/s] | wall per sim s [s] |")
    print("|---|---|---|---|---|---|---|---|---|")
    keys = ("cadence_steps_per_min", "step_length_m", "speed_m_s")
    for p_ms, (res, w) in rows.items():
        print(f"| {p_ms} | {res.fell} | {w['cadence_steps_per_min']:.2f} | {w['step_length_m']:.4f} | "
              f"{w['speed_m_s']:.4f} | {w['cadence_steps_per_min'] - ref['cadence_steps_per_min']:+.2f} | "
              f"{w['step_length_m'] - ref['step_length_m']:+.4f} | {w['speed_m_s'] - ref['speed_m_s']:+.4f} | "
              f"{res.wall_s / res.duration_s:.3f} |")
    floor = [max(abs(w[k] - ref[k]) for name, (_, w) in rows.items() if "v_init" in name) for k in keys]
    print(f"sensitivity floor (largest change from a {args.push_change * 100:g} % change of v_init): "
          f"cadence {floor[0]:.2f} steps/min, step length {floor[1]:.4f} m, speed {floor[2]:.4f} m/s")


if __name__ == "__main__":
    main()
