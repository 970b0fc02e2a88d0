"""The in-process runner's tick in compiled form: the owners' compiled ticks (the planner's
``planner_tick``, the cord's ``spinal_step``, the plant's ``plant_tick`` or ``tick_shared`` and the
gait measures' ``quiet_tick``) joined by the delay lines' pushes and reads, in the order of
InProcessRunner.run's Python loop (inprocess.py), on the very arrays the Python objects hold, so
the same bits (test_fused_loop.py). ``nervous_tick`` is the planner's and the cord's part of a
tick, ``body_tick`` the plant's and the measures', ``run_ticks`` the two in turn tick by tick; the
fused loop (fused_loop.py) binds them to a runner and runs the two parts on two threads.
"""
from __future__ import annotations

import numpy as np

from flexgait_common.compiled import kernel
from flexgait_common.delays import gather_delayed, push_row
from flexgait_common.packed_args import f64_1d, f64_2d, i64_1d
from flexgait_sim.gait_measures import quiet_tick
from flexgait_sim.plant import plant_tick, tick_shared
from flexgait_spinal.cord import spinal_step
from flexgait_supraspinal.planner import planner_tick, tick_arrays

# why run_ticks returned (I[I_STOP])
STOP_END, STOP_MEASURES, STOP_FALL, STOP_SPINAL, STOP_HEAVY, STOP_DELAY = range(6)
# the loop's int state I (the nervous side's IA with two threads; I[I_BALANCE:] the muscle split's
# balance B, plant.B_*), float state F and constants C
I_PLANT_TICK, I_STOP, I_ERR, I_LAST_TICK, I_FELL_AT, I_BALANCE = range(6)
I_SIZE = I_BALANCE + 3
F_FALL_TIME, F_SIZE = 0, 1
C_TICK_S, C_PLANT_DT, C_CI, C_FORM, C_STOP_ON_FALL = range(5)
C_SIZE = 5
SAMPLE_ROWS = 256     # quiet 10 ms samples held per call (2.56 s)

_F, _I = np.float64, np.int64
# the arrays of the loop's pack (FusedLoop builds it), their slots and their dtype and dimensions
(L_ASC, L_ASC_ROWS, L_EFF, L_EFF_ROWS, L_EFF_DELAYS, L_EFF_INIT, L_EFF_OUT, L_AFF, L_AFF_ROWS, L_DESC, L_DESC_ROWS,
 L_STIM, L_CMD, L_SAMPLE, L_FALL, L_C, L_I, L_F, L_SD, L_POINTS, L_ROWS, L_MI, L_MF) = range(23)
LOOP_SPEC = ((_F, 2), (_I, 1),                            # ascending ring, tick_of_row
             (_F, 2), (_I, 1), (_I, 1), (_F, 1), (_F, 1),  # efferent ring tick_of_row delays initial, its read
             (_F, 2), (_I, 1), (_F, 2), (_I, 1),          # the cord's afferent and descending ring, tick_of_row
             (_F, 1), (_F, 1), (_F, 1), (_I, 1),          # the cord's stimulation, command, plant sample, fall
             (_F, 1), (_I, 1), (_F, 1),                   # C I F
             (_F, 1), (_I, 1), (_F, 2), (_I, 1), (_F, 1))  # sensordata, point addresses, quiet rows, measures' MI MF


@kernel(inline="always")
def loop_arrays(L):
    """The arrays of the loop's pack ``L``: the nervous side's (nervous_tick), the body side's (body_tick)."""
    asc, asc_rows, eff, eff_rows = f64_2d(L, L_ASC), i64_1d(L, L_ASC_ROWS), f64_2d(L, L_EFF), i64_1d(L, L_EFF_ROWS)
    aff, aff_rows, C = f64_2d(L, L_AFF), i64_1d(L, L_AFF_ROWS), f64_1d(L, L_C)
    nerv = (asc, asc_rows, aff, aff_rows, f64_2d(L, L_DESC), i64_1d(L, L_DESC_ROWS), f64_1d(L, L_CMD),
            f64_1d(L, L_STIM), eff, eff_rows, C)
    body = (eff, eff_rows, i64_1d(L, L_EFF_DELAYS), f64_1d(L, L_EFF_INIT), f64_1d(L, L_EFF_OUT), aff, aff_rows, asc,
            asc_rows, f64_1d(L, L_SAMPLE), i64_1d(L, L_FALL), C, i64_1d(L, L_I), f64_1d(L, L_F), f64_1d(L, L_SD),
            i64_1d(L, L_POINTS), f64_2d(L, L_ROWS), i64_1d(L, L_MI), f64_1d(L, L_MF))
    return nerv, body


