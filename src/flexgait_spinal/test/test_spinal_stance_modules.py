"""Stance reflex modules (MODEL_REFERENCE 4.2, paper eqs. 9-11), alone and inside the cord.

Inside the cord the inputs are held constant from before t = 0, so delays and filters play no
role: every filter starts at its input and stays there, and the filtered derivatives are 0.
Gains come from the reference parameter set; moment arms and maximal forces from the model file.
"""
import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from flexgait_spinal.compliant_hip import compliant_hip, leg_torque, leg_torque_normalized
from flexgait_spinal.compliant_leg import compliant_leg, compliant_leg_lateral
from flexgait_spinal.cord import R_CL, R_FMCH, R_LAT, R_PKO
from flexgait_spinal.knee_overextension import knee_overextension
from flexgait_spinal.lateral_balance import lateral_balance, trunk_roll, trunk_roll_rate
from flexgait_spinal.parameters import SpinalParameters

P = SpinalParameters.load()
RIGHT_STANCE, LEFT_STANCE = (1, 0), (0, 2)
FORMS = ["original", "paper"]


def quat_wxyz(rot: Rotation):
    x, y, z, w = rot.as_quat()
    return w, x, y, z


def quiet_cord(make_cord, rig, form, **kw):
    """A cord of ``form`` (``kw``: make_cord's other options), its rig and the rig's quiet afferent
    sample (Rig.afferent), for a test to set its inputs in."""
    cord = make_cord(form, **kw)
    r = rig(cord)
    return cord, r, r.afferent()


def load_vas_sol(r, a):
    """Tendon forces F_VAS = 1000 N and F_SOL = 2000 N on the right leg at the angles of ``a``."""
    r.set_tendon_force(a, "VAS_r", 1000.0)     # force afferent and the l_ce whose tendon carries it
    r.set_tendon_force(a, "SOL_r", 2000.0)


def run_constant(rig, cord, afferent, command, ticks=40):
    # 40 ticks: past the longest of the cord's own transport delays (trunk roll, 17.5 ms = 35 ticks),
    # which output 0 until their delay has elapsed (MODEL_REFERENCE 13 item 3)
    outs, sigs, stims = rig(cord).run(ticks, lambda t: afferent, lambda t: command)
    return outs[-1], sigs[-1], stims[-1]


# ----------------------------------------------------------------------------- functions alone
def test_compliant_leg_functions():
    # S = G F for each muscle: 1e-3 * 1000 = 1, 5e-4 * 2000 = 1, 2e-4 * 3000 = 0.6
    assert compliant_leg(1000.0, 2000.0, 3000.0, 1e-3, 5e-4, 2e-4) == pytest.approx((1.0, 1.0, 0.6))
    assert compliant_leg_lateral(500.0, 1e-4) == pytest.approx(0.05)


def test_knee_overextension_function():
    # x = 1.2 above threshold 1.0 by 0.2 and below threshold 1.5: VAS -0.5 * 0.2 = -0.1, BFSH 0
    s = knee_overextension(100.0, 1.2, 200.0, 1e-3, 1.0, 0.5, 1.5, 2.0, 2e-3)
    assert s == pytest.approx((0.1, -0.1, 0.0, 0.4))
    # both thresholds above x: both length paths silent
    assert knee_overextension(0.0, 1.0, 0.0, 1.0, 5.08, 1.0, 2.87, 1.0, 1.0) == (0.0, 0.0, 0.0, 0.0)


def test_fmch_function_signs():
    # F_s = 10, theta - theta_ref = +0.02 (hip more extended): RF 2 * 10 * 0.02 = 0.4, HAM 0
    assert compliant_hip(10.0, 3.0, 2.98, 2.0, 0.5, math.inf) == pytest.approx((0.4, 0.0))
    # more flexed by 0.02: RF 0, HAM 0.5 * 10 * 0.02 = 0.1
    assert compliant_hip(10.0, 2.96, 2.98, 2.0, 0.5, math.inf) == pytest.approx((0.0, 0.1))
    # the upper limit (original: 1) caps 2 * 100 * 0.02 = 4
    assert compliant_hip(100.0, 3.0, 2.98, 2.0, 0.5, 1.0) == pytest.approx((1.0, 0.0))


