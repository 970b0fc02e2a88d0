"""The plant core: MuJoCo body + 22 Hill-type MTUs + soft limits + sensors. ROS-free.

    plant = Plant()                       # from models/human_3d.yaml
    plant.reset(initial_speed=1.25)
    sample = plant.tick(stimulation)      # one control tick; returns the afferent sample at t
    plant.fallen                          # None or the abort reason

Timing of one tick (t_k -> t_k+1, dt = world.timestep_s):
  * the muscle forces F(t_k) and the soft limits at t_k act as joint torques over the step;
  * MuJoCo integrates the body (mj_step1, the ground contact's forces from the state it made
    current (flexgait_sim.contact), mj_step2; called from inside the compiled tick);
  * the activation and CE-length ODEs integrate over the same step with the tick's
    stimulation held, the joints moving linearly from phi(t_k) to phi(t_k+1);
  * the afferent sample of t_k is complete (ground reactions are known only after the
    constraint solve) and is returned.
"""
from __future__ import annotations

import math

import mujoco
import numpy as np

from flexgait_common.atomics import compare_exchange, cycle_count, load_acquire, spin_wait, store_release
from flexgait_common.compiled import kernel
from flexgait_common.delays import DelayLine, Pathways
from flexgait_common.layout import LEFT, RIGHT, Layout
from flexgait_common.packed_args import SLOT, Pack, f64_1d, f64_2d, f64_3d, i32_1d, i64_1d, i64_2d
from flexgait_common.signals import AfferentLayout

from . import mjcf
from .angles import AngleMap
from .contact import CP_SIZE, contact_forces, contact_parameters
from .mujoco_native import MJ_STEP1, MJ_STEP2, address, call_model_data, function_table, no_stage_timers
from .muscles import (MuscleSet, initial_ce_length, integrate_muscles, integrate_muscles_range, joint_torques,
                      mtu_geometry, muscle_state_outputs, soft_limit_torques)
from .params import ModelParams, load_model

# indices into the sensor-address table SA
SA_TRUNK_POS, SA_TRUNK_QUAT, SA_TRUNK_VEL, SA_TRUNK_ANGVEL, SA_COM, SA_COM_VEL = range(6)
SA_POINTS = 6                                    # 2 legs x 5 body points (framepos)
SA_SPHERES = SA_POINTS + 2 * len(mjcf.BODY_POINTS)   # 8 sphere positions
SA_CPOINT_POS = SA_SPHERES + 8                     # 8 contact-point positions (simscape contact)
SA_CPOINT_VEL = SA_CPOINT_POS + 8                  # 8 contact-point velocities
SA_TOUCH = SA_CPOINT_VEL + 8                       # 8 touch sensors (mujoco contact)
SA_SIZE = SA_TOUCH + 8

FALL_NONE, FALL_TRUNK_LOW, FALL_ANKLE_HIGH, FALL_JOINT, FALL_NONFINITE = 0, 1, 2, 3, 4
FALL_REASONS = {FALL_TRUNK_LOW: "trunk reference below the minimum height",
                FALL_ANKLE_HIGH: "an ankle above the maximum height",
                FALL_JOINT: "a joint beyond its soft limit by more than the abort margin",
                FALL_NONFINITE: "the state became non-finite"}


