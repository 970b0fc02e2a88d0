"""The planner's internal models of the body: auxiliary MuJoCo models built from the plant's
parameter file (MODEL_REFERENCE 5.4 and 5.5). No hand-derived dynamics: Jacobians, mass
matrices and inverse dynamics all come from MuJoCo.

* :class:`SwingModel` -- the floating trunk plus one leg (the original's 10-DoF
  ``model_swing_left/right``): forward kinematics of the leg's body points and the swing-leg
  inverse dynamics tau = M [0; q_ddot] + C + G with the trunk velocity set to zero.
* :class:`StanceChain` -- the stance leg as a chain rooted at the ball of the foot (the
  original's ``model_left/right_ball``): ball hinge (foot pitch), ankle, knee, hip roll, hip
  pitch, trunk; its trunk-COM Jacobian and joint-space mass matrix serve propulsion (eqs. 1-3, 5).

Joint values are MuJoCo hinge angles of the plant (``flexgait_sim.angles``): the reversed joints
of the stance chain are oriented so that each hinge coordinate equals the plant's, hence the
generalized force of a joint is the same physical joint torque in both models, and
``flexgait_sim.angles.AngleMap`` converts both to internal (Geyer) angles and torques.
"""
from __future__ import annotations

import mujoco
import numpy as np

from flexgait_sim import mjcf
from flexgait_sim.angles import AngleMap
from flexgait_sim.mujoco_native import no_stage_timers
from flexgait_sim.params import ModelParams

LEG_JOINTS = ("hip_flex", "hip_abd", "knee", "ankle")   # internal-angle order of one leg


def _v(x) -> str:
    return " ".join(f"{float(a):.10g}" for a in x)


def _options(p: ModelParams) -> str:
    g = p.section("world")["gravity_m_s2"]
    return f'<option timestep="0.001" gravity="0 0 {-g:.10g}" integrator="Euler"/>'


def _leg_model(xml: str, p: ModelParams, li: int):
    """The model and data of ``xml``, and the plant's hinge sign and offset (AngleMap) of leg
    ``li``'s joints in LEG_JOINTS order: what both internal models need to turn internal angles
    into their hinge coordinates."""
    model = mujoco.MjModel.from_xml_string(xml)
    data = mujoco.MjData(model)
    no_stage_timers()
    am = AngleMap(p)
    sl = slice(4 * li, 4 * li + 4)
    return model, data, am.sign[sl].copy(), am.offset[sl].copy()


