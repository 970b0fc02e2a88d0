"""The plant's muscle force balance against independent references (MODEL_REFERENCE 3.1-3.3).

The compiled CE-velocity kernel (``muscles._ce_velocity``, exposed per muscle through
``muscle_state_outputs`` and integrated by ``integrate_muscles``) evaluates f_l, f_se, f_pe, f_be
and the force-velocity relation inline. Here every law is written again, from the reference's
equations only, as short numpy/python functions (nothing from muscles.py), and the parameters are
copied from the reference's table 3.1, so the kernel is checked against something other than itself:

1. the scalar laws at hand-chosen points on every branch, and the kernel's per-muscle outputs
   (F, f_l, f_v, v_ce) at states built so that each elasticity is engaged in turn, among them one
   where only the buffer elasticity acts (CE below (1 - w) l_opt, tendon slack);
2. the force balance itself: the kernel's v_ce must solve the reference's equilibrium
   (section 3.3 item 6, "as implemented" [S]),
       f_se(l_MTU - l_ce) + f_be(l_ce) = f_v(v_ce / v_max) * (A f_l(l_ce) + f_pe(l_ce) + eps),
   solved here for v_ce with brentq on the *forward* f-v law, at many seeded random states;
3. isometric equilibria: l_MTU and A held, the CE ODE integrated with the plant's integrator until
   v_ce -> 0, against the root of f_se + f_be = A f_l + f_pe + eps (f_v = 1 at v = 0) by brentq.

Note on the form of the balance: the brief that asked for these tests wrote the Geyer & Herr 2010
form F_se = A f_l f_v F_max + F_pe - F_be. The reference (3.3 item 6) states that the model, like
the Geyer 2018 3D code, uses instead f_v = (f_se + f_be)/(A f_l + f_pe + eps) (PE scaled by f_v,
i.e. in the denominator). The reference is the specification here, so that form is tested; at an
isometric equilibrium (f_v = 1) both forms reduce to the same f_se + f_be = A f_l + f_pe.
"""
import math

import numpy as np
import pytest
from scipy.optimize import brentq

from flexgait_sim import muscles as M
from flexgait_sim.params import load_model

# ----------------------------------------------------------------------------- reference data
# MODEL_REFERENCE 3.1, copied by hand: name: (F_max [N], l_opt [m], v_max [l_opt/s], l_slack [m])
REF_MUSCLES = {
    "HAB": (3000, 0.09, 12, 0.07), "HAD": (4500, 0.10, 12, 0.18), "HFL": (2000, 0.11, 12, 0.10),
    "GLU": (1500, 0.11, 12, 0.13), "HAM": (3000, 0.10, 12, 0.31), "RF": (1200, 0.08, 12, 0.35),
    "VAS": (6000, 0.08, 12, 0.23), "BFSH": (350, 0.12, 12, 0.10), "GAS": (1500, 0.05, 12, 0.40),
    "SOL": (4000, 0.04, 6, 0.26), "TA": (800, 0.06, 12, 0.24),
}
W = 0.56          # force-length width
C_RES = 0.05      # residual force c
N_ECC = 1.5       # eccentric force enhancement N
K_FV = 5.0        # force-velocity shape factor K
EPS_REF = 0.04    # tendon reference strain
ECC_SLOPE = 7.56  # eccentric branch constant (3.3 item 7)
FLOOR = 0.01      # slope of the linear continuation beyond f_v = N (3.3 item 7)
EPS = float(np.finfo(float).eps)   # MATLAB eps in the equilibrium's denominator (3.3 item 6)


# ----------------------------------------------------------------------------- independent laws
def ref_fse(l_se, l_slack):
    """3.3 item 3: ((l_se/l_slack - 1)/eps_ref)^2 if l_se > l_slack, else 0."""
    return ((l_se / l_slack - 1.0) / EPS_REF) ** 2 if l_se > l_slack else 0.0


def ref_fpe(ell):
    """3.3 item 4: ((ell - 1)/w)^2 if ell > 1, else 0 (ell = l_ce/l_opt)."""
    return ((ell - 1.0) / W) ** 2 if ell > 1.0 else 0.0


