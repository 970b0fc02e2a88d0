"""Measure a walk of the original's own code (a log of compare.py --log) with flexgait's gait
measures, as the transfer measures flexgait's walks: does the original, run here, land on the
gait its library records?

    python tools/original_model/measure_log.py LOG.npz [LOG.npz ...]

Each logged state (every 0.5 ms) is put into a flexgait plant (its kinematics only: body points and
trunk velocity are read from MuJoCo's sensors), a foot is in contact where its logged ground force
is positive, and GaitMeasures runs over the whole log; printed: the original's measures at the end
(10 s moving means) and the per-step means of the last 10 s.
"""
from __future__ import annotations

import pathlib
import sys

import mujoco
import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from original import mujoco_state  # noqa: E402

from flexgait_sim.gait_measures import GaitMeasures  # noqa: E402
from flexgait_sim.plant import Plant  # noqa: E402

# the log's contact spheres: 0-3 right foot, 4-7 left; its world axis 1 is vertical (Simscape)
RIGHT, LEFT, VERTICAL = slice(0, 4), slice(4, 8), 1


def measure(path) -> dict:
    """The gait measures of one log: GaitMeasures.summary at its last sample."""
    d = np.load(path)
    t, states, forces = d["t"], d["simscape"], d["contact_force_world"]
    plant = Plant()
    gm = GaitMeasures(tick_s=float(t[1] - t[0]))
    for i in range(len(t)):
        plant.data.qpos[:], plant.data.qvel[:] = mujoco_state(plant, states[i])
        mujoco.mj_forward(plant.model, plant.data)
        gm.update(float(t[i]), forces[i, LEFT, VERTICAL].sum() > 0.0, forces[i, RIGHT, VERTICAL].sum() > 0.0, plant)
    return gm.summary(float(t[-1]))


def main(argv=None) -> int:
    paths = sys.argv[1:] if argv is None else argv
    if not paths:
        print(__doc__, file=sys.stderr)
        return 2
    for p in paths:
        s = measure(p)
        om = s["original_measures"]
        print(f"{p}: the original's measures cadence "
              f"{om['cadence_steps_per_min']:.1f} steps/min, step {om['mean_step_length_m']:.3f} m, speed "
              f"{om['mean_speed_m_s']:.3f} m/s; per step {s['cadence_steps_per_min']:.1f}, {s['step_length_m']:.3f} m")
    return 0


if __name__ == "__main__":
    sys.exit(main())
