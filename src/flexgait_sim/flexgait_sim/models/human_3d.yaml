# flexgait body and muscle model: the one parameter file from which the MuJoCo model, the
# muscle kernels, the sensors and every internal (supraspinal) model are generated.
#
# Source: Ramadan, Meischein & Reimann (2022) and their model files, as transcribed in
# ../shared/reference/MODEL_REFERENCE.md (section numbers below refer to it).
# Units: SI (m, kg, s, N, rad) unless a key says otherwise (e.g. *_deg).
# Frames: MuJoCo world, x forward, y left, z up. Each segment frame has x forward, y left,
# z along the segment (up), origin at the proximal joint (trunk: the trunk reference point).
# Angle convention: muscles, reflexes and planners use the model's internal (Geyer) angles
# (section 2.3); flexgait_sim/angles.py is the one place that converts them to MuJoCo hinges.

name: ramadan2022_3d
version: 1

world:
  gravity_m_s2: 9.81
  timestep_s: 0.0005         # rigid-body step = control tick (docs/CONVERGENCE.md justifies it)
  muscle_substeps: 4         # muscle ODE sub-steps per rigid-body step
  mujoco:                    # solver options (bench/plant_speed.py measures their effect)
    integrator: implicitfast # the simscape contact's damping and friction are integrated implicitly (mjcf.py)
    solver: Newton
    iterations: 20
    ls_iterations: 10
    cone: pyramidal
    jacobian: dense
    tolerance: 1.0e-8

segments:                    # section 2.1
  trunk:
    mass_kg: 53.5
    box_size_m: [0.2, 0.2, 0.8]           # depth (x), width (y), length (z), centred on the reference point
    # the mass centre at the trunk reference frame, 0.35 m above the hips, as the original's Simscape
    # body has it: its generated code answers joint torques so, and not with the 5 cm lower centre
    # its published description gives (docs/FIDELITY.md, "The body against the original's code")
    com_m: [0.0, 0.0, 0.0]
    # principal inertia about (x roll, y pitch, z yaw). The original has roll 4, yaw 1, pitch 2.5,
    # which violates the triangle inequality (2.5 + 1 < 4): no rigid body has it and MuJoCo
    # rejects it. The rigid part has roll 3.5, the largest physical value; the rest of the source's
    # (source_inertia_kg_m2) is armature on the trunk's rotational degrees of freedom (mjcf.build_model)
    inertia_kg_m2: [3.5, 2.5, 1.0]
    source_inertia_kg_m2: [4.0, 2.5, 1.0]
    hip_offset_m: [0.0, 0.10, -0.35]      # left hip; the right hip mirrors y
  thigh:
    mass_kg: 8.5
    length_m: 0.46                         # 0.5 - AnkleHeight/2
    com_below_joint_m: 0.16
    inertia_kg_m2: [0.15, 0.15, 0.03]      # (x, y, z = long axis)
    radius_m: 0.05                         # visual only
  shank:
    mass_kg: 3.5
    length_m: 0.46
    com_below_joint_m: 0.18
    inertia_kg_m2: [0.05, 0.05, 0.003]
    radius_m: 0.025
  foot:
    mass_kg: 1.25
    com_m: [0.02, 0.0, -0.01]              # from the ankle axis
    inertia_kg_m2: [0.0007, 0.005, 0.005]  # (x = long axis, y = lateral, z = vertical)
    ankle_height_m: 0.08                   # sole below the ankle axis
    heel_x_m: -0.04                        # contact points, section 2.2
    heel_half_width_m: 0.025
    ball_x_m: 0.16
    ball_half_width_m: 0.05

