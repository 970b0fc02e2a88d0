"""The delay lines (flexgait_common.delays) against a plain record of everything pushed.

A sample stamped t takes effect at the receiver at exactly t + delay: reading tick t gives channel
c as pushed for t - d_c, the initial value before tick 0, and an error where that sample has not
arrived yet or has been overwritten (the ring holds ``capacity`` ticks).
"""
from __future__ import annotations

import numpy as np
import pytest

from flexgait_common.delays import DelayError, DelayLine, Pathways, gather_delayed


def expected_read(pushed: dict, newest: int, capacity: int, delays, initial, tick: int):
    """What a reader must see at ``tick``: (values, all available), from the record ``pushed``."""
    out = np.empty(len(delays))
    ok = True
    for c, d in enumerate(delays):
        k = tick - d
        if k < 0:
            out[c] = initial[c]
        elif k <= newest and k > newest - capacity:      # arrived and not yet overwritten
            out[c] = pushed[k][c]
        else:
            out[c] = np.nan
            ok = False
    return out, ok


@pytest.mark.parametrize("capacity", [None, 19, 32])
def test_reads_give_each_channel_its_delayed_sample(capacity):
    rng = np.random.default_rng(11)
    delays = np.array([0, 1, 2, 4, 9, 17, 17, 3])
    initial = rng.normal(size=delays.size)
    line = DelayLine(delays.size, delays, capacity=capacity, initial=initial)
    pushed = {}
    checked = {True: 0, False: 0}
    for tick in range(300):
        pushed[tick] = rng.normal(size=delays.size)
        line.push(tick, pushed[tick])
        # read back at ticks around now: before the run, just delivered, not yet arrived, overwritten
        for t in (tick, tick + 1, tick - 3, tick + 20, tick - line.capacity + 5, -4):
            want, ok = expected_read(pushed, tick, line.capacity, delays, initial, t)
            out = np.empty(delays.size)
            got_ok = gather_delayed(line.ring, line.tick_of_row, line.delays, t, line.initial, out)
            assert got_ok == ok
            np.testing.assert_array_equal(out, want)      # nan where a sample is missing
            checked[ok] += 1
            if not ok:
                with pytest.raises(DelayError, match=f"tick {t} not available"):
                    line.read(t)
    assert checked[True] > 500 and checked[False] > 500


def test_a_delay_outside_the_ring_reads_like_the_division_would():
    # DelayLine refuses such delays, but the kernel is also called on other arrays: a delay of
    # the capacity or more (or below 0) must still read row (tick - d) mod capacity
    cap, width = 8, 3
    ring = np.arange(cap * width, dtype=float).reshape(cap, width)
    rows = np.empty(cap, dtype=np.int64)
    for t in range(104, 112):                         # the ring holds ticks 104 ... 111
        rows[t % cap] = t
    for tick, delays in ((113, [cap + 1, 2, 5]), (110, [-1, 0, 6]), (115, [2 * cap, cap + 7, 1])):
        out = np.empty(width)
        ok = gather_delayed(ring, rows, np.array(delays), tick, np.zeros(width), out)
        ks = [tick - d for d in delays]
        present = [104 <= k <= 111 for k in ks]
        assert ok == all(present)
        want = [ring[k % cap, c] if p else np.nan for c, (k, p) in enumerate(zip(ks, present))]
        np.testing.assert_array_equal(out, want)


# ---------------------------------------------------------------- the pathway table's delays by name


def test_every_named_delay_can_be_set_by_its_name_and_nothing_else_changes():
    pw = Pathways.load()
    table = pw.delays()
    assert {"efferent", "ascending", "descending", "afferent.hip", "afferent.knee", "afferent.ankle",
            "afferent.spindle", "afferent.joint", "afferent.trunk"} <= set(table)
    for name, v in table.items():
        longer = pw.with_delays({name: v + pw.tick_s})
        assert longer.delays() == {**table, name: v + pw.tick_s}, name
        assert Pathways.load(overrides={name: v + pw.tick_s}).delays() == longer.delays()
    assert pw.delays() == table          # the table overridden is left as it was


def test_a_group_delay_reaches_the_afferent_channels_of_that_group_only():
    from flexgait_common.layout import Layout
    from flexgait_sim.params import load_model
    from flexgait_common.signals import AfferentLayout

    al = AfferentLayout(Layout.from_params(load_model("human_3d")))
    pw = Pathways.load()
    base, knee = pw.afferent_ticks(al), pw.with_delays({"afferent.knee": 0.01}).afferent_ticks(al)
    changed = np.flatnonzero(base != knee)
    assert changed.size and (knee[changed] == 20).all()


@pytest.mark.parametrize("name,delay,match", [
    ("efferent.hip", 0.001, "pathway efferent has no 'hip'; allowed: efferent"),
    ("afferent", 0.001, "allowed: afferent.hip, afferent.knee"),
    ("afferent.elbow", 0.001, "pathway afferent has no 'elbow'"),
    ("spinal", 0.001, "no pathway 'spinal'"),
    ("efferent", 0.00075, "not a whole number of"),
    ("descending", 0.0, "at least one tick"),
])
def test_a_delay_override_that_cannot_hold_is_refused(name, delay, match):
    with pytest.raises(ValueError, match=match):
        Pathways.load().with_delays({name: delay})


def test_the_exact_table_has_no_link_delays_and_keeps_every_loops_total():
    base, ex = Pathways.load(), Pathways.exact()
    assert (ex.efferent_ticks, ex.descending_ticks) == (0, 0)
    # what comes from the body keeps its tick: the sample of t_k is complete only after the step
    assert ex.ascending_ticks == base.ascending_ticks == 1
    # a force-feedback loop (afferent + efferent) is the original's 2.5 / 5 / 10 ms in both tables
    for g, total_s in (("hip", 0.0025), ("knee", 0.005), ("ankle", 0.01)):
        for pw in (base, ex):
            assert pw.ticks(pw.delay_s("afferent")[g], g) + pw.efferent_ticks == round(total_s / pw.tick_s)
    assert ex.in_process_only and not base.in_process_only
    # the node graph's table has no efferent delay either (the cord's inputs are all a tick old or
    # more), but refuses any other link without delay; the exact one takes overrides as usual
    assert base.efferent_ticks == 0
    for link in ("descending", "ascending", "afferent.spindle", "afferent.hip"):
        with pytest.raises(ValueError, match="at least one tick"):
            base.with_delays({link: 0.0})
    # the stretch reflex: one tick in the exact table, two (the graph's batch) in the graph's
    assert (ex.ticks(ex.delay_s("afferent")["hip"], "hip"), ex.ticks(0.001, "x")) == (5, 2)
    assert [int(pw.raw["pathways"]["afferent"]["spindle_delay_s"] / pw.tick_s + 0.5) for pw in (ex, base)] == [1, 2]
    assert ex.with_delays({"afferent.hip": 0.003}).delay_s("afferent")["hip"] == 0.003
