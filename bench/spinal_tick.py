"""Wall time of one 1 kHz tick of the spinal cord core (both legs, 22 muscles), on one core.

A tick is what a runner does per control step: push the afferent sample, push the descending
command, step(). Inputs are a short recorded stretch of plant samples (the body falling from its
initial state under a constant low stimulation) and a command whose leg phases swap every
300 ticks, so stance and swing paths both run. Prints median and 90th percentile per form and
the median of each call (timed inside the same loop; the kernel alone in its own loop).

    python bench/spinal_tick.py [--ticks 20000] [--cpu 0]
"""
from __future__ import annotations

import argparse
import os
import time

import numpy as np

TARGET_US = 20.0


def _inputs(n_record: int):
    from flexgait_sim.plant import Plant
    plant = Plant()
    samples = []
    for _ in range(n_record):
        samples.append(plant.tick(np.full(plant.layout.n_muscles, 0.05)).copy())
        if plant.fallen:
            break
    return plant, np.array(samples)


def _command(cord, sample, tick):
    dl, al = cord.descending_layout, cord.afferent_layout
    d = dl.empty()
    d[dl.threshold] = sample[al.l_ce] - 0.01
    d[dl.hip_ref] = 2.935
    stance_left = (tick // 300) % 2 == 0
    d[dl.phase] = (0.0, 2.0) if stance_left else (1.0, 0.0)
    return d


def _percentiles(ns: np.ndarray) -> tuple[float, float]:
    return float(np.median(ns)) / 1e3, float(np.percentile(ns, 90)) / 1e3


def bench_form(form: str, plant, samples, ticks: int) -> dict:
    from flexgait_spinal.cord import SpinalCord, spinal_step

    cord = SpinalCord(plant.params, form=form)
    cmds = np.array([_command(cord, samples[k % len(samples)], k) for k in range(len(samples) * 2)])
    cord.reset(samples[0], cmds[0])
    ns = len(samples)
    nc = len(cmds)
    out = np.empty(cord.layout.n_muscles)
    # warm-up (compilation, caches)
    for t in range(200):
        cord.push_afferent(t, samples[t % ns])
        cord.push_descending(t, cmds[t % nc])
        cord.step(t, out)
    t0 = 200
    per_tick = np.empty(ticks, dtype=np.int64)
    parts_ns = np.empty((ticks, 3), dtype=np.int64)
    clock = time.perf_counter_ns
    for k in range(ticks):
        t = t0 + k
        a = samples[t % ns]
        d = cmds[t % nc]
        c0 = clock()
        cord.push_afferent(t, a)
        c1 = clock()
        cord.push_descending(t, d)
        c2 = clock()
        cord.step(t, out)
        c3 = clock()
        per_tick[k] = c3 - c0
        parts_ns[k] = (c1 - c0, c2 - c1, c3 - c2)
    # inside step(): the one compiled call (both delayed reads and the cord), timed per call on the
    # last tick (it reads the same delayed inputs every time)
    kern = np.empty(min(ticks, 20000), dtype=np.int64)
    for k in range(kern.size):
        c0 = clock()
        spinal_step(cord.step_pack, t, cord.form_code)
        kern[k] = clock() - c0
    med, p90 = _percentiles(per_tick)
    parts = {"push_afferent": np.median(parts_ns[:, 0]) / 1e3, "push_descending": np.median(parts_ns[:, 1]) / 1e3,
             "step (one compiled call: 2 delayed reads + cord; + copy)": np.median(parts_ns[:, 2]) / 1e3,
             "  of which the compiled call": np.median(kern) / 1e3}
    return {"form": form, "median_us": med, "p90_us": p90, "parts": parts}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--ticks", type=int, default=20000)
    ap.add_argument("--cpu", type=int, default=None, help="pin to this core (default: the first allowed one)")
    args = ap.parse_args()
    cpus = sorted(os.sched_getaffinity(0))
    cpu = args.cpu if args.cpu is not None else cpus[0]
    os.sched_setaffinity(0, {cpu})
    plant, samples = _inputs(400)
    print(f"spinal cord tick (push afferent + push descending + step), {args.ticks} ticks, core {cpu}, "
          f"{len(samples)} recorded samples cycled")
    ok = True
    for form in ("original", "paper"):
        r = bench_form(form, plant, samples, args.ticks)
        ok &= r["median_us"] < TARGET_US
        print(f"  form={form:<8}  median {r['median_us']:6.2f} us   p90 {r['p90_us']:6.2f} us   "
              f"(target < {TARGET_US:g} us: {'met' if r['median_us'] < TARGET_US else 'NOT met'})")
        for name, us in r["parts"].items():
            print(f"      {name:<44} {us:6.2f} us")
    return 0 if ok else 1


if __name__ == "__main__":
    raise SystemExit(main())
