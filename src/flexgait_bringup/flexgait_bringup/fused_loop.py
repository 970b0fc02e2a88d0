"""The in-process loop's ticks in one compiled call: the same kernels, in the same order, as
InProcessRunner's Python loop, without Python between them.

A tick of the loop (inprocess.py) is about ten calls from Python into compiled kernels with
Python glue around each: the planner's state machine and its heavy-tick arguments, the delay
lines' pushes and reads, the spinal cord's checks, the plant's wrapper, the gait measures'
contact debounce. That glue cost about 40 % of the loop (bench/inprocess_speed.py). Here
``_run_ticks`` runs consecutive ticks calling the very kernels the Python loop calls
(``Plant``'s ``_tick``, ``_spinal_step_packed``, ``_heavy_tick_packed``, ``gather_delayed``) on the
very arrays the Python objects hold, and writes the planner's and the gait measures' few
Python-side values back when it returns. The state machine's step and the heavy tick's inputs are
the same compiled functions the Python objects call (``fsm.next_state``, ``fill_plan_inputs``); the
bookkeeping around them and the measures' debounce are restated here with the same expressions,
so the fused ticks give the same bits (``test_fused_loop.py`` compares every
signal of a walk with a gait switch and the run summaries).

It returns to Python (which then finishes that tick exactly as the Python loop would) at every
tick the gait measures must look at the body (a heel strike, the onset of double support, the
10 ms sample, a debounced contact change), at a fall when the run stops on falls, and on an
error; ticks with a gait transition or a pending command run in Python (InProcessRunner.run).

Two threads (``InProcessRunner(threads=2)``): the tick splits into a nervous side (the planner's
step, the descending push, the spinal cord's step, the efferent push: ``_nervous_ticks``) and a
body side (the efferent read, the plant's tick, the afferent pushes, the measures' debounce:
``_body_ticks``), each on its own thread. The delays allow it: the planner reads the sample of
tick k - 1 (ascending delay one tick), the cord that of k - 2 or older (its shortest afferent
delay is two ticks) and the plant the stimulation of k - 1 (efferent delay one tick), so tick k of
either side needs only tick k - 1 of the other. Each side publishes the last tick it has done in
a counter (release store) and waits, spinning, until the other's counter (acquire load) allows
its next tick; everything a side wrote before publishing tick k is then visible to the other.
The plant's tick is the longer part, so the nervous side, once its own tick is done, also takes
half of the plant's muscles: the body thread runs the tick in parts (``_tick_head``: mj_step and
the sample; the muscle integration in two ranges, ``_muscles_part``; ``_tick_tail``: the coming
step's torques), publishes that the muscles may start, integrates the first half and then claims
the second with a compare-and-swap; the nervous side tries the same claim, and whichever gets it
integrates that half (on heavy ticks the body usually does, the nervous side being late). The
muscles are independent, so who integrates which changes no bit. Each side calls the same kernels
on the same arrays as one thread, so the bits are the same (``test_fused_loop.py``;
``test_plant.py`` for the tick in parts). It pays where the second thread has a core of its own: it
keeps both cores busy, so the optimizer (whose workers fill the cores) and recorded runs (the
Python loop) do not use it. On an error of the nervous side at tick k the plant may already have
done tick k as well; the run ends with the same error.
"""
from __future__ import annotations

import threading

import numpy as np

from flexgait_sim.atomics import (compare_exchange, cpu_nap, cpu_pause, cpu_yield, cycle_count, load_acquire,
                                   store_release)
from flexgait_sim.compiled import kernel
from flexgait_sim.delays import gather_delayed
from flexgait_sim.gait_measures import DEBOUNCE_S
from flexgait_sim.packed_args import Pack, f64_1d, f64_2d, i64_1d
from flexgait_sim.plant import SA_TRUNK_VEL
from flexgait_sim.plant import _muscles_part, _muscles_part_own, _tick_head, _tick_tail
from flexgait_sim.plant import _tick as _plant_tick
from flexgait_spinal.cord import R_TOTAL, _spinal_step_packed
from flexgait_supraspinal.fsm import S0, S1, S2, S3, next_state
from flexgait_supraspinal.planner import ANKLE, HIP, KNEE, ROLL, _heavy_tick_packed, fill_plan_inputs

# why _run_ticks returned (I[I_STOP])
STOP_END, STOP_MEASURES, STOP_FALL, STOP_SPINAL, STOP_HEAVY, STOP_DELAY = range(6)

# the int state I and the float state F (in and out)
(I_FSM_STATE, I_FSM_TRANSITIONS, I_LAST_HEAVY, I_LAMBDA_FIRST, I_PLANT_TICK, I_MEAS_TICK, I_MEAS_PREV_L,
 I_MEAS_PREV_R, I_MEAS_PREV_DOUBLE, I_MEAS_X0_UNSET, I_STOP, I_ERR, I_LAST_TICK, I_FELL_AT, I_N_SAMPLES,
 I_BALANCE_SUM, I_BALANCE_N, I_OWN_SUM) = range(18)
