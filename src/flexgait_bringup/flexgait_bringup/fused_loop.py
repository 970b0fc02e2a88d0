"""The in-process loop's ticks in one compiled call: the same kernels, in the same order, as
InProcessRunner's Python loop, without Python between them.

A tick of the Python loop (inprocess.py) is about ten calls from Python into compiled kernels
with Python glue around each, about 40 % of the loop (bench/inprocess_speed.py). Here
``_run_ticks`` runs consecutive ticks on the ticks each owner exports in compiled form, on the
very arrays the Python objects hold: the planner's ``planner_tick``, the cord's ``spinal_step``, the
plant's ``plant_tick`` and the gait measures' ``quiet_tick``, joined by the delay lines' pushes and
reads. Before a call each owner loads its Python-side state into its tick's arrays, after it
stores it back (``load_tick_state``, ``store_tick_state``); ``test_fused_loop.py`` compares every
signal of a walk with a gait switch, and the run summaries, with the Python loop's.

It returns to Python (which then finishes that tick as the Python loop would) at every tick the
gait measures must look at the body (quiet_tick says no), at a fall when the run stops on falls,
and on an error; ticks with a gait transition or a pending command run in Python.

Two threads (``InProcessRunner(threads=2)``): the nervous side (planner, descending push, cord,
efferent push: ``_nervous_ticks``) and the body side (efferent read, plant, afferent pushes,
measures: ``_body_ticks``) each on its own thread. The delays allow it: the planner reads the
sample of tick k - 1, the cord that of k - 2 or older and the plant the stimulation of k - 1, so
tick k of either side needs only tick k - 1 of the other. Each side publishes its last tick in a
counter (release store) and spins until the other's (acquire load) allows its next; all a side
wrote before publishing k is then visible to the other. The plant's tick is the longer part, so
the nervous side also takes half of its muscles: the body runs the tick in parts (``tick_head``,
``muscles_part`` over two ranges, ``tick_tail``), publishes that the muscles may start and claims
the second half with a compare-and-swap after its first; the nervous side tries the same claim.
The muscles are independent, so who integrates which changes no bit (``test_plant.py``). It pays
where the second thread has a core of its own, so the optimizer (whose workers fill the cores)
and recorded runs (the Python loop) do not use it. On an error of the nervous side at tick k the
plant may have done tick k as well; the run ends with the same error.
"""
from __future__ import annotations

import threading

import numpy as np

from flexgait_sim.atomics import (compare_exchange, cpu_nap, cpu_pause, cpu_yield, cycle_count, load_acquire,
                                   padded_zeros, store_release)
from flexgait_sim.compiled import kernel
from flexgait_sim.delays import copy_row, copy_rows, gather_delayed, push_row
from flexgait_sim.gait_measures import quiet_tick
from flexgait_sim.packed_args import Pack, f64_1d, f64_2d, i64_1d
from flexgait_sim.plant import SA_TRUNK_VEL, muscles_part, muscles_part_own, plant_tick, tick_head, tick_tail
from flexgait_spinal.cord import spinal_step
from flexgait_supraspinal.planner import planner_tick, tick_arrays

# why _run_ticks returned (I[I_STOP])
STOP_END, STOP_MEASURES, STOP_FALL, STOP_SPINAL, STOP_HEAVY, STOP_DELAY = range(6)
# the loop's int state I (the nervous side's IA with two threads), float state F and constants C
I_PLANT_TICK, I_STOP, I_ERR, I_LAST_TICK, I_FELL_AT, I_BALANCE_SUM, I_BALANCE_N, I_OWN_SUM = range(8)
I_SIZE = 8
F_FALL_TIME, F_SIZE = 0, 1
C_TICK_S, C_PLANT_DT, C_CI, C_FORM, C_STOP_ON_FALL = range(5)
C_SIZE = 5
SAMPLE_ROWS = 256     # quiet 10 ms samples held per call (2.56 s)

_F, _I = np.float64, np.int64
# the arrays of the loop's pack, in order (_unpack)
_LOOP_SPEC = ((_F, 2), (_I, 1),                            # ascending ring, tick_of_row
              (_F, 2), (_I, 1), (_I, 1), (_F, 1), (_F, 1),  # efferent ring tick_of_row delays initial, read
              (_F, 2), (_I, 1), (_F, 2), (_I, 1),          # the cord's afferent and descending ring, tick_of_row
              (_F, 1), (_F, 1), (_F, 1), (_I, 1),          # stimulation, command, plant sample, fall code
              (_F, 1), (_I, 1), (_F, 1),                   # C I F
              (_F, 1), (_I, 1), (_F, 2), (_I, 1), (_F, 1))  # sensordata, point addresses, quiet rows, MI MF