contact:                     # section 2.5
  # simscape: the original's per-sphere penalty law (flexgait_sim/contact.py), acting at the
  # contact points on the sole; mujoco: MuJoCo's soft constraint contact (solref/solimp below)
  model: simscape
  normal_stiffness_n_m: 58860.0            # 60 * 9.81 / 0.01
  normal_damping_n_s_m: 1765.8             # k * 0.03 s
  transition_width_m: 0.005
  static_friction: 0.9
  kinetic_friction: 0.8
  critical_velocity_m_s: 0.01
  # radius of the spheres MuJoCo's contact uses (model: mujoco) and that are drawn; source: 1e-5 m
  # (points), which the simscape law keeps exactly (it acts at the sphere's lowest point)
  sphere_radius_m: 0.005
  # MuJoCo soft-contact mapping. MuJoCo's contact is a mass-normalised constraint, not a
  # force-per-metre spring, so the Simscape pair has no exact counterpart. The time constant is
  # matched instead: an 80 kg body on 4 such springs oscillates at sqrt(4 k / m) = 54 rad/s with
  # damping ratio 0.81, i.e. a time constant 1/(omega zeta) = 0.023 s. MuJoCo's (timeconst,
  # dampratio) = (0.023, 0.81) reproduces that penetration dynamics; its static penetration is
  # smaller than Simscape's 3.3 mm (see docs/MODEL.md).
  solref: [0.023, 0.81]
  solimp: [0.9, 0.95, 0.001, 0.5, 2.0]
  friction: 0.8

joints:                      # per leg, in this order; section 2.3 and 2.4
  # internal angle phi: range of the soft limits; MuJoCo hinge q = (phi - offset) / sign
  - {name: hip_flex, axis: [0, -1, 0], sign: -1, offset: 3.141592653589793, limit_deg: [25, 230]}
  - {name: hip_abd,  axis: [1, 0, 0],  sign: 1,  offset: 0.0,               limit_deg: [-15, 50]}
  - {name: knee,     axis: [0, 1, 0],  sign: -1, offset: 3.141592653589793, limit_deg: [25, 175]}
  - {name: ankle,    axis: [0, 1, 0],  sign: 1,  offset: 1.5707963267948966, limit_deg: [70, 130]}
# The right leg's hip_abd axis is mirrored ([-1, 0, 0]) so that positive phi is abduction on both legs.

soft_limits:                 # section 2.4
  stiffness_n_m_per_deg: 0.3
  velocity_scale_deg_s: 1.0
  abort_beyond_deg: 20.0     # a joint this far outside its range ends the run (section 2.6)

legs: [l, r]                 # channel order: every per-leg list below is repeated left, then right

muscle_constants:            # section 3.1
  activation_time_constant_s: 0.01
  initial_activation: 0.01
  fl_width: 0.56
  fl_residual: 0.05
  eccentric_enhancement: 1.5
  fv_shape: 5.0
  tendon_reference_strain: 0.04
  eccentric_slope: 7.56      # in the eccentric force-velocity branch
  force_velocity_floor_slope: 0.01   # linear continuation beyond f_v = N
  min_stimulation: 0.001
  max_stimulation: 1.0