def ref_fbe(ell):
    """3.3 item 5: ((ell - (1 - w))/(w/2))^2 if ell < 1 - w, else 0."""
    return ((ell - (1.0 - W)) / (W / 2.0)) ** 2 if ell < 1.0 - W else 0.0


def ref_fl(ell):
    """3.3 item 2: exp(ln(c) |(ell - 1)/w|^3)."""
    return math.exp(math.log(C_RES) * abs((ell - 1.0) / W) ** 3)


def ref_fv(vbar):
    """3.3 item 7, forward relations (vbar = v_ce/v_max, lengthening > 0), with the stated linear
    continuation vbar = 1 + 0.01 (f_v - N) beyond N written forward: f_v = N + (vbar - 1)/0.01."""
    if vbar <= 0.0:
        return (1.0 + vbar) / (1.0 - K_FV * vbar)
    if vbar <= 1.0:
        return N_ECC + (N_ECC - 1.0) * (vbar - 1.0) / (1.0 + ECC_SLOPE * K_FV * vbar)
    return N_ECC + (vbar - 1.0) / FLOOR


def balance_terms(A, l_ce, l_mtu, l_opt, l_slack):
    """(numerator, denominator) of the reference equilibrium: f_se + f_be and A f_l + f_pe + eps."""
    ell = l_ce / l_opt
    return (ref_fse(l_mtu - l_ce, l_slack) + ref_fbe(ell),
            A * ref_fl(ell) + ref_fpe(ell) + EPS)


def solve_vbar(A, l_ce, l_mtu, l_opt, l_slack):
    """Normalized CE velocity solving num = f_v(vbar) den, by brentq on the forward law.

    f_v is continuous and strictly increasing on [-1, inf) with f_v(-1) = 0, so the root is unique;
    num = 0 (slack tendon, no buffer) gives vbar = -1 exactly."""
    num, den = balance_terms(A, l_ce, l_mtu, l_opt, l_slack)
    if num == 0.0:
        return -1.0
    g = lambda v: ref_fv(v) * den - num  # noqa: E731
    hi = 1.0
    while g(hi) < 0.0:
        hi = 1.0 + 2.0 * (hi - 1.0) + 1.0
    return brentq(g, -1.0, hi, xtol=1e-15, rtol=4 * EPS, maxiter=500)


# ----------------------------------------------------------------------------- fixtures
@pytest.fixture(scope="module")
def ms():
    return M.MuscleSet(load_model())


def _params(ms, i):
    """Per-muscle parameters from the reference table (not from the plant's tables)."""
    key = ms.names[i].rsplit("_", 1)[0]     # "GAS_l" -> "GAS"
    f_max, l_opt, vmax_n, l_slack = REF_MUSCLES[key]
    return key, f_max, l_opt, vmax_n * l_opt, l_slack


def _outputs(ms, A, l_ce, l_mtu):
    n = ms.n
    v, F, fl, fv = np.zeros(n), np.zeros(n), np.zeros(n), np.zeros(n)
    M.muscle_state_outputs(np.asarray(A, float), np.asarray(l_ce, float), np.asarray(l_mtu, float),
                           ms.MP, ms.C, v, F, fl, fv)
    return v, F, fl, fv


def test_plant_parameters_match_reference_table(ms):
    """The kernel runs on ms.MP / ms.C; they must be the reference's numbers (exact decimal copies,
    v_max converted by one multiplication, hence rel 1e-12)."""
    keys = set()
    for i in range(ms.n):
        key, f_max, l_opt, v_max, l_slack = _params(ms, i)
        keys.add(key)
        assert ms.MP[i, M.F_MAX] == pytest.approx(f_max, rel=1e-12), key
        assert ms.MP[i, M.L_OPT] == pytest.approx(l_opt, rel=1e-12), key
        assert ms.MP[i, M.V_MAX] == pytest.approx(v_max, rel=1e-12), key
        assert ms.MP[i, M.L_SLACK] == pytest.approx(l_slack, rel=1e-12), key
    assert keys == set(REF_MUSCLES) and ms.n == 22
    C = ms.C
    for idx, val in ((M.C_W, W), (M.C_RES, C_RES), (M.C_N, N_ECC), (M.C_K, K_FV), (M.C_EPS, EPS_REF),
                     (M.C_ECC, ECC_SLOPE), (M.C_FLOOR, FLOOR), (M.C_TAU, 0.01)):
        assert C[idx] == pytest.approx(val, rel=1e-12), idx
    assert C[M.C_LNRES] == pytest.approx(math.log(C_RES), rel=1e-12)


