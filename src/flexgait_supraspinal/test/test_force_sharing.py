"""Muscle force sharing (paper eq. 6, appendix A1; MODEL_REFERENCE section 5.6).

Angles are internal (Geyer) angles in rad, torques internal-convention N m.
"""
import math

import numpy as np
import pytest

from flexgait_sim.params import load_model
from flexgait_supraspinal import train_force_network as tfn
from flexgait_supraspinal.force_sharing import (ForceSharing, ForceSharingError, default_network_path,
                                                min_squared_forces)


@pytest.fixture(scope="module")
def params():
    return load_model()


@pytest.fixture(scope="module")
def fs(params):
    # this project's own network: the properties below (zero at zero torque, its stated accuracy)
    # are its own; the default, the authors' network, is tested in tests/test_authors_network.py
    return ForceSharing(params, network="own_h64")


def _pair(params, muscle, joint):
    """The moment-arm parameters of one muscle-joint pair, read from the model file."""
    m = next(m for m in params.muscles if m.name == muscle)
    return next(mj for mj in m.joints if mj.joint == joint)


def _kkt_violation(R, tau, F, mu):
    """Largest violation of the KKT conditions of eq. 6 (sufficient for optimality, convex QP).

    Lagrangian L = 1/2 |F|^2 - mu^T (R F - tau) - lam^T F. Stationarity F = R^T mu + lam with
    lam >= 0 and lam_i F_i = 0 is the same as F = max(0, R^T mu): where F_i > 0, lam_i = 0 and
    F_i = (R^T mu)_i; where F_i = 0, lam_i = -(R^T mu)_i >= 0. Returned in N (forces) and N m.
    """
    g = R.T @ mu
    lam = F - g
    return {"primal_nm": float(np.max(np.abs(R @ F - tau))),
            "nonneg_n": float(max(0.0, -np.min(F))),
            "stationarity_n": float(np.max(np.abs(F - np.maximum(0.0, g)))),
            "dual_n": float(max(0.0, -np.min(lam))),
            "complementarity_n2": float(np.max(np.abs(lam * F)))}


def test_exact_solution_satisfies_kkt_on_random_requests(fs, params):
    # 60 requests spread over the whole training domain (angles to the abort margin, torques up
    # to each joint's maximal muscle torque), so many different active sets occur.
    lo, hi = tfn.angle_domain(params)
    tau, pk, pa, R = tfn.sample_requests(fs, 60, np.random.default_rng(7), lo, hi)
    supports = set()
    for i in range(len(tau)):
        res = fs.solve_exact_result(tau[i], pk[i], pa[i])
        assert res.feasible
        v = _kkt_violation(R[i], tau[i], res.F, res.mu)
        scale_f = 1.0 + float(np.max(res.F))  # forces reach 1e4 N: tolerances relative to them
        assert v["primal_nm"] <= 1e-9 * (1.0 + float(np.max(np.abs(tau[i])))), v
        assert v["nonneg_n"] == 0.0
        assert v["stationarity_n"] <= 1e-8 * scale_f, v
        assert v["dual_n"] <= 1e-8 * scale_f, v
        assert v["complementarity_n2"] <= 1e-8 * scale_f ** 2, v
        supports.add(tuple(res.F > 0))
    # the instances exercise the inequality constraints, not one lucky active set
    assert len(supports) >= 5


