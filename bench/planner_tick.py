#!/usr/bin/env python3
"""Wall time of one planner tick, with the force-sharing network and with the exact QP, and the
planner's share of the in-process loop.

A 5 s in-process walk records the ascending stream; the planner then replays it alone: every
tick (state machine; the heavy part every planner period and at every phase switch). Also timed:
the heavy tick's MuJoCo calls on the internal models alone, the part of the planner that is MuJoCo.

Usage: python bench/planner_tick.py [--params FILE] [--duration 5]
"""
import argparse
import time

import numba
import numpy as np

from flexgait_bringup.inprocess import InProcessRunner
from flexgait_bringup.parameter_set import ParameterSet
from flexgait_bringup.verbs.walk import default_parameter_set
from flexgait_common.layout import LEFT
from flexgait_sim.mujoco_native import (MJ_COM_POS, MJ_FULL_M, MJ_INVERSE, MJ_JAC_SITE, MJ_KINEMATICS, MJ_MAKE_M, address,
                                        call_full_m, call_jac_site, call_model_data, function_table)


@numba.njit
def _internal_model_calls(fn, st_m, st_d, sw_m, sw_d, ch_m, ch_d, jacp, jacr, M, site, n):
    """The MuJoCo calls of n heavy ticks on the internal models, as _internal_models makes them."""
    for _ in range(n):
        call_model_data(fn[MJ_KINEMATICS], st_m, st_d)
        call_model_data(fn[MJ_INVERSE], sw_m, sw_d)
        call_model_data(fn[MJ_KINEMATICS], ch_m, ch_d)
        call_model_data(fn[MJ_COM_POS], ch_m, ch_d)
        call_model_data(fn[MJ_MAKE_M], ch_m, ch_d)
        call_jac_site(fn[MJ_JAC_SITE], ch_m, ch_d, jacp, jacr, site)
        call_full_m(fn[MJ_FULL_M], ch_m, ch_d, M)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--params", default=None)
    ap.add_argument("--duration", type=float, default=5.0)
    args = ap.parse_args()
    ps = ParameterSet.load(args.params or default_parameter_set())
    r = InProcessRunner(ps)
    aff = []
    res = r.run(args.duration, on_tick=lambda run, s: aff.append(s.copy()))
    # the loop's time: the best of three runs (the first after the recording run still warms caches)
    t_loop = min(r.run(args.duration).wall_s for _ in range(3))
    n = len(aff)
    out = []
    for method in ("network", "exact"):
        p2 = ParameterSet.load(args.params or default_parameter_set())
        p2.planner = p2.planner.with_constants(force_sharing=method)
        pl = InProcessRunner(p2).planner
        pl.reset(aff[0])
        heavy = 0
        t0 = time.perf_counter()
        for k in range(n):
            last = pl.last_heavy_tick
            pl.step(k)
            pl.push_afferent(k, aff[k])
            heavy += pl.last_heavy_tick != last
        dt = time.perf_counter() - t0
        out.append((method, dt, heavy))
    # the MuJoCo share of a heavy tick: the same five calls on the internal models, left swing,
    # in the state the replay left them in (no Python between them)
    st, sw = 1 - LEFT, LEFT
    sm_st, sm_sw, ch = pl.swing_models[st], pl.swing_models[sw], pl.stance_chains[st]
    mj_args = (function_table(), address(sm_st.model), address(sm_st.data), address(sm_sw.model), address(sm_sw.data),
               address(ch.model), address(ch.data), ch.jacp, ch.jacr, ch.M, int(ch.com_site))
    _internal_model_calls(*mj_args, 10)
    n_mj = 20000
    t0 = time.perf_counter()
    _internal_model_calls(*mj_args, n_mj)
    t_mj = (time.perf_counter() - t0) / n_mj
    print(f"parameter set {ps.name}; planner period {ps.planner.constants['planner_period_s'] * 1e3:g} ms; "
          f"{n} ticks replayed")
    print("| force sharing | us per 1 ms tick (average) | heavy ticks | us per heavy tick (approx.) | share of the in-process loop |")
    print("|---|---|---|---|---|")
    for method, dt, heavy in out:
        print(f"| {method} | {dt / n * 1e6:.1f} | {heavy} | {dt / heavy * 1e6:.1f} | "
              f"{dt / t_loop * 100:.0f} % of {t_loop / n * 1e6:.1f} us |")
    print(f"\nof a heavy tick, the internal models' MuJoCo calls alone (mj_kinematics, mj_inverse, "
          f"mj_kinematics + mj_comPos + mj_makeM, mj_jacSite, mj_fullM; compiled, {n_mj} times): {t_mj * 1e6:.1f} us, i.e. "
          f"{t_mj * out[0][2] / n * 1e6:.1f} us per 1 ms tick at this run's heavy-tick rate")


if __name__ == "__main__":
    main()