@kernel
def _advance(mode, qpos, qvel, qacc, sd, cfrc_ext, JQ, JD, sign, offset, lo, hi, A, l_ce, S, MP, PJ, PM, PP, C,
             dt, nsub, W, r_tau, qfrc, dof_damping, xfrc, bodies, sample, OFF, SA, par, fall, CF, CA, CP, biasprm,
             cwork, alen, amom, mnnz, madr, mcol):
    """Everything the plant does between two mj_step calls, in one compiled call.

    mode 1 (a tick, right after mj_step t_k -> t_k+1; mjData kinematics, contacts and sensors
    still describe t_k): complete the afferent sample of t_k, integrate the muscles over the
    step with S held, then (as in mode 0) prepare the coming step.
    mode 0 (prepare, also after reset): muscle outputs at the current joint state, joint
    torques (muscles + soft limits) and the initial push for the coming step, abort checks.
    modes 2 and 3 are mode 1 without its muscle integration, for two threads (fused_loop.py): 2
    completes the sample, then :func:`muscles_part` integrates the muscles in ranges (on either
    thread), then 3 prepares the coming step.

    W is the plant's float workspace: rows l_mtu, v_ce, F, f_l, f_v (per muscle) and phi, phidot,
    phi_next, tau_muscle, tau_limit, damping, phi_buf (per joint), l_mtu_buf, grf (2 x 3), and four
    rows of muscle work space (integrate_muscles).
    ``par`` = [k_limit, w_max, push_on, push_gain, v_init, sphere_r, min_trunk_z, max_ankle_z,
    abort_margin, muscles_on, limits_on, push_enabled, push_end_s, simscape_contact, and the trunk
    reference point relative to the trunk COM (3, trunk frame: where the push acts)] (push_enabled
    and push_end_s for plant_tick); ``bodies`` = [trunk, foot_l, foot_r]; CF: the simscape contact's
    forces of the sample's time (contact_forces; CA, CP, biasprm, cwork are its other arguments);
    alen, amom, mnnz, madr, mcol: mjData's actuator lengths and sparse moments (of the step's start)
    for the contact force the implicit step applied (_fill_sample).
    """
    nm = A.shape[0]
    nj = JQ.shape[0]
    o = OFF
    l_mtu, v_ce, F, f_l, f_v = W[0, :nm], W[1, :nm], W[2, :nm], W[3, :nm], W[4, :nm]
    phi, phidot, phi_next = W[5, :nj], W[6, :nj], W[7, :nj]
    tau_m, tau_lim, damp, phi_buf = W[8, :nj], W[9, :nj], W[10, :nj], W[11, :nj]
    l_mtu_buf = W[12, :nm]
    grf = W[13, :6]
    muscle_work = W[14:18]       # whole rows: numba keeps the C layout (a column slice would not)
    phiddot = W[18, :nj]
    if mode == 1 or mode == 2:
        # --- the sample of t_k: muscle and joint state stored at t_k, the rest from mjData.
        # The joint acceleration is the one the step realized, (phidot(t_k+1) - phidot(t_k))/dt:
        # mjData.qacc is the explicit acceleration before the implicit damping (soft limits, the
        # simscape contact), which at a joint in its soft limit is off by thousands of rad/s^2
        for j in range(nj):
            phiddot[j] = (sign[j] * qvel[JD[j]] - phidot[j]) / dt if JD[j] >= 0 else 0.0
        _fill_sample(phiddot, sd, cfrc_ext, JD, sign, l_ce, v_ce, F, phi, phidot, bodies, sample, OFF, SA, par, grf, CF)
        if par[13] != 0.0:
            _applied_contact_grf(qvel, biasprm, alen, amom, mnnz, madr, mcol, int(par[17]), grf)
        # --- muscles over [t_k, t_k+1]
        for j in range(nj):
            phi_next[j] = offset[j] + sign[j] * qpos[JQ[j]] if JQ[j] >= 0 else offset[j]
        if mode == 2:
            return
        integrate_muscles(A, l_ce, S, phi, phi_next, dt, nsub, MP, PJ, PM, PP, C, l_mtu_buf, r_tau, phi_buf, muscle_work)
    # --- prepare the coming step from the joint state now in qpos/qvel
    for j in range(nj):
        if JQ[j] >= 0:
            phi[j] = offset[j] + sign[j] * qpos[JQ[j]]
            phidot[j] = sign[j] * qvel[JD[j]]
        else:
            phi[j] = offset[j]
            phidot[j] = 0.0
    mtu_geometry(phi, MP, PJ, PM, PP, l_mtu, r_tau)
    muscle_state_outputs(A, l_ce, l_mtu, MP, C, v_ce, F, f_l, f_v)
    joint_torques(F, PJ, r_tau, tau_m)
    soft_limit_torques(phi, phidot, lo, hi, par[0], par[1], tau_lim, damp)
    if par[9] == 0.0:
        for j in range(nj):
            tau_m[j] = 0.0
    if par[10] == 0.0:
        for j in range(nj):
            tau_lim[j] = 0.0
            damp[j] = 0.0
    for j in range(nj):
        if JD[j] >= 0:
            qfrc[JD[j]] = sign[j] * (tau_m[j] + tau_lim[j])
            dof_damping[JD[j]] = damp[j]
    # initial push along the trunk's own x axis, applied at the trunk reference frame as the
    # original's external force acts (MuJoCo's xfrc_applied acts at the body's COM: a force F at
    # the point r from the COM is F there plus the torque r x F), from the last sensed trunk state
    tb = bodies[0]
    for k in range(6):
        xfrc[tb, k] = 0.0
    if par[2] > 0.0:
        a = SA[SA_TRUNK_QUAT]
        w, x, y, z = sd[a], sd[a + 1], sd[a + 2], sd[a + 3]
        ax0 = 1.0 - 2.0 * (y * y + z * z)
        ax1 = 2.0 * (x * y + w * z)
        ax2 = 2.0 * (x * z - w * y)
        f = par[3] * (par[4] - sd[SA[SA_TRUNK_VEL]])
        xfrc[tb, 0] = f * ax0
        xfrc[tb, 1] = f * ax1
        xfrc[tb, 2] = f * ax2
        # r = R (reference point - COM), the trunk-frame vector par[14:17]
        bx, by, bz = par[14], par[15], par[16]
        r0 = (1.0 - 2.0 * (y * y + z * z)) * bx + 2.0 * (x * y - w * z) * by + 2.0 * (x * z + w * y) * bz
        r1 = 2.0 * (x * y + w * z) * bx + (1.0 - 2.0 * (x * x + z * z)) * by + 2.0 * (y * z - w * x) * bz
        r2 = 2.0 * (x * z - w * y) * bx + 2.0 * (y * z + w * x) * by + (1.0 - 2.0 * (x * x + y * y)) * bz
        xfrc[tb, 3] = r1 * xfrc[tb, 2] - r2 * xfrc[tb, 1]
        xfrc[tb, 4] = r2 * xfrc[tb, 0] - r0 * xfrc[tb, 2]
        xfrc[tb, 5] = r0 * xfrc[tb, 1] - r1 * xfrc[tb, 0]
    # abort conditions (MODEL_REFERENCE 2.6); heights from the last sensed kinematics
    fall[0] = 0
    if sd[SA[SA_TRUNK_POS] + 2] <= par[6]:
        fall[0] = 1
    for leg in range(2):
        if sd[SA[SA_POINTS + 5 * leg + 2] + 2] > par[7]:
            fall[0] = 2
    for j in range(nj):
        if phi[j] > hi[j] + par[8] or phi[j] < lo[j] - par[8]:
            fall[0] = 3
    for k in range(qpos.shape[0]):
        if not math.isfinite(qpos[k]) or not math.isfinite(qvel[min(k, qvel.shape[0] - 1)]):
            fall[0] = 4
    if mode == 0:
        # after a reset: the sample of the current state (mj_forward made every sensor current)
        for j in range(nj):
            phiddot[j] = sign[j] * qacc[JD[j]] if JD[j] >= 0 else 0.0
        _fill_sample(phiddot, sd, cfrc_ext, JD, sign, l_ce, v_ce, F, phi, phidot, bodies, sample, OFF, SA, par, grf, CF)