# 11 muscles per leg, in channel order (section 3.1 and 3.2). For each spanned joint:
#   const: {r0}         Delta l = r0 (phi - phi_ref)
#   var:   {r_max, r_min, phi_max_deg, phi_min_deg}   quadratic moment arm
# rho: pennation factor (scales the length mapping only, as in Geyer & Herr 2010)
# s:   sign in l_MTU = l_opt + l_slack + sum s rho Delta l(phi); joint torque = -s r(phi) F
muscles:
  - {name: HAB,  f_max_n: 3000, l_opt_m: 0.09, v_max_lopt_s: 12, l_slack_m: 0.07,
     joints: [{joint: hip_abd, model: const, r0_m: 0.06, phi_ref_deg: 10, rho: 0.7, s: -1}]}
  - {name: HAD,  f_max_n: 4500, l_opt_m: 0.10, v_max_lopt_s: 12, l_slack_m: 0.18,
     joints: [{joint: hip_abd, model: const, r0_m: 0.03, phi_ref_deg: 15, rho: 1.0, s: 1}]}
  - {name: HFL,  f_max_n: 2000, l_opt_m: 0.11, v_max_lopt_s: 12, l_slack_m: 0.10,
     joints: [{joint: hip_flex, model: const, r0_m: 0.08, phi_ref_deg: 160, rho: 0.5, s: 1}]}
  - {name: GLU,  f_max_n: 1500, l_opt_m: 0.11, v_max_lopt_s: 12, l_slack_m: 0.13,
     joints: [{joint: hip_flex, model: const, r0_m: 0.08, phi_ref_deg: 120, rho: 0.5, s: -1}]}
  - {name: HAM,  f_max_n: 3000, l_opt_m: 0.10, v_max_lopt_s: 12, l_slack_m: 0.31,
     joints: [{joint: hip_flex, model: const, r0_m: 0.08, phi_ref_deg: 150, rho: 0.5, s: -1},
              {joint: knee, model: const, r0_m: 0.05, phi_ref_deg: 180, rho: 0.5, s: 1}]}
  - {name: RF,   f_max_n: 1200, l_opt_m: 0.08, v_max_lopt_s: 12, l_slack_m: 0.35,
     joints: [{joint: hip_flex, model: const, r0_m: 0.08, phi_ref_deg: 170, rho: 0.3, s: 1},
              {joint: knee, model: var, r_max_m: 0.06, r_min_m: 0.04, phi_max_deg: 165, phi_min_deg: 45, phi_ref_deg: 125, rho: 0.5, s: -1}]}
  - {name: VAS,  f_max_n: 6000, l_opt_m: 0.08, v_max_lopt_s: 12, l_slack_m: 0.23,
     joints: [{joint: knee, model: var, r_max_m: 0.06, r_min_m: 0.04, phi_max_deg: 165, phi_min_deg: 45, phi_ref_deg: 120, rho: 0.6, s: -1}]}
  - {name: BFSH, f_max_n: 350,  l_opt_m: 0.12, v_max_lopt_s: 12, l_slack_m: 0.10,
     joints: [{joint: knee, model: const, r0_m: 0.04, phi_ref_deg: 160, rho: 0.7, s: 1}]}
  - {name: GAS,  f_max_n: 1500, l_opt_m: 0.05, v_max_lopt_s: 12, l_slack_m: 0.40,
     joints: [{joint: knee, model: var, r_max_m: 0.05, r_min_m: 0.02, phi_max_deg: 140, phi_min_deg: 45, phi_ref_deg: 165, rho: 0.7, s: 1},
              {joint: ankle, model: var, r_max_m: 0.06, r_min_m: 0.02, phi_max_deg: 100, phi_min_deg: 180, phi_ref_deg: 80, rho: 0.7, s: -1}]}
  - {name: SOL,  f_max_n: 4000, l_opt_m: 0.04, v_max_lopt_s: 6,  l_slack_m: 0.26,
     joints: [{joint: ankle, model: var, r_max_m: 0.06, r_min_m: 0.02, phi_max_deg: 100, phi_min_deg: 180, phi_ref_deg: 90, rho: 0.5, s: -1}]}
  - {name: TA,   f_max_n: 800,  l_opt_m: 0.06, v_max_lopt_s: 12, l_slack_m: 0.24,
     joints: [{joint: ankle, model: var, r_max_m: 0.04, r_min_m: 0.01, phi_max_deg: 80, phi_min_deg: 180, phi_ref_deg: 110, rho: 0.7, s: 1}]}

initial_state:               # section 2.6 (paramIC_02cm.mat applied to nms3D_icInit.m)
  trunk_position_m: [-0.089, 0.017, 1.325]     # Simscape (x, y up, z right) = (-0.0890, 1.3250, -0.0170)
  trunk_pitch_rad: 0.17                        # forward lean (MuJoCo: rotation about +y)
  trunk_roll_rad: -0.000255                    # Simscape roll about x; the axis map x->x, y->z, z->-y is a proper rotation, so signs carry over
  trunk_yaw_rad: -0.003                        # Simscape yaw about y-up = MuJoCo yaw about z
  trunk_velocity_m_s: [1.2, 0.2, 0.0]          # Simscape vx0 = 1.2, vz0 = -0.2 (to the left)
  # internal angles [deg]: hip_flex, hip_abd, knee, ankle
  joint_angles_deg:
    l: [156.8, -1.0, 176.6, 100.1]             # 0.950152*165, -1, 0.981146*180, 1.000919*100
    r: [194.1, -1.0, 179.1, 78.54]             # 0.970403*200, -1, 1.085546*165 (=179.1), 90 - 0.2 rad
  initial_push:
    gain_n_per_m_s: 7000.0                     # F = gain (v_init - v_trunk_x) along the trunk's own x axis
    applied_at: trunk_reference                # where it acts: trunk_reference (the original's) or trunk_com
    duration_s: 0.05
    default_speed_m_s: 1.25

abort:                       # section 2.6
  min_trunk_height_m: 1.0
  max_ankle_height_m: 0.7

sites:                       # body points the gait measures need (segment frames)
  heel: [-0.04, 0.0, -0.08]
  ball: [0.16, 0.0, -0.08]
