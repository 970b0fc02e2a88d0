"""Hill-type muscle-tendon units (Geyer et al. 2003; Geyer & Herr 2010), all 22 at once.

MODEL_REFERENCE sections 3.1-3.3. States per muscle: activation A and contractile-element
length l_ce [m]. Inputs: stimulation S in [0.001, 1] and internal joint angles phi [rad].

    dA/dt    = (S - A) / tau                                     excitation-contraction coupling
    f_l(l)   = exp(ln(c) |(l/l_opt - 1)/w|^3)                    CE force-length
    f_se     = ((l_se/l_slack - 1)/eps_ref)^2, l_se > l_slack    series elastic (tendon), F = F_max f_se
    f_pe     = ((l/l_opt - 1)/w)^2, l > l_opt                    parallel elastic
    f_be     = ((l/l_opt - (1 - w))/(w/2))^2, l < (1 - w) l_opt  buffer elastic
    f_v      = (f_se + f_be) / (A f_l + f_pe + eps)              force equilibrium as implemented [S]
    dl_ce/dt = v_max fv_inverse(f_v)                             CE-length ODE
    l_MTU    = l_opt + l_slack + sum_j s rho Delta l_j(phi_j)    MTU length (section 3.2)
    tau_j    = -s r_j(phi_j) F                                   joint torque (internal convention)

The kernels are compiled with numba so the per-step cost stays far below MuJoCo's own.
The CE-length ODE is stiff where A f_l is small; it is integrated with an L-stable second-order
Rosenbrock step on ``muscle_substeps`` sub-steps, activation exactly (exponential) for a held S.
docs/CONVERGENCE.md records the step-size study that fixes these choices.
"""
from __future__ import annotations

import math

import numpy as np

from flexgait_common.compiled import kernel

from .params import ModelParams

# column indices of the per-muscle parameter table MP
F_MAX, L_OPT, V_MAX, L_SLACK = 0, 1, 2, 3
# column indices of the per-pair table PP[muscle, pair, :]
P_PHI_REF, P_RHO, P_S, P_R0, P_RMAX, P_C0, P_PHIMAX, P_C1 = range(8)
MODEL_NONE, MODEL_CONST, MODEL_VAR = -1, 0, 1
# constants vector
C_TAU, C_W, C_RES, C_N, C_K, C_EPS, C_ECC, C_FLOOR, C_SMIN, C_SMAX, C_LNRES = range(11)

_EPS = float(np.finfo(float).eps)  # MATLAB's eps, as in the original force equilibrium


class MuscleSet:
    """Parameter tables of all muscles (both legs) in channel order, ready for the kernels."""

    def __init__(self, p: ModelParams):
        per_leg = len(p.muscles)
        n = per_leg * len(p.legs)
        joint_types = [j.name for j in p.joints]
        self.n = n
        self.names = p.muscle_names
        self.MP = np.zeros((n, 4))
        self.PJ = np.full((n, 2), -1, dtype=np.int64)       # joint channel of each pair
        self.PM = np.full((n, 2), MODEL_NONE, dtype=np.int64)
        self.PP = np.zeros((n, 2, 8))
        for leg_i, _leg in enumerate(p.legs):
            for k, m in enumerate(p.muscles):
                i = leg_i * per_leg + k
                self.MP[i] = (m.f_max, m.l_opt, m.v_max, m.l_slack)
                for pi, mj in enumerate(m.joints):
                    self.PJ[i, pi] = leg_i * len(joint_types) + joint_types.index(mj.joint)
                    row = self.PP[i, pi]
                    row[P_PHI_REF], row[P_RHO], row[P_S] = mj.phi_ref, mj.rho, mj.s
                    if mj.model == "const":
                        self.PM[i, pi] = MODEL_CONST
                        row[P_R0] = mj.r0
                    else:
                        self.PM[i, pi] = MODEL_VAR
                        c0 = (mj.r_max - mj.r_min) / (mj.phi_min - mj.phi_max) ** 2
                        c1 = (c0 / 3.0) * (mj.phi_ref - mj.phi_max) ** 3 - mj.r_max * mj.phi_ref
                        row[P_RMAX], row[P_C0], row[P_PHIMAX], row[P_C1] = mj.r_max, c0, mj.phi_max, c1
        mc = p.section("muscle_constants")
        self.C = np.array([mc["activation_time_constant_s"], mc["fl_width"], mc["fl_residual"],
                           mc["eccentric_enhancement"], mc["fv_shape"], mc["tendon_reference_strain"],
                           mc["eccentric_slope"], mc["force_velocity_floor_slope"],
                           mc["min_stimulation"], mc["max_stimulation"],
                           math.log(mc["fl_residual"])], dtype=float)   # ln(c), used every evaluation
        self.initial_activation = float(mc["initial_activation"])

    @property
    def f_max(self):
        return self.MP[:, F_MAX]

    @property
    def l_opt(self):
        return self.MP[:, L_OPT]