I_SIZE = 18
SAMPLE_ROWS = 256     # quiet 10 ms samples held per call (2.56 s)
(F_FSM_ENTERED, F_FSM_SWING_STARTED, F_LAST_ON_L, F_LAST_ON_R, F_FALL_TIME) = range(5)
F_SIZE = 5
# the constants C
(C_TICK_S, C_PLANT_DT, C_T_SW, C_PROPULSION, C_HIP_REF, C_EARLY_FRACTION, C_TARGET_LAT, C_FREEZE, C_TEXTBOOK,
 C_ACC_LIMIT, C_PROP_LIMIT, C_PERIOD, C_CI, C_HIP_REF_AT, C_PHASE_AT, C_FORM, C_MEAS_EVERY,
 C_STOP_ON_FALL) = range(18)
C_SIZE = 18

_F, _I = np.float64, np.int64
# the arrays of the loop's pack, in order
_LOOP_SPEC = ((_F, 2), (_I, 1), (_I, 1), (_F, 1), (_F, 1),       # ascending: ring tick_of_row delays initial, a
              (_F, 2), (_I, 1), (_I, 1), (_F, 1), (_F, 1),       # efferent: ring tick_of_row delays initial, out
              (_F, 2), (_I, 1), (_F, 2), (_I, 1),                # spinal afferent ring/rows, descending ring/rows
              (_F, 2), (_F, 1), (_F, 1), (_F, 1), (_I, 1),       # spinal outputs, command, acc, plant sample, fall
              (_F, 2), (_F, 2), (_F, 2),                         # alphas per dt in ticks, targets, gains
              (_F, 1), (_I, 1), (_F, 1),                         # C, I, F
              (_F, 1), (_I, 1), (_F, 2))                         # sensordata, point addresses, quiet samples


@kernel(inline="always")
def _planner_tick(k, fn, heavy_l, heavy_r, asc_ring, asc_rows, asc_delays, asc_init, a, cmd, acc, alphas, targets,
                  gains, C, IA, FA, sp_desc, sp_desc_rows):
    """Supraspinal.step at tick k (no pending command, no transition) and the descending push;
    0, or STOP_DELAY / STOP_HEAVY (IA[I_ERR] the heavy tick's error)."""
    if not gather_delayed(asc_ring, asc_rows, asc_delays, k, asc_init, a):
        return STOP_DELAY
    tick_s = C[C_TICK_S]
    ci = int(C[C_CI])
    hip_at, phase_at = int(C[C_HIP_REF_AT]), int(C[C_PHASE_AT])
    T_sw = C[C_T_SW]
    t = k * tick_s
    # GaitStateMachine.update
    prev = IA[I_FSM_STATE]
    st = next_state(prev, FA[F_FSM_ENTERED], t, a[ci] > 0.5, a[ci + 1] > 0.5, T_sw)
    switched = st != prev
    if switched:
        FA[F_FSM_ENTERED] = t
        IA[I_FSM_TRANSITIONS] += 1
        if prev == S1 or prev == S3:
            FA[F_FSM_SWING_STARTED] = t
    IA[I_FSM_STATE] = st
    sw = 1 if (st == S0 or st == S1) else 0          # RIGHT swings in S0, S1
    early = st == S0 or st == S2
    ph_sw = 1.0 if early else 2.0                    # DescendingLayout.PHASE_EARLY/LATE_SWING
    if switched or k % int(C[C_PERIOD]) == 0:
        # Supraspinal._plan
        last = IA[I_LAST_HEAVY]
        dt_ticks = 1 if last < 0 else k - last
        dt = tick_s if last < 0 else (k - last) * tick_s
        IA[I_LAST_HEAVY] = k
        if switched:
            acc[HIP] = 0.0
            acc[KNEE] = 0.0
            if early:
                acc[ROLL] = 0.0
                acc[ANKLE] = 0.0
        P = heavy_r if sw == 1 else heavy_l
        row = 0 if early else 1
        fill_plan_inputs(f64_1d(P, 3), dt, alphas[dt_ticks], gains[row], C[C_TARGET_LAT], targets[row], early,
                         C[C_EARLY_FRACTION], T_sw, t, FA[F_FSM_ENTERED], FA[F_FSM_SWING_STARTED], C[C_FREEZE],
                         C[C_TEXTBOOK], C[C_ACC_LIMIT], C[C_PROPULSION], C[C_PROP_LIMIT])
        err = _heavy_tick_packed(fn, sw, early, False, IA[I_LAMBDA_FIRST] != 0, dt, a, P)
        if err:
            IA[I_ERR] = err
            return STOP_HEAVY
        IA[I_LAMBDA_FIRST] = 0
        cmd[hip_at] = C[C_HIP_REF]
        cmd[hip_at + 1] = C[C_HIP_REF]
    if sw == 1:
        cmd[phase_at] = 0.0
        cmd[phase_at + 1] = ph_sw
    else:
        cmd[phase_at] = ph_sw
        cmd[phase_at + 1] = 0.0
    # the descending pathway: the command of tick k into the spinal cord's delay line
    row_d = k % sp_desc.shape[0]
    for c in range(cmd.shape[0]):
        sp_desc[row_d, c] = cmd[c]
    sp_desc_rows[row_d] = k
    return 0


