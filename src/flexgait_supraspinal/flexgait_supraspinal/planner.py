"""The supraspinal planner core (ROS-free): from ascending signals and the high-level control
parameters to descending commands (paper sections 2.1-2.2; MODEL_REFERENCE section 5).

    planner = Supraspinal(model_params)
    command0 = planner.reset(initial_afferent)      # the command in force before any input
    planner.push_afferent(tick, sample)             # ascending pathway, delayed on read
    command = planner.step(tick)                    # descending vector (DescendingLayout) at tick
    planner.set_control(control_parameters)         # takes effect at the next step

Per step, with inputs delayed by the ascending pathway:
  * the gait state machine (fsm.py) decides which leg swings and whether early or late;
  * swing leg: targets from the control parameters plus balance feedback (paper eq. 4),
    100 ms filtered for hip pitch and roll; a minimal-jerk plan per DoF (minjerk.py) gives the
    desired accelerations; swing inverse dynamics on the internal model (internal_model.py);
  * stance leg: a constant forward trunk acceleration a_x through the stance chain's Jacobian and
    mass matrix (eqs. 1-3, 5), 10 ms filtered with its state limited to +-150 N m;
  * torques -> muscle forces (force sharing, eq. 6) -> desired stimulation (Hill inversion,
    eq. 7) -> stretch-reflex thresholds lambda (eq. 8, flexgait_spinal.stretch_reflex);
  * the stance hip reference theta0 and each leg's phase go down with lambda and d lambda/dt.
The heavy part (internal models, force sharing, inversion) runs every ``planner_period_s``
and at every phase switch; the state machine runs every tick. Between heavy ticks the command
is held.
"""
from __future__ import annotations

import math

import numpy as np

from flexgait_common.atomics import padded_zeros
from flexgait_common.compiled import kernel
from flexgait_common.delays import DelayLine, Pathways, gather_delayed
from flexgait_common.layout import LEFT, RIGHT, Layout
from flexgait_common.packed_args import SLOT, Pack, f64_1d, f64_2d, i32_1d, i64_1d
from flexgait_common.signals import AfferentLayout, DescendingLayout
from flexgait_sim.mujoco_native import (MJ_COM_POS, MJ_FULL_M, MJ_INVERSE, MJ_JAC_SITE, MJ_KINEMATICS, MJ_MAKE_M, address,
                                        call_full_m, call_jac_site, call_model_data, function_table)
from flexgait_sim.muscles import C_ECC, C_K, C_N, C_RES, C_W, MuscleSet, force_length, force_velocity
from flexgait_sim.params import ModelParams, load_model
from flexgait_spinal.parameters import SpinalParameters
from flexgait_spinal.stretch_reflex import threshold_from_stimulation

from .control_parameters import ControlParameters
from .force_sharing import ForceSharing, ForceSharingError, _leg_forces_network
from .fsm import S0, S1, S2, S3, GaitStateMachine, next_state
from .internal_model import StanceChain, SwingModel
from .minjerk import minjerk_step
from .planner_parameters import PlannerParameters

# DoF order of the swing plan: hip pitch, hip roll, knee, ankle (= the leg's joint order)
HIP, ROLL, KNEE, ANKLE = 0, 1, 2, 3


def lpf_alpha(dt: float, T: float) -> float:
    """Exact discretization of y' = (u - y)/T over a step dt with u held: y += alpha (u - y)."""
    return 1.0 - math.exp(-dt / T)


@kernel
def _pose_leg(qpos, a, O, leg, qadr, sign, offset):
    """Write a swing model's trunk pose and one leg's hinge angles from an afferent sample."""
    for k in range(3):
        qpos[k] = a[O[8] + k]
    for k in range(4):
        qpos[3 + k] = a[O[9] + k]
    for j in range(4):
        qpos[qadr[j]] = (a[O[3] + 4 * leg + j] - offset[j]) * sign[j]