def test_leg_load_functions():
    # torque 1000 * 0.05 + 2000 * 0.04 = 130 N m; at full force 6000 * 0.05 + 4000 * 0.04 = 460 N m
    assert leg_torque(1000.0, 2000.0, 0.05, 0.04) == pytest.approx(130.0)
    assert leg_torque_normalized(1000.0, 2000.0, 0.05, 0.04, 6000.0, 4000.0) == pytest.approx(130.0 / 460.0)


def test_lateral_balance_function():
    # phi = -0.1, phi_dot = 0.2: HAB [-(2 * -0.1 + 0.5 * 0.2)]+ = 0.1, HAD [1 * -0.1 + 0.1 * 0.2]+ = 0
    assert lateral_balance(-0.1, 0.2, 2.0, 0.5, 1.0, 0.1) == pytest.approx((0.1, 0.0))
    assert lateral_balance(0.1, 0.2, 2.0, 0.5, 1.0, 0.1) == pytest.approx((0.0, 0.12))


# ----------------------------------------------------------------------------- trunk roll
def test_trunk_roll_sign_is_right_hip_lower():
    # hips in the trunk frame (model file: hip_offset_m, left +y, right -y); roll +0.03 about x
    rot = Rotation.from_euler("x", 0.03)
    left, right = rot.apply([0.0, 0.10, -0.35]), rot.apply([0.0, -0.10, -0.35])
    assert right[2] < left[2]
    assert trunk_roll(*quat_wxyz(rot)) == pytest.approx(0.03, abs=1e-15)


def test_trunk_roll_ignores_yaw_and_pitch():
    # yaw (about world z) leaves the z component of the trunk's y axis unchanged; a pure pitch
    # (about y) keeps the y axis horizontal: roll = r, resp. 0
    r = -0.04
    assert trunk_roll(*quat_wxyz(Rotation.from_euler("ZX", [0.7, r]))) == pytest.approx(r, abs=1e-15)
    assert trunk_roll(*quat_wxyz(Rotation.from_euler("y", 0.3))) == pytest.approx(0.0, abs=1e-15)
    # a scaled quaternion is the same rotation
    w, x, y, z = quat_wxyz(Rotation.from_euler("x", r))
    assert trunk_roll(2 * w, 2 * x, 2 * y, 2 * z) == pytest.approx(r, abs=1e-15)


def test_trunk_roll_rate_matches_finite_differences():
    # R(t + h) = exp([omega]x h) R(t) for a world-frame angular velocity; central differences
    rot = Rotation.from_euler("ZYX", [0.4, 0.25, -0.1])
    omega = np.array([0.3, -0.8, 0.5])
    h = 1e-6
    fd = (trunk_roll(*quat_wxyz(Rotation.from_rotvec(omega * h) * rot))
          - trunk_roll(*quat_wxyz(Rotation.from_rotvec(-omega * h) * rot))) / (2 * h)
    assert trunk_roll_rate(*quat_wxyz(rot), *omega) == pytest.approx(fd, rel=1e-7)
    # pure roll at rate 0.1 about x: phi_dot = 0.1
    assert trunk_roll_rate(*quat_wxyz(Rotation.from_euler("x", 0.02)), 0.1, 0.0, 0.0) == pytest.approx(0.1)


# ----------------------------------------------------------------------------- inside the cord
@pytest.mark.parametrize("form", FORMS)
def test_compliant_leg_gains_in_stance(make_cord, rig, form):
    cord, r, a = quiet_cord(make_cord, rig, form)
    forces = {"GLU": 100.0, "VAS": 200.0, "SOL": 300.0, "HAB": 400.0}
    for leg in "lr":
        for m, f in forces.items():
            a[r.force(f"{m}_{leg}")] = f
    out, _, _ = run_constant(rig, cord, a, r.command(RIGHT_STANCE))
    # right leg in stance: S = gain * F for each compliant-leg muscle (HAB: the lateral gain)
    for m, gain in (("GLU", "cl_gain_GLU"), ("VAS", "cl_gain_VAS"), ("SOL", "cl_gain_SOL"), ("HAB", "cl_lat_gain_HAB")):
        assert out[R_CL, r.m(f"{m}_r")] == pytest.approx(P[gain] * forces[m], rel=1e-15), m
        assert out[R_CL, r.m(f"{m}_l")] == 0.0, f"{m}_l swings: no compliant-leg output"
    # no other muscle gets compliant-leg output
    others = [i for i in range(22) if cord.layout.muscles[i].split("_")[0] not in forces]
    assert np.all(out[R_CL, others] == 0.0)


