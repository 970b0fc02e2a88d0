"""flexgait's body and swing inverse model against the original model's own generated code
(tools/original_model, built from the authors' public repository). Skipped where it is not
built: CI has no copy of the authors' repository.

What each test expects, and why:
- the body: in the air, the joint-space response to joint torques (the inverse of the
  generalized inertia seen by the joints, trunk free) agrees within 4 % of its largest entry.
  The known differences are the trunk's roll inertia (the original's 4 kg m2 with pitch 2.5 and
  yaw 1 is no rigid body; MuJoCo gets 3.5) and the original foot's 4 g and 0.2 mm more; both move
  the entries by 1-3 %.
- the swing inverse dynamics: given the inputs the original's swing block used, flexgait's
  SwingModel returns its torques to 1e-3 N m (the same rigid-body equations, solved twice).
- the swing plan: fed the original's sensed swing state, target and remaining time, flexgait's
  minjerk_step (with the acceleration each step realized, as flexgait's planner gets it)
  integrates the original's desired hip and knee accelerations to 0.1 rad/s2 over the first
  30 ms of a swing, the heel strike of the other leg included (its joint-velocity jumps enter the
  plan through the -9 a0 / T term: a sampled acceleration would miss them).
- the muscles: at the original's state (activations, fibre lengths, joint angles) flexgait's
  muscle model gives its MTU lengths, CE velocities and forces to 1e-6 relative (the same Hill
  model; the CE velocity is solved iteratively here, by closed form there).
"""
from __future__ import annotations

import ctypes
import math
import pathlib
import sys

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]
BUILD = ROOT / ".original_model"
pytestmark = pytest.mark.skipif(not (BUILD / "original_model.so").exists(),
                                reason="the original model is not built (tools/original_model/build.sh)")

sys.path.insert(0, str(ROOT / "tools" / "original_model"))

# the original's Simscape inputs: joint torques in its joint readings, then the push force
INPUT_OF_CHANNEL = {0: 1, 1: 2, 2: 3, 3: 0, 4: 5, 5: 6, 6: 7, 7: 4}


def _original():
    from original import OriginalModel
    return OriginalModel(BUILD)


def _simscape_accelerations(om, s29, u9):
    fn = om.lib.ramadan_2021_5be9147a_1_compDerivs
    fn.restype = ctypes.c_void_p
    P = ctypes.POINTER(ctypes.c_double)
    d = np.zeros(29)
    z = np.zeros(64)
    err = np.zeros(4)
    modes = (ctypes.c_int * 64)()
    en = (ctypes.c_int * 64)(*([1] * 64))

    class Rdv(ctypes.Structure):
        _fields_ = [("d", P), ("i", ctypes.POINTER(ctypes.c_int))]
    rdv = Rdv((ctypes.c_double * 8)(), (ctypes.c_int * 8)())
    s = np.ascontiguousarray(s29, float)
    u = np.ascontiguousarray(u9, float)
    r = fn(ctypes.byref(rdv), en, s.ctypes.data_as(P), modes, u.ctypes.data_as(P), z.ctypes.data_as(P),
           z.ctypes.data_as(P), z.ctypes.data_as(P), d.ctypes.data_as(P), err.ctypes.data_as(P), None)
    assert not r, ctypes.string_at(r)
    return d