@kernel
def _swing_plan(a, O, sw, jsw, jst, early, first, st_ankle, st_foot_xmat, phi_f, phidot_f, Rhf, targ_f, coef, acc,
                par, qdd, bal, sw_qpos, sw_qvel, sw_qacc, sw_qadr, sw_dadr, sw_sign, sw_offset, ch_qpos, ch_adr,
                st_sign, st_offset):
    """Heading frame, balance signals, swing targets (paper eq. 4), their filters, the minimal-jerk
    plans and the inputs of the two internal models, for one heavy planner tick.

    par = [dt, k_sensor, k_heading, k_target, cd, cv, cd_lat, cv_lat, target_lat, swh, swk, swa,
           T_hk, T_ar, zero_acc, freeze, textbook, acc_limit]
    bal (out) = [d, v, d_lat, v_lat, phi_sag, phi_lat, foot_pitch]
    """
    dt = par[0]
    o_phi, o_phidot, o_phiddot = O[3], O[4], O[5]
    o_tp, o_tq, o_tv = O[8], O[9], O[10]
    # 10 ms sensor filters of the inverse models (both legs)
    for j in range(8):
        if first:
            phi_f[j] = a[o_phi + j]
            phidot_f[j] = a[o_phidot + j]
        else:
            phi_f[j] += par[1] * (a[o_phi + j] - phi_f[j])
            phidot_f[j] += par[1] * (a[o_phidot + j] - phidot_f[j])
    w, x, y, z = a[o_tq], a[o_tq + 1], a[o_tq + 2], a[o_tq + 3]
    # trunk axes: y (hips, pointing left) and z (hip midpoint -> trunk reference)
    ry0, ry1, ry2 = 2 * (x * y - w * z), 1 - 2 * (x * x + z * z), 2 * (y * z + w * x)
    rz0, rz1, rz2 = 2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)
    n0, n1, n2 = -ry0, -ry1, -ry2                 # left hip -> right hip
    nh = math.sqrt(n0 * n0 + n1 * n1)
    if nh == 0.0:
        nh = 1.0
    r0, r1 = n0 / nh, n1 / nh                    # right (horizontal)
    f0, f1 = -r1, r0                             # forward = up x right
    # heading axes (forward, left, up) as columns, filtered element-wise
    Rh = np.empty((3, 3))
    Rh[0, 0], Rh[1, 0], Rh[2, 0] = f0, f1, 0.0
    Rh[0, 1], Rh[1, 1], Rh[2, 1] = -r0, -r1, 0.0
    Rh[0, 2], Rh[1, 2], Rh[2, 2] = 0.0, 0.0, 1.0
    for i in range(3):
        for j in range(3):
            if first:
                Rhf[i, j] = Rh[i, j]
            else:
                Rhf[i, j] += par[2] * (Rh[i, j] - Rhf[i, j])
    phi_sag = -math.atan2(rz0 * f0 + rz1 * f1, rz2)     # < 0 leaning forward
    phi_lat = math.atan2(-n2, nh)                        # > 0 right hip lower
    dx, dy = st_ankle[0] - a[o_tp], st_ankle[1] - a[o_tp + 1]
    d = dx * f0 + dy * f1
    v = a[o_tv] * f0 + a[o_tv + 1] * f1
    d_lat = dx * r0 + dy * r1
    v_lat = a[o_tv] * r0 + a[o_tv + 1] * r1
    cd, cv, cdl, cvl, tlat = par[4], par[5], par[6], par[7], par[8]
    hip_in = math.pi - (par[9] + cv * v + cd * d) + phi_sag
    lat = cvl * v_lat + cdl * d_lat + phi_lat
    roll_in = (-tlat + lat) if sw == 1 else (tlat + lat)
    if first:
        targ_f[0] = hip_in
        targ_f[1] = roll_in
    else:
        targ_f[0] += par[3] * (hip_in - targ_f[0])
        targ_f[1] += par[3] * (roll_in - targ_f[1])
    goal = np.empty(4)
    goal[0] = targ_f[0]
    goal[1] = targ_f[1] if sw == 1 else -targ_f[1]
    goal[2] = par[10]
    goal[3] = par[11]
    # minimal-jerk plans per DoF: hip pitch and knee over the sub-phase, roll and ankle over the swing
    textbook = par[16] > 0.5
    for k in range(4):
        T_rem = par[12] if (k == 0 or k == 2) else par[13]
        if T_rem < 1e-6:
            T_rem = 1e-6
        j = jsw[k]
        qdd[k] = minjerk_step(a[o_phi + j], a[o_phidot + j], a[o_phiddot + j], goal[k], T_rem, coef[k], acc[k:k + 1],
                              dt, par[15], textbook)
        if qdd[k] > par[17]:
            qdd[k] = par[17]
        elif qdd[k] < -par[17]:
            qdd[k] = -par[17]
        if par[14] > 0.5:
            qdd[k] = 0.0
    # swing inverse dynamics inputs: trunk pose, filtered leg signals, trunk at rest
    for k in range(3):
        sw_qpos[k] = a[o_tp + k]
    for k in range(4):
        sw_qpos[3 + k] = a[o_tq + k]
    for i in range(sw_qvel.shape[0]):
        sw_qvel[i] = 0.0
        sw_qacc[i] = 0.0
    for k in range(4):
        j = jsw[k]
        sw_qpos[sw_qadr[k]] = (phi_f[j] - sw_offset[k]) * sw_sign[k]
        sw_qvel[sw_dadr[k]] = phidot_f[j] * sw_sign[k]
        sw_qacc[sw_dadr[k]] = qdd[k] * sw_sign[k]
    # stance foot pitch in the filtered heading frame: foot x axis expressed in it
    fx0, fx1, fx2 = st_foot_xmat[0], st_foot_xmat[3], st_foot_xmat[6]
    hx = Rhf[0, 0] * fx0 + Rhf[1, 0] * fx1 + Rhf[2, 0] * fx2
    hz = Rhf[0, 2] * fx0 + Rhf[1, 2] * fx1 + Rhf[2, 2] * fx2
    foot_pitch = math.atan2(-hz, hx)
    ch_qpos[0] = foot_pitch
    for k in range(4):
        ch_qpos[ch_adr[k]] = (phi_f[jst[k]] - st_offset[k]) * st_sign[k]
    bal[0], bal[1], bal[2], bal[3], bal[4], bal[5], bal[6] = d, v, d_lat, v_lat, phi_sag, phi_lat, foot_pitch


@kernel
def _propulsion_filter(prop, tau_st, st, kp, limit, tau_out):
    """Stance gate and 10 ms filter with its state held in [-limit, limit] (a limited integrator,
    no wind-up): the stance leg's filter follows tau_st, the swing leg's decays to 0; tau_out gets
    the stance leg's filtered torques."""
    for leg in range(2):
        for k in range(4):
            u = tau_st[k] if leg == st else 0.0
            y = prop[leg, k] + kp * (u - prop[leg, k])
            prop[leg, k] = min(max(y, -limit), limit)
    for k in range(4):
        tau_out[st, k] = prop[st, k]


@kernel
def _propulsion_torques(jacp, jacr, M, a_x, leg_dof, st_sign, out):
    """Paper eq. 3 and 5: q_dd = pinv(A) [a_x, 0, 0, 0] with A = [J_vx; J_wy; M_ball; M_hipabd]
    (full row rank: pinv(A) = A^T (A A^T)^-1), tau = M q_dd; internal torques of the leg joints.

    Written out (products summed in index order, A A^T solved by Cholesky) rather than with numba's
    ``@`` and ``np.linalg.solve``: those call BLAS and LAPACK, whose kernels OpenBLAS picks by CPU,
    and their different summation orders gave different last bits on different machines, so a walk
    was not reproducible from one CPU to another (test_cross_cpu_determinism.py).
    """
    n = M.shape[0]
    A = np.empty((4, n))
    for c in range(n):
        A[0, c] = jacp[0, c]
        A[1, c] = jacr[1, c]
        A[2, c] = M[0, c]
        A[3, c] = M[3, c]
    # G = A A^T (symmetric positive definite) = L L^T
    G = np.empty((4, 4))
    for i in range(4):
        for j in range(i + 1):
            s = 0.0
            for c in range(n):
                s += A[i, c] * A[j, c]
            G[i, j] = s
    L = np.zeros((4, 4))
    for j in range(4):
        s = G[j, j]
        for k in range(j):
            s -= L[j, k] * L[j, k]
        L[j, j] = math.sqrt(s)
        for i in range(j + 1, 4):
            s = G[i, j]
            for k in range(j):
                s -= L[i, k] * L[j, k]
            L[i, j] = s / L[j, j]
    # G lam = [a_x, 0, 0, 0]: forward then back substitution
    y = np.zeros(4)
    for i in range(4):
        s = a_x if i == 0 else 0.0
        for k in range(i):
            s -= L[i, k] * y[k]
        y[i] = s / L[i, i]
    lam = np.zeros(4)
    for i in range(3, -1, -1):
        s = y[i]
        for k in range(i + 1, 4):
            s -= L[k, i] * lam[k]
        lam[i] = s / L[i, i]
    qdd = np.zeros(n)
    for c in range(n):
        s = 0.0
        for i in range(4):
            s += A[i, c] * lam[i]
        qdd[c] = s
    tau = np.zeros(n)
    for r in range(n):
        s = 0.0
        for c in range(n):
            s += M[r, c] * qdd[c]
        tau[r] = s
    for k in range(4):
        out[k] = tau[leg_dof[k]] * st_sign[k]
    return tau[0]