@kernel(inline="always")
def _unpack(L):
    return (f64_2d(L, 0), i64_1d(L, 1), f64_2d(L, 2), i64_1d(L, 3), i64_1d(L, 4), f64_1d(L, 5), f64_1d(L, 6),
            f64_2d(L, 7), i64_1d(L, 8), f64_2d(L, 9), i64_1d(L, 10), f64_1d(L, 11), f64_1d(L, 12), f64_1d(L, 13),
            i64_1d(L, 14), f64_1d(L, 15), i64_1d(L, 16), f64_1d(L, 17), f64_1d(L, 18), i64_1d(L, 19), f64_2d(L, 20),
            i64_1d(L, 21), f64_1d(L, 22))


@kernel(inline="always")
def _nervous_tick(k, fn, spinal_P, heavy_l, heavy_r, pa, form, sp_desc, sp_desc_rows, cmd, stim, eff_ring,
                  eff_rows, IA):
    """The planner's step at tick k, the descending push, the cord's step and the efferent push;
    0, or the STOP_* reason (IA[I_ERR] the heavy tick's or the cord's error)."""
    err = planner_tick(k, fn, heavy_l, heavy_r, pa)
    if err < 0:
        return STOP_DELAY
    if err > 0:
        IA[I_ERR] = err
        return STOP_HEAVY
    push_row(sp_desc, sp_desc_rows, k, cmd)
    err = spinal_step(spinal_P, k, form)
    if err != 0:
        IA[I_ERR] = err
        return STOP_SPINAL
    push_row(eff_ring, eff_rows, k, stim)
    return 0


@kernel(inline="always")
def _body_tick(k, plant_P, eff_ring, eff_rows, eff_delays, eff_init, eff_out, sp_aff, sp_aff_rows, asc_ring, asc_rows,
               sample, fall, C, I, F, sd, pts, rows, MI, MF, push_spinal, S, split, phi_buf):
    """The plant's tick k on the delayed stimulation, the afferent pushes (the cord's only with
    ``push_spinal``: on two threads the nervous side copies it) and the measures' quiet_tick; 0 to
    go on, or the STOP_* reason (I[I_LAST_TICK] = k once the sample is out). With ``split`` > 0
    the muscles 0 ... split - 1 here, the rest here too unless the nervous side claims them first."""
    t = k * C[C_TICK_S]
    if not gather_delayed(eff_ring, eff_rows, eff_delays, k, eff_init, eff_out):
        return STOP_DELAY
    I[I_PLANT_TICK] += 1
    dt = C[C_PLANT_DT]
    if split <= 0:
        plant_tick(plant_P, eff_out, I[I_PLANT_TICK] * dt, dt)
    else:
        tick_head(plant_P, eff_out, I[I_PLANT_TICK] * dt, dt)
        store_release(S, S_GO, k)
        mine_start = cycle_count()
        muscles_part(plant_P, dt, 0, split, phi_buf)
        if compare_exchange(S, S_CLAIM, k - 1, k):
            muscles_part(plant_P, dt, split, eff_out.shape[0], phi_buf)
        else:
            mine_done = cycle_count()
            spins = 0
            while load_acquire(S, S_DONE) < k:
                spins = _wait_a_little(spins)
            # how much later than this side's half the other was done (time-stamp counters), for _rebalance
            I[I_BALANCE_SUM] += S[S_DONE_AT] - mine_done
            I[I_OWN_SUM] += mine_done - mine_start
            I[I_BALANCE_N] += 1
        tick_tail(plant_P, dt)
    if push_spinal:
        push_row(sp_aff, sp_aff_rows, k, sample)
    push_row(asc_ring, asc_rows, k, sample)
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
def _run_ticks(k0, k_end, fn, plant_P, spinal_P, heavy_l, heavy_r, T, L):
    """Ticks k0, k0 + 1, ... < k_end of InProcessRunner.run's loop on one thread; the last tick
    done is I[I_LAST_TICK] and why it stopped I[I_STOP]."""
    (asc_ring, asc_rows, eff_ring, eff_rows, eff_delays, eff_init, eff_out, sp_aff, sp_aff_rows, sp_desc, sp_desc_rows,
     stim, cmd, sample, fall, C, I, F, sd, pts, rows, MI, MF) = _unpack(L)
    pa, form = tick_arrays(T), int(C[C_FORM])
    I[I_STOP], I[I_ERR], I[I_LAST_TICK] = STOP_END, 0, k0 - 1
    for k in range(k0, k_end):
        stop = _nervous_tick(k, fn, spinal_P, heavy_l, heavy_r, pa, form, sp_desc, sp_desc_rows, cmd, stim, eff_ring,
                             eff_rows, I)
        if stop == 0:
            # both afferent pushes here, the plant's tick whole (split 0: I and C stand in for the unused S and phi_buf)
            stop = _body_tick(k, plant_P, eff_ring, eff_rows, eff_delays, eff_init, eff_out, sp_aff, sp_aff_rows,
                              asc_ring, asc_rows, sample, fall, C, I, F, sd, pts, rows, MI, MF, True, I, 0, C)
        if stop != 0:
            I[I_STOP] = stop
            return