class SwingModel:
    """Floating trunk + one leg, from the plant's own MJCF pieces."""

    def __init__(self, p: ModelParams, leg: str):
        self.leg = leg
        self.li = p.legs.index(leg)
        xml = f"""<mujoco model="swing_{leg}">
  <compiler angle="radian"/>
  {_options(p)}
  <default><geom contype="0" conaffinity="0" density="0"/>
    <default class="visual"><geom group="2"/></default><default class="contact"><geom group="1"/></default>
  </default>
  <worldbody>
    <body name="trunk" pos="0 0 1">
      <freejoint name="trunk"/>
      {mjcf.trunk_inertial_xml(p)}
      <site name="trunk_ref" pos="0 0 0"/>
      {mjcf.leg_bodies_xml(p, leg, with_contacts=False)}
    </body>
  </worldbody>
</mujoco>"""
        self.model, self.data, self.sign, self.offset = _leg_model(xml, p, self.li)
        m = self.model
        self.qadr = np.array([m.jnt_qposadr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, f"{j}_{leg}")]
                              for j in LEG_JOINTS])
        self.dadr = np.array([m.jnt_dofadr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, f"{j}_{leg}")]
                              for j in LEG_JOINTS])
        self.site = {n: mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, f"{n}_{leg}")
                     for n in ("hip", "knee", "ankle", "heel", "ball")}
        self.foot_body = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, f"foot_{leg}")
        self._qacc = np.zeros(m.nv)

    def set_pose(self, trunk_pos, trunk_quat, phi) -> None:
        """Trunk pose (world) and the leg's internal angles ``phi`` (hip_flex, hip_abd, knee, ankle)."""
        d = self.data
        d.qpos[0:3] = trunk_pos
        d.qpos[3:7] = trunk_quat
        d.qpos[self.qadr] = (np.asarray(phi) - self.offset) * self.sign

    def kinematics(self, trunk_pos, trunk_quat, phi) -> None:
        self.set_pose(trunk_pos, trunk_quat, phi)
        mujoco.mj_kinematics(self.model, self.data)

    def point(self, name: str) -> np.ndarray:
        """World position of a leg point after :meth:`kinematics` (hip, knee, ankle, heel, ball)."""
        return self.data.site_xpos[self.site[name]]

    def foot_rotation(self) -> np.ndarray:
        return self.data.xmat[self.foot_body].reshape(3, 3)

    def inverse_dynamics(self, trunk_pos, trunk_quat, phi, phidot, phiddot_des) -> np.ndarray:
        """Internal joint torques (hip_flex, hip_abd, knee, ankle) [N m] realizing the desired
        internal joint accelerations with the trunk at rest (MODEL_REFERENCE 5.4):
        tau = M(q) [0_6; q_ddot] + C(q, [0_6; q_dot]) + G(q), leg rows."""
        d = self.data
        self.set_pose(trunk_pos, trunk_quat, phi)
        d.qvel[:] = 0.0
        d.qvel[self.dadr] = np.asarray(phidot) * self.sign
        self._qacc[:] = 0.0
        self._qacc[self.dadr] = np.asarray(phiddot_des) * self.sign
        d.qacc[:] = self._qacc
        mujoco.mj_inverse(self.model, d)
        return d.qfrc_inverse[self.dadr] * self.sign

    def full_inverse(self) -> np.ndarray:
        """All generalized forces of the last :meth:`inverse_dynamics` (trunk rows first)."""
        return self.data.qfrc_inverse.copy()


