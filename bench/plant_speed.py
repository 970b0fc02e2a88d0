#!/usr/bin/env python3
"""Plant-core speed: simulated seconds per wall second, on one core, no ROS.

Loops over the same body in the same run, each simulating ``--duration`` seconds of quiet
standing under the constant standing pattern (contacts active throughout):
  plant      Plant.tick from a Python loop: MuJoCo + 22 MTUs + soft limits + sensors, 1 kHz
  replay     mj_step alone on everything the plant handed each step (joint torques, the soft
             limits' implicit joint damping, the initial push), from compiled code
             (mujoco_native.replay_inputs): the same trajectory bit for bit (checked; a row says
             so if not) at the same contact cost, with no Python cost per step
  zero       mj_step alone with the muscles replaced by zero torques (the body collapses; the
             plant issue's reference), from a Python loop and from compiled code
Then the same for each MuJoCo option variant, to show what each option changes.

Usage: python bench/plant_speed.py [--duration 5] [--repeat 3] [--variants]
Pin to one core for a clean figure: taskset -c 0 python bench/plant_speed.py
"""
import argparse
import math
import time

import mujoco
import numpy as np

from flexgait_sim.mujoco_native import MJ_STEP, address, function_table, replay_inputs
from flexgait_sim.params import load_model
from flexgait_sim.plant import Plant
from flexgait_sim.standing import load_pattern, reset_standing

VARIANTS = {
    "default (file)": {},
    "integrator implicitfast": {"integrator": "implicitfast"},
    "integrator RK4": {"integrator": "RK4"},
    "cone elliptic": {"cone": "elliptic"},
    "solver CG": {"solver": "CG"},
    "iterations 5 / ls 5": {"iterations": 5, "ls_iterations": 5},
    "iterations 100 / ls 50": {"iterations": 100, "ls_iterations": 50},
    "jacobian sparse": {"jacobian": "sparse"},
}


def best_of(fn, repeat):
    return min(fn() for _ in range(repeat))


def measure(params, duration, repeat):
    """Seconds of wall time for: the plant, MuJoCo replaying the plant's inputs, MuJoCo with zero
    torques from a Python loop and from compiled code; whether the replay retraced the plant."""
    plant = Plant(params)
    stim11, posture = load_pattern()
    stim = np.tile(stim11, 2)
    n = int(round(duration / plant.dt))

    def plant_loop():
        reset_standing(plant, posture)
        t0 = time.perf_counter()
        for _ in range(n):
            plant.tick(stim)
        return time.perf_counter() - t0

    m, d = plant.model, plant.data
    # one more (untimed) pass records what each tick's mj_step uses: joint torques, the soft
    # limits' implicit damping, the initial push (prepared by the tick before)
    Q, D, X = np.zeros((n, m.nv)), np.zeros((n, m.nv)), np.zeros((n, m.nbody, 6))
    B = np.zeros((n, m.nu, 10))
    bp = plant.actuator_bias
    reset_standing(plant, posture)
    for k in range(n):
        Q[k], D[k], X[k] = d.qfrc_applied, m.dof_damping, d.xfrc_applied
        plant.tick(stim)
        B[k] = bp                 # the contact actuators as the tick's step set them
    qpos_end = d.qpos.copy()
    fell = plant.fallen
    step_fn, m_adr, d_adr = int(function_table()[MJ_STEP]), address(m), address(d)

    def mujoco_loop():
        reset_standing(plant, posture)
        t0 = time.perf_counter()
        replay_inputs(Q, D, X, B, d.qfrc_applied, m.dof_damping, d.xfrc_applied, bp, step_fn, m_adr, d_adr)
        return time.perf_counter() - t0

    # the plant and its replay alternate, so that a slow phase of a shared machine (its speed
    # drifts within seconds) slows both alike; the fastest run of each stands for its cost
    t_plant = t_mj = math.inf
    for _ in range(repeat):
        t_plant = min(t_plant, plant_loop())
        t_mj = min(t_mj, mujoco_loop())
    same = bool(np.array_equal(d.qpos, qpos_end))
    zeros_q, zeros_x = np.zeros((n, m.nv)), np.zeros((n, m.nbody, 6))

    def zero_loop():
        reset_standing(plant, posture)
        d.qfrc_applied[:] = 0.0
        d.xfrc_applied[:] = 0.0
        m.dof_damping[:] = 0.0
        t0 = time.perf_counter()
        for _ in range(n):
            mujoco.mj_step(m, d)
        return time.perf_counter() - t0

    def zero_compiled():
        reset_standing(plant, posture)
        t0 = time.perf_counter()
        replay_inputs(zeros_q, zeros_q, zeros_x, np.zeros_like(B), d.qfrc_applied, m.dof_damping, d.xfrc_applied, bp,
                      step_fn, m_adr, d_adr)
        return time.perf_counter() - t0

    t_zero = best_of(zero_loop, repeat)
    t_zero_c = best_of(zero_compiled, repeat)
    return t_plant, t_mj, t_zero, t_zero_c, fell, same


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--duration", type=float, default=5.0)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--variants", action="store_true", help="also time each MuJoCo option variant")
    args = ap.parse_args()
    base = load_model()
    print(f"model {base.name}, digest {base.digest()}, {args.duration} s simulated, best of {args.repeat}")
    print("| variant | plant [x real time] | mujoco replay [x real time] | mujoco zero torque, Python loop "
          "[x real time] | mujoco zero torque, compiled loop [x real time] | plant / zero torque (Python) "
          "| plant / zero torque (compiled) | plant / replay | us per tick (plant) |")
    print("|---|---|---|---|---|---|---|---|---|")
    items = VARIANTS.items() if args.variants else [("default (file)", {})]
    for name, opts in items:
        p = load_model(overrides={"world": {"mujoco": {**base.section("world")["mujoco"], **opts}}})
        t_plant, t_mj, t_zero, t_zero_c, fell, same = measure(p, args.duration, args.repeat)
        d = args.duration
        note = f" (fell: {fell})" if fell else ""
        note += "" if same else " (the replay did NOT retrace the plant)"
        print(f"| {name}{note} | {d / t_plant:.1f} | {d / t_mj:.1f} | {d / t_zero:.1f} | {d / t_zero_c:.1f} "
              f"| {t_plant / t_zero:.2f} | {t_plant / t_zero_c:.2f} | {t_plant / t_mj:.2f} "
              f"| {t_plant / d * 1e3:.1f} |", flush=True)


if __name__ == "__main__":
    main()
