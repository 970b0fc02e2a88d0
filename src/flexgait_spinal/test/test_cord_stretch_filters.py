"""The stretch reflex inside the cord, per form: the original's 2.5 ms low-pass filters on l_ce,
v_ce, lambda and the filtered derivative of lambda, against the paper form's unfiltered signals
and command rate (MODEL_REFERENCE 4.1, filters.py for the discrete forms)."""
import math

import pytest

from flexgait_spinal.cord import R_STR
from flexgait_spinal.parameters import SpinalParameters

C = SpinalParameters.load().constants
T0 = 30


def run(make_cord, rig, form, aff_step=0.0, lam_step=0.0, lam_rate=0.0, ticks=T0 + 12):
    """TA_r (ankle pathway): l_ce = l_opt, lambda = l_opt - 0.04 (drive 0.2); at T0 the l_ce
    and/or lambda step; the command's threshold_rate is lam_rate from T0 on."""
    cord = make_cord(form)
    r = rig(cord)
    i = r.m("TA_r")
    lce = r.lce("TA_r")
    lam = cord.descending_layout.threshold.start + i
    rate = cord.descending_layout.threshold_rate.start + i

    def aff(t):
        a = r.afferent()
        a[lce] += aff_step if t >= T0 else 0.0
        return a

    def cmd(t):
        d = r.command((1, 1))
        d[lam] = r.lopt("TA") - 0.04 + (lam_step if t >= T0 else 0.0)
        d[rate] = lam_rate if t >= T0 else 0.0
        return d
    outs, _, _ = r.run(ticks, aff, cmd)
    return cord, outs[:, R_STR, i]


def test_length_step_is_low_passed_in_the_original(make_cord, rig):
    cord, s = run(make_cord, rig, "original", aff_step=0.02)
    k = T0 + cord.afferent_delay_ticks[cord.afferent_layout.l_ce.start + cord.layout.muscle("TA_r")]
    a = 1.0 - math.exp(-cord.tick_s / C.stretch_filter_time_constant_s)
    # before: 5 * 0.04 = 0.2; first tick after the step: 5 * (0.04 + a * 0.02); the next: 1 - (1-a)^2
    assert s[k - 1] == pytest.approx(0.2, rel=1e-14)
    assert s[k] == pytest.approx(5.0 * (0.04 + a * 0.02), rel=1e-12)
    assert s[k + 1] == pytest.approx(5.0 * (0.04 + (1 - (1 - a) ** 2) * 0.02), rel=1e-12)


def test_length_step_is_immediate_in_the_paper_form(make_cord, rig):
    cord, s = run(make_cord, rig, "paper", aff_step=0.02)
    k = T0 + cord.afferent_delay_ticks[cord.afferent_layout.l_ce.start + cord.layout.muscle("TA_r")]
    assert s[k - 1] == pytest.approx(0.2, rel=1e-14) and s[k] == pytest.approx(0.3, rel=1e-12)


def test_threshold_step_original_filtered_derivative(make_cord, rig):
    # lambda steps by -0.02 at the cord tick k: lambda_f = lambda_0 + a * (-0.02), and the filtered
    # derivative (lambda - lambda_f) / T = (1 - a)(-0.02) / T. So
    # S = 5 (l - lambda_f) - 0.03 * dlambda = 5 (0.04 + 0.02 a) + 0.03 (1 - a) 0.02 / T.
    # The command's own threshold_rate (here 7 m/s) is not used by the original form.
    cord, s = run(make_cord, rig, "original", lam_step=-0.02, lam_rate=7.0)
    k = T0 + cord.descending_delay_ticks
    T = C.stretch_filter_time_constant_s
    a = 1.0 - math.exp(-cord.tick_s / T)
    assert s[k - 1] == pytest.approx(0.2, rel=1e-14)
    assert s[k] == pytest.approx(5.0 * (0.04 + 0.02 * a) + 0.03 * (1 - a) * 0.02 / T, rel=1e-12)
    # long after the step (80 ms, 32 filter time constants) the derivative has decayed: 5 * 0.06
    _, s = run(make_cord, rig, "original", lam_step=-0.02, lam_rate=7.0, ticks=T0 + round(0.08 / cord.tick_s))
    assert s[-1] == pytest.approx(0.3, rel=1e-9)


def test_threshold_rate_comes_from_the_command_in_the_paper_form(make_cord, rig):
    # S = 5 (0.04 + 0.02) + 0.03 (0 - (-2)) = 0.3 + 0.06 at once, and it stays while the rate is sent
    cord, s = run(make_cord, rig, "paper", lam_step=-0.02, lam_rate=-2.0)
    k = T0 + cord.descending_delay_ticks
    assert s[k - 1] == pytest.approx(0.2, rel=1e-14)
    assert s[k] == pytest.approx(0.36, rel=1e-12) and s[-1] == pytest.approx(0.36, rel=1e-12)
