"""Generate the MuJoCo model (MJCF) of the plant from a model parameter file.

Never edit a generated model: change the parameter file. ``build_mjcf(p)`` returns XML text,
``build_model(p)`` the compiled ``mujoco.MjModel``. Two variants come from the same file:
the 3D body (free trunk, 14 DoF) and, with ``p.sagittal``, the sagittal-plane body (trunk
restricted to x, z and pitch; hip ab/adduction removed) used as an optimization stepping stone.

All actuation is by generalized forces (``qfrc_applied``) computed from the Hill-type muscles
and the soft limits; MuJoCo's own muscle actuators are not used (their equations differ).

Ground contact (``contact.model`` in the parameter file):
  * ``simscape`` (default): the original's per-sphere penalty law (flexgait_sim.contact), applied
    at each contact point (a site on the sole) by three actuators along the world axes (a site
    transmission with the world site ``ground`` as reference), integrated implicitly by
    ``implicitfast``. MuJoCo's own contact solver sees no contact pair.
  * ``mujoco``: MuJoCo's soft constraint contact between the spheres and the floor (solref,
    solimp, friction of the parameter file).
"""
from __future__ import annotations

from xml.sax.saxutils import quoteattr

import mujoco
import numpy as np

from .params import ModelParams

FOOT_SPHERES = ("heel_in", "heel_out", "ball_in", "ball_out")
CONTACT_MODELS = ("simscape", "mujoco")


def contact_model(p: ModelParams) -> str:
    """The plant's contact model (``contact.model``), checked against :data:`CONTACT_MODELS`."""
    name = str(p.section("contact").get("model", "simscape"))
    if name not in CONTACT_MODELS:
        raise ValueError(f"contact.model: {name!r} is not one of {CONTACT_MODELS}")
    return name


def _v(x) -> str:
    return " ".join(f"{float(a):.10g}" for a in x)


def side_sign(leg: str) -> float:
    """+1 for the left leg (world +y), -1 for the right leg."""
    return 1.0 if leg == "l" else -1.0


def contact_points(p: ModelParams, leg: str) -> dict[str, tuple[float, float, float]]:
    """Foot-frame positions of the four contact points (on the sole) of one foot."""
    f = p.section("segments")["foot"]
    s = side_sign(leg)
    z = -float(f["ankle_height_m"])
    return {
        "heel_in": (f["heel_x_m"], -s * f["heel_half_width_m"], z),
        "heel_out": (f["heel_x_m"], s * f["heel_half_width_m"], z),
        "ball_in": (f["ball_x_m"], -s * f["ball_half_width_m"], z),
        "ball_out": (f["ball_x_m"], s * f["ball_half_width_m"], z),
    }


