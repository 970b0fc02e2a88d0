"""Muscle force sharing: desired joint torques of one leg -> desired muscle forces.

Paper eq. 6 (Ramadan, Meischein & Reimann 2022, section 2.2.2 and appendix A1) and
MODEL_REFERENCE section 5.6:

    F = argmin sum_i F_i^2   subject to   R(theta) F = tau,   F >= 0            (eq. 6)

R [m] holds the torque moment arms d tau_j / d F_i of ``flexgait_sim.muscles.mtu_geometry``
(the one definition of the moment arms, section 3.2). All angles are internal (Geyer) angles
in rad and all torques internal-convention joint torques in N m: a positive torque increases
the internal angle (hip extension, hip abduction, knee extension, ankle plantarflexion).

The frontal plane (hip_abd) has no redundancy across planes: its muscles span only that joint.
Eq. 6 restricted to one joint has the closed form F_i = max(0, r_i tau / S) with
S = sum of r_k^2 over the muscles whose arm has the sign of tau; with one abductor and one
adductor this is F_HAB = max(0, tau/r_HAB), F_HAD = max(0, -tau/r_HAD) (section 5.6).

The sagittal plane (9 muscles over hip_flex, knee, ankle) is solved either exactly with an
active-set QP (Goldfarb-Idnani, ``quadprog``) or by the feed-forward network of appendix A1,
trained by ``flexgait_supraspinal.train_force_network`` and evaluated here by a numba kernel.
"""
from __future__ import annotations

import hashlib
import json
import math
import pathlib
from dataclasses import dataclass
from importlib import resources

import numpy as np
import quadprog
from scipy.optimize import nnls

from flexgait_common.compiled import kernel
from flexgait_common.files import read_npz
from flexgait_sim.muscles import MuscleSet, mtu_geometry
from flexgait_sim.params import ModelParams

SAGITTAL_JOINTS = ("hip_flex", "knee", "ankle")
FRONTAL_JOINT = "hip_abd"
NETWORK_ANGLE_JOINTS = ("knee", "ankle")  # hip arms are constant, so the hip angle is no input
# The shipped weight files, by name: the authors' network (their public repository's weights, the
# ones the published parameters were tuned with; data/README.md) and this project's own, trained
# on the exact QP (train_force_network).
SHIPPED_NETWORKS = {"authors": "force_network_authors.npz", "own_h64": "force_network_h64.npz"}
DEFAULT_NETWORK = SHIPPED_NETWORKS["authors"]
METHODS = ("network", "exact")

# Relative tolerance below which a torque request counts as reached by the QP fallback.
_FEASIBLE_RTOL = 1e-9


class ForceSharingError(ValueError):
    """A torque request, an angle, a model or a weight file that force sharing cannot use."""


# ----------------------------------------------------------------------------- exact QP
@dataclass(frozen=True)
class QPResult:
    """Solution of eq. 6 for one moment-arm matrix.

    F: forces [N]; mu: multipliers of R F = tau [N/m] (stationarity F = max(0, R^T mu)), NaN
    when F comes from the fallback; feasible: False when no F >= 0 reaches tau (see
    min_squared_forces);
    torque_residual: R F - tau [N m].
    """

    F: np.ndarray
    mu: np.ndarray
    feasible: bool
    torque_residual: np.ndarray


def min_squared_forces(R, tau) -> QPResult:
    """Solve eq. 6, min sum F_i^2 s.t. R F = tau, F >= 0, for R (n_joints, n_muscles) [m].

    Goldfarb-Idnani dual active set (quadprog) on 1/2 F^T F with the equalities R F = tau and
    the bounds F >= 0. When the request is not reachable with non-negative forces (R F = tau
    has no solution F >= 0: a joint whose muscles all pull one way, or a rank-deficient R),
    eq. 6 has no solution; the fallback then returns the smallest forces among those that come
    closest to tau: F = argmin ||R F - tau||^2 + eps ||F||^2, F >= 0 (NNLS on the stacked
    system, eps tiny), and ``feasible=False``.
    """
    R = np.asarray(R, dtype=float)
    tau = np.asarray(tau, dtype=float)
    if R.ndim != 2 or tau.shape != (R.shape[0],):
        raise ForceSharingError(f"moment arms R must be (n_joints, n_muscles) and tau (n_joints,); "
                                f"got R {R.shape}, tau {tau.shape}")
    if not (np.all(np.isfinite(R)) and np.all(np.isfinite(tau))):
        raise ForceSharingError(f"moment arms and torques must be finite; got R={R.tolist()}, tau={tau.tolist()}")
    work = _QP_WORK.get(R.shape)
    if work is None:
        work = _QP_WORK.setdefault(R.shape, _QPWork(*R.shape))
    return work.solve(R, tau)