# ----------------------------------------------------------------------------- scalar laws
@kernel(inline="always")
def force_length(l_norm, w, c):
    """f_l = exp(ln(c) |(l/l_opt - 1)/w|^3); 1 at l_opt, c at l_opt (1 +- w)."""
    x = abs((l_norm - 1.0) / w)
    return math.exp(math.log(c) * x * x * x)


@kernel(inline="always")
def force_velocity(v_norm, N, K, ecc):
    """Forward f-v relation, v_norm = v_ce/v_max (lengthening > 0).

    concentric: f_v = (1 + v)/(1 - K v); eccentric: f_v = N + (N - 1)(v - 1)/(1 + ecc K v).
    """
    if v_norm <= 0.0:
        return (1.0 + v_norm) / (1.0 - K * v_norm)
    return N + (N - 1.0) * (v_norm - 1.0) / (1.0 + ecc * K * v_norm)


@kernel(inline="always")
def force_velocity_inverse(fv, N, K, ecc, floor_slope):
    """Normalized CE velocity from f_v (section 3.3 item 7), with the steep continuation past N."""
    if fv <= 1.0:
        return (fv - 1.0) / (1.0 + K * fv)
    if fv <= N:
        x = (fv - N) / (N - 1.0)
        return (x + 1.0) / (1.0 - ecc * K * x)
    return 1.0 + floor_slope * (fv - N)


@kernel(inline="always")
def tendon_force_norm(l_se, l_slack, eps_ref):
    """f_se = ((l_se/l_slack - 1)/eps_ref)^2 for a stretched tendon, else 0."""
    if l_se <= l_slack:
        return 0.0
    x = (l_se / l_slack - 1.0) / eps_ref
    return x * x


@kernel(inline="always")
def _ce_velocity(A, l_ce, l_mtu, l_opt, l_slack, v_max, C, with_jacobian=True):
    """CE velocity [m/s], f_l, f_v, f_se and d v_ce / d l_ce at a state (section 3.3 item 6).

    ``with_jacobian=False`` skips the derivative (returned as 0): inlined with a constant flag the
    compiler drops that arithmetic, and v, f_l, f_v, f_se are the same expressions either way.
    """
    w = C[C_W]
    ln = l_ce / l_opt
    # tendon
    fse = 0.0
    dfse = 0.0  # d f_se / d l_ce
    l_se = l_mtu - l_ce
    if l_se > l_slack:
        x = (l_se / l_slack - 1.0) / C[C_EPS]
        fse = x * x
        if with_jacobian:
            dfse = -2.0 * x / (C[C_EPS] * l_slack)
    # force-length
    u = (ln - 1.0) / w
    au = abs(u)
    lnc = C[C_LNRES]
    fl = math.exp(lnc * au * au * au)
    dfl = 0.0
    if with_jacobian:
        dfl = fl * lnc * 3.0 * au * u / (w * l_opt)   # d f_l / d l_ce
    fpe = 0.0
    dfpe = 0.0
    if ln > 1.0:
        fpe = u * u
        if with_jacobian:
            dfpe = 2.0 * u / (w * l_opt)
    fbe = 0.0
    dfbe = 0.0
    if ln < 1.0 - w:
        x = (ln - (1.0 - w)) / (0.5 * w)
        fbe = x * x
        if with_jacobian:
            dfbe = 2.0 * x / (0.5 * w * l_opt)
    num = fse + fbe
    den = A * fl + fpe + _EPS
    fv = num / den
    dfv = 0.0
    if with_jacobian:
        dfv = ((dfse + dfbe) * den - num * (A * dfl + dfpe)) / (den * den)
    N, K, ecc = C[C_N], C[C_K], C[C_ECC]
    if fv <= 1.0:
        q = 1.0 + K * fv
        vn = (fv - 1.0) / q
        dvn = (1.0 + K) / (q * q) if with_jacobian else 0.0
    elif fv <= N:
        x = (fv - N) / (N - 1.0)
        q = 1.0 - ecc * K * x
        vn = (x + 1.0) / q
        dvn = (1.0 + ecc * K) / (q * q) / (N - 1.0) if with_jacobian else 0.0
    else:
        vn = 1.0 + C[C_FLOOR] * (fv - N)
        dvn = C[C_FLOOR]
    return v_max * vn, fl, fv, fse, v_max * dvn * dfv


