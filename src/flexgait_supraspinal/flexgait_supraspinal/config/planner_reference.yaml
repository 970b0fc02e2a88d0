# The reference parameter set of the supraspinal planner: the 8 balance gains of Ramadan,
# Meischein & Reimann (2022) (assign_parameters.m indices 28-35, "Balance02" = early swing,
# "Balance13" = late swing), the lateral swing-hip offset (p45, not optimized), and the planner's
# constants. Source: ../shared/reference/reference_parameters.json and MODEL_REFERENCE.md
# sections 4.4, 4.5 and 5.
#
# Each optimizable gain: index (assign_parameters.m), value, lower/upper (the optimizer's box:
# 0 to five times the reference value, the rule the spinal parameter set uses for its gains).

name: reference
version: 1

gains:
  - {index: 28, name: cd_early, value: 0.371992217346335, unit: "rad/m", lower: 0.0, upper: 1.9,
     meaning: "early swing: thigh target += cd * d, d = stance ankle minus trunk, forward [m] (paper eq. 4)"}
  - {index: 29, name: cv_early, value: 0.094042862512862, unit: "rad s/m", lower: 0.0, upper: 0.47,
     meaning: "early swing: thigh target += cv * v, forward trunk velocity [m/s] (paper eq. 4)"}
  - {index: 30, name: cd_lat_early, value: 0.011596978802569, unit: "rad/m", lower: 0.0, upper: 0.058,
     meaning: "early swing: hip roll target += cd_lat * d_lat (lateral, right positive)"}
  - {index: 31, name: cv_lat_early, value: 0.401925897590226, unit: "rad s/m", lower: 0.0, upper: 2.0,
     meaning: "early swing: hip roll target += cv_lat * v_lat (lateral, right positive)"}
  - {index: 32, name: cd_late, value: 0.770760424617186, unit: "rad/m", lower: 0.0, upper: 3.9,
     meaning: "late swing: thigh target += cd * d"}
  - {index: 33, name: cv_late, value: 0.194626637917364, unit: "rad s/m", lower: 0.0, upper: 0.97,
     meaning: "late swing: thigh target += cv * v"}
  - {index: 34, name: cd_lat_late, value: 0.011596978802569, unit: "rad/m", lower: 0.0, upper: 0.058,
     meaning: "late swing: hip roll target += cd_lat * d_lat"}
  - {index: 35, name: cv_lat_late, value: 0.401925897590226, unit: "rad s/m", lower: 0.0, upper: 2.0,
     meaning: "late swing: hip roll target += cv_lat * v_lat"}

constants:
  target_lat_rad: 0.05                 # p45: lateral swing-hip offset (adduction), not optimized
  planner_period_s: 0.0005             # heavy planner work every tick, as near continuous as the tick allows (docs/PLANNER.md)
  gait_transition_s: 2.0               # a gait switch blends the control sets over 2 s (0 = jump; docs/PLANNER.md)
  minjerk_form: original               # original | textbook (flexgait_supraspinal.minjerk)
  minjerk_freeze_s: 0.03               # timelimit: the last 30 ms follow the frozen plan
  acceleration_limit_rad_s2: 2000.0    # saturation of the desired swing accelerations
  early_fraction: 0.6                  # early swing lasts 0.6 T_sw, late swing is planned for 0.4 T_sw
  target_filter_s: 0.1                 # low-pass of the final swing hip-pitch and hip-roll targets
  sensor_filter_s: 0.01                # low-pass of the joint signals of the inverse models
  heading_filter_s: 0.01               # element-wise low-pass of the heading matrix (stance foot pitch)
  propulsion_filter_s: 0.01            # low-pass of the stance torques, with its state limited to the limit below
  propulsion_torque_limit_n_m: 150.0
  hill_floor: 5.0e-5                   # f_l and f_v floors of the Hill inversion (eq. 7)
  force_sharing: network               # network | exact (quadprog QP)
  force_network_file: ""               # "" = the authors' network (shipped); own_h64 = this project's own; else a weight file