# ----------------------------------------------------------------------------- 1. scalar laws
def test_independent_scalar_laws_hand_values():
    """Pin the test's own laws to numbers worked out by hand from the reference's formulas, so the
    references used below are themselves checked (rel 1e-12: decimal inputs like 1.28 carry
    ~1e-16 representation error, amplified at most a few times by squaring or the cube)."""
    ap = lambda x: pytest.approx(x, rel=1e-12, abs=1e-15)  # noqa: E731
    ls = 0.26
    assert ref_fse(ls * 1.02, ls) == ap(0.25)          # half the reference strain: (1/2)^2
    assert ref_fse(ls * 1.04, ls) == ap(1.0)           # reference strain: F = F_max
    assert ref_fse(ls, ls) == 0.0 and ref_fse(ls * 0.99, ls) == 0.0   # slack tendon
    assert ref_fpe(1.28) == ap(0.25)                   # (0.28/0.56)^2
    assert ref_fpe(1.0) == 0.0 and ref_fpe(0.9) == 0.0
    assert ref_fbe(0.30) == ap(0.25)                   # ((0.30 - 0.44)/0.28)^2
    assert ref_fbe(0.16) == ap(1.0)                    # one half-width w/2 below the threshold
    assert ref_fbe(0.5) == 0.0 and ref_fbe(1.2) == 0.0
    assert ref_fl(1.0) == ap(1.0)
    assert ref_fl(1.28) == ap(C_RES ** 0.125) and ref_fl(0.72) == ap(C_RES ** 0.125)  # |u| = 1/2
    assert ref_fl(1.56) == ap(C_RES) and ref_fl(0.44) == ap(C_RES)                    # |u| = 1
    assert ref_fv(-1.0) == ap(0.0)
    assert ref_fv(-0.5) == ap(1.0 / 7.0)               # 0.5 / (1 + 2.5)
    assert ref_fv(0.0) == ap(1.0)
    assert ref_fv(0.5) == ap(1.5 - 0.25 / 19.9)        # 1.5 + 0.5 (-0.5)/(1 + 37.8 * 0.5)
    assert ref_fv(1.0) == ap(1.5)
    assert ref_fv(2.0) == ap(101.5)                    # continuation: N + 1/0.01


# states (ell = l_ce/l_opt, tendon strain l_se/l_slack - 1, A) each engaging one element in turn
CASES = {
    # tendon only (ell = 1: f_l = 1, no PE, no BE): f_v = 0.25/0.5 = 0.5, concentric
    "tendon_concentric": (1.0, 0.02, 0.5),
    # tendon only, eccentric: f_v = 0.25/0.2 = 1.25
    "tendon_eccentric": (1.0, 0.02, 0.2),
    # tendon beyond N: f_v = 1.0/0.1 = 10, linear continuation
    "tendon_beyond_N": (1.0, 0.04, 0.1),
    # slack tendon, CE in the plain region: nothing on the tendon side, f_v = 0, v = -v_max
    "slack": (0.8, -0.01, 0.5),
    # PE engaged (ell = 1.28: f_pe = 0.25) with a stretched tendon: f_v = 0.25/(0.5 c^(1/8) + 0.25)
    "parallel_elastic": (1.28, 0.02, 0.5),
    # PE on a slack tendon: f_v = 0 however large f_pe (PE sits in the denominator)
    "parallel_elastic_slack": (1.5, -0.01, 0.5),
    # below/above optimum without PE/BE (f_l branches only)
    "below_optimum": (0.7, 0.01, 0.6),
    "above_optimum_pe": (1.1, 0.03, 0.9),
    # BUFFER ONLY: tendon slack, ell = 0.30 < 1 - w: f_v = 0.25/(0.5 f_l(0.3)) >> N, CE pushed long.
    # Without f_be the kernel would give f_v = 0 and v = -v_max instead of ~ +2.7 v_max.
    "buffer_only_beyond_N": (0.30, -0.02, 0.5),
    # BUFFER ONLY, eccentric branch: f_be(0.42) = (0.02/0.28)^2, A f_l(0.42) = 0.1 * 0.0359
    "buffer_only_eccentric": (0.42, -0.02, 0.1),
    # buffer and tendon together
    "buffer_and_tendon": (0.35, 0.01, 1.0),
}