def test_pure_knee_extension_at_165deg_by_hand(fs, params):
    # At phi_knee = 165 deg = phi_max of the RF and VAS knee arms, r = r_max exactly (section 3.2):
    # r_V = r_R = 0.06 m; hip arms h_G = h_R = 0.08 m (GLU, RF). For tau = (0, t, 0), t > 0, guess
    # the active set {VAS, RF, GLU} (RF's hip flexion is cancelled by GLU) and use F = R^T mu:
    #   VAS = r_V mu_k, RF = r_R mu_k - h_R mu_h, GLU = h_G mu_h
    #   hip:  h_G GLU - h_R RF = 0           ->  mu_h = h_R r_R mu_k / (h_G^2 + h_R^2)
    #   knee: r_V VAS + r_R RF = t           ->  mu_k = t / (r_V^2 + r_R^2 h_G^2/(h_G^2 + h_R^2))
    # With the file's numbers: mu_h = mu_k * 0.06*0.08/0.0128 = 0.375 mu_k, mu_k = t / 0.0054,
    # VAS = t/0.09 = 11.11 t, RF = GLU = t/0.18 = 5.556 t [N per N m].
    # The guess is optimal: HAM = h_HAM mu_h - 0.05 mu_k = 0.03 mu_k - 0.05 mu_k < 0 -> 0;
    # HFL = -0.08 mu_h < 0, BFSH = -0.04 mu_k < 0, GAS = -r_GAS,k mu_k < 0; SOL, TA: mu_a = 0.
    t = 40.0
    rV = _pair(params, "VAS", "knee").r_max
    rR = _pair(params, "RF", "knee").r_max
    hG = _pair(params, "GLU", "hip_flex").r0
    hR = _pair(params, "RF", "hip_flex").r0
    phi_k = _pair(params, "VAS", "knee").phi_max
    assert phi_k == _pair(params, "RF", "knee").phi_max  # the hand computation needs both at r_max
    mu_k = t / (rV ** 2 + rR ** 2 * hG ** 2 / (hG ** 2 + hR ** 2))
    mu_h = hR * rR * mu_k / (hG ** 2 + hR ** 2)
    expected = dict(HFL=0.0, GLU=hG * mu_h, HAM=0.0, RF=rR * mu_k - hR * mu_h, VAS=rV * mu_k,
                    BFSH=0.0, GAS=0.0, SOL=0.0, TA=0.0)
    F = fs.solve_exact([0.0, t, 0.0], phi_k, math.radians(90.0))
    for k, name in enumerate(fs.sagittal_muscles):
        assert F[k] == pytest.approx(expected[name], abs=1e-6), name
    assert F[fs.sagittal_muscles.index("VAS")] == pytest.approx(t / 0.09, rel=1e-9)  # the numbers above


def test_pure_hip_extension_matches_reference_qp(fs, params):
    # MODEL_REFERENCE 5.6 reports the QP for tau = (50, 0, 0) as GLU 393, HAM 232, VAS 194 N
    # (rounded). Those numbers are consistent only with r_VAS = 0.06 m, i.e. the knee at 165 deg:
    # HAM's knee flexion (0.05 HAM) is held by VAS, so with mu_k the knee multiplier
    # VAS = 0.06 mu_k, GLU - HAM = 0.05 mu_k, 0.05 HAM = 0.06 VAS, 0.08 (GLU + HAM) = 50,
    # giving mu_k = 3221.6, GLU 393.0, HAM 232.0, VAS 193.3 (independent of the ankle angle).
    F = dict(zip(fs.sagittal_muscles, fs.solve_exact([50.0, 0.0, 0.0], math.radians(165.0), math.radians(100.0))))
    assert F["GLU"] == pytest.approx(393.0, abs=0.6)
    assert F["HAM"] == pytest.approx(232.0, abs=0.6)
    assert F["VAS"] == pytest.approx(194.0, abs=1.0)
    for name in ("HFL", "RF", "BFSH", "GAS", "SOL", "TA"):
        assert F[name] == pytest.approx(0.0, abs=1e-9), name


def test_exact_solution_is_positively_homogeneous(fs):
    # Scaling tau by c > 0 scales the feasible set by c and the objective by c^2: F(c tau) = c F(tau).
    # The homogeneous network map relies on this.
    tau = np.array([-35.0, 60.0, 90.0])
    F1 = fs.solve_exact(tau, 2.6, 1.8)
    F3 = fs.solve_exact(3.0 * tau, 2.6, 1.8)
    np.testing.assert_allclose(F3, 3.0 * F1, rtol=1e-9, atol=1e-9)


