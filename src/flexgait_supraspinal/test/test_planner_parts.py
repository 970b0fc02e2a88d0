"""Planner building blocks: minimal-jerk plans, internal models, propulsion, state machine."""
import math

import mujoco
import numpy as np
import pytest

from flexgait_sim.params import load_model
from flexgait_supraspinal import minjerk as MJ
from flexgait_supraspinal.fsm import S0, S1, S2, S3, GaitStateMachine
from flexgait_supraspinal.internal_model import StanceChain, SwingModel
from flexgait_supraspinal.planner import _propulsion_torques


@pytest.fixture(scope="module")
def params():
    return load_model()


# ----------------------------------------------------------------------------- minimal jerk
def _poly(c, t, d=0):
    """Value (d = 0), velocity (1), acceleration (2) of sum c_i t^i, evaluated independently."""
    return sum(c[i] * math.factorial(i) / math.factorial(i - d) * t ** (i - d) for i in range(d, 6))


@pytest.mark.parametrize("x0,v0,a0,xT,T", [(0.3, 1.2, -4.0, 1.1, 0.35), (2.2, 0.0, 0.0, 3.0, 0.35),
                                           (-0.5, -3.0, 20.0, 0.2, 0.05), (1.0, 0.5, 0.0, 1.0, 0.6)])
def test_minjerk_boundary_conditions(x0, v0, a0, xT, T):
    # the quintic must start at the sensed state and end at rest at the goal
    c = np.zeros(6)
    MJ.quintic_coefficients(x0, v0, a0, xT, T, c)
    assert _poly(c, 0.0) == pytest.approx(x0, abs=1e-12)
    assert _poly(c, 0.0, 1) == pytest.approx(v0, abs=1e-12)
    assert _poly(c, 0.0, 2) == pytest.approx(a0, abs=1e-12)
    assert _poly(c, T) == pytest.approx(xT, abs=1e-9)
    assert _poly(c, T, 1) == pytest.approx(0.0, abs=1e-8)
    assert _poly(c, T, 2) == pytest.approx(0.0, abs=1e-6)
    # closed-form initial jerk (MODEL_REFERENCE 5.3): 6 a3 = (60 dx - 36 v0 T - 9 a0 T^2) / T^3
    jerk0 = (60 * (xT - x0) - 36 * v0 * T - 9 * a0 * T * T) / T ** 3
    assert MJ.plan_jerk(c, 0.0) == pytest.approx(jerk0, rel=1e-12)


def test_minjerk_is_the_minimum_jerk_quintic():
    """Among quintics with the same boundary conditions the plan minimizes the integrated squared
    jerk; perturbing it by any polynomial vanishing with its first two derivatives at both ends
    (t^3 (T - t)^3 keeps all six conditions) must increase the integral."""
    T = 0.4
    c = np.zeros(6)
    MJ.quintic_coefficients(0.1, 0.5, 1.0, 1.3, T, c)
    t = np.linspace(0.0, T, 4001)

    def cost(extra):
        j = 6 * c[3] + 24 * c[4] * t + 60 * c[5] * t * t + extra
        return np.trapezoid(j * j, t)

    # third derivative of eps t^3 (T - t)^3 = eps (6 T^3 - 72 T^2 t + 180 T t^2 - 120 t^3)
    bump = 6 * T ** 3 - 72 * T ** 2 * t + 180 * T * t ** 2 - 120 * t ** 3
    base = cost(0.0)
    for eps in (-50.0, -1.0, 1.0, 50.0):
        assert cost(eps * bump) > base


def test_original_form_tracks_to_the_goal_on_a_double_integrator():
    """A perfectly tracking joint (x'' = commanded acceleration) under the original form: the plan
    is recomputed every tick while T >= 30 ms and the last 30 ms follow the frozen plan, so the
    phase ends at the goal at rest up to the 1 ms (first-order) discretization: position within
    1 mrad, velocity within 0.01 rad/s, acceleration within 5 % of the plan's peak, which for a
    minimal-jerk move is 10/sqrt(3) dx/T^2 = 5.77 * 0.8/0.35^2 = 38 rad/s^2."""
    dt, T, xT = 1e-3, 0.35, 3.0
    x, v, a = 2.2, 0.0, 0.0
    coef, acc = np.zeros(6), np.zeros(1)
    n = int(round(T / dt))
    for k in range(n):
        T_rem = T - k * dt
        a = MJ.minjerk_step(x, v, a, xT, T_rem, coef, acc, dt, 0.03, False)
        v += a * dt
        x += v * dt
    assert x == pytest.approx(xT, abs=1e-3)
    assert v == pytest.approx(0.0, abs=0.01)
    peak = 10 / math.sqrt(3) * (xT - 2.2) / T ** 2
    assert abs(acc[0]) < 0.05 * peak