class _QPWork:
    """quadprog's constant arrays for one problem size, reused across calls (no validation).

    C = [R^T, I] holds the constraints as columns (equalities first), b = [tau, 0].
    """

    def __init__(self, n_joints: int, n_muscles: int):
        self.n_j, self.n_m = n_joints, n_muscles
        self.G = np.eye(n_muscles)
        self.a = np.zeros(n_muscles)
        self.C = np.hstack([np.zeros((n_muscles, n_joints)), np.eye(n_muscles)])
        self.b = np.zeros(n_joints + n_muscles)

    def solve(self, R: np.ndarray, tau: np.ndarray) -> QPResult:
        n_j, n_m = self.n_j, self.n_m
        self.C[:, :n_j] = R.T
        self.b[:n_j] = tau
        try:
            F, _, _, _, lagr, _ = quadprog.solve_qp(self.G, self.a, self.C, self.b, n_j)
        except ValueError:
            return _closest_reachable(R, tau)
        F = np.maximum(F, 0.0)  # quadprog may return -1e-17 on active bounds
        return QPResult(F=F, mu=lagr[:n_j].copy(), feasible=True, torque_residual=R @ F - tau)


_QP_WORK: dict = {}  # problem shape -> _QPWork, so repeated calls allocate nothing new


def _closest_reachable(R: np.ndarray, tau: np.ndarray) -> QPResult:
    """Fallback of an infeasible eq. 6: argmin ||R F - tau||^2 + eps ||F||^2 over F >= 0.

    eps ||F||^2 picks the least-force point among the closest-reachable ones without moving the
    torque measurably: eps is 1e-10 of the largest arm squared.
    """
    n_j, n_m = R.shape
    eps = 1e-10 * float(np.max(np.abs(R))) ** 2
    A = np.vstack([R, math.sqrt(eps) * np.eye(n_m)])
    F, _ = nnls(A, np.concatenate([tau, np.zeros(n_m)]), maxiter=50 * n_m)
    res = R @ F - tau
    feasible = bool(np.linalg.norm(res) <= _FEASIBLE_RTOL * max(1.0, float(np.linalg.norm(tau))))
    return QPResult(F=F, mu=np.full(n_j, np.nan), feasible=feasible, torque_residual=res)


# ----------------------------------------------------------------------------- model geometry
def _leg_tables(params: ModelParams):
    """One leg's muscle tables (left leg; the right leg shares every parameter)."""
    ms = MuscleSet(params)
    n = len(params.muscles)
    return (np.ascontiguousarray(ms.MP[:n]), np.ascontiguousarray(ms.PJ[:n]),
            np.ascontiguousarray(ms.PM[:n]), np.ascontiguousarray(ms.PP[:n]), ms.f_max[:n].copy())


def sagittal_fingerprint(params: ModelParams) -> str:
    """Hash of every model fact the sagittal network depends on.

    Sagittal muscles (names, F_max, moment-arm parameters; not rho or phi_ref, which shape only
    lengths), and the knee and ankle limits and abort margin that bound the training angles.
    """
    muscles = []
    for m in params.muscles:
        if all(mj.joint in SAGITTAL_JOINTS for mj in m.joints):
            muscles.append([m.name, m.f_max, [[mj.joint, mj.model, mj.s, mj.r0, mj.r_max, mj.r_min,
                                               mj.phi_max, mj.phi_min] for mj in m.joints]])
    limits = {j.name: list(j.limit) for j in params.joints if j.name in NETWORK_ANGLE_JOINTS}
    margin = float(params.section("soft_limits")["abort_beyond_deg"])
    blob = json.dumps({"muscles": muscles, "limits": limits, "abort_deg": margin}, sort_keys=True)
    return hashlib.sha256(blob.encode()).hexdigest()[:16]


