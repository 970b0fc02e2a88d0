#!/usr/bin/env python3
"""Step-size convergence study of the plant (rigid body + stiff muscle ODE).

For each scenario the trajectory is computed with several (body time step, muscle sub-steps)
pairs. Two differences are reported, each as the largest joint-angle difference [deg] and the
largest muscle-force difference [fraction of F_max] over 2 s, sampled every 1 ms:
  "halved": against the same setting with the body time step halved (muscle sub-steps halve too),
  "reference": against 0.125 ms x 4 sub-steps.
Prints a Markdown table (docs/CONVERGENCE.md records it).

Scenarios:
  passive  trunk fixed 2 m up, legs hanging from the model's initial posture, zero stimulation
  driven   same, every muscle driven by its own sinusoidal stimulation (0.05..0.5, 1..3 Hz)
  standing whole body on the ground, the constant standing pattern (contacts, no fixed base)

Usage: python bench/plant_convergence.py [--duration 2.0]
"""
import argparse
import math
import time

import numpy as np

from flexgait_sim.params import load_model
from flexgait_sim.plant import Plant
from flexgait_sim.standing import load_pattern, reset_standing

SETTINGS = [(1e-3, 1), (1e-3, 2), (1e-3, 4), (5e-4, 4), (2.5e-4, 4)]
REFERENCE = (1.25e-4, 4)


def stimulation(t, n=22):
    i = np.arange(n)
    f = 1.0 + 2.0 * ((i * 7) % 11) / 10.0          # 1..3 Hz, different per muscle
    ph = 2 * math.pi * ((i * 3) % 22) / 22.0
    return 0.05 + 0.45 * 0.5 * (1 + np.sin(2 * math.pi * f * t + ph))


def run(scenario, dt, nsub, duration):
    p = load_model(overrides={"world": {"timestep_s": dt, "muscle_substeps": nsub}})
    if scenario == "standing":
        plant = Plant(p)
        stim11, posture = load_pattern()
        reset_standing(plant, posture)
        stim_fn = lambda t: np.tile(stim11, 2)  # noqa: E731
    else:
        plant = Plant(p, fixed_trunk=True)
        plant.reset(push=False)
        stim_fn = (lambda t: np.zeros(22)) if scenario == "passive" else stimulation
    every = int(round(1e-3 / dt))
    n = int(round(duration / dt))
    phis, forces = [], []
    t0 = time.perf_counter()
    for k in range(n):
        s = plant.tick(stim_fn(k * dt))
        if k % every == 0:
            phis.append(s[plant.afferent_layout.phi].copy())
            forces.append(s[plant.afferent_layout.force] / plant.muscles.f_max)
    wall = time.perf_counter() - t0
    return np.array(phis), np.array(forces), wall, plant.fallen


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--duration", type=float, default=2.0)
    args = ap.parse_args()
    print("| scenario | body dt [ms] | muscle sub-steps | halved: angle [deg] | halved: force [F_max] "
          "| reference: angle [deg] | reference: force [F_max] | wall [s] |")
    print("|---|---|---|---|---|---|---|---|")
    for scenario in ("passive", "driven", "standing"):
        ref_phi, ref_f, _, _ = run(scenario, *REFERENCE, args.duration)
        for dt, nsub in SETTINGS:
            phi, f, wall, fall = run(scenario, dt, nsub, args.duration)
            hphi, hf, _, _ = run(scenario, dt / 2, nsub, args.duration)

            def err(a, b, fa, fb):
                m = min(len(a), len(b))
                return np.degrees(np.abs(a[:m] - b[:m]).max()), np.abs(fa[:m] - fb[:m]).max()

            eh = err(phi, hphi, f, hf)
            er = err(phi, ref_phi, f, ref_f)
            note = f" (fell: {fall})" if fall and scenario == "standing" else ""
            print(f"| {scenario}{note} | {dt * 1e3:g} | {nsub} | {eh[0]:.3g} | {eh[1]:.3g} | {er[0]:.3g} | {er[1]:.3g} "
                  f"| {wall:.2f} |", flush=True)


if __name__ == "__main__":
    main()
