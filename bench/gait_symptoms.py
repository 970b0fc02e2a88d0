"""Per-step symptoms of a walk, for comparing this body's gait with the original's and with humans.

    python bench/gait_symptoms.py [--params reference] [--duration 5]

Walks in-process, every tick observed, and prints one row per heel strike: the striking heel's
vertical and forward speed just before contact, the peak vertical ground force in the first 50 ms,
the foot's braking and propulsive impulses until its next strike, the trunk pitch range over the step, the swing
ankle's highest point and the stance knee's largest internal angle. Then the means over the
steps after the first. The numbers are measurements of this body; docs/FIDELITY.md compares them.
"""
from __future__ import annotations

import argparse
import math

import numpy as np

from flexgait_bringup.inprocess import InProcessRunner
from flexgait_bringup.parameter_set import ParameterSet

HEEL_SITES = ("heel_in_l_point", "heel_in_r_point")
ANKLE_SITES = ("ankle_l", "ankle_r")


def trunk_pitch_deg(quat) -> float:
    """Trunk pitch from vertical in the world x-z plane [deg], negative when leaning forward."""
    w, x, y, z = quat
    zx, zz = 2 * (x * z + w * y), 1 - 2 * (x * x + y * y)
    return -math.degrees(math.atan2(zx, zz))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--params", default="reference", help="parameter set name or file (default: reference)")
    ap.add_argument("--duration", type=float, default=5.0, help="simulated seconds (default: 5)")
    a = ap.parse_args(argv)
    ps = ParameterSet.reference() if a.params == "reference" else ParameterSet.load(a.params)
    run = InProcessRunner(ps)
    m = run.plant.model
    import mujoco
    heel = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, s) for s in HEEL_SITES]
    ankle = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, s) for s in ANKLE_SITES]
    ci = run.plant.afferent_layout.contact.start
    rec = {k: [] for k in ("t", "contact", "heel", "ankle_z", "grf", "pitch", "knee")}
    knee_idx = [run.plant.layout.joints.index(f"knee_{leg}") for leg in ("l", "r")]

    def on_tick(r, s):
        p = r.plant
        rec["t"].append(p.time)
        rec["contact"].append(s[ci:ci + 2] > 0.5)
        rec["heel"].append(p.data.site_xpos[heel].copy())
        rec["ankle_z"].append(p.data.site_xpos[ankle, 2].copy())
        rec["grf"].append(p.grf.copy())
        rec["pitch"].append(trunk_pitch_deg(p.data.qpos[3:7]))
        rec["knee"].append(p.phi[knee_idx].copy())

    res = run.run(a.duration, on_tick=on_tick)
    t = np.array(rec["t"]); c = np.array(rec["contact"]); hz = np.array(rec["heel"]); az = np.array(rec["ankle_z"])
    g = np.array(rec["grf"]); pitch = np.array(rec["pitch"]); knee = np.degrees(np.array(rec["knee"]))
    dt = run.tick_s
    print(f"{a.params}: {'falls at %.2f s' % res.fall_time_s if res.fell else 'walks %.0f s' % a.duration}")
    strikes = sorted((i, leg) for leg in (0, 1) for i in (np.flatnonzero(c[1:, leg] & ~c[:-1, leg]) + 1))
    rows = []
    print("t_s   leg  heel_vz  heel_vx  peak_Fz_N  brake_Ns  prop_Ns  pitch_min..max_deg  swing_ankle_max_m  stance_knee_max_deg")
    for n, (i, leg) in enumerate(strikes):
        j = strikes[n + 1][0] if n + 1 < len(strikes) else len(t) - 1
        # the foot's impulses until its next strike (it carries no force in swing): a brief loss of
        # contact while rolling over the ball must not cut its push-off off
        same = [k for k, lg in strikes[n + 1:] if lg == leg]
        end = same[0] if same else len(t) - 1
        vz = (hz[i - 1, leg, 2] - hz[i - 3, leg, 2]) / (2 * dt) if i >= 3 else math.nan
        vx = (hz[i - 1, leg, 0] - hz[i - 3, leg, 0]) / (2 * dt) if i >= 3 else math.nan
        fz = g[i:i + int(0.05 / dt), leg, 2].max()
        gx = g[i:end, leg, 0]
        stance = c[i:end, leg]
        row = (t[i], leg, vz, vx, fz, gx[gx < 0].sum() * dt, gx[gx > 0].sum() * dt,
               pitch[i:j].min(), pitch[i:j].max(), az[i:j, 1 - leg].max(),
               knee[i:end, leg][stance].max() if stance.any() else math.nan)
        rows.append(row)
        print(f"{row[0]:5.2f} {'LR'[leg]:>4} {row[2]:8.2f} {row[3]:8.2f} {row[4]:10.0f} {row[5]:9.1f} {row[6]:8.1f}"
              f"  {row[7]:7.1f}..{row[8]:5.1f}  {row[9]:17.3f}  {row[10]:19.1f}")
    if len(rows) > 2:
        r = np.array(rows[1:-1], dtype=float)
        print(f"mean over {len(r)} steps: heel_vz {r[:, 2].mean():.2f} m/s, peak Fz {r[:, 4].mean():.0f} N "
              f"({r[:, 4].mean() / (9.81 * 80):.1f} body weights), brake {r[:, 5].mean():.1f} Ns, prop {r[:, 6].mean():.1f} Ns, "
              f"pitch range {np.mean(r[:, 8] - r[:, 7]):.1f} deg, swing ankle max {r[:, 9].mean():.3f} m, "
              f"stance knee max {r[:, 10].mean():.1f} deg")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