@pytest.mark.parametrize("form", FORMS)
def test_knee_overextension_in_stance(make_cord, rig, form):
    cord, r, a = quiet_cord(make_cord, rig, form)
    a[r.force("HAM_r")], a[r.force("GAS_r")] = 500.0, 400.0
    a[r.phi("knee_r")] = 3.0                        # rad, 171.9 deg: extended beyond 2.8703 rad
    a[r.lce("BFSH_r")] = 1.0 * r.lopt("BFSH")       # normalized BFSH length 1
    out, _, _ = run_constant(rig, cord, a, r.command(RIGHT_STANCE))
    assert out[R_PKO, r.m("HAM_r")] == pytest.approx(P["pko_gain_HAM"] * 500.0, rel=1e-15)
    assert out[R_PKO, r.m("GAS_r")] == pytest.approx(P["pko_gain_GAS"] * 400.0, rel=1e-15)
    assert out[R_PKO, r.m("VAS_r")] == 0.0          # 5.08 is out of reach of l/l_opt ~ 1 and of any knee angle
    if form == "original":
        # l/l_opt = 1 < 2.87: the BFSH path cannot fire (MODEL_REFERENCE 4.2)
        assert out[R_PKO, r.m("BFSH_r")] == 0.0
    else:
        # knee angle 3.0 rad above the threshold: gain * (3.0 - threshold)
        assert out[R_PKO, r.m("BFSH_r")] == pytest.approx(
            P["pko_gain_BFSH"] * (3.0 - P["pko_lBFSH_offset_BFSH"]), rel=1e-12)


@pytest.mark.parametrize("form", FORMS)
def test_knee_overextension_length_paths_fire_with_low_thresholds(make_cord, rig, form):
    # thresholds lowered to 0.9 (original: normalized length) resp. 2.9 rad (paper: knee angle)
    thr = 0.9 if form == "original" else 2.9
    cord, r, a = quiet_cord(make_cord, rig, form,
                            parameters=P.replace(pko_lBFSH_offset_VAS=thr, pko_lBFSH_offset_BFSH=thr))
    a[r.lce("BFSH_r")] = r.lopt("BFSH")              # x = 1 in the original form
    a[r.phi("knee_r")] = 3.0                          # x = 3.0 rad in the paper form
    out, _, _ = run_constant(rig, cord, a, r.command(RIGHT_STANCE))
    excess = 0.1                                      # 1 - 0.9, resp. 3.0 - 2.9
    assert out[R_PKO, r.m("VAS_r")] == pytest.approx(-P["pko_gain_VAS"] * excess, rel=1e-12)
    assert out[R_PKO, r.m("BFSH_r")] == pytest.approx(P["pko_gain_BFSH"] * excess, rel=1e-12)


def _leg_load_case(rig, cord):
    """F_VAS = 1000 N, F_SOL = 2000 N with both at their largest moment arm r_max (knee and ankle at
    phi_max of the variable-arm model, where r = r_max - c0 (phi - phi_max)^2 = r_max)."""
    r = rig(cord)
    a = r.afferent()
    load_vas_sol(r, a)
    rv, rs = r.arm("VAS").r_max, r.arm("SOL").r_max
    torque = 1000.0 * rv + 2000.0 * rs
    if cord.form == "original":
        f_s = torque / (r.fmax("VAS") * rv + r.fmax("SOL") * rs) / P.constants.torque_to_force_m
    else:
        f_s = torque / P.constants.torque_to_force_m
    return r, a, f_s


@pytest.mark.parametrize("form", FORMS)
def test_leg_load_signal(make_cord, rig, form):
    cord = make_cord(form)
    r, a, f_s = _leg_load_case(rig, cord)
    _, sig, _ = run_constant(rig, cord, a, r.command(RIGHT_STANCE))
    # original: (60 + 120) / (360 + 240) / 0.032 = 9.375 /m; paper: 180 / 0.032 = 5625 N
    assert f_s == pytest.approx(9.375 if form == "original" else 5625.0)
    assert sig[1, 1] == pytest.approx(f_s, rel=1e-14)
    assert sig[0, 1] == 0.0                            # the left leg swings