@kernel(inline="always")
def _spinal_tick(k, spinal_P, sp_out, eff_ring, eff_rows, C, I):
    """The spinal cord's step at tick k (its command already pushed) and the efferent push of
    its stimulation; 0, or STOP_SPINAL (I[I_ERR] the spinal cord's error)."""
    err = _spinal_step_packed(spinal_P, k, int(C[C_FORM]))
    if err != 0:
        I[I_ERR] = err
        return STOP_SPINAL
    row_e = k % eff_ring.shape[0]
    for i in range(sp_out.shape[1]):
        eff_ring[row_e, i] = sp_out[R_TOTAL, i]
    eff_rows[row_e] = k
    return 0


@kernel(inline="always")
def _body_tick(k, plant_P, eff_ring, eff_rows, eff_delays, eff_init, eff_out, sp_aff, sp_aff_rows, asc_ring, asc_rows,
               sample, fall, C, I, F, sd, pts, samples, push_spinal, S, split, phi_buf):
    """The plant's tick k on the delayed stimulation and the gait measures' debounce; 0 to go
    on, or the STOP_* reason (I[I_LAST_TICK] = k once the plant's sample is out). The sample goes
    into the planner's ascending delay line, and with ``push_spinal`` into the cord's afferent one
    (on two threads the nervous side copies it there: see _nervous_ticks)."""
    tick_s = C[C_TICK_S]
    ci = int(C[C_CI])
    t = k * tick_s
    if not gather_delayed(eff_ring, eff_rows, eff_delays, k, eff_init, eff_out):
        return STOP_DELAY
    I[I_PLANT_TICK] += 1
    if split <= 0:
        _plant_tick(plant_P, eff_out, I[I_PLANT_TICK] * C[C_PLANT_DT], C[C_PLANT_DT])
    else:
        # the plant's tick with its muscles in two halves: this side integrates muscles
        # 0 ... split - 1 and the second half too unless the nervous side has claimed it first
        dt = C[C_PLANT_DT]
        _tick_head(plant_P, eff_out, I[I_PLANT_TICK] * dt, dt)
        store_release(S, S_GO, k)
        nm = eff_out.shape[0]
        mine_start = cycle_count()
        _muscles_part(plant_P, dt, 0, split, phi_buf)
        if compare_exchange(S, S_CLAIM, k - 1, k):
            _muscles_part(plant_P, dt, split, nm, phi_buf)
        else:
            mine_done = cycle_count()
            spins = 0
            while load_acquire(S, S_DONE) < k:
                spins = _wait_a_little(spins)
            # how much later than this side's half the other one was done (the processors'
            # time-stamp counters), for FusedLoop's choice of the split
            I[I_BALANCE_SUM] += S[S_DONE_AT] - mine_done
            I[I_OWN_SUM] += mine_done - mine_start
            I[I_BALANCE_N] += 1
        _tick_tail(plant_P, dt)
    # ---- the afferent sample of tick k to both nervous layers
    if push_spinal:
        row_a = k % sp_aff.shape[0]
        for c in range(sample.shape[0]):
            sp_aff[row_a, c] = sample[c]
        sp_aff_rows[row_a] = k
    row_a = k % asc_ring.shape[0]
    for c in range(sample.shape[0]):
        asc_ring[row_a, c] = sample[c]
    asc_rows[row_a] = k
    I[I_LAST_TICK] = k
    if fall[0] != 0:
        I[I_FELL_AT] = k
        F[F_FALL_TIME] = I[I_PLANT_TICK] * C[C_PLANT_DT]
        if C[C_STOP_ON_FALL] != 0.0:
            return STOP_FALL
    # ---- GaitMeasures.update's contact debounce: a quiet tick only moves the last-contact
    # times and the tick count; any other tick goes back to Python, which runs update() whole
    raw_l = sample[ci] > 0.5
    raw_r = sample[ci + 1] > 0.5
    if raw_l:
        on_l = True
    else:
        on_l = t - F[F_LAST_ON_L] < DEBOUNCE_S - 1e-9
    if raw_r:
        on_r = True
    else:
        on_r = t - F[F_LAST_ON_R] < DEBOUNCE_S - 1e-9
    prev_l = I[I_MEAS_PREV_L] != 0
    prev_r = I[I_MEAS_PREV_R] != 0
    double = on_l and on_r
    if on_l != prev_l or on_r != prev_r or (double and I[I_MEAS_PREV_DOUBLE] == 0) or I[I_MEAS_X0_UNSET] != 0:
        return STOP_MEASURES
    if I[I_MEAS_TICK] % int(C[C_MEAS_EVERY]) == 0:
        # the 10 ms sample alone: keep what update() would read of the body, for quiet_samples
        n = I[I_N_SAMPLES]
        if n == samples.shape[0]:
            return STOP_MEASURES
        for p in range(4):
            for q in range(3):
                samples[n, 3 * p + q] = sd[pts[p] + q]
        I[I_N_SAMPLES] = n + 1
    if raw_l:
        F[F_LAST_ON_L] = t
    if raw_r:
        F[F_LAST_ON_R] = t
    I[I_MEAS_TICK] += 1
    return 0