@kernel
def _thresholds(a, O, forces, MP, C, floor, K_l, h, lam_prev, first, dt, cmd, S_out):
    """Eq. 7 and 8 for every muscle: S = F/(F_max max(f_l, floor) max(f_v, floor)),
    lambda = l_ce - (S + h)/K_l, and its rate; writes cmd's threshold and rate blocks."""
    nm = MP.shape[0]
    for i in range(nm):
        l = a[O[0] + i]
        v = a[O[1] + i]
        fl = force_length(l / MP[i, 1], C[C_W], C[C_RES])
        fv = force_velocity(v / MP[i, 2], C[C_N], C[C_K], C[C_ECC])
        S = (forces[i] / MP[i, 0]) / (max(fl, floor) * max(fv, floor))
        S_out[i] = S
        lam = threshold_from_stimulation(S, l, K_l, h)
        cmd[nm + i] = v if first else (lam - lam_prev[i]) / dt
        cmd[i] = lam
        lam_prev[i] = lam


@kernel
def _internal_models(fn, sw, early, first, a, O, jsw, jst, par,
                     st_m, st_d, st_qpos, st_qadr, st_sign, st_offset, st_ankle, st_foot_xmat,
                     sw_m, sw_d, sw_qpos, sw_qvel, sw_qacc, sw_qadr, sw_dadr, sw_sign, sw_offset, sw_qfrc_inverse,
                     ch_m, ch_d, ch_qpos, ch_dof, ch_sign, ch_offset, jacp, jacr, M, com_site,
                     phi_f, phidot_f, Rhf, targ_f, coef, acc, qdd, bal, tau_st, prop, tau):
    """Everything of a heavy tick before force sharing, MuJoCo included, in one compiled call:
    the stance ankle and foot on the stance leg's swing model (kinematics), the balance signals
    and swing plans (_swing_plan), swing inverse dynamics (section 5.4), the stance chain's
    Jacobian and mass matrix and the propulsion torques (eqs. 1-3, 5) and their filter.
    ``fn``: mujoco_native.function_table(); ``*_m``/``*_d``: mjModel/mjData addresses;
    par[18:21] = [a_x, k_prop, propulsion limit]. Writes ``tau`` (2, 4), internal convention.
    """
    st = 1 - sw
    _pose_leg(st_qpos, a, O, st, st_qadr, st_sign, st_offset)
    call_model_data(fn[MJ_KINEMATICS], st_m, st_d)
    _swing_plan(a, O, sw, jsw, jst, early, first, st_ankle, st_foot_xmat, phi_f, phidot_f, Rhf, targ_f, coef, acc,
                par, qdd, bal, sw_qpos, sw_qvel, sw_qacc, sw_qadr, sw_dadr, sw_sign, sw_offset, ch_qpos, ch_dof,
                ch_sign, ch_offset)
    call_model_data(fn[MJ_INVERSE], sw_m, sw_d)
    for k in range(4):
        tau[sw, k] = sw_qfrc_inverse[sw_dadr[k]] * sw_sign[k]
    # of mj_fwdPosition only what the Jacobian and the mass matrix read (StanceChain.configure)
    call_model_data(fn[MJ_KINEMATICS], ch_m, ch_d)
    call_model_data(fn[MJ_COM_POS], ch_m, ch_d)
    call_model_data(fn[MJ_MAKE_M], ch_m, ch_d)
    call_jac_site(fn[MJ_JAC_SITE], ch_m, ch_d, jacp, jacr, com_site)
    call_full_m(fn[MJ_FULL_M], ch_m, ch_d, M)
    _propulsion_torques(jacp, jacr, M, par[18], ch_dof, ch_sign, tau_st)
    # the filter starts at its input at t = 0, as every filter of the original (MODEL_REFERENCE 13.2)
    _propulsion_filter(prop, tau_st, st, 1.0 if first else par[19], par[20], tau)


@kernel
def _heavy_tick_network(fn, sw, early, first, lam_first, dt, a, O, jsw, jst, par,
                        st_m, st_d, st_qpos, st_qadr, st_sign, st_offset, st_ankle, st_foot_xmat,
                        sw_m, sw_d, sw_qpos, sw_qvel, sw_qacc, sw_qadr, sw_dadr, sw_sign, sw_offset, sw_qfrc_inverse,
                        ch_m, ch_d, ch_qpos, ch_dof, ch_sign, ch_offset, jacp, jacr, M, com_site,
                        phi_f, phidot_f, Rhf, targ_f, coef, acc, qdd, bal, tau_st, prop, tau,
                        P, I, work, leg_forces, phi_start, forces, MP, C, floor, K_l, h, lam_prev, cmd, S_out):
    """A whole heavy tick with the force-sharing network (eqs. 1-8) in one compiled call:
    _internal_models, the network per leg (force_sharing._leg_forces_network), _thresholds.
    Returns 0, or 1 + leg when that leg's torques or angles were not finite (nothing after
    force sharing is written then). The argument list repeats _internal_models' on purpose
    (forwarding ``*args`` costs numba a tuple per call: 0.7 us a call, measured on the plant's tick)."""
    _internal_models(fn, sw, early, first, a, O, jsw, jst, par,
                     st_m, st_d, st_qpos, st_qadr, st_sign, st_offset, st_ankle, st_foot_xmat,
                     sw_m, sw_d, sw_qpos, sw_qvel, sw_qacc, sw_qadr, sw_dadr, sw_sign, sw_offset, sw_qfrc_inverse,
                     ch_m, ch_d, ch_qpos, ch_dof, ch_sign, ch_offset, jacp, jacr, M, com_site,
                     phi_f, phidot_f, Rhf, targ_f, coef, acc, qdd, bal, tau_st, prop, tau)
    n = leg_forces.shape[1]
    for leg in range(2):
        p0 = phi_start + 4 * leg
        if _leg_forces_network(tau[leg], a[p0:p0 + 4], P, I, work, leg_forces[leg]):
            return 1 + leg
    for leg in range(2):
        for i in range(n):
            forces[leg * n + i] = leg_forces[leg, i]
    _thresholds(a, O, forces, MP, C, floor, K_l, h, lam_prev, lam_first, dt, cmd, S_out)
    return 0


