"""Stance/swing switching at the spinal cord: a leg's stance modules switch on (off) at exactly the
tick its delayed phase reaches the cord, and only they do; in the original form the modules'
filters restart from their input when the leg enters stance (MODEL_REFERENCE 13 item 4)."""
import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from flexgait_spinal.cord import R_CL, R_FMCH, R_LAT, R_PKO, R_STR, R_TOTAL
from flexgait_spinal.parameters import SpinalParameters

P = SpinalParameters.load()
MODULE_ROWS = [R_CL, R_PKO, R_FMCH, R_LAT]
T0 = 40                 # generated tick of the phase switch


def busy_afferent(r):
    """Every stance module of both legs has something to say: forces on all muscles, hips off their
    reference, rolled trunk, knee extended (paper-form BFSH path), BFSH stretched (original path
    with a lowered threshold, see the parameter set used)."""
    a = r.afferent()
    a[r.al.force] = 300.0
    a[r.al.trunk_quat] = Rotation.from_euler("x", 0.02).as_quat()[[3, 0, 1, 2]]
    for leg in "lr":
        a[r.phi(f"hip_flex_{leg}")] = math.pi - 0.05
        a[r.phi(f"knee_{leg}")] = 3.0
        a[r.lce(f"BFSH_{leg}")] = 1.2 * r.lopt("BFSH")
        for m in ("VAS", "SOL"):        # the leg load reads the tendon forces of l_ce and phi
            r.set_tendon_force(a, f"{m}_{leg}", 300.0)
    return a


@pytest.mark.parametrize("form", ["original", "paper"])
def test_swing_to_stance_switches_exactly_the_stance_modules(make_cord, rig, form):
    cord = make_cord(form, parameters=P.replace(pko_lBFSH_offset_BFSH=1.1, pko_lBFSH_offset_VAS=1.1))
    r = rig(cord)
    a = busy_afferent(r)
    before, after = r.command((0, 1)), r.command((2, 0))      # right leg: swing -> stance; left: the reverse
    lam = cord.descending_layout.threshold
    before[lam] = after[lam] = cord.muscles.l_opt - 0.01       # stretch reflexes active, 0.05 each
    outs, sigs, _ = r.run(T0 + 20, lambda t: a, lambda t: after if t >= T0 else before)
    t_sw = T0 + cord.descending_delay_ticks                    # the switch reaches the cord here
    right, left = cord.layout.leg_muscles(1), cord.layout.leg_muscles(0)
    mod = outs[:, MODULE_ROWS, :]
    # right leg: all stance modules silent up to t_sw - 1, some active from t_sw on
    assert (mod[:t_sw, :, right] == 0.0).all()
    assert (np.abs(mod[t_sw:, :, right]).sum(axis=(1, 2)) > 0).all()
    # left leg: the mirror image
    assert (np.abs(mod[:t_sw, :, left]).sum(axis=(1, 2)) > 0).all()
    assert (mod[t_sw:, :, left] == 0.0).all()
    # every module of the right leg is on once it is in stance
    for row in range(4):
        assert np.abs(mod[t_sw, row, right]).sum() > 0, ("S_CL", "S_PKO", "S_FMCH", "S_lat")[row]
    # the stretch reflex does not care
    assert (outs[:, R_STR, :] == outs[0, R_STR, :]).all()
    # the stance flag of the leg signals switches at the same tick
    assert (sigs[:t_sw, 1, 0] == 0).all() and (sigs[t_sw:, 1, 0] == 1).all()
    assert (sigs[:t_sw, 0, 0] == 1).all() and (sigs[t_sw:, 0, 0] == 0).all()
    # a muscle without stance modules (TA): stance adds the basis stimulation in the original form,
    # nothing in the paper form
    ta = r.m("TA_r")
    s_str = outs[0, R_STR, ta]
    assert outs[t_sw - 1, R_TOTAL, ta] == pytest.approx(s_str)
    expected = s_str + max(P["basis_stim_TA"], 0.01) if form == "original" else s_str
    assert outs[t_sw, R_TOTAL, ta] == pytest.approx(expected, rel=1e-12)


def test_original_form_filters_restart_at_stance_entry(make_cord, rig):
    # right leg: stance, then swing, then stance again. The FMCH hip-angle filter (5 ms) follows a
    # hip step in stance with y_k = y_{k-1} + a (u_k - y_{k-1}), a = 1 - exp(-dt / T). In swing it
    # is off; at the next stance entry it restarts from its input, and the roll rate from 0.
    cord = make_cord("original")
    r = rig(cord)
    dt, T = cord.tick_s, P.constants.fmch_hip_angle_filter_time_constant_s
    a_coef = 1.0 - math.exp(-dt / T)
    hip = r.phi("hip_flex_r")
    quat = cord.afferent_layout.trunk_quat
    th_a, th_b, th_c = math.pi, math.pi - 0.05, math.pi - 0.2

    def aff(t):
        a = r.afferent()
        a[r.force("VAS_r")] = 1000.0
        a[hip] = th_a if t < 50 else th_b if t < 110 else th_c
        a[quat] = Rotation.from_euler("x", 1e-4 * max(t, 0)).as_quat()[[3, 0, 1, 2]]   # rolling at 0.1 rad/s
        return a

    def cmd(t):
        return r.command((1, 1) if 100 <= t < 150 else (1, 0))
    _, sigs, _ = r.run(200, aff, cmd)
    h = sigs[:, 1, 2]
    d_hip = cord.afferent_delay_ticks[hip]
    k = 50 + d_hip                                  # the hip step reaches the cord
    assert h[k - 1] == th_a
    assert h[k] == pytest.approx(th_a + a_coef * (th_b - th_a), rel=1e-14)
    assert h[k + 1] == pytest.approx(th_a + (1 - (1 - a_coef) ** 2) * (th_b - th_a), rel=1e-14)
    # swing from 100 + D to 149 + D (the phase arrives D = descending-delay ticks late); the hip
    # moved to th_c meanwhile
    D = cord.descending_delay_ticks
    assert (sigs[100 + D:150 + D, 1, 0] == 0).all()
    entry = 150 + cord.descending_delay_ticks
    assert sigs[entry, 1, 0] == 1
    assert h[entry] == th_c                         # restarted from its input, not filtered from th_b
    # the roll rate restarts at 0 and follows the rolling trunk after its transport delay
    # (delays.short after the filtered derivative, MODEL_REFERENCE 4.2; the cord's own delay line)
    d_rate = int(cord.cord_delay_ticks[1])
    assert (sigs[entry:entry + d_rate + 1, 1, 4] == 0.0).all()
    assert sigs[entry + d_rate + 1, 1, 4] > 0.0


def test_paper_form_has_no_module_filters(make_cord, rig):
    # the same hip step reaches the paper-form FMCH unfiltered, after the transport delay only
    cord = make_cord("paper")
    r = rig(cord)
    hip = r.phi("hip_flex_r")

    def aff(t):
        a = r.afferent()
        a[hip] = math.pi if t < 50 else math.pi - 0.05
        return a
    _, sigs, _ = r.run(60, aff, lambda t: r.command((1, 0)))
    k = 50 + cord.afferent_delay_ticks[hip]
    assert sigs[k - 1, 1, 2] == math.pi and sigs[k, 1, 2] == math.pi - 0.05
