#!/usr/bin/env python3
"""In-process runner speed and where the time goes (one core, no ROS).

Runs the full loop (plant + spinal cord + planner + delay lines + gait measures) for
``--duration`` simulated seconds with the walking parameter set, records every tick's inputs,
then replays each layer alone on the recorded inputs to split the cost:
  mujoco      mj_step alone on the recorded mj_step inputs (joint torques, the soft limits'
              joint damping, the initial push), from compiled code: the physics floor; the
              replay must end in the loop's final state bit for bit, and the table says so
  plant       Plant.tick on the recorded stimulation (MuJoCo + 22 MTUs + sensors)
  spinal      SpinalCord push + step on the recorded afferent and descending streams
  planner     Supraspinal push + step on the recorded afferent stream
  Python loop everything, one Python call per core and tick (InProcessRunner(fused_loop=False))
  full loop   everything, as the optimizer runs it: the ticks in one compiled call (fused_loop.py),
              the same kernels and bits as the Python loop
  two threads the full loop with the planner and the spinal cord on a second thread beside the
              plant (InProcessRunner(threads=2), pipelined through the one-tick delays; same bits),
              timed in the alternating chunks below
The parts are stepped from Python, one call a tick, so they add up to the Python loop; what the
fused loop saves is that Python.
The body is kept walking or standing by the parameters; if it falls the loop continues to the
end (stop_on_fall=False) so every figure covers the same number of ticks.

Every repeat times every part in turn; the table gives the medians (the spread of the full loop
is printed below it) and the loop-to-MuJoCo ratio is the median of the repeats' own ratios, so one
slow moment of a shared machine does not decide the figure.

Usage: python bench/inprocess_speed.py [--duration 20] [--repeats 3] [--params FILE] [--period-ms 2]
"""
import argparse
import math
import statistics
import time

import mujoco
import numpy as np

from flexgait_bringup import state_snapshot
from flexgait_bringup.fused_loop import FusedLoop
from flexgait_bringup.inprocess import InProcessRunner
from flexgait_bringup.parameter_set import ParameterSet
from flexgait_bringup.verbs.walk import default_parameter_set
from flexgait_common.atomics import cycle_count
from flexgait_sim.mujoco_native import MJ_STEP, address, function_table, replay_inputs
from flexgait_sim.plant import plant_tick
from numba import njit


