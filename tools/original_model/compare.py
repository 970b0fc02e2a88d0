"""Walk the original model's own code (build.sh) and flexgait from the same initial state, with
the same parameters, and print where they part.

    python tools/original_model/compare.py [--row N] [--duration 10] [--dt 1e-5]

--row N: basis gait N (1-based, as `flexgait experiment transfer --rows`) of the original
library (its high-level parameters with the reference spinal parameters and gains), else the
reference vector. The original runs on its generated code, its Simscape multibody functions,
the project's reading of the Simscape contact law and RK4 at --dt; flexgait in-process at its
tick. Prints trunk position and speed and the largest joint-angle difference every --every
seconds, and each model's fall time.
"""
from __future__ import annotations

import argparse
import ctypes
import pathlib
import sys
import time

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from original import OriginalModel, internal_angles, simscape_state  # noqa: E402


def basis_gait(ps, row: int):
    """(parameter set, the original's rtP values) of basis gait ``row`` of the original library,
    the parameter set as `flexgait experiment transfer` builds it."""
    import dataclasses

    from flexgait_bringup.experiments import transfer
    _, lib = transfer.load("original")
    if not 1 <= row <= len(lib.points):
        raise SystemExit(f"--row {row}: the original library has rows 1 to {len(lib.points)}")
    c = lib.points[row - 1].parameters
    rtp = {"v_init": c.initial_speed_m_s, "stepDur": c.swing_duration_s, "propulsion": c.propulsion_m_s2,
           "theta0": c.stance_hip_reference_rad,
           "Target13": [c.late_swing_hip_target_rad, c.late_swing_knee_target_rad, c.swing_ankle_target_rad],
           "Target02": [c.early_swing_hip_target_rad, c.early_swing_knee_target_rad, c.swing_ankle_target_rad]}
    return dataclasses.replace(ps, control=c), rtp


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--duration", type=float, default=10.0)
    ap.add_argument("--dt", type=float, default=1e-5, help="RK4 step of the original [s]")
    ap.add_argument("--every", type=float, default=0.5)
    ap.add_argument("--build", default=None, help="build folder of build.sh (default .original_model)")
    ap.add_argument("--row", type=int, default=None, help="basis gait of the original library (1-98)")
    ap.add_argument("--original-only", action="store_true", help="walk the original's code only")
    ap.add_argument("--log", default=None, metavar="FILE.npz",
                    help="save the original's Simscape state and each contact sphere's world force every 0.5 ms "
                         "(ground forces need --dt 5e-6: the stick-slip friction is stiffer than RK4 at 10 us)")
    args = ap.parse_args(argv)

    from flexgait_bringup.inprocess import InProcessRunner
    from flexgait_bringup.parameter_set import ParameterSet

    ps = ParameterSet.reference()
    om = OriginalModel(args.build) if args.build else OriginalModel()
    if args.row is not None:
        ps, rtp = basis_gait(ps, args.row)
        om.set_parameters(**rtp)
    runner = InProcessRunner(ps)
    om.start(simscape_state(runner.plant))
    log_f = {}

    def on_tick(run, sample):
        t = round(run.plant.time, 6)
        k = int(round(t / 0.001))
        if abs(t - k * 0.001) < 1e-9:
            d = run.plant.data
            log_f[k] = (d.qpos[0], d.qvel[0], run.plant.phi.copy())

    t0 = time.monotonic()
    fg_fall = None
    if not args.original_only:
        res = runner.run(args.duration, on_tick=on_tick)
        fg_fall = res.fall_time_s if res.fell else None
    n = int(round(args.duration / args.dt))
    per_ms = int(round(0.001 / args.dt))
    log_o, status = {}, 0
    per_log = max(1, int(round(0.0005 / args.dt)))
    saved = {"t": [], "simscape": [], "contact_force_world": []}
    forces = (ctypes.c_double * 24).in_dll(om.lib, "g_contact_fw")
    for i in range(n):
        status = om.step(args.dt)
        if (i + 1) % per_ms == 0:
            s = om.simscape()
            log_o[(i + 1) // per_ms] = (s[0], s[7], internal_angles(s))
        if args.log and (i + 1) % per_log == 0:
            om.refresh()            # the forces at the current state, not the last RK4 stage's
            saved["t"].append(om.time)
            saved["simscape"].append(om.simscape())
            saved["contact_force_world"].append(np.array(forces[:]).reshape(8, 3))
        if status:
            break
    if args.log:
        np.savez(args.log, **{k: np.array(v) for k, v in saved.items()},
                 note="Simscape world: x forward, y up, z right; spheres 0-3 right foot, 4-7 left")
    o_end = om.time
    if args.original_only:
        xs = sorted(log_o)
        x_end = log_o[xs[-1]][0] if xs else float("nan")
        print(f"row {args.row}: original's code {'stops at %.2f s (status %d)' % (o_end, status) if status else 'walks %g s' % args.duration}, "
              f"{x_end - log_o[xs[0]][0]:.2f} m, mean speed {(x_end - log_o[xs[0]][0]) / max(o_end, 1e-9):.2f} m/s; "
              f"wall {time.monotonic() - t0:.0f} s", flush=True)
        return 0
    print(f"# flexgait: {'falls at %.2f s' % fg_fall if fg_fall else 'walks %.0f s' % args.duration}; "
          f"original's code: {'stops at %.2f s (status %d)' % (o_end, status) if status else 'walks %.0f s' % args.duration}; "
          f"wall {time.monotonic() - t0:.0f} s")
    print("| t [s] | original x, v [m, m/s] | flexgait x, v | largest joint-angle difference [deg] (joint) |")
    print("|---|---|---|---|")
    names = ["hip_l", "abd_l", "knee_l", "ankle_l", "hip_r", "abd_r", "knee_r", "ankle_r"]
    k = 0
    step = int(round(args.every / 0.001))
    for k in sorted(set(log_f) & set(log_o)):
        if k % step:
            continue
        xo, vo, po = log_o[k]
        xf, vf, pf = log_f[k]
        dd = np.degrees(po - pf)
        j = int(np.argmax(np.abs(dd)))
        print(f"| {k / 1000:.2f} | {xo:.3f}, {vo:.2f} | {xf:.3f}, {vf:.2f} | {dd[j]:+.1f} ({names[j]}) |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