def leg_bodies_xml(p: ModelParams, leg: str, *, with_contacts: bool = True, with_abduction: bool = True,
                   rgba: str = "0.75 0.7 0.65 1", name_prefix: str = "") -> str:
    """XML of one leg (thigh, shank, foot) attached at the hip, in the trunk frame.

    Shared by the plant and the planner's internal models so that both are built from the same
    numbers. Joint names are ``<prefix><joint>_<leg>``.
    """
    seg = p.section("segments")
    th, sh, ft = seg["thigh"], seg["shank"], seg["foot"]
    s = side_sign(leg)
    hip = seg["trunk"]["hip_offset_m"]
    hip_pos = (hip[0], s * hip[1], hip[2])
    joints = {j.name: j for j in p.joints}
    pre = name_prefix

    def joint(name: str, mirror_x: bool = False) -> str:
        j = joints[name]
        axis = list(j.axis)
        if mirror_x and leg == "r":
            axis = [-a for a in axis]
        return f'<joint name="{pre}{name}_{leg}" type="hinge" axis="{_v(axis)}"/>'

    contacts = ""
    if with_contacts:
        r = float(p.section("contact")["sphere_radius_m"])
        for nm, (x, y, z) in contact_points(p, leg).items():
            contacts += (f'<geom name="{pre}{nm}_{leg}" class="contact" type="sphere" size="{r:.6g}" '
                         f'pos="{_v((x, y, z + r))}"/>'
                         # touch-sensor zone: holds the contact point of its sphere, none other
                         f'<site name="{pre}{nm}_{leg}_touch" type="sphere" size="{2.5 * r:.6g}" pos="{_v((x, y, z + r))}"/>'
                         # the contact point itself (the original's spheres are points): where the
                         # penalty law acts and is evaluated
                         f'<site name="{pre}{nm}_{leg}_point" size="{r:.6g}" pos="{_v((x, y, z))}"/>')
    sites = p.section("sites")
    abd = joint("hip_abd", mirror_x=True) if with_abduction else ""
    L_th, L_sh = float(th["length_m"]), float(sh["length_m"])
    fz = -float(ft["ankle_height_m"])
    return f"""
      <body name="{pre}thigh_{leg}" pos="{_v(hip_pos)}">
        {joint("hip_flex")}{abd}
        <inertial pos="0 0 {-th['com_below_joint_m']:.10g}" mass="{th['mass_kg']:.10g}" diaginertia="{_v(th['inertia_kg_m2'])}"/>
        <geom class="visual" type="capsule" fromto="0 0 0 0 0 {-L_th:.10g}" size="{th['radius_m']:.6g}" rgba="{rgba}"/>
        <site name="{pre}hip_{leg}" pos="0 0 0" size="0.01"/>
        <body name="{pre}shank_{leg}" pos="0 0 {-L_th:.10g}">
          {joint("knee")}
          <inertial pos="0 0 {-sh['com_below_joint_m']:.10g}" mass="{sh['mass_kg']:.10g}" diaginertia="{_v(sh['inertia_kg_m2'])}"/>
          <geom class="visual" type="capsule" fromto="0 0 0 0 0 {-L_sh:.10g}" size="{sh['radius_m']:.6g}" rgba="{rgba}"/>
          <site name="{pre}knee_{leg}" pos="0 0 0" size="0.01"/>
          <body name="{pre}foot_{leg}" pos="0 0 {-L_sh:.10g}">
            {joint("ankle")}
            <inertial pos="{_v(ft['com_m'])}" mass="{ft['mass_kg']:.10g}" diaginertia="{_v(ft['inertia_kg_m2'])}"/>
            <geom class="visual" type="box" pos="{(ft['heel_x_m'] + ft['ball_x_m']) / 2:.6g} 0 {fz / 2 + 0.005:.6g}"
                  size="{(ft['ball_x_m'] - ft['heel_x_m']) / 2:.6g} {ft['ball_half_width_m']:.6g} {-fz / 2 - 0.005:.6g}" rgba="{rgba}"/>
            <site name="{pre}ankle_{leg}" pos="0 0 0" size="0.01"/>
            <site name="{pre}heel_{leg}" pos="{_v(sites['heel'])}" size="0.01"/>
            <site name="{pre}ball_{leg}" pos="{_v(sites['ball'])}" size="0.01"/>
            {contacts}
          </body>
        </body>
      </body>"""


def contact_actuators_xml(points) -> str:
    """Three actuators per contact point ``<name>_point`` (a site), along the world x, y, z axes
    (site transmission, the world site ``ground`` as reference): the simscape contact's forces,
    their affine biases set every tick (flexgait_sim.contact.contact_forces)."""
    return "".join(
        f'<general name="contact_{nm}_{ax}" site="{nm}_point" refsite="ground" gear="{gear}" '
        f'gainprm="0" biastype="affine" biasprm="0 0 0"/>'
        for nm in points for ax, gear in (("x", "1 0 0 0 0 0"), ("y", "0 1 0 0 0 0"), ("z", "0 0 1 0 0 0")))


def trunk_inertial_xml(p: ModelParams) -> str:
    t = p.section("segments")["trunk"]
    return f'<inertial pos="{_v(t["com_m"])}" mass="{t["mass_kg"]:.10g}" diaginertia="{_v(t["inertia_kg_m2"])}"/>'