@kernel
def _sagittal_arms(phi4, MP, PJ, PM, PP, l_buf, r_buf, sag_idx, row_of_joint, R):
    """R[row_of_joint[j], c] = sum of r_tau[i, k] over the pairs k of muscle i = sag_idx[c] on joint j."""
    mtu_geometry(phi4, MP, PJ, PM, PP, l_buf, r_buf)
    R[:, :] = 0.0
    for c in range(sag_idx.shape[0]):
        i = sag_idx[c]
        for k in range(2):
            j = PJ[i, k]
            if j >= 0:
                R[row_of_joint[j], c] += r_buf[i, k]


# ----------------------------------------------------------------------------- network kernel
# The kernels take the network and the frontal rule packed into one float array P and one int
# array I: a call with few arguments costs a fraction of a microsecond in numba's dispatcher,
# against ~0.15 us per array argument otherwise (the leg call would pay ~3 us for 20 arrays).
#   P: [tau_scale (2x3: ext row, flex row), angle_lo (2), angle_hi (2), f_max (n_o),
#       W1 (5 x N, row-major), b1 (N), W2 transposed (n_o x N, row-major), b2 (n_o),
#       frontal: S_pos, S_neg, arm (n_f)]
#   I: [N, n_o, n_f, homogeneous, leg-joint index of hip_flex, knee, ankle, hip_abd,
#       leg positions of the n_o sagittal muscles, leg positions of the n_f frontal muscles]
# N is the hidden width H padded with zero units to a power of two >= 16 (a zero unit adds
# tanh(0) * 0 = 0), so that the output sums are fixed-order halving trees (_network_forces).
_P_SCALE, _P_LO, _P_HI, _P_FMAX = 0, 6, 8, 10
_I_H, _I_NO, _I_NF, _I_HOM, _I_JIDX = 0, 1, 2, 3, 4
_I_POS = 8
_MIN_PADDED = 16


def padded_width(hidden: int) -> int:
    """N: the smallest power of two >= max(hidden, 16), the kernels' hidden width."""
    n = _MIN_PADDED
    while n < hidden:
        n *= 2
    return n


def scratch_size(padded: int) -> int:
    """Floats of scratch _network_forces needs for a padded hidden width N: the hidden layer (N)
    and the first level of the output trees (N / 2)."""
    return padded + padded // 2


@kernel(inline="always")
def _tanh(s):
    """tanh(s) within 5 ulp of libm's, without calls or branches so that loops over it vectorize.

    tanh|s| = q / (q + 2) with q = expm1(2|s|), from expm1(y), y = 2|s| / 256 <= 0.157, by its
    Taylor series to degree 11 (truncation < 1e-17) and eight doublings expm1(2y) = q (2 + q),
    which keep the relative precision of small q; |s| is clipped at 20, where tanh is 1 in double.
    """
    a = min(abs(s), 20.0)
    y = a * (2.0 / 256.0)
    q = y * (1.0 + y * (1.0 / 2 + y * (1.0 / 6 + y * (1.0 / 24 + y * (1.0 / 120 + y * (1.0 / 720 + y * (
        1.0 / 5040 + y * (1.0 / 40320 + y * (1.0 / 362880 + y * (1.0 / 3628800 + y * (1.0 / 39916800)))))))))))
    for _ in range(8):
        q = q * (2.0 + q)
    t = q / (q + 2.0)
    return t if s >= 0.0 else -t


