"""Train the force-sharing network of appendix A1 from exactly solved samples of eq. 6.

    python -m flexgait_supraspinal.train_force_network --out FILE.npz [--samples N] [--hidden H]
        [--seed S] [--walking-samples FILE.npz] [--epochs E] [--input-map homogeneous|plain]
        [--sparse-fraction F] [--eval-samples FILE.npz]

Samples (appendix A1: random torque/angle combinations within physiological limits, plus
walking samples when given): knee and ankle internal angles uniform over the soft-limit range
widened by the abort margin of the model file (a running simulation can visit exactly that
range; beyond it the run is stopped), and joint torques within the joint's maximal muscle
flexion and extension torque at the sampled angles,
T_ext,j = sum_{R_ji > 0} F_max,i R_ji, T_flex,j = sum_{R_ji < 0} F_max,i |R_ji|: uniform in that
box, and for ``--sparse-fraction`` of them along walking-like sparse directions (see
``sample_requests``).
Targets are the exact eq. 6 forces (``force_sharing.min_squared_forces``) over F_max.

Network: 5 inputs, one tanh hidden layer, a ReLU output layer (the paper's activations), trained
with Adam on the MSE of the normalized forces (a small numpy trainer: scikit-learn's
MLPRegressor cannot put a ReLU on its output layer). The default input map is homogeneous:
eq. 6 gives F(c tau) = c F(tau) for c > 0, so the network learns the forces per unit of
normalized torque magnitude from the torque direction and the angles, and inference scales
them back (exact zero at zero torque, the same relative accuracy at every torque size).
``--input-map plain`` trains the paper's map (scaled torques in, forces over F_max out).

Writes FILE.npz (weights and normalization, see ``force_sharing.ForceNetwork``) and FILE.json
(the training report: samples, epochs, wall time, seed, held-out errors against the exact QP).
"""
from __future__ import annotations

import argparse
import json
import math
import pathlib
import platform
import sys
import time

import numpy as np

from flexgait_common.files import read_npz
from flexgait_sim.params import load_model

from .force_sharing import (NETWORK_ANGLE_JOINTS, ForceNetwork, ForceSharing, ForceSharingError,
                            encode_inputs, min_squared_forces, sagittal_fingerprint)

# Held-out sets: fixed sizes and seeds apart from the training seed, so reports are comparable.
TEST_SAMPLES = 20000
TEST_SEED_OFFSET = 1_000_003
# Walking-like held-out set: torques capped at the stance propulsion limit of the original
# model (|tau| <= 150 N m, MODEL_REFERENCE section 5.5), angles within the soft limits.
MODERATE_TORQUE_NM = 150.0


# ----------------------------------------------------------------------------- domain
def angle_domain(params, widen: bool = True) -> tuple[np.ndarray, np.ndarray]:
    """(lo, hi) [rad] of the knee and ankle internal angles: soft limits, +- abort margin."""
    margin = math.radians(float(params.section("soft_limits")["abort_beyond_deg"])) if widen else 0.0
    by_name = {j.name: j.limit for j in params.joints}
    lo = np.array([by_name[n][0] - margin for n in NETWORK_ANGLE_JOINTS])
    hi = np.array([by_name[n][1] + margin for n in NETWORK_ANGLE_JOINTS])
    return lo, hi