def build_mjcf(p: ModelParams, *, visual_extras: bool = False, fixed_trunk: bool = False) -> str:
    """MJCF text of the plant. ``visual_extras`` adds a skybox, textures and lights for rendering;
    ``fixed_trunk`` welds the trunk to the world 2 m up (legs hanging clear of the ground: for
    integration studies of the muscle-skeleton coupling without balance)."""
    w = p.section("world")
    mj = w.get("mujoco", {})
    c = p.section("contact")
    t = p.section("segments")["trunk"]
    if fixed_trunk:
        trunk_joints = ""
    elif p.sagittal:
        trunk_joints = ('<joint name="trunk_x" type="slide" axis="1 0 0"/>'
                        '<joint name="trunk_z" type="slide" axis="0 0 1"/>'
                        '<joint name="trunk_pitch" type="hinge" axis="0 1 0"/>')
    else:
        trunk_joints = '<freejoint name="trunk"/>'
    penalty = contact_model(p) == "simscape"
    pairs = "" if penalty else "".join(
        f'<pair geom1="floor" geom2="{nm}_{leg}" friction="{c["friction"]:.6g} {c["friction"]:.6g}" '
        f'solref="{_v(c["solref"])}" solimp="{_v(c["solimp"])}" condim="3"/>'
        for leg in p.legs for nm in FOOT_SPHERES)
    actuators = contact_actuators_xml([f"{nm}_{leg}" for leg in p.legs for nm in FOOT_SPHERES]) if penalty else ""
    integrator = mj.get("integrator", "Euler")
    if penalty and integrator != "implicitfast":
        raise ValueError(f"world.mujoco.integrator: the simscape contact needs 'implicitfast' (its damping and "
                         f"friction are integrated implicitly), got {integrator!r}")
    legs = "".join(leg_bodies_xml(p, leg, with_abduction=not p.sagittal) for leg in p.legs)
    assets = ""
    floor_mat = 'rgba="0.85 0.87 0.9 1"'
    if visual_extras:
        assets = """<asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.82 0.84 0.87" rgb2="0.72 0.74 0.78" width="512" height="512" mark="edge" markrgb="0.6 0.6 0.65"/>
    <material name="grid" texture="grid" texrepeat="1 1" texuniform="true" reflectance="0.05"/>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.95 0.96 0.98" rgb2="0.75 0.8 0.88" width="256" height="256"/>
  </asset>"""
        floor_mat = 'material="grid"'
    return f"""<mujoco model={quoteattr(p.name + ('_sagittal' if p.sagittal else ''))}>
  <compiler angle="radian" autolimits="true"/>
  <option timestep="{w['timestep_s']:.10g}" gravity="0 0 {-w['gravity_m_s2']:.10g}"
          integrator="{integrator}" solver="{mj.get('solver', 'Newton')}"
          iterations="{int(mj.get('iterations', 20))}" ls_iterations="{int(mj.get('ls_iterations', 10))}"
          cone="{mj.get('cone', 'pyramidal')}" jacobian="{mj.get('jacobian', 'dense')}" tolerance="{mj.get('tolerance', 1e-8):.3g}"/>
  <visual><global offwidth="1920" offheight="1080"/><quality shadowsize="2048"/></visual>
  <default>
    <geom contype="0" conaffinity="0" density="0"/>
    <default class="contact"><geom rgba="0.9 0.3 0.2 1" group="1"/></default>
    <default class="visual"><geom group="2"/></default>
    <site group="3" rgba="0.2 0.6 0.9 0.6"/>
  </default>
  {assets}
  <worldbody>
    <light name="sun" pos="0 0 6" dir="0 0.2 -1" directional="true" diffuse="0.7 0.7 0.7" castshadow="true"/>
    <geom name="floor" type="plane" size="0 0 0.05" {floor_mat}/>
    <site name="ground" pos="0 0 0" size="0.001"/>
    <body name="trunk" pos="0 0 {2.0 if fixed_trunk else p.section('initial_state')['trunk_position_m'][2]:.6g}">
      {trunk_joints}
      {trunk_inertial_xml(p)}
      <geom class="visual" type="box" size="{_v([x / 2 for x in t['box_size_m']])}" rgba="0.45 0.55 0.7 1"/>
      <site name="trunk_ref" pos="0 0 0" size="0.02"/>
      <camera name="side" pos="0 -3.6 -0.3" xyaxes="1 0 0 0 0 1" mode="trackcom"/>
      <camera name="front" pos="3.6 0 -0.3" xyaxes="0 1 0 0 0 1" mode="trackcom"/>
      {legs}
    </body>
  </worldbody>
  <contact>{pairs}</contact>
  <actuator>{actuators}</actuator>
  <sensor>{sensors_xml(p)}</sensor>
</mujoco>
"""