@pytest.mark.parametrize("posture", [
    [math.pi - 0.4, 0.05, math.pi - 0.3, math.pi / 2 + 0.1, math.pi + 0.2, -0.03, math.pi - 0.1, math.pi / 2 - 0.1],
    [math.pi, 0.0, math.pi - 0.05, math.pi / 2, math.pi, 0.0, math.pi - 0.05, math.pi / 2],
    [math.pi - 0.9, 0.1, math.pi - 1.2, math.pi / 2 - 0.2, math.pi + 0.3, 0.08, math.pi - 0.2, math.pi / 2 + 0.3],
])
def test_the_body_answers_joint_torques_as_the_originals_does(posture):
    import mujoco

    from flexgait_sim.angles import AngleMap
    from flexgait_sim.mjcf import build_model
    from flexgait_sim.params import load_model
    from original import JOINT_Q, JOINT_SIGN, JOINT_V, R_SM as R     # R: MuJoCo world -> Simscape world

    om = _original()
    p = load_model("human_3d")
    m = build_model(p)
    m.actuator_gainprm[:] = 0.0      # contact actuators off: the body is in the air
    m.actuator_biasprm[:] = 0.0
    d = mujoco.MjData(m)
    am = AngleMap(p)
    phi = np.array(posture)
    d.qpos[:3] = [0.0, 0.0, 3.0]
    d.qpos[3:7] = [1.0, 0.0, 0.0, 0.0]
    d.qpos[7:] = am.q_from_phi(phi)
    d.qvel[:] = 0.0
    d.qfrc_applied[:] = 0.0
    mujoco.mj_forward(m, d)

    def response(qacc):
        """Joint accelerations (internal angles), trunk angular (trunk frame) and linear (world)
        accelerations, in MuJoCo's axes."""
        return np.r_[am.phidot_from_qdot(qacc[6:]), qacc[3:6], qacc[0:3]]
    free_fall = response(d.qacc.copy())                       # zero torques: gravity's share
    ours, theirs = np.zeros((14, 8)), np.zeros((14, 8))
    s = np.zeros(29)
    s[1] = 3.0                       # 3 m up (Simscape's y is up)
    s[3] = 1.0
    s[JOINT_Q] = JOINT_SIGN * phi

    def their_response(u):
        dx = _simscape_accelerations(om, s, u)
        return np.r_[JOINT_SIGN * dx[JOINT_V], R.T @ dx[10:13], R.T @ dx[7:10]]
    their_free_fall = their_response(np.zeros(9))
    for k in range(8):
        tau = np.zeros(8)
        tau[k] = 1.0
        d.qfrc_applied[6:] = am.qfrc_from_tau(tau)
        mujoco.mj_forward(m, d)
        ours[:, k] = response(d.qacc) - free_fall
        u = np.zeros(9)
        u[INPUT_OF_CHANNEL[k]] = JOINT_SIGN[k]
        theirs[:, k] = their_response(u) - their_free_fall
    # each joint's and the trunk's response to every joint torque, row by row against the row's
    # largest entry: the trunk rows are the ones a 5 cm error in the trunk's mass centre moves
    # by 12 % (its pitch answer to a hip torque) while the joint rows hardly notice it
    scale = np.max(np.abs(theirs), axis=1, keepdims=True)
    assert np.all(np.abs(ours - theirs) <= 0.02 * scale), np.round((ours - theirs) / scale, 3)
    big = np.abs(theirs) > 0.05 * scale
    assert np.all(np.sign(ours[big]) == np.sign(theirs[big]))


def test_the_swing_inverse_model_gives_the_originals_torques():
    import mujoco

    from flexgait_bringup.inprocess import InProcessRunner
    from flexgait_bringup.parameter_set import ParameterSet
    from flexgait_sim.params import load_model
    from flexgait_supraspinal.internal_model import SwingModel
    from original import R_SM, simscape_state

    om = _original()
    om.start(simscape_state(InProcessRunner(ParameterSet.reference()).plant))
    for _ in range(1000):            # 10 ms: the right leg swings
        assert om.step(1e-5) == 0
    # the swing block's inputs and output (names of the generated code): trunk position and XYZ
    # Euler angles with the leg's internal angles, leg rates, desired accelerations, torques
    cfg = om.signal("io142lp5co")
    rates = om.signal("gdfc501uu5")[6:]
    acc = om.signal("j3sj4fieabusag")[6:]
    tau_orig = om.signal("be0fejfatp")
    assert np.max(np.abs(tau_orig)) > 1.0        # a real load, not a resting leg

    def rot(axis, a):
        c, s = math.cos(a), math.sin(a)
        return {"x": np.array([[1, 0, 0], [0, c, -s], [0, s, c]]), "y": np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]]),
                "z": np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])}[axis]
    r_sim = rot("x", cfg[3]) @ rot("y", cfg[4]) @ rot("z", cfg[5])
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, (R_SM.T @ r_sim @ R_SM).flatten())
    sw = SwingModel(load_model("human_3d"), "r")
    tau = sw.inverse_dynamics(R_SM.T @ cfg[:3], quat, cfg[6:10], rates, acc)
    assert np.allclose(tau, tau_orig, atol=1e-3), (tau, tau_orig)