# ----------------------------------------------------------------------------- geometry
@kernel(inline="always")
def mtu_geometry(phi, MP, PJ, PM, PP, l_mtu, r_tau, with_arms=True):
    """MTU lengths and torque moment arms for internal angles ``phi`` (section 3.2).

    Writes ``l_mtu[i]`` [m] and ``r_tau[i, k]`` = d tau_joint / d F for pair k [m], i.e. -s r(phi)
    (left untouched with ``with_arms=False``: the CE-length ODE needs the lengths alone).
    Constant arm: Delta l = r0 (phi - phi_ref). Variable arm: r = r_max - c0 (phi - phi_max)^2,
    Delta l = c1 + r_max phi - (c0/3)(phi - phi_max)^3 (zero at phi_ref).
    """
    mtu_geometry_range(phi, MP, PJ, PM, PP, l_mtu, r_tau, with_arms, 0, MP.shape[0])


@kernel(inline="always")
def mtu_geometry_range(phi, MP, PJ, PM, PP, l_mtu, r_tau, with_arms, i0, i1):
    """:func:`mtu_geometry` for muscles i0 ... i1 - 1 only (each muscle's geometry is its own)."""
    for i in range(i0, i1):
        L = MP[i, L_OPT] + MP[i, L_SLACK]
        for k in range(2):
            model = PM[i, k]
            if model == MODEL_NONE:
                if with_arms:
                    r_tau[i, k] = 0.0
                continue
            ph = phi[PJ[i, k]]
            row = PP[i, k]
            if model == MODEL_CONST:
                dl = row[P_R0] * (ph - row[P_PHI_REF])
                r = row[P_R0]
            else:
                d = ph - row[P_PHIMAX]
                r = row[P_RMAX] - row[P_C0] * d * d
                dl = row[P_C1] + row[P_RMAX] * ph - (row[P_C0] / 3.0) * d * d * d
            L += row[P_S] * row[P_RHO] * dl
            if with_arms:
                r_tau[i, k] = -row[P_S] * r
        l_mtu[i] = L


@kernel
def joint_torques(F, PJ, r_tau, tau):
    """tau_j = sum_i r_tau[i, k] F_i over the pairs that act on joint j (internal convention)."""
    tau[:] = 0.0
    for i in range(F.shape[0]):
        for k in range(2):
            j = PJ[i, k]
            if j >= 0:
                tau[j] += r_tau[i, k] * F[i]


# ----------------------------------------------------------------------------- dynamics
@kernel
def muscle_state_outputs(A, l_ce, l_mtu, MP, C, v_ce, F, f_l, f_v):
    """Sensor-level outputs at the current state: v_ce [m/s], F [N], f_l, f_v."""
    for i in range(A.shape[0]):
        v, fl, fv, fse, _ = _ce_velocity(A[i], l_ce[i], l_mtu[i], MP[i, L_OPT], MP[i, L_SLACK], MP[i, V_MAX], C,
                                         False)
        v_ce[i] = v
        F[i] = MP[i, F_MAX] * fse
        f_l[i] = fl
        f_v[i] = fv


_GAMMA = 1.0 + 1.0 / math.sqrt(2.0)  # ROS2 (Verwer et al. 1999): L-stable, second order


@kernel
def integrate_muscles(A, l_ce, S, phi0, phi1, dt, nsub, MP, PJ, PM, PP, C, l_mtu_buf, r_buf, phi_buf, work):
    """Advance A and l_ce over one body step of ``dt`` for held stimulation S.

    The joints move linearly from phi0 to phi1 (the body step's start and end), so l_MTU(t) is
    known over the step. Sub-steps h = dt/nsub. Activation is integrated exactly for the held S,
    A(t + h) = S + (A - S) exp(-h/tau). The CE-length ODE l' = v(l, t) is stiff where A f_l is
    small; it takes a two-stage Rosenbrock step (ROS2, gamma = 1 + 1/sqrt 2, Verwer et al. 1999),
    L-stable and second order, with the analytic Jacobian J = dv/dl:
        k1 = v(l_n, t_n) / (1 - gamma h J)
        k2 = (v(l_n + h k1, t_n+1) - 2 k1) / (1 - gamma h J)
        l_n+1 = l_n + h (3 k1 + k2) / 2
    (J is clamped to <= 0 so that the step never amplifies; where v grows with l the system is
    locally unstable and the explicit part carries it). ``work`` is a (4, n) work buffer.

    Each stage runs over all muscles before the next starts: the muscles are independent, so the
    processor overlaps their division and exp chains, where one muscle's two stages in a row would
    be one long dependent chain (0.3 us less per tick; the same operations, the same bits).
    """
    integrate_muscles_range(A, l_ce, S, phi0, phi1, dt, nsub, MP, PJ, PM, PP, C, l_mtu_buf, r_buf, phi_buf, work,
                            0, A.shape[0])