# dtype and dimensions of the arrays among Plant._kargs (all but dt and nsub), in order: the pack of plant_tick
_F, _I = np.float64, np.int64
_TICK_SPEC = ((_F, 1), (_F, 1), (_F, 1), (_F, 1), (_F, 2),                          # qpos qvel qacc sd cfrc_ext
              (_I, 1), (_I, 1), (_F, 1), (_F, 1), (_F, 1), (_F, 1),                 # JQ JD sign offset lo hi
              (_F, 1), (_F, 1), (_F, 1), (_F, 2), (_I, 2), (_I, 2), (_F, 3), (_F, 1),  # A l_ce S MP PJ PM PP C
              (_F, 2), (_F, 2), (_F, 1), (_F, 1), (_F, 2),                          # W r_tau qfrc dof_damping xfrc
              (_I, 1), (_F, 1), (_I, 1), (_I, 1), (_F, 1), (_I, 1),                 # bodies sample OFF SA par fall
              (_F, 2), (_I, 1), (_F, 1), (_F, 2), (_F, 1),                          # CF CA CP biasprm cwork
              (_F, 1), (_F, 1), (np.int32, 1), (np.int32, 1), (np.int32, 1))         # mjData actuator length, moment


# P[_TICK_EXTRA:]: mj_step1's address, mjModel*, mjData*, nsub, mj_step2's address, simscape contact
# (0/1), the first contact actuator
_TICK_EXTRA = SLOT * len(_TICK_SPEC)


@kernel
def _set_push(par, t):
    """The initial push acts on the step that starts at ``t`` while it is enabled (par[11]) and
    ``t`` is before its end (par[12]): sets the flag par[2] that _advance reads."""
    par[2] = 1.0 if par[11] > 0.0 and t < par[12] else 0.0


@kernel
def plant_tick(P, stimulation, t, dt):
    """One tick in one compiled call: hold ``stimulation``, mj_step, then _advance in mode 1 on the
    arrays of the pack ``P`` (packed_args: one argument instead of 30, 1.5 us less per call), with
    the initial push on for the step after this one while ``t`` < its end (par[11], par[12])."""
    _begin_tick(P, stimulation, t)
    _advance_packed(P, 1, dt)


@kernel(inline="always")
def _begin_tick(P, stimulation, t):
    """Hold ``stimulation``, set the push flag for the step after this one, step: mj_step1, the
    simscape contact's forces from the state it made current, mj_step2."""
    S = f64_1d(P, 13)
    if stimulation.shape[0] != S.shape[0]:
        raise ValueError("stimulation: one value per muscle expected (22 for the two legs)")
    for i in range(S.shape[0]):
        S[i] = stimulation[i]
    _set_push(f64_1d(P, 28), t)
    e = _TICK_EXTRA
    call_model_data(P[e], P[e + 1], P[e + 2])
    if P[e + 5] != 0:
        contact_forces(f64_1d(P, 3), i64_1d(P, 31), f64_1d(P, 32), f64_2d(P, 33), P[e + 6], f64_2d(P, 30),
                       f64_1d(P, 34))
    call_model_data(P[e + 4], P[e + 1], P[e + 2])


@kernel(inline="always")
def _advance_packed(P, mode, dt):
    """_advance on the arrays of the pack ``P`` (as plant_tick calls it)."""
    e = _TICK_EXTRA
    _advance(mode, f64_1d(P, 0), f64_1d(P, 1), f64_1d(P, 2), f64_1d(P, 3), f64_2d(P, 4),
             i64_1d(P, 5), i64_1d(P, 6), f64_1d(P, 7), f64_1d(P, 8), f64_1d(P, 9), f64_1d(P, 10),
             f64_1d(P, 11), f64_1d(P, 12), f64_1d(P, 13), f64_2d(P, 14), i64_2d(P, 15), i64_2d(P, 16),
             f64_3d(P, 17), f64_1d(P, 18), dt, P[e + 3],
             f64_2d(P, 19), f64_2d(P, 20), f64_1d(P, 21), f64_1d(P, 22), f64_2d(P, 23),
             i64_1d(P, 24), f64_1d(P, 25), i64_1d(P, 26), i64_1d(P, 27), f64_1d(P, 28), i64_1d(P, 29),
             f64_2d(P, 30), i64_1d(P, 31), f64_1d(P, 32), f64_2d(P, 33), f64_1d(P, 34),
             f64_1d(P, 35), f64_1d(P, 36), i32_1d(P, 37), i32_1d(P, 38), i32_1d(P, 39))


@kernel
def tick_head(P, stimulation, t, dt):
    """plant_tick up to its muscle integration (mode 2); then muscles_part over the muscles in ranges,
    on either of two threads, and tick_tail."""
    _begin_tick(P, stimulation, t)
    _advance_packed(P, 2, dt)


@kernel(inline="always")
def _integrate_range(P, dt, A, l_ce, l_mtu_buf, phi_buf, work, i0, i1):
    """Muscles i0 ... i1 - 1 over the step that tick_head began, with the given state rows and
    scratch (the plant's own, or a thread's copy); the rest from the pack ``P``."""
    W = f64_2d(P, 19)
    nj = i64_1d(P, 5).shape[0]
    e = _TICK_EXTRA
    integrate_muscles_range(A, l_ce, f64_1d(P, 13), W[5, :nj], W[7, :nj], dt, P[e + 3],
                            f64_2d(P, 14), i64_2d(P, 15), i64_2d(P, 16), f64_3d(P, 17), f64_1d(P, 18),
                            l_mtu_buf, f64_2d(P, 20), phi_buf, work, i0, i1)