# the two threads' counters in S (a cache line apart, so one side's stores do not evict the line
# the other spins on): the last tick each side has done, and the last it will do
S_NERVOUS_DONE, S_NERVOUS_END, S_BODY_DONE, S_BODY_END = 0, 1, 8, 9
# the muscle split of the body's tick k: GO = k once its sample is out (the muscles may start),
# CLAIM = k once one side has taken the second half, DONE = k once the nervous side finished it
S_GO, S_CLAIM, S_DONE = 16, 24, 32
S_DONE_AT = 33        # the nervous side's time-stamp counter when it was done (written before DONE)
REBALANCE_TICKS = 50  # ticks of a fused call with both halves worked on, before the split may move
S_SIZE = 40
# spins (x86 pause, about 20 ns each) before a waiting side yields its processor (waits on two
# processors last microseconds, on one the rest of a time slice); after many more it naps (the
# nervous thread between two fused calls, a few hundred microseconds of Python, and after a run)
SPINS_BEFORE_YIELD, SPINS_BEFORE_NAP, NAP_US = 2000, 200000, 50


@kernel(inline="always")
def _wait_a_little(spins):
    """One round of a spin-wait that has run ``spins`` rounds: pause, yield once long, nap once very long."""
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
    """Wait until the other side has done tick k - 1; False if it ends before tick k (a side
    publishes its end before its last done tick, so seeing that tick means seeing the end too)."""
    spins = 0
    while True:
        if load_acquire(S, end) < k:
            return False
        if load_acquire(S, done) >= k - 1:
            break
        spins = _wait_a_little(spins)
    return load_acquire(S, end) >= k


@kernel(nogil=True)
def _nervous_ticks(k0, k_end, fn, spinal_P, heavy_l, heavy_r, T, L, IA, S, plant_P, split, own, trace):
    """The planner's and the cord's part of ticks k0 ... < k_end beside ``_body_ticks``: tick k
    once the body has done k - 1. Stop reason IA[I_STOP], last tick IA[I_LAST_TICK]."""
    (asc_ring, asc_rows, eff_ring, eff_rows, _, _, _, sp_aff, sp_aff_rows, sp_desc, sp_desc_rows, stim, cmd, _, _,
     C, _, _, _, _, _, _, _) = _unpack(L)
    pa, form = tick_arrays(T), int(C[C_FORM])
    IA[I_STOP], IA[I_ERR], IA[I_LAST_TICK] = STOP_END, 0, k0 - 1
    for k in range(k0, k_end):
        _stamp(trace, k, 0)
        if not _may_start(S, S_BODY_DONE, S_BODY_END, k):
            return
        _stamp(trace, k, 1)
        # the body's sample of k - 1 into the cord's afferent line (it reads k - 2 and older):
        # here, where there is time to spare, so the body, the slower side, writes one ring a tick
        if k >= 1:
            copy_row(asc_ring, asc_rows, sp_aff, sp_aff_rows, k - 1)
        stop = _nervous_tick(k, fn, spinal_P, heavy_l, heavy_r, pa, form, sp_desc, sp_desc_rows, cmd, stim, eff_ring,
                             eff_rows, IA)
        if stop != 0:
            IA[I_STOP] = stop
            store_release(S, S_NERVOUS_END, k - 1)
            return
        IA[I_LAST_TICK] = k
        store_release(S, S_NERVOUS_DONE, k)
        _stamp(trace, k, 2)
        spins = 0
        while split > 0:
            # then the second half of the body's muscles of tick k, unless the body takes it
            # first (it does when this side is late, as on heavy ticks) or stops before
            if load_acquire(S, S_GO) >= k:
                if compare_exchange(S, S_CLAIM, k - 1, k):
                    _stamp(trace, k, 3)
                    muscles_part_own(plant_P, C[C_PLANT_DT], split, eff_ring.shape[1], own)
                    S[S_DONE_AT] = cycle_count()
                    store_release(S, S_DONE, k)
                    _stamp(trace, k, 4)
                break
            if load_acquire(S, S_BODY_DONE) >= k or load_acquire(S, S_BODY_END) < k:
                break
            spins = _wait_a_little(spins)