@kernel
def _network_forces(t0, t1, t2, phi_k, phi_a, P, I, out, scratch):
    """Appendix A1 network for one request: F = F_max * relu(tanh(x W1 + b1) W2 + b2) [* m].

    x = [u, a]: u_j = tau_j / (extension scale if tau_j >= 0 else flexion scale); homogeneous:
    x uses u / m and the output is scaled by m = |u| (eq. 6 is positively homogeneous,
    F(c tau) = c F(tau) for c > 0, and u(c tau) = c u(tau)); a = knee and ankle angle clipped to
    the trained range [lo, hi] and mapped to [-1, 1]. Each output's sum over the N hidden units is
    a halving tree in a fixed order (pairs k, k + N/2, then halves down to 8, then a tree of 8):
    every loop is elementwise, so it vectorizes at any vector width and gives the same bits.
    ``scratch``: scratch_size(N) floats. Returns 1 for a non-finite input, else 0.
    """
    N, n_o = I[_I_H], I[_I_NO]
    u0 = t0 / (P[0] if t0 >= 0.0 else P[3])
    u1 = t1 / (P[1] if t1 >= 0.0 else P[4])
    u2 = t2 / (P[2] if t2 >= 0.0 else P[5])
    if not (math.isfinite(u0) and math.isfinite(u1) and math.isfinite(u2)
            and math.isfinite(phi_k) and math.isfinite(phi_a)):
        return 1
    m = 1.0
    if I[_I_HOM] != 0:
        m = math.sqrt(u0 * u0 + u1 * u1 + u2 * u2)
        if m == 0.0:
            for o in range(n_o):
                out[o] = 0.0
            return 0
        u0 /= m
        u1 /= m
        u2 /= m
    lo0, lo1, hi0, hi1 = P[_P_LO], P[_P_LO + 1], P[_P_HI], P[_P_HI + 1]
    a0 = 2.0 * (min(max(phi_k, lo0), hi0) - lo0) / (hi0 - lo0) - 1.0
    a1 = 2.0 * (min(max(phi_a, lo1), hi1) - lo1) / (hi1 - lo1) - 1.0
    w1 = _P_FMAX + n_o
    b1 = w1 + 5 * N
    w2 = b1 + N
    b2 = w2 + N * n_o
    half = N // 2
    z = scratch[:N]
    t = scratch[N:N + half]
    # views, so that every index is a loop counter from 0: an offset index (P[w1 + k]) may be
    # negative for numba, which wraps it, and LLVM then gathers instead of loading a vector
    W0, W1, W2 = P[w1:w1 + N], P[w1 + N:w1 + 2 * N], P[w1 + 2 * N:w1 + 3 * N]
    W3, W4, B1 = P[w1 + 3 * N:w1 + 4 * N], P[w1 + 4 * N:w1 + 5 * N], P[b1:b1 + N]
    for k in range(N):
        z[k] = _tanh(u0 * W0[k] + u1 * W1[k] + u2 * W2[k] + a0 * W3[k] + a1 * W4[k] + B1[k])
    z_lo, z_hi = z[:half], z[half:]
    for o in range(n_o):
        row = w2 + o * N
        w_lo, w_hi = P[row:row + half], P[row + half:row + N]
        for i in range(half):
            t[i] = z_lo[i] * w_lo[i] + z_hi[i] * w_hi[i]
        n = half // 2
        while n >= 8:
            t_lo, t_hi = t[:n], t[n:2 * n]
            for i in range(n):
                t_lo[i] = t_lo[i] + t_hi[i]
            n //= 2
        y = P[b2 + o] + (((t[0] + t[4]) + (t[2] + t[6])) + ((t[1] + t[5]) + (t[3] + t[7])))
        out[o] = m * y * P[_P_FMAX + o] if y > 0.0 else 0.0
    return 0


@kernel
def _leg_forces_network(tau4, phi4, P, I, work, out):
    """Whole leg in one call: sagittal network + frontal closed form, scattered into out (11,).

    ``work``: n_o + scratch_size(N) floats (the network's outputs, then its scratch).
    Frontal: F_i = max(0, r_i tau_roll / S), S = S_pos for tau_roll > 0 else S_neg. Returns 0,
    or 1 on a non-finite input.
    """
    N, n_o, n_f = I[_I_H], I[_I_NO], I[_I_NF]
    j = _I_JIDX
    t_roll = tau4[I[j + 3]]
    if not math.isfinite(t_roll):
        return 1
    if _network_forces(tau4[I[j]], tau4[I[j + 1]], tau4[I[j + 2]], phi4[I[j + 1]], phi4[I[j + 2]], P, I,
                       work[:n_o], work[n_o:]):
        return 1
    for i in range(n_o):
        out[I[_I_POS + i]] = work[i]
    fr = _P_FMAX + n_o + 5 * N + N + N * n_o + n_o
    s = P[fr] if t_roll > 0.0 else P[fr + 1]
    for i in range(n_f):
        f = P[fr + 2 + i] * t_roll / s if s > 0.0 else 0.0
        out[I[_I_POS + n_o + i]] = f if f > 0.0 else 0.0
    return 0