@kernel(inline="always")
def _unpack(L):
    return (f64_2d(L, 0), i64_1d(L, 1), i64_1d(L, 2), f64_1d(L, 3), f64_1d(L, 4),
            f64_2d(L, 5), i64_1d(L, 6), i64_1d(L, 7), f64_1d(L, 8), f64_1d(L, 9),
            f64_2d(L, 10), i64_1d(L, 11), f64_2d(L, 12), i64_1d(L, 13),
            f64_2d(L, 14), f64_1d(L, 15), f64_1d(L, 16), f64_1d(L, 17), i64_1d(L, 18),
            f64_2d(L, 19), f64_2d(L, 20), f64_2d(L, 21),
            f64_1d(L, 22), i64_1d(L, 23), f64_1d(L, 24),
            f64_1d(L, 25), i64_1d(L, 26), f64_2d(L, 27))


@kernel
def _run_ticks(k0, k_end, fn, plant_P, spinal_P, heavy_l, heavy_r, L):
    """Ticks k0, k0 + 1, ... < k_end of InProcessRunner.run's loop (see the module docstring);
    the last tick done is I[I_LAST_TICK] and why it stopped I[I_STOP]."""
    (asc_ring, asc_rows, asc_delays, asc_init, a, eff_ring, eff_rows, eff_delays, eff_init, eff_out,
     sp_aff, sp_aff_rows, sp_desc, sp_desc_rows, sp_out, cmd, acc, sample, fall, alphas, targets, gains,
     C, I, F, sd, pts, samples) = _unpack(L)
    I[I_STOP] = STOP_END
    I[I_ERR] = 0
    I[I_LAST_TICK] = k0 - 1
    I[I_N_SAMPLES] = 0
    for k in range(k0, k_end):
        stop = _planner_tick(k, fn, heavy_l, heavy_r, asc_ring, asc_rows, asc_delays, asc_init, a, cmd, acc, alphas,
                             targets, gains, C, I, F, sp_desc, sp_desc_rows)
        if stop == 0:
            stop = _spinal_tick(k, spinal_P, sp_out, eff_ring, eff_rows, C, I)
        if stop == 0:
            # one thread: both afferent pushes here, the plant's tick whole (split 0; the counter
            # array and joint buffer arguments are then unused: I and C stand in for them)
            stop = _body_tick(k, plant_P, eff_ring, eff_rows, eff_delays, eff_init, eff_out, sp_aff, sp_aff_rows,
                              asc_ring, asc_rows, sample, fall, C, I, F, sd, pts, samples, True, I, 0, C)
        if stop != 0:
            I[I_STOP] = stop
            return


# the two threads' counters in S (one cache line apart, so that one side's stores do not evict
# the line the other spins on): the last tick each side has done, and the last it will do
S_NERVOUS_DONE, S_NERVOUS_END, S_BODY_DONE, S_BODY_END = 0, 1, 8, 9
# the muscle split of the body's tick k: GO = k once its sample is out (the muscles may start),
# CLAIM = k once one side has taken the second half, DONE = k once the nervous side finished it
S_GO, S_CLAIM, S_DONE = 16, 24, 32
S_DONE_AT = 33        # the nervous side's time-stamp counter when it was done (written before DONE)
REBALANCE_TICKS = 50  # ticks of a fused call with both halves worked on, before the split may move
S_SIZE = 40


# spins (x86 pause, about 20 ns each here) before a waiting side yields its processor: waits
# on two processors last a few microseconds; on one they would last the rest of a time slice.
# After many more it naps: the nervous thread waits between two fused calls of a run (Python's
# few hundred microseconds) and, at the end of a run, until it is told to end
SPINS_BEFORE_YIELD = 2000
SPINS_BEFORE_NAP = 200000
NAP_US = 50


@kernel(inline="always")
def _wait_a_little(spins):
    """One round of a spin-wait that has run ``spins`` rounds: pause, yield once it is long, nap
    once it is very long."""
    if spins < SPINS_BEFORE_YIELD:
        cpu_pause()
    elif spins < SPINS_BEFORE_NAP:
        cpu_yield()
    else:
        cpu_nap(NAP_US)
    return spins + 1


@kernel(inline="always")
def _stamp(trace, k, column):
    """trace[k, column] = the time-stamp counter, where the trace (FusedLoop.trace, empty unless a
    bench asks for it) has a row for tick k."""
    if k < trace.shape[0]:
        trace[k, column] = cycle_count()


@kernel(inline="always")
def _may_start(S, done, end, k):
    """Wait until the other side has done tick k - 1; False if it ends before tick k. A side
    publishes its end before its last done tick, so seeing that tick means seeing the end too."""
    spins = 0
    while True:
        if load_acquire(S, end) < k:
            return False
        if load_acquire(S, done) >= k - 1:
            break
        spins = _wait_a_little(spins)
    return load_acquire(S, end) >= k


@kernel(inline="always")
def _copy_row(src, src_rows, dst, dst_rows, j):
    """Row of tick j of one delay line's ring into another's (rings of any capacity)."""
    rs = j % src.shape[0]
    rd = j % dst.shape[0]
    for c in range(src.shape[1]):
        dst[rd, c] = src[rs, c]
    dst_rows[rd] = src_rows[rs]


