#!/usr/bin/env python3
"""In-process runner speed and where the time goes (one core, no ROS).

Runs the full loop (plant + spinal cord + planner + delay lines + gait measures) for
``--duration`` simulated seconds with the walking parameter set, records every tick's inputs,
then replays each layer alone on the recorded inputs to split the cost:
  mujoco      mj_step alone on the recorded joint torques (the physics floor)
  plant       Plant.tick on the recorded stimulation (MuJoCo + 22 MTUs + sensors)
  spinal      SpinalCord push + step on the recorded afferent and descending streams
  planner     Supraspinal push + step on the recorded afferent stream
  full loop   everything, as the optimizer runs it
The body is kept walking or standing by the parameters; if it falls the loop continues to the
end (stop_on_fall=False) so every figure covers the same number of ticks.

Usage: python bench/inprocess_speed.py [--duration 5] [--params FILE] [--period-ms 2]
"""
import argparse
import time

import mujoco
import numpy as np

from flexgait_bringup.inprocess import InProcessRunner
from flexgait_bringup.parameter_set import ParameterSet
from flexgait_bringup.verbs.walk import default_parameter_set


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--duration", type=float, default=5.0)
    ap.add_argument("--params", default=None)
    ap.add_argument("--period-ms", type=float, default=None, help="planner period [ms] (default: the set's)")
    ap.add_argument("--force-sharing", choices=["network", "exact"], default=None)
    args = ap.parse_args()
    ps = ParameterSet.load(args.params or default_parameter_set())
    changes = {}
    if args.period_ms:
        changes["planner_period_s"] = args.period_ms / 1000.0
    if args.force_sharing:
        changes["force_sharing"] = args.force_sharing
    if changes:
        ps.planner = ps.planner.with_constants(**changes)
    r = InProcessRunner(ps)
    rec = {"aff": [], "qfrc": [], "stim": [], "desc": []}

    def on_tick(run, sample):
        rec["aff"].append(sample.copy())

    r.run(0.2, stop_on_fall=False)   # warm caches
    res = r.run(args.duration, stop_on_fall=False)
    t_full = res.wall_s
    n = res.ticks
    # record the streams of one run (separately: recording costs time)
    stims, descs, qfrcs = [], [], []
    orig_tick = r.plant.tick

    def rec_tick(stim):
        qfrcs.append(r.plant._qfrc.copy())
        stims.append(np.asarray(stim).copy())
        return orig_tick(stim)

    r.plant.tick = rec_tick
    orig_step = r.planner.step

    def rec_step(k):
        c = orig_step(k)
        descs.append(c.copy())
        return c

    r.planner.step = rec_step
    r.run(args.duration, stop_on_fall=False, on_tick=on_tick)
    r.plant.tick, r.planner.step = orig_tick, orig_step
    aff = np.array(rec["aff"])
    # --- mujoco alone
    p = r.plant
    p.reset(initial_speed=ps.control.initial_speed_m_s)
    m, d = p.model, p.data
    qf = d.qfrc_applied
    t0 = time.perf_counter()
    for k in range(n):
        qf[:] = qfrcs[k]
        mujoco.mj_step(m, d)
    t_mj = time.perf_counter() - t0
    # --- plant alone
    p.reset(initial_speed=ps.control.initial_speed_m_s)
    t0 = time.perf_counter()
    for k in range(n):
        p.tick(stims[k])
    t_plant = time.perf_counter() - t0
    # --- spinal alone
    sp = r.spinal
    sp.reset(aff[0], descs[0])
    t0 = time.perf_counter()
    for k in range(n):
        sp.push_descending(k, descs[k])
        sp.step(k)
        sp.push_afferent(k, aff[k])
    t_spinal = time.perf_counter() - t0
    # --- planner alone
    pl = r.planner
    pl.reset(aff[0])
    t0 = time.perf_counter()
    for k in range(n):
        pl.step(k)
        pl.push_afferent(k, aff[k])
    t_planner = time.perf_counter() - t0
    D = args.duration
    print(f"parameter set {ps.name}; planner period {ps.planner.constants['planner_period_s'] * 1e3:g} ms, force sharing "
          f"{ps.planner.constants['force_sharing']}; {D} s simulated ({n} ticks); fell: {res.fell}")
    print("| part | us per 1 ms tick | x real time | share of full loop |")
    print("|---|---|---|---|")
    for name, t in (("mujoco (mj_step alone)", t_mj), ("plant (MuJoCo + MTUs + sensors)", t_plant),
                    ("spinal cord", t_spinal), ("planner", t_planner), ("full in-process loop", t_full)):
        print(f"| {name} | {t / n * 1e6:.1f} | {D / t:.1f} | {t / t_full * 100:.0f} % |")
    other = t_full - t_plant - t_spinal - t_planner
    print(f"| runner glue (delay lines, measures, loop) | {other / n * 1e6:.1f} | | {other / t_full * 100:.0f} % |")
    print(f"full loop / mujoco alone = {t_full / t_mj:.2f}")


if __name__ == "__main__":
    main()
