"""The generic stretch reflex (paper eq. 12, original form of MODEL_REFERENCE 4.1) and its inversion (eq. 8).

Gains are those of the reference set (K_l = 5 /m, K_v = 0.03 s/m, h = 0), loaded from the file; the
expected values below are worked out by hand from the equations.
"""
import numpy as np
import pytest

from flexgait_spinal.parameters import SpinalParameters
from flexgait_spinal.stretch_reflex import (descending_command_u, stretch_reflex_drive, stretch_reflex_original,
                                            stretch_reflex_paper, threshold_from_stimulation)

C = SpinalParameters.load().constants
KL, KV = C.K_l_per_m, C.K_v_s_per_m


def test_reference_gains_are_the_published_ones():
    # MODEL_REFERENCE 4.1: K_l = 5 (1/m), K_v = 0.03 (s/m), h = 0
    assert (KL, KV, C.h) == (5.0, 0.03, 0.0)


@pytest.mark.parametrize("fn", ["original", "paper"])
def test_below_threshold_is_silent(fn):
    # l_ce 0.10 m below lambda 0.12 m at rest: drive 5 * (-0.02) = -0.1 -> 0
    f = stretch_reflex_original if fn == "original" else (lambda *a: stretch_reflex_paper(*a, 0.0))
    assert f(0.10, 0.0, 0.12, 0.0, KL, KV) == 0.0
    # lengthening at 1 m/s adds 0.03 * 1 = 0.03, still below: -0.07 -> 0
    assert f(0.10, 1.0, 0.12, 0.0, KL, KV) == 0.0


@pytest.mark.parametrize("fn", ["original", "paper"])
def test_above_threshold_with_rate_term(fn):
    f = stretch_reflex_original if fn == "original" else (lambda *a: stretch_reflex_paper(*a, 0.0))
    # length term alone: 5 * (0.10 - 0.08) = 0.1
    assert f(0.10, 0.0, 0.08, 0.0, KL, KV) == pytest.approx(0.1, abs=1e-15)
    # plus the rate term 0.03 * (v_ce - dlambda/dt) = 0.03 * (0.2 - (-0.1)) = 0.009
    assert f(0.10, 0.2, 0.08, -0.1, KL, KV) == pytest.approx(0.109, abs=1e-15)
    # rate term alone at l_ce = lambda: 0.03 * 0.5 = 0.015; a threshold moving with the fibre cancels it
    assert f(0.10, 0.5, 0.10, 0.0, KL, KV) == pytest.approx(0.015, abs=1e-15)
    assert f(0.10, 0.5, 0.10, 0.5, KL, KV) == 0.0


def test_upper_limit_only_in_the_original_form():
    # 5 * 0.3 = 1.5: the original clips to 1, eq. 12 has no upper limit
    assert stretch_reflex_original(0.4, 0.0, 0.1, 0.0, KL, KV) == 1.0
    assert stretch_reflex_paper(0.4, 0.0, 0.1, 0.0, KL, KV, 0.0) == pytest.approx(1.5)


def test_resting_level_h_in_the_paper_form():
    # drive 0.109 (as above) minus h = 0.05 -> 0.059; h = 0.2 puts it below zero -> 0
    assert stretch_reflex_paper(0.10, 0.2, 0.08, -0.1, KL, KV, 0.05) == pytest.approx(0.059, abs=1e-15)
    assert stretch_reflex_paper(0.10, 0.2, 0.08, -0.1, KL, KV, 0.2) == 0.0
    assert stretch_reflex_drive(0.10, 0.2, 0.08, -0.1, KL, KV, 0.2) == pytest.approx(-0.091, abs=1e-15)


def test_arrays_are_element_wise():
    l = np.array([0.10, 0.10, 0.4])
    lam = np.array([0.12, 0.08, 0.1])
    z = np.zeros(3)
    # the three cases worked out above: 0, 0.1, clipped 1.5
    np.testing.assert_allclose(stretch_reflex_original(l, z, lam, z, KL, KV), [0.0, 0.1, 1.0], atol=1e-15)
    np.testing.assert_allclose(stretch_reflex_paper(l, z, lam, z, KL, KV, 0.0), [0.0, 0.1, 1.5], atol=1e-15)


@pytest.mark.parametrize("h", [0.0, 0.04])
def test_inversion_gives_back_the_stimulation(h):
    # eq. 8: lambda = l_ce - (S + h)/K_l; S = 0.3, l_ce = 0.1, h = 0 -> lambda = 0.1 - 0.06 = 0.04
    lam = threshold_from_stimulation(0.3, 0.1, KL, h)
    assert lam == pytest.approx(0.1 - (0.3 + h) / 5.0, abs=1e-15)
    # with dlambda/dt = v_ce the rate term vanishes and eq. 12 returns S
    assert stretch_reflex_paper(0.1, 0.7, lam, 0.7, KL, KV, h) == pytest.approx(0.3, abs=1e-14)
    # u = -lambda (the paper's notation): u = (S + h)/K_l - l_ce
    assert descending_command_u(lam) == pytest.approx((0.3 + h) / 5.0 - 0.1, abs=1e-15)
    # array version, element-wise
    S = np.array([0.0, 0.3, 1.0])
    np.testing.assert_allclose(threshold_from_stimulation(S, np.full(3, 0.1), KL, h), 0.1 - (S + h) / 5.0)