@njit
def plant_replay(P, S, k0, dt):
    """The plant's ticks k0 + 1 ... on the recorded stimulation rows S, from compiled code (the
    very kernel Plant.tick calls): the plant's share of the loop without any Python cost."""
    for i in range(S.shape[0]):
        plant_tick(P, S[i], (k0 + i + 1) * dt, dt)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--duration", type=float, default=20.0)
    ap.add_argument("--repeats", type=int, default=3)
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
    r_py = InProcessRunner(ps, fused_loop=False)
    rec = {"aff": [], "qfrc": [], "stim": [], "desc": []}

    def on_tick(run, sample):
        rec["aff"].append(sample.copy())

    r.run(0.2, stop_on_fall=False)   # warm caches
    r_py.run(0.2, stop_on_fall=False)
    # record the streams of one run (separately: recording costs time)
    stims, descs, qfrcs, damps, xfrcs, biases = [], [], [], [], [], []
    orig_tick = r.plant.tick

    def rec_tick(stim):
        # what the tick's mj_step will use: joint torques, the soft limits' implicit damping and
        # the initial push, all prepared by the previous tick
        qfrcs.append(r.plant.data.qfrc_applied.copy())
        damps.append(r.plant.model.dof_damping.copy())
        xfrcs.append(r.plant.data.xfrc_applied.copy())
        stims.append(np.asarray(stim).copy())
        out = orig_tick(stim)
        biases.append(r.plant.actuator_bias.copy())    # the contact actuators as the tick's step set them
        return out

    r.plant.tick = rec_tick
    orig_step = r.planner.step

    def rec_step(k):
        c = orig_step(k)
        descs.append(c.copy())
        return c

    r.planner.step = rec_step
    res = r.run(args.duration, stop_on_fall=False, on_tick=on_tick)
    n = res.ticks
    r.plant.tick, r.planner.step = orig_tick, orig_step
    qpos_end = r.plant.data.qpos.copy()
    aff = np.array(rec["aff"])
    p = r.plant
    m, d = p.model, p.data
    qf, xf, damp = d.qfrc_applied, d.xfrc_applied, m.dof_damping

    Q, D, X, B = np.array(qfrcs), np.array(damps), np.array(xfrcs), np.array(biases)
    bp = p.actuator_bias
    step_fn, m_adr, d_adr = int(function_table()[MJ_STEP]), address(m), address(d)

    def mujoco_alone():
        # the same mj_step inputs as the loop, so the same trajectory (checked below) at the same
        # contact cost; copied in and stepped from compiled code, so no Python cost is counted
        p.reset(initial_speed=ps.control.initial_speed_m_s)
        t0 = time.perf_counter()
        replay_inputs(Q, D, X, B, qf, damp, xf, bp, step_fn, m_adr, d_adr)
        return time.perf_counter() - t0

    def plant_alone():
        p.reset(initial_speed=ps.control.initial_speed_m_s)
        t0 = time.perf_counter()
        for k in range(n):
            p.tick(stims[k])
        return time.perf_counter() - t0

    sp = r.spinal

    def spinal_alone():
        sp.reset(aff[0], descs[0])
        t0 = time.perf_counter()
        for k in range(n):
            sp.push_descending(k, descs[k])
            sp.step(k)
            sp.push_afferent(k, aff[k])
        return time.perf_counter() - t0

    pl = r.planner

    def planner_alone():
        pl.reset(aff[0])
        t0 = time.perf_counter()
        for k in range(n):
            pl.step(k)
            pl.push_afferent(k, aff[k])
        return time.perf_counter() - t0

    def full_loop():
        return r.run(args.duration, stop_on_fall=False).wall_s

    def python_loop():
        return r_py.run(args.duration, stop_on_fall=False).wall_s

    # Every repeat times every part, one after the other, so that a slow phase of this shared
    # machine (its speed varies within seconds) tends to hit a repeat's parts alike; the ratio to
    # MuJoCo alone is taken within each repeat and its median reported (the chunked ratio below is
    # the one to quote).
    parts = (full_loop, python_loop, mujoco_alone, plant_alone, spinal_alone, planner_alone)
    mujoco_alone()     # compiles replay_inputs (not among the warmed-up kernels) before any timing
    times = [[f() for f in parts] for _ in range(args.repeats)]
    fulls = [t[0] for t in times]
    pys = [t[1] for t in times]
    ratios = [t[0] / t[2] for t in times]
    t_full, t_py, t_mj, t_plant, t_spinal, t_planner = (statistics.median(col) for col in zip(*times))
    mujoco_alone()
    same = bool(np.array_equal(d.qpos, qpos_end))

    # The loop-to-MuJoCo ratio once more, in 1 s chunks that alternate between the two: each
    # chunk of the loop resumes from a snapshot, and MuJoCo alone replays the same chunk's inputs
    # from the same snapshot's state (the replay must end in the loop chunk's state bit for bit).
    # A chunk lasts 15-45 ms of wall time. This machine's speed still varies between neighbouring
    # chunks (single-pass chunk ratios spread over 1.8-4.0), so every chunk is timed --repeats
    # times both ways, and each way's fastest time stands for its cost: the fastest of several
    # runs of the same work is the one least slowed by whatever else shared the processor.
    chunk_ticks = int(round(1.0 / r.tick_s))
    starts = list(range(chunk_ticks, n - chunk_ticks + 1, chunk_ticks))
    snaps = r.snapshots_at([k * r.tick_s for k in starts])
    # The plant's ticks from compiled code on the recorded stimulation are a third way: they split
    # the loop into physics (mj_step), the plant's own arithmetic (22 MTUs, sensors, soft limits)
    # and the rest (spinal cord, planner, delay lines, measures), without Python in any of them.
    best_loop = [math.inf] * len(starts)
    best_mj = [math.inf] * len(starts)
    best_plant = [math.inf] * len(starts)
    # and the loop on two threads (InProcessRunner(threads=2): the planner and the cord beside the
    # plant, pipelined through the one-tick delays; the same bits, two cores busy)
    # (not where the spinal afferents arrive after one tick: the pipelined threads need two)
    try:
        r2 = InProcessRunner(ps, threads=2)
        snaps2 = r2.snapshots_at([k * r.tick_s for k in starts])
    except ValueError as e:
        r2, why_no_two = None, str(e)
    best_two = [math.inf] * len(starts)
    S = np.array(stims)
    plant_replay(p.tick_pack, S[:1], 0, p.dt)    # compile it before any timing (the state is restored below)
    chunk_same = True
    for rep in range(args.repeats):
        for i, k0 in enumerate(starts):
            snap = snaps[k0 * r.tick_s]
            k1 = k0 + chunk_ticks
            ways = (0, 1, 2, 3) if r2 is not None else (0, 1, 2)
            for way in (ways if (i + rep) % 2 == 0 else ways[::-1]):
                if way == 3:
                    res2 = r2.run(k1 * r.tick_s, resume=snaps2[k0 * r.tick_s], stop_on_fall=False)
                    best_two[i] = min(best_two[i], res2.wall_s)
                    q_two = r2.plant.data.qpos.copy()
                elif way == 0:
                    best_loop[i] = min(best_loop[i], r.run(k1 * r.tick_s, resume=snap, stop_on_fall=False).wall_s)
                    q_loop = d.qpos.copy()
                elif way == 1:
                    state_snapshot.restore(snap.record)
                    t0 = time.perf_counter()
                    replay_inputs(Q[k0:k1], D[k0:k1], X[k0:k1], B[k0:k1], qf, damp, xf, bp, step_fn, m_adr, d_adr)
                    best_mj[i] = min(best_mj[i], time.perf_counter() - t0)
                    q_mj = d.qpos.copy()
                else:
                    state_snapshot.restore(snap.record)
                    t0 = time.perf_counter()
                    plant_replay(p.tick_pack, S[k0:k1], k0, p.dt)
                    best_plant[i] = min(best_plant[i], time.perf_counter() - t0)
                    q_plant = d.qpos.copy()
            chunk_same &= bool(np.array_equal(q_loop, q_mj) and np.array_equal(q_loop, q_plant)
                               and (r2 is None or np.array_equal(q_loop, q_two)))
    chunk_ratios = [a / b for a, b in zip(best_loop, best_mj)]
    dur = args.duration
    print(f"parameter set {ps.name}; planner period {ps.planner.constants['planner_period_s'] * 1e3:g} ms, force sharing "
          f"{ps.planner.constants['force_sharing']}; {dur} s simulated ({n} ticks); fell: {res.fell}; "
          f"median of {args.repeats} repeats")
    print(f"| part | us per {r.tick_s * 1e3:g} ms tick | x real time | share of the Python loop |")
    print("|---|---|---|---|")
    for name, t in (("mujoco (mj_step alone)", t_mj), ("plant (MuJoCo + MTUs + sensors), from Python", t_plant),
                    ("spinal cord, from Python", t_spinal), ("planner, from Python", t_planner),
                    ("Python loop (one call per core and tick)", t_py)):
        print(f"| {name} | {t / n * 1e6:.1f} | {dur / t:.1f} | {t / t_py * 100:.0f} % |")
    other = t_py - t_plant - t_spinal - t_planner
    print(f"| runner glue of the Python loop (delay lines, measures, loop) | {other / n * 1e6:.1f} | | "
          f"{other / t_py * 100:.0f} % |")
    print(f"| **full in-process loop (fused ticks, the default)** | {t_full / n * 1e6:.1f} | {dur / t_full:.1f} | "
          f"{t_full / t_py * 100:.0f} % |")
    print(f"full loop / mujoco alone = {statistics.median(ratios):.2f} (median of the repeats' ratios: "
          + ", ".join(f"{x:.2f}" for x in ratios) + f"); Python loop / mujoco alone = {t_py / t_mj:.2f} (the "
          f"mujoco-alone replay ends in the loop's final state bit for bit: {'yes' if same else 'NO'})")
    q1, q2, q3 = np.percentile(chunk_ratios, [25, 50, 75])
    print(f"full loop / mujoco alone in {len(chunk_ratios)} alternating 1 s chunks, fastest of {args.repeats} each: "
          f"{sum(best_loop) / sum(best_mj):.2f} over all chunks, per chunk median {q2:.2f} (quartiles {q1:.2f}-{q3:.2f}, "
          f"range {min(chunk_ratios):.2f}-{max(chunk_ratios):.2f}); loop {sum(best_loop) / len(starts) / chunk_ticks * 1e6:.1f}"
          f" us and mujoco {sum(best_mj) / len(starts) / chunk_ticks * 1e6:.1f} us per tick; each replay ends in its "
          f"loop chunk's state bit for bit: {'yes' if chunk_same else 'NO'}")
    us = 1e6 / len(starts) / chunk_ticks
    t_l, t_m, t_p = sum(best_loop) * us, sum(best_mj) * us, sum(best_plant) * us
    print(f"where the loop's {t_l:.1f} us a tick go (the same chunks, from compiled code, fastest of each): "
          f"mj_step {t_m:.1f} us ({t_m / t_l * 100:.0f} %); the plant's own arithmetic (MTUs, sensors, soft limits) "
          f"{t_p - t_m:.1f} us ({(t_p - t_m) / t_l * 100:.0f} %; plant / mujoco {t_p / t_m:.2f}); spinal cord, planner, "
          f"delay lines and measures {t_l - t_p:.1f} us ({(t_l - t_p) / t_l * 100:.0f} %)")
    if r2 is None:
        print(f"the loop on two threads: not measured ({why_no_two})")
        print("full loop over the repeats: " + ", ".join(f"{dur / t:.1f}x" for t in fulls) + " real time; Python loop: "
              + ", ".join(f"{dur / t:.1f}x" for t in pys))
        return
    two = [a / b for a, b in zip(best_two, best_mj)]
    q1, q2, q3 = np.percentile(two, [25, 50, 75])
    print(f"the loop on two threads (threads=2: the planner, the cord and part of the muscles beside the plant), the same chunks: {sum(best_two) / sum(best_mj):.2f} x mujoco alone "
          f"in wall time over all chunks (per chunk median {q2:.2f}, quartiles {q1:.2f}-{q3:.2f}, range "
          f"{min(two):.2f}-{max(two):.2f}), {sum(best_loop) / sum(best_two):.2f} x faster than one thread, "
          f"{sum(best_two) * us:.1f} us a tick, {dur * len(starts) * chunk_ticks / n / (sum(best_two)):.1f} x real time; "
          f"two cores busy (mujoco alone uses one)")
    print("full loop over the repeats: " + ", ".join(f"{dur / t:.1f}x" for t in fulls) + " real time; Python loop: "
          + ", ".join(f"{dur / t:.1f}x" for t in pys))
    two_thread_timeline(ps, dur)


