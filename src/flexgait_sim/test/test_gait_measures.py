"""Gait measures (MODEL_REFERENCE 6.1-6.2) on a kinematic walker whose gait is known exactly.

The walker: trunk moving at speed v along a direction theta; steps of length s every T = 60/c s
(v = s c / 60), alternating left (first) and right; each foot is on the ground for T + d (d the
double support), heel fixed where it struck, half a step ahead of the trunk. Every measure then
has an analytic value: step length s, cadence c, speed v, steadiness 0 (the motion is exactly
periodic), direction of travel theta.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from flexgait_sim.gait_measures import DEBOUNCE_S, GaitMeasures

TICK = 0.001


class Walker:
    def __init__(self, s=0.7, c=110.0, theta=0.0, double_frac=0.2, chatter=None):
        self.s, self.c, self.theta = s, c, theta
        self.T = 60.0 / c
        self.v = s * c / 60.0
        self.d = double_frac * self.T
        self.fwd = np.array([math.cos(theta), math.sin(theta), 0.0])
        self.left = np.array([-math.sin(theta), math.cos(theta), 0.0])
        self.chatter = chatter          # (t_from, gap_s): a raw contact gap in the right stance
        self.t = 0.0

    def _foot(self, leg, t):
        """(in contact, heel position) of leg 0 (left, strikes at 0, 2T, ...) or 1 (right, T, 3T, ...)."""
        T = self.T
        k = math.floor((t - leg * T) / (2 * T))           # the last strike of this leg
        t_strike = (2 * k + leg) * T
        x_strike = self.v * t_strike + self.s / 2
        side = 0.1 if leg == 0 else -0.1
        if t - t_strike <= T + self.d:
            x = x_strike
            on = True
        else:   # swing: straight to the next strike point
            u = (t - t_strike - T - self.d) / (T - self.d)
            x = x_strike + u * 2 * self.s
            on = False
        return on, x * self.fwd + side * self.left

    def contacts(self, t):
        on_l, _ = self._foot(0, t)
        on_r, _ = self._foot(1, t)
        if self.chatter and self.chatter[0] <= t < self.chatter[0] + self.chatter[1]:
            on_r = False
        return on_l, on_r

    # the body interface GaitMeasures reads
    def body_points(self):
        t = self.t
        trunk = self.v * t * self.fwd + np.array([0, 0, 1.0])
        pts = {"trunk_ref": trunk, "hip_l": trunk + 0.1 * self.left - [0, 0, 0.1],
               "hip_r": trunk - 0.1 * self.left - [0, 0, 0.1]}
        for leg, tag in ((0, "l"), (1, "r")):
            _, heel = self._foot(leg, t)
            pts[f"heel_{tag}"] = heel
            pts[f"ankle_{tag}"] = heel + 0.05 * self.fwd + [0, 0, 0.08]
            pts[f"ball_{tag}"] = heel + 0.18 * self.fwd
        return pts

    def trunk_velocity(self):
        return self.v * self.fwd


def walk(w: Walker, duration_s=20.0, history_s=None) -> GaitMeasures:
    m = GaitMeasures(tick_s=TICK, history_s=history_s)
    # start just after the first left strike, in double support
    for k in range(1, int(round(duration_s / TICK)) + 1):
        w.t = k * TICK
        m.update(w.t, *w.contacts(w.t), w)
    return m


@pytest.mark.parametrize("s, c", [(0.7, 110.0), (0.6, 95.0), (0.85, 125.0)])
def test_original_measures_recover_the_walker_gait(s, c):
    w = Walker(s=s, c=c)
    m = walk(w)
    # after 20 s the 10 s moving averages hold only real samples (the 1.0 m / 1.2 m/s prefill is gone)
    assert m.mean_step_length_m == pytest.approx(s, abs=1e-9)
    assert m.mean_speed_m_s == pytest.approx(w.v, abs=1e-9)
    assert m.cadence_steps_per_min == pytest.approx(c, abs=1e-6)


def test_per_step_window_stats_recover_the_walker_gait():
    w = Walker(s=0.7, c=110.0)
    m = walk(w)
    st = m.window_stats(10.0, 20.0)
    # strikes land on the 1 ms grid, so step times are T rounded to a tick: cadence within 60/T^2 * 1 ms
    tol_c = 60.0 / w.T ** 2 * TICK
    assert st["cadence_steps_per_min"] == pytest.approx(110.0, abs=tol_c)
    assert st["step_length_m"] == pytest.approx(0.7, abs=w.v * TICK + 1e-9)
    assert st["speed_m_s"] == pytest.approx(w.v, rel=1e-2)
    assert st["steps"] == pytest.approx(10.0 / w.T, abs=1.5)


def test_window_speeds_and_direction_of_a_walker_off_the_x_axis():
    # walking straight at theta = 30 deg: the heading is theta, so v . heading = v exactly at every
    # sample, progress along +x is v cos(theta) per unit time, and the trunk's displacement points
    # along theta; step length and cadence do not depend on the direction
    theta = math.radians(30.0)
    w = Walker(s=0.7, c=110.0, theta=theta)
    m = walk(w)
    st = m.window_stats(10.0, 20.0)
    assert st["heading_speed_m_s"] == pytest.approx(w.v, abs=1e-12)
    assert st["travel_direction_deg"] == pytest.approx(30.0, abs=1e-9)
    assert st["speed_m_s"] == pytest.approx(w.v * math.cos(theta), rel=1e-2)
    assert st["step_length_m"] == pytest.approx(0.7, abs=w.v * TICK + 1e-9)
    # a window with fewer than two samples has no sampled measures
    assert math.isnan(m.window_stats(10.001, 10.005)["heading_speed_m_s"])


def test_strikes_alternate_and_are_counted():
    w = Walker(s=0.7, c=110.0)
    m = walk(w, 10.0)
    legs = [st.leg for st in m.steps]
    assert all(a != b for a, b in zip(legs, legs[1:]))
    # one strike every T after the first at t = T (the right foot; the left is down at t = 0)
    assert len(m.steps) == math.floor(10.0 / w.T)


def test_periodic_walk_is_perfectly_steady():
    w = Walker(s=0.7, c=110.0)
    m = walk(w)
    assert len(m.ss_dist) >= 3
    # exactly periodic motion, up to the 1 ms grid the strikes land on: a snapshot can be late by
    # one tick relative to the previous one, shifting the three moving points (trunk, both hips;
    # the left foot is still down at a right strike) by v * 1 ms each; three snapshots summed
    assert m.d_steady <= 3 * 3 * w.v * TICK + 1e-12


def test_unsteady_walk_has_a_positive_steadiness_distance():
    class Wobbly(Walker):
        def body_points(self):
            p = super().body_points()
            # the trunk sways with a period of 3 steps, which no stride (2 steps) repeats
            p["trunk_ref"] = p["trunk_ref"] + [0, 0.05 * math.sin(2 * math.pi * self.t / (3 * self.T)), 0]
            return p

    assert walk(Wobbly(s=0.7, c=110.0)).d_steady > 0.05


def test_contact_chatter_shorter_than_the_debounce_is_merged():
    base = walk(Walker(s=0.7, c=110.0), 6.0)
    # a 20 ms raw contact loss in the middle of a right stance (T = 0.545 s; right strikes at T, 3T)
    w = Walker(s=0.7, c=110.0, chatter=(3 * 60.0 / 110.0 + 0.2, 0.8 * DEBOUNCE_S))
    m = walk(w, 6.0)
    assert len(m.steps) == len(base.steps)
    assert [s.leg for s in m.steps] == [s.leg for s in base.steps]


def test_a_same_foot_recontact_is_not_a_step():
    # a 60 ms lift of the right foot in mid-stance is a real lift-off and touch-down (longer than
    # the debounce), but the same foot strikes twice in a row: a re-contact, not a step; step
    # times and lengths stay those of the walker
    base = walk(Walker(s=0.7, c=110.0), 6.0)
    w = Walker(s=0.7, c=110.0, chatter=(3 * 60.0 / 110.0 + 0.2, 2 * DEBOUNCE_S))
    m = walk(w, 6.0)
    assert len(m.recontacts) == 1 and m.recontacts[0][1] == 1
    assert [(s.leg, s.t_s) for s in m.steps] == [(s.leg, s.t_s) for s in base.steps]
    assert m.summary(6.0)["recontacts"] == 1


@pytest.mark.parametrize("theta_deg", [0.0, 20.0, -60.0])
def test_travel_direction_and_heading_invariance(theta_deg):
    w = Walker(s=0.7, c=110.0, theta=math.radians(theta_deg))
    m = walk(w)
    assert m.max_travel_deviation_rad() == pytest.approx(abs(math.radians(theta_deg)), abs=1e-9)
    # step length and speed are taken along the body's heading, so a turned walk measures the same
    assert m.mean_step_length_m == pytest.approx(0.7, abs=1e-9)
    assert m.mean_speed_m_s == pytest.approx(w.v, abs=1e-9)


def test_travel_direction_is_undefined_before_one_window():
    assert math.isnan(walk(Walker(), 5.0).max_travel_deviation_rad())


def test_quiet_samples_equal_the_one_by_one_samples_bit_for_bit():
    # the fused loop hands the 10 ms samples of quiet ticks over in a batch; the batch must give
    # the values that update() gives for the same body one sample at a time (heading_axes and
    # _take_sample), to the bit: the in-process runner's results may not depend on the batching
    from flexgait_sim.gait_measures import heading_axes

    rng = np.random.default_rng(7)
    rows = rng.normal(0.0, 1.0, (300, 12)) * [0.3, 0.3, 1, 0.3, 0.3, 1, 50, 5, 1, 1.5, 0.5, 0.2]
    rows[5, 3:5] = rows[5, 0:2]                 # coincident hips: the heading's norm falls back to 1
    batch, single = GaitMeasures(tick_s=TICK), GaitMeasures(tick_s=TICK)
    for m in (batch, single):
        m._held_sl = 0.61
    batch.quiet_samples(rows)
    for row in rows:
        fwd, _ = heading_axes(row[0:3], row[3:6])
        single.x = float(row[6])
        single._take_sample(row[6:9], row[9:12].copy(), fwd)
    def bits(x):
        return np.asarray(list(x), dtype=float).tobytes()
    assert bits(batch._v) == bits(single._v) and bits(batch._vh) == bits(single._vh)
    assert bits(batch._xy) == bits(single._xy) and bits(batch._sl) == bits(single._sl) and batch.x == single.x
    assert bits(batch._slh) == bits(single._slh)
    assert all(type(v) is float for v in batch._vh[-5:])


def test_a_bounded_history_keeps_memory_flat_and_recent_windows_exact():
    # 60 s of walking with 5 s of trajectory kept: at most 2 x 500 samples stay (halves are dropped
    # at once), against 6000 for the whole run, and every measure over the last 5 s is the same
    # number as with the whole run kept, because the same samples are averaged
    w_all, w_kept = Walker(s=0.7, c=110.0, theta=0.3), Walker(s=0.7, c=110.0, theta=0.3)
    full, kept = walk(w_all, 60.0), walk(w_kept, 60.0, history_s=5.0)
    assert len(full._vh) == 6000 and len(kept._vh) < 1000 and len(kept._xy) == len(kept._vh)
    for window in ((55.0, 60.0), (57.5, 59.0)):
        assert kept.window_stats(*window) == full.window_stats(*window)
    # the summary's heading drift looks at 10 s windows: none fits in 5 s of history
    s_kept, s_full = kept.summary(60.0, 5.0), full.summary(60.0, 5.0)
    assert s_kept.pop("max_turn_deg") is None and s_full.pop("max_turn_deg") is not None
    assert s_kept == s_full
    # the travel direction is measured over the kept history only: theta, as over the whole run
    assert math.degrees(kept.max_travel_deviation_rad(2.0)) == pytest.approx(math.degrees(0.3), abs=1e-6)
    # a window reaching back beyond the kept history averages what is left of it
    assert kept.window_stats(0.0, 60.0)["heading_speed_m_s"] == pytest.approx(w_kept.v, abs=1e-12)


def test_the_moving_averages_read_back_at_any_time_are_those_a_run_ending_then_reports():
    # original_window(T) of a 20 s run must be, to the bit, the end-of-run moving averages of the
    # same walk stopped at T: the same 1001 samples (the 1.0 m / 1.2 m/s prefill in front before
    # 10 s) averaged in the same order; T off the 10 ms grid reads the last sample before it
    m = walk(Walker(s=0.7, c=110.0), 20.0)
    for t_end in (3.0, 9.995, 12.345, 20.0):
        short = walk(Walker(s=0.7, c=110.0), t_end)
        got = m.original_window(t_end)
        assert got == {"mean_speed_m_s": short.mean_speed_m_s, "mean_step_length_m": short.mean_step_length_m,
                       "cadence_steps_per_min": short.cadence_steps_per_min}
    # 3 s in, 300 of the 1001 samples are real: the speed is the prefill's and the walker's, weighted
    w = Walker(s=0.7, c=110.0)
    n_real = math.floor((3.0 - TICK) / 0.01) + 1          # samples at 1 ms + k 10 ms, up to 3 s: 300
    assert m.original_window(3.0)["mean_speed_m_s"] == pytest.approx((1001 - n_real) * 1.2 / 1001 + n_real * w.v / 1001,
                                                                      abs=1e-12)
    # after 10 s only the walk: its own gait
    got = m.original_window(15.0)
    assert got["mean_step_length_m"] == pytest.approx(0.7, abs=1e-9)
    assert got["cadence_steps_per_min"] == pytest.approx(110.0, abs=1e-6)


def test_the_samples_survive_a_json_summary_and_a_bounded_history_refuses_what_it_dropped():
    import json

    m = walk(Walker(s=0.7, c=110.0), 20.0)
    back = GaitMeasures(tick_s=TICK)
    back.restore_samples(json.loads(json.dumps(m.sample_series())))
    for t in (5.0, 14.2, 20.0):
        assert back.original_window(t) == m.original_window(t)
        assert back._sampled_window(t - 4.0, t) == m._sampled_window(t - 4.0, t)
    kept = walk(Walker(s=0.7, c=110.0), 60.0, history_s=12.0)
    full = walk(Walker(s=0.7, c=110.0), 60.0)
    assert kept.original_window(60.0) == full.original_window(60.0)
    assert all(math.isnan(x) for x in kept.original_window(20.0).values())
    with pytest.raises(ValueError, match="samples"):
        back.restore_samples({"t_first_sample_s": 0.0, "dropped": 0, "held_step_length_m": [1.0], "heading_speed_m_s": [],
                              "trunk_xy_m": []})


@pytest.mark.parametrize("bad", [0.0, -1.0, float("nan"), float("inf")])
def test_a_history_that_is_not_a_positive_number_of_seconds_is_refused(bad):
    with pytest.raises(ValueError, match="history_s"):
        GaitMeasures(tick_s=TICK, history_s=bad)
