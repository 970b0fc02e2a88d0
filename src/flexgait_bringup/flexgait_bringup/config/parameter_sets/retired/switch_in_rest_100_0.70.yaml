# flexgait walking parameter set (flexgait_bringup.parameter_set)
name: switch_in_rest_100_0.70
provenance:
  stage: target
  cost: 255.70027917858246
  measures:
    cost: 255.70027917858246
    fell: false
    fall_time_s: .nan
    x_fall_m: 38.63974220081913
    speed_m_s: 1.1734890848419446
    cadence_steps_per_min: 105.70027917858246
    step_length_m: 0.6661226028699401
    d_steady: 1.498459961770879
    sim_s: 119.0
    wall_s: 5.421365632999368
    error: ''
    max_turn_deg: 26.690117750757985
    switch_at_s: 17.0
  seed: 5
  evaluations: 400
  generations: 40
  wall_s: 1157.5830043450042
  cores: 2
  backend: local
  code_version: 04b139b
  check:
    cost: 500.03839119912533
    fell: false
    fall_time_s: .nan
    x_fall_m: 122.52079209677214
    speed_m_s: 1.1282754675413569
    cadence_steps_per_min: 104.84410894939889
    step_length_m: 0.6456874757279297
    d_steady: 1.2791145264179657
    sim_s: 209.0
    wall_s: 11.602398379000078
    error: ''
    max_turn_deg: 25.632635248326313
    switch_at_s: 9.0
  rejected_by_check: 3
  started_from: switch_in_100_0.70
  sigma0: 0.05
  target:
    cadence_steps_per_min: 100.0
    step_length_m: 0.7
  sagittal: false
  switch_in:
    from: self_selected
    at_s:
    - 9.0
    - 13.0
    - 17.0
    with_rest: true
  written: '2026-12-13T23:24:35.186554+00:00'
spinal:
  basis_stim_HAB: 0.021660832921204902
  basis_stim_HAD: 0.013660644383724769
  basis_stim_HFL: 0.006942356821464652
  basis_stim_GLU: 0.00454441514314503
  basis_stim_HAM: 0.04917105216455922
  basis_stim_RF: 0.015303428256457283
  basis_stim_VAS: 0.05605443401465648
  basis_stim_BFSH: 0.0070729908080609865
  basis_stim_GAS: 0.0002540943629366595
  basis_stim_SOL: 0.0013423948718028077
  basis_stim_TA: 0.014324495938371729
  cl_gain_GLU: 0.0005572959685249439
  cl_gain_VAS: 0.0007582485738119764
  cl_gain_SOL: 6.390252837645887e-06
  cl_lat_gain_HAB: 2.1461204062178945e-05
  pko_gain_HAM: 5.311311076817955e-05
  pko_lBFSH_offset_VAS: 4.620704788577918
  pko_gain_VAS: 0.11266862654203784
  pko_lBFSH_offset_BFSH: 3.3273484270392655
  pko_gain_BFSH: 0.5962511768778054
  pko_gain_GAS: 0.0014727135866683953
  fmch_gain_RF: 3.651793161637949
  fmch_gain_HAM: 0.2248802877859513
  lat_trunk_kp_HAB: 4.707578221537721
  lat_trunk_kd_HAB: 0.48364598470323084
  lat_trunk_kp_HAD: 0.5471272739700023
  lat_trunk_kd_HAD: 0.2785347917427343
gains:
  cd_early: 0.5273372274835166
  cv_early: 0.07112618478739821
  cd_lat_early: 0.019164178333606233
  cv_lat_early: 0.23156347246548878
  cd_late: 1.3003346462754548
  cv_late: 0.21049511628643514
  cd_lat_late: 0.010764944629171325
  cv_lat_late: 0.3952572352866357
control:
  initial_speed_m_s: 1.1099357579815632
  swing_duration_s: 0.6172386646570927
  propulsion_m_s2: 0.522247505301931
  stance_hip_reference_rad: 2.9886533516960045
  late_swing_hip_target_rad: 2.993807148398812
  late_swing_knee_target_rad: 6.2807800890924765
  swing_ankle_target_rad: 2.9419322659497373
  early_swing_hip_target_rad: 4.412078121857763
  early_swing_knee_target_rad: 3.4917363492983835
