"""Resuming the in-process runner from a snapshot (state_snapshot): the switch-in evaluations walk
the same start gait up to each switch time for every candidate, so they resume from snapshots
taken once; that is only allowed if a resumed run is the uninterrupted run, bit for bit."""
from __future__ import annotations

import hashlib

import numpy as np
import pytest

from flexgait_bringup.inprocess import InProcessRunner
from flexgait_bringup.parameter_set import ParameterSet
from flexgait_supraspinal.gait_commands import ScheduledCommand


def _other_control(ps: ParameterSet):
    # a different swing duration: a switch that visibly changes the gait from the switch on
    return ps.control.replace(swing_duration_s=ps.control.swing_duration_s * 1.03)


class _Trace:
    """Hash of every afferent sample after ``from_tick`` (the whole state the nervous system sees)."""

    def __init__(self, from_tick: int):
        self.from_tick, self.h, self.n = from_tick, hashlib.sha256(), 0

    def __call__(self, runner, sample):
        if runner.plant.tick_index - 1 >= self.from_tick:
            self.h.update(np.ascontiguousarray(sample).tobytes())
            self.n += 1


def test_a_run_resumed_from_a_snapshot_equals_the_uninterrupted_run():
    ps = ParameterSet.load("self_selected")
    t_switch, t_end = 1.5, 3.0
    whole = InProcessRunner(ps)
    tick = whole.tick_s
    k_switch = int(round(t_switch / tick))
    cmd = [ScheduledCommand.explicit(t_switch, _other_control(ps), "other")]

    ref = _Trace(k_switch)
    r_ref = whole.run(t_end, cmd, on_tick=ref)

    r = InProcessRunner(ps)
    r.run(t_switch)
    snap = r.snapshot()
    assert snap.tick == k_switch
    # walk on past the snapshot with the start gait, then from rest with another control set (what
    # a switch-in evaluation does between its resumes), so the restore has state to undo
    r.run(t_end)
    other = ParameterSet.load("self_selected")
    other.control = _other_control(ps)
    r.set_parameters(other)
    r.run(1.0)
    for _ in range(2):    # one snapshot serves any number of resumes
        tr = _Trace(k_switch)
        res = r.run(t_end, cmd, on_tick=tr, resume=snap)
        assert tr.n == ref.n == int(round((t_end - t_switch) / tick))
        assert tr.h.hexdigest() == ref.h.hexdigest()
        assert res.distance_m == r_ref.distance_m
        # repr: exact for floats (shortest round-trip form) and equal for the nan of a first step
        assert repr(res.measures.steps) == repr(r_ref.measures.steps)
        assert res.applied == r_ref.applied == [(k_switch, "other")]
        assert res.ticks == r_ref.ticks


def test_resume_refuses_a_command_before_the_snapshot_and_a_foreign_snapshot():
    ps = ParameterSet.load("self_selected")
    r = InProcessRunner(ps)
    r.run(0.2)
    snap = r.snapshot()
    with pytest.raises(ValueError, match="before the snapshot"):
        r.run(0.5, [ScheduledCommand.explicit(0.1, ps.control)], resume=snap)
    with pytest.raises(ValueError, match="another runner"):
        InProcessRunner(ps).run(0.5, resume=snap)


def test_state_snapshot_restores_in_place_and_forgets_later_attributes():
    # the rules of state_snapshot on a small object tree: arrays and containers come back in place
    # (a kernel's bound tuple still sees them), a read-only array is left alone, an attribute set
    # after the capture is removed, and a restore can be repeated
    from flexgait_bringup import state_snapshot

    class Leaf:
        pass

    Leaf.__module__ = "flexgait_bringup.tree"   # one of the project's own objects: walked into
    leaf, root = Leaf(), Leaf()
    leaf.x = np.arange(3.0)
    const = np.ones(2)
    const.setflags(write=False)
    root.leaf, root.const, root.n, root.hist = leaf, const, 1, [1, 2]
    root.bound = (leaf.x,)
    rec = state_snapshot.capture(root)
    for _ in range(2):
        leaf.x[:] = -1.0
        root.n, root.hist, root.late = 5, [9], "added"
        root.hist.append(3)
        state_snapshot.restore(rec)
        assert root.leaf is leaf and root.bound[0] is leaf.x
        np.testing.assert_array_equal(root.bound[0], [0.0, 1.0, 2.0])
        assert root.n == 1 and root.hist == [1, 2] and not hasattr(root, "late") and root.const is const


@pytest.mark.parametrize("fused", [False, True])
def test_the_runner_applies_each_switch_at_the_tick_the_planner_node_would(fused):
    # one first-tick rule (gait_commands.apply_tick) for the in-process runner and the node's
    # GaitSchedule, also for times between ticks and on a resume at the tick a switch falls on
    from flexgait_supraspinal.gait_commands import apply_tick

    ps = ParameterSet.load("self_selected")
    r = InProcessRunner(ps, fused_loop=fused)
    tick = r.tick_s
    times = [0.1 * tick, 3 * tick, 7.5 * tick, 0.1 + 0.2]
    cmds = [ScheduledCommand.explicit(t, _other_control(ps), f"at {t}") for t in times]
    res = r.run(0.4, cmds)
    assert res.applied == [(apply_tick(t, 0, tick), f"at {t}") for t in times]
    snap = r.snapshots_at([0.2])[0.2]
    late = ScheduledCommand.explicit(0.2 - 0.5 * tick, _other_control(ps), "half a tick before")
    assert r.run(0.3, [late], resume=snap).applied == [(snap.tick, "half a tick before")]
