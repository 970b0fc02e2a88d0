# flexgait walking parameter set (flexgait_bringup.parameter_set)
name: target_120_0.70
provenance:
  stage: target
  cost: 255.35858493852393
  measures:
    cost: 500.0529191272264
    fell: false
    fall_time_s: .nan
    x_fall_m: 26.367011576246355
    speed_m_s: 1.3470808727736117
    cadence_steps_per_min: 115.81490168833533
    step_length_m: 0.6978795577094311
    d_steady: 0.6661329555849277
    sim_s: 20.0
    error: ''
    max_turn_deg: 7.334007827360377
    switch_at_s: .nan
  seed: 41
  evaluations: 400
  generations: 40
  wall_s: 160.18040628500603
  cores: 2
  backend: local
  code_version: e2da484
  check:
    cost: 500.04629517831154
    fell: false
    fall_time_s: .nan
    x_fall_m: 133.760926954928
    speed_m_s: 1.353704821688452
    cadence_steps_per_min: 115.74495826525535
    step_length_m: 0.7017350087523307
    d_steady: 0.046480201205029145
    sim_s: 100.0
    error: ''
    max_turn_deg: 7.36269835189807
    switch_at_s: .nan
  rejected_by_check: 38
  check_ensemble: 4
  started_from: self_selected with swing_duration_s set to 0.58 s (the 2026-12-17
    swing-duration sweep, docs/OPTIMIZATION.md)
  sigma0: 0.05
  target:
    cadence_steps_per_min: 120.0
    step_length_m: 0.7
  sagittal: false
  switch_in: null
  written: '2026-12-17T20:18:24.503136+00:00'
  rechecked:
  - date: '2026-12-24'
    why: 'fidelity (issue 21): the original''s penalty contact (its friction curve
      read from the compiled model), a 0.5 ms tick with the original''s reflex delays,
      the original''s stance-chain trunk, the push at the trunk frame, the realized
      joint acceleration; found on the body before these changes'
    code_version: 0531da4-dirty
    previous_measures:
      cost: 255.35858493852393
      fell: false
      fall_time_s: .nan
      x_fall_m: 27.14153134277476
      speed_m_s: 1.3863997718308163
      cadence_steps_per_min: 114.64141506147607
      step_length_m: 0.7256015312201254
      d_steady: 0.6157422282177067
      sim_s: 20.0
      wall_s: 1.031779610999365
      error: ''
      max_turn_deg: 9.420188110195243
      switch_at_s: .nan
    previous_check:
      cost: 500.0207372193686
      fell: false
      fall_time_s: .nan
      x_fall_m: 138.52909808309673
      speed_m_s: 1.3792627806314117
      cadence_steps_per_min: 115.35181617363348
      step_length_m: 0.7174205797793116
      d_steady: 1.6776614786978683
      sim_s: 100.0
      wall_s: 3.7844619030001923
      error: ''
      max_turn_deg: 9.420188110195243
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
  initial_speed_m_s: 1.2353130398881937
  swing_duration_s: 0.5670664647227616
  propulsion_m_s2: 0.7278073943741602
  stance_hip_reference_rad: 3.0040824490187052
  late_swing_hip_target_rad: 3.294824295730688
  late_swing_knee_target_rad: 6.283237190164409
  swing_ankle_target_rad: 2.705011211027758
  early_swing_hip_target_rad: 4.227715864674559
  early_swing_knee_target_rad: 3.011353933129526
library: self_selected.library.csv
