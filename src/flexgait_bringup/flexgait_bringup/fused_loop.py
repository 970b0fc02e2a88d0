"""The in-process loop's ticks in one compiled call, on one thread or two: runner_tick.py's tick
(the owners' compiled ticks joined by the delay lines; the Python loop's bits without the Python
between them) bound to a runner by FusedLoop. Each owner loads its Python-side state into its
tick's arrays before a call and stores it back after (``load_tick_state``, ``store_tick_state``).
A call returns to Python where the gait measures must look at the body, at a fall when the run
stops on falls, and on an error; ticks with a gait transition or a pending command run in Python.

Two threads (``InProcessRunner(threads=2)``; docs/TIMING.md, "Two threads"): the nervous side
(planner, cord: ``_nervous_ticks``) and the body side (plant, measures: ``_body_ticks``), pipelined
through the delays so that tick k of either side needs only tick k - 1 of the other. Each side
publishes its last tick in a counter (release store) and spins until the other's (acquire load)
allows its next; the nervous side also takes part of the plant's muscles (plant.tick_shared). On
an error of the nervous side at tick k the plant may have done tick k as well; the run ends so.
"""
from __future__ import annotations

import threading

import numpy as np

from flexgait_common.atomics import load_acquire, padded_zeros, spin_wait, stamp, store_release, wait_for_tick
from flexgait_common.compiled import kernel
from flexgait_common.delays import copy_row, copy_rows
from flexgait_common.packed_args import Pack, i64_1d
from flexgait_sim.plant import (B_LAG, B_N, B_OWN, M_SIZE, SA_TRUNK_VEL, claim_shared, muscles_part_own,
                                publish_shared)
from flexgait_supraspinal.planner import tick_arrays

from .runner_tick import (C_FORM, C_PLANT_DT, C_SIZE, C_STOP_ON_FALL, F_FALL_TIME, F_SIZE, I_BALANCE, I_ERR,
                          I_FELL_AT, I_LAST_TICK, I_PLANT_TICK, I_SIZE, I_STOP, L_I, LOOP_SPEC, SAMPLE_ROWS, STOP_END,
                          STOP_FALL, STOP_HEAVY, STOP_MEASURES, STOP_SPINAL, body_tick, loop_arrays, nervous_tick,
                          run_ticks)

# the two threads' counters in S (a cache line apart, so one side's stores do not evict the line
# the other spins on): the last tick each side has done, and the last it will do
S_NERVOUS_DONE, S_NERVOUS_END, S_BODY_DONE, S_BODY_END, S_SIZE = 0, 1, 8, 9, 16
REBALANCE_TICKS = 50  # ticks of a fused call with both halves worked on, before the split may move


@kernel(inline="always")
def _await_other_side(S, done, end, k, trace, column):
    """Wait until the other side has done tick k - 1 (its counters S[done], S[end]), stamped in
    ``trace`` columns ``column`` and ``column`` + 1; False if it stops before."""
    stamp(trace, k, column)
    if not wait_for_tick(S, done, end, k):
        return False
    stamp(trace, k, column + 1)
    return True


@kernel(nogil=True)
def _nervous_ticks(k0, k_end, fn, spinal_P, heavy_l, heavy_r, T, L, IA, S, M, plant_P, split, own, trace):
    """The planner's and the cord's part of ticks k0 ... < k_end beside ``_body_ticks``: tick k
    once the body has done k - 1. Stop reason IA[I_STOP], last tick IA[I_LAST_TICK]."""
    nerv, _ = loop_arrays(L)
    asc, asc_rows, aff, aff_rows, _, _, _, _, eff, _, C = nerv
    pa, form = tick_arrays(T), int(C[C_FORM])
    IA[I_STOP], IA[I_ERR], IA[I_LAST_TICK] = STOP_END, 0, k0 - 1
    for k in range(k0, k_end):
        if not _await_other_side(S, S_BODY_DONE, S_BODY_END, k, trace, 0):
            return
        # the body's sample of k - 1 into the cord's afferent line (it reads k - 2 and older):
        # here, where there is time to spare, so the body, the slower side, writes one ring a tick
        if k >= 1:
            copy_row(asc, asc_rows, aff, aff_rows, k - 1)
        stop = nervous_tick(k, fn, spinal_P, heavy_l, heavy_r, pa, form, nerv, IA)
        if stop != 0:
            IA[I_STOP] = stop
            store_release(S, S_NERVOUS_END, k - 1)
            return
        IA[I_LAST_TICK] = k
        store_release(S, S_NERVOUS_DONE, k)
        stamp(trace, k, 2)
        # then the second half of the body's muscles of tick k, unless the body takes it first
        # (it does when this side is late, as on heavy ticks) or stops before
        if split > 0 and claim_shared(M, k, S, S_BODY_DONE, S_BODY_END):
            stamp(trace, k, 3)
            muscles_part_own(plant_P, C[C_PLANT_DT], split, eff.shape[1], own)
            publish_shared(M, k)
            stamp(trace, k, 4)


