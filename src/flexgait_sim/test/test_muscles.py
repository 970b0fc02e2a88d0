"""Hill-type MTU laws and the moment-arm model, against the reference's equations (MODEL_REFERENCE 3)."""
import math

import numpy as np
import pytest

from flexgait_sim import muscles as M
from flexgait_sim.params import load_model


@pytest.fixture(scope="module")
def ms():
    return M.MuscleSet(load_model())


@pytest.fixture(scope="module")
def consts():
    mc = load_model().section("muscle_constants")
    return mc


def test_force_length_peak_and_residual(consts):
    w, c = consts["fl_width"], consts["fl_residual"]
    # f_l = exp(ln(c) |(l - 1)/w|^3): the exponent is 0 at l = 1, so f_l = 1 ...
    assert M.force_length(1.0, w, c) == pytest.approx(1.0, abs=1e-15)
    # ... and |(l - 1)/w| = 1 at l = 1 +- w, so f_l = exp(ln c) = c (the residual force)
    assert M.force_length(1.0 + w, w, c) == pytest.approx(c, rel=1e-12)
    assert M.force_length(1.0 - w, w, c) == pytest.approx(c, rel=1e-12)
    # symmetric about the optimum and decreasing away from it
    assert M.force_length(1.2, w, c) == pytest.approx(M.force_length(0.8, w, c), rel=1e-12)
    assert M.force_length(1.1, w, c) > M.force_length(1.3, w, c)


def test_force_velocity_landmarks(consts):
    N, K, e = consts["eccentric_enhancement"], consts["fv_shape"], consts["eccentric_slope"]
    # isometric: (1 + 0)/(1 - 0) = 1
    assert M.force_velocity(0.0, N, K, e) == pytest.approx(1.0, abs=1e-15)
    # shortening at v_max (v/v_max = -1): numerator 1 + v = 0
    assert M.force_velocity(-1.0, N, K, e) == pytest.approx(0.0, abs=1e-15)
    # lengthening at v_max: N + (N - 1)(1 - 1)/(...) = N, the eccentric enhancement
    assert M.force_velocity(1.0, N, K, e) == pytest.approx(N, rel=1e-14)
    # eccentric limit for v -> infinity: N + (N - 1)/(e K)
    assert M.force_velocity(1e9, N, K, e) == pytest.approx(N + (N - 1.0) / (e * K), rel=1e-6)
    # half v_max concentric: (1 - 0.5)/(1 + 0.5 K) = 0.5/3.5 for K = 5
    assert M.force_velocity(-0.5, N, K, e) == pytest.approx(0.5 / (1 + 0.5 * K), rel=1e-14)


def test_force_velocity_inverse_is_the_inverse(consts):
    N, K, e, fl = (consts["eccentric_enhancement"], consts["fv_shape"], consts["eccentric_slope"],
                   consts["force_velocity_floor_slope"])
    for v in np.linspace(-0.999, 0.999, 41):
        fv = M.force_velocity(v, N, K, e)
        assert M.force_velocity_inverse(fv, N, K, e, fl) == pytest.approx(v, abs=1e-12)
    # beyond N the inverse continues linearly with the stated slope: v = 1 + slope (f_v - N)
    assert M.force_velocity_inverse(N + 2.0, N, K, e, fl) == pytest.approx(1.0 + fl * 2.0, rel=1e-14)


def test_tendon_force_at_reference_strain(ms, consts):
    eps = consts["tendon_reference_strain"]
    for i in range(ms.n):
        ls = ms.MP[i, M.L_SLACK]
        # f_se = ((l_se/l_slack - 1)/eps_ref)^2 = 1 at strain eps_ref, so F = F_max
        assert M.tendon_force_norm(ls * (1 + eps), ls, eps) == pytest.approx(1.0, rel=1e-12)
        # slack tendon carries nothing; half the strain gives a quarter of the force (quadratic law)
        assert M.tendon_force_norm(ls, ls, eps) == 0.0
        assert M.tendon_force_norm(ls * (1 + eps / 2), ls, eps) == pytest.approx(0.25, rel=1e-12)


def test_activation_first_order_rise(ms):
    # A step of S from A0 to 1 with joints still: dA/dt = (S - A)/tau gives
    # A(t) = 1 - (1 - A0) exp(-t/tau); after one time constant 1 - (1 - A0)/e.
    tau = ms.C[M.C_TAU]
    n = ms.n
    A = np.full(n, 0.01)
    phi = np.array([math.pi, 0.0, 3.0, 1.6] * 2)
    l_ce = M.initial_ce_length(ms, phi)
    S = np.ones(n)
    bufs = (np.zeros(n), np.zeros((n, 2)), np.zeros(8), np.zeros((4, n)))
    dt = 1e-3
    steps = int(round(tau / dt))
    for _ in range(steps):
        M.integrate_muscles(A, l_ce, S, phi, phi, dt, 4, ms.MP, ms.PJ, ms.PM, ms.PP, ms.C, *bufs)
    expected = 1.0 - 0.99 * math.exp(-1.0)
    assert A == pytest.approx(np.full(n, expected), rel=1e-12)