@kernel
def _copy_rows(src, src_rows, dst, dst_rows, j0, j1):
    for j in range(j0, j1 + 1):
        _copy_row(src, src_rows, dst, dst_rows, j)


@kernel(nogil=True)
def _nervous_ticks(k0, k_end, fn, spinal_P, heavy_l, heavy_r, L, IA, FA, S, plant_P, split, own, trace):
    """The planner's and the spinal cord's part of ticks k0 ... < k_end, on their own thread,
    with ``_body_ticks`` on another: tick k may run once the body has done tick k - 1, so that
    the planner has the sample of k - 1 (a one-tick ascending delay) and the cord that of k - 2
    (its shortest afferent delay is two ticks: FusedLoop checks). Their state is IA and FA (the
    stop reason IA[I_STOP], the last tick IA[I_LAST_TICK])."""
    (asc_ring, asc_rows, asc_delays, asc_init, a, eff_ring, eff_rows, _, _, _, sp_aff, sp_aff_rows, sp_desc,
     sp_desc_rows, sp_out, cmd, acc, _, _, alphas, targets, gains, C, _, _, _, _, _) = _unpack(L)
    IA[I_STOP] = STOP_END
    IA[I_ERR] = 0
    IA[I_LAST_TICK] = k0 - 1
    for k in range(k0, k_end):
        _stamp(trace, k, 0)
        if not _may_start(S, S_BODY_DONE, S_BODY_END, k):
            return
        _stamp(trace, k, 1)
        # the body's sample of tick k - 1 into the cord's afferent delay line (the cord reads
        # samples of k - 2 and older): copied here, where there is time to spare, so that the
        # body thread, the slower one, writes one ring a tick instead of two
        if k >= 1:
            _copy_row(asc_ring, asc_rows, sp_aff, sp_aff_rows, k - 1)
        stop = _planner_tick(k, fn, heavy_l, heavy_r, asc_ring, asc_rows, asc_delays, asc_init, a, cmd, acc, alphas,
                             targets, gains, C, IA, FA, sp_desc, sp_desc_rows)
        if stop == 0:
            stop = _spinal_tick(k, spinal_P, sp_out, eff_ring, eff_rows, C, IA)
        if stop != 0:
            IA[I_STOP] = stop
            store_release(S, S_NERVOUS_END, k - 1)
            return
        IA[I_LAST_TICK] = k
        store_release(S, S_NERVOUS_DONE, k)
        _stamp(trace, k, 2)
        if split > 0:
            # then the second half of the body's muscles of tick k, unless the body takes it
            # first (it does when this side is late, as on heavy ticks) or stops before
            spins = 0
            while True:
                if load_acquire(S, S_GO) >= k:
                    if compare_exchange(S, S_CLAIM, k - 1, k):
                        _stamp(trace, k, 3)
                        _muscles_part_own(plant_P, C[C_PLANT_DT], split, sp_out.shape[1], own)
                        S[S_DONE_AT] = cycle_count()
                        store_release(S, S_DONE, k)
                        _stamp(trace, k, 4)
                    break
                if load_acquire(S, S_BODY_DONE) >= k or load_acquire(S, S_BODY_END) < k:
                    break
                spins = _wait_a_little(spins)


@kernel(nogil=True)
def _body_ticks(k0, k_end, plant_P, L, S, split, phi_buf, trace):
    """The plant's part of ticks k0 ... < k_end (and the measures' debounce), with
    ``_nervous_ticks`` on another thread: tick k may run once that side has done tick k - 1 (the
    stimulation of k - 1, all that a one-tick efferent delay needs). Stop reason and last tick as
    _run_ticks."""
    (asc_ring, asc_rows, _, _, _, eff_ring, eff_rows, eff_delays, eff_init, eff_out, sp_aff, sp_aff_rows, _, _, _,
     _, _, sample, fall, _, _, _, C, I, F, sd, pts, samples) = _unpack(L)
    I[I_STOP] = STOP_END
    I[I_ERR] = 0
    I[I_LAST_TICK] = k0 - 1
    I[I_N_SAMPLES] = 0
    for k in range(k0, k_end):
        _stamp(trace, k, 5)
        if not _may_start(S, S_NERVOUS_DONE, S_NERVOUS_END, k):
            return
        _stamp(trace, k, 6)
        stop = _body_tick(k, plant_P, eff_ring, eff_rows, eff_delays, eff_init, eff_out, sp_aff, sp_aff_rows, asc_ring,
                          asc_rows, sample, fall, C, I, F, sd, pts, samples, False, S, split, phi_buf)
        if stop != 0:
            I[I_STOP] = stop
            store_release(S, S_BODY_END, I[I_LAST_TICK])
            store_release(S, S_BODY_DONE, I[I_LAST_TICK])
            return
        store_release(S, S_BODY_DONE, k)
        _stamp(trace, k, 7)


# the nervous thread's job board (FusedLoop.job): a job is posted by storing its ticks and then
# J_POSTED (release); the thread stores J_DONE = that number (release) when it is done. J_POSTED
# and J_DONE sit a cache line apart, like the counters in S.
J_POSTED, J_K0, J_K_END, J_QUIT, J_SPLIT, J_DONE = 0, 1, 2, 3, 4, 8
J_SIZE = 16