def test_frontal_rule(fs, params):
    # One joint, HAB (arm +0.06 m) and HAD (-0.03 m): eq. 6 gives F = max(0, r mu), so only the
    # muscle pulling the requested way works, F_HAB = tau/0.06 or F_HAD = -tau/0.03.
    # 30 N m -> 500 N of HAB; -30 N m -> 1000 N of HAD (the file's arms, read below).
    r_hab = _pair(params, "HAB", "hip_abd").r0
    r_had = _pair(params, "HAD", "hip_abd").r0
    assert fs.frontal_muscles == ("HAB", "HAD")
    assert fs.frontal(30.0) == pytest.approx((30.0 / r_hab, 0.0))
    assert fs.frontal(30.0)[0] == pytest.approx(500.0)
    assert fs.frontal(-30.0) == pytest.approx((0.0, 30.0 / r_had))
    assert fs.frontal(-30.0)[1] == pytest.approx(1000.0)
    assert fs.frontal(0.0) == (0.0, 0.0)
    # the closed form is the QP of the 1 x 2 problem
    R = np.array([fs.frontal_arms_m])
    for t in (-55.0, 12.5):
        np.testing.assert_allclose(fs.frontal(t), min_squared_forces(R, [t]).F, atol=1e-9)


def test_infeasible_request_returns_closest_reachable_torque():
    # Two muscles that both pull the same way cannot make a negative torque: the closest reachable
    # torque is 0, with zero forces.
    res = min_squared_forces(np.array([[0.05, 0.08]]), [-10.0])
    assert not res.feasible
    np.testing.assert_allclose(res.F, [0.0, 0.0], atol=1e-12)
    # Two joints, one muscle each, both with positive arms; tau = (-1, 2): min (F1 + 1)^2 + (F2 - 2)^2
    # over F >= 0 is F = (0, 2), torque (0, 2), residual (1, 0).
    res = min_squared_forces(np.eye(2), [-1.0, 2.0])
    assert not res.feasible
    np.testing.assert_allclose(res.F, [0.0, 2.0], atol=1e-8)
    np.testing.assert_allclose(res.torque_residual, [1.0, 0.0], atol=1e-8)


def test_leg_forces_exact_uses_the_model_order(fs, params):
    # tau in joint order (hip_flex, hip_abd, knee, ankle); the 11 forces in muscle order
    # HAB HAD HFL GLU HAM RF VAS BFSH GAS SOL TA: the knee request of the hand test plus 30 N m of
    # abduction must put 500 N on HAB (index 0) and 11.11 N/N m on VAS (index 6).
    assert tuple(j.name for j in params.joints) == ("hip_flex", "hip_abd", "knee", "ankle")
    phi = np.array([math.pi, 0.1, math.radians(165.0), math.radians(90.0)])
    F = fs.leg_forces([0.0, 30.0, 9.0, 0.0], phi, method="exact")
    names = [m.name for m in params.muscles]
    assert F[names.index("HAB")] == pytest.approx(500.0)
    assert F[names.index("HAD")] == 0.0
    assert F[names.index("VAS")] == pytest.approx(9.0 / 0.09)
    np.testing.assert_allclose(F[fs.sagittal_index], fs.solve_exact([0.0, 9.0, 0.0], phi[2], phi[3]))


def test_bad_input_is_refused_with_a_clear_error(fs):
    with pytest.raises(ForceSharingError, match=r"shape \(3,\)"):
        fs.solve_exact([1.0, 2.0], 2.5, 1.6)
    with pytest.raises(ForceSharingError, match="finite"):
        fs.solve_exact([1.0, np.nan, 0.0], 2.5, 1.6)
    with pytest.raises(ForceSharingError, match="phi_knee"):
        fs.solve_exact([1.0, 0.0, 0.0], float("inf"), 1.6)
    with pytest.raises(ForceSharingError, match="method must be one of"):
        fs.leg_forces(np.zeros(4), np.ones(4), method="fmincon")
    with pytest.raises(ForceSharingError, match="finite"):
        fs.leg_forces([0.0, 0.0, np.inf, 0.0], np.ones(4), method="network")
    with pytest.raises(ForceSharingError, match=r"shape \(4,\)"):
        fs.leg_forces(np.zeros(3), np.ones(4))
    with pytest.raises(ForceSharingError, match="tau_roll"):
        fs.frontal(float("nan"))


def test_network_refuses_weights_of_another_model():
    # a stronger VAS changes eq. 6's solution: the shipped weights no longer describe the model
    other = load_model(overrides={"muscles": [
        dict(m, f_max_n=m["f_max_n"] * (2 if m["name"] == "VAS" else 1)) for m in load_model().raw["muscles"]]})
    with pytest.raises(ForceSharingError, match="retrain"):
        ForceSharing(other, network="default")
    ForceSharing(other, network=None)  # the exact solver still works