# dtype and dimensions of _heavy_tick_network's array arguments after ``a``, in order (the
# addresses, com_site, phi_start and the three float constants are left out): its pack
_F, _I, _I32 = np.float64, np.int64, np.int32
_HEAVY_SPEC = ((_I, 1), (_I, 1), (_I, 1), (_F, 1),                                   # O jsw jst par
               (_F, 1), (_I32, 1), (_F, 1), (_F, 1), (_F, 1), (_F, 1),               # stance swing model
               (_F, 1), (_F, 1), (_F, 1), (_I32, 1), (_I32, 1), (_F, 1), (_F, 1), (_F, 1),  # swing model
               (_F, 1), (_I, 1), (_F, 1), (_F, 1), (_F, 2), (_F, 2), (_F, 2),         # stance chain
               (_F, 1), (_F, 1), (_F, 2), (_F, 1), (_F, 2), (_F, 1), (_F, 1), (_F, 1), (_F, 1),  # filters .. tau_st
               (_F, 2), (_F, 2),                                                     # prop tau
               (_F, 1), (_I, 1), (_F, 1), (_F, 2), (_F, 1), (_F, 2), (_F, 1),         # P I work leg_forces forces MP C
               (_F, 1), (_F, 1), (_F, 1), (_F, 1))                                   # lam_prev cmd S_out (floor K_l h)
_HEAVY_EXTRA = SLOT * len(_HEAVY_SPEC)   # P[_HEAVY_EXTRA:]: st_m st_d sw_m sw_d ch_m ch_d com_site phi_start


@kernel
def _heavy_tick_packed(fn, sw, early, first, lam_first, dt, a, P):
    """_heavy_tick_network on the arrays of the swing leg's pack ``P`` (packed_args: one argument
    instead of 55 arrays and addresses, whose unboxing cost about 3 us a heavy tick)."""
    e = _HEAVY_EXTRA
    k = f64_1d(P, 46)
    return _heavy_tick_network(
        fn, sw, early, first, lam_first, dt, a, i64_1d(P, 0), i64_1d(P, 1), i64_1d(P, 2), f64_1d(P, 3),
        P[e], P[e + 1], f64_1d(P, 4), i32_1d(P, 5), f64_1d(P, 6), f64_1d(P, 7), f64_1d(P, 8), f64_1d(P, 9),
        P[e + 2], P[e + 3], f64_1d(P, 10), f64_1d(P, 11), f64_1d(P, 12), i32_1d(P, 13), i32_1d(P, 14),
        f64_1d(P, 15), f64_1d(P, 16), f64_1d(P, 17),
        P[e + 4], P[e + 5], f64_1d(P, 18), i64_1d(P, 19), f64_1d(P, 20), f64_1d(P, 21), f64_2d(P, 22),
        f64_2d(P, 23), f64_2d(P, 24), P[e + 6],
        f64_1d(P, 25), f64_1d(P, 26), f64_2d(P, 27), f64_1d(P, 28), f64_2d(P, 29), f64_1d(P, 30), f64_1d(P, 31),
        f64_1d(P, 32), f64_1d(P, 33), f64_2d(P, 34), f64_2d(P, 35),
        f64_1d(P, 36), i64_1d(P, 37), f64_1d(P, 38), f64_2d(P, 39), P[e + 7], f64_1d(P, 40), f64_2d(P, 41),
        f64_1d(P, 42), k[0], k[1], k[2], f64_1d(P, 43), f64_1d(P, 44), f64_1d(P, 45))


@kernel
def fill_plan_inputs(par, dt, alphas, gains, target_lat, targets, early, early_fraction, T_sw, t, entered_s,
                     swing_started_s, freeze, textbook, acc_limit, propulsion, prop_limit):
    """The heavy tick's scalar inputs ``par`` (what _swing_plan and the propulsion read): the interval
    ``dt`` and its low-pass coefficients ``alphas`` (sensor, heading, target, propulsion), the balance
    gains and swing targets of the sub-phase, the time left in the sub-phase and in the swing (the
    minimal-jerk plans' horizons, section 5.3) and whether late swing has run its time. Times are
    simulated seconds; ``entered_s``/``swing_started_s`` come from the state machine. Compiled, so that
    the fused in-process loop fills them with this very code."""
    late = 1.0 - early_fraction
    t_state = t - entered_s
    par[0] = dt
    par[1] = alphas[0]
    par[2] = alphas[1]
    par[3] = alphas[2]
    for q in range(4):
        par[4 + q] = gains[q]
    par[8] = target_lat
    par[9] = targets[0]
    par[10] = targets[1]
    par[11] = targets[2]
    par[12] = (early_fraction if early else late) * T_sw - t_state
    par[13] = T_sw - (t - swing_started_s)
    par[14] = 1.0 if (not early and t_state >= late * T_sw - 1e-9) else 0.0
    par[15] = freeze
    par[16] = textbook
    par[17] = acc_limit
    par[18] = propulsion
    par[19] = alphas[3]
    par[20] = prop_limit


# ---- the planner's tick in compiled form (planner_tick, the fused in-process loop's): the slots
# of its int state TI, float state TF and constants TC, and the arrays of its pack in order
TI_STATE, TI_TRANSITIONS, TI_LAST_HEAVY, TI_LAMBDA_FIRST = range(4)
TF_ENTERED, TF_SWING_STARTED = range(2)
(TC_TICK_S, TC_T_SW, TC_PROPULSION, TC_HIP_REF, TC_EARLY_FRACTION, TC_TARGET_LAT, TC_FREEZE, TC_TEXTBOOK,
 TC_ACC_LIMIT, TC_PROP_LIMIT, TC_PERIOD, TC_CI, TC_HIP_REF_AT, TC_PHASE_AT) = range(14)
_TICK_SPEC = ((_F, 2), (_I, 1), (_I, 1), (_F, 1),      # the ascending delay line: ring tick_of_row delays initial
              (_F, 1), (_F, 1), (_F, 1),                # the delayed sample, the command, the jerk integrators
              (_F, 2), (_F, 2), (_F, 2),                # filter coefficients per interval in ticks, targets, gains
              (_F, 1), (_I, 1), (_F, 1))                # TC TI TF


