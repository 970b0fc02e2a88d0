"""Walk the original model's own code (build.sh) with a variable-step stiff solver, as the
original was run: MATLAB's ode15s at RelTol 1e-3, max step 10 ms, AbsTol auto (MODEL_REFERENCE
1, "Simulation and solver settings"). compare.py integrates the same code with RK4 at a fixed
step of 10-20 us, which solves the equations to about 1e-8; ode15s at RelTol 1e-3 does not, and
its truncation error in the stiff contact is itself part of the gait the original recorded.

    python tools/original_model/variable_step.py [--row N] [--duration 20] [--rtol 1e-3] [--log F.npz]

The solver is scipy's BDF (variable order 1-5 with the NDF coefficients of Shampine and
Reichelt, the method family of ode15s; error in the RMS norm where ode15s takes the max norm),
its steps ending on every 1 ms sample hit (the model's 1 ms and 10 ms measurement buffers force
those in Simulink as well), each accepted step a major step of the model (outputs, then discrete
updates). AbsTol as Simulink's auto: 1e-6 at the start, then RelTol x the largest |x_i| so far.
Not reproduced: Simulink's zero-crossing location (events land on the step that contains them,
as in compare.py), its Jacobian updates and its exact error norm. --log writes the Simscape state
and the contact forces every 1 ms for measure_log.py.
"""
from __future__ import annotations

import argparse
import ctypes
import pathlib
import sys
import time

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from compare import basis_gait  # noqa: E402
from original import OriginalModel, simscape_state  # noqa: E402

SAMPLE_S = 0.001


def run(row: int | None, duration_s: float, rtol: float, max_step_s: float, log: str | None,
        every_s: float = 1.0) -> dict:
    from scipy.integrate import BDF

    from flexgait_bringup.inprocess import InProcessRunner
    from flexgait_bringup.parameter_set import ParameterSet

    ps = ParameterSet.reference()
    om = OriginalModel()
    if row is not None:
        ps, rtp = basis_gait(ps, row)
        om.set_parameters(**rtp)
    om.start(simscape_state(InProcessRunner(ps).plant))
    lib = om.lib
    D = ctypes.POINTER(ctypes.c_double)
    lib.om_major.argtypes = [ctypes.c_double, D]
    lib.om_derivs.argtypes = [ctypes.c_double, D, D]
    forces = (ctypes.c_double * 24).in_dll(lib, "g_contact_fw")
    n_eval = [0]

    def f(t, x):
        x = np.ascontiguousarray(x, float)
        dx = np.empty_like(x)
        if lib.om_derivs(t, x.ctypes.data_as(D), dx.ctypes.data_as(D)):
            raise RuntimeError(f"original model at t = {t}: {lib.om_error()}")
        n_eval[0] += 1
        return dx

    x = om.state.copy()
    status = lib.om_major(0.0, x.ctypes.data_as(D))
    peak = np.abs(x)
    solver = BDF(f, 0.0, x, t_bound=SAMPLE_S, rtol=rtol, atol=1e-6, max_step=max_step_s)
    saved = {"t": [], "simscape": [], "contact_force_world": []}
    k, steps, resets, t0 = 1, 0, 0, time.monotonic()
    n_ms = int(round(duration_s / SAMPLE_S))
    while status == 0 and k <= n_ms:
        solver.step()
        if solver.status == "failed":
            status = 3
            break
        steps += 1
        y = np.array(solver.y, float)
        status = lib.om_major(solver.t, y.ctypes.data_as(D))
        if not np.array_equal(y, solver.y):
            # the discrete update reset continuous states (an integrator's reset): the solver goes
            # on from the reset state, as Simulink's does after a reset (its history restarts)
            resets += 1
            solver.y[:] = y
            solver.D[0] = y
        np.maximum(peak, np.abs(y), out=peak)
        if solver.status == "finished":          # on the sample hit k ms
            solver.atol = np.maximum(1e-6, rtol * peak)
            if log:
                f(solver.t, y)                   # the contact forces at this state
                lib.om_major(solver.t, y.ctypes.data_as(D))
                saved["t"].append(solver.t)
                saved["simscape"].append(y[:29].copy())
                saved["contact_force_world"].append(np.array(forces[:]).reshape(8, 3))
            if k % int(round(every_s / SAMPLE_S)) == 0:
                print(f"t {solver.t:.3f} s, x {y[0]:.3f} m, steps {steps}, evaluations {n_eval[0]}, resets {resets}, "
                      f"wall {time.monotonic() - t0:.0f} s", flush=True)
            k += 1
            solver.t_bound = k * SAMPLE_S
            solver.status = "running"
    if log:
        np.savez(log, **{kk: np.array(v) for kk, v in saved.items()},
                 note="Simscape world: x forward, y up, z right; spheres 0-3 right foot, 4-7 left")
    return {"row": row, "t_end_s": float(solver.t), "status": status, "steps": steps, "evaluations": n_eval[0],
            "resets": resets,
            "x_m": float(solver.y[0]), "wall_s": time.monotonic() - t0}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--row", type=int, default=None, help="basis gait of the original library (1-98); default: reference")
    ap.add_argument("--duration", type=float, default=20.0)
    ap.add_argument("--rtol", type=float, default=1e-3)
    ap.add_argument("--max-step", type=float, default=0.01)
    ap.add_argument("--log", default=None, metavar="FILE.npz")
    args = ap.parse_args(argv)
    r = run(args.row, args.duration, args.rtol, args.max_step, args.log)
    what = {0: f"walks {args.duration:g} s", 2: "stops (a joint beyond its range)", 1: "errs", 3: "solver failed"}
    print(f"row {r['row']}: the original's code with BDF rtol {args.rtol:g}: {what[r['status']]} at "
          f"{r['t_end_s']:.3f} s, x {r['x_m']:.2f} m; {r['steps']} steps, {r['evaluations']} evaluations, "
          f"{r['resets']} resets, "
          f"wall {r['wall_s']:.0f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
