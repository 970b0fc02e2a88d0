"""Integration of stretch reflex and stance modules (paper eq. 13 vs the original, MODEL_REFERENCE 4.3)."""
import pytest

from flexgait_spinal.cord import R_STR, R_TOTAL
from flexgait_spinal.integration import integrate_original, integrate_paper
from flexgait_spinal.parameters import SpinalParameters

P = SpinalParameters.load()
LO_M, HI_M = P.constants.stance_module_clip      # [0.01, 1]
LO, HI = P.constants.output_clip                 # [0.001, 1]


def test_clip_values_are_the_original_ones():
    assert (LO_M, HI_M, LO, HI) == (0.01, 1.0, 0.001, 1.0)


def test_original_stance():
    # S_STR 0.2 + clip(basis 0.03 + modules 0.05, 0.01, 1) = 0.28
    assert integrate_original(0.2, 0.05, 0.03, True, LO_M, HI_M, LO, HI) == pytest.approx(0.28)
    # inhibitory modules: basis + modules = -0.5 -> floor 0.01 -> 0.2 + 0.01
    assert integrate_original(0.2, -0.53, 0.03, True, LO_M, HI_M, LO, HI) == pytest.approx(0.21)
    # stance sum capped at 1 and the total at 1: 0.9 + min(2.0, 1) = 1.9 -> 1
    assert integrate_original(0.9, 1.97, 0.03, True, LO_M, HI_M, LO, HI) == 1.0
    # even a silent stretch reflex leaves the stance floor: 0 + 0.01
    assert integrate_original(0.0, 0.0, 0.0, True, LO_M, HI_M, LO, HI) == pytest.approx(0.01)


def test_original_swing_ignores_modules_and_basis():
    # clip(S_STR, 0.001, 1): 0 -> 0.001, 0.5 -> 0.5, 1.2 -> 1
    assert integrate_original(0.0, 0.3, 0.03, False, LO_M, HI_M, LO, HI) == 0.001
    assert integrate_original(0.5, 0.3, 0.03, False, LO_M, HI_M, LO, HI) == 0.5
    assert integrate_original(1.2, 0.0, 0.0, False, LO_M, HI_M, LO, HI) == 1.0


def test_paper_form():
    # stance: S_STR + [modules]+ : 0.2 + 0.1 = 0.3; negative module sum adds nothing: 0.2
    assert integrate_paper(0.2, 0.1, True, LO, HI) == pytest.approx(0.3)
    assert integrate_paper(0.2, -0.3, True, LO, HI) == 0.2
    # swing: S_STR alone; no stance floor, only the muscle range [0.001, 1]
    assert integrate_paper(0.2, 0.5, False, LO, HI) == 0.2
    assert integrate_paper(0.0, 0.0, True, LO, HI) == 0.001
    assert integrate_paper(0.8, 0.9, True, LO, HI) == 1.0


@pytest.mark.parametrize("form", ["original", "paper"])
def test_in_the_cord_hfl_and_ta_get_only_basis_in_stance(make_cord, rig, form):
    # silent stretch reflexes, no forces, straight hip at its reference, upright trunk: every
    # stance module is 0 except paper-form BFSH (knee at 165 deg > 164.5 deg, see test_stance_modules)
    cord = make_cord(form)
    r = rig(cord)
    a, d = r.afferent(), r.command((1, 0))
    outs, _, stims = r.run(3, lambda t: a, lambda t: d)
    out = outs[-1]
    assert (out[R_STR] == 0.0).all()
    for m in ("HFL", "TA", "HAD", "GLU", "SOL"):
        swing, stance = out[R_TOTAL, r.m(f"{m}_l")], out[R_TOTAL, r.m(f"{m}_r")]
        assert swing == 0.001                    # clip(S_STR = 0, 0.001, 1) (paper: the muscle range)
        if form == "original":
            # clip(0 + clip(basis, 0.01, 1), 0.001, 1) = max(basis, 0.01)
            assert stance == pytest.approx(max(P[f"basis_stim_{m}"], 0.01), rel=1e-15), m
        else:
            assert stance == 0.001, m            # no basis stimulation in eq. 13
    assert (stims[-1] == out[R_TOTAL]).all()