@pytest.mark.parametrize("form", FORMS)
def test_leg_load_uses_the_moment_arms_at_the_delayed_angles(make_cord, rig, form):
    # away from phi_max: r = r_max - c0 (phi - phi_max)^2, c0 = (r_max - r_min) / (phi_min - phi_max)^2
    cord, r, a = quiet_cord(make_cord, rig, form)
    a[r.phi("knee_r")], a[r.phi("ankle_r")] = 2.0, 1.8
    load_vas_sol(r, a)

    def arm(j, phi):
        c0 = (j.r_max - j.r_min) / (j.phi_min - j.phi_max) ** 2
        return j.r_max - c0 * (phi - j.phi_max) ** 2
    rv, rs = arm(r.arm("VAS"), 2.0), arm(r.arm("SOL"), 1.8)
    torque = 1000.0 * rv + 2000.0 * rs
    norm = r.fmax("VAS") * rv + r.fmax("SOL") * rs if form == "original" else 1.0
    _, sig, _ = run_constant(rig, cord, a, r.command(RIGHT_STANCE))
    assert sig[1, 1] == pytest.approx(torque / norm / P.constants.torque_to_force_m, rel=1e-12)


@pytest.mark.parametrize("form", FORMS)
@pytest.mark.parametrize("offset", [+0.01, -0.01])
def test_fmch_sign(make_cord, rig, form, offset):
    cord = make_cord(form)
    r, a, f_s = _leg_load_case(rig, cord)
    d = r.command(RIGHT_STANCE)
    d[cord.descending_layout.hip_ref] = 2.9
    a[r.phi("hip_flex_r")] = 2.9 + offset
    out, _, _ = run_constant(rig, cord, a, d)
    rf, ham = out[R_FMCH, r.m("RF_r")], out[R_FMCH, r.m("HAM_r")]
    upper = 1.0 if form == "original" else math.inf
    if offset > 0:
        # hip more extended than the reference: RF (a hip flexor) = gain * F_s * 0.01, HAM silent
        assert rf == pytest.approx(min(P["fmch_gain_RF"] * f_s * 0.01, upper), rel=1e-12) and rf > 0
        assert ham == 0.0
    else:
        # more flexed: HAM (a hip extensor) = gain * F_s * 0.01, RF silent
        assert ham == pytest.approx(min(P["fmch_gain_HAM"] * f_s * 0.01, upper), rel=1e-12) and ham > 0
        assert rf == 0.0
    # the swing leg's hip muscles get nothing
    assert out[R_FMCH, r.m("RF_l")] == 0.0 and out[R_FMCH, r.m("HAM_l")] == 0.0


@pytest.mark.parametrize("form", FORMS)
@pytest.mark.parametrize("roll", [-0.02, +0.02])
@pytest.mark.parametrize("stance_leg", ["l", "r"])
def test_lateral_balance_signs(make_cord, rig, form, roll, stance_leg):
    cord, r, a = quiet_cord(make_cord, rig, form)
    a[cord.afferent_layout.trunk_quat] = quat_wxyz(Rotation.from_euler("x", roll))
    out, sig, _ = run_constant(rig, cord, a, r.command(LEFT_STANCE if stance_leg == "l" else RIGHT_STANCE))
    hab, had = out[R_LAT, r.m(f"HAB_{stance_leg}")], out[R_LAT, r.m(f"HAD_{stance_leg}")]
    # roll < 0: left hip lower. In right stance that is the swing side dropping -> right HAB;
    # in left stance the stance side is the lower one -> left HAD. Mirrored for roll > 0.
    # The roll is constant, so its rate is 0 in both forms.
    swing_side_drops = (roll < 0) == (stance_leg == "r")
    if swing_side_drops:
        assert hab == pytest.approx(P["lat_trunk_kp_HAB"] * abs(roll), rel=1e-12) and had == 0.0
    else:
        assert had == pytest.approx(P["lat_trunk_kp_HAD"] * abs(roll), rel=1e-12) and hab == 0.0
    other = "l" if stance_leg == "r" else "r"
    assert out[R_LAT, r.m(f"HAB_{other}")] == 0.0 and out[R_LAT, r.m(f"HAD_{other}")] == 0.0