@kernel
def muscles_part(P, dt, i0, i1, phi_buf):
    """Muscles i0 ... i1 - 1 over the step that tick_head began, in the plant's arrays (on another
    thread: its own ``phi_buf``, one value per joint; the muscle rows it writes are not tick_head's)."""
    W = f64_2d(P, 19)
    nm = f64_1d(P, 11).shape[0]
    _integrate_range(P, dt, f64_1d(P, 11), f64_1d(P, 12), W[12, :nm], phi_buf, W[14:18], i0, i1)


@kernel
def muscles_part_own(P, dt, i0, i1, own):
    """:func:`muscles_part` in the calling thread's own memory ``own`` (8 rows of at least
    max(muscles, joints): A, l_ce, the l_MTU buffer, the joints and four work rows), with the
    range's A and l_ce copied in and back: the same operations on the same values, so the same
    bits, without the two threads writing the cache lines where their muscle ranges meet."""
    A, l_ce = f64_1d(P, 11), f64_1d(P, 12)
    nm = A.shape[0]
    nj = i64_1d(P, 5).shape[0]
    a_own, l_own = own[0, :nm], own[1, :nm]
    for i in range(i0, i1):
        a_own[i] = A[i]
        l_own[i] = l_ce[i]
    _integrate_range(P, dt, a_own, l_own, own[2, :nm], own[3, :nj], own[4:8], i0, i1)
    for i in range(i0, i1):
        A[i] = a_own[i]
        l_ce[i] = l_own[i]


@kernel
def tick_tail(P, dt):
    """The rest of plant_tick after tick_head and muscles_part: prepare the coming step (mode 3)."""
    _advance_packed(P, 3, dt)


# a tick shared by two threads (tick_shared; the fused loop's): the slots of its int64 board M, a
# cache line apart: GO = k once tick k's sample is out (its muscles may start), CLAIM = k once a
# thread has taken the second half, DONE = k once the other thread finished it (DONE_AT: its
# time-stamp counter then, written before DONE); and of the balance B the split may follow
# (the other half's lag behind this one [counts], this half's own time, the ticks measured)
M_GO, M_CLAIM, M_DONE, M_DONE_AT, M_SIZE = 0, 8, 16, 17, 24
B_LAG, B_OWN, B_N = range(3)


@kernel(inline="always")
def tick_shared(P, stimulation, t, dt, k, split, phi_buf, M, B):
    """plant_tick as tick k of a run whose muscles another thread may share: this thread integrates
    muscles 0 ... split - 1, and the rest too unless the other claims them first (M[M_CLAIM] from
    k - 1 to k, once M[M_GO] = k), integrates them (muscles_part_own) and publishes M[M_DONE] = k.
    The muscles are independent, so the bits are plant_tick's whoever integrates which."""
    tick_head(P, stimulation, t, dt)
    store_release(M, M_GO, k)
    mine_start = cycle_count()
    muscles_part(P, dt, 0, split, phi_buf)
    if compare_exchange(M, M_CLAIM, k - 1, k):
        muscles_part(P, dt, split, stimulation.shape[0], phi_buf)
    else:
        mine_done = cycle_count()
        spins = 0
        while load_acquire(M, M_DONE) < k:
            spins = spin_wait(spins)
        B[B_LAG] += M[M_DONE_AT] - mine_done
        B[B_OWN] += mine_done - mine_start
        B[B_N] += 1
    tick_tail(P, dt)


@kernel(inline="always")
def claim_shared(M, k, S, done, end):
    """On the other thread of a shared tick k: wait until its muscles may start; True if this
    thread claimed the second half (integrate it with muscles_part_own, then publish_shared), False
    if the tick's own thread took it, or has done tick k (S[done] >= k) or ends before it (S[end] < k)."""
    spins = 0
    while True:
        if load_acquire(M, M_GO) >= k:
            return compare_exchange(M, M_CLAIM, k - 1, k)
        if load_acquire(S, done) >= k or load_acquire(S, end) < k:
            return False
        spins = spin_wait(spins)


@kernel(inline="always")
def publish_shared(M, k):
    """The claimed half of tick k is integrated: the time-stamp counter then and M[M_DONE] = k."""
    M[M_DONE_AT] = cycle_count()
    store_release(M, M_DONE, k)


@kernel
def _applied_contact_grf(qvel, biasprm, alen, amom, mnnz, madr, mcol, act0, grf):
    """The ground reaction force per foot that the step just taken applied (after mj_step2): each
    contact actuator's affine law at the step's start length and its end velocity through the
    start's moments, F = b0 + b1 L + b2 (J v'), which is what ``implicitfast`` integrates. The law
    evaluated at the start velocity (contact_forces) is right for the normal force but not for
    friction in stick, where its slope is ~1e5 N s/m: summed over 9 s of walking it gave -437 N s
    of horizontal impulse while the body's momentum changed by -5 N s."""
    for i in range(6):
        grf[i] = 0.0
    for sphere in range(8):
        leg = sphere // 4
        for k in range(3):
            row = act0 + 3 * sphere + k
            v = 0.0
            a = madr[row]
            for j in range(mnnz[row]):
                v += amom[a + j] * qvel[mcol[a + j]]
            grf[3 * leg + k] += biasprm[row, 0] + biasprm[row, 1] * alen[row] + biasprm[row, 2] * v