def encode_inputs(tau_sagittal, phi_knee, phi_ankle, tau_scale, angle_lo, angle_hi, homogeneous: bool):
    """Network inputs X (N, 5) and output scale m (N,) for N requests (numpy form of the kernel).

    X = [u, a] with u_j = tau_j / tau_scale[0 if tau_j >= 0 else 1, j], or u/m and m = |u| when
    homogeneous (m = 1 otherwise); a = knee, ankle angle clipped to [lo, hi] and mapped to [-1, 1].
    """
    tau = np.atleast_2d(np.asarray(tau_sagittal, dtype=float))
    if tau.ndim != 2 or tau.shape[1] != 3:
        raise ForceSharingError(f"tau_sagittal must be (N, 3) [hip_flex, knee, ankle] (N m), got {tau.shape}")
    n = len(tau)
    u = tau / np.where(tau >= 0, tau_scale[0], tau_scale[1])
    m = np.ones(n)
    if homogeneous:
        m = np.linalg.norm(u, axis=1)
        u = u / np.where(m > 0, m, 1.0)[:, None]
    ang = np.stack([np.broadcast_to(np.asarray(phi_knee, float), (n,)),
                    np.broadcast_to(np.asarray(phi_ankle, float), (n,))], 1)
    ang = np.clip(ang, angle_lo, angle_hi)
    a = 2.0 * (ang - angle_lo) / (angle_hi - angle_lo) - 1.0
    return np.hstack([u, a]), m


# ----------------------------------------------------------------------------- network weights
@dataclass
class ForceNetwork:
    """Stored weights of the appendix-A1 network and their input/output normalization."""

    W1: np.ndarray          # (5, H)
    b1: np.ndarray          # (H,)
    W2: np.ndarray          # (H, 9)
    b2: np.ndarray          # (9,)
    muscles: tuple          # output order, e.g. ('HFL', ..., 'TA')
    tau_scale_nm: np.ndarray    # (2, 3): extension, flexion scale of hip, knee, ankle
    angle_lo_rad: np.ndarray    # (2,) knee, ankle: the trained angle range
    angle_hi_rad: np.ndarray
    homogeneous: bool
    fingerprint: str
    path: pathlib.Path | None = None

    @property
    def hidden(self) -> int:
        return int(self.W1.shape[1])

    @classmethod
    def load(cls, path) -> "ForceNetwork":
        """Read a weight file written by ``train_force_network`` (an .npz, no pickles)."""
        path = pathlib.Path(path)
        d = read_npz(path, ForceSharingError, "force-network weight file")
        need = ("W1", "b1", "W2", "b2", "muscles", "tau_scale_nm", "angle_lo_rad", "angle_hi_rad",
                "input_map", "fingerprint")
        missing = [k for k in need if k not in d]
        if missing:
            raise ForceSharingError(f"{path}: not a force-network weight file, missing {missing}")
        input_map = str(d["input_map"])
        if input_map not in ("homogeneous", "plain"):
            raise ForceSharingError(f"{path}: input_map '{input_map}' is not 'homogeneous' or 'plain'")
        f64 = lambda a: np.ascontiguousarray(a, dtype=float)  # noqa: E731
        net = cls(W1=f64(d["W1"]), b1=f64(d["b1"]), W2=f64(d["W2"]), b2=f64(d["b2"]),
                  muscles=tuple(str(m) for m in d["muscles"]), tau_scale_nm=f64(d["tau_scale_nm"]),
                  angle_lo_rad=f64(d["angle_lo_rad"]), angle_hi_rad=f64(d["angle_hi_rad"]),
                  homogeneous=input_map == "homogeneous", fingerprint=str(d["fingerprint"]), path=path)
        h = net.W1.shape[1] if net.W1.ndim == 2 else -1
        shapes_ok = (net.W1.shape == (5, h) and net.b1.shape == (h,) and net.W2.shape[0] == h
                     and net.W2.shape[1] == len(net.muscles) and net.b2.shape == (len(net.muscles),)
                     and net.tau_scale_nm.shape == (2, 3) and bool(np.all(net.tau_scale_nm > 0))
                     and net.angle_lo_rad.shape == (2,) and bool(np.all(net.angle_hi_rad > net.angle_lo_rad)))
        if not shapes_ok:
            raise ForceSharingError(f"{path}: inconsistent weight file: W1 {net.W1.shape}, b1 {net.b1.shape}, "
                                    f"W2 {net.W2.shape}, b2 {net.b2.shape} for {len(net.muscles)} muscles, "
                                    f"tau_scale_nm {net.tau_scale_nm.shape} (need (2, 3) > 0), angle range "
                                    f"{net.angle_lo_rad}..{net.angle_hi_rad} (need lo < hi, 2 angles)")
        return net


