#!/usr/bin/env python3
"""Graph vs in-process vs MuJoCo-only speed, in one run: simulated seconds per wall second.

  graph        the node set as separate processes (plant, spinal_cord, supraspinal, recorder),
               pace fast, recording on: flexgait walk's default configuration
  graph -rec   the same without the recorder
  in-process   the same cores and delay lines in one process (what the optimizer runs)
  two threads  the in-process runner with the planner and cord on a second thread (threads=2)
  mujoco       mj_step alone on the same body, replaying every mj_step input of the in-process run
               (torques, joint damping, push) from compiled code (mujoco_native.replay_inputs)

Usage: python bench/graph_speed.py [--duration 10] [--params FILE] [--repeats 3] [--node-param NODE:NAME=VALUE ...]
The wall time of a graph run counts from the plant's first tick to its last (start-up and
shutdown of the processes are reported separately).
"""
import argparse
import pathlib
import tempfile
import time

import numpy as np

import re

from flexgait_bringup.graph import NODES, GraphLauncher
from flexgait_bringup.inprocess import InProcessRunner, two_thread_refusal
from flexgait_bringup.parameter_set import ParameterSet
from flexgait_bringup.verbs.walk import default_parameter_set
from flexgait_sim.mujoco_native import MJ_STEP, address, function_table, replay_inputs


