"""The spinal cord core: stretch reflexes, stance reflex modules and their integration, for all
22 muscles, one compiled call per control tick. ROS-free.

    cord = SpinalCord(model_params, parameters=None, pathways=None, form="original")
    cord.reset(initial_afferent, initial_descending)   # what the delay lines return before t = 0
    cord.push_afferent(tick, sample)       # afferent sample (or a batch) generated at `tick`
    cord.push_descending(tick, command)    # descending command (or a batch) generated at `tick`
    stim = cord.step(tick)                 # stimulation (22,) generated at `tick`
    cord.ready_until()                     # last tick step() can compute from the inputs pushed

Timing. The cord owns its input delay lines (flexgait_common.delays.DelayLine): step(t) reads
afferent channel c as generated at t - d_c (d from the pathway table: muscle signals by their
muscle's joint group, joint signals by joint, trunk signals the trunk delay) and the descending
command as generated at t - d_desc. Stance or swing of a leg is the `phase` field of that
delayed command (0 = stance), so the stance modules switch at the tick the switch reaches
the spinal cord.

Forms (docs/SPINAL.md has the table): ``form="original"`` is the authors' Simulink model, with
which the published parameter values were optimized: 2.5 ms low-pass filters on l_ce, v_ce and
lambda and a 2.5 ms filtered derivative of lambda (the command's threshold_rate is not used),
5 ms low-pass on the FMCH hip angle and on the normalized leg load, a 15 ms filtered derivative
of the trunk roll, BFSH-length thresholds in knee overextension, basis stimulation in stance,
clips [0.01, 1] and [0.001, 1]; the stance modules' filters restart from their input when the
leg enters stance (MODEL_REFERENCE 13 item 4). ``form="paper"`` is eqs. 9-13 as printed: the
transport-delayed signals unfiltered, dlambda/dt from the command, leg load in newtons, knee-angle
thresholds (Song & Geyer), resting level h, no basis stimulation, limited only to the muscle
model's stimulation range. Joint angles are internal (Geyer) angles (flexgait_sim.angles).
"""
from __future__ import annotations

import math
import pathlib

import numpy as np

from flexgait_common.compiled import kernel
from flexgait_common.delays import DelayError, DelayLine, Pathways, gather_delayed
from flexgait_common.layout import LEGS, Layout, Named
from flexgait_common.packed_args import Pack, f64_1d, f64_2d, f64_3d, i64_1d, i64_2d
from flexgait_common.signals import AfferentLayout, DescendingLayout
from flexgait_sim.muscles import C_EPS, F_MAX, L_OPT, L_SLACK, MuscleSet, mtu_geometry, tendon_force_norm
from flexgait_sim.params import ModelParams, load_model

from .compliant_hip import compliant_hip, leg_torque, leg_torque_normalized
from .compliant_leg import compliant_leg, compliant_leg_lateral
from .filters import filtered_derivative, lpf_coefficient, lpf_update
from .integration import SPINAL_MUSCLES, integrate_original, integrate_paper
from .knee_overextension import knee_overextension
from .lateral_balance import MIRROR, lateral_balance, trunk_roll, trunk_roll_rate
from .parameters import GROUP_OFFSET, SpinalParameterError, SpinalParameters
from .stretch_reflex import stretch_reflex_original, stretch_reflex_paper

FORMS = ("original", "paper")
FORM_ORIGINAL, FORM_PAPER = 0, 1

# rows of the module-output array: stretch reflex, compliant leg (incl. its lateral HAB term),
# knee overextension, FMCH, lateral trunk balance, and the integrated stimulation
OUTPUT_NAMES = ("S_STR", "S_CL", "S_PKO", "S_FMCH", "S_lat", "total")
R_STR, R_CL, R_PKO, R_FMCH, R_LAT, R_TOTAL = range(6)
# columns of the per-leg signal array
LEG_SIGNAL_NAMES = ("stance", "leg_load", "hip_angle_rad", "trunk_roll_rad", "trunk_roll_rate_rad_s")
G_STANCE, G_LOAD, G_HIP, G_ROLL, G_ROLLRATE = range(5)

# slots of the muscle table M[leg, slot] (order of integration.SPINAL_MUSCLES) and joint table
_HAB, _HAD, _HFL, _GLU, _HAM, _RF, _VAS, _BFSH, _GAS, _SOL, _TA = (SPINAL_MUSCLES.index(m) for m in (
    "HAB", "HAD", "HFL", "GLU", "HAM", "RF", "VAS", "BFSH", "GAS", "SOL", "TA"))
