#!/usr/bin/env python3
"""Plant-core speed: simulated seconds per wall second, on one core, no ROS.

Three loops over the same body in the same run, each simulating ``--duration`` seconds of quiet
standing under the constant standing pattern (contacts active throughout):
  plant      Plant.tick: MuJoCo + 22 MTUs + soft limits + sensors, 1 kHz
  mujoco     mj_step alone, replaying the joint torques the plant loop applied (open loop,
             from the same initial state: the same contact situation at the same cost)
  zero       mj_step alone with the muscles replaced by zero torques (the body collapses)
Then the same for each MuJoCo option variant, to show what each option changes.

Usage: python bench/plant_speed.py [--duration 5] [--repeat 3] [--variants]
Pin to one core for a clean figure: taskset -c 0 python bench/plant_speed.py
"""
import argparse
import time

import mujoco
import numpy as np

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
    plant = Plant(params)
    stim11, posture = load_pattern()
    stim = np.tile(stim11, 2)
    n = int(round(duration / plant.dt))
    torques = np.zeros((n, plant.model.nv))

    def plant_loop():
        reset_standing(plant, posture)
        t0 = time.perf_counter()
        for k in range(n):
            torques[k] = plant._qfrc
            plant.tick(stim)
        return time.perf_counter() - t0

    t_plant = best_of(plant_loop, repeat)
    fell = plant.fallen
    m, d = plant.model, plant.data

    def mujoco_loop():
        reset_standing(plant, posture)
        qfrc = d.qfrc_applied
        t0 = time.perf_counter()
        for k in range(n):
            qfrc[:] = torques[k]
            mujoco.mj_step(m, d)
        return time.perf_counter() - t0

    t_mj = best_of(mujoco_loop, repeat)

    def zero_loop():
        reset_standing(plant, posture)
        d.qfrc_applied[:] = 0.0
        m.dof_damping[:] = 0.0
        t0 = time.perf_counter()
        for k in range(n):
            mujoco.mj_step(m, d)
        return time.perf_counter() - t0

    t_zero = best_of(zero_loop, repeat)
    return t_plant, t_mj, t_zero, fell


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--duration", type=float, default=5.0)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--variants", action="store_true", help="also time each MuJoCo option variant")
    args = ap.parse_args()
    base = load_model()
    print(f"model {base.name}, digest {base.digest()}, {args.duration} s simulated, best of {args.repeat}")
    print("| variant | plant [x real time] | mujoco replay [x real time] | mujoco zero-torque [x real time] "
          "| plant / mujoco replay | us per tick (plant) |")
    print("|---|---|---|---|---|---|")
    items = VARIANTS.items() if args.variants else [("default (file)", {})]
    for name, opts in items:
        p = load_model(overrides={"world": {"mujoco": {**base.section("world")["mujoco"], **opts}}})
        t_plant, t_mj, t_zero, fell = measure(p, args.duration, args.repeat)
        d = args.duration
        note = f" (fell: {fell})" if fell else ""
        print(f"| {name}{note} | {d / t_plant:.1f} | {d / t_mj:.1f} | {d / t_zero:.1f} | {t_plant / t_mj:.2f} "
              f"| {t_plant / d * 1e3 * 1e3 / 1e3:.1f} |", flush=True)


if __name__ == "__main__":
    main()