def graph_run(ps, duration, record, overrides=None):
    tmp = pathlib.Path(tempfile.mkdtemp(prefix="fg-graph-bench-"))
    t0 = time.monotonic()
    g = GraphLauncher(tmp / "work", ps, duration_s=duration, pace="fast", record=record, bag_dir=tmp / "bags",
                      run_id="bench", node_overrides=overrides)
    g.start()
    res = g.wait(timeout_s=600)
    total = time.monotonic() - t0
    s = res.summary
    sim = s.get("duration_s") or 0.0
    wall = s.get("wall_s") or float("nan")
    cpu = {}
    for name in NODES:
        m = re.search(r"cpu: ([0-9.]+) s in the run loop, ([0-9.]+) s of it in advance\(\).*?, ([0-9.]+) s in the executor",
                      g.log_tail(name, 400))
        if m:
            cpu[name] = tuple(float(x) for x in m.groups())
    return sim, wall, total, res.ok, s.get("fell"), cpu


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--duration", type=float, default=10.0)
    ap.add_argument("--params", default=None)
    ap.add_argument("--repeats", type=int, default=3, help="graph runs per configuration (median reported)")
    ap.add_argument("--node-param", action="append", default=[], metavar="NODE:NAME=VALUE",
                    help="a ROS parameter for one node of the graph runs, e.g. recorder:drain_period_s=0.0 "
                         "(repeatable; the value is read as YAML)")
    args = ap.parse_args()
    overrides = {}
    for item in args.node_param:
        import yaml

        try:
            node, rest = item.split(":", 1)
            name, value = rest.split("=", 1)
        except ValueError:
            ap.error(f"--node-param {item!r}: expected NODE:NAME=VALUE")
        overrides.setdefault(node, {})[name] = yaml.safe_load(value)
    ps = ParameterSet.load(args.params or default_parameter_set())
    rows = []
    profiles = {}
    # the graph's speed varies from run to run (process scheduling on two cores): each
    # configuration runs --repeats times, interleaved, and the row gives the median run
    runs = {True: [], False: []}
    for _ in range(args.repeats):
        for rec in (True, False):
            runs[rec].append(graph_run(ps, args.duration, rec, overrides))
    for label, rec in (("graph (recording)", True), ("graph (no recorder)", False)):
        got = sorted(runs[rec], key=lambda g: g[0] / g[1] if g[1] == g[1] else 0.0)
        sim, wall, total, ok, fell, cpu = got[len(got) // 2]
        profiles[label] = (sim, wall, cpu)
        speeds = ", ".join(f"{g[0] / g[1]:.2f}" for g in runs[rec])
        rows.append((label, sim, wall, f"median of {len(got)} runs ({speeds} x); start-up + shutdown "
                                       f"{total - wall:.1f} s, ok={all(g[3] for g in got)}, "
                                       f"fell={any(g[4] for g in got)}"))
    r = InProcessRunner(ps)
    r.run(0.1)
    Q, D, X, B = [], [], [], []
    orig = r.plant.tick

    def tick(stim):
        # what the tick's mj_step uses (prepared by the tick before): torques, damping, push
        Q.append(r.plant.data.qfrc_applied.copy())
        D.append(r.plant.model.dof_damping.copy())
        X.append(r.plant.data.xfrc_applied.copy())
        out = orig(stim)
        B.append(r.plant.actuator_bias.copy())      # the contact actuators as the tick's step set them
        return out

    # the in-process runs and the MuJoCo replay alternate, --repeats times each, and each keeps its
    # fastest run: this machine's speed changes within seconds (bench/inprocess_speed.py)
    why_no_two = two_thread_refusal(r.pathways)
    r2 = None if why_no_two else InProcessRunner(ps, threads=2)
    if r2 is not None:
        r2.run(0.1)
    ip_runs, ip2_runs = [], []
    for _ in range(args.repeats):
        ip_runs.append(r.run(args.duration))
        if r2 is not None:
            ip2_runs.append(r2.run(args.duration))
    res = min(ip_runs, key=lambda x: x.wall_s)
    rows.append(("in-process", res.duration_s, res.wall_s, f"fell={res.fell}; fastest of {args.repeats}"))
    if r2 is not None:
        res2 = min(ip2_runs, key=lambda x: x.wall_s)
        same2 = "the same bits" if np.array_equal(r2.plant.data.qpos, r.plant.data.qpos) else "NOT the same bits"
        rows.append(("in-process, two threads", res2.duration_s, res2.wall_s,
                     f"threads=2: planner and cord beside the plant, two cores busy; {same2}; fastest of {args.repeats}"))
    else:
        print(f"in-process, two threads: not measured ({why_no_two})")
    r.plant.tick = tick
    r.fused_loop = False        # the recording needs Plant.tick called per tick (the same bits either way)
    r.run(args.duration)
    r.fused_loop = True
    r.plant.tick = orig
    qpos_end = r.plant.data.qpos.copy()
    p = r.plant
    m, d = p.model, p.data
    Q, D, X, B = np.array(Q), np.array(D), np.array(X), np.array(B)
    mj_args = (d.qfrc_applied, m.dof_damping, d.xfrc_applied, p.actuator_bias, int(function_table()[MJ_STEP]), address(m),
               address(d))
    replay_inputs(Q[:2], D[:2], X[:2], B[:2], *mj_args)     # compile (or load) the replay kernel outside the timing
    mj_walls = []
    for _ in range(args.repeats):
        p.reset(initial_speed=ps.control.initial_speed_m_s)
        t0 = time.perf_counter()
        replay_inputs(Q, D, X, B, *mj_args)
        mj_walls.append(time.perf_counter() - t0)
    same = "the same trajectory bit for bit" if np.array_equal(d.qpos, qpos_end) else "did NOT retrace the run"
    rows.append(("mujoco only", len(Q) * r.tick_s, min(mj_walls),
                 f"same body, the in-process run's mj_step inputs replayed from compiled code: {same}; "
                 f"fastest of {args.repeats}"))
    print(f"parameter set {ps.name}, {args.duration} s requested")
    print("| runner | simulated [s] | wall [s] | x real time | note |")
    print("|---|---|---|---|---|")
    for label, sim, wall, note in rows:
        print(f"| {label} | {sim:.2f} | {wall:.2f} | {sim / wall:.2f} | {note} |")
    print("\nWhere the graph's time goes (the median run of each configuration): CPU seconds of each node's "
          "process per simulated second, in its run loop, split into advance() (the cores and publishing) and "
          "the executor (receiving messages, callbacks, timers); two cores give at most 2 CPU s per wall s")
    print("| configuration | node | run loop [CPU s / sim s] | advance() | executor |")
    print("|---|---|---|---|---|")
    for label, (sim, wall, cpu) in profiles.items():
        for name, (loop, adv, spin) in cpu.items():
            print(f"| {label} | {name} | {loop / sim:.2f} | {adv / sim:.2f} | {spin / sim:.2f} |")
        tot = sum(c[0] for c in cpu.values())
        print(f"| {label} | all nodes | {tot / sim:.2f} | | | (wall {wall / sim:.2f} s per sim s) |")
    speed = {label: sim / wall for label, sim, wall, _ in rows}
    mj = speed["mujoco only"]
    two = (f", {speed['in-process, two threads'] / mj:.2f} on two" if "in-process, two threads" in speed else "")
    print(f"in-process / mujoco-only speed ratio: {speed['in-process'] / mj:.2f} on one thread{two} "
          f"(target >= 0.5, i.e. within 2x); bench/inprocess_speed.py gives the ratio from alternating chunks")


if __name__ == "__main__":
    main()