SPINAL_JOINTS = ("hip_flex", "knee", "ankle")
_JHIP, _JKNEE, _JANKLE = 0, 1, 2
# constants vector C
(C_KL, C_KV, C_H, C_A_STR, C_T_STR, C_A_HIP, C_A_LOAD, C_A_ROLL, C_T_ROLL, C_LOAD_SCALE, C_MOD_LO, C_MOD_HI,
 C_OUT_LO, C_OUT_HI, C_FMCH_UPPER, C_MIRROR_L, C_MIRROR_R, C_EPS_REF) = range(18)
# offsets vector O: afferent l_ce, v_ce, force, phi, trunk_quat, trunk_angvel; descending threshold,
# threshold_rate, hip_ref, phase
O_LCE, O_VCE, O_F, O_PHI, O_QUAT, O_ANGVEL, O_LAM, O_LAMDOT, O_HIPREF, O_PHASE = range(10)
# group offsets PI into the parameter vector
PI_BASIS, PI_CL, PI_CLLAT, PI_PKO, PI_FMCH, PI_LAT = range(6)
# kernel return codes
ERR_NONE, ERR_PHASE, ERR_NONFINITE = 0, 1, 2


# channels of the cord's own transport delays XD: trunk roll, roll rate per leg (original form),
# BFSH fibre length per leg, roll rate (paper form)
D_ROLL, D_RATE, D_BFSH, D_RATE_PAPER = 0, 1, 3, 5
D_CHANNELS = 6


@kernel(inline="always")
def _delayed(XD, DD, k, c):
    """Channel c of XD as written at tick k - DD[c]; 0 before that tick (a transport delay's output
    until its delay has elapsed, MODEL_REFERENCE 13 item 3)."""
    j = k - DD[c]
    if j < 0:
        return 0.0
    return XD[j % XD.shape[0], c]


