# flexgait walking parameter set (flexgait_bringup.parameter_set)
name: target_120_0.65
provenance:
  stage: target
  cost: 257.371572060796
  measures:
    cost: 252.9454918672899
    fell: false
    fall_time_s: .nan
    x_fall_m: 25.169221994438143
    speed_m_s: 1.3021790791453438
    cadence_steps_per_min: 117.0545081327101
    step_length_m: 0.6674731797611776
    d_steady: 0.012694380941498135
    sim_s: 20.0
    error: ''
    max_turn_deg: 6.781098132645453
    switch_at_s: .nan
  seed: 5
  evaluations: 600
  generations: 60
  wall_s: 187.25747617699608
  cores: 2
  backend: local
  code_version: 5652a1c-dirty (the working tree added --check-ensemble, committed
    with this set)
  check:
    cost: 253.04600960576892
    fell: false
    fall_time_s: .nan
    x_fall_m: 128.67635894774392
    speed_m_s: 1.3006256693393123
    cadence_steps_per_min: 116.95399039423108
    step_length_m: 0.6672499150931754
    d_steady: 0.009282791182332953
    sim_s: 100.0
    error: ''
    max_turn_deg: 6.944570149583996
    switch_at_s: .nan
  rejected_by_check: 89
  check_ensemble: 4
  started_from: self_selected (re-derived 2026-12-17)
  sigma0: 0.1
  target:
    cadence_steps_per_min: 120.0
    step_length_m: 0.65
  sagittal: false
  switch_in: null
  written: '2026-12-17T15:17:10.944588+00:00'
  note: 'misses the cadence margin: 112.6 steps/min (target 120, margin 2); speed
    inside (1.303 m/s, target 1.300), so its steps are longer than the target''s (0.694
    m); kept as a basis point of the library for the gait it walks'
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
      cost: 257.371572060796
      fell: false
      fall_time_s: .nan
      x_fall_m: 25.596947637121314
      speed_m_s: 1.3026373634325763
      cadence_steps_per_min: 112.62842793920404
      step_length_m: 0.6939477291483087
      d_steady: 2.4313906095440214
      sim_s: 20.0
      wall_s: 0.7761456489997727
      error: ''
      max_turn_deg: 8.983923219697576
      switch_at_s: .nan
    previous_check:
      cost: 256.8528289219982
      fell: false
      fall_time_s: .nan
      x_fall_m: 123.20519076984804
      speed_m_s: 1.2806327507758373
      cadence_steps_per_min: 113.1471710780018
      step_length_m: 0.6790975356651153
      d_steady: 4.646295162813026
      sim_s: 100.0
      wall_s: 3.9866855430000214
      error: ''
      max_turn_deg: 29.342677637698372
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
  initial_speed_m_s: 1.0935964741490682
  swing_duration_s: 0.5782145275253618
  propulsion_m_s2: 0.7818357905166297
  stance_hip_reference_rad: 2.9517881113556883
  late_swing_hip_target_rad: 2.8650625458507424
  late_swing_knee_target_rad: 6.282302863725418
  swing_ankle_target_rad: 2.5121541623301025
  early_swing_hip_target_rad: 4.50493796923639
  early_swing_knee_target_rad: 1.7909685452752637
library: self_selected.library.csv
