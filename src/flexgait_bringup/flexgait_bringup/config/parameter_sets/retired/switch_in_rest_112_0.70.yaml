# flexgait walking parameter set (flexgait_bringup.parameter_set)
name: switch_in_rest_112_0.70
provenance:
  stage: target
  cost: 125.53679552908507
  measures:
    cost: 125.53679552908507
    fell: false
    fall_time_s: .nan
    x_fall_m: 45.94671770544666
    speed_m_s: 1.3187586513844045
    cadence_steps_per_min: 112.0072372557275
    step_length_m: 0.7064322004694227
    d_steady: 0.5367955290850646
    sim_s: 160.0
    wall_s: 4.859273226997175
    error: ''
    max_turn_deg: 25.468101388630192
    switch_at_s: 21.0
  seed: 22
  evaluations: 200
  generations: 20
  wall_s: 535.6098470919933
  cores: 2
  backend: local
  code_version: 0d1c81d
  check:
    cost: 125.89651885473857
    fell: false
    fall_time_s: .nan
    x_fall_m: 135.72721170474924
    speed_m_s: 1.3159423276705413
    cadence_steps_per_min: 111.85987375347283
    step_length_m: 0.7058522150154061
    d_steady: 0.8965188547385792
    sim_s: 209.0
    wall_s: 9.416058161001274
    error: ''
    max_turn_deg: 33.69310300380825
    switch_at_s: 9.0
  rejected_by_check: 4
  started_from: 'swr_120_0.65, the --switch-with-rest run for 120/0.65 from target_120_0.65 (40 generations, seed 5, sigma 0.05; not shipped; docs/OPTIMIZATION.md)'
  sigma0: 0.03
  target:
    cadence_steps_per_min: 112.0
    step_length_m: 0.7
  sagittal: false
  switch_in:
    from: self_selected
    at_s:
    - 9.0
    - 13.0
    - 17.0
    - 21.0
    with_rest: true
  written: '2026-12-14T01:40:24.511475+00:00'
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
  initial_speed_m_s: 1.0300540603378099
  swing_duration_s: 0.6050292168213489
  propulsion_m_s2: 0.608374818090761
  stance_hip_reference_rad: 2.968047369861619
  late_swing_hip_target_rad: 3.054275210555314
  late_swing_knee_target_rad: 6.282421507039502
  swing_ankle_target_rad: 3.7112954989338935
  early_swing_hip_target_rad: 4.225535239093867
  early_swing_knee_target_rad: 3.202381374622714
