"""Speed of muscle force sharing (paper eq. 6): microseconds per leg with the network and the QP.

    python bench/force_sharing.py [--calls N] [--repeats K] [--weights FILE.npz] [--json OUT]

Times one call at a time, as the planner tick makes them, over requests drawn like the held-out
set (angles over the trained range, torques up to the maximal muscle torques). Reports the
median over K repeats of the mean time per call, for
  leg network   ForceSharing.leg_forces(method="network"): 11 forces of one leg (numba kernel)
  leg exact     ForceSharing.leg_forces(method="exact"): quadprog QP + frontal rule
  sagittal      the 9-muscle parts alone (solve_network, solve_exact), and min_squared_forces on
                a precomputed R (the QP without the moment-arm evaluation)
  hidden H      the network kernel with random weights of other hidden sizes (speed does not
                depend on the weight values), to show the size-speed trade-off
"""
from __future__ import annotations

import argparse
import json
import pathlib
import platform
import statistics
import sys
import time

import numpy as np

from flexgait_sim.params import load_model
from flexgait_supraspinal import train_force_network as tfn
from flexgait_supraspinal.force_sharing import ForceNetwork, ForceSharing, min_squared_forces


def per_call_us(fn, args_list, repeats: int) -> float:
    """Median over repeats of the mean wall time per call [us]."""
    for a in args_list[:50]:  # warm-up: numba compilation and caches
        fn(*a)
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        for a in args_list:
            fn(*a)
        times.append((time.perf_counter() - t0) / len(args_list) * 1e6)
    return statistics.median(times)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--calls", type=int, default=2000)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--weights", default="default", help="weight file (default: the shipped one)")
    ap.add_argument("--json", help="also write the results to this file")
    a = ap.parse_args(argv)
    params = load_model()
    fs = ForceSharing(params, network=a.weights)
    lo, hi = tfn.angle_domain(params)
    rng = np.random.default_rng(1)
    tau3, pk, pa, R = tfn.sample_requests(fs, a.calls, rng, lo, hi)
    tau4 = np.column_stack([tau3[:, 0], rng.uniform(-60, 60, a.calls), tau3[:, 1], tau3[:, 2]])
    phi4 = np.column_stack([rng.uniform(2.0, 3.5, a.calls), rng.uniform(-0.2, 0.3, a.calls), pk, pa])
    out = np.empty(len(params.muscles))
    res = {}
    res["leg network (11 forces)"] = per_call_us(
        lambda t, p: fs.leg_forces(t, p, "network", out), list(zip(tau4, phi4)), a.repeats)
    res["leg exact (11 forces)"] = per_call_us(
        lambda t, p: fs.leg_forces(t, p, "exact", out), list(zip(tau4, phi4)), a.repeats)
    res["sagittal network solve_network"] = per_call_us(fs.solve_network, list(zip(tau3, pk, pa)), a.repeats)
    res["sagittal exact solve_exact"] = per_call_us(fs.solve_exact, list(zip(tau3, pk, pa)), a.repeats)
    res["sagittal QP only (R given)"] = per_call_us(min_squared_forces, list(zip(R, tau3)), a.repeats)
    res["moment arms R(phi)"] = per_call_us(fs.sagittal_moment_arms, list(zip(pk, pa)), a.repeats)
    net = fs.network
    hidden = {}
    for h in (16, 32, 64, 128, 256, 1000):
        w = np.random.default_rng(h)
        fs.set_network(ForceNetwork(W1=w.normal(size=(5, h)), b1=w.normal(size=h), W2=w.normal(size=(h, 9)) / h,
                                  b2=np.zeros(9), muscles=net.muscles, tau_scale_nm=net.tau_scale_nm,
                                  angle_lo_rad=net.angle_lo_rad, angle_hi_rad=net.angle_hi_rad,
                                  homogeneous=net.homogeneous, fingerprint=net.fingerprint))
        hidden[h] = per_call_us(lambda t, p: fs.leg_forces(t, p, "network", out), list(zip(tau4, phi4)), a.repeats)
    fs.set_network(net)
    print(f"force sharing, one leg, {a.calls} calls x {a.repeats} repeats, weights {net.path.name} "
          f"(H = {net.hidden}); {platform.processor() or platform.machine()}, Python {platform.python_version()}")
    for k, v in res.items():
        print(f"  {k:34s} {v:8.2f} us/call")
    print("  leg network by hidden size H:  " + ", ".join(f"H={h}: {v:.2f} us" for h, v in hidden.items()))
    if a.json:
        pathlib.Path(a.json).write_text(json.dumps({"us_per_call": res, "leg_network_us_by_hidden": hidden,
                                                    "weights": net.path.name, "calls": a.calls,
                                                    "repeats": a.repeats}, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