# ----------------------------------------------------------------------------- internal models
def test_stance_chain_jacobian_matches_finite_differences(params):
    chain = StanceChain(params, "l")
    phi = np.array([math.radians(168), 0.04, math.radians(172), math.radians(96)])
    chain.configure(0.05, phi)
    J = chain.jacp.copy()
    com0 = chain.trunk_com().copy()
    h = 1e-6
    for dof in range(chain.model.nv):
        d = chain.data
        q = d.qpos.copy()
        d.qpos[dof] += h
        mujoco.mj_kinematics(chain.model, d)
        plus = chain.data.site_xpos[chain.com_site].copy()
        d.qpos[:] = q
        d.qpos[dof] -= h
        mujoco.mj_kinematics(chain.model, d)
        minus = chain.data.site_xpos[chain.com_site].copy()
        d.qpos[:] = q
        assert J[:, dof] == pytest.approx((plus - minus) / (2 * h), abs=1e-7)
    mujoco.mj_kinematics(chain.model, chain.data)
    assert chain.trunk_com() == pytest.approx(com0)


def test_stance_chain_matches_the_plant_geometry(params):
    """With no hip abduction (the chain keeps the foot level sideways, like the original) the
    chain rooted at the ball puts the trunk reference point exactly where the plant's forward
    kinematics do, and its trunk COM where the model file's stance-chain trunk puts it (the
    original's model_left_ball: at the reference point, not at the body's COM 5 cm below)."""
    from flexgait_sim.plant import Plant

    plant = Plant(params)
    phi = {"hip_flex_l": math.radians(165), "hip_abd_l": 0.0, "knee_l": math.radians(170),
           "ankle_l": math.radians(95), "hip_flex_r": math.radians(190), "hip_abd_r": 0.0,
           "knee_r": math.radians(160), "ankle_r": math.radians(85)}
    for leg in "lr":
        plant.reset(joint_angles=phi, trunk_rpy=[0.0, 0.1, 0.0], trunk_position=[0, 0, 1.5], trunk_velocity=[0, 0, 0])
        d = plant.data
        foot = d.xmat[plant.foot_bodies["lr".index(leg)]].reshape(3, 3)
        pitch = math.atan2(-foot[2, 0], foot[0, 0])
        chain = StanceChain(params, leg)
        chain.configure(pitch, np.array([phi[f"{j}_{leg}"] for j in ("hip_flex", "hip_abd", "knee", "ankle")]))
        ref = plant.body_point("trunk_ref") - plant.body_point(f"ball_{leg}")
        assert chain.data.site_xpos[chain.ref_site] == pytest.approx(ref, abs=1e-9)
        com_in_trunk = np.array(params.section("segments")["trunk"]["com_m"], dtype=float)
        R = d.xmat[plant.trunk_body].reshape(3, 3)
        assert chain.trunk_com() == pytest.approx(ref + R @ com_in_trunk, abs=1e-9)


@pytest.mark.parametrize("leg", ["l", "r"])
def test_propulsion_meets_both_constraints_and_the_commanded_acceleration(params, leg):
    """Eq. 3: the acceleration solves J_vx qdd = a_x and J_wy qdd = 0 (no trunk pitch) and makes
    the ball and hip-abduction torques of tau = M qdd vanish (the two constraint rows)."""
    chain = StanceChain(params, leg)
    chain.configure(0.02, np.array([math.radians(160), -0.03, math.radians(168), math.radians(100)]))
    a_x = 0.44
    tau_leg, qdd, tau = chain.propulsion(a_x)
    assert tau[0] == pytest.approx(0.0, abs=1e-9)                       # ball of foot: unactuated
    assert tau[chain.DOFS.index("hip_abd")] == pytest.approx(0.0, abs=1e-9)
    assert chain.jacp[0] @ qdd == pytest.approx(a_x, rel=1e-9)          # linearized forward acceleration
    assert chain.jacr[1] @ qdd == pytest.approx(0.0, abs=1e-9)
    # the compiled kernel the planner uses gives the same torques
    out = np.zeros(4)
    ball = _propulsion_torques(chain.jacp, chain.jacr, chain.M, a_x, chain.leg_dof, chain.sign, out)
    assert out == pytest.approx(tau_leg, rel=1e-9, abs=1e-9)
    assert ball == pytest.approx(0.0, abs=1e-9)