@kernel(nogil=True)
def _body_ticks(k0, k_end, plant_P, L, S, M, split, phi_buf, trace):
    """The plant's part of ticks k0 ... < k_end beside ``_nervous_ticks``: tick k once that side
    has done k - 1 (the stimulation of k - 1 is all a one-tick efferent delay needs)."""
    _, body = loop_arrays(L)
    I = i64_1d(L, L_I)
    I[I_STOP], I[I_ERR], I[I_LAST_TICK] = STOP_END, 0, k0 - 1
    for k in range(k0, k_end):
        if not _await_other_side(S, S_NERVOUS_DONE, S_NERVOUS_END, k, trace, 5):
            return
        stop = body_tick(k, plant_P, body, False, M, split, phi_buf)
        if stop != 0:
            I[I_STOP] = stop
            store_release(S, S_BODY_END, I[I_LAST_TICK])
            store_release(S, S_BODY_DONE, I[I_LAST_TICK])
            return
        store_release(S, S_BODY_DONE, k)
        stamp(trace, k, 7)


# the nervous thread's job board (FusedLoop.job): a job is posted by storing its ticks, then J_POSTED
# (release); the thread stores J_DONE = that number (release) once done (apart, as in S)
J_POSTED, J_K0, J_K_END, J_QUIT, J_SPLIT, J_DONE, J_SIZE = 0, 1, 2, 3, 4, 8, 16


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
        spins = spin_wait(spins)