@kernel
def _spinal_tick(aff, desc, P, PI, C, O, M, J, G, MP, PJ, PM, PP, l_mtu, r_tau, XS, XL, FL, XD, DD, form, out, sig):
    """One tick of the whole cord from the delayed afferent sample ``aff`` and command ``desc``.

    XS[3, n]: low-pass states of l_ce, v_ce, lambda (original form); XL[3, 2]: per leg the
    low-pass states of the FMCH hip angle and leg load and of the trunk roll (for its filtered
    derivative); FL = [started, stance_l, stance_r, ticks stepped]; XD[capacity, D_CHANNELS] the
    cord's own transport delays (DD: their delays in ticks, beyond the afferent link). Writes ``out``
    (OUTPUT_NAMES x muscles) and ``sig`` (legs x LEG_SIGNAL_NAMES); returns an ERR_* code.
    """
    n = out.shape[1]
    original = form == 0
    first = FL[0] == 0
    # --- generic stretch reflex, every muscle (section 4.1)
    for i in range(n):
        l = aff[O[O_LCE] + i]
        v = aff[O[O_VCE] + i]
        lam = desc[O[O_LAM] + i]
        if original:
            if first:                       # filters start at their input (section 13 item 2)
                XS[0, i] = l
                XS[1, i] = v
                XS[2, i] = lam
            else:
                XS[0, i] = lpf_update(XS[0, i], l, C[C_A_STR])
                XS[1, i] = lpf_update(XS[1, i], v, C[C_A_STR])
                XS[2, i] = lpf_update(XS[2, i], lam, C[C_A_STR])
            lamdot = filtered_derivative(lam, XS[2, i], C[C_T_STR])
            out[R_STR, i] = stretch_reflex_original(XS[0, i], XS[1, i], XS[2, i], lamdot, C[C_KL], C[C_KV])
        else:
            out[R_STR, i] = stretch_reflex_paper(l, v, lam, desc[O[O_LAMDOT] + i], C[C_KL], C[C_KV], C[C_H])
        for r in range(R_CL, R_TOTAL):
            out[r, i] = 0.0
    FL[0] = 1
    # --- shared inputs of the stance modules: moment arms at the delayed joint angles, trunk roll
    mtu_geometry(aff[O[O_PHI]:], MP, PJ, PM, PP, l_mtu, r_tau)   # reads phi[joint channel] only
    q = O[O_QUAT]
    roll_now = trunk_roll(aff[q], aff[q + 1], aff[q + 2], aff[q + 3])
    kt = FL[3]                                  # ticks stepped since reset
    FL[3] = kt + 1
    row = kt % XD.shape[0]
    XD[row, D_ROLL] = roll_now
    roll = _delayed(XD, DD, kt, D_ROLL)          # the roll the lateral balance reads
    roll_rate = 0.0
    if not original:
        w = O[O_ANGVEL]
        XD[row, D_RATE_PAPER] = trunk_roll_rate(aff[q], aff[q + 1], aff[q + 2], aff[q + 3], aff[w], aff[w + 1],
                                                aff[w + 2])
        roll_rate = _delayed(XD, DD, kt, D_RATE_PAPER)
    for leg in range(2):                        # written below for a stance leg; 0 while it swings
        XD[row, D_RATE + leg] = 0.0
        XD[row, D_BFSH + leg] = aff[O[O_LCE] + M[leg, _BFSH]] / MP[M[leg, _BFSH], L_OPT]
    err = ERR_NONE
    for leg in range(2):
        ph = desc[O[O_PHASE] + leg]
        if not (ph == 0.0 or ph == 1.0 or ph == 2.0):
            err = ERR_PHASE
        stance = ph == 0.0
        entering = stance and FL[1 + leg] == 0
        FL[1 + leg] = 1 if stance else 0
        for k in range(sig.shape[1]):
            sig[leg, k] = 0.0
        if not stance:
            continue                        # stance modules output 0 in swing (section 4.2)
        m = M[leg]
        F = O[O_F]
        # compliant leg and its lateral counterpart
        s_glu, s_vas, s_sol = compliant_leg(aff[F + m[_GLU]], aff[F + m[_VAS]], aff[F + m[_SOL]],
                                            P[PI[PI_CL]], P[PI[PI_CL] + 1], P[PI[PI_CL] + 2])
        out[R_CL, m[_GLU]] = s_glu
        out[R_CL, m[_VAS]] = s_vas
        out[R_CL, m[_SOL]] = s_sol
        out[R_CL, m[_HAB]] = compliant_leg_lateral(aff[F + m[_HAB]], P[PI[PI_CLLAT]])
        # knee overextension: BFSH fibre length (original) or knee angle (paper)
        if original:
            x = _delayed(XD, DD, kt, D_BFSH + leg)     # l_ce,BFSH / l_opt, delays.mid (section 4.2)
        else:
            x = aff[O[O_PHI] + J[leg, _JKNEE]]
        k0 = PI[PI_PKO]
        s_ham, s_vas2, s_bfsh, s_gas = knee_overextension(aff[F + m[_HAM]], x, aff[F + m[_GAS]], P[k0], P[k0 + 1],
                                                          P[k0 + 2], P[k0 + 3], P[k0 + 4], P[k0 + 5])
        out[R_PKO, m[_HAM]] = s_ham
        out[R_PKO, m[_VAS]] = s_vas2
        out[R_PKO, m[_BFSH]] = s_bfsh
        out[R_PKO, m[_GAS]] = s_gas
        # force-modulated compliant hip
        iv, isol = m[_VAS], m[_SOL]
        r_vas, r_sol = r_tau[iv, G[0]], r_tau[isol, G[1]]
        theta = aff[O[O_PHI] + J[leg, _JHIP]]
        if original:
            # the original's leg load reads the muscle model's current forces, its only lag the 5 ms
            # low-pass (MODEL_REFERENCE 3.4, 4.5): the tendon forces at the spindle-delayed l_ce and
            # joint angles (one tick), not the force afferents of the compliant-leg loops (5/10 ms)
            f_vas = MP[iv, F_MAX] * tendon_force_norm(l_mtu[iv] - aff[O[O_LCE] + iv], MP[iv, L_SLACK], C[C_EPS_REF])
            f_sol = MP[isol, F_MAX] * tendon_force_norm(l_mtu[isol] - aff[O[O_LCE] + isol], MP[isol, L_SLACK], C[C_EPS_REF])
            load = leg_torque_normalized(f_vas, f_sol, r_vas, r_sol, MP[iv, F_MAX], MP[isol, F_MAX])
            if entering:                    # an enabled subsystem restarts from its input
                XL[0, leg] = theta
                XL[1, leg] = load
            else:
                XL[0, leg] = lpf_update(XL[0, leg], theta, C[C_A_HIP])
                XL[1, leg] = lpf_update(XL[1, leg], load, C[C_A_LOAD])
            theta = XL[0, leg]
            f_s = XL[1, leg] / C[C_LOAD_SCALE]
        else:
            f_s = leg_torque(aff[F + iv], aff[F + isol], r_vas, r_sol) / C[C_LOAD_SCALE]
        s_rf, s_ham2 = compliant_hip(f_s, theta, desc[O[O_HIPREF] + leg], P[PI[PI_FMCH]], P[PI[PI_FMCH] + 1],
                                     C[C_FMCH_UPPER])
        out[R_FMCH, m[_RF]] = s_rf
        out[R_FMCH, m[_HAM]] = s_ham2
        # lateral trunk balance, roll mirrored for the left leg
        mirror = C[C_MIRROR_L + leg]
        phi = mirror * roll
        if original:
            # the rate: a filtered derivative of the undelayed roll, then delays.short (section 4.2)
            phi_now = mirror * roll_now
            if entering:
                XL[2, leg] = phi_now        # filtered derivative restarts at 0
            else:
                XL[2, leg] = lpf_update(XL[2, leg], phi_now, C[C_A_ROLL])
            XD[row, D_RATE + leg] = filtered_derivative(phi_now, XL[2, leg], C[C_T_ROLL])
            phid = _delayed(XD, DD, kt, D_RATE + leg)
        else:
            phid = mirror * roll_rate
        k0 = PI[PI_LAT]
        s_hab, s_had = lateral_balance(phi, phid, P[k0], P[k0 + 1], P[k0 + 2], P[k0 + 3])
        out[R_LAT, m[_HAB]] = s_hab
        out[R_LAT, m[_HAD]] = s_had
        sig[leg, G_STANCE] = 1.0
        sig[leg, G_LOAD] = f_s
        sig[leg, G_HIP] = theta
        sig[leg, G_ROLL] = phi
        sig[leg, G_ROLLRATE] = phid
    # --- integration (section 4.3)
    for leg in range(2):
        stance = FL[1 + leg] == 1
        for k in range(M.shape[1]):
            i = M[leg, k]
            s_mod = out[R_CL, i] + out[R_PKO, i] + out[R_FMCH, i] + out[R_LAT, i]
            if original:
                s = integrate_original(out[R_STR, i], s_mod, P[PI[PI_BASIS] + k], stance, C[C_MOD_LO], C[C_MOD_HI],
                                       C[C_OUT_LO], C[C_OUT_HI])
            else:
                s = integrate_paper(out[R_STR, i], s_mod, stance, C[C_OUT_LO], C[C_OUT_HI])
            if not math.isfinite(s) and err == ERR_NONE:
                err = ERR_NONFINITE
            out[R_TOTAL, i] = s
    return err