@pytest.mark.parametrize("case", list(CASES))
def test_kernel_outputs_match_reference_laws(ms, case):
    """F = F_max f_se, f_l, f_v = (f_se + f_be)/(A f_l + f_pe + eps) and v_ce = v_max vbar per muscle,
    with the reference evaluated on the very same floats (l_ce, l_MTU) the kernel gets.

    Tolerance rel 1e-9 (abs 1e-12 for zeros): both sides are the same closed forms in a different
    operation order, so they differ by a few ulps (~1e-15 relative); the inverse f-v amplifies an
    f_v error by its slope, at most (1 + 7.56 K)/(N - 1) ~ 78 at f_v -> N, still ~1e-13. Any change
    of a law, constant or branch shows at 1e-3 or more."""
    ell, strain, A = CASES[case]
    n = ms.n
    Av, l_ce, l_mtu = np.full(n, A), np.zeros(n), np.zeros(n)
    for i in range(n):
        _, _, l_opt, _, l_slack = _params(ms, i)
        l_ce[i] = ell * l_opt
        l_mtu[i] = l_ce[i] + l_slack * (1.0 + strain)
    v, F, fl, fv = _outputs(ms, Av, l_ce, l_mtu)
    for i in range(n):
        key, f_max, l_opt, v_max, l_slack = _params(ms, i)
        e = l_ce[i] / l_opt
        fse = ref_fse(l_mtu[i] - l_ce[i], l_slack)
        num, den = balance_terms(A, l_ce[i], l_mtu[i], l_opt, l_slack)
        fv_ref = num / den
        # the reference's inverse f-v (3.3 item 7), closed form
        if fv_ref <= 1.0:
            vb = (fv_ref - 1.0) / (1.0 + K_FV * fv_ref)
        elif fv_ref <= N_ECC:
            x = (fv_ref - N_ECC) / (N_ECC - 1.0)
            vb = (x + 1.0) / (1.0 - ECC_SLOPE * K_FV * x)
        else:
            vb = 1.0 + FLOOR * (fv_ref - N_ECC)
        # ... which must agree with the forward law (consistency of the reference itself)
        assert ref_fv(vb) == pytest.approx(fv_ref, rel=1e-12, abs=1e-15)
        tag = (case, key, i)
        assert F[i] == pytest.approx(f_max * fse, rel=1e-9, abs=1e-12), tag
        assert fl[i] == pytest.approx(ref_fl(e), rel=1e-9, abs=1e-15), tag
        assert fv[i] == pytest.approx(fv_ref, rel=1e-9, abs=1e-12), tag
        assert v[i] == pytest.approx(v_max * vb, rel=1e-9, abs=1e-12 * v_max), tag
    # the cases really sit on the branches their names claim (guards the test's own construction)
    lo = np.array([_params(ms, i)[2] for i in range(n)])
    vbar = v / np.array([_params(ms, i)[3] for i in range(n)])
    if case.startswith("buffer_only"):
        assert np.all(F == 0.0) and np.all(l_ce / lo < 1.0 - W)
        assert np.all(vbar > 0.0)          # the buffer alone pushes the CE longer
    if case == "buffer_only_eccentric":
        assert np.all((fv > 1.0) & (fv <= N_ECC))
    if case.endswith("beyond_N"):
        assert np.all(fv > N_ECC)
    if case in ("slack", "parallel_elastic_slack"):
        assert np.all(vbar == -1.0) and np.all(F == 0.0)
    if case == "tendon_concentric":
        assert fv == pytest.approx(np.full(n, 0.5), rel=1e-12)
        assert vbar == pytest.approx(np.full(n, -1.0 / 7.0), rel=1e-12)
    if case == "tendon_eccentric":
        assert fv == pytest.approx(np.full(n, 1.25), rel=1e-12)