@kernel(nogil=True)
def _body_ticks(k0, k_end, plant_P, L, S, split, phi_buf, trace):
    """The plant's part of ticks k0 ... < k_end beside ``_nervous_ticks``: tick k once that side
    has done k - 1 (the stimulation of k - 1 is all a one-tick efferent delay needs)."""
    (asc_ring, asc_rows, eff_ring, eff_rows, eff_delays, eff_init, eff_out, sp_aff, sp_aff_rows, _, _, _, _, sample,
     fall, C, I, F, sd, pts, rows, MI, MF) = _unpack(L)
    I[I_STOP], I[I_ERR], I[I_LAST_TICK] = STOP_END, 0, k0 - 1
    for k in range(k0, k_end):
        _stamp(trace, k, 5)
        if not _may_start(S, S_NERVOUS_DONE, S_NERVOUS_END, k):
            return
        _stamp(trace, k, 6)
        stop = _body_tick(k, plant_P, eff_ring, eff_rows, eff_delays, eff_init, eff_out, sp_aff, sp_aff_rows, asc_ring,
                          asc_rows, sample, fall, C, I, F, sd, pts, rows, MI, MF, False, S, split, phi_buf)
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
    job[J_K0], job[J_K_END], job[J_QUIT], job[J_SPLIT] = k0, k_end, quit, split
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
def _nervous_worker(job, fn, spinal_P, heavy_l, heavy_r, T, L, IA, S, plant_P, own, trace):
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
        _nervous_ticks(job[J_K0], job[J_K_END], fn, spinal_P, heavy_l, heavy_r, T, L, IA, S, plant_P, job[J_SPLIT],
                       own, trace)
        store_release(job, J_DONE, n)
        done = n