def test_the_muscles_give_the_originals_forces_and_velocities_at_its_state():
    from flexgait_bringup.inprocess import InProcessRunner
    from flexgait_bringup.parameter_set import ParameterSet
    from flexgait_sim import muscles as mm
    from flexgait_sim.params import load_model
    from original import internal_angles, simscape_state

    om = _original()
    om.start(simscape_state(InProcessRunner(ParameterSet.reference()).plant))
    for _ in range(10000):           # 0.1 s: left stance loaded, right swing, every muscle moving
        assert om.step(1e-5) == 0
    om.refresh()
    ms = mm.MuscleSet(load_model("human_3d"))
    phi = internal_angles(om.simscape())
    # names of the generated code: activations and fibre lengths (states), MTU lengths, CE
    # velocities and forces (block outputs), left leg then right
    A = np.r_[om.signal("kechf2ivsi"), om.signal("lrzue3yrkc")]
    l_ce = np.r_[om.signal("pkuadbdmxx"), om.signal("lx5byknqr0")]
    l_mtu_o = np.r_[om.signal("hhjy25otyh"), om.signal("ez50uajfji")]
    v_o = np.r_[om.signal("hqoggwlx1e"), om.signal("ea1xbghrhv")]
    F_o = np.r_[om.signal("bjlebwfipj"), om.signal("ntcfqy0cgv")]
    n = ms.n
    l_mtu, r, v, F, fl, fv = np.zeros(n), np.zeros((n, 2)), np.zeros(n), np.zeros(n), np.zeros(n), np.zeros(n)
    mm.mtu_geometry(phi, ms.MP, ms.PJ, ms.PM, ms.PP, l_mtu, r)
    mm.muscle_state_outputs(A, l_ce, l_mtu, ms.MP, ms.C, v, F, fl, fv)
    assert np.max(F_o) > 300.0 and np.max(np.abs(v_o)) > 0.05    # loaded, moving muscles
    assert np.allclose(l_mtu, l_mtu_o, rtol=1e-9, atol=1e-12)
    assert np.allclose(v, v_o, rtol=1e-6, atol=1e-9)
    assert np.allclose(F, F_o, rtol=1e-6, atol=1e-6)


def test_the_minimal_jerk_plan_integrates_the_originals_swing_accelerations():
    from flexgait_bringup.inprocess import InProcessRunner
    from flexgait_bringup.parameter_set import ParameterSet
    from flexgait_supraspinal.minjerk import minjerk_step
    from original import JOINT_SIGN, JOINT_V, internal_angles, simscape_state

    om = _original()
    om.start(simscape_state(InProcessRunner(ParameterSet.reference()).plant))
    dt = 1e-5
    while om.time < 0.499:           # the left leg's swing starts at 0.504 s (the right heel strike)
        assert om.step(dt) == 0
    rows = []
    while om.time < 0.535:
        assert om.step(dt) == 0
        om.refresh()
        s = om.simscape()
        # names of the generated code: the planner's targets (x, v, a per DoF: hip, knee, ankle,
        # roll), the hip and knee plans' remaining time, the desired accelerations (hip, roll, knee, ankle)
        rows.append(np.r_[internal_angles(s)[:4], JOINT_SIGN[:4] * s[JOINT_V][:4], om.signal("mdpmtnya1s5j")[[0, 3]],
                          om.signal("ducknsvq0q"), om.signal("j3sj4fieabusag0")[6:10]])
    r = np.array(rows)
    i0 = int(np.argmax(r[:, 10] > 0.3))          # the first sample of early swing
    assert 0 < i0 < len(r) - 3000
    for dof, (q_col, target_col, out_col) in {"hip": (0, 8, 11), "knee": (2, 9, 13)}.items():
        coef, integ = np.zeros(6), np.zeros(1)
        err = 0.0
        for i in range(i0, i0 + 3000):
            realized = (r[i + 1, 4 + q_col] - r[i, 4 + q_col]) / dt
            a = minjerk_step(r[i, q_col], r[i, 4 + q_col], realized, r[i, target_col], r[i, 10], coef, integ, dt, 0.03, False)
            err = max(err, abs(a - r[i + 1, out_col]))
        assert err < 0.1, (dof, err)
        assert np.max(np.abs(r[i0:i0 + 3000, out_col])) > 20.0      # a real plan, not a resting leg
