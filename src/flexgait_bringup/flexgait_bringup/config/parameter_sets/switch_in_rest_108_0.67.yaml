# flexgait walking parameter set (flexgait_bringup.parameter_set)
name: switch_in_rest_108_0.67
provenance:
  stage: target
  cost: 126.0632336872161
  measures:
    cost: 126.0632336872161
    fell: false
    fall_time_s: .nan
    x_fall_m: 39.43504204910113
    speed_m_s: 1.1936221602174744
    cadence_steps_per_min: 106.44541973786099
    step_length_m: 0.6728079967124719
    d_steady: 1.0632336872161035
    sim_s: 160.0
    wall_s: 4.860861346001911
    error: ''
    max_turn_deg: 26.822912821131464
    switch_at_s: 17.0
  seed: 25
  evaluations: 300
  generations: 30
  wall_s: 756.8054687760196
  cores: 2
  backend: local
  code_version: 937e7d2
  check:
    cost: 126.17069177635906
    fell: false
    fall_time_s: .nan
    x_fall_m: 132.28080867884373
    speed_m_s: 1.2146160496945282
    cadence_steps_per_min: 106.87517844874655
    step_length_m: 0.681888573562671
    d_steady: 1.170691776359071
    sim_s: 560.0
    wall_s: 23.862844572999165
    error: ''
    max_turn_deg: 26.822912821131464
    switch_at_s: 13.0
  rejected_by_check: 2
  started_from: 'r_108_0.67, the same run without --check-all-switches (40 generations, seed 24, sigma 0.03; not shipped) from the midpoint of the control sections of switch_in_rest_105_0.66 and switch_in_rest_112_0.70 (docs/OPTIMIZATION.md)'
  sigma0: 0.03
  target:
    cadence_steps_per_min: 108.0
    step_length_m: 0.67
  sagittal: false
  switch_in:
    from: self_selected
    at_s:
    - 9.0
    - 13.0
    - 17.0
    - 21.0
    with_rest: true
    check_all_switches: true
  written: '2026-12-14T02:27:49.388575+00:00'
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
  initial_speed_m_s: 1.0699949091596865
  swing_duration_s: 0.618112620478132
  propulsion_m_s2: 0.5478106283143399
  stance_hip_reference_rad: 2.9834340906931502
  late_swing_hip_target_rad: 3.0246063418273486
  late_swing_knee_target_rad: 6.282545593759269
  swing_ankle_target_rad: 3.048759990440331
  early_swing_hip_target_rad: 4.358488705823489
  early_swing_knee_target_rad: 3.568502234234633
