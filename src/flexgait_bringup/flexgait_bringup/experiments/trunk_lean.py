"""How far a set's gait leans the trunk forward: the mean pitch of the trunk over a walk.

    python -m flexgait_bringup.experiments.trunk_lean SET [SET ...] [--duration 20] [--from-s 10]

Pitch: the angle of the trunk's own z axis from the vertical in the sagittal plane,
atan2(z_x, z_z) from the afferent trunk quaternion (world frame; positive forward), averaged over
the ticks from ``--from-s`` to the end of the walk.
"""
from __future__ import annotations

import math

import numpy as np

from ..inprocess import InProcessRunner
from ..parameter_set import ParameterSet
from . import experiment_parser


def trunk_pitch_deg(quat_wxyz) -> float:
    """Forward pitch [deg] of the body z axis of the unit quaternion (w, x, y, z)."""
    w, x, y, z = (float(v) for v in quat_wxyz)
    zx = 2.0 * (x * z + w * y)
    zz = 1.0 - 2.0 * (x * x + y * y)
    return math.degrees(math.atan2(zx, zz))


def main(argv=None) -> int:
    ap = experiment_parser("trunk_lean", __doc__)
    ap.add_argument("sets", nargs="+")
    ap.add_argument("--duration", type=float, default=20.0)
    ap.add_argument("--from-s", type=float, default=10.0)
    a = ap.parse_args(argv)
    for name in a.sets:
        r = InProcessRunner(ParameterSet.load(name))
        q0 = r.plant.afferent_layout.trunk_quat.start
        pitch = []

        def on_tick(run, sample):
            if run.plant.time > a.from_s:
                pitch.append(trunk_pitch_deg(sample[q0:q0 + 4]))

        res = r.run(a.duration, on_tick=on_tick)
        p = np.array(pitch)
        fell = f"falls at {res.fall_time_s:.1f} s" if res.fell else "walks"
        print(f"{name}: {fell}; trunk pitch from {a.from_s:g} s: mean {p.mean():.1f} deg, min {p.min():.1f}, "
              f"max {p.max():.1f}" if p.size else f"{name}: {fell}; no sample after {a.from_s:g} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
