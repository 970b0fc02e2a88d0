"""The fused loop (fused_loop.py) runs the in-process ticks in one compiled call; it must give the
Python loop's bits: every signal, the gait measures and the run's bookkeeping."""
from __future__ import annotations

import hashlib
import math

import numpy as np
import pytest

from flexgait_bringup import state_snapshot
from flexgait_bringup.fused_loop import FusedLoop
from flexgait_bringup.inprocess import InProcessRunner, RunnerSnapshot, usable_cpus
from flexgait_bringup.parameter_set import ParameterSet
from flexgait_common.delays import Pathways
from flexgait_sim.plant import B_LAG, B_N, B_OWN
from flexgait_supraspinal.gait_commands import ScheduledCommand


TICK_S = Pathways.load().tick_s
# two threads pipeline the nervous side a tick behind the plant: they need an efferent tick, which
# the shipped table (as the original) does not have, and two ticks on the cord's afferents; the
# two-thread comparisons run both loops on such a table
PIPELINED = {"efferent": TICK_S, **{f"afferent.{k}": 2 * TICK_S for k in ("spindle", "joint", "trunk")}}


def _walk(fused: bool, ps, duration_s, schedule=(), stop_on_fall=True, threads=1, runner=None, pathways=None):
    r = runner or InProcessRunner(ps, fused_loop=fused, threads=threads, pathways=pathways)
    res = r.run(duration_s, list(schedule), stop_on_fall=stop_on_fall)
    h = hashlib.sha256()
    for a in (r.plant.data.qpos, r.plant.data.qvel, r.plant.sample, r.planner.command, r.spinal._out,
              r.planner._acc, r.planner._lambda_prev):
        h.update(np.ascontiguousarray(a).tobytes())
    m = res.measures
    fsm = r.planner.fsm
    s = res.summary()
    s.pop("wall_s"), s.pop("realtime_factor")
    return {"state": h.hexdigest(), "summary": s, "tick": r.tick, "applied": res.applied, "fell": res.fell,
            "fall_time_s": res.fall_time_s, "plant_time": r.plant.time, "plant_tick": r.plant.tick_index,
            "fsm": (fsm.state, fsm.entered_s, fsm.swing_started_s, fsm.transitions),
            "measures": (list(m._sl), list(m._v), m._xy, m.events, [vars(x) for x in m.steps], m.ss_dist,
                         m.recontacts, m._tick, m.t, m.x, m.x0, m._last_raw_on, m._prev_contact),
            "next": (r.spinal._next_tick, r.planner._last_heavy_tick, r.planner.ascending.newest,
                     r.efferent.newest, r.spinal._aff.newest, r.spinal._desc.newest)}


def test_a_walk_with_a_gait_switch_is_the_same_in_both_loops():
    # 12 s: the measures' 10 s window fills, and the switch at 5 s runs its 2 s transition (in
    # Python) between fused stretches
    ps, to = ParameterSet.load("self_selected"), ParameterSet.load("original_row_91")
    sched = [ScheduledCommand.explicit(5.0, to.control, "to row 91")]
    a, b = _walk(False, ps, 12.0, sched), _walk(True, ps, 12.0, sched)
    assert not a["fell"] and a["applied"] == [(round(5.0 / TICK_S), "to row 91")]
    assert repr(a) == repr(b)      # repr: nan (the first step's step time) equals nan there


def test_the_exact_delay_table_walks_the_same_in_both_loops():
    # no descending and no efferent delay (Pathways.exact): the cord reads the planner's command of
    # its own tick and the plant the cord's stimulation of its own tick, in both loops
    pw = Pathways.exact()
    ps = ParameterSet.load("self_selected")
    a, b = _walk(False, ps, 3.0, pathways=pw), _walk(True, ps, 3.0, pathways=pw)
    assert not a["fell"] and repr(a) == repr(b)
    assert a["state"] != _walk(True, ps, 3.0)["state"]       # and it is another walk than the graph table's