def default_network_path(name: str = "authors") -> pathlib.Path:
    """A shipped weight file by its name in SHIPPED_NETWORKS (package data of flexgait_supraspinal);
    the default is the authors' network."""
    if name not in SHIPPED_NETWORKS:
        raise ForceSharingError(f"no shipped force network {name!r}; shipped: {sorted(SHIPPED_NETWORKS)}")
    return pathlib.Path(str(resources.files("flexgait_supraspinal") / "data" / SHIPPED_NETWORKS[name]))


# ----------------------------------------------------------------------------- force sharing
class ForceSharing:
    """Torque-to-force distribution for one leg (both legs share it; angles are internal).

    ``network``: a ForceNetwork, a path to a weight file, ``"default"`` (the authors' network), a
    name of SHIPPED_NETWORKS or None (exact solver only).
    """

    def __init__(self, params: ModelParams, network="default"):
        self.params = params
        self.joint_types = tuple(j.name for j in params.joints)
        self.muscle_types = tuple(m.name for m in params.muscles)
        for name in SAGITTAL_JOINTS + (FRONTAL_JOINT,):
            if name not in self.joint_types:
                raise ForceSharingError(f"model has no joint '{name}'; force sharing needs {SAGITTAL_JOINTS} "
                                        f"and {FRONTAL_JOINT}, the model has {self.joint_types}")
        self._MP, self._PJ, self._PM, self._PP, f_max = _leg_tables(params)
        sag, fro = [], []
        for i, m in enumerate(params.muscles):
            joints = {mj.joint for mj in m.joints}
            if joints <= set(SAGITTAL_JOINTS):
                sag.append(i)
            elif joints == {FRONTAL_JOINT}:
                fro.append(i)
            else:
                raise ForceSharingError(f"muscle {m.name} spans {sorted(joints)}: force sharing solves the "
                                        f"frontal joint {FRONTAL_JOINT} and the sagittal joints {SAGITTAL_JOINTS} "
                                        f"separately, so no muscle may span both planes")
            if any(mj.joint in ("hip_flex", FRONTAL_JOINT) and mj.model != "const" for mj in m.joints):
                # the network has no hip-angle input and the frontal rule no angle at all
                raise ForceSharingError(f"muscle {m.name}: hip moment arms must be constant ('const'), "
                                        f"the force-sharing inputs carry no hip angle")
        self.sagittal_index = np.array(sag, dtype=np.int64)   # positions within the leg's 11
        self.frontal_index = np.array(fro, dtype=np.int64)
        self.sagittal_muscles = tuple(self.muscle_types[i] for i in sag)
        self.frontal_muscles = tuple(self.muscle_types[i] for i in fro)
        self.f_max_sagittal = f_max[self.sagittal_index]
        self._jidx = np.array([self.joint_types.index(n) for n in SAGITTAL_JOINTS + (FRONTAL_JOINT,)],
                              dtype=np.int64)
        # sagittal row of each leg joint (-1: not sagittal)
        self._row_of_joint = np.full(len(self.joint_types), -1, dtype=np.int64)
        for r, n in enumerate(SAGITTAL_JOINTS):
            self._row_of_joint[self.joint_types.index(n)] = r
        self._l_buf = np.zeros(len(self.muscle_types))
        self._r_buf = np.zeros((len(self.muscle_types), 2))
        # frontal arms: constant, so they are read once at a neutral angle
        r_fr = self._frontal_arms()
        self.frontal_arms_m = r_fr
        self._fr_sum_pos = float(np.sum(r_fr[r_fr > 0] ** 2))
        self._fr_sum_neg = float(np.sum(r_fr[r_fr < 0] ** 2))
        self._phi_buf = np.array([j.offset for j in params.joints], dtype=float)  # straight/neutral
        self._sag = np.zeros(len(sag))
        self._qp = _QPWork(3, len(sag))
        self.network = None
        if network is not None:
            self.set_network(network)

    # -- geometry ------------------------------------------------------------------
    def _arms(self, phi4) -> np.ndarray:
        mtu_geometry(phi4, self._MP, self._PJ, self._PM, self._PP, self._l_buf, self._r_buf)
        return self._r_buf

    def _frontal_arms(self) -> np.ndarray:
        r = self._arms(np.array([j.offset for j in self.params.joints], dtype=float))
        j_abd = self.joint_types.index(FRONTAL_JOINT)
        return np.array([sum(r[i, k] for k in range(2) if self._PJ[i, k] == j_abd) for i in self.frontal_index])

    def sagittal_moment_arms(self, phi_knee: float, phi_ankle: float) -> np.ndarray:
        """R (3, 9) [m]: rows hip_flex, knee, ankle; columns the sagittal muscles; internal angles.

        R[j, i] = d tau_j / d F_i = -s r(phi) of section 3.2, from mtu_geometry.
        """
        phi = self._phi_buf.copy()
        phi[self._jidx[1]] = phi_knee
        phi[self._jidx[2]] = phi_ankle
        R = np.empty((3, len(self.sagittal_index)))
        _sagittal_arms(phi, self._MP, self._PJ, self._PM, self._PP, self._l_buf, self._r_buf,
                       self.sagittal_index, self._row_of_joint, R)
        return R

    # -- exact -----------------------------------------------------------------------
    def solve_exact_result(self, tau_sagittal, phi_knee: float, phi_ankle: float) -> QPResult:
        """Eq. 6 on the sagittal plane with multipliers and feasibility (see min_squared_forces)."""
        tau = self._check_vector(tau_sagittal, 3, "tau_sagittal [hip_flex, knee, ankle] (N m)")
        for name, v in (("phi_knee", phi_knee), ("phi_ankle", phi_ankle)):
            if not math.isfinite(float(v)):
                raise ForceSharingError(f"{name} must be a finite internal angle in rad, got {v!r}")
        return self._qp.solve(self.sagittal_moment_arms(float(phi_knee), float(phi_ankle)), tau)

    def solve_exact(self, tau_sagittal, phi_knee: float, phi_ankle: float) -> np.ndarray:
        """F (9,) [N] in ``sagittal_muscles`` order: eq. 6 solved by the active-set QP."""
        return self.solve_exact_result(tau_sagittal, phi_knee, phi_ankle).F

    # -- network ---------------------------------------------------------------------
    def set_network(self, network) -> None:
        """Attach the appendix-A1 network, refusing weights trained for another model."""
        if isinstance(network, str) and (network == "default" or network in SHIPPED_NETWORKS):
            network = default_network_path("authors" if network == "default" else network)
        if not isinstance(network, ForceNetwork):
            network = ForceNetwork.load(network)
        if network.muscles != self.sagittal_muscles:
            raise ForceSharingError(f"force network {network.path} outputs {network.muscles}, the model's "
                                    f"sagittal muscles are {self.sagittal_muscles}")
        fp = sagittal_fingerprint(self.params)
        if network.fingerprint != fp:
            raise ForceSharingError(f"force network {network.path} was trained for other sagittal muscle "
                                    f"parameters (fingerprint {network.fingerprint}, this model {fp}); retrain it "
                                    f"with `python -m flexgait_supraspinal.train_force_network --out FILE`")
        self.network = network
        H, n_o = network.hidden, len(network.muscles)
        N = padded_width(H)
        W1 = np.zeros((5, N))
        W1[:, :H] = network.W1
        b1 = np.zeros(N)
        b1[:H] = network.b1
        W2T = np.zeros((n_o, N))
        W2T[:, :H] = network.W2.T
        self._P = np.concatenate([network.tau_scale_nm.ravel(), network.angle_lo_rad, network.angle_hi_rad,
                                  self.f_max_sagittal, W1.ravel(), b1, W2T.ravel(),
                                  network.b2, [self._fr_sum_pos, self._fr_sum_neg], self.frontal_arms_m])
        self._I = np.concatenate([[N, n_o, len(self.frontal_index),
                                   int(network.homogeneous)], self._jidx, self.sagittal_index,
                                  self.frontal_index]).astype(np.int64)
        self._sag = np.zeros(n_o + scratch_size(N))     # the network's outputs, then its scratch

    def network_arrays(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """What _leg_forces_network takes of this force sharing: the network's packed float and int
        parameters and the work row, the network outputs and their scratch (for a compiled heavy tick;
        ForceSharingError without a network)."""
        self._need_network()
        return self._P, self._I, self._sag

    def _need_network(self) -> ForceNetwork:
        if self.network is None:
            raise ForceSharingError("no force network attached: construct ForceSharing with network='default' "
                                    "or a weight file, or use method='exact'")
        return self.network

    def solve_network(self, tau_sagittal, phi_knee: float, phi_ankle: float) -> np.ndarray:
        """F (9,) [N] in ``sagittal_muscles`` order from the network (approximates eq. 6)."""
        net = self._need_network()
        tau = np.asarray(tau_sagittal, dtype=float)
        if tau.shape != (3,):
            raise ForceSharingError(f"tau_sagittal must have shape (3,) [hip_flex, knee, ankle] (N m), got {tau.shape}")
        out = np.empty(len(self.sagittal_index))
        if _network_forces(tau[0], tau[1], tau[2], float(phi_knee), float(phi_ankle), self._P, self._I, out,
                           self._sag[len(out):]):
            raise ForceSharingError(f"torques and angles must be finite; got tau={tau.tolist()}, "
                                    f"phi_knee={phi_knee!r}, phi_ankle={phi_ankle!r}")
        return out

    def solve_network_batch(self, tau_sagittal, phi_knee, phi_ankle) -> np.ndarray:
        """F (N, 9) [N] for N requests at once (numpy; for evaluation, not the control tick)."""
        net = self._need_network()
        X, m = encode_inputs(tau_sagittal, phi_knee, phi_ankle, net.tau_scale_nm, net.angle_lo_rad,
                             net.angle_hi_rad, net.homogeneous)
        y = np.maximum(np.tanh(X @ net.W1 + net.b1) @ net.W2 + net.b2, 0.0)
        return m[:, None] * y * self.f_max_sagittal

    # -- frontal -----------------------------------------------------------------------
    def frontal(self, tau_roll: float) -> tuple[float, ...]:
        """Forces [N] of ``frontal_muscles`` (HAB, HAD) for a hip-abduction torque [N m].

        Eq. 6 on one joint, closed form: F_i = max(0, r_i tau / S), S = sum r_k^2 over the arms with the sign of tau; for this
        model F_HAB = max(0, tau/r_HAB), F_HAD = max(0, -tau/r_HAD) (section 5.6).
        """
        t = float(tau_roll)
        if not math.isfinite(t):
            raise ForceSharingError(f"tau_roll must be a finite torque in N m, got {tau_roll!r}")
        s = self._fr_sum_pos if t > 0 else self._fr_sum_neg
        # no muscle pulls the requested way (s = 0): the closest reachable torque is 0
        return tuple(max(0.0, r * t / s) if s > 0 else 0.0 for r in self.frontal_arms_m)

    # -- the whole leg ------------------------------------------------------------------
    def leg_forces(self, tau, phi, method: str = "network", out=None) -> np.ndarray:
        """F (11,) [N] in the model's muscle order of one leg (HAB HAD HFL ... TA).

        tau (4,): internal-convention torques [N m] and phi (4,): internal angles [rad], both in
        the model's joint order (hip_flex, hip_abd, knee, ankle). method: 'network' or 'exact'.
        """
        if method == "network":
            self._need_network()
            t = np.asarray(tau, dtype=float)
            p = np.asarray(phi, dtype=float)
            if t.shape != (4,) or p.shape != (4,):
                raise ForceSharingError(f"tau and phi must have shape (4,) in joint order {self.joint_types}; "
                                        f"got {t.shape} and {p.shape}")
            if out is None:
                out = np.empty(len(self.muscle_types))
            if _leg_forces_network(t, p, self._P, self._I, self._sag, out):
                raise ForceSharingError(f"torques and angles must be finite; got tau={t.tolist()}, phi={p.tolist()}")
            return out
        if method == "exact":
            t = self._check_vector(tau, 4, f"tau in joint order {self.joint_types} (N m)")
            p = self._check_vector(phi, 4, f"phi in joint order {self.joint_types} (rad)")
            if out is None:
                out = np.empty(len(self.muscle_types))
            j = self._jidx
            out[self.sagittal_index] = self.solve_exact(t[j[:3]], p[j[1]], p[j[2]])
            fr = self.frontal(t[j[3]])
            out[self.frontal_index] = fr
            return out
        raise ForceSharingError(f"method must be one of {METHODS}, got {method!r}")

    @staticmethod
    def _check_vector(v, n: int, what: str) -> np.ndarray:
        a = np.asarray(v, dtype=float)
        if a.shape != (n,):
            raise ForceSharingError(f"{what}: expected shape ({n},), got {a.shape}")
        if not np.all(np.isfinite(a)):
            raise ForceSharingError(f"{what}: values must be finite, got {a.tolist()}")
        return a
