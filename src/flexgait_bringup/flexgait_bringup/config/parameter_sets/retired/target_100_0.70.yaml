# flexgait walking parameter set (flexgait_bringup.parameter_set)
name: target_100_0.70
provenance:
  stage: target
  cost: 252.99033698931726
  measures:
    cost: 500.02858618134576
    fell: false
    fall_time_s: .nan
    x_fall_m: 23.680830437215064
    speed_m_s: 1.195252848012451
    cadence_steps_per_min: 106.29457768349886
    step_length_m: 0.674683247665606
    d_steady: 0.021508177789899358
    sim_s: 20.0
    error: ''
    max_turn_deg: 3.4467633503287085
    switch_at_s: .nan
  seed: 3
  evaluations: 600
  generations: 60
  wall_s: 171.57925420600054
  cores: 2
  backend: local
  code_version: 5652a1c-dirty (the working tree added --check-ensemble, committed
    with this set)
  check:
    cost: 500.0281087478931
    fell: false
    fall_time_s: .nan
    x_fall_m: 119.18051467956134
    speed_m_s: 1.194775414559777
    cadence_steps_per_min: 106.25986731335918
    step_length_m: 0.6746340522163824
    d_steady: 0.014543873495904427
    sim_s: 100.0
    error: ''
    max_turn_deg: 3.5270513007717557
    switch_at_s: .nan
  rejected_by_check: 79
  check_ensemble: 4
  started_from: 'start: the control section of the previous target_100_0.70 on the
    re-derived self_selected body (the previous set''s spinal parameters and gains
    no longer match it)'
  sigma0: 0.05
  target:
    cadence_steps_per_min: 100.0
    step_length_m: 0.7
  sagittal: false
  switch_in: null
  written: '2026-12-17T14:56:39.221570+00:00'
  note: 'misses the cadence margin: 103.0 steps/min in its 20 s evaluation (target
    100, margin 2); speed inside (1.187 m/s, target 1.167); kept as a basis point
    of the library for the gait it walks'
  why_again: '2026-12-17: re-optimized for the re-derived self_selected body after
    the propulsion solve and the gait measures stopped depending on the CPU''s BLAS
    kernels (docs/OPTIMIZATION.md, ''Re-derived on 2026-12-17'')'
  rechecked:
  - date: '2026-12-24'
    why: 'fidelity (issue 21): the original''s penalty contact (its friction curve
      read from the compiled model), a 0.5 ms tick with the original''s reflex delays,
      the original''s stance-chain trunk, the push at the trunk frame, the realized
      joint acceleration; found on the body before these changes'
    code_version: 0531da4-dirty
    previous_measures:
      cost: 252.99033698931726
      fell: false
      fall_time_s: .nan
      x_fall_m: 23.450669920077996
      speed_m_s: 1.1865566515900787
      cadence_steps_per_min: 102.99033698931727
      step_length_m: 0.6912629007397976
      d_steady: 0.9356034532121396
      sim_s: 20.0
      wall_s: 0.6288489209998716
      error: ''
      max_turn_deg: 12.131493020336857
      switch_at_s: .nan
    previous_check:
      cost: 500.02081101590744
      fell: false
      fall_time_s: .nan
      x_fall_m: 116.95849675255089
      speed_m_s: 1.145855650759224
      cadence_steps_per_min: 102.33386387374439
      step_length_m: 0.6718337062927303
      d_steady: 0.993762102213106
      sim_s: 100.0
      wall_s: 3.4634996299998875
      error: ''
      max_turn_deg: 14.040304109647456
      switch_at_s: .nan
spinal:
  basis_stim_HAB: 0.021894084262562404
  basis_stim_HAD: 0.01327588568119195
  basis_stim_HFL: 0.009165561482093377
  basis_stim_GLU: 0.003386358692734348
  basis_stim_HAM: 0.05084214970620213
  basis_stim_RF: 0.013320903449142135
  basis_stim_VAS: 0.05751961964337973
  basis_stim_BFSH: 0.005200836215848558
  basis_stim_GAS: 0.00013408610654888143
  basis_stim_SOL: 0.0015006575227132321
  basis_stim_TA: 0.015862734013324702
  cl_gain_GLU: 0.0006850445609676287
  cl_gain_VAS: 0.0008178284725908158
  cl_gain_SOL: 2.8550297037887783e-06
  cl_lat_gain_HAB: 1.6754222023874237e-05
  pko_gain_HAM: 4.441777147929809e-05
  pko_lBFSH_offset_VAS: 4.616494674247011
  pko_gain_VAS: 0.10744047049085376
  pko_lBFSH_offset_BFSH: 3.3394405061053263
  pko_gain_BFSH: 0.7037128893847304
  pko_gain_GAS: 0.0015941908907903834
  fmch_gain_RF: 3.463170136747982
  fmch_gain_HAM: 0.1966794281779439
  lat_trunk_kp_HAB: 4.435675077144969
  lat_trunk_kd_HAB: 0.45618886919553514
  lat_trunk_kp_HAD: 0.5655358561832096
  lat_trunk_kd_HAD: 0.27372209003316766
gains:
  cd_early: 0.562884894607902
  cv_early: 0.06523125058243244
  cd_lat_early: 0.020725815709501456
  cv_lat_early: 0.24663097088423852
  cd_late: 1.368712791319518
  cv_late: 0.20478253600375304
  cd_lat_late: 0.011456682820001078
  cv_lat_late: 0.35565442438044104
control:
  initial_speed_m_s: 1.2044315034471138
  swing_duration_s: 0.6524287151041346
  propulsion_m_s2: 0.6072861890209081
  stance_hip_reference_rad: 2.98240296813233
  late_swing_hip_target_rad: 2.5144608585960584
  late_swing_knee_target_rad: 6.281234390508998
  swing_ankle_target_rad: 2.8649324927302633
  early_swing_hip_target_rad: 4.692831897298965
  early_swing_knee_target_rad: 2.6181280627790238
library: self_selected.library.csv