def capacity_torques(R: np.ndarray, f_max: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Maximal muscle extension and flexion torques [N m], both >= 0, for R (..., 3, 9).

    T_ext,j = sum over R_ji > 0 of F_max,i R_ji; T_flex,j = sum over R_ji < 0 of F_max,i |R_ji|.
    """
    FR = R * f_max
    return np.clip(FR, 0, None).sum(-1), np.clip(-FR, 0, None).sum(-1)


def torque_scale(fs: ForceSharing, lo, hi, n_grid: int = 41) -> np.ndarray:
    """Input scales (2, 3) [N m]: the largest maximal muscle extension (row 0) and flexion
    (row 1) torque of hip, knee, ankle over the angle domain.

    Separate scales per direction, because the ankle's dorsiflexors (TA) are ten times weaker
    than its plantarflexors: one scale would leave dorsiflexion requests near zero input while
    their forces per unit input are ten times larger than the rest.
    """
    best = np.zeros((2, 3))
    for pk in np.linspace(lo[0], hi[0], n_grid):
        for pa in np.linspace(lo[1], hi[1], n_grid):
            t_ext, t_flex = capacity_torques(fs.sagittal_moment_arms(pk, pa), fs.f_max_sagittal)
            best = np.maximum(best, np.stack([t_ext, t_flex]))
    return best


# ----------------------------------------------------------------------------- samples
def sample_requests(fs: ForceSharing, n: int, rng: np.random.Generator, lo, hi, torque_cap_nm: float | None = None,
                    sparse_fraction: float = 0.0):
    """Random requests: angles uniform in [lo, hi], torques in the capacity box.

    Torques are uniform in the box, except for a ``sparse_fraction`` of the requests whose
    direction is drawn with independent Laplace components (in units of the capacity) and whose
    size is uniform up to the box: those directions lie near the planes and axes where one or
    two joint torques are small, as in walking (a swing leg with a near-zero ankle torque), which
    the uniform box samples thinly. Returns tau (n, 3) [N m], phi_knee (n,), phi_ankle (n,)
    [rad], R (n, 3, 9) [m]. ``torque_cap_nm`` additionally limits every |tau_j|.
    """
    if not 0.0 <= sparse_fraction <= 1.0:
        raise ForceSharingError(f"sparse_fraction must lie in [0, 1], got {sparse_fraction}")
    pk = rng.uniform(lo[0], hi[0], n)
    pa = rng.uniform(lo[1], hi[1], n)
    R = np.stack([fs.sagittal_moment_arms(a, b) for a, b in zip(pk, pa)]) if n else np.zeros((0, 3, 9))
    t_ext, t_flex = capacity_torques(R, fs.f_max_sagittal)
    if torque_cap_nm is not None:
        t_ext, t_flex = np.minimum(t_ext, torque_cap_nm), np.minimum(t_flex, torque_cap_nm)
    tau = -t_flex + rng.uniform(0.0, 1.0, (n, 3)) * (t_ext + t_flex)
    if sparse_fraction > 0.0:
        sparse = rng.uniform(0.0, 1.0, n) < sparse_fraction
        d = rng.laplace(0.0, 1.0, (n, 3))
        c = d / np.max(np.abs(d), axis=1, keepdims=True) * rng.uniform(0.0, 1.0, (n, 1))
        tau[sparse] = (c * np.where(c > 0, t_ext, t_flex))[sparse]
    return tau, pk, pa, R


def load_walking_samples(path, fs: ForceSharing, lo, hi):
    """Walking samples from an .npz with tau_sagittal_nm (N, 3) [hip_flex, knee, ankle],
    phi_knee_rad (N,), phi_ankle_rad (N,): internal convention. Angles are clipped to [lo, hi]
    (the network clips its inputs the same way)."""
    path = pathlib.Path(path)
    d = read_npz(path, ForceSharingError, "walking samples")
    need = ("tau_sagittal_nm", "phi_knee_rad", "phi_ankle_rad")
    if any(k not in d for k in need):
        raise ForceSharingError(f"{path}: walking samples need arrays {need} (internal convention, "
                                f"torques [hip_flex, knee, ankle] in N m, angles in rad); found {sorted(d)}")
    tau = np.asarray(d["tau_sagittal_nm"], float)
    pk = np.asarray(d["phi_knee_rad"], float).ravel()
    pa = np.asarray(d["phi_ankle_rad"], float).ravel()
    if tau.ndim != 2 or tau.shape[1] != 3 or not (len(tau) == len(pk) == len(pa)):
        raise ForceSharingError(f"{path}: expected tau_sagittal_nm (N, 3), phi_knee_rad (N,), phi_ankle_rad (N,); "
                                f"got {tau.shape}, {pk.shape}, {pa.shape}")
    ok = np.all(np.isfinite(tau), 1) & np.isfinite(pk) & np.isfinite(pa)
    if not np.all(ok):
        raise ForceSharingError(f"{path}: {int(np.sum(~ok))} walking samples are not finite")
    pk, pa = np.clip(pk, lo[0], hi[0]), np.clip(pa, lo[1], hi[1])
    R = np.stack([fs.sagittal_moment_arms(a, b) for a, b in zip(pk, pa)]) if len(pk) else np.zeros((0, 3, 9))
    return tau, pk, pa, R


def solve_requests(R: np.ndarray, tau: np.ndarray) -> tuple[np.ndarray, int]:
    """Exact eq. 6 forces (n, 9) [N] and the number of infeasible requests (fallback used)."""
    F = np.zeros((len(tau), R.shape[2]))
    infeasible = 0
    for i in range(len(tau)):
        res = min_squared_forces(R[i], tau[i])
        F[i] = res.F
        infeasible += not res.feasible
    return F, infeasible


# ----------------------------------------------------------------------------- training
def _targets(F: np.ndarray, m: np.ndarray, f_max: np.ndarray) -> np.ndarray:
    """Network targets: F / F_max, divided by m for the homogeneous map (m = 1 for plain)."""
    return F / f_max / np.where(m > 0, m, 1.0)[:, None]


def loss_and_grads(params, X, Y):
    """MSE of y = relu(tanh(X W1 + b1) W2 + b2) against Y and its gradient (backpropagation).

    params = [W1, b1, W2, b2]; returns (sum of squared errors, [dW1, db1, dW2, db2] of the mean).
    """
    W1, b1, W2, b2 = params
    h = np.tanh(X @ W1 + b1)
    z = h @ W2 + b2
    d = np.maximum(z, 0) - Y
    dz = (2.0 / d.size) * d * (z > 0)
    dh = (dz @ W2.T) * (1 - h * h)
    return float(np.sum(d * d)), [X.T @ dh, dh.sum(0), h.T @ dz, dz.sum(0)]


def train_adam(X, Y, hidden: int, epochs: int, batch: int, lr: float, seed: int, log=None):
    """Fit y = relu(tanh(X W1 + b1) W2 + b2) to Y by Adam on the MSE (float32).

    Learning rate: cosine decay from lr to lr/100 over the epochs (the last epochs refine).
    Returns (W1, b1, W2, b2, history of per-epoch mean training loss).
    """
    rng = np.random.default_rng(seed)
    X = X.astype(np.float32)
    Y = Y.astype(np.float32)
    n_in, n_out = X.shape[1], Y.shape[1]
    # Glorot-uniform weights; output bias at the mean target so no output ReLU starts dead
    W1 = rng.uniform(-1, 1, (n_in, hidden)).astype(np.float32) * np.float32(math.sqrt(6 / (n_in + hidden)))
    b1 = np.zeros(hidden, np.float32)
    W2 = rng.uniform(-1, 1, (hidden, n_out)).astype(np.float32) * np.float32(math.sqrt(6 / (hidden + n_out)))
    b2 = Y.mean(0).astype(np.float32)
    params = [W1, b1, W2, b2]
    m1 = [np.zeros_like(p) for p in params]
    m2 = [np.zeros_like(p) for p in params]
    beta1, beta2, eps = 0.9, 0.999, 1e-8
    n = len(X)
    steps_per_epoch = max(1, math.ceil(n / batch))
    t = 0
    history = []
    for ep in range(epochs):
        lr_ep = lr * (0.01 + 0.99 * 0.5 * (1 + math.cos(math.pi * ep / max(1, epochs - 1))))
        order = rng.permutation(n)
        total = 0.0
        for s in range(steps_per_epoch):
            idx = order[s * batch:(s + 1) * batch]
            sse, grads = loss_and_grads(params, X[idx], Y[idx])
            total += sse
            t += 1
            c1 = 1 - beta1 ** t
            c2 = 1 - beta2 ** t
            for p, g, a, b in zip(params, grads, m1, m2):
                a *= beta1
                a += (1 - beta1) * g
                b *= beta2
                b += (1 - beta2) * g * g
                p -= np.float32(lr_ep) * (a / c1) / (np.sqrt(b / c2) + eps)
        history.append(total / (n * n_out))
        if log is not None and (ep % 10 == 0 or ep == epochs - 1):
            log(f"epoch {ep + 1}/{epochs}: train MSE {history[-1]:.3e} (lr {lr_ep:.2e})")
    return W1, b1, W2, b2, history


# ----------------------------------------------------------------------------- evaluation
def compare(F_net: np.ndarray, F_exact: np.ndarray, R: np.ndarray, tau: np.ndarray, f_max: np.ndarray) -> dict:
    """Errors of the network against eq. 6: forces [N] and over F_max, torques [N m]."""
    dF = np.abs(F_net - F_exact)
    dT = np.abs(np.einsum("nji,ni->nj", R, F_net) - tau)
    rel_T = np.linalg.norm(dT, axis=1) / np.maximum(np.linalg.norm(tau, axis=1), 1e-12)

    def stats(a):
        return {"mean": float(np.mean(a)), "rms": float(np.sqrt(np.mean(a * a))),
                "p99": float(np.percentile(a, 99)), "max": float(np.max(a))}

    return {"n": int(len(tau)),
            "force_error_n": stats(dF),
            "force_error_frac_fmax": stats(dF / f_max),
            "force_error_n_per_muscle_p99": [float(v) for v in np.percentile(dF, 99, axis=0)],
            "torque_error_nm": {j: stats(dT[:, k]) for k, j in enumerate(("hip_flex", "knee", "ankle"))},
            "torque_error_relative": {"median": float(np.median(rel_T)), "p99": float(np.percentile(rel_T, 99))},
            "torque_request_abs_nm_mean": float(np.mean(np.abs(tau))),
            "exact_force_n_mean": float(np.mean(F_exact))}


def heldout_sets(fs: ForceSharing, params, seed: int, n: int = TEST_SAMPLES) -> dict:
    """The held-out sets of every report, each (tau, phi_knee, phi_ankle, R, F_exact).

    soft_limits: angles within the soft limits, torques uniform up to capacity; widened: angles
    to the abort margin; moderate: |tau_j| <= 150 N m; sparse: soft limits, all requests with
    the sparse (walking-like) directions of ``sample_requests``.
    """
    lo_w, hi_w = angle_domain(params, widen=True)
    lo_s, hi_s = angle_domain(params, widen=False)
    rng = np.random.default_rng(seed + TEST_SEED_OFFSET)
    sets = {}
    for name, (lo, hi, cap, sparse) in {"soft_limits": (lo_s, hi_s, None, 0.0), "widened": (lo_w, hi_w, None, 0.0),
                                        "moderate": (lo_s, hi_s, MODERATE_TORQUE_NM, 0.0),
                                        "sparse": (lo_s, hi_s, None, 1.0)}.items():
        tau, pk, pa, R = sample_requests(fs, n, rng, lo, hi, cap, sparse)
        F, _ = solve_requests(R, tau)
        sets[name] = (tau, pk, pa, R, F)
    return sets


# ----------------------------------------------------------------------------- command
def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m flexgait_supraspinal.train_force_network",
                                 description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", required=True, help="weight file to write (.npz); the report goes beside it (.json)")
    ap.add_argument("--samples", type=int, default=500_000, help="random training samples (paper: 500000)")
    ap.add_argument("--hidden", type=int, default=64, help="hidden tanh units (paper: 1000)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--walking-samples", help=".npz with tau_sagittal_nm, phi_knee_rad, phi_ankle_rad")
    ap.add_argument("--sparse-fraction", type=float, default=0.5,
                    help="fraction of random samples with sparse (walking-like) torque directions")
    ap.add_argument("--eval-samples", action="append", default=[],
                    help="extra held-out .npz (walking-samples format), e.g. recorded planner requests; repeatable")
    ap.add_argument("--epochs", type=int, default=300)
    ap.add_argument("--batch", type=int, default=256)
    ap.add_argument("--lr", type=float, default=3e-3, help="initial Adam learning rate (cosine decay to 1/100)")
    ap.add_argument("--input-map", choices=("homogeneous", "plain"), default="homogeneous")
    ap.add_argument("--model", default="human_3d", help="model parameter file (name or path)")
    ap.add_argument("--test-samples", type=int, default=TEST_SAMPLES)
    a = ap.parse_args(argv)
    for name in ("samples", "hidden", "epochs", "batch", "test_samples"):
        if getattr(a, name) <= 0:
            ap.error(f"--{name.replace('_', '-')} must be a positive integer, got {getattr(a, name)}")
    out = pathlib.Path(a.out)
    if out.suffix != ".npz":
        ap.error(f"--out must end in .npz, got {out}")

    def log(msg):
        print(f"[train_force_network] {msg}", flush=True)

    t0 = time.perf_counter()
    params = load_model(a.model)
    fs = ForceSharing(params, network=None)
    lo, hi = angle_domain(params, widen=True)
    scale = torque_scale(fs, lo, hi)
    rng = np.random.default_rng(a.seed)
    if not 0.0 <= a.sparse_fraction <= 1.0:
        ap.error(f"--sparse-fraction must lie in [0, 1], got {a.sparse_fraction}")
    tau, pk, pa, R = sample_requests(fs, a.samples, rng, lo, hi, sparse_fraction=a.sparse_fraction)
    n_walk = 0
    if a.walking_samples:
        tw, kw, aw, Rw = load_walking_samples(a.walking_samples, fs, lo, hi)
        n_walk = len(tw)
        tau, pk, pa, R = np.vstack([tau, tw]), np.concatenate([pk, kw]), np.concatenate([pa, aw]), np.vstack([R, Rw])
    log(f"{a.samples} random + {n_walk} walking samples; solving eq. 6 exactly")
    F, infeasible = solve_requests(R, tau)
    t_data = time.perf_counter() - t0
    log(f"solved in {t_data:.1f} s ({infeasible} infeasible)")

    homogeneous = a.input_map == "homogeneous"
    X, m = encode_inputs(tau, pk, pa, scale, lo, hi, homogeneous)
    keep = m > 0  # a zero request carries no direction to learn from
    Y = _targets(F, m, fs.f_max_sagittal)
    t1 = time.perf_counter()
    W1, b1, W2, b2, hist = train_adam(X[keep], Y[keep], a.hidden, a.epochs, a.batch, a.lr, a.seed, log)
    t_train = time.perf_counter() - t1
    log(f"trained in {t_train:.1f} s")

    out.parent.mkdir(parents=True, exist_ok=True)
    np.savez_compressed(out, W1=W1, b1=b1, W2=W2, b2=b2, muscles=np.array(fs.sagittal_muscles),
                        tau_scale_nm=scale, angle_lo_rad=lo, angle_hi_rad=hi, input_map=np.array(a.input_map),
                        fingerprint=np.array(sagittal_fingerprint(params)))
    fs.set_network(ForceNetwork.load(out))

    t2 = time.perf_counter()
    evaluation = {}
    for name, (tt, kk, aa, RR, FF) in heldout_sets(fs, params, a.seed, a.test_samples).items():
        evaluation[name] = compare(fs.solve_network_batch(tt, kk, aa), FF, RR, tt, fs.f_max_sagittal)
    for path in a.eval_samples:
        tt, kk, aa, RR = load_walking_samples(path, fs, lo, hi)
        FF, _ = solve_requests(RR, tt)
        evaluation["file:" + pathlib.Path(path).name] = compare(fs.solve_network_batch(tt, kk, aa), FF, RR, tt,
                                                                fs.f_max_sagittal)
    t_eval = time.perf_counter() - t2
    report = {
        "command": "python -m flexgait_supraspinal.train_force_network " + " ".join(argv if argv is not None else sys.argv[1:]),
        "weights": out.name, "model": params.name, "model_fingerprint": sagittal_fingerprint(params),
        "input_map": a.input_map, "hidden": a.hidden, "hidden_activation": "tanh", "output_activation": "relu",
        "inputs": ["u_hip_flex", "u_knee", "u_ankle", "phi_knee (to [-1,1])", "phi_ankle (to [-1,1])"],
        "tau_scale_nm": scale.tolist(), "angle_lo_deg": np.degrees(lo).tolist(), "angle_hi_deg": np.degrees(hi).tolist(),
        "samples_random": a.samples, "sparse_fraction": a.sparse_fraction, "samples_walking": n_walk,
        "infeasible_samples": infeasible,
        "epochs": a.epochs, "batch": a.batch, "lr": a.lr, "optimizer": "Adam, cosine lr decay to lr/100",
        "loss": "MSE of F/F_max" + (" per unit torque magnitude" if homogeneous else ""), "seed": a.seed,
        "final_train_mse": hist[-1], "train_mse_every_10_epochs": hist[::10],
        "wall_time_s": {"samples_and_exact_solve": t_data, "training": t_train, "heldout_evaluation": t_eval},
        "heldout_seed": a.seed + TEST_SEED_OFFSET,
        "heldout": evaluation,
        "machine": {"python": platform.python_version(), "numpy": np.__version__, "cpu": platform.processor() or platform.machine()},
    }
    out.with_suffix(".json").write_text(json.dumps(report, indent=1) + "\n")
    for name, ev in evaluation.items():
        log(f"held-out {name}: force error p99 {ev['force_error_n']['p99']:.1f} N "
            f"({ev['force_error_frac_fmax']['p99']:.4f} F_max), knee torque error p99 "
            f"{ev['torque_error_nm']['knee']['p99']:.2f} N m")
    log(f"wrote {out} ({out.stat().st_size} bytes) and {out.with_suffix('.json').name}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