@kernel
def _post_job(job, k0, k_end, quit, split):
    """Post the next job (ticks k0 ... < k_end with the body's muscles from ``split`` on, or the
    end of the thread with ``quit``); its number."""
    job[J_K0] = k0
    job[J_K_END] = k_end
    job[J_QUIT] = quit
    job[J_SPLIT] = split
    n = load_acquire(job, J_POSTED) + 1
    store_release(job, J_POSTED, n)
    return n


@kernel(nogil=True)
def _await_job(job, n):
    """Wait until job ``n`` is done."""
    spins = 0
    while load_acquire(job, J_DONE) < n:
        spins = _wait_a_little(spins)


@kernel(nogil=True)
def _nervous_worker(job, fn, spinal_P, heavy_l, heavy_r, L, IA, FA, S, plant_P, own, trace):
    """The nervous thread of one run: _nervous_ticks for each job posted, until one says quit.
    One thread for all of a run's fused calls: starting and joining a thread for each cost about
    200 us a call, and a walk makes about four calls a second (it returns at every gait event)."""
    done = load_acquire(job, J_DONE)
    while True:
        spins = 0
        while load_acquire(job, J_POSTED) == done:
            spins = _wait_a_little(spins)
        n = load_acquire(job, J_POSTED)
        if job[J_QUIT] != 0:
            store_release(job, J_DONE, n)
            return
        _nervous_ticks(job[J_K0], job[J_K_END], fn, spinal_P, heavy_l, heavy_r, L, IA, FA, S, plant_P, job[J_SPLIT],
                       own, trace)
        store_release(job, J_DONE, n)
        done = n