class FusedLoop:
    """Binds ``_run_ticks`` to an InProcessRunner's objects for one run (build it after reset or a
    restore: the planner's reset makes new arrays). ``threads=2`` runs the planner's and the
    cord's part of each tick on a second thread (``_nervous_ticks`` beside ``_body_ticks``)."""

    def __init__(self, runner, threads: int = 1):
        self.runner = r = runner
        pl, sp, pt = r.planner, r.spinal, r.plant
        if pl.tick_pack is None:
            raise ValueError("the fused loop needs the planner's fused network heavy tick")
        if threads not in (1, 2):
            raise ValueError(f"threads must be 1 or 2, got {threads!r}")
        self.asc, self.eff, self.aff, self.desc = pl.ascending, r.efferent, sp.afferent_line, sp.descending_line
        got = (self.asc.min_delay, self.desc.min_delay, self.eff.min_delay, self.aff.min_delay)
        if threads == 2 and (min(got[:3]) < 1 or got[3] < 2):
            raise ValueError("threads=2 needs ascending, descending and efferent delays of at least one tick and "
                             f"spinal afferent delays of at least two (got {got[0]}, {got[1]}, {got[2]} and {got[3]})")
        self.threads = threads
        self.C, self.F = np.zeros(C_SIZE), np.zeros(F_SIZE)
        # the nervous side's stop, error and last tick: in I with one thread, apart from the body's with two
        self.I = padded_zeros(I_SIZE, np.int64)
        self.IA = self.I if threads == 1 else padded_zeros(I_SIZE, np.int64)
        self.S = np.zeros(S_SIZE, dtype=np.int64)
        # two threads share the plant's muscles: 0 ... split - 1 on the body thread, the rest on
        # whichever thread takes them first (11 of 22 to begin with, then where _rebalance moved it,
        # also in the runner's last run); the body's joint buffer is the plant's own, the nervous
        # side works in memory of its own (muscles_part_own: where the two ranges meet inside cache
        # lines both threads would write at every sub-step, docs/TIMING.md "Two threads": 2-7 %)
        self.split = (r.muscle_split or pt.layout.n_muscles // 2) if threads == 2 else 0
        self._own_nervous = np.zeros((8, max(pt.layout.n_muscles, pt.joint_buffer.shape[0])))
        self.trace = np.zeros((0, 8), dtype=np.int64)
        self.job = np.zeros(J_SIZE, dtype=np.int64)
        self._worker, self._failed = None, []
        self.C[:C_STOP_ON_FALL] = pl.tick_s, pt.dt, pt.afferent_layout.contact.start, sp.form_code
        self.points = np.array([pt.point_address("hip_l"), pt.point_address("hip_r"), pt.point_address("trunk_ref"),
                                pt.SA[SA_TRUNK_VEL]], dtype=np.int64)
        self.samples = np.zeros((SAMPLE_ROWS, 12))
        self._args = (pl.function_table, pt.tick_pack, sp.step_pack, *pl.heavy_tick_packs, pl.tick_pack)
        a, e, s, d = self.asc, self.eff, self.aff, self.desc
        self._pack = Pack((a.ring, a.tick_of_row, e.ring, e.tick_of_row, e.delays, e.initial, np.empty(e.width),
                           s.ring, s.tick_of_row, d.ring, d.tick_of_row, sp.stimulation, pl.command, pt.sample,
                           pt.fall_code, self.C, self.I, self.F, pt.sensordata, self.points, self.samples,
                           *r.measures.tick_state), _LOOP_SPEC)

    def usable(self) -> bool:
        """Whether the next tick may run here: no command pending and no transition running."""
        return self.runner.planner.steady()

    def run(self, k0: int, k_end: int, *, stop_on_fall: bool) -> int:
        """Run ticks from ``k0`` (before ``k_end``); returns the stop reason (STOP_*). The objects'
        Python state is written back; with STOP_MEASURES and STOP_FALL the last tick's gait-measure
        update is still to be done (InProcessRunner.run does it); ``fell_at``/``fall_time_s``: the
        last tick done with the plant fallen and the plant's time then (-1 and nan if none)."""
        r, I = self.runner, self.I
        sp, pt = r.spinal, r.plant
        self.C[C_STOP_ON_FALL] = float(stop_on_fall)
        r.planner.load_tick_state()
        r.measures.load_tick_state()
        I[I_PLANT_TICK], I[I_FELL_AT] = pt.tick_index, -1
        if self.threads == 1:
            _run_ticks(k0, k_end, *self._args, self._pack.P)
        else:
            self._run_two_threads(k0, k_end)
        last, stop = int(I[I_LAST_TICK]), int(I[I_STOP])
        r.planner.store_tick_state()
        pt.tick_index = int(I[I_PLANT_TICK])
        pt.time = pt.tick_index * pt.dt
        quiet_last = last - 1 if stop in (STOP_MEASURES, STOP_FALL) else last
        r.measures.store_tick_state(self.samples, quiet_last * r.tick_s if quiet_last >= k0 else None)
        # the delay lines' newest tick and the cord's last step (a failing step pushed its command)
        stepped = last + 1 if stop == STOP_SPINAL else last
        if stepped >= k0:
            self.desc.newest = stepped
            sp.stepped_to(stepped)
        if last >= k0:
            self.asc.newest = self.aff.newest = self.eff.newest = last
        self.stopped_at, self.fell_at, self.fall_time_s = last, int(I[I_FELL_AT]), float(self.F[F_FALL_TIME])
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
            _body_ticks(k0, k_end, self._args[1], self._pack.P, S, self.split, self.runner.plant.joint_buffer,
                        self.trace)
        except BaseException:
            S[S_BODY_END] = k0 - 2     # (KeyboardInterrupt at the call's boundary) release the other side
            raise
        finally:
            # the other side ends at the body's last tick (or at once if the body failed before its first)
            _await_job(self.job, n)
        # the samples the nervous side had no tick left to copy into the cord's delay line
        # (it copies tick k - 1 at its tick k, and ends at most one tick behind the body)
        body_last = int(I[I_LAST_TICK])
        copy_rows(self.asc.ring, self.asc.tick_of_row, self.aff.ring, self.aff.tick_of_row, max(k0, body_last - 2),
                  body_last)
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
            self.runner.muscle_split = self.split

    def _start_worker(self):
        fn, plant_P, spinal_P, heavy_l, heavy_r, T = self._args
        job, S = self.job, self.S

        def nervous_thread():
            while True:
                try:
                    _nervous_worker(job, fn, spinal_P, heavy_l, heavy_r, T, self._pack.P, self.IA, S, plant_P,
                                    self._own_nervous, self.trace)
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
            r.spinal.raise_step_error(int(self.I[I_ERR]), tick)
        if stop == STOP_HEAVY:
            r.planner.raise_tick_error(int(self.I[I_ERR]))
        # STOP_DELAY: a delay line's own read says which sample is missing
        self.asc.read(tick)
        self.eff.read(tick)
        raise RuntimeError(f"fused loop: stopped at tick {tick} for reason {stop}")