@kernel(inline="always")
def tick_arrays(T):
    """The arrays of the planner's tick pack ``T`` (Supraspinal.tick_pack), as planner_tick takes them."""
    return (f64_2d(T, 0), i64_1d(T, 1), i64_1d(T, 2), f64_1d(T, 3), f64_1d(T, 4), f64_1d(T, 5), f64_1d(T, 6),
            f64_2d(T, 7), f64_2d(T, 8), f64_2d(T, 9), f64_1d(T, 10), i64_1d(T, 11), f64_1d(T, 12))


@kernel
def planner_tick_packed(k, fn, heavy_l, heavy_r, T):
    """planner_tick on the arrays of the tick pack ``T`` (Supraspinal.step's call from Python)."""
    return planner_tick(k, fn, heavy_l, heavy_r, tick_arrays(T))


@kernel(inline="always")
def planner_tick(k, fn, heavy_l, heavy_r, arrays):
    """Supraspinal.step at tick k (once the control set in force is in TC and the targets), on its
    tick pack's ``arrays`` (tick_arrays) and heavy-tick packs: the state machine's update, and at a
    switch or every period the heavy tick (_plan's bookkeeping, fill_plan_inputs, _heavy_tick_packed).
    step() calls it through planner_tick_packed, the fused loop inlined. 0; -1 if the delayed sample
    is missing (nothing changed); else the heavy tick's error code."""
    asc_ring, asc_rows, asc_delays, asc_init, a, cmd, acc, alphas, targets, gains, C, IA, FA = arrays
    if not gather_delayed(asc_ring, asc_rows, asc_delays, k, asc_init, a):
        return -1
    tick_s = C[TC_TICK_S]
    ci = int(C[TC_CI])
    hip_at, phase_at = int(C[TC_HIP_REF_AT]), int(C[TC_PHASE_AT])
    T_sw = C[TC_T_SW]
    t = k * tick_s
    # GaitStateMachine.update
    prev = IA[TI_STATE]
    st = next_state(prev, FA[TF_ENTERED], t, a[ci] > 0.5, a[ci + 1] > 0.5, T_sw)
    switched = st != prev
    if switched:
        FA[TF_ENTERED] = t
        IA[TI_TRANSITIONS] += 1
        if prev == S1 or prev == S3:
            FA[TF_SWING_STARTED] = t
    IA[TI_STATE] = st
    sw = 1 if (st == S0 or st == S1) else 0          # RIGHT swings in S0, S1
    early = st == S0 or st == S2
    ph_sw = 1.0 if early else 2.0                    # DescendingLayout.PHASE_EARLY/LATE_SWING
    if switched or k % int(C[TC_PERIOD]) == 0:
        # Supraspinal._plan
        last = IA[TI_LAST_HEAVY]
        dt_ticks = 1 if last < 0 else k - last
        dt = tick_s if last < 0 else (k - last) * tick_s
        IA[TI_LAST_HEAVY] = k
        if switched:
            acc[HIP] = 0.0
            acc[KNEE] = 0.0
            if early:
                acc[ROLL] = 0.0
                acc[ANKLE] = 0.0
        P = heavy_r if sw == 1 else heavy_l
        row = 0 if early else 1
        fill_plan_inputs(f64_1d(P, 3), dt, alphas[dt_ticks], gains[row], C[TC_TARGET_LAT], targets[row], early,
                         C[TC_EARLY_FRACTION], T_sw, t, FA[TF_ENTERED], FA[TF_SWING_STARTED], C[TC_FREEZE],
                         C[TC_TEXTBOOK], C[TC_ACC_LIMIT], C[TC_PROPULSION], C[TC_PROP_LIMIT])
        err = _heavy_tick_packed(fn, sw, early, False, IA[TI_LAMBDA_FIRST] != 0, dt, a, P)
        if err:
            return err
        IA[TI_LAMBDA_FIRST] = 0
        cmd[hip_at] = C[TC_HIP_REF]
        cmd[hip_at + 1] = C[TC_HIP_REF]
    if sw == 1:
        cmd[phase_at] = 0.0
        cmd[phase_at + 1] = ph_sw
    else:
        cmd[phase_at] = ph_sw
        cmd[phase_at + 1] = 0.0
    return 0