@pytest.mark.parametrize("leg", ["l", "r"])
def test_swing_inverse_dynamics_reproduces_the_desired_accelerations(params, leg):
    """Applying the inverse-dynamics forces (all rows: the leg torques plus the support the trunk
    needs to stay at rest, the original's assumption) in a forward step of the same model gives
    back the desired leg accelerations and zero trunk acceleration."""
    sm = SwingModel(params, leg)
    pos, quat = np.array([0.1, 0.0, 1.3]), np.array([math.cos(0.08), 0.0, math.sin(0.08), 0.0])
    phi = np.array([math.radians(185), 0.05, math.radians(130), math.radians(80)])
    phidot = np.array([-2.0, 0.3, 4.0, 1.0])
    qdd = np.array([15.0, -3.0, -40.0, 8.0])
    tau = sm.inverse_dynamics(pos, quat, phi, phidot, qdd)
    assert np.all(np.isfinite(tau))
    d = sm.data
    d.qfrc_applied[:] = sm.full_inverse()
    mujoco.mj_forward(sm.model, d)
    assert d.qacc[sm.dadr] * sm.sign == pytest.approx(qdd, abs=1e-8)
    assert d.qacc[:6] == pytest.approx(np.zeros(6), abs=1e-8)


# ----------------------------------------------------------------------------- state machine
def test_state_machine_follows_a_scripted_contact_sequence():
    """T_sw = 0.5 s: early swing lasts 0.6 T_sw = 0.3 s, late swing ends at the swing foot's
    contact, at the very tick the contact appears (1 ms ticks)."""
    fsm = GaitStateMachine()
    fsm.reset(0.0)
    T = 0.5
    # (time of right contact onset, time of left contact onset) scripted below
    log = []
    for k in range(1, 1201):
        t = k * 1e-3
        right = t >= 0.45 and t < 0.62      # right foot lands at 0.45 s and lifts at 0.62 s
        left = t < 0.48 or t >= 0.90        # left foot stands until 0.48 s, lands again at 0.90 s
        if fsm.update(t, left, right, T):
            log.append((round(t, 3), fsm.state))
    # S0 again at 0.9 s (the right leg swings), late swing 0.3 s later
    assert log == [(0.3, S1), (0.45, S2), (0.75, S3), (0.9, S0), (1.2, S1)]
    # level-triggered: a swing foot already down when late swing starts ends it at once
    fsm.reset(0.0)
    fsm.update(0.3, True, True, T)
    assert fsm.state == S1
    fsm.update(0.301, True, True, T)
    assert fsm.state == S2


# ----------------------------------------------------------------------------- fused heavy tick
def _planner_commands(fused: bool, method: str = "network", seconds: float = 1.5):
    """Descending commands of a planner fed by a walking in-process run's afferent stream."""
    from flexgait_bringup.inprocess import InProcessRunner
    from flexgait_bringup.parameter_set import ParameterSet
    from flexgait_supraspinal.planner import Supraspinal
    ps = ParameterSet.load("self_selected")
    runner = InProcessRunner(ps)
    samples = []
    runner.run(seconds, on_tick=lambda r, s: samples.append(s.copy()))
    planner = Supraspinal(runner.model, ps.planner.with_constants(force_sharing=method), ps.control,
                          runner.pathways, spinal=ps.spinal, fused=fused)
    s0 = runner.plant.reset(initial_speed=ps.control.initial_speed_m_s).copy()
    out = [planner.reset(s0)]
    for k, s in enumerate(samples):
        out.append(planner.step(k).copy())
        planner.push_afferent(k, s)
    return np.array(out)


def test_the_fused_heavy_tick_equals_the_separate_calls():
    """The one-call heavy tick (MuJoCo called from inside the kernel) runs the same kernels on the
    same inputs in the same order as the separate calls through the Python bindings, so every
    command of a 1.5 s walk (through swing, stance and both legs' switches) is bit-identical."""
    fused = _planner_commands(True)
    separate = _planner_commands(False)
    assert np.isfinite(fused).all()
    assert np.array_equal(fused, separate)


def test_the_exact_force_sharing_planner_stays_near_the_network():
    """With the exact QP the planner takes the separate-call path; on the same afferent stream its
    commands stay finite and its thresholds near the network's. The network's mean force error on
    planner requests is about 0.01 F_max (docs/FORCE_SHARING.md), so S = F/(F_max f_l f_v) moves
    by about 0.01 where f_l f_v ~ 1 and lambda = l_ce - S/K_l (K_l = 5 /m) by about 2 mm; where
    f_l f_v is small the difference grows, so the median is checked (< 5 mm), and that the two
    methods do differ (the exact path really ran)."""
    exact = _planner_commands(True, method="exact", seconds=0.5)
    net = _planner_commands(True, method="network", seconds=0.5)
    assert np.isfinite(exact).all()
    n = 22
    assert np.median(np.abs(exact[:, :n] - net[:, :n])) < 5e-3
    assert np.any(exact[:, :n] != net[:, :n])
