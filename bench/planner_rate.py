#!/usr/bin/env python3
"""Planner-rate study: 10 s walks with the planner's heavy part every 1, 2 (default) and 4 ms.

A single 10 s walk is a poor witness: the gait is still settling at 10 s and small early
differences grow, so changing the initial push's target speed by 0.1 % (it acts only during the
first second) already moves the measures by up to about 1 step/min, 0.045 m and 0.06 m/s. So each
period is walked as an ensemble: ``--members`` walks whose v_init is scaled by factors spread evenly
over +-``--spread`` (the same factors for every period), and the periods are compared by the
ensemble means of cadence, step length and speed over the last 5 s, with their standard errors, and
by how many members fall. Two speeds: the x speed (the trunk's progress along +x per step, from the
heel strikes) and the heading speed (the mean of v . heading over the 10 ms samples, the quantity
the original's speed measure averages, for which the paper's 0.02 m/s margin is stated); they differ
by the direction of travel, which is printed too (the model has no heading goal). The unperturbed walk's row is
printed too, and the wall time per simulated second, so cost and effect sit on one table
(docs/PLANNER.md).

``--delay-plus PATHWAY ...`` adds, for scale, ensembles at the default period with that pathway's
conduction delay one tick (1 ms) longer (efferent, ascending or descending): how much the gait moves
for a 1 ms change of the loop timing that is not the planner's period.

Usage: python bench/planner_rate.py [--params FILE] [--duration 10] [--members 32] [--workers 2]
                                    [--delay-plus descending ascending]
"""
import argparse
import os
from concurrent.futures import ProcessPoolExecutor

import numpy as np

from flexgait_bringup.optimize.rate_check import CADENCE_TOLERANCE, SPEED_TOLERANCE_M_S, judge
from flexgait_bringup.optimize.rate_check import mean_se as _mean_se, period_walk
from flexgait_bringup.parameter_set import ParameterSet
from flexgait_bringup.verbs.walk import default_parameter_set
from flexgait_common.delays import Pathways


def walk(job):
    params, duration_s, (period_ms, slower), v_scale = job
    pw = None
    if slower:
        base = Pathways.load()
        pw = Pathways.load(overrides={slower: base.delay_s(slower) + base.tick_s})
    fell, m, wall = period_walk(ParameterSet.load(params), period_ms / 1000.0, v_scale, duration_s, pw)
    return (period_ms, slower), v_scale, fell, m, wall


def mean_se(rows):
    """Mean and standard error of the mean per measure, over the members that did not fall."""
    return _mean_se([(r[2], r[3]) for r in rows])


def label(case) -> str:
    period_ms, slower = case
    return f"{period_ms:g}" + (f", {slower} delay +1 ms" if slower else "")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--params", default=None)
    ap.add_argument("--duration", type=float, default=10.0)
    ap.add_argument("--periods-ms", type=float, nargs="+", default=[1.0, 2.0, 4.0])
    ap.add_argument("--members", type=int, default=32, help="walks per period (v_init perturbations)")
    ap.add_argument("--spread", type=float, default=0.005, help="largest relative change of v_init")
    ap.add_argument("--workers", type=int, default=min(2, os.cpu_count() or 1))
    ap.add_argument("--delay-plus", nargs="*", default=[], choices=["efferent", "ascending", "descending"],
                    help="also: the default period with this pathway's delay one tick longer")
    args = ap.parse_args()
    params = args.params or default_parameter_set()
    base = ParameterSet.load(params)
    default_ms = base.planner.constants["planner_period_s"] * 1e3
    scales = 1.0 + np.linspace(-args.spread, args.spread, args.members) if args.members > 1 else np.ones(1)
    cases = [(p, "") for p in args.periods_ms] + [(default_ms, pw) for pw in args.delay_plus]
    jobs = [(params, args.duration, c, 1.0) for c in cases]
    jobs += [(params, args.duration, c, float(s)) for c in cases for s in scales if s != 1.0]
    with ProcessPoolExecutor(args.workers) as ex:
        out = list(ex.map(walk, jobs))
    single = {r[0]: r for r in out[:len(cases)]}
    ens = {c: [r for r in out if r[0] == c] for c in cases}
    default = (default_ms, "")
    print(f"parameter set {base.name}, {args.duration:g} s walks, measures over the last {args.duration / 2:g} s; "
          f"ensembles of {len(ens[cases[0]])} walks per period (v_init x 1 +- up to {args.spread * 100:g} %)")
    print("\nOne walk each (the unperturbed v_init):\n")
    print("| planner period [ms] | fell | cadence [steps/min] | step length [m] | x speed [m/s] | "
          "heading speed [m/s] | direction [deg] | wall per sim s [s] |")
    print("|---|---|---|---|---|---|---|---|")
    for c in cases:
        _, _, fell, m, wall = single[c]
        print(f"| {label(c)} | {fell} | {m[0]:.2f} | {m[1]:.4f} | {m[2]:.4f} | {m[3]:.4f} | {m[4]:.1f} | {wall:.3f} |")
    ref_m, ref_se = mean_se(ens[default]) if default in ens else mean_se(next(iter(ens.values())))
    print("\nEnsembles (mean +- standard error over the members that walk; d = difference of the means from "
          f"the {default_ms:g} ms ensemble, +- the combined standard error; direction = mean |direction of "
          "travel| over the window):\n")
    print("| planner period [ms] | fell | cadence [steps/min] | step length [m] | x speed [m/s] | "
          "heading speed [m/s] | direction [deg] | d cadence | d step length [m] | d x speed [m/s] | "
          "d heading speed [m/s] |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for c, rows in ens.items():
        m, se = mean_se(rows)
        d, dse = m - ref_m, np.sqrt(se ** 2 + ref_se ** 2)
        falls = sum(r[2] for r in rows)
        print(f"| {label(c)} | {falls}/{len(rows)} | {m[0]:.2f} +- {se[0]:.2f} | {m[1]:.4f} +- {se[1]:.4f} | "
              f"{m[2]:.4f} +- {se[2]:.4f} | {m[3]:.4f} +- {se[3]:.4f} | {m[4]:.1f} +- {se[4]:.1f} | "
              f"{d[0]:+.2f} +- {dse[0]:.2f} | {d[1]:+.4f} +- {dse[1]:.4f} | {d[2]:+.4f} +- {dse[2]:.4f} | "
              f"{d[3]:+.4f} +- {dse[3]:.4f} |")
    sd = np.array([r[3] for r in ens[default] if not r[2]]).std(0, ddof=1) if default in ens else None
    if sd is not None:
        print(f"\nspread of one walk at {default_ms:g} ms (standard deviation over the ensemble): cadence "
              f"{sd[0]:.2f} steps/min, step length {sd[1]:.4f} m, x speed {sd[2]:.4f} m/s, heading speed "
              f"{sd[3]:.4f} m/s, direction {sd[4]:.1f} deg")
    periods = {c[0] / 1e3: [(r[2], r[3]) for r in rows] for c, rows in ens.items() if not c[1]}
    if default_ms / 1e3 in periods and len(periods) > 1:
        v = judge(periods, default_ms / 1e3)
        print(f"\nverdict against the stated tolerance (the ensemble means of the other periods within "
              f"{CADENCE_TOLERANCE:g} steps/min of cadence and {SPEED_TOLERANCE_M_S:g} m/s of heading speed "
              f"of the {default_ms:g} ms ones, no more falls; rate_check.judge): "
              + ("within it" if v.ok else f"not within it: {v.reason}"))

if __name__ == "__main__":
    main()