def test_moment_arm_is_the_length_derivative(ms):
    """Virtual work per muscle-joint pair: d l_MTU / d phi_j = s rho r(phi_j), and the torque per
    unit force is -s r(phi_j), so d l_MTU / d phi_j = -rho * (d tau_j / d F). The pennation factor
    rho scales the length mapping only (Geyer & Herr 2010, MODEL_REFERENCE 3.2): the model is, by
    design, not energy-consistent by exactly that factor, which this test makes explicit."""
    rng = np.random.default_rng(0)
    h = 1e-6
    checked = 0
    for _ in range(20):
        phi = np.array([rng.uniform(math.radians(60), math.radians(220)), rng.uniform(-0.2, 0.6),
                        rng.uniform(math.radians(40), math.radians(175)), rng.uniform(math.radians(70), math.radians(130))] * 2)
        l0, r0 = np.zeros(ms.n), np.zeros((ms.n, 2))
        M.mtu_geometry(phi, ms.MP, ms.PJ, ms.PM, ms.PP, l0, r0)
        for i in range(ms.n):
            for k in range(2):
                j = ms.PJ[i, k]
                if j < 0:
                    continue
                lp, lm, r = np.zeros(ms.n), np.zeros(ms.n), np.zeros((ms.n, 2))
                pp, pm = phi.copy(), phi.copy()
                pp[j] += h
                pm[j] -= h
                M.mtu_geometry(pp, ms.MP, ms.PJ, ms.PM, ms.PP, lp, r)
                M.mtu_geometry(pm, ms.MP, ms.PJ, ms.PM, ms.PP, lm, r)
                dl = (lp[i] - lm[i]) / (2 * h)
                rho = ms.PP[i, k, M.P_RHO]
                assert dl == pytest.approx(-rho * r0[i, k], abs=1e-8), (ms.names[i], j)
                checked += 1
    assert checked == 20 * 28  # 14 muscle-joint pairs per leg, two legs


def test_reference_length_at_reference_angles(ms):
    # l_MTU = l_opt + l_slack when every spanned joint is at its phi_ref (Delta l(phi_ref) = 0)
    p = load_model()
    for leg_i in range(2):
        for k, m in enumerate(p.muscles):
            i = leg_i * len(p.muscles) + k
            phi = np.array([math.pi, 0.0, math.pi, math.pi / 2] * 2)
            for mj in m.joints:
                phi[leg_i * 4 + [j.name for j in p.joints].index(mj.joint)] = mj.phi_ref
            l, r = np.zeros(ms.n), np.zeros((ms.n, 2))
            M.mtu_geometry(phi, ms.MP, ms.PJ, ms.PM, ms.PP, l, r)
            assert l[i] == pytest.approx(m.l_opt + m.l_slack, abs=1e-12), m.name


def test_torque_signs_match_function(ms):
    """Written out in MODEL_REFERENCE 3.2: hip extensors GLU, HAM give positive hip torque (phi_hip
    increases = extension), HFL, RF negative; VAS extends the knee, BFSH, HAM, GAS flex it; SOL
    and GAS plantarflex (positive), TA dorsiflexes; HAB abducts, HAD adducts."""
    p = load_model()
    phi = np.array([math.pi, 0.0, 3.0, 1.6] * 2)
    l, r = np.zeros(ms.n), np.zeros((ms.n, 2))
    M.mtu_geometry(phi, ms.MP, ms.PJ, ms.PM, ms.PP, l, r)
    jn = [j.name for j in p.joints]
    expected = {("HAB", "hip_abd"): 1, ("HAD", "hip_abd"): -1, ("HFL", "hip_flex"): -1, ("GLU", "hip_flex"): 1,
                ("HAM", "hip_flex"): 1, ("HAM", "knee"): -1, ("RF", "hip_flex"): -1, ("RF", "knee"): 1,
                ("VAS", "knee"): 1, ("BFSH", "knee"): -1, ("GAS", "knee"): -1, ("GAS", "ankle"): 1,
                ("SOL", "ankle"): 1, ("TA", "ankle"): -1}
    for leg_i in range(2):
        for k, m in enumerate(p.muscles):
            i = leg_i * len(p.muscles) + k
            for pk, mj in enumerate(m.joints):
                assert np.sign(r[i, pk]) == expected[(m.name, mj.joint)], (m.name, mj.joint)
                assert ms.PJ[i, pk] == leg_i * 4 + jn.index(mj.joint)


