"""Ground contact as the original model has it: a penalty force per foot sphere (ROS-free).

The original (Simscape Multibody, Spatial Contact Force between each of the 8 foot spheres and
the ground box) computes each sphere's force from its own penetration and slip alone:

    f_n = s(d / w) * (k d + b d_dot),   f_n >= 0                          (normal, +z)
    f_t = -mu(|v_t|) * f_n * v_t / |v_t|                                   (friction, in the ground plane)

with penetration d [m] (> 0 in contact), the transition width w, stiffness k and damping b, and a
smooth stick-slip friction coefficient mu(v) that peaks at mu_s at the critical velocity v_c and tends
to mu_k above it. MathWorks publishes s and mu only as graphs, but the original's compiled
rapid-accelerator executable (slprj/raccel/ramadan_2021/ramadan_2021, Simscape's sm_core linked in
statically) contains the law; disassembled (sm_core_compiler_computeContactWrenches at 0x1000e5970,
its friction helper at 0x1000e3f10, constants read from the executable's __TEXT,__const), it is

    s(x)  = x^2 (3 - 2 x),  x = min(d / w, 1)                           (C1 smoothstep)
    f_n   = max(0, s (k d - b v_n))           v_n: normal separation velocity (= -d_dot)
    mu(v) = mu_k tanh(2 u) + A [exp(-(u - 1)^2) - exp(-(u + 1)^2)],   u = v / v_s
          = mu_k tanh(2 u) + 2 A exp(-(1 + u^2)) sinh(2 u)
    f_t   = -mu(|v_t|) f_n v_t / (|v_t| + 1e-12)

with the constants (A, v_s) that Simscape solves for (sm_core_compiler_computeSmoothStickSlipConstants)
so that mu has its maximum, mu(v_c) = mu_s, at v_c: mu'(v_c) = 0. For mu_s = 0.9, mu_k = 0.8,
v_c = 0.01 m/s the compiled model passes A = 0.1185159684804053, v_s = 8.163427856437172e-3 m/s
(ramadan_2021_5be9147a_1_deriv.c, the arguments of sm_core_compiler_computeContactWrenches);
:func:`stick_slip_constants` reproduces them to 4e-11 (relative). Simscape applies the force at the midpoint
of the penetration; here it acts at the sphere's lowest point (d/2 lower, < 3 mm).

Integration. The damping b (1766 N s/m) and the friction's slope near stick ((2 mu_k + 4 A / e) f_n / v_s = 217 f_n s/m, up
to ~1e5 N s/m per loaded sphere) are far too stiff for an explicit step at any tick this model can
afford. The plant therefore applies each sphere's force through three MuJoCo actuators (world x,
y, z at the sphere's contact point, a site transmission with a world reference site), whose affine
bias MuJoCo's ``implicitfast`` integrator differentiates in velocity and integrates implicitly.
Each tick the biases are re-aimed from the state after ``mj_step1``:

    z actuator:   bias = [0, -s k, -s b]      force = -s k z - s b v_z = s (k d + b d_dot), d = -z
    x, y actuators: bias = [0, 0, -c]         force = -c v,   c = mu(|v_t|) f_n / |v_t|  (secant)

so the force MuJoCo applies at the start of a step is the law exactly; over the step the normal
damping acts at the step's end velocity (implicit Euler in velocity, explicit in position), and the
friction is implicit in the slip velocity with the secant slope (unconditionally dissipative: an
implicit step cannot reverse the slip). A spring implicit at the step's midpoint was tried and
matched the explicit reference worse (docs/FIDELITY.md). A sphere out of contact, or one
whose law gives f_n <= 0 (lifting off faster than the spring pushes), gets zero bias.
"""
from __future__ import annotations

import math

import numpy as np

from flexgait_common.compiled import kernel

# slots of the contact parameter vector CP (A and V_S: the stick-slip constants derived from the rest)
CP_K, CP_B, CP_W, CP_MU_S, CP_MU_K, CP_V_C, CP_A, CP_V_S = range(8)
CP_SIZE = 8


def stick_slip_constants(mu_s: float, mu_k: float, v_c: float) -> tuple[float, float]:
    """(A, v_s) of the smooth stick-slip mu(v) (module docstring) such that mu(v_c) = mu_s is its
    maximum, mu'(v_c) = 0: the conditions Simscape imposes (for 0.9, 0.8, 0.01 the compiled model
    has A = 0.1185159684804053, v_s = 8.163427856437172e-3). Solved for u_c = v_c / v_s by bisection
    on mu'(v_c) with A eliminated by mu(v_c) = mu_s."""
    if not 0.0 < mu_k < mu_s:
        raise ValueError(f"stick-slip constants need 0 < mu_k < mu_s; got {mu_k}, {mu_s}")

    def amp(u):                   # A from mu(v_c) = mu_s at u = v_c / v_s
        return (mu_s - mu_k * math.tanh(2.0 * u)) / (2.0 * math.exp(-(1.0 + u * u)) * math.sinh(2.0 * u))

    def slope(u):                 # v_s * d mu / dv at u, with A = amp(u)
        a = amp(u)
        e = math.exp(-(1.0 + u * u))
        return (2.0 * mu_k / math.cosh(2.0 * u) ** 2
                + 2.0 * a * e * (2.0 * math.cosh(2.0 * u) - 2.0 * u * math.sinh(2.0 * u)))

    lo, hi = 1e-3, 10.0           # slope > 0 at small u, < 0 at large u
    if not (slope(lo) > 0.0 > slope(hi)):
        raise ValueError(f"stick-slip constants: no maximum at v_c for mu_s={mu_s}, mu_k={mu_k}")
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if slope(mid) > 0.0:
            lo = mid
        else:
            hi = mid
    u = 0.5 * (lo + hi)
    return amp(u), v_c / u