def test_network_kernel_matches_batch_form_and_is_zero_at_zero_torque(fs, params):
    # two implementations of the same network (numba kernel for the tick, numpy for batches)
    rng = np.random.default_rng(3)
    lo, hi = tfn.angle_domain(params)
    tau, pk, pa, _ = tfn.sample_requests(fs, 20, rng, lo, hi)
    pk[0], pa[0] = hi[0] + 0.3, lo[1] - 0.3  # outside the trained range: both clip
    batch = fs.solve_network_batch(tau, pk, pa)
    for i in range(len(tau)):
        np.testing.assert_allclose(fs.solve_network(tau[i], pk[i], pa[i]), batch[i], rtol=1e-12, atol=1e-9)
    # homogeneous map: F = m * G(direction) with m = 0 at zero torque, so exactly no force
    assert np.all(fs.solve_network(np.zeros(3), 2.0, 1.6) == 0.0)
    # the leg call scatters the same 9 forces and the frontal rule into the 11-vector
    phi = np.array([2.8, 0.05, pk[1], pa[1]])
    F = fs.leg_forces([tau[1, 0], -20.0, tau[1, 1], tau[1, 2]], phi, method="network")
    np.testing.assert_allclose(F[fs.sagittal_index], batch[1], rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(F[fs.frontal_index], fs.frontal(-20.0), rtol=1e-12)


@pytest.mark.parametrize("network", ["authors", "own_h64"])
def test_kernel_equals_batch_form_for_each_shipped_width(params, network):
    # the kernel pads the hidden layer to a power of two (1000 -> 1024, 64 -> 64) and sums in
    # halving trees; numpy's batch form sums in BLAS's order: they agree to rounding, where the
    # force is a sum of about 1000 terms of up to F_max (~5 kN) with relative rounding ~1e-16
    f = ForceSharing(params, network=network)
    rng = np.random.default_rng(11)
    lo, hi = tfn.angle_domain(params)
    tau, pk, pa, _ = tfn.sample_requests(f, 50, rng, lo, hi)
    batch = f.solve_network_batch(tau, pk, pa)
    for i in range(len(tau)):
        np.testing.assert_allclose(f.solve_network(tau[i], pk[i], pa[i]), batch[i], rtol=1e-12, atol=1e-9)


def test_kernel_tanh_within_a_few_ulp_of_libm():
    # _tanh: Taylor series of expm1 to degree 11 at y <= 0.157 (truncation < 1e-17) and eight
    # doublings q(2 + q), each at most doubling the relative error: below 2**9 ulp = 1.1e-13
    # a priori; saturates to exactly +-1 beyond |s| = 20 (tanh(20) = 1 - 8e-18 rounds to 1)
    from flexgait_supraspinal.force_sharing import _tanh
    s = np.concatenate([np.linspace(-25.0, 25.0, 20001), np.logspace(-300, 1.4, 2000),
                        -np.logspace(-300, 1.4, 2000)])
    got = np.array([_tanh(v) for v in s])
    ref = np.tanh(s)
    nz = ref != 0.0
    assert np.max(np.abs(got[nz] - ref[nz]) / np.abs(ref[nz])) < 1.1e-13
    assert _tanh(0.0) == 0.0 and _tanh(25.0) == 1.0 and _tanh(-25.0) == -1.0
    assert np.all(got == -np.array([_tanh(-v) for v in s]))      # odd


# Stated accuracy of the own network (docs/FORCE_SHARING.md): on its 20000-request
# held-out set within the soft limits (force_network_h64.json, "soft_limits") the 99th
# percentile force error is 0.045 F_max, the per-joint torque error p99 <= 9.2 N m and the
# median relative torque error 1.1 %. The bounds below are those plus about 50 % for the
# sampling spread of the 400 requests used here (a seed the training never used): a p99 of
# 400 samples rests on 4 samples.
NETWORK_FORCE_P99_FRAC_FMAX = 0.07
NETWORK_TORQUE_P99_NM = 14.0
NETWORK_REL_TORQUE_MEDIAN = 0.016


def test_own_network_stays_close_to_the_exact_solution(fs, params):
    assert default_network_path("own_h64").stat().st_size < 1_000_000
    lo, hi = tfn.angle_domain(params, widen=False)
    tau, pk, pa, R = tfn.sample_requests(fs, 400, np.random.default_rng(424242), lo, hi)
    F_exact, infeasible = tfn.solve_requests(R, tau)
    assert infeasible == 0
    ev = tfn.compare(fs.solve_network_batch(tau, pk, pa), F_exact, R, tau, fs.f_max_sagittal)
    assert ev["force_error_frac_fmax"]["p99"] <= NETWORK_FORCE_P99_FRAC_FMAX, ev["force_error_frac_fmax"]
    for joint, e in ev["torque_error_nm"].items():
        assert e["p99"] <= NETWORK_TORQUE_P99_NM, (joint, e)
    assert ev["torque_error_relative"]["median"] <= NETWORK_REL_TORQUE_MEDIAN, ev["torque_error_relative"]


def test_backpropagation_matches_finite_differences():
    # The hand-written gradient of the trainer against central differences of its own loss
    # (float64, a small random network; the loss is smooth where no output sits at the ReLU kink,
    # so the step 1e-6 is far below the smallest |z| here).
    rng = np.random.default_rng(5)
    X, Y = rng.normal(size=(12, 5)), np.abs(rng.normal(size=(12, 9)))
    params = [rng.normal(size=(5, 7)), rng.normal(size=7), rng.normal(size=(7, 9)), rng.normal(size=9) + 0.5]
    _, grads = tfn.loss_and_grads(params, X, Y)
    h = 1e-6
    for p, g in zip(params, grads):
        for idx in [tuple(rng.integers(0, n) for n in p.shape) for _ in range(4)]:
            old = p[idx]
            p[idx] = old + h
            up = tfn.loss_and_grads(params, X, Y)[0] / Y.size
            p[idx] = old - h
            down = tfn.loss_and_grads(params, X, Y)[0] / Y.size
            p[idx] = old
            assert g[idx] == pytest.approx((up - down) / (2 * h), rel=1e-5, abs=1e-9)


def test_walking_samples_file_is_read_and_checked(fs, params, tmp_path):
    lo, hi = tfn.angle_domain(params)
    good = tmp_path / "walk.npz"
    # the second sample's knee lies 1 rad beyond the trained range: it is clipped, like the network input
    np.savez(good, tau_sagittal_nm=np.array([[10.0, -5.0, 40.0], [0.0, 20.0, -3.0]]),
             phi_knee_rad=np.array([2.5, hi[0] + 1.0]), phi_ankle_rad=np.array([1.6, 1.7]))
    tau, pk, pa, R = tfn.load_walking_samples(good, fs, lo, hi)
    assert tau.shape == (2, 3) and R.shape == (2, 3, 9)
    assert pk[1] == hi[0]
    np.testing.assert_allclose(R[0], fs.sagittal_moment_arms(2.5, 1.6))
    bad = tmp_path / "bad.npz"
    np.savez(bad, tau=np.zeros((2, 3)))
    with pytest.raises(ForceSharingError, match="tau_sagittal_nm"):
        tfn.load_walking_samples(bad, fs, lo, hi)


def test_training_requests_stay_within_the_muscle_capacity(fs, params):
    # both samplers draw torques inside [-T_flex, T_ext] per joint at the sampled angles, where
    # T_ext = sum of F_max r over the extending arms (capacity_torques)
    lo, hi = tfn.angle_domain(params)
    for fraction in (0.0, 1.0):
        tau, _, _, R = tfn.sample_requests(fs, 300, np.random.default_rng(11), lo, hi, sparse_fraction=fraction)
        t_ext, t_flex = tfn.capacity_torques(R, fs.f_max_sagittal)
        assert np.all(tau <= t_ext + 1e-9) and np.all(tau >= -t_flex - 1e-9)
    with pytest.raises(ForceSharingError, match="sparse_fraction"):
        tfn.sample_requests(fs, 3, np.random.default_rng(0), lo, hi, sparse_fraction=1.5)