class FusedLoop:
    """Binds ``_run_ticks`` to an InProcessRunner's objects for one run (build it after reset or a
    restore: the planner's reset makes new arrays). ``threads=2`` runs the planner's and the
    spinal cord's part of each tick on a second thread (``_nervous_ticks`` beside ``_body_ticks``):
    the same kernels on the same arrays in the same order per side, so the same bits."""

    def __init__(self, runner, threads: int = 1):
        self.runner = r = runner
        pl, sp, pt = r.planner, r.spinal, r.plant
        if pl._heavy_packs is None:
            raise ValueError("the fused loop needs the planner's fused network heavy tick")
        if threads not in (1, 2):
            raise ValueError(f"threads must be 1 or 2, got {threads!r}")
        if threads == 2 and (pl.ascending.min_delay < 1 or sp._desc.min_delay < 1 or sp._aff.min_delay < 2
                             or r.efferent.min_delay < 1):
            raise ValueError("threads=2 needs ascending, descending and efferent delays of at least one tick and "
                             f"spinal afferent delays of at least two (got {pl.ascending.min_delay}, "
                             f"{sp._desc.min_delay}, {r.efferent.min_delay} and {sp._aff.min_delay})")
        self.threads = threads
        self.asc, self.eff = pl.ascending, r.efferent
        self.C = np.zeros(C_SIZE)
        self.I = np.zeros(I_SIZE, dtype=np.int64)
        self.F = np.zeros(F_SIZE)
        # the planner's and spinal cord's state: the same arrays with one thread, its own (same
        # layout, so the other thread never writes its cache lines) with two
        self.IA = self.I if threads == 1 else np.zeros(I_SIZE, dtype=np.int64)
        self.FA = self.F if threads == 1 else np.zeros(F_SIZE)
        self.S = np.zeros(S_SIZE, dtype=np.int64)
        # two threads share the plant's muscles too: muscles 0 ... split - 1 on the body thread,
        # the rest on whichever thread takes them first (0: the body does all); the body's joint
        # buffer is the plant's own, so that the plant's arrays end a tick as with one thread
        nj = pt._kargs[5].shape[0]                                   # the joints _advance works on
        # (11 of 22 to begin with, then where _rebalance moved it, also in the runner's last run)
        self.split = (runner._muscle_split or pt.layout.n_muscles // 2) if threads == 2 else 0
        self._phi_buf_body = pt._kargs[21][11, :nj]
        # the nervous side integrates its muscles in memory of its own (plant._muscles_part_own),
        # not in the plant's arrays, where the two ranges meet inside cache lines that both threads
        # would write at every sub-step (docs/TIMING.md, "Two threads": 2-7 % a tick)
        self._own_nervous = np.zeros((8, max(pt.layout.n_muscles, nj)))
        self.trace = np.zeros((0, 8), dtype=np.int64)
        self.job = np.zeros(J_SIZE, dtype=np.int64)
        self._worker = None
        self._failed = []
        n_al = pl.period_ticks + 1
        self.alphas = np.zeros((n_al, 4))
        for d in range(1, n_al):
            self.alphas[d] = pl._alphas(d * pl.tick_s)
        self.targets = np.zeros((2, 3))
        self.gains = np.stack([pl._gains_early, pl._gains_late])
        C = self.C
        C[C_TICK_S], C[C_PLANT_DT] = pl.tick_s, pt.dt
        C[C_EARLY_FRACTION], C[C_TARGET_LAT], C[C_FREEZE] = pl.early_fraction, pl.target_lat, pl.freeze
        C[C_TEXTBOOK], C[C_ACC_LIMIT], C[C_PROP_LIMIT] = pl.textbook_flag, pl.acc_limit, pl.prop_limit
        C[C_PERIOD], C[C_CI] = pl.period_ticks, pl._ci
        C[C_HIP_REF_AT], C[C_PHASE_AT] = pl._hip_ref_sl.start, pl._phase_sl.start
        C[C_FORM], C[C_MEAS_EVERY] = sp._form_code, r.measures._every
        self._fn = pl._fn
        self.points = np.array([pt._point_adr["hip_l"], pt._point_adr["hip_r"], pt._point_adr["trunk_ref"],
                                pt.SA[SA_TRUNK_VEL]], dtype=np.int64)
        self.samples = np.zeros((SAMPLE_ROWS, 12))
        self._packs = (pt._pack.P, sp._pack.P, pl._heavy_packs[0].P, pl._heavy_packs[1].P)
        self._pack = Pack((self.asc.ring, self.asc.tick_of_row, self.asc.delays, self.asc.initial, pl._a_buf,
                           self.eff.ring, self.eff.tick_of_row, self.eff.delays, self.eff.initial, r._eff_buf,
                           sp._aff.ring, sp._aff.tick_of_row, sp._desc.ring, sp._desc.tick_of_row,
                           sp._out, pl.command, pl._acc, pt.sample, pt._fall,
                           self.alphas, self.targets, self.gains, self.C, self.I, self.F,
                           pt._sd, self.points, self.samples), _LOOP_SPEC)

    def usable(self) -> bool:
        """Whether the next tick may run here: no command pending and no transition running."""
        pl = self.runner.planner
        return pl._pending_control is None and pl._ramp is None

    def run(self, k0: int, k_end: int, *, stop_on_fall: bool) -> int:
        """Run ticks from ``k0`` (before ``k_end``); returns the stop reason (STOP_*). The objects'
        Python state is written back; with STOP_MEASURES and STOP_FALL the last tick's gait-measure
        update is still to be done (InProcessRunner.run does it); ``fell_at``/``fall_time_s``: the
        last tick done with the plant fallen and the plant's time then (-1 and nan if none)."""
        r = self.runner
        pl, sp, pt, meas = r.planner, r.spinal, r.plant, r.measures
        fsm, cp = pl.fsm, pl.control
        C, I, F, IA, FA = self.C, self.I, self.F, self.IA, self.FA
        C[C_T_SW], C[C_PROPULSION], C[C_HIP_REF] = cp.swing_duration_s, cp.propulsion_m_s2, cp.stance_hip_reference_rad
        C[C_STOP_ON_FALL] = float(stop_on_fall)
        self.targets[:] = pl._targets()
        IA[I_FSM_STATE], IA[I_FSM_TRANSITIONS] = fsm.state, fsm.transitions
        IA[I_LAST_HEAVY] = -1 if pl._last_heavy_tick is None else pl._last_heavy_tick
        IA[I_LAMBDA_FIRST], I[I_PLANT_TICK] = int(pl._lambda_first), pt.tick_index
        I[I_MEAS_TICK] = meas._tick
        I[I_MEAS_PREV_L], I[I_MEAS_PREV_R] = int(meas._prev_contact[0]), int(meas._prev_contact[1])
        I[I_MEAS_PREV_DOUBLE], I[I_MEAS_X0_UNSET] = int(meas._prev_double), int(meas.x0 is None)
        I[I_FELL_AT] = -1
        FA[F_FSM_ENTERED], FA[F_FSM_SWING_STARTED] = fsm.entered_s, fsm.swing_started_s
        F[F_LAST_ON_L], F[F_LAST_ON_R] = meas._last_raw_on
        if self.threads == 1:
            _run_ticks(k0, k_end, self._fn, *self._packs, self._pack.P)
        else:
            self._run_two_threads(k0, k_end)
        last = int(I[I_LAST_TICK])
        # ---- write the Python-side state back
        fsm.state, fsm.transitions = int(IA[I_FSM_STATE]), int(IA[I_FSM_TRANSITIONS])
        fsm.entered_s, fsm.swing_started_s = float(FA[F_FSM_ENTERED]), float(FA[F_FSM_SWING_STARTED])
        if IA[I_LAST_HEAVY] >= 0:
            pl._last_heavy_tick = int(IA[I_LAST_HEAVY])
        pl._lambda_first = bool(IA[I_LAMBDA_FIRST])
        pt.tick_index = int(I[I_PLANT_TICK])
        pt.time = pt.tick_index * pt.dt
        meas._tick = int(I[I_MEAS_TICK])
        meas._last_raw_on[0], meas._last_raw_on[1] = float(F[F_LAST_ON_L]), float(F[F_LAST_ON_R])
        stop = int(I[I_STOP])
        if I[I_N_SAMPLES]:
            meas.quiet_samples(self.samples[:int(I[I_N_SAMPLES])])
        quiet_last = last - 1 if stop in (STOP_MEASURES, STOP_FALL) else last
        if quiet_last >= k0:
            meas.t = quiet_last * r.tick_s
        # the delay lines' newest tick; the spinal cord's next step
        pushed_desc = last if stop != STOP_SPINAL else last + 1   # the failing tick pushed its command
        if pushed_desc >= k0:
            sp._desc.newest = pushed_desc
        if last >= k0:
            self.asc.newest = sp._aff.newest = self.eff.newest = last
        stepped = last + (1 if stop == STOP_SPINAL else 0)
        if stepped >= k0:
            sp._next_tick = stepped + 1
            sp.last_tick = stepped
        self.stopped_at = last
        self.fell_at = int(I[I_FELL_AT])
        self.fall_time_s = float(F[F_FALL_TIME])
        return stop

    def _run_two_threads(self, k0: int, k_end: int):
        """_nervous_ticks on the run's nervous thread (started at the first call, ended by
        close()), _body_ticks on this one; then I holds the stop reason and last tick as _run_ticks
        would leave them. An error of the planner's or the cord's at tick k wins (as in one
        thread, where it comes first in the tick); the plant may then have done tick k as well (it
        needed only the stimulation of k - 1): the run ends with the error either way."""
        S, I, IA = self.S, self.I, self.IA
        S[S_NERVOUS_DONE] = S[S_BODY_DONE] = S[S_GO] = S[S_CLAIM] = S[S_DONE] = k0 - 1
        S[S_NERVOUS_END] = S[S_BODY_END] = k_end - 1
        if self._worker is None or not self._worker.is_alive():
            self._start_worker()
        n = _post_job(self.job, k0, k_end, 0, self.split)
        try:
            _body_ticks(k0, k_end, self._packs[0], self._pack.P, S, self.split, self._phi_buf_body, self.trace)
        except BaseException:
            S[S_BODY_END] = k0 - 2     # (KeyboardInterrupt at the call's boundary) release the other side
            raise
        finally:
            # the other side ends at the body's last tick (or at once if the body failed before its first)
            _await_job(self.job, n)
        # the samples the nervous side had no tick left to copy into the cord's delay line
        # (it copies tick k - 1 at its tick k, and ends at most one tick behind the body)
        body_last = int(I[I_LAST_TICK])
        asc, aff = self.asc, self.runner.spinal._aff
        _copy_rows(asc.ring, asc.tick_of_row, aff.ring, aff.tick_of_row, max(k0, body_last - 2), body_last)
        self._rebalance()
        if self._failed:
            raise self._failed.pop()
        if IA[I_STOP] != STOP_END:
            I[I_STOP], I[I_ERR], I[I_LAST_TICK] = IA[I_STOP], IA[I_ERR], IA[I_LAST_TICK]

    def _rebalance(self):
        """Move the split of the muscles one muscle toward the side that finished its part first.
        The two vCPUs of this VM do not always run at one speed (docs/TIMING.md, "Two threads"):
        in some phases the nervous side needs 5 us for the 11 muscles the body does in 2.5. Who
        integrates which muscle changes no bit."""
        I = self.I
        n = int(I[I_BALANCE_N])
        if n >= REBALANCE_TICKS:
            late = I[I_BALANCE_SUM] / n                         # the nervous half's lag [TSC counts]
            per_muscle = I[I_OWN_SUM] / n / max(self.split, 1)   # the body's time per muscle
            nm = self.runner.plant.layout.n_muscles
            if late > 0.5 * per_muscle and self.split < nm - 2:
                self.split += 1
            elif late < -0.5 * per_muscle and self.split > 2:
                self.split -= 1
            I[I_BALANCE_SUM] = I[I_BALANCE_N] = I[I_OWN_SUM] = 0
            self.runner._muscle_split = self.split

    def _start_worker(self):
        plant_P, spinal_P, heavy_l, heavy_r = self._packs
        job, S = self.job, self.S

        def nervous_thread():
            while True:
                try:
                    _nervous_worker(job, self._fn, spinal_P, heavy_l, heavy_r, self._pack.P, self.IA, self.FA, S,
                                    plant_P, self._own_nervous, self.trace)
                    return
                except BaseException as exc:   # an exception, not a stop code: release the body,
                    self._failed.append(exc)   # end the job, re-raise in _run_two_threads, wait on
                    S[S_NERVOUS_END] = job[J_K0] - 2
                    job[J_DONE] = job[J_POSTED]
        self._worker = threading.Thread(target=nervous_thread, name="flexgait-nervous-system", daemon=True)
        self._worker.start()

    def close(self):
        """End the nervous thread, if one runs (InProcessRunner.run calls it when the run ends)."""
        if self._worker is not None and self._worker.is_alive():
            _await_job(self.job, _post_job(self.job, 0, 0, 1, 0))
            self._worker.join()
        self._worker = None

    def raise_error(self, stop: int, tick: int):
        """Raise what the Python loop raises at ``tick`` for the stop reason ``stop`` (an error)."""
        r = self.runner
        if stop == STOP_SPINAL:
            r.spinal._fail(int(self.I[I_ERR]), tick)
        if stop == STOP_HEAVY:
            r.planner._heavy_tick_failed(int(self.I[I_ERR]), r.planner._a_buf)
        # STOP_DELAY: a delay line's own read says which sample is missing
        self.asc.read(tick)
        self.eff.read(tick)
        raise RuntimeError(f"fused loop: stopped at tick {tick} for reason {stop}")