def contact_parameters(section: dict) -> np.ndarray:
    """The parameter vector CP of :func:`contact_forces` from the model file's ``contact`` section."""
    cp = np.zeros(CP_SIZE)
    cp[CP_K] = float(section["normal_stiffness_n_m"])
    cp[CP_B] = float(section["normal_damping_n_s_m"])
    cp[CP_W] = float(section["transition_width_m"])
    cp[CP_MU_S] = float(section["static_friction"])
    cp[CP_MU_K] = float(section["kinetic_friction"])
    cp[CP_V_C] = float(section["critical_velocity_m_s"])
    if not (cp[:CP_A] > 0).all() or cp[CP_MU_K] >= cp[CP_MU_S]:
        raise ValueError(f"contact: stiffness, damping, transition width, friction coefficients and critical "
                         f"velocity must be positive, with kinetic < static friction; got {cp[:CP_A].tolist()}")
    cp[CP_A], cp[CP_V_S] = stick_slip_constants(cp[CP_MU_S], cp[CP_MU_K], cp[CP_V_C])
    return cp


@kernel(inline="always")
def transition(x):
    """s(x) = x^2 (3 - 2x) on [0, 1], 0 below, 1 above: the normal force's transition factor."""
    if x <= 0.0:
        return 0.0
    if x >= 1.0:
        return 1.0
    return x * x * (3.0 - 2.0 * x)


@kernel(inline="always")
def friction_coefficient(v, mu_k, a, v_s):
    """Smooth stick-slip mu(v) for a slip speed v >= 0 (see the module docstring)."""
    u = v / v_s                   # the difference form: exp(-(1+u^2)) sinh(2u) overflows to 0 * inf at u > 355
    return mu_k * math.tanh(2.0 * u) + a * (math.exp(-(u - 1.0) * (u - 1.0)) - math.exp(-(u + 1.0) * (u + 1.0)))


@kernel(inline="always")
def friction_secant(v, f_n, mu_k, a, v_s):
    """c = mu(v) f_n / v [N s/m], continuous at v = 0 ((2 mu_k + 4 A / e) f_n / v_s): friction = -c v_t.
    (Simscape divides by |v_t| + 1e-12; the difference is below 1e-12 relative for v > 1 um/s.)"""
    u = v / v_s
    if u < 1e-4:                  # tanh(2u)/u and sinh(2u)/u by their series (error ~u^4)
        u2 = u * u
        g = mu_k * (2.0 - 8.0 / 3.0 * u2) + 2.0 * a * math.exp(-(1.0 + u2)) * (2.0 + 4.0 / 3.0 * u2)
        return f_n * g / v_s
    return f_n * friction_coefficient(v, mu_k, a, v_s) / v


@kernel(inline="always")
def sphere_law(z, vx, vy, vz, cp, out):
    """One sphere's law at height ``z`` of its contact point (penetration d = -z) and velocity v:
    writes the force (fx, fy, fz) to out[0:3] and the bias coefficients (s k, s b, c) to out[3:6]."""
    for i in range(6):
        out[i] = 0.0
    d = -z
    if d <= 0.0:
        return
    s = transition(d / cp[CP_W])
    f_n = s * (cp[CP_K] * d - cp[CP_B] * vz)
    if f_n <= 0.0:
        return
    vt = math.sqrt(vx * vx + vy * vy)
    c = friction_secant(vt, f_n, cp[CP_MU_K], cp[CP_A], cp[CP_V_S])
    out[0] = -c * vx
    out[1] = -c * vy
    out[2] = f_n
    out[3] = s * cp[CP_K]
    out[4] = s * cp[CP_B]
    out[5] = c


@kernel
def contact_forces(sd, CA, cp, biasprm, act0, force, work):
    """Re-aim the contact actuators from the sensed state (after mj_step1) and store the forces.

    ``CA``: sensordata addresses, the 8 contact points' positions then their velocities (world);
    ``biasprm``: mjModel.actuator_biasprm; the actuators of sphere i are rows act0 + 3 i + (x, y, z);
    ``force``: (8, 3) the law's force on each sphere [N] (world); ``work``: 6 scratch floats.
    """
    n = force.shape[0]
    for i in range(n):
        p = CA[i]
        v = CA[n + i]
        sphere_law(sd[p + 2], sd[v], sd[v + 1], sd[v + 2], cp, work)
        for k in range(3):
            force[i, k] = work[k]
        r = act0 + 3 * i
        biasprm[r, 0] = 0.0
        biasprm[r, 1] = 0.0
        biasprm[r, 2] = -work[5]
        biasprm[r + 1, 0] = 0.0
        biasprm[r + 1, 1] = 0.0
        biasprm[r + 1, 2] = -work[5]
        biasprm[r + 2, 0] = 0.0
        biasprm[r + 2, 1] = -work[3]
        biasprm[r + 2, 2] = -work[4]


def sphere_force(z_m: float, velocity_m_s, cp: np.ndarray) -> np.ndarray:
    """The law of one sphere in plain Python (the reference the tests integrate explicitly):
    force (fx, fy, fz) [N] at contact-point height ``z_m`` and velocity ``velocity_m_s``."""
    out = np.zeros(6)
    vx, vy, vz = (float(v) for v in velocity_m_s)
    sphere_law(float(z_m), vx, vy, vz, cp, out)
    return out[:3].copy()