# ----------------------------------------------------------------------------- 2. force balance
def test_kernel_velocity_solves_the_force_balance(ms):
    """At seeded random states the kernel's v_ce must be the root of the reference balance
    f_se + f_be = f_v(v_ce/v_max) (A f_l + f_pe + eps), found by brentq on the forward f-v law.

    Tolerance: normalized velocity to abs 1e-10 + rel 1e-9. brentq runs to xtol 1e-15, rtol 4 eps;
    the kernel's closed-form inverse carries a few ulps of f_v amplified by the inverse slope (<= 78),
    i.e. < 1e-13 in vbar. The states cover every branch (asserted below)."""
    rng = np.random.default_rng(20220513)
    n, per = ms.n, 150
    counts = dict(slack=0, conc=0, ecc=0, beyond=0, pe=0, be=0, be_only=0)
    for _ in range(per):
        A = np.exp(rng.uniform(math.log(0.001), 0.0, n))
        ell = rng.uniform(0.2, 1.8, n)
        strain = rng.uniform(-0.03, 0.10, n)
        lo = np.array([_params(ms, i)[2] for i in range(n)])
        ls = np.array([_params(ms, i)[4] for i in range(n)])
        l_ce = ell * lo
        l_mtu = l_ce + ls * (1.0 + strain)
        v, F, fl, fv = _outputs(ms, A, l_ce, l_mtu)
        for i in range(n):
            key, f_max, l_opt, v_max, l_slack = _params(ms, i)
            vb = solve_vbar(A[i], l_ce[i], l_mtu[i], l_opt, l_slack)
            tag = (key, i, A[i], l_ce[i], l_mtu[i])
            assert v[i] / v_max == pytest.approx(vb, rel=1e-9, abs=1e-10), tag
            assert F[i] == pytest.approx(f_max * ref_fse(l_mtu[i] - l_ce[i], l_slack), rel=1e-9, abs=1e-12), tag
            assert fl[i] == pytest.approx(ref_fl(l_ce[i] / l_opt), rel=1e-9), tag
            e = l_ce[i] / l_opt
            slack = l_mtu[i] - l_ce[i] <= l_slack
            counts["slack"] += slack
            counts["conc"] += vb < 0.0 and vb > -1.0
            counts["ecc"] += 0.0 < vb <= 1.0
            counts["beyond"] += vb > 1.0
            counts["pe"] += e > 1.0
            counts["be"] += e < 1.0 - W
            counts["be_only"] += (e < 1.0 - W) and slack
    assert all(c >= 50 for c in counts.values()), counts


# ----------------------------------------------------------------------------- 3. isometric equilibrium
def _isometric_tables(ms):
    """Geometry tables that hold l_MTU = l_opt + l_slack + phi_i for muscle i (one constant-arm
    pair, r0 = rho = s = 1, phi_ref = 0, on its own 'joint' i): the real per-muscle MP and C, with
    a length we choose, held fixed by passing phi0 = phi1."""
    n = ms.n
    PJ = np.full((n, 2), -1, dtype=np.int64)
    PM = np.full((n, 2), M.MODEL_NONE, dtype=np.int64)
    PP = np.zeros((n, 2, 8))
    for i in range(n):
        PJ[i, 0] = i
        PM[i, 0] = M.MODEL_CONST
        PP[i, 0, M.P_PHI_REF], PP[i, 0, M.P_RHO], PP[i, 0, M.P_S], PP[i, 0, M.P_R0] = 0.0, 1.0, 1.0, 1.0
    return PJ, PM, PP


def _ref_equilibrium(A, l0, l_mtu, l_opt, l_slack):
    """The root the 1-D flow dl/dt = v(l) reaches from l0: v has the sign of
    g(l) = f_se + f_be - (A f_l + f_pe + eps) (f_v > 1 <=> lengthening), so walk from l0 in the
    direction sign(g(l0)) on a fine grid (1e-4 l_opt) to the first sign change, then brentq."""
    def g(l):
        num, den = balance_terms(A, l, l_mtu, l_opt, l_slack)
        return num - den
    d = 1.0 if g(l0) > 0.0 else -1.0
    step = 1e-4 * l_opt
    a = l0
    for _ in range(100000):
        b = a + d * step
        if g(b) * g(a) <= 0.0:
            return brentq(g, min(a, b), max(a, b), xtol=1e-16, rtol=4 * EPS, maxiter=500)
        a = b
    raise AssertionError("no equilibrium found")