@pytest.mark.parametrize("stop_on_fall", [True, False])
def test_a_fall_is_the_same_in_both_loops(stop_on_fall):
    # the self-selected set without its propulsion acceleration stalls and falls within a few
    # seconds (measured: 3.7 s)
    ps = ParameterSet.load("self_selected")
    ps.control = ps.control.replace(propulsion_m_s2=0.0)
    a, b = _walk(False, ps, 6.0, stop_on_fall=stop_on_fall), _walk(True, ps, 6.0, stop_on_fall=stop_on_fall)
    assert a["fell"] and math.isfinite(a["fall_time_s"])
    n = round(6.0 / TICK_S)
    assert (a["tick"] < n) if stop_on_fall else (a["tick"] == n)
    assert repr(a) == repr(b)


# ---- two threads (threads=2): the planner and the cord on one, the plant on the other; each side
# runs the same kernels on the same arrays in the same order as one thread, so the same bits

two_cpus = pytest.mark.skipif(usable_cpus() < 2, reason="threads=2 needs two processors")


@two_cpus
def test_two_threads_give_the_bits_of_one_in_a_walk_with_a_gait_switch():
    ps, to = ParameterSet.load("self_selected"), ParameterSet.load("original_row_91")
    sched = [ScheduledCommand.explicit(5.0, to.control, "to row 91")]
    pw = Pathways.load(overrides=PIPELINED)
    a, b = _walk(True, ps, 12.0, sched, pathways=pw), _walk(True, ps, 12.0, sched, threads=2, pathways=pw)
    assert not a["fell"] and a["applied"] == [(round(5.0 / TICK_S), "to row 91")]
    assert repr(a) == repr(b)


@two_cpus
@pytest.mark.parametrize("stop_on_fall", [True, False])
def test_two_threads_give_the_bits_of_one_in_a_fall(stop_on_fall):
    ps = ParameterSet.load("self_selected")
    ps.control = ps.control.replace(propulsion_m_s2=0.0)
    pw = Pathways.load(overrides=PIPELINED)
    a = _walk(True, ps, 6.0, stop_on_fall=stop_on_fall, pathways=pw)
    b = _walk(True, ps, 6.0, stop_on_fall=stop_on_fall, threads=2, pathways=pw)
    assert a["fell"] and repr(a) == repr(b)


def _poisoned_start(threads: int) -> tuple[InProcessRunner, RunnerSnapshot]:
    """A runner and a snapshot at 1 s whose planner's ascending delay line holds NaN rows: the
    next heavy tick's inputs are not finite, which the planner must report as an error."""
    r = InProcessRunner(ParameterSet.load("self_selected"), threads=threads, pathways=Pathways.load(overrides=PIPELINED))
    snap = r.snapshots_at([1.0])[1.0]
    state_snapshot.restore(snap.record)
    r.planner.ascending.ring[:] = np.nan
    return r, RunnerSnapshot(snap.tick, state_snapshot.capture(r))


@two_cpus
def test_two_threads_end_an_error_of_the_planners_like_one_thread():
    # with two threads the plant may have done the failing tick too (it needs only the
    # stimulation of the tick before); the run must end with the same error either way
    errors = []
    for threads in (1, 2):
        r, start = _poisoned_start(threads)
        with pytest.raises(Exception) as exc:
            r.run(2.0, resume=start, stop_on_fall=False)
        errors.append((type(exc.value), str(exc.value)))
    assert errors[0] == errors[1]
    assert "finite" in errors[0][1]


@two_cpus
def test_a_runs_nervous_thread_serves_all_its_fused_calls_and_ends_with_the_run():
    # one thread for the run's fused calls (a walk returns to Python at every gait event), not
    # one per call; none may outlive the run, whether it ends normally or with an error
    import threading

    import flexgait_bringup.fused_loop as fl

    started, calls = [], []
    start, run2 = fl.FusedLoop._start_worker, fl.FusedLoop._run_two_threads

    def counting_start(self):
        started.append(1)
        start(self)

    def counting_run(self, k0, k_end):
        calls.append(k0)
        run2(self, k0, k_end)

    def nervous_threads():
        return [t for t in threading.enumerate() if t.name == "flexgait-nervous-system"]

    fl.FusedLoop._start_worker, fl.FusedLoop._run_two_threads = counting_start, counting_run
    try:
        InProcessRunner(ParameterSet.load("self_selected"), threads=2, pathways=Pathways.load(overrides=PIPELINED)).run(3.0)
        assert len(calls) > 5 and len(started) == 1      # about four calls a second of walking
        assert not nervous_threads()
        r, snap = _poisoned_start(2)
        with pytest.raises(Exception, match="finite"):
            r.run(2.0, resume=snap, stop_on_fall=False)
        assert not nervous_threads()
    finally:
        fl.FusedLoop._start_worker, fl.FusedLoop._run_two_threads = start, run2


