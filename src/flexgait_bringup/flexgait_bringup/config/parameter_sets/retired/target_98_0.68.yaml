# flexgait walking parameter set (flexgait_bringup.parameter_set)
name: target_98_0.68
provenance:
  stage: target
  cost: 259.071749875857
  measures:
    cost: 500.0483029524547
    fell: false
    fall_time_s: .nan
    x_fall_m: 22.969808575517888
    speed_m_s: 1.158969619121397
    cadence_steps_per_min: 111.320001156932
    step_length_m: 0.624669209707007
    d_steady: 0.20710599261936652
    sim_s: 20.0
    error: ''
    max_turn_deg: 4.945510268064493
    switch_at_s: .nan
  seed: 43
  evaluations: 400
  generations: 40
  wall_s: 149.3745865810124
  cores: 2
  backend: local
  code_version: e2da484
  check:
    cost: 500.0463930954199
    fell: false
    fall_time_s: .nan
    x_fall_m: 115.40653291078934
    speed_m_s: 1.1570597620865681
    cadence_steps_per_min: 111.10345180080134
    step_length_m: 0.6248553451756336
    d_steady: 0.035977003448668526
    sim_s: 100.0
    error: ''
    max_turn_deg: 5.115884713190128
    switch_at_s: .nan
  rejected_by_check: 39
  check_ensemble: 4
  started_from: target_100_0.70 (re-derived 2026-12-17)
  sigma0: 0.05
  target:
    cadence_steps_per_min: 98.0
    step_length_m: 0.68
  sagittal: false
  switch_in: null
  written: '2026-12-17T20:28:44.999128+00:00'
  rechecked:
  - date: '2026-12-24'
    why: 'fidelity (issue 21): the original''s penalty contact (its friction curve
      read from the compiled model), a 0.5 ms tick with the original''s reflex delays,
      the original''s stance-chain trunk, the push at the trunk frame, the realized
      joint acceleration; found on the body before these changes'
    code_version: 0531da4-dirty
    previous_measures:
      cost: 259.071749875857
      fell: false
      fall_time_s: .nan
      x_fall_m: 23.652541968230196
      speed_m_s: 1.115090738829044
      cadence_steps_per_min: 107.07174987585702
      step_length_m: 0.624865516882981
      d_steady: 1.0659198192487795
      sim_s: 20.0
      wall_s: 0.7260413240001071
      error: ''
      max_turn_deg: 9.196350125603571
      switch_at_s: .nan
    previous_check:
      cost: 500.08480400655816
      fell: false
      fall_time_s: .nan
      x_fall_m: 118.75156950843885
      speed_m_s: 1.1954706732248221
      cadence_steps_per_min: 107.4862600555724
      step_length_m: 0.6673247385889554
      d_steady: 1.267645914095602
      sim_s: 100.0
      wall_s: 4.272337963000609
      error: ''
      max_turn_deg: 20.745243026682306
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
  initial_speed_m_s: 1.1967373492139315
  swing_duration_s: 0.6111737983485365
  propulsion_m_s2: 0.6935415833279687
  stance_hip_reference_rad: 2.9917489979566914
  late_swing_hip_target_rad: 2.8288220068017296
  late_swing_knee_target_rad: 6.281256166068556
  swing_ankle_target_rad: 3.1237559860273123
  early_swing_hip_target_rad: 4.519061979503886
  early_swing_knee_target_rad: 3.2071902609222365
library: self_selected.library.csv