class Supraspinal:
    """State machine, swing and stance planning and the inverse models for both legs."""

    def __init__(self, model_params: ModelParams | str | None = None, planner: PlannerParameters | None = None,
                 control: ControlParameters | None = None, pathways: Pathways | None = None,
                 spinal: SpinalParameters | None = None, force_sharing: ForceSharing | None = None,
                 spinal_form: str = "original", fused: bool = True):
        """``fused=False`` runs the network heavy tick as separate calls (MuJoCo through its Python
        bindings between the kernels) instead of one compiled call; both give identical commands
        (tests/test_planner_parts.py); the fused one costs about 40 % less (bench/planner_tick.py)."""
        p = model_params if isinstance(model_params, ModelParams) else load_model(model_params or "human_3d")
        self.params = p
        self.fused = bool(fused)
        self.layout = Layout.from_params(p)
        self.al = AfferentLayout(self.layout)
        self.dl = DescendingLayout(self.layout)
        self.pathways = pathways or Pathways.load()
        self.tick_s = self.pathways.tick_s
        self.planner = planner or PlannerParameters.load()
        self.control = control or ControlParameters.reference_default()
        spinal = spinal or SpinalParameters.load()
        # the inversion must match the spinal cord's stretch reflex: the original form has no h
        self.K_l = float(spinal.constants.K_l_per_m)
        self.h = float(spinal.constants.h) if spinal_form == "paper" else 0.0
        self.muscles = MuscleSet(p)
        net = self.planner.constants.get("force_network_file") or "default"
        self.force_sharing = force_sharing or ForceSharing(
            p, network=net if self.planner.constants["force_sharing"] == "network" else None)
        self.swing_models = (SwingModel(p, "l"), SwingModel(p, "r"))
        self.stance_chains = (StanceChain(p, "l"), StanceChain(p, "r"))
        self.ascending = DelayLine(self.al.size, self.pathways.ascending_ticks)
        self.fsm = GaitStateMachine()
        self._heavy_packs = self._tick_pack = None     # bound at reset
        self._configure_constants()
        self.command = self.dl.empty()
        self._pending_control: ControlParameters | None = None
        self._ramp = None                   # (from, to, start tick) while a gait transition runs
        self.control_applied_tick = 0

    def _configure_constants(self) -> None:
        c = self.planner.constants
        self.period_ticks = max(1, int(round(float(c["planner_period_s"]) / self.tick_s)))
        self.transition_ticks = max(0, int(round(float(c.get("gait_transition_s", 0.0)) / self.tick_s)))
        self.dt_plan = self.period_ticks * self.tick_s
        self.freeze = float(c["minjerk_freeze_s"])
        self.acc_limit = float(c["acceleration_limit_rad_s2"])
        self.early_fraction = float(c["early_fraction"])
        self.textbook = c["minjerk_form"] == "textbook"
        self.method = c["force_sharing"]
        self.t_target = float(c["target_filter_s"])
        self.t_sensor = float(c["sensor_filter_s"])
        self.t_heading = float(c["heading_filter_s"])
        self.t_prop = float(c["propulsion_filter_s"])
        self.prop_limit = float(c["propulsion_torque_limit_n_m"])
        self.hill_floor = float(c["hill_floor"])
        self.target_lat = float(c["target_lat_rad"])
        self.textbook_flag = 1.0 if self.textbook else 0.0
        g = self.planner
        self._gains_early = np.array([g.gain("cd_early"), g.gain("cv_early"), g.gain("cd_lat_early"), g.gain("cv_lat_early")])
        self._gains_late = np.array([g.gain("cd_late"), g.gain("cv_late"), g.gain("cd_lat_late"), g.gain("cv_lat_late")])
        self._leg_joint_idx = [np.arange(4 * leg, 4 * leg + 4) for leg in (LEFT, RIGHT)]
        self._phi_idx = [self.al.phi.start + np.arange(4 * leg, 4 * leg + 4) for leg in (LEFT, RIGHT)]
        self._O = self.al.offsets
        self._ci = self.al.contact.start
        self._phase_sl, self._hip_ref_sl = self.dl.phase, self.dl.hip_ref
        self._a_buf = np.empty(self.al.size)
        self._leg_force_buf = np.zeros((2, len(self.params.muscles)))
        self._leg_sl = (self.layout.leg_muscles(LEFT), self.layout.leg_muscles(RIGHT))
        self._alpha_cache = {}
        self._targets_cache = None
        if hasattr(self, "_phi_f"):       # constants changed after a reset: rebind the kernels' inputs
            self._bind_kernel_args()

    def _bind_kernel_args(self) -> None:
        """The heavy-tick kernels' array and address arguments, per swing leg, bound once (the
        arrays are updated in place; reset() makes new ones and binds again)."""
        self._fn = function_table()
        self._model_args = []
        for sw in (LEFT, RIGHT):
            st = 1 - sw
            sm_st, sm_sw, ch = self.swing_models[st], self.swing_models[sw], self.stance_chains[st]
            d_st, d_sw = sm_st.data, sm_sw.data
            self._model_args.append((
                self._O, self._leg_joint_idx[sw], self._leg_joint_idx[st], self._par,
                address(sm_st.model), address(d_st), d_st.qpos, sm_st.qadr, sm_st.sign, sm_st.offset,
                d_st.site_xpos[sm_st.site["ankle"]], d_st.xmat[sm_st.foot_body],
                address(sm_sw.model), address(d_sw), d_sw.qpos, d_sw.qvel, d_sw.qacc, sm_sw.qadr, sm_sw.dadr,
                sm_sw.sign, sm_sw.offset, d_sw.qfrc_inverse,
                address(ch.model), address(ch.data), ch.data.qpos, ch.leg_dof, ch.sign, ch.offset, ch.jacp, ch.jacr,
                ch.M, int(ch.com_site),
                self._phi_f, self._phidot_f, self._R_heading_f, self._targ_f, self._coef, self._acc, self.qdd_des,
                self._bal, self._tau_st, self._prop, self.tau))
        self._heavy_packs = None        # the fused heavy tick's packs, one per swing leg
        if self.method == "network" and self.fused:
            net_P, net_I, net_sag = self.force_sharing.network_arrays()
            for leg in (LEFT, RIGHT):
                sl = self._leg_sl[leg]
                if sl.start != leg * self._leg_force_buf.shape[1] or sl.stop - sl.start != self._leg_force_buf.shape[1]:
                    raise RuntimeError("the fused heavy tick expects each leg's muscles as one block, left first")
                if self._phi_idx[leg][0] + 3 != self._phi_idx[leg][-1]:
                    raise RuntimeError("the fused heavy tick expects each leg's joint angles as one block")
            ms = self.muscles
            # _heavy_tick_network's arguments after the model arguments, in _HEAVY_SPEC's order
            network = [net_P, net_I, net_sag, self._leg_force_buf, self.forces, ms.MP, ms.C, self._lambda_prev,
                       self.command, self.stimulation_desired, np.array([self.hill_floor, self.K_l, self.h])]
            self._heavy_packs = []
            for ma in self._model_args:
                arrays = [x for x in ma if isinstance(x, np.ndarray)] + network
                ints = [x for x in ma if not isinstance(x, np.ndarray)] + [int(self._phi_idx[LEFT][0])]
                self._heavy_packs.append(Pack(arrays, _HEAVY_SPEC, extra=ints))
        self._tick_pack = None if self._heavy_packs is None else self._bind_tick_pack()

    def _bind_tick_pack(self) -> Pack:
        """planner_tick's pack: the arrays step() and _plan work on, the filter coefficients of every
        heavy-tick interval up to a period (in ticks), the gains, and the state and constants
        (load_tick_state writes what a command may change)."""
        n_al = self.period_ticks + 1
        alphas = np.zeros((n_al, 4))
        for d in range(1, n_al):
            alphas[d] = self._alphas(d * self.tick_s)
        self._tick_targets = np.zeros((2, 3))
        self._tick_control = None             # the control set TC and the targets hold
        # written every tick by the nervous thread of a two-thread loop: no cache line shared
        self._tick_I, self._tick_F = padded_zeros(4, np.int64), padded_zeros(2)
        C = self._tick_C = np.zeros(14)
        C[TC_TICK_S], C[TC_EARLY_FRACTION], C[TC_TARGET_LAT] = self.tick_s, self.early_fraction, self.target_lat
        C[TC_FREEZE], C[TC_TEXTBOOK], C[TC_ACC_LIMIT] = self.freeze, self.textbook_flag, self.acc_limit
        C[TC_PROP_LIMIT], C[TC_PERIOD], C[TC_CI] = self.prop_limit, self.period_ticks, self._ci
        C[TC_HIP_REF_AT], C[TC_PHASE_AT] = self._hip_ref_sl.start, self._phase_sl.start
        asc = self.ascending
        return Pack((asc.ring, asc.tick_of_row, asc.delays, asc.initial, self._a_buf, self.command, self._acc, alphas,
                     self._tick_targets, np.stack([self._gains_early, self._gains_late]), C, self._tick_I,
                     self._tick_F), _TICK_SPEC)

    # ------------------------------------------------------------------ the compiled tick
    @property
    def tick_pack(self) -> np.ndarray | None:
        """planner_tick's pack (None without the fused network heavy tick): valid until the next reset."""
        return None if self._tick_pack is None else self._tick_pack.P

    @property
    def heavy_tick_packs(self) -> tuple[np.ndarray, np.ndarray]:
        """The fused heavy tick's packs (left swing, right swing), for planner_tick."""
        return self._heavy_packs[LEFT].P, self._heavy_packs[RIGHT].P

    @property
    def function_table(self) -> np.ndarray:
        """The MuJoCo function addresses the heavy tick calls (mujoco_native.function_table)."""
        return self._fn

    def steady(self) -> bool:
        """Whether the next step keeps the control set in force: no command pending, no transition
        running (the fused loop runs only such ticks; the others apply the change in Python first)."""
        return self._pending_control is None and self._ramp is None

    def load_tick_state(self) -> None:
        """Before planner_tick runs: the state machine, the heavy-tick bookkeeping and (when it
        changed: the control sets are frozen) the control set in force into the tick pack."""
        cp, fsm, C, I, F = self.control, self.fsm, self._tick_C, self._tick_I, self._tick_F
        if cp is not self._tick_control:
            C[TC_T_SW], C[TC_PROPULSION] = cp.swing_duration_s, cp.propulsion_m_s2
            C[TC_HIP_REF] = cp.stance_hip_reference_rad
            self._tick_targets[:] = self._targets()
            self._tick_control = cp
        I[TI_STATE], I[TI_TRANSITIONS] = fsm.state, fsm.transitions
        I[TI_LAST_HEAVY] = -1 if self._last_heavy_tick is None else self._last_heavy_tick
        I[TI_LAMBDA_FIRST] = int(self._lambda_first)
        F[TF_ENTERED], F[TF_SWING_STARTED] = fsm.entered_s, fsm.swing_started_s

    def store_tick_state(self) -> None:
        """After planner_tick ran: its state back into the state machine and the bookkeeping."""
        fsm, I, F = self.fsm, self._tick_I, self._tick_F
        fsm.state, fsm.transitions = int(I[TI_STATE]), int(I[TI_TRANSITIONS])
        fsm.entered_s, fsm.swing_started_s = float(F[TF_ENTERED]), float(F[TF_SWING_STARTED])
        if I[TI_LAST_HEAVY] >= 0:
            self._last_heavy_tick = int(I[TI_LAST_HEAVY])
        self._lambda_first = bool(I[TI_LAMBDA_FIRST])

    def raise_tick_error(self, err: int):
        """Raise what step() raises for planner_tick's heavy-tick error ``err``."""
        self._heavy_tick_failed(err, self._a_buf)

    @property
    def last_heavy_tick(self) -> int | None:
        """The tick of the last heavy tick (None before the first step's)."""
        return self._last_heavy_tick

    def set_planner_parameters(self, planner: PlannerParameters) -> None:
        """Swap the planner's parameters (its constants and gains) from the next step."""
        self.planner = planner
        self._configure_constants()

    # ------------------------------------------------------------------ state
    def reset(self, initial_afferent: np.ndarray) -> np.ndarray:
        """Start at t = 0 (state S0) with the body's initial sample; returns the first command."""
        self.ascending.reset()
        self.ascending.initial = np.asarray(initial_afferent, float).copy()
        self.fsm.reset(0.0)
        a = self.ascending.initial
        self._phi_f = np.zeros(self.layout.n_joints)     # 10 ms filtered joint angles and rates
        self._phidot_f = np.zeros(self.layout.n_joints)
        self._R_heading_f = np.eye(3)         # element-wise filtered heading matrix
        self._targ_f = np.zeros(2)            # 100 ms filtered hip-pitch and roll targets
        self._coef = np.zeros((4, 6))         # minimal-jerk coefficients (held when frozen)
        self._acc = np.zeros(4)               # jerk integrators = desired accelerations
        self._prop = np.zeros((2, 4))         # filtered stance torques per leg
        self._tau_st = np.zeros(4)
        self._lambda_prev = np.zeros(self.layout.n_muscles)
        self._lambda_first = True
        self._last_heavy_tick = None
        self._bal = np.zeros(7)
        self._par = np.zeros(21)
        self.tau = np.zeros((2, 4))           # torques handed to force sharing, per leg
        self.forces = np.zeros(self.layout.n_muscles)
        self.stimulation_desired = np.zeros(self.layout.n_muscles)
        self.qdd_des = np.zeros(4)
        self._pending_control = None
        self._ramp = None
        self._targets_cache = None
        self.control_applied_tick = 0
        self._bind_kernel_args()
        self.command = self._plan(0, a, switched=True, first=True)
        self._last_heavy_tick = None     # the first step recomputes tick 0 with the real inputs
        self._lambda_first = True
        return self.command.copy()

    def set_control(self, control: ControlParameters) -> None:
        """Switch to a new control-parameter set from the next step, whatever the gait phase.

        With the constant ``gait_transition_s`` > 0 the set in force moves linearly from the old
        to the new one over that time (every field; updated at each heavy tick), instead of
        jumping: a jump from one learned gait to a distant one makes the model fall or veer where
        the same pair blended over 2 s walks on (docs/PLANNER.md). A command during a transition
        starts a new one from the blend in force.
        """
        self._pending_control = control

    @property
    def control_target(self) -> ControlParameters:
        """The set the planner is moving to (the set in force when no transition runs)."""
        return self._ramp[1] if self._ramp is not None else self.control

    def _advance_transition(self, tick: int) -> None:
        src, dst, start = self._ramp
        u = min(1.0, (tick - start + self.period_ticks) / self.transition_ticks)
        if u >= 1.0:
            self.control, self._ramp = dst, None
        else:
            a, b = src.to_dict(), dst.to_dict()
            # a + u (b - a): a field the two sets share stays exactly what it was
            self.control = ControlParameters.from_dict({k: a[k] + u * (b[k] - a[k]) for k in a})
        self._targets_cache = None

    def push_afferent(self, tick: int, sample) -> None:
        self.ascending.push(tick, sample)

    def push_afferent_batch(self, first_tick: int, samples) -> None:
        self.ascending.push_batch(first_tick, samples)

    def ready_until(self) -> int:
        return self.ascending.readable_until()

    # ------------------------------------------------------------------ one tick
    def step(self, tick: int) -> np.ndarray:
        """The descending command generated at ``tick`` (a view of the planner's buffer)."""
        if self._pending_control is not None:
            if self.transition_ticks > 0:
                self._ramp = (self.control, self._pending_control, tick)
                self._advance_transition(tick)
            else:
                self.control = self._pending_control
                self._targets_cache = None
            self._pending_control = None
            self.control_applied_tick = tick
        elif self._ramp is not None and tick % self.period_ticks == 0:
            self._advance_transition(tick)
        if self._tick_pack is not None:
            # the fused loop's very tick (planner_tick), from Python
            self.load_tick_state()
            err = planner_tick_packed(tick, self._fn, self._heavy_packs[LEFT].P, self._heavy_packs[RIGHT].P,
                                      self._tick_pack.P)
            self.store_tick_state()
            if err < 0:
                self.ascending.read(tick, self._a_buf)       # raises: the delay line says what is missing
            elif err > 0:
                self._heavy_tick_failed(err, self._a_buf)
            return self.command
        a = self.ascending.read(tick, self._a_buf)
        t = tick * self.tick_s
        ci = self._ci
        switched = self.fsm.update(t, a[ci] > 0.5, a[ci + 1] > 0.5, self.control.swing_duration_s)
        if switched or tick % self.period_ticks == 0:
            self.command = self._plan(tick, a, switched=switched)
        else:
            self.command[self._phase_sl] = self.fsm.leg_phases()
        return self.command

    def _targets(self) -> np.ndarray:
        """(swh, swk, swa) of early swing (row 0) and late swing (row 1) for the control set in
        force (cached)."""
        if self._targets_cache is None:
            cp = self.control
            self._targets_cache = np.array([(t.thigh_flexion_world_rad, t.knee_internal_rad, t.ankle_rad)
                                            for t in (cp.swing_targets("early"), cp.swing_targets("late"))])
        return self._targets_cache

    def _alphas(self, dt: float) -> np.ndarray:
        """Low-pass coefficients for a heavy-tick interval ``dt``: sensor, heading, target, propulsion."""
        al = self._alpha_cache.get(dt)
        if al is None:
            al = np.array((lpf_alpha(dt, self.t_sensor), lpf_alpha(dt, self.t_heading), lpf_alpha(dt, self.t_target),
                           lpf_alpha(dt, self.t_prop)))
            self._alpha_cache[dt] = al
        return al

    # ------------------------------------------------------------------ the heavy part
    def _plan(self, tick: int, a: np.ndarray, *, switched: bool, first: bool = False) -> np.ndarray:
        cp = self.control
        t = tick * self.tick_s
        dt = self.tick_s if self._last_heavy_tick is None else (tick - self._last_heavy_tick) * self.tick_s
        self._last_heavy_tick = tick
        fsm = self.fsm
        sw = fsm.swing_leg
        early = fsm.early
        if switched:
            # jerk integrators restart at each early/late switch (hip, knee) and each new swing
            self._acc[HIP] = 0.0
            self._acc[KNEE] = 0.0
            if early:
                self._acc[ROLL] = 0.0
                self._acc[ANKLE] = 0.0
        # ---- balance, targets, minimal-jerk plans, inputs of the swing and stance models
        fill_plan_inputs(self._par, dt, self._alphas(dt), self._gains_early if early else self._gains_late,
                         self.target_lat, self._targets()[0 if early else 1], early, self.early_fraction,
                         cp.swing_duration_s, t, fsm.entered_s, fsm.swing_started_s, self.freeze, self.textbook_flag,
                         self.acc_limit, cp.propulsion_m_s2, self.prop_limit)
        cmd = self.command
        if self._heavy_packs is not None:
            # internal models, swing inverse dynamics, propulsion, network force sharing and the
            # Hill and reflex inversions (eqs. 1-8): one compiled call
            err = _heavy_tick_packed(self._fn, sw, early, first, self._lambda_first, dt, a, self._heavy_packs[sw].P)
            if err:
                self._heavy_tick_failed(err, a)
        else:
            _internal_models(self._fn, sw, early, first, a, *self._model_args[sw])
            # ---- torques -> forces (exact QP) -> stimulation -> thresholds (eqs. 6-8)
            fs = self.force_sharing
            forces = self.forces
            for leg in (0, 1):
                fs.leg_forces(self.tau[leg], a[self._phi_idx[leg]], method=self.method, out=self._leg_force_buf[leg])
            forces[self._leg_sl[0]] = self._leg_force_buf[0]
            forces[self._leg_sl[1]] = self._leg_force_buf[1]
            ms = self.muscles
            _thresholds(a, self._O, forces, ms.MP, ms.C, self.hill_floor, self.K_l, self.h, self._lambda_prev,
                        self._lambda_first, dt, cmd, self.stimulation_desired)
        self._lambda_first = False
        cmd[self._hip_ref_sl] = cp.stance_hip_reference_rad
        cmd[self._phase_sl] = fsm.leg_phases()
        return cmd

    def _heavy_tick_failed(self, err: int, a: np.ndarray):
        """Raise the error of _heavy_tick_packed's code ``err`` (1 + the leg whose inputs were not finite)."""
        leg = err - 1
        raise ForceSharingError(f"torques and angles must be finite; got tau={self.tau[leg].tolist()}, "
                                f"phi={a[self._phi_idx[leg]].tolist()}")

    @property
    def balance(self) -> dict:
        """Balance signals of the last heavy tick (d, v, d_lat, v_lat [m, m/s], phi_sag, phi_lat, foot pitch [rad])."""
        return dict(zip(("d", "v", "d_lat", "v_lat", "phi_sag", "phi_lat", "foot_pitch"), self._bal.tolist()))

    def _leg_forces(self, tau4, phi4, out) -> None:
        self.force_sharing.leg_forces(tau4, phi4, method=self.method, out=out)

    def initial_command(self) -> np.ndarray:
        return self.command.copy()
