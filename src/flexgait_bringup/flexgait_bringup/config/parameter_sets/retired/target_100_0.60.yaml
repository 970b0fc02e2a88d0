# flexgait walking parameter set (flexgait_bringup.parameter_set)
name: target_100_0.60
provenance:
  stage: target
  cost: 259.6746055682517
  measures:
    cost: 500.22094516778174
    fell: false
    fall_time_s: .nan
    x_fall_m: 23.92881899272627
    speed_m_s: 1.2209451677817447
    cadence_steps_per_min: 115.04293909644173
    step_length_m: 0.6367771081151951
    d_steady: 0.5321895509672417
    sim_s: 20.0
    error: ''
    max_turn_deg: 5.874662512640486
    switch_at_s: .nan
  seed: 42
  evaluations: 400
  generations: 40
  wall_s: 128.7229773959989
  cores: 2
  backend: local
  code_version: e2da484
  check:
    cost: 500.22020932894605
    fell: false
    fall_time_s: .nan
    x_fall_m: 121.05140092088794
    speed_m_s: 1.2202093289460672
    cadence_steps_per_min: 114.94163688944053
    step_length_m: 0.6369542118769838
    d_steady: 0.6053117054234959
    sim_s: 100.0
    error: ''
    max_turn_deg: 6.391053256657215
    switch_at_s: .nan
  rejected_by_check: 15
  check_ensemble: 4
  started_from: self_selected with swing_duration_s set to 0.64 s (the 2026-12-17
    swing-duration sweep, docs/OPTIMIZATION.md)
  sigma0: 0.05
  target:
    cadence_steps_per_min: 100.0
    step_length_m: 0.6
  sagittal: false
  switch_in: null
  written: '2026-12-17T20:22:34.004370+00:00'
  rechecked:
  - date: '2026-12-24'
    why: 'fidelity (issue 21): the original''s penalty contact (its friction curve
      read from the compiled model), a 0.5 ms tick with the original''s reflex delays,
      the original''s stance-chain trunk, the push at the trunk frame, the realized
      joint acceleration; found on the body before these changes'
    code_version: 0531da4-dirty
    previous_measures:
      cost: 259.6746055682517
      fell: false
      fall_time_s: .nan
      x_fall_m: 21.21882546752572
      speed_m_s: 0.9814179156192678
      cadence_steps_per_min: 109.67460556825169
      step_length_m: 0.5369071047218059
      d_steady: 1.3792896057534145
      sim_s: 20.0
      wall_s: 0.956196044000535
      error: ''
      max_turn_deg: 14.779718239897905
      switch_at_s: .nan
    previous_check:
      cost: 500.283155165111
      fell: false
      fall_time_s: .nan
      x_fall_m: 121.72229450356765
      speed_m_s: 1.2831551651109827
      cadence_steps_per_min: 112.10400275511397
      step_length_m: 0.6867668237934248
      d_steady: 0.3621667807670363
      sim_s: 100.0
      wall_s: 3.8646473419976246
      error: ''
      max_turn_deg: 14.779718239897905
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
  initial_speed_m_s: 1.2125520873845947
  swing_duration_s: 0.5729491484499575
  propulsion_m_s2: 0.6437412829100512
  stance_hip_reference_rad: 3.049811424337085
  late_swing_hip_target_rad: 3.2115519571981888
  late_swing_knee_target_rad: 6.283362122686228
  swing_ankle_target_rad: 2.5143368500234535
  early_swing_hip_target_rad: 4.247237726649849
  early_swing_knee_target_rad: 3.1825764378836814
library: self_selected.library.csv