@kernel(nogil=True)
def _nervous_worker(job, fn, spinal_P, heavy_l, heavy_r, T, L, IA, S, M, plant_P, own, trace):
    """The nervous thread of one run: _nervous_ticks for each job posted, until one says quit (a
    thread a call would cost about 200 us, at about four calls a second: one per gait event)."""
    done = load_acquire(job, J_DONE)
    while True:
        spins = 0
        while load_acquire(job, J_POSTED) == done:
            spins = spin_wait(spins)
        n = load_acquire(job, J_POSTED)
        if job[J_QUIT] != 0:
            store_release(job, J_DONE, n)
            return
        _nervous_ticks(job[J_K0], job[J_K_END], fn, spinal_P, heavy_l, heavy_r, T, L, IA, S, M, plant_P,
                       job[J_SPLIT], own, trace)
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
        a, e, s, d = self.asc, self.eff, self.aff, self.desc = (pl.ascending, r.efferent, sp.afferent_line,
                                                                sp.descending_line)
        if threads == 2 and (min(a.min_delay, d.min_delay, e.min_delay) < 1 or s.min_delay < 2):
            raise ValueError("threads=2 needs ascending, descending and efferent delays of at least one tick and "
                             f"spinal afferent delays of at least two (got {a.min_delay}, {d.min_delay}, "
                             f"{e.min_delay} and {s.min_delay})")
        self.threads, i8 = threads, np.int64
        self.C, self.F, self.S, self.M = np.zeros(C_SIZE), np.zeros(F_SIZE), np.zeros(S_SIZE, i8), np.zeros(M_SIZE, i8)
        # the nervous side's stop, error and last tick: in I with one thread, apart from the body's with two
        self.I = padded_zeros(I_SIZE, i8)
        self.IA = self.I if threads == 1 else padded_zeros(I_SIZE, i8)
        # two threads share the plant's muscles from ``split`` on (11 of 22, then as _rebalance moves
        # it); the nervous side works in memory of its own, or both would write the cache lines
        # where the two ranges meet at every sub-step (docs/TIMING.md, "Two threads": 2-7 %)
        self.split = (r.muscle_split or pt.layout.n_muscles // 2) if threads == 2 else 0
        self._own_nervous = np.zeros((8, max(pt.layout.n_muscles, pt.joint_buffer.shape[0])))
        self.trace, self.job = np.zeros((0, 8), i8), np.zeros(J_SIZE, i8)
        self._worker, self._failed = None, []
        self.C[:C_STOP_ON_FALL] = pl.tick_s, pt.dt, pt.afferent_layout.contact.start, sp.form_code
        self.points = np.array([pt.point_address("hip_l"), pt.point_address("hip_r"), pt.point_address("trunk_ref"),
                                pt.SA[SA_TRUNK_VEL]], dtype=i8)
        self.samples = np.zeros((SAMPLE_ROWS, 12))
        self._args = (pl.function_table, pt.tick_pack, sp.step_pack, *pl.heavy_tick_packs, pl.tick_pack)
        self._pack = Pack((a.ring, a.tick_of_row, e.ring, e.tick_of_row, e.delays, e.initial, np.empty(e.width),
                           s.ring, s.tick_of_row, d.ring, d.tick_of_row, sp.stimulation, pl.command, pt.sample,
                           pt.fall_code, self.C, self.I, self.F, pt.sensordata, self.points, self.samples,
                           *r.measures.tick_state), LOOP_SPEC)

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
            run_ticks(k0, k_end, *self._args, self._pack.P)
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
        """_nervous_ticks on the run's nervous thread (started at the first call, ended by close()),
        _body_ticks on this one; then I holds the stop reason and last tick as _run_ticks would. An
        error of the planner's or the cord's at tick k wins (as in one thread, where it comes first)."""
        S, M, I, IA = self.S, self.M, self.I, self.IA
        S[S_NERVOUS_DONE] = S[S_BODY_DONE] = k0 - 1
        M[:] = k0 - 1                  # the muscle board (plant.M_*): no tick shared yet
        S[S_NERVOUS_END] = S[S_BODY_END] = k_end - 1
        if self._worker is None or not self._worker.is_alive():
            self._start_worker()
        n = _post_job(self.job, k0, k_end, 0, self.split)
        try:
            _body_ticks(k0, k_end, self._args[1], self._pack.P, S, M, self.split, self.runner.plant.joint_buffer,
                        self.trace)
        except BaseException:
            S[S_BODY_END] = k0 - 2     # (KeyboardInterrupt at the call's boundary) release the other side
            raise
        finally:
            # the other side ends at the body's last tick (or at once if the body failed before its first)
            _await_job(self.job, n)
        # the samples the nervous side had no tick left to copy into the cord's delay line
        # (it copies tick k - 1 at its tick k, and ends at most one tick behind the body)
        last = int(I[I_LAST_TICK])
        copy_rows(self.asc.ring, self.asc.tick_of_row, self.aff.ring, self.aff.tick_of_row, max(k0, last - 2), last)
        self._rebalance()
        if self._failed:
            raise self._failed.pop()
        if IA[I_STOP] != STOP_END:
            I[I_STOP], I[I_ERR], I[I_LAST_TICK] = IA[I_STOP], IA[I_ERR], IA[I_LAST_TICK]

    def _rebalance(self):
        """Move the split one muscle toward the side that finished its part first: the two vCPUs of
        this VM do not always run at one speed (docs/TIMING.md, "Two threads")."""
        B = self.I[I_BALANCE:]
        n = int(B[B_N])
        if n >= REBALANCE_TICKS:
            late = B[B_LAG] / n                               # the nervous half's lag [TSC counts]
            per_muscle = B[B_OWN] / n / max(self.split, 1)    # the body's time per muscle
            nm = self.runner.plant.layout.n_muscles
            if late > 0.5 * per_muscle and self.split < nm - 2:
                self.split += 1
            elif late < -0.5 * per_muscle and self.split > 2:
                self.split -= 1
            B[:] = 0
            self.runner.muscle_split = self.split

    def _start_worker(self):
        fn, plant_P, spinal_P, heavy_l, heavy_r, T = self._args
        job, S = self.job, self.S

        def nervous_thread():
            while True:
                try:
                    _nervous_worker(job, fn, spinal_P, heavy_l, heavy_r, T, self._pack.P, self.IA, S, self.M,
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
            r.spinal.raise_step_error(int(self.I[I_ERR]), tick)
        if stop == STOP_HEAVY:
            r.planner.raise_tick_error(int(self.I[I_ERR]))
        self.asc.read(tick)    # STOP_DELAY: a delay line's own read says which sample is missing
        self.eff.read(tick)
        raise RuntimeError(f"fused loop: stopped at tick {tick} for reason {stop}")
