# flexgait walking parameter set (flexgait_bringup.parameter_set)
name: switch_in_rest_108_0.67
provenance:
  stage: target
  cost: 252.75509358100823
  measures:
    cost: 500.04558414827284
    fell: false
    fall_time_s: .nan
    x_fall_m: 34.29949699092397
    speed_m_s: 1.1604158517271832
    cadence_steps_per_min: 111.95581519318961
    step_length_m: 0.6218966918644379
    d_steady: 0.06559969417776498
    sim_s: 160.0
    error: ''
    max_turn_deg: 4.348292415639716
    switch_at_s: 9.0
  seed: 31
  evaluations: 250
  generations: 25
  wall_s: 535.0226718580002
  cores: 2
  backend: local
  code_version: 5652a1c-dirty (the working tree added --check-ensemble, committed
    with this set)
  check:
    cost: 500.04542674612674
    fell: false
    fall_time_s: .nan
    x_fall_m: 141.79180594024243
    speed_m_s: 1.1605732538732818
    cadence_steps_per_min: 111.96491835779263
    step_length_m: 0.6219304783474657
    d_steady: 0.16256528289838007
    sim_s: 560.0
    error: ''
    max_turn_deg: 4.999719671127534
    switch_at_s: 21.0
  rejected_by_check: 3
  check_ensemble: 0
  started_from: self_selected (re-derived 2026-12-17)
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
  written: '2026-12-17T15:07:58.512869+00:00'
  note: 'misses the cadence margin: 110.8 steps/min in its worst run (target 108,
    margin 2); speed inside in every run (1.201 m/s at worst, target 1.206); walks
    100 s from rest and after each of its four training switches; kept as a basis
    point of the library for the gait it walks'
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
      cost: 252.75509358100823
      fell: false
      fall_time_s: .nan
      x_fall_m: 34.031622567001946
      speed_m_s: 1.201027006283451
      cadence_steps_per_min: 110.75509358100824
      step_length_m: 0.6506393344726842
      d_steady: 0.5271512580237566
      sim_s: 160.0
      wall_s: 4.306524402999912
      error: ''
      max_turn_deg: 22.29488365576715
      switch_at_s: 9.0
    previous_check:
      cost: 500.0287103094737
      fell: false
      fall_time_s: .nan
      x_fall_m: 117.59577057795583
      speed_m_s: 1.2347103094736993
      cadence_steps_per_min: 110.90853800426297
      step_length_m: 0.6679613661986462
      d_steady: 0.402184584197836
      sim_s: 560.0
      wall_s: 17.47213349599997
      error: ''
      max_turn_deg: 31.576278502772723
      switch_at_s: 0.0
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
  initial_speed_m_s: 1.2576435485379878
  swing_duration_s: 0.6027266839484099
  propulsion_m_s2: 0.6395054584965935
  stance_hip_reference_rad: 3.038307449461209
  late_swing_hip_target_rad: 3.104843923308627
  late_swing_knee_target_rad: 6.283367023822628
  swing_ankle_target_rad: 3.086425299386641
  early_swing_hip_target_rad: 4.226957869662016
  early_swing_knee_target_rad: 3.1752565959820958
library: self_selected.library.csv