@pytest.mark.parametrize("stance_leg", ["l", "r"])
def test_lateral_balance_rate_paper_form(make_cord, rig, stance_leg):
    # paper form: phi_dot from the (delayed) angular velocity; upright trunk rolling at +0.1 rad/s
    # (right hip going down): right stance -> HAD_r = kd_HAD * 0.1; left stance (mirrored) -> HAB_l = kd_HAB * 0.1
    cord, r, a = quiet_cord(make_cord, rig, "paper")
    a[cord.afferent_layout.trunk_angvel] = (0.1, 0.0, 0.0)
    out, _, _ = run_constant(rig, cord, a, r.command(LEFT_STANCE if stance_leg == "l" else RIGHT_STANCE))
    if stance_leg == "r":
        assert out[R_LAT, r.m("HAD_r")] == pytest.approx(P["lat_trunk_kd_HAD"] * 0.1, rel=1e-12)
        assert out[R_LAT, r.m("HAB_r")] == 0.0
    else:
        assert out[R_LAT, r.m("HAB_l")] == pytest.approx(P["lat_trunk_kd_HAB"] * 0.1, rel=1e-12)
        assert out[R_LAT, r.m("HAD_l")] == 0.0


def test_lateral_balance_rate_original_form_is_a_filtered_derivative(make_cord, rig):
    # original form: the roll rate is the 15 ms filtered derivative of the undelayed roll (then
    # delayed 2.5 ms, and the roll itself 17.5 ms: MODEL_REFERENCE 4.2). For a ramp
    # phi = c t its discrete form (filters.py) settles at c * x / (exp(x) - 1), x = dt / T
    # (steady state of e_k = (1 - a)(e_{k-1} + c dt), e = u - y, a = 1 - exp(-x), d = e / T).
    cord = make_cord("original")
    r = rig(cord)
    c = 0.1                                              # rad/s
    dt, T = cord.tick_s, P.constants.trunk_roll_rate_filter_time_constant_s
    x = dt / T
    quat = cord.afferent_layout.trunk_quat

    def aff(t):
        a = r.afferent()
        a[quat] = quat_wxyz(Rotation.from_euler("x", c * max(t, 0) * dt))
        return a
    n = round(0.42 / dt)                                 # 28 filter time constants
    outs, sigs, _ = r.run(n, aff, lambda t: r.command(RIGHT_STANCE))
    rate = sigs[-1, 1, 4]
    assert rate == pytest.approx(c * x / math.expm1(x), rel=1e-9)
    phi = sigs[-1, 1, 3]
    roll_ticks = cord.afferent_delay_ticks[quat][0] + cord.cord_delay_ticks[0]
    assert roll_ticks == round(0.0175 / dt)
    assert phi == pytest.approx(c * (n - 1 - roll_ticks) * dt, rel=1e-12)
    # right stance, phi > 0 and rising: HAD_r = kp phi + kd phi_dot, HAB_r silent
    assert outs[-1, R_LAT, r.m("HAD_r")] == pytest.approx(P["lat_trunk_kp_HAD"] * phi + P["lat_trunk_kd_HAD"] * rate,
                                                          rel=1e-12)
    assert outs[-1, R_LAT, r.m("HAB_r")] == 0.0


def test_named_outputs_and_parameter_swap(make_cord, rig):
    cord, r, a = quiet_cord(make_cord, rig, "original")
    a[r.force("VAS_r")] = 200.0
    d = r.command(RIGHT_STANCE)
    cord.reset(a, d)
    cord.push_afferent(0, np.array([a] * 3))
    cord.push_descending(0, np.array([d] * 3))
    cord.step(0)
    named = cord.outputs
    assert set(named) == {"S_STR", "S_CL", "S_PKO", "S_FMCH", "S_lat", "total"}
    assert named["S_CL"]["VAS_r"] == pytest.approx(P["cl_gain_VAS"] * 200.0, rel=1e-15)
    assert (cord.output("S_CL") == cord.output_array[R_CL]).all()
    with pytest.raises(KeyError, match="unknown output 'S_XX'"):
        cord.output("S_XX")
    # a new set takes effect at the next step: doubled gain -> doubled output
    cord.set_parameters(P.replace(cl_gain_VAS=2 * P["cl_gain_VAS"]))
    cord.step(1)
    assert cord.outputs["S_CL"]["VAS_r"] == pytest.approx(2 * P["cl_gain_VAS"] * 200.0, rel=1e-15)
    # the optimizer's flat vector works too (order SpinalParameters.names)
    v = P.to_vector()
    v[P.names.index("cl_gain_VAS")] = 0.0
    cord.set_parameters(v)
    cord.step(2)
    assert cord.outputs["S_CL"]["VAS_r"] == 0.0 and cord.parameters["cl_gain_VAS"] == 0.0
    assert cord.stance == (False, True)
