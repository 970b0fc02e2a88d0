# flexgait walking parameter set (flexgait_bringup.parameter_set)
name: self_selected
provenance:
  what: 'the self-selected walking set: all 43 parameters (27 spinal, 8 balance gains,
    8 control) plus the initial speed, found by CMA-ES on eq. 14 (20 s walks), accepted
    only if the 100 s check walks for the nominal initial speed and six initial speeds
    spread over +-0.5 %'
  why_again: '2026-12-17: with the propulsion solve and the gait measures freed of
    BLAS (the same bits on every CPU, docs/TIMING.md ''From one machine to another''),
    the previous set (found on an AVX-512 machine) fell at 67.9 s in its 100 s check,
    and 6 of 11 walks of a +-0.5 % initial-speed ensemble fell or turned'
  how:
  - 'runs 1-2 (2026-12-13): the previous set, see previous_set below'
  - 'run 3: flexgait optimize --stage self-selected --from <previous set> --sigma
    0.01 --seed 11 --workers 2 --generations 25 --target-cost 501.7: best of generation
    1 (15 evaluations), walks its 100 s check, 7 of 11 ensemble walks pass'
  - 'run 4: flexgait optimize --stage self-selected --from <run 3> --sigma 0.01 --seed
    12 --workers 2 --generations 20 --check-ensemble 6 --target-cost 501.7: this set,
    best of generation 5 (75 evaluations, 82 s on 2 cores; 12 candidates refused by
    the check, 2 of them by the ensemble)'
  stage: self-selected
  population: 15
  cores: 2
  seed: 12
  sigma0: 0.01
  check_ensemble: 6
  cost_eq14_20s: 500.04299950378083
  measures_20s:
    cost: 500.04299950378083
    fell: false
    fall_time_s: .nan
    x_fall_m: 24.398705696514913
    speed_m_s: 1.2250024203598715
    cadence_steps_per_min: 109.75573478354329
    step_length_m: 0.6696702032613321
    d_steady: 0.04299950378082727
    sim_s: 20.0
    error: ''
    max_turn_deg: 4.348292415639716
    switch_at_s: .nan
  check:
    cost: 500.03722962981107
    fell: false
    fall_time_s: .nan
    x_fall_m: 122.33578510317078
    speed_m_s: 1.2267945700820573
    cadence_steps_per_min: 109.88466730042067
    step_length_m: 0.6698630119494537
    d_steady: 0.037229629811068796
    sim_s: 100.0
    error: ''
    max_turn_deg: 4.348292415639716
    switch_at_s: .nan
  code_version: 3345408-dirty (the working tree held the BLAS-free propulsion solve,
    committed as 5652a1c)
  previous_set:
    cost_eq14_20s: 501.66287422847967
    measures_20s_as_optimized:
      cost: 501.66287422847967
      fell: false
      fall_time_s: .nan
      x_fall_m: 19.058357720919357
      speed_m_s: 0.9691306053545274
      cadence_steps_per_min: 107.58478643896493
      step_length_m: 0.5404838197476938
      d_steady: 1.6628742284796625
      sim_s: 20.0
      wall_s: 1.8013641959996676
      error: ''
    how:
    - 'run 1: flexgait optimize --stage self-selected --from reference --sigma 0.05
      --seed 1 --workers 2 (60 generations, 900 evaluations, 470 s; with an earlier
      training of the force network)'
    - 'run 2: flexgait optimize --stage self-selected --from <run 1 best> --sigma
      0.03 --seed 2 --workers 2; this set is the best of generation 45 (675 evaluations,
      734 s of evaluation on 2 cores)'
    code_version_at_check: 54099a1
  written: '2026-12-17T14:48:31.785747+00:00'
  rechecked:
  - date: '2026-12-24'
    why: 'fidelity (issue 21): the original''s penalty contact (its friction curve
      read from the compiled model), a 0.5 ms tick with the original''s reflex delays,
      the original''s stance-chain trunk, the push at the trunk frame, the realized
      joint acceleration; found on the body before these changes'
    code_version: 0531da4-dirty
    previous_measures_20s:
      cost: 500.4149253999544
      fell: false
      fall_time_s: .nan
      x_fall_m: 23.975358859279957
      speed_m_s: 1.2547081216530578
      cadence_steps_per_min: 109.46891596051938
      step_length_m: 0.6877065205097541
      d_steady: 0.4149253999544019
      sim_s: 20.0
      error: ''
      max_turn_deg: 17.313344894366832
      switch_at_s: .nan
    previous_check:
      cost: 501.78229581821506
      fell: false
      fall_time_s: .nan
      x_fall_m: 121.04590072242989
      speed_m_s: 1.1896790046803132
      cadence_steps_per_min: 108.71470374940424
      step_length_m: 0.6565877275014876
      d_steady: 1.782295818215067
      sim_s: 100.0
      error: ''
      max_turn_deg: 21.61701328807723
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
  initial_speed_m_s: 1.2576435485379878
  swing_duration_s: 0.6188283797247328
  propulsion_m_s2: 0.6439349476745807
  stance_hip_reference_rad: 3.0130780850359957
  late_swing_hip_target_rad: 3.097203227784407
  late_swing_knee_target_rad: 6.28327939356248
  swing_ankle_target_rad: 2.8919280028373593
  early_swing_hip_target_rad: 4.260522341627627
  early_swing_knee_target_rad: 3.1066110952753023
library: self_selected.library.csv