@kernel(inline="always")
def nervous_tick(k, fn, spinal_P, heavy_l, heavy_r, pa, form, nerv, IA):
    """The planner's step at tick k, the descending push, the cord's step and the efferent push;
    0, or the STOP_* reason (IA[I_ERR] the heavy tick's or the cord's error)."""
    _, _, _, _, desc, desc_rows, cmd, stim, eff, eff_rows, _ = nerv
    err = planner_tick(k, fn, heavy_l, heavy_r, pa)
    if err < 0:
        return STOP_DELAY
    if err > 0:
        IA[I_ERR] = err
        return STOP_HEAVY
    push_row(desc, desc_rows, k, cmd)
    err = spinal_step(spinal_P, k, form)
    if err != 0:
        IA[I_ERR] = err
        return STOP_SPINAL
    push_row(eff, eff_rows, k, stim)
    return 0


@kernel(inline="always")
def body_tick(k, plant_P, body, push_spinal, M, split, phi_buf):
    """The plant's tick k on the delayed stimulation (its muscles shared from ``split`` on if > 0),
    the afferent pushes (the cord's only with ``push_spinal``: on two threads the nervous side copies
    it) and the measures' quiet_tick; 0 to go on, or the STOP_* reason (I[I_LAST_TICK] = k once
    the sample is out)."""
    (eff, eff_rows, eff_delays, eff_init, eff_out, aff, aff_rows, asc, asc_rows, sample, fall, C, I, F, sd, pts, rows,
     MI, MF) = body
    t = k * C[C_TICK_S]
    if not gather_delayed(eff, eff_rows, eff_delays, k, eff_init, eff_out):
        return STOP_DELAY
    I[I_PLANT_TICK] += 1
    dt = C[C_PLANT_DT]
    if split <= 0:
        plant_tick(plant_P, eff_out, I[I_PLANT_TICK] * dt, dt)
    else:
        tick_shared(plant_P, eff_out, I[I_PLANT_TICK] * dt, dt, k, split, phi_buf, M, I[I_BALANCE:])
    if push_spinal:
        push_row(aff, aff_rows, k, sample)
    push_row(asc, asc_rows, k, sample)
    I[I_LAST_TICK] = k
    if fall[0] != 0:
        I[I_FELL_AT] = k
        F[F_FALL_TIME] = I[I_PLANT_TICK] * dt
        if C[C_STOP_ON_FALL] != 0.0:
            return STOP_FALL
    ci = int(C[C_CI])
    if not quiet_tick(t, sample[ci] > 0.5, sample[ci + 1] > 0.5, MI, MF, sd, pts, rows):
        return STOP_MEASURES
    return 0


@kernel
def run_ticks(k0, k_end, fn, plant_P, spinal_P, heavy_l, heavy_r, T, L):
    """Ticks k0, k0 + 1, ... < k_end of InProcessRunner.run's loop on one thread; the last tick
    done is I[I_LAST_TICK] and why it stopped I[I_STOP]."""
    nerv, body = loop_arrays(L)
    I = i64_1d(L, L_I)
    pa, form = tick_arrays(T), int(f64_1d(L, L_C)[C_FORM])
    I[I_STOP], I[I_ERR], I[I_LAST_TICK] = STOP_END, 0, k0 - 1
    for k in range(k0, k_end):
        stop = nervous_tick(k, fn, spinal_P, heavy_l, heavy_r, pa, form, nerv, I)
        if stop == 0:   # both afferent pushes here, the muscles unshared (I stands in for the unused board)
            stop = body_tick(k, plant_P, body, True, I, 0, f64_1d(L, L_EFF_OUT))
        if stop != 0:
            I[I_STOP] = stop
            return