def test_ce_jacobian_matches_finite_difference(ms):
    # the implicit CE-length step uses the analytic dv/dl; compare it with a central difference
    C = ms.C
    rng = np.random.default_rng(3)
    for _ in range(200):
        i = int(rng.integers(ms.n))
        lo, ls, vm = ms.MP[i, M.L_OPT], ms.MP[i, M.L_SLACK], ms.MP[i, M.V_MAX]
        A = rng.uniform(0.01, 1.0)
        l_ce = lo * rng.uniform(0.5, 1.4)
        l_mtu = l_ce + ls * (1 + rng.uniform(0.0, 0.05))
        h = 1e-9
        vp = M._ce_velocity(A, l_ce + h, l_mtu, lo, ls, vm, C)[0]
        vmn = M._ce_velocity(A, l_ce - h, l_mtu, lo, ls, vm, C)[0]
        jac = M._ce_velocity(A, l_ce, l_mtu, lo, ls, vm, C)[4]
        assert jac == pytest.approx((vp - vmn) / (2 * h), rel=1e-4, abs=1e-3)


def test_muscle_integration_matches_an_independent_stiff_solver(ms):
    """A second solver: the plant's scheme (exact activation, 4 Rosenbrock sub-steps of the CE
    length per 1 ms step) against scipy's Radau IIA (order 5, rtol 1e-10) on the same ODEs, for all
    22 muscles over 0.5 s of prescribed joint motion and stimulation, including the stiff regime
    (stimulation 0.01, where A f_l is small) and strong contractions.

    The joints move piecewise linearly with knots every 50 ms and the stimulation is constant between
    knots, so the plant's within-step linear interpolation of the joint angles is exact and both
    solvers integrate the very same l_MTU(t) and S(t); the reference restarts at every knot (where
    the right-hand side is not smooth). What remains is the plant's integration error.
    Tolerance: the plant's stated accuracy (docs/CONVERGENCE.md) is 2 % of F_max and 1 deg over 2 s
    between step sizes; an independent solver must agree as well, so 2 % of F_max in tendon force,
    and the activation, integrated exactly for held stimulation, to 1e-7.
    """
    from scipy.integrate import solve_ivp

    rng = np.random.default_rng(11)
    n, C = ms.n, ms.C
    knot_s, dt, n_knots = 0.05, 1e-3, 10
    # joint angles (internal convention) at the knots: a stride-like excursion around a mid posture
    mid = np.array([math.radians(170), 0.05, math.radians(160), math.radians(95)] * 2)
    amp = np.array([math.radians(25), 0.05, math.radians(35), math.radians(15)] * 2)
    phi_k = mid + amp * rng.uniform(-1, 1, (n_knots + 1, 8))
    S_k = rng.choice([0.01, 0.05, 0.3, 0.8], size=(n_knots, n))
    lo, ls, vm = ms.MP[:, M.L_OPT], ms.MP[:, M.L_SLACK], ms.MP[:, M.V_MAX]
    tau = C[M.C_TAU]

    def l_mtu_at(phi):
        out, r = np.zeros(n), np.zeros((n, 2))
        M.mtu_geometry(phi, ms.MP, ms.PJ, ms.PM, ms.PP, out, r)
        return out

    A0 = np.full(n, 0.05)
    l0 = M.initial_ce_length(ms, phi_k[0])
    # --- the plant's scheme
    A, l_ce = A0.copy(), l0.copy()
    bufs = (np.zeros(n), np.zeros((n, 2)), np.zeros(8), np.zeros((4, n)))
    steps = int(round(knot_s / dt))
    for k in range(n_knots):
        for s in range(steps):
            p0 = phi_k[k] + (phi_k[k + 1] - phi_k[k]) * (s / steps)
            p1 = phi_k[k] + (phi_k[k + 1] - phi_k[k]) * ((s + 1) / steps)
            M.integrate_muscles(A, l_ce, S_k[k], p0, p1, dt, 4, ms.MP, ms.PJ, ms.PM, ms.PP, ms.C, *bufs)
    # --- the reference: y = (A, l_ce), dA/dt = (S - A)/tau, dl/dt = v_ce(A, l, l_MTU(phi(t)))
    y = np.concatenate([A0, l0])
    for k in range(n_knots):
        def rhs(t, y, k=k):
            phi = phi_k[k] + (phi_k[k + 1] - phi_k[k]) * (t / knot_s)
            lm = l_mtu_at(phi)
            v = np.array([M._ce_velocity(y[i], y[n + i], lm[i], lo[i], ls[i], vm[i], C, False)[0] for i in range(n)])
            return np.concatenate([(S_k[k] - y[:n]) / tau, v])
        sol = solve_ivp(rhs, (0.0, knot_s), y, method="Radau", rtol=1e-10, atol=1e-12)
        assert sol.success
        y = sol.y[:, -1]
    A_ref, l_ref = y[:n], y[n:]
    lm_end = l_mtu_at(phi_k[-1])

    def tendon_force(l):   # F / F_max = f_se(l_MTU - l_ce)
        return np.array([M.tendon_force_norm(lm_end[i] - l[i], ls[i], C[M.C_EPS]) for i in range(n)])

    assert np.max(np.abs(A - A_ref)) < 1e-7
    assert np.max(np.abs(tendon_force(l_ce) - tendon_force(l_ref))) < 0.02
    # and the CE lengths themselves, relative to l_opt
    assert np.max(np.abs(l_ce - l_ref) / lo) < 0.01