class StanceChain:
    """The stance leg as a kinematic chain rooted at the ball of the foot (MODEL_REFERENCE 5.5).

    Bodies: foot (hinge ``ball`` about the lateral axis through the ball contact line, positive =
    toes down) -> shank (``ankle``) -> thigh (``knee``) -> trunk (``hip_abd`` then ``hip_flex``,
    both about the hip). Each reversed hinge's coordinate equals the plant's hinge angle. The
    end effector is the trunk's centre of mass.
    """

    DOFS = ("ball", "ankle", "knee", "hip_abd", "hip_flex")

    def __init__(self, p: ModelParams, leg: str):
        self.leg = leg
        self.li = p.legs.index(leg)
        seg = p.section("segments")
        th, sh, ft, tr = seg["thigh"], seg["shank"], seg["foot"], seg["trunk"]
        # the original's stance chain (model_left_ball) has a trunk of its own; the plant's if absent
        st = p.section("internal_models").get("stance_trunk", tr) if "internal_models" in p.raw else tr
        joints = {j.name: j for j in p.joints}
        s = mjcf.side_sign(leg)
        ball = np.array([ft["ball_x_m"], 0.0, -ft["ankle_height_m"]])   # ball line centre, foot frame
        hip = np.array([tr["hip_offset_m"][0], s * tr["hip_offset_m"][1], tr["hip_offset_m"][2]])
        L_th, L_sh = float(th["length_m"]), float(sh["length_m"])

        def rev(name: str) -> str:  # the reversed axis: same coordinate, parent and child swapped
            axis = np.array(joints[name].axis, float)
            if name == "hip_abd" and leg == "r":
                axis = -axis
            return _v(-axis)

        xml = f"""<mujoco model="stance_{leg}">
  <compiler angle="radian"/>
  {_options(p)}
  <default><geom contype="0" conaffinity="0" density="0"/></default>
  <worldbody>
    <body name="foot" pos="0 0 0">
      <joint name="ball" type="hinge" axis="0 1 0"/>
      <inertial pos="{_v(np.array(ft['com_m']) - ball)}" mass="{ft['mass_kg']:.10g}" diaginertia="{_v(ft['inertia_kg_m2'])}"/>
      <body name="shank" pos="{_v(-ball)}">
        <joint name="ankle" type="hinge" axis="{rev('ankle')}"/>
        <inertial pos="0 0 {L_sh - sh['com_below_joint_m']:.10g}" mass="{sh['mass_kg']:.10g}" diaginertia="{_v(sh['inertia_kg_m2'])}"/>
        <body name="thigh" pos="0 0 {L_sh:.10g}">
          <joint name="knee" type="hinge" axis="{rev('knee')}"/>
          <inertial pos="0 0 {L_th - th['com_below_joint_m']:.10g}" mass="{th['mass_kg']:.10g}" diaginertia="{_v(th['inertia_kg_m2'])}"/>
          <body name="trunk" pos="{_v(np.array([0.0, 0.0, L_th]) - hip)}">
            <joint name="hip_abd" type="hinge" pos="{_v(hip)}" axis="{rev('hip_abd')}"/>
            <joint name="hip_flex" type="hinge" pos="{_v(hip)}" axis="{rev('hip_flex')}"/>
            <inertial pos="{_v(st['com_m'])}" mass="{st['mass_kg']:.10g}" diaginertia="{_v(st['inertia_kg_m2'])}"/>
            <site name="trunk_ref" pos="0 0 0"/>
            <site name="trunk_com" pos="{_v(st['com_m'])}"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>"""
        self.model, self.data, self.sign, self.offset = _leg_model(xml, p, self.li)
        m = self.model
        if m.ntendon or m.nflex or m.ncam or m.nlight:
            raise ValueError("the stance chain must have no tendons, flexes, cameras or lights: configure() "
                             "computes only kinematics, com positions and the mass matrix")
        self.trunk_body = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "trunk")
        self.com_site = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, "trunk_com")
        self.ref_site = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, "trunk_ref")
        # chain dof index of each leg joint, in LEG_JOINTS order
        self.leg_dof = np.array([self.DOFS.index(j) for j in LEG_JOINTS])
        self.jacp = np.zeros((3, m.nv))
        self.jacr = np.zeros((3, m.nv))
        self.M = np.zeros((m.nv, m.nv))

    def configure(self, foot_pitch: float, phi) -> None:
        """Set the chain: foot pitch [rad] (toes down > 0, relative to the heading frame) and the
        leg's internal angles (hip_flex, hip_abd, knee, ankle); compute kinematics, J and M."""
        m, d = self.model, self.data
        q = (np.asarray(phi) - self.offset) * self.sign
        d.qpos[0] = foot_pitch
        d.qpos[self.leg_dof] = q
        # of mj_fwdPosition only the stages the Jacobian (xpos, cdof, subtree_com) and the mass
        # matrix read: collision, constraints and transmission are empty here and cost a third
        # more (the chain has no tendons, flexes or cameras: __init__ checks)
        mujoco.mj_kinematics(m, d)
        mujoco.mj_comPos(m, d)
        mujoco.mj_makeM(m, d)
        mujoco.mj_jacSite(m, d, self.jacp, self.jacr, self.com_site)
        mujoco.mj_fullM(m, d, self.M)

    def trunk_com(self) -> np.ndarray:
        return self.data.site_xpos[self.com_site]

    def propulsion(self, a_x: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Stance-leg propulsion (paper eqs. 1-3 and 5; MODEL_REFERENCE 5.5) after :meth:`configure`.

        Stack A = [J_vx; J_wy; M_ball; M_hipabd] (forward trunk-COM acceleration, sagittal trunk
        rotation, and the mass-matrix rows of the two joints that must carry no torque),
        q_ddot = pinv(A) [a_x, 0, 0, 0], tau = M q_ddot (no gravity, no velocity terms).
        Returns (internal leg torques hip_flex, hip_abd, knee, ankle [N m], chain accelerations
        (5,), chain torques (5,) with the ball torque first).
        """
        A = np.vstack([self.jacp[0], self.jacr[1], self.M[0], self.M[self.DOFS.index("hip_abd")]])
        qdd = np.linalg.pinv(A) @ np.array([a_x, 0.0, 0.0, 0.0])
        tau = self.M @ qdd
        return tau[self.leg_dof] * self.sign, qdd, tau