# (l_MTU offset phi = l_MTU - l_opt - l_slack in units of l_opt, initial tendon strain)
ISO_LENGTHS = {
    # short MTU, tendon stays slack: the equilibrium is f_be = A f_l (+ eps), BUFFER ONLY.
    "buffer": (-0.70, 0.0),
    # reference length, start at slack: CE shortens until f_se = A f_l
    "reference": (0.0, 0.0),
    # reference length, start with the tendon at 8 % strain: CE lengthens (eccentric) to the root
    "reference_from_stretched": (0.0, 0.08),
    # long MTU: PE engaged at the root, f_se = A f_l + f_pe
    "long": (0.40, 0.0),
    "long_from_stretched": (0.40, 0.08),
}


@pytest.mark.parametrize("A", [0.01, 0.2, 1.0])
@pytest.mark.parametrize("length", list(ISO_LENGTHS))
def test_isometric_equilibrium_matches_independent_root(ms, length, A):
    """Hold l_MTU and A (S = A, so the exact activation update keeps A), integrate with the plant's
    integrate_muscles until v_ce -> 0, and compare l_ce with the independent root.

    Tolerance |l_ce - root| <= 1e-9 l_opt. The Rosenbrock step's fixed point is exactly v = 0
    (k1 = k2 = 0 there), so the discrete equilibrium is the continuous one; we integrate until
    |v_ce| < 1e-12 v_max, which with the slowest relaxation rate here (~10 1/s, GAS at A = 1,
    v_max = 0.6 m/s) leaves < 1e-13 m, and brentq's root is good to ~1e-16 m."""
    off, strain0 = ISO_LENGTHS[length]
    n = ms.n
    PJ, PM, PP = _isometric_tables(ms)
    phi = np.array([off * _params(ms, i)[2] for i in range(n)])
    l_mtu = np.zeros(n)
    M.mtu_geometry(phi, ms.MP, PJ, PM, PP, l_mtu, np.zeros((n, 2)))   # the very floats the integrator uses
    ls = np.array([_params(ms, i)[4] for i in range(n)])
    lo = np.array([_params(ms, i)[2] for i in range(n)])
    vmax = np.array([_params(ms, i)[3] for i in range(n)])
    assert l_mtu == pytest.approx(lo + ls + phi, rel=1e-14)
    l_ce = l_mtu - ls * (1.0 + strain0)
    l_start = l_ce.copy()
    Av = np.full(n, A)
    S = np.full(n, A)
    bufs = (np.zeros(n), np.zeros((n, 2)), np.zeros(n), np.zeros((4, n)))
    dt = 1e-3
    for _ in range(200):                       # up to 20 s in 0.1 s chunks
        for _ in range(100):
            M.integrate_muscles(Av, l_ce, S, phi, phi, dt, 4, ms.MP, PJ, PM, PP, ms.C, *bufs)
        v = _outputs(ms, Av, l_ce, l_mtu)[0]
        if np.all(np.isfinite(v)) and np.max(np.abs(v) / vmax) < 1e-12:
            break
    assert np.all(np.isfinite(l_ce))
    assert Av == pytest.approx(np.full(n, A), rel=1e-14)
    v = _outputs(ms, Av, l_ce, l_mtu)[0]
    for i in range(n):
        key, _, l_opt, v_max, l_slack = _params(ms, i)
        root = _ref_equilibrium(A, l_start[i], l_mtu[i], l_opt, l_slack)
        tag = (length, A, key, i, l_ce[i], root)
        assert abs(v[i]) < 1e-12 * v_max, tag
        assert abs(l_ce[i] - root) <= 1e-9 * l_opt, tag
        e = root / l_opt
        if length == "buffer":   # the case only the buffer elasticity can hold
            assert e < 1.0 - W and l_mtu[i] - root < l_slack, tag
        if length.startswith("long"):
            assert e > 1.0, tag