@kernel
def _fill_sample(phiddot, sd, cfrc_ext, JD, sign, l_ce, v_ce, F, phi, phidot, bodies, sample, OFF, SA, par, grf, CF):
    """Write one afferent sample from the stored muscle and joint state and mjData's sensors (and,
    with the simscape contact, the contact forces CF of the same time)."""
    o = OFF
    nm = l_ce.shape[0]
    nj = JD.shape[0]
    for i in range(nm):
        sample[o[0] + i] = l_ce[i]
        sample[o[1] + i] = v_ce[i]
        sample[o[2] + i] = F[i]
    for j in range(nj):
        sample[o[3] + j] = phi[j]
        sample[o[4] + j] = phidot[j]
        sample[o[5] + j] = phiddot[j]
    r = par[5]
    penalty = par[13] != 0.0
    total = 0.0
    cx = 0.0
    cy = 0.0
    for leg in range(2):
        c = 0.0
        load = 0.0
        for k in range(3):
            grf[3 * leg + k] = 0.0
        for s in range(4):
            if penalty:
                adr = SA[SA_CPOINT_POS + 4 * leg + s]
                if sd[adr + 2] < 0.0:     # the contact point penetrates the flat ground
                    c = 1.0
                fs = CF[4 * leg + s, 2]
                for k in range(3):
                    grf[3 * leg + k] += CF[4 * leg + s, k]
            else:
                adr = SA[SA_SPHERES + 4 * leg + s]
                if sd[adr + 2] < r:       # a sphere penetrates the flat ground
                    c = 1.0
                fs = sd[SA[SA_TOUCH + 4 * leg + s]]
            load += fs
            cx += fs * sd[adr]
            cy += fs * sd[adr + 1]
        sample[o[6] + leg] = c
        sample[o[7] + leg] = load
        total += load
        if not penalty:
            for k in range(3):
                grf[3 * leg + k] = cfrc_ext[bodies[1 + leg], 3 + k]
    if total > 0.0:
        sample[o[13]] = cx / total
        sample[o[13] + 1] = cy / total
        sample[o[13] + 2] = 0.0
    else:
        sample[o[13]] = np.nan
        sample[o[13] + 1] = np.nan
        sample[o[13] + 2] = np.nan
    for k in range(3):
        sample[o[8] + k] = sd[SA[SA_TRUNK_POS] + k]
        sample[o[10] + k] = sd[SA[SA_TRUNK_VEL] + k]
        sample[o[11] + k] = sd[SA[SA_TRUNK_ANGVEL] + k]
        sample[o[12] + k] = sd[SA[SA_COM] + k]
    for k in range(4):
        sample[o[9] + k] = sd[SA[SA_TRUNK_QUAT] + k]