@kernel(inline="always")
def integrate_muscles_range(A, l_ce, S, phi0, phi1, dt, nsub, MP, PJ, PM, PP, C, l_mtu_buf, r_buf, phi_buf, work,
                            i0, i1):
    """:func:`integrate_muscles` for muscles i0 ... i1 - 1 only: the muscles are independent, so
    two threads may each integrate a range (each with its own ``phi_buf``; the per-muscle rows of
    ``A``, ``l_ce``, ``l_mtu_buf`` and ``work`` they write are disjoint), with the bits of one call."""
    nj = phi0.shape[0]
    h = dt / nsub
    decay = math.exp(-h / C[C_TAU])
    smin, smax = C[C_SMIN], C[C_SMAX]
    lm_start, k1, wgt, a1 = work[0], work[1], work[2], work[3]
    # geometry at the first sub-step's start
    for j in range(nj):
        phi_buf[j] = phi0[j]
    mtu_geometry_range(phi_buf, MP, PJ, PM, PP, l_mtu_buf, r_buf, False, i0, i1)
    for i in range(i0, i1):
        lm_start[i] = l_mtu_buf[i]
    for s in range(nsub):
        frac = (s + 1.0) / nsub
        for j in range(nj):
            phi_buf[j] = phi0[j] + (phi1[j] - phi0[j]) * frac
        mtu_geometry_range(phi_buf, MP, PJ, PM, PP, l_mtu_buf, r_buf, False, i0, i1)   # l_MTU at the sub-step's end
        for i in range(i0, i1):        # stage 1 at (t_n, l_n)
            si = min(max(S[i], smin), smax)
            a1[i] = si + (A[i] - si) * decay
            v0, _, _, _, jac = _ce_velocity(A[i], l_ce[i], lm_start[i], MP[i, L_OPT], MP[i, L_SLACK], MP[i, V_MAX],
                                            C, True)
            if jac > 0.0:
                jac = 0.0
            wgt[i] = 1.0 / (1.0 - _GAMMA * h * jac)
            k1[i] = v0 * wgt[i]
        for i in range(i0, i1):        # stage 2 at (t_n+1, l_n + h k1)
            v1, _, _, _, _ = _ce_velocity(a1[i], l_ce[i] + h * k1[i], l_mtu_buf[i], MP[i, L_OPT], MP[i, L_SLACK],
                                          MP[i, V_MAX], C, False)
            k2 = (v1 - 2.0 * k1[i]) * wgt[i]
            l_ce[i] += h * (1.5 * k1[i] + 0.5 * k2)
            A[i] = a1[i]
            lm_start[i] = l_mtu_buf[i]


@kernel
def soft_limit_torques(phi, phidot, lo, hi, k, w_max, tau, damping):
    """Joint soft limits (section 2.4), internal convention.

    Beyond hi: tau = -k (phi - hi)(1 + phidot/w_max) while (1 + phidot/w_max) > 0;
    below lo:  tau =  k (lo - phi)(1 - phidot/w_max) while (1 - phidot/w_max) > 0.
    Returns the spring part in ``tau`` and the velocity coefficient in ``damping`` (so that
    tau_total = tau - damping * phidot): the plant hands the damping to MuJoCo's implicit joint
    damping, because k (phi - hi)/w_max reaches ~1e3 N m s/rad, far beyond an explicit 1 ms step
    on a 0.006 kg m^2 foot.
    """
    for j in range(phi.shape[0]):
        tau[j] = 0.0
        damping[j] = 0.0
        if phi[j] > hi[j]:
            if 1.0 + phidot[j] / w_max > 0.0:
                tau[j] = -k * (phi[j] - hi[j])
                damping[j] = k * (phi[j] - hi[j]) / w_max
        elif phi[j] < lo[j]:
            if 1.0 - phidot[j] / w_max > 0.0:
                tau[j] = k * (lo[j] - phi[j])
                damping[j] = k * (lo[j] - phi[j]) / w_max


def initial_ce_length(ms: MuscleSet, phi) -> np.ndarray:
    """l_ce(0) = l_MTU(0) - l_slack: the tendon starts at slack (section 3.3 item 8)."""
    l_mtu = np.zeros(ms.n)
    r = np.zeros((ms.n, 2))
    mtu_geometry(np.asarray(phi, float), ms.MP, ms.PJ, ms.PM, ms.PP, l_mtu, r)
    return l_mtu - ms.MP[:, L_SLACK]