@two_cpus
@pytest.mark.parametrize("split", [2, 20])
def test_two_threads_give_the_bits_of_one_whatever_the_muscle_split(split):
    # the split moves at run time (FusedLoop._rebalance); who integrates which muscle must not
    # change a bit, with the body doing almost none of them or almost all
    ps = ParameterSet.load("self_selected")
    pw = Pathways.load(overrides=PIPELINED)
    a = _walk(True, ps, 4.0, pathways=pw)
    r = InProcessRunner(ps, threads=2, pathways=pw)
    r.muscle_split = split
    import flexgait_bringup.fused_loop as fl
    keep = fl.REBALANCE_TICKS
    fl.REBALANCE_TICKS = 10 ** 9          # hold the split where it was put
    try:
        b = _walk(True, ps, 4.0, threads=2, runner=r)
    finally:
        fl.REBALANCE_TICKS = keep
    assert r.muscle_split == split
    assert repr(a) == repr(b)


def test_the_muscle_split_moves_one_muscle_toward_the_side_that_was_done_first():
    import flexgait_bringup.fused_loop as fl

    r = InProcessRunner(ParameterSet.load("self_selected"), threads=2, pathways=Pathways.load(overrides=PIPELINED))
    r.reset()
    f = fl.FusedLoop(r, threads=2)
    n = r.plant.layout.n_muscles
    assert f.split == n // 2

    def after(lag_per_muscle, ticks=fl.REBALANCE_TICKS):
        # the body's half: 1000 counts a muscle; the nervous half done lag_per_muscle muscles later
        balance = f.I[fl.I_BALANCE:]          # the plant's shared-tick balance (plant.B_*)
        balance[B_N] = ticks
        balance[B_OWN] = ticks * 1000 * f.split
        balance[B_LAG] = int(ticks * 1000 * lag_per_muscle)
        f._rebalance()
        return f.split

    assert after(2.0) == n // 2 + 1                 # the nervous half late: the body takes one more
    assert after(-2.0) == n // 2                    # the nervous half early: it gets one back
    assert after(0.3) == n // 2                     # within half a muscle: stays
    assert after(5.0, ticks=fl.REBALANCE_TICKS - 1) == n // 2     # too few ticks to judge
    for _ in range(3 * n):
        after(-3.0)
    assert f.split == 2                             # never below 2 muscles for the body ...
    for _ in range(3 * n):
        after(3.0)
    assert f.split == n - 2                         # ... nor above all but 2
    assert r.muscle_split == n - 2                 # and the runner's next run starts there


@two_cpus
def test_two_threads_are_refused_without_the_delays_that_allow_them():
    # the shipped table (one-tick spindle afferents) does not allow them: the runner says so
    with pytest.raises(ValueError, match="threads=2 needs .* spinal afferent delays of at least two"):
        InProcessRunner(ParameterSet.load("self_selected"), threads=2)
    r = InProcessRunner(ParameterSet.load("self_selected"), threads=2, pathways=Pathways.load(overrides=PIPELINED))
    r.reset()
    r.efferent.min_delay = 0      # as a pathway table with a zero efferent delay would build it
    with pytest.raises(ValueError, match="threads=2 needs"):
        FusedLoop(r, threads=2)
    with pytest.raises(ValueError, match="threads must be 1 or 2"):
        InProcessRunner(ParameterSet.load("self_selected"), threads=3)