# Sensor order in mjData.sensordata; flexgait_sim.plant reads them by these names.
BODY_POINTS = ("hip", "knee", "ankle", "heel", "ball")


def sensors_xml(p: ModelParams) -> str:
    """Position/velocity sensors (valid after mj_step1) then contact sensors (after mj_step2)."""
    out = ['<framepos name="trunk_pos" objtype="site" objname="trunk_ref"/>',
           '<framequat name="trunk_quat" objtype="body" objname="trunk"/>',
           '<framelinvel name="trunk_vel" objtype="site" objname="trunk_ref"/>',
           '<frameangvel name="trunk_angvel" objtype="site" objname="trunk_ref"/>',
           '<subtreecom name="com" body="trunk"/>',
           '<subtreelinvel name="com_vel" body="trunk"/>']
    for leg in p.legs:
        for pt in BODY_POINTS:
            out.append(f'<framepos name="{pt}_{leg}_pos" objtype="site" objname="{pt}_{leg}"/>')
    # per foot sphere, in blocks of 8 (legs, then spheres): its centre, its contact point's position
    # and velocity, its touch sensor
    for pattern in ('<framepos name="{n}_pos" objtype="geom" objname="{n}"/>',
                    '<framepos name="{n}_point_pos" objtype="site" objname="{n}_point"/>',
                    '<framelinvel name="{n}_point_vel" objtype="site" objname="{n}_point"/>',
                    '<touch name="{n}_touch" site="{n}_touch"/>'):
        out += [pattern.format(n=f"{nm}_{leg}") for leg in p.legs for nm in FOOT_SPHERES]
    # the accelerometer makes MuJoCo compute cfrc_ext, i.e. the full ground reaction on each foot
    out.append('<accelerometer name="trunk_acc" site="trunk_ref"/>')
    return "".join(out)


def build_model(p: ModelParams, *, visual_extras: bool = False, fixed_trunk: bool = False) -> mujoco.MjModel:
    """Compile the plant model.

    The trunk's inertia of the source (``segments.trunk.source_inertia_kg_m2``: roll 4, pitch 2.5,
    yaw 1 kg m2, which the original's Simscape body has) is no rigid body's, and MuJoCo accepts only
    physical ones (``inertia_kg_m2``). The excess is added as armature on the free joint's rotational
    degrees of freedom, which are the trunk's own axes through its mass centre: the joint-space
    inertia is then the source's exactly; only the gyroscopic term omega x (I omega) uses the rigid part.
    """
    m = mujoco.MjModel.from_xml_string(build_mjcf(p, visual_extras=visual_extras, fixed_trunk=fixed_trunk))
    t = p.section("segments")["trunk"]
    if "source_inertia_kg_m2" in t and not fixed_trunk and not p.sagittal:
        excess = np.asarray(t["source_inertia_kg_m2"], float) - np.asarray(t["inertia_kg_m2"], float)
        if np.any(excess < 0) or (np.any(excess > 0) and np.any(np.asarray(t["com_m"], float) != 0.0)):
            raise ValueError("segments.trunk: source_inertia_kg_m2 must be at least inertia_kg_m2 on every axis, "
                             "and the trunk's mass centre at its frame (com_m = 0): the armature acts about the frame")
        jid = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, "trunk")
        m.dof_armature[m.jnt_dofadr[jid] + 3:m.jnt_dofadr[jid] + 6] += excess
    return m