class Plant:
    """MuJoCo body with Hill-type muscles; one instance per simulation."""

    def __init__(self, params: ModelParams | str = "human_3d", *, sagittal: bool | None = None,
                 muscles: bool = True, soft_limits: bool = True, fixed_trunk: bool = False,
                 pathways: Pathways | None = None, efferent_capacity: int | None = None):
        """``muscles=False`` / ``soft_limits=False`` switch those joint torques off (for tests of the
        bare rigid-body dynamics); ``fixed_trunk=True`` welds the trunk to the world (legs hanging).

        ``efferent``: the plant's inbound delay line, the stimulation on its way from the spinal
        cord, with the efferent delay of ``pathways`` (default: the shipped table), read as the
        initial activation before the run's first stimulation arrives; ``efferent_capacity``: its
        ring's length in ticks (DelayLine's default where None)."""
        if not isinstance(params, ModelParams):
            params = load_model(params, sagittal=bool(sagittal))
        elif sagittal is not None and sagittal != params.sagittal:
            params = load_model(params.path, sagittal=sagittal, overrides=params.overrides)
        self.params = params
        self.layout = Layout.from_params(params)
        self.afferent_layout = AfferentLayout(self.layout)
        self.angles = AngleMap(params)
        self.muscles = MuscleSet(params)
        self.fixed_trunk = bool(fixed_trunk)
        self.model = mjcf.build_model(params, fixed_trunk=self.fixed_trunk)
        self.data = mujoco.MjData(self.model)
        no_stage_timers()
        m = self.model
        w = params.section("world")
        self.dt = float(m.opt.timestep)
        self.nsub = int(w.get("muscle_substeps", 4))
        nj = self.layout.n_joints
        self.JQ = np.full(nj, -1, dtype=np.int64)
        self.JD = np.full(nj, -1, dtype=np.int64)
        for j, name in enumerate(self.layout.joints):
            jid = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, name)
            if jid >= 0:
                self.JQ[j] = m.jnt_qposadr[jid]
                self.JD[j] = m.jnt_dofadr[jid]
        self.sign = self.angles.sign.astype(float)
        self.offset = self.angles.offset.astype(float)
        self.lo = self.angles.limit_low.astype(float)
        self.hi = self.angles.limit_high.astype(float)
        self.trunk_body = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "trunk")
        self.foot_bodies = np.array([mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, f"foot_{leg}")
                                     for leg in params.legs], dtype=np.int64)
        names = ["trunk_pos", "trunk_quat", "trunk_vel", "trunk_angvel", "com", "com_vel"]
        names += [f"{pt}_{leg}_pos" for leg in params.legs for pt in mjcf.BODY_POINTS]
        names += [f"{nm}_{leg}_pos" for leg in params.legs for nm in mjcf.FOOT_SPHERES]
        names += [f"{nm}_{leg}_point_pos" for leg in params.legs for nm in mjcf.FOOT_SPHERES]
        names += [f"{nm}_{leg}_point_vel" for leg in params.legs for nm in mjcf.FOOT_SPHERES]
        names += [f"{nm}_{leg}_touch" for leg in params.legs for nm in mjcf.FOOT_SPHERES]
        self.SA = np.array([m.sensor_adr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SENSOR, n)] for n in names],
                           dtype=np.int64)
        assert len(self.SA) == SA_SIZE
        # sensordata address of each body point (the gait measures read them every 10 ms)
        self._point_adr = {f"{pt}_{leg}": int(self.SA[SA_POINTS + len(mjcf.BODY_POINTS) * li + k])
                           for li, leg in enumerate(params.legs) for k, pt in enumerate(mjcf.BODY_POINTS)}
        self._point_adr["trunk_ref"] = int(self.SA[SA_TRUNK_POS])
        sl = params.section("soft_limits")
        ab = params.section("abort")
        c = params.section("contact")
        self._push = params.section("initial_state")["initial_push"]
        self.par = np.array([math.degrees(1.0) * sl["stiffness_n_m_per_deg"],      # N m / rad
                             math.radians(sl["velocity_scale_deg_s"]),              # rad / s
                             0.0, float(self._push["gain_n_per_m_s"]), 0.0, float(c["sphere_radius_m"]),
                             float(ab["min_trunk_height_m"]), float(ab["max_ankle_height_m"]),
                             math.radians(sl["abort_beyond_deg"]), 1.0, 1.0, 0.0, 0.0, 0.0,
                             *(-np.asarray(params.section("segments")["trunk"]["com_m"], dtype=float)),
                             0.0])      # par[17]: the first contact actuator (set below)
        at = self._push.get("applied_at", "trunk_reference")
        if at not in ("trunk_reference", "trunk_com"):
            raise ValueError(f"initial_state.initial_push.applied_at: {at!r} is not 'trunk_reference' or 'trunk_com'")
        if at == "trunk_com":
            self.par[14:17] = 0.0
        self.contact_model = mjcf.contact_model(params)
        self.par[13] = 1.0 if self.contact_model == "simscape" else 0.0
        # the simscape contact: its parameters, the force on each contact point [N] (world) at the
        # last completed sample, and the sensordata addresses of the points' positions and velocities
        self.contact_par = contact_parameters(c) if self.contact_model == "simscape" else np.zeros(CP_SIZE)
        self.contact_force = np.zeros((8, 3))
        self._contact_adr = np.concatenate([self.SA[SA_CPOINT_POS:SA_CPOINT_POS + 8],
                                            self.SA[SA_CPOINT_VEL:SA_CPOINT_VEL + 8]]).astype(np.int64)
        self._contact_work = np.zeros(6)
        self._biasprm = m.actuator_biasprm if m.nu else np.zeros((0, 10))
        a0 = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_ACTUATOR, f"contact_{mjcf.FOOT_SPHERES[0]}_{params.legs[0]}_x")
        self._contact_act0 = int(a0)
        self.par[17] = float(max(a0, 0))
        if self.contact_model == "simscape" and (a0 < 0 or m.nu != a0 + 24):
            raise RuntimeError("the simscape contact's 24 actuators are missing from the generated model")
        self.par[9] = 1.0 if muscles else 0.0
        self.par[10] = 1.0 if soft_limits else 0.0
        n = self.muscles.n
        self.A = np.zeros(n)
        self.l_ce = np.zeros(n)
        self.r_tau = np.zeros((n, 2))
        # float workspace of the kernel (see _advance); named views below
        self._W = np.zeros((19, max(n, nj, 6)))
        W = self._W
        self.l_mtu, self.v_ce, self.F, self.f_l, self.f_v = W[0, :n], W[1, :n], W[2, :n], W[3, :n], W[4, :n]
        self.phi, self.phidot = W[5, :nj], W[6, :nj]
        self.tau_muscle, self.tau_limit, self.limit_damping = W[8, :nj], W[9, :nj], W[10, :nj]
        # ground reaction force per foot [N] (world): over the step from the last completed sample (the
        # simscape contact: what the implicit step applied), at that sample (mujoco contact)
        self.grf = W[13, :6].reshape(2, 3)
        self.sample = self.afferent_layout.empty()
        self._bodies = np.array([self.trunk_body, *self.foot_bodies], dtype=np.int64)
        self._fall = np.zeros(1, dtype=np.int64)
        self.stimulation = np.zeros(n)
        self.efferent = DelayLine(n, (pathways or Pathways.load()).efferent_ticks,
                                  initial=self.muscles.initial_activation, capacity=efferent_capacity)
        # cached views of MuJoCo's arrays (each attribute access creates a new view)
        d = self.data
        self._qpos, self._qvel, self._qacc, self._sd = d.qpos, d.qvel, d.qacc, d.sensordata
        self._qfrc, self._xfrc, self._cfrc = d.qfrc_applied, d.xfrc_applied, d.cfrc_ext
        self._dof_damping = m.dof_damping
        self.time = 0.0
        self.tick_index = 0
        self.v_init = float(self._push["default_speed_m_s"])
        self.par[12] = float(self._push["duration_s"]) - 1e-9     # the push's end (_set_push)
        self.push_enabled = True
        # the kernels' arguments after ``mode``: arrays updated in place, never rebound
        ms = self.muscles
        self._kargs = (self._qpos, self._qvel, self._qacc, self._sd, self._cfrc, self.JQ, self.JD, self.sign,
                       self.offset, self.lo, self.hi, self.A, self.l_ce, self.stimulation, ms.MP, ms.PJ, ms.PM, ms.PP,
                       ms.C, self.dt, self.nsub, self._W, self.r_tau, self._qfrc, self._dof_damping, self._xfrc,
                       self._bodies, self.sample, self.afferent_layout.offsets, self.SA, self.par, self._fall,
                       self.contact_force, self._contact_adr, self.contact_par, self._biasprm, self._contact_work,
                       d.actuator_length, d.actuator_moment, d.moment_rownnz, d.moment_rowadr, d.moment_colind)
        self._fn = function_table()
        self._m_adr, self._d_adr = address(self.model), address(self.data)
        self._pack = Pack([a for a in self._kargs if isinstance(a, np.ndarray)], _TICK_SPEC,
                          extra=(int(self._fn[MJ_STEP1]), self._m_adr, self._d_adr, self.nsub, int(self._fn[MJ_STEP2]),
                                 int(self.par[13]), self._contact_act0))
        self.reset()

    # ------------------------------------------------------------------ state
    def reset(self, initial_speed: float | None = None, joint_angles: dict | None = None,
              trunk_velocity=None, trunk_position=None, trunk_rpy=None, place_on_ground: bool = False,
              push: bool = True) -> np.ndarray:
        """Put the body in its initial state (MODEL_REFERENCE 2.6), or a variant of it.

        ``initial_speed``: target of the initial push [m/s] (v_init); ``joint_angles``: overrides
        of internal angles by joint name [rad]; ``trunk_velocity``, ``trunk_position`` [m] and
        ``trunk_rpy`` (roll, pitch, yaw [rad], pitch > 0 leans forward) override the trunk state;
        ``place_on_ground`` shifts the body vertically so that its lowest contact sphere just
        touches the ground; ``push=False`` disables the initial push. Returns the afferent sample
        of the initial state (what the nervous system would sense at rest before t = 0).
        """
        p = self.params
        m, d = self.model, self.data
        mujoco.mj_resetData(m, d)
        # the model's arrays the ticks rewrite (soft-limit damping, contact biases) start from
        # nothing, so that a reset does not depend on the run before it
        self._dof_damping[:] = 0.0
        self._biasprm[:] = 0.0
        ini = p.section("initial_state")
        if initial_speed is not None:
            v = float(initial_speed)
            if not math.isfinite(v) or v < 0.0 or v > 5.0:
                raise ValueError(f"initial_speed: {initial_speed!r} is not allowed (finite, 0 to 5 m/s)")
            self.v_init = v
        phi = np.zeros(self.layout.n_joints)
        for li, leg in enumerate(p.legs):
            phi[self.layout.leg_joints(li)] = np.radians(ini["joint_angles_deg"][leg])
        for name, val in (joint_angles or {}).items():
            phi[self.layout.joint(name)] = float(val)
        if p.sagittal:
            for leg in p.legs:
                phi[self.layout.joint(f"hip_abd_{leg}")] = 0.0
        q = self.angles.q_from_phi(phi)
        for j in range(self.layout.n_joints):
            if self.JQ[j] >= 0:
                d.qpos[self.JQ[j]] = q[j]
        pos = list(ini["trunk_position_m"] if trunk_position is None else trunk_position)
        vel = ini["trunk_velocity_m_s"] if trunk_velocity is None else trunk_velocity
        rpy = [ini["trunk_roll_rad"], ini["trunk_pitch_rad"], ini["trunk_yaw_rad"]] if trunk_rpy is None else trunk_rpy
        self.push_enabled = bool(push)
        if self.fixed_trunk:
            pass
        elif p.sagittal:
            def adr(name, kind="qpos"):
                jid = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, name)
                return m.jnt_qposadr[jid] if kind == "qpos" else m.jnt_dofadr[jid]
            # the trunk body is declared at the initial height, so trunk_z is relative to it
            d.qpos[adr("trunk_x")] = pos[0]
            d.qpos[adr("trunk_z")] = pos[2] - m.body_pos[self.trunk_body][2]
            d.qpos[adr("trunk_pitch")] = rpy[1]
            d.qvel[adr("trunk_x", "dof")] = vel[0]
            d.qvel[adr("trunk_z", "dof")] = vel[2]
        else:
            d.qpos[0:3] = pos            # the free joint's position is absolute
            quat = np.zeros(4)
            mujoco.mju_euler2Quat(quat, np.array(rpy, dtype=float), "xyz")
            d.qpos[3:7] = quat
            d.qvel[0:3] = vel
        self.A[:] = self.muscles.initial_activation
        self.l_ce[:] = initial_ce_length(self.muscles, phi)
        self.stimulation[:] = self.muscles.initial_activation
        self.efferent.reset()
        self.time = 0.0
        self.tick_index = 0
        self._W[:] = 0.0
        self.sample[:] = 0.0
        mujoco.mj_forward(m, d)
        if place_on_ground:
            r = float(p.section("contact")["sphere_radius_m"])
            lowest = min(self._sd[self.SA[SA_SPHERES + k] + 2] for k in range(8)) - r
            if self.fixed_trunk:
                raise ValueError("place_on_ground: not possible with a fixed trunk")
            zadr = (m.jnt_qposadr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, "trunk_z")]
                    if p.sagittal else 2)
            d.qpos[zadr] -= lowest
            mujoco.mj_forward(m, d)
        self._prepare_first_step()
        return self.sample

    def set_state(self, qpos, qvel, activation, ce_length_m, time_s: float) -> None:
        """Put the body (MuJoCo qpos, qvel) and the muscles (activations, fibre lengths [m]) into a
        given state at ``time_s`` (a whole tick), e.g. another simulator's for a replay, and prepare
        the coming step as :meth:`reset` does (contact forces, joint torques, soft limits)."""
        m, d = self.model, self.data
        d.qpos[:] = qpos
        d.qvel[:] = qvel
        self.A[:] = activation
        self.l_ce[:] = ce_length_m
        self.tick_index = int(round(time_s / self.dt))
        self.time = self.tick_index * self.dt
        mujoco.mj_forward(m, d)
        self._prepare_first_step()

    def _prepare_first_step(self) -> None:
        """After mj_forward on a state set from outside: the simscape contact's forces and the
        accelerations with them in place, then the kernel's prepare part (joint torques, limits)."""
        if self.par[13]:
            self._contact_now()
            mujoco.mj_forward(self.model, self.data)
        self._run_kernel(0)

    # the kernels read the push settings from par: v_init (par[4]), push on (par[11]), its end (par[12])
    @property
    def v_init(self) -> float:
        """Target speed of the initial push [m/s]."""
        return float(self.par[4])

    @v_init.setter
    def v_init(self, value: float) -> None:
        self.par[4] = float(value)

    @property
    def push_enabled(self) -> bool:
        """Whether the initial push acts (during the first ``initial_push.duration_s``)."""
        return bool(self.par[11] > 0.0)

    @push_enabled.setter
    def push_enabled(self, value: bool) -> None:
        self.par[11] = 1.0 if value else 0.0

    def _contact_now(self) -> None:
        """The simscape contact's forces (and actuator biases) of the current sensed state."""
        contact_forces(self._sd, self._contact_adr, self.contact_par, self._biasprm, self._contact_act0,
                       self.contact_force, self._contact_work)

    def _run_kernel(self, mode: int) -> None:
        # the push acts for t <= duration_s: during the steps that start before duration_s
        _set_push(self.par, self.time)
        _advance(mode, *self._kargs)

    # ------------------------------------------------------------------ stepping
    def tick(self, stimulation: np.ndarray) -> np.ndarray:
        """Advance one control tick with ``stimulation`` (22 values, clipped to [0.001, 1]) held.

        Returns the completed afferent sample of the tick's start time (a buffer that the next
        tick overwrites: copy it to keep it). ``self.time`` is then the tick's end time.
        """
        if type(stimulation) is not np.ndarray or stimulation.ndim != 1:
            stimulation = np.broadcast_to(np.asarray(stimulation, dtype=float), self.stimulation.shape)
        self.tick_index += 1
        self.time = self.tick_index * self.dt
        # the kernel sets the push flag for the step after this one (its prepare part) from time
        plant_tick(self._pack.P, stimulation, self.time, self.dt)
        return self.sample

    def step(self, stimulation: np.ndarray, duration_s: float) -> None:
        """Advance ``duration_s`` (a whole number of ticks) with the stimulation held."""
        n = int(round(duration_s / self.dt))
        if n < 0 or abs(n * self.dt - duration_s) > 1e-9:
            raise ValueError(f"duration_s: {duration_s} is not a non-negative multiple of the tick {self.dt} s")
        for _ in range(n):
            self.tick(stimulation)
            if self.fallen:
                break

    # ------------------------------------------------------------------ reading
    @property
    def fallen(self) -> str | None:
        """None while the run may go on, else the abort condition that ended it."""
        code = self._fall[0]
        return FALL_REASONS.get(int(code)) if code else None

    def body_point(self, name: str) -> np.ndarray:
        """World position of a body point (``ankle_l``, ``heel_r``, ``hip_l``, ``ball_r``, ``knee_l``,
        ``trunk_ref``) at the current time."""
        a = self._point_adr.get(name)
        if a is None:
            raise ValueError(f"body point {name!r} is not one of {sorted(self._point_adr)}")
        return self._sd[a:a + 3].copy()

    def body_points(self) -> dict:
        """All body points (see body_point) by name, each a new array [m]."""
        sd = self._sd
        return {n: sd[a:a + 3].copy() for n, a in self._point_adr.items()}

    def trunk_velocity(self) -> np.ndarray:
        """Velocity of the trunk reference point [m/s] (world) at the current time."""
        a = self.SA[SA_TRUNK_VEL]
        return self._sd[a:a + 3].copy()

    def point_address(self, name: str) -> int:
        """Where a body point (see body_point) starts in ``sensordata``."""
        if name not in self._point_adr:
            raise ValueError(f"body point {name!r} is not one of {sorted(self._point_adr)}")
        return self._point_adr[name]

    # ------------------------------------------------------------------ the compiled tick
    # (what the fused in-process loop hands plant_tick, or tick_head, muscles_part and tick_tail)
    @property
    def tick_pack(self) -> np.ndarray:
        """plant_tick's pack of the plant's arrays."""
        return self._pack.P

    @property
    def joint_buffer(self) -> np.ndarray:
        """The per-joint scratch row that muscles_part integrates in (the one plant_tick uses)."""
        return self._W[11, :len(self.JQ)]

    @property
    def sensordata(self) -> np.ndarray:
        """MuJoCo's sensordata, the view the ticks write (body points at point_address)."""
        return self._sd

    @property
    def fall_code(self) -> np.ndarray:
        """The tick's abort condition as one int (0 or a FALL_* code), the array the ticks write."""
        return self._fall

    @property
    def actuator_bias(self) -> np.ndarray:
        """The actuators' bias parameters the ticks set for the simscape contact (mjModel.actuator_biasprm)."""
        return self._biasprm

    def kinetic_energy(self) -> float:
        mujoco.mj_energyVel(self.model, self.data)
        return float(self.data.energy[1])

    def potential_energy(self) -> float:
        mujoco.mj_energyPos(self.model, self.data)
        return float(self.data.energy[0])

    @property
    def com(self) -> np.ndarray:
        a = self.SA[SA_COM]
        return self._sd[a:a + 3].copy()

    @property
    def com_velocity(self) -> np.ndarray:
        a = self.SA[SA_COM_VEL]
        return self._sd[a:a + 3].copy()


__all__ = ["Plant", "LEFT", "RIGHT", "FALL_REASONS"]