# dtype and dimensions of the arrays the packed step reads: both delay lines' ring, tick_of_row,
# delays and initial (afferent, then descending), then _spinal_tick's array arguments in order
_F, _I = np.float64, np.int64
_STEP_SPEC = ((_F, 2), (_I, 1), (_I, 1), (_F, 1), (_F, 2), (_I, 1), (_I, 1), (_F, 1),
              (_F, 1), (_F, 1), (_F, 1), (_I, 1), (_F, 1), (_I, 1), (_I, 2), (_I, 2), (_I, 1),  # aff desc P PI C O M J G
              (_F, 2), (_I, 2), (_I, 2), (_F, 3), (_F, 1), (_F, 2),                           # MP PJ PM PP l_mtu r_tau
              (_F, 2), (_F, 2), (_I, 1), (_F, 2), (_I, 1), (_F, 2), (_F, 2))                   # XS XL FL XD DD out sig


@kernel
def spinal_step(P, tick, form):
    """Both delayed reads and _spinal_tick in one call on the arrays of the pack ``P``
    (packed_args); returns -1 if a delayed input is missing (nothing computed), else the ERR_* code."""
    aff, desc = f64_1d(P, 8), f64_1d(P, 9)
    if not gather_delayed(f64_2d(P, 0), i64_1d(P, 1), i64_1d(P, 2), tick, f64_1d(P, 3), aff):
        return -1
    if not gather_delayed(f64_2d(P, 4), i64_1d(P, 5), i64_1d(P, 6), tick, f64_1d(P, 7), desc):
        return -1
    return _spinal_tick(aff, desc, f64_1d(P, 10), i64_1d(P, 11), f64_1d(P, 12), i64_1d(P, 13), i64_2d(P, 14),
                        i64_2d(P, 15), i64_1d(P, 16), f64_2d(P, 17), i64_2d(P, 18), i64_2d(P, 19), f64_3d(P, 20),
                        f64_1d(P, 21), f64_2d(P, 22), f64_2d(P, 23), f64_2d(P, 24), i64_1d(P, 25),
                        f64_2d(P, 26), i64_1d(P, 27), form, f64_2d(P, 28), f64_2d(P, 29))