@njit
def _tsc():
    return cycle_count()


def two_thread_timeline(ps, dur):
    """Where a two-thread tick's time goes: one walk with the fused loop's time-stamp trace on
    (FusedLoop.trace: per tick, the nervous side's start, end of planner and cord, start and end
    of its muscles; the body side's start and end), medians over the heavy-planner and the light
    ticks, in us from the start of the body's tick."""
    _tsc()
    a, t0 = _tsc(), time.perf_counter()
    time.sleep(0.2)
    hz = (_tsc() - a) / (time.perf_counter() - t0)
    n = int(round(dur * 1000)) + 1
    traces, calls = [], []
    init, run_fused = FusedLoop.__init__, FusedLoop.run

    def traced_init(self, *args, **kw):
        init(self, *args, **kw)
        self.trace = np.zeros((n, 8), dtype=np.int64)
        traces.append(self.trace)

    def counted(self, k0, k_end, **kw):
        calls.append(k0)
        return run_fused(self, k0, k_end, **kw)

    FusedLoop.__init__, FusedLoop.run = traced_init, counted
    try:
        r = InProcessRunner(ps, threads=2)
        r.run(0.2)
        traces.clear()
        calls.clear()
        r = InProcessRunner(ps, threads=2)
        res = r.run(dur, stop_on_fall=False)
    finally:
        FusedLoop.__init__, FusedLoop.run = init, run_fused
    T = traces[0][:res.ticks]
    first = set(calls)                   # a call's first tick waits for the thread: left out
    ok = np.array([k not in first and T[k, 5] > 0 and T[k, 7] > 0 for k in range(len(T))])
    us = 1e6 / hz
    rel = (T - T[:, 5:6]) * us
    inside = 0.0
    for k0, k1 in zip(calls, calls[1:] + [res.ticks]):
        ends = T[k0:k1, 7]
        if (ends > 0).any():       # a call's last tick (the one it stops at) has no end stamp
            inside += (ends[ends > 0][-1] - T[k0, 5]) * us
    outside = res.wall_s * 1e6 - inside
    period = int(round(ps.planner.constants["planner_period_s"] / r.tick_s))
    parts = []
    for name, m in (("heavy-planner ticks", ok & (np.arange(len(T)) % period == 0)),
                    ("light ticks", ok & (np.arange(len(T)) % period != 0))):
        took = m & (T[:, 4] > 0)
        parts.append(f"{name} ({m.sum()}): body tick {np.median(rel[m, 7] - rel[m, 6]):.1f}, nervous planner and cord "
                     f"{np.median(rel[m, 2] - rel[m, 1]):.1f} (from {np.median(rel[m, 1]):.1f}), its part of the muscles "
                     f"{np.median(rel[took, 3]):.1f}-{np.median(rel[took, 4]):.1f} on {took.sum() / max(m.sum(), 1) * 100:.0f} % "
                     f"of them")
    print(f"two threads, timeline of one {dur:g} s walk (median us from the start of the body's tick; the fused "
          f"loop's trace): " + "; ".join(parts) + f"; outside the compiled ticks (Python between the "
          f"{len(calls)} fused calls, thread start) {outside / res.ticks:.2f} us a tick")


if __name__ == "__main__":
    main()