class SpinalCord:
    """The spinal cord of both legs (ROS-free); see the module docstring for the timing rules."""

    def __init__(self, model_params: ModelParams | str | pathlib.Path | None = None,
                 parameters: SpinalParameters | str | pathlib.Path | None = None,
                 pathways: Pathways | str | pathlib.Path | None = None, form: str = "original", *,
                 buffer_ticks: int = 256):
        """``model_params``: the body model (default: the shipped human_3d); ``parameters``: a spinal
        parameter set or its name/path (default: reference); ``pathways``: the delay table (default:
        the shipped one); ``form``: "original" or "paper"; ``buffer_ticks``: how far ahead of step()
        inputs may be pushed."""
        if form not in FORMS:
            raise ValueError(f"form: '{form}' is not a form of the spinal cord; allowed: {', '.join(FORMS)}")
        if not isinstance(model_params, ModelParams):
            model_params = load_model(model_params or "human_3d")
        if not isinstance(pathways, Pathways):
            pathways = Pathways.load(pathways)
        if isinstance(buffer_ticks, bool) or not isinstance(buffer_ticks, int) or buffer_ticks < 1:
            raise ValueError(f"buffer_ticks: expected an integer >= 1, got {buffer_ticks!r}")
        self.form = form
        self._form_code = FORMS.index(form)
        self.model_params = model_params
        self.pathways = pathways
        self.tick_s = float(pathways.tick_s)
        self.layout = lay = Layout.from_params(model_params)
        self.afferent_layout = al = AfferentLayout(lay)
        self.descending_layout = dl = DescendingLayout(lay)
        self.muscles = MuscleSet(model_params)
        missing = [m for m in SPINAL_MUSCLES if m not in lay.muscle_types]
        extra = [m for m in lay.muscle_types if m not in SPINAL_MUSCLES]
        if missing or extra:
            raise ValueError(f"model '{model_params.name}': the spinal cord needs exactly the muscles "
                             f"{', '.join(SPINAL_MUSCLES)} per leg; missing {missing}, unknown {extra}")
        missing_j = [j for j in SPINAL_JOINTS if j not in lay.joint_types]
        if missing_j:
            raise ValueError(f"model '{model_params.name}': the spinal cord needs the joints {SPINAL_JOINTS}; "
                             f"missing {missing_j}")
        self._M = np.array([[lay.muscle(f"{m}_{leg}") for m in SPINAL_MUSCLES] for leg in LEGS], dtype=np.int64)
        self._J = np.array([[lay.joint(f"{j}_{leg}") for j in SPINAL_JOINTS] for leg in LEGS], dtype=np.int64)
        self._G = np.array([self._pair(self._M[0, _VAS], self._J[0, _JKNEE], "VAS", "knee"),
                            self._pair(self._M[0, _SOL], self._J[0, _JANKLE], "SOL", "ankle")], dtype=np.int64)
        for leg in range(1, len(LEGS)):
            if (self._pair(self._M[leg, _VAS], self._J[leg, _JKNEE], "VAS", "knee") != self._G[0]
                    or self._pair(self._M[leg, _SOL], self._J[leg, _JANKLE], "SOL", "ankle") != self._G[1]):
                raise ValueError("the VAS/SOL moment-arm pairs differ between the legs")
        self._O = np.array([al.l_ce.start, al.v_ce.start, al.force.start, al.phi.start, al.trunk_quat.start,
                            al.trunk_angvel.start, dl.threshold.start, dl.threshold_rate.start, dl.hip_ref.start,
                            dl.phase.start], dtype=np.int64)
        self._PI = np.array([GROUP_OFFSET[g] for g in ("basis_stim", "compliant_leg", "compliant_leg_lateral",
                                                       "knee_overextension", "compliant_hip", "lateral_balance")],
                            dtype=np.int64)
        # delay lines; capacity: the largest delay plus how far ahead inputs may be pushed
        self.afferent_delay_ticks = pathways.afferent_ticks(al)
        self.descending_delay_ticks = int(pathways.descending_ticks)
        self._aff = DelayLine(al.size, self.afferent_delay_ticks,
                              capacity=int(self.afferent_delay_ticks.max()) + buffer_ticks + 1)
        self._desc = DelayLine(dl.size, self.descending_delay_ticks,
                               capacity=self.descending_delay_ticks + buffer_ticks + 1)
        n = lay.n_muscles
        self._aff_buf = np.zeros(al.size)
        self._desc_buf = np.zeros(dl.size)
        self._l_mtu = np.zeros(n)
        self._r_tau = np.zeros((n, 2))
        self._XS = np.zeros((3, n))
        self._XL = np.zeros((3, len(LEGS)))
        self._FL = np.zeros(2 + len(LEGS), dtype=np.int64)
        # the cord's own transport delays (pathways cord_delays_s), beyond the link each signal takes
        ticks = self.afferent_delay_ticks
        link_quat, link_lce = int(ticks[al.trunk_quat.start]), int(ticks[al.l_ce.start + self._M[0, _BFSH]])
        own = {D_ROLL: pathways.ticks(pathways.cord_delay_s("trunk_roll"), "cord_delays_s.trunk_roll") - link_quat,
               D_RATE: pathways.ticks(pathways.cord_delay_s("trunk_roll_rate"), "cord_delays_s.trunk_roll_rate")
               - link_quat,
               D_BFSH: pathways.ticks(pathways.cord_delay_s("bfsh_length"), "cord_delays_s.bfsh_length") - link_lce}
        for c, d in own.items():
            if d < 0:
                raise ValueError(f"pathway table: a cord delay is shorter than the afferent link its signal takes "
                                 f"({d} ticks)")
        self._DD = np.array([own[D_ROLL], own[D_RATE], own[D_RATE], own[D_BFSH], own[D_BFSH], own[D_ROLL]],
                            dtype=np.int64)
        self.cord_delay_ticks = self._DD
        self._XD = np.zeros((int(self._DD.max()) + 1, D_CHANNELS))
        self._out = np.zeros((len(OUTPUT_NAMES), n))
        self._sig = np.zeros((len(LEGS), len(LEG_SIGNAL_NAMES)))
        self._P = np.zeros(len(SpinalParameters.names))
        self._C = np.zeros(18)
        mc = model_params.section("muscle_constants")
        self._muscle_range = (float(mc["min_stimulation"]), float(mc["max_stimulation"]))
        self.parameters: SpinalParameters | None = None
        self.set_parameters(parameters if isinstance(parameters, SpinalParameters)
                            else SpinalParameters.load(parameters or "reference"))
        self._next_tick = None      # None until reset()
        self.last_tick = -1
        # the step kernel's arrays (all updated in place, never rebound), packed once
        ms, a, d = self.muscles, self._aff, self._desc
        self._pack = Pack((a.ring, a.tick_of_row, a.delays, a.initial, d.ring, d.tick_of_row, d.delays, d.initial,
                           self._aff_buf, self._desc_buf, self._P, self._PI, self._C, self._O, self._M, self._J,
                           self._G, ms.MP, ms.PJ, ms.PM, ms.PP, self._l_mtu, self._r_tau, self._XS, self._XL,
                           self._FL, self._XD, self._DD, self._out, self._sig), _STEP_SPEC)

    def _pair(self, muscle: int, joint: int, mname: str, jname: str) -> int:
        for k in range(2):
            if self.muscles.PJ[muscle, k] == joint:
                return k
        raise ValueError(f"model: muscle {mname} has no moment arm at the {jname} (needed for the FMCH leg load)")

    # ------------------------------------------------------------------ parameters
    def set_parameters(self, p) -> None:
        """Swap the spinal parameter set (a SpinalParameters, or a vector in its ``names`` order).

        Takes effect at the next step(); filter states and delay lines are kept.
        """
        if not isinstance(p, SpinalParameters):
            if self.parameters is None:
                raise TypeError("set_parameters: the first parameter set must be a SpinalParameters")
            p = self.parameters.from_vector(p)
        c = p.constants
        if self.form == "original" and c.h != 0.0:
            raise SpinalParameterError(f"parameter set '{p.name}': stretch_reflex.h = {c.h!r}, but the original form "
                                       f"has no resting level; use h: 0.0 or form='paper'")
        dt = self.tick_s
        C = self._C
        C[C_KL], C[C_KV], C[C_H] = c.K_l_per_m, c.K_v_s_per_m, c.h
        C[C_A_STR] = lpf_coefficient(dt, c.stretch_filter_time_constant_s)
        C[C_T_STR] = c.stretch_filter_time_constant_s
        C[C_A_HIP] = lpf_coefficient(dt, c.fmch_hip_angle_filter_time_constant_s)
        C[C_A_LOAD] = lpf_coefficient(dt, c.leg_load_filter_time_constant_s)
        C[C_A_ROLL] = lpf_coefficient(dt, c.trunk_roll_rate_filter_time_constant_s)
        C[C_T_ROLL] = c.trunk_roll_rate_filter_time_constant_s
        C[C_LOAD_SCALE] = c.torque_to_force_m
        C[C_MOD_LO], C[C_MOD_HI] = c.stance_module_clip
        if self.form == "original":
            C[C_OUT_LO], C[C_OUT_HI] = c.output_clip
            C[C_FMCH_UPPER] = 1.0
        else:
            C[C_OUT_LO], C[C_OUT_HI] = self._muscle_range
            C[C_FMCH_UPPER] = np.inf
        C[C_MIRROR_L], C[C_MIRROR_R] = MIRROR
        C[C_EPS_REF] = self.muscles.C[C_EPS]     # tendon reference strain (the leg load's forces)
        self._P[:] = p.to_vector()
        self.parameters = p

    # ------------------------------------------------------------------ state
    def reset(self, initial_afferent, initial_descending) -> None:
        """Start a run at tick 0: the delay lines return these samples for inputs generated before t = 0
        (the body at rest in its initial state; the planner's initial command); filters restart."""
        a = np.asarray(initial_afferent, dtype=float)
        d = np.asarray(initial_descending, dtype=float)
        if a.shape != (self.afferent_layout.size,):
            raise ValueError(f"initial_afferent: expected an afferent sample of {self.afferent_layout.size} values "
                             f"(flexgait_common.signals.AfferentLayout), got shape {a.shape}")
        if d.shape != (self.descending_layout.size,):
            raise ValueError(f"initial_descending: expected a descending command of {self.descending_layout.size} "
                             f"values (flexgait_common.signals.DescendingLayout), got shape {d.shape}")
        self._check_phase(d[self.descending_layout.phase], "initial_descending")
        self._aff.initial[:] = a
        self._desc.initial[:] = d
        self._aff.reset()
        self._desc.reset()
        self._XS[:] = 0.0
        self._XL[:] = 0.0
        self._FL[:] = 0
        self._XD[:] = 0.0
        self._out[:] = 0.0
        self._sig[:] = 0.0
        self._next_tick = 0
        self.last_tick = -1

    @staticmethod
    def _check_phase(phase, where: str) -> None:
        ok = (phase == 0) | (phase == 1) | (phase == 2)
        if not np.all(ok):
            raise ValueError(f"{where}: leg phase must be 0 (stance), 1 (early swing) or 2 (late swing) per leg, "
                             f"got {np.asarray(phase).tolist()}")

    def _require_reset(self) -> int:
        if self._next_tick is None:
            raise RuntimeError("SpinalCord: call reset(initial_afferent, initial_descending) before feeding it")
        return self._next_tick

    def _push(self, line: DelayLine, width: int, what: str, tick: int, sample) -> None:
        nxt = self._require_reset()
        s = np.asarray(sample, dtype=float)
        if s.ndim == 1:
            if s.shape[0] != width:
                raise ValueError(f"push_{what}: expected {width} values per sample, got {s.shape[0]}")
            last = tick
        elif s.ndim == 2 and s.shape[1] == width:
            last = tick + s.shape[0] - 1
        else:
            raise ValueError(f"push_{what}: expected a sample ({width},) or a batch (n, {width}), got shape {s.shape}")
        # a sample still to be read (tick >= next step - largest delay) must not be overwritten
        if last >= nxt - line.max_delay + line.capacity:
            raise DelayError(f"push_{what}: tick {last} is too far ahead of the cord's next step ({nxt}); at most "
                             f"{line.capacity - line.max_delay - 1} ticks ahead fit (SpinalCord buffer_ticks)")
        if s.ndim == 1:
            line.push(tick, s)
        else:
            line.push_batch(tick, s)

    def push_afferent(self, tick: int, sample) -> None:
        """Store the afferent sample generated at ``tick`` (or a batch (n, size) from ``tick`` on)."""
        self._push(self._aff, self.afferent_layout.size, "afferent", tick, sample)

    def push_descending(self, tick: int, command) -> None:
        """Store the descending command generated at ``tick`` (or a batch (n, size) from ``tick`` on)."""
        self._push(self._desc, self.descending_layout.size, "descending", tick, command)

    def ready_until(self) -> int:
        """The last tick step() can compute with the inputs pushed so far."""
        self._require_reset()
        return min(self._aff.readable_until(), self._desc.readable_until())

    def step(self, tick: int, out: np.ndarray | None = None) -> np.ndarray:
        """The stimulation (n_muscles,) generated at ``tick``; ticks must be consecutive from 0.

        Returns a new array, or writes into ``out`` and returns it.
        """
        nxt = self._require_reset()
        if tick != nxt:
            raise ValueError(f"step: ticks must be consecutive; expected tick {nxt}, got {tick}")
        err = spinal_step(self._pack.P, tick, self._form_code)
        if err < 0:    # nothing computed: the tick can be stepped again once its inputs are in
            self._fail(err, tick)
        self._next_tick = nxt + 1
        self.last_tick = tick
        if err:
            self._fail(err, tick)
        if out is None:
            return self._out[R_TOTAL].copy()
        out[:] = self._out[R_TOTAL]
        return out

    def _fail(self, err: int, tick: int):
        """Raise the error of a step kernel's code ``err`` (non-zero) at ``tick``."""
        if err < 0:    # a delayed input is missing: the delay lines' own read says which
            self._aff.read(tick, self._aff_buf)
            self._desc.read(tick, self._desc_buf)
        self._raise(err, tick)

    def _raise(self, err: int, tick: int):
        if err == ERR_PHASE:
            self._check_phase(self._desc_buf[self.descending_layout.phase],
                              f"descending command read at tick {tick}")
        bad = [self.layout.muscles[i] for i in np.flatnonzero(~np.isfinite(self._out[R_TOTAL]))]
        raise ValueError(f"step {tick}: non-finite stimulation for {', '.join(bad)}; an input read at this tick "
                         f"(afferent l_ce, v_ce, force, phi, trunk_quat/angvel; descending threshold, hip_ref) "
                         f"is not finite")

    # ------------------------------------------------------------------ the compiled step
    # (what the fused in-process loop hands spinal_step, and the delay lines it feeds)
    @property
    def step_pack(self) -> np.ndarray:
        """spinal_step's pack of the cord's arrays."""
        return self._pack.P

    @property
    def form_code(self) -> int:
        """spinal_step's ``form`` argument (FORM_ORIGINAL or FORM_PAPER)."""
        return self._form_code

    @property
    def stimulation(self) -> np.ndarray:
        """The last step's stimulation (the module outputs' total row; the array spinal_step writes)."""
        return self._out[R_TOTAL]

    @property
    def afferent_line(self) -> DelayLine:
        """The afferent delay line step() reads."""
        return self._aff

    @property
    def descending_line(self) -> DelayLine:
        """The descending delay line step() reads."""
        return self._desc

    def stepped_to(self, tick: int) -> None:
        """Record that ``tick`` was the last tick stepped (by spinal_step outside step())."""
        self._next_tick = tick + 1
        self.last_tick = tick

    def raise_step_error(self, err: int, tick: int):
        """Raise what step() raises for spinal_step's non-zero code ``err`` at ``tick``."""
        self._fail(err, tick)

    # ------------------------------------------------------------------ reading
    @property
    def outputs(self) -> dict[str, Named]:
        """The last tick's module outputs by name (OUTPUT_NAMES), each a named view over the muscles."""
        return {name: Named(self.layout.muscles, self._out[k].copy()) for k, name in enumerate(OUTPUT_NAMES)}

    def output(self, name: str) -> np.ndarray:
        """One row of the last tick's module outputs (a copy), e.g. ``output('S_CL')``."""
        try:
            return self._out[OUTPUT_NAMES.index(name)].copy()
        except ValueError:
            raise KeyError(f"unknown output '{name}'; known: {', '.join(OUTPUT_NAMES)}") from None

    @property
    def output_array(self) -> np.ndarray:
        """All module outputs of the last tick, (len(OUTPUT_NAMES), n_muscles), read-only view."""
        v = self._out.view()
        v.flags.writeable = False
        return v

    @property
    def leg_signals(self) -> dict[str, np.ndarray]:
        """Per leg (left, right) the signals the stance modules used in the last tick (0 in swing):
        stance flag, leg load F_s, hip angle [rad], mirrored trunk roll [rad] and its rate [rad/s]."""
        return {name: self._sig[:, k].copy() for k, name in enumerate(LEG_SIGNAL_NAMES)}

    @property
    def stance(self) -> tuple[bool, bool]:
        """Whether each leg (left, right) was in stance at the last step."""
        return bool(self._FL[1]), bool(self._FL[2])
