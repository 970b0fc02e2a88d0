# flexgait walking parameter set (flexgait_bringup.parameter_set)
name: original_row_91
provenance:
  what: 'row 91 of the original model''s basis library (dataset.mat of the authors''
    repository, recorded there at 113.4 steps/min, 0.714 m) with the original''s reference
    spinal parameters and gains (assign_parameters.m): the original''s own parameters,
    unchanged; a second gait of the same spinal parameters and gains, 8 steps/min
    faster, to switch to'
  why: '2026-12-24: the body''s trunk got the original''s mass centre and roll inertia
    (docs/FIDELITY.md); every set optimized on the previous body fell or lost its
    meaning (parameter_sets/retired/README.md)'
  how:
  - 'flexgait experiment transfer --library original --duration 100 --write-library
    self_selected.library.csv: row 91 walks 100 s'
  - 'its initial speed x (1 -0.5 %, -0.3 %, -0.1 %, +0.1 %, +0.3 %, +0.5 %): 6 of
    6 walk 100 s'
  - '2026-12-24, with the authors'' force-sharing network as the default: row 91 walks
    100 s in the transfer again, and 7 of 7 starts (initial speed x 1, 0.995-1.005)
    walk 100 s (python -m flexgait_bringup.experiments.start_ensemble original_row_91
    --duration 100 --members 7 --low 0.995)'
  - '2026-12-24, with no efferent delay: row 91 walks 100 s in the transfer, and 7
    of 7 starts walk 100 s (the same ensemble)'
  stage: self-selected
  source_row: 91
  written: '2026-12-24T20:56:01.080348+00:00'
  measures_20s:
    cost: 501.89152787680405
    fell: false
    fall_time_s: .nan
    x_fall_m: 27.784866324697315
    speed_m_s: 1.4208585085601455
    cadence_steps_per_min: 109.22797999353257
    step_length_m: 0.7804915051862765
    d_steady: 1.8915278768040507
    sim_s: 20.0
    error: ''
    max_turn_deg: 5.373161498727943
    switch_at_s: .nan
  check:
    cost: 501.03778722772853
    fell: false
    fall_time_s: .nan
    x_fall_m: 138.8017136961312
    speed_m_s: 1.4099974518873943
    cadence_steps_per_min: 109.35876552988002
    step_length_m: 0.773599141352126
    d_steady: 1.0377872277285185
    sim_s: 100.0
    error: ''
    max_turn_deg: 12.460408800855136
    switch_at_s: .nan
  rechecked:
  - date: '2026-12-25'
    why: 'force-sharing kernel: vectorizable tanh series and fixed-order halving-tree
      sums (4ac0855); the same network to rounding, trajectories differ in the last
      bits'
    code_version: 4ac0855
    previous_measures_20s:
      cost: 501.96801078982725
      fell: false
      fall_time_s: .nan
      x_fall_m: 27.756669552027432
      speed_m_s: 1.4176233158708766
      cadence_steps_per_min: 109.31434085775051
      step_length_m: 0.7780991797127224
      d_steady: 1.9680107898272374
      sim_s: 20.0
      error: ''
      max_turn_deg: 4.95343051370003
      switch_at_s: .nan
    previous_check:
      cost: 500.887608390805
      fell: false
      fall_time_s: .nan
      x_fall_m: 140.92276594820052
      speed_m_s: 1.4163959598829958
      cadence_steps_per_min: 109.79181836491472
      step_length_m: 0.7740445404640216
      d_steady: 0.8876083908049575
      sim_s: 100.0
      error: ''
      max_turn_deg: 8.451063058001807
      switch_at_s: .nan
  - date: '2026-12-24'
    why: the efferent link has no delay (as the original), the cord's spindle, joint
      and trunk afferents two ticks; every reflex loop's total unchanged, the planner's
      loop 1 ms instead of 1.5 (docs/DELAYS.md)
    code_version: 343f1d8-dirty
    previous_measures_20s:
      cost: 501.2739870558026
      fell: false
      fall_time_s: .nan
      x_fall_m: 27.94290341430922
      speed_m_s: 1.4274123344701337
      cadence_steps_per_min: 109.23064532596752
      step_length_m: 0.7840724534092596
      d_steady: 1.2739870558025697
      sim_s: 20.0
      error: ''
      max_turn_deg: 3.8052348675337346
      switch_at_s: .nan
    previous_check:
      cost: 502.0823257182913
      fell: false
      fall_time_s: .nan
      x_fall_m: 138.75519135681535
      speed_m_s: 1.43203638404852
      cadence_steps_per_min: 108.92200002394095
      step_length_m: 0.7888414004886578
      d_steady: 2.08232571829133
      sim_s: 100.0
      error: ''
      max_turn_deg: 19.945322333916497
      switch_at_s: .nan
  - date: '2026-12-24'
    why: the planner's default force-sharing network is now the authors' (their published
      weights, with which the original was tuned; docs/FIDELITY.md)
    code_version: f9170de-dirty
    previous_measures_20s:
      cost: 501.1739222092443
      fell: false
      fall_time_s: .nan
      x_fall_m: 28.501868154706553
      speed_m_s: 1.4428819396703403
      cadence_steps_per_min: 109.30893899029037
      step_length_m: 0.7920021654213519
      d_steady: 1.1739222092443353
      sim_s: 20.0
      error: ''
      max_turn_deg: 1.4224732386180419
      switch_at_s: .nan
    previous_check:
      cost: 501.2150075343503
      fell: false
      fall_time_s: .nan
      x_fall_m: 143.72393044335865
      speed_m_s: 1.4508703866892614
      cadence_steps_per_min: 109.42093354367682
      step_length_m: 0.7955719292653232
      d_steady: 1.2150075343503475
      sim_s: 100.0
      error: ''
      max_turn_deg: 11.42415948519524
      switch_at_s: .nan
spinal:
  basis_stim_HAB: 0.008598263637539
  basis_stim_HAD: 0.002560374076028
  basis_stim_HFL: 0.001620752260236
  basis_stim_GLU: 0.010359422514029
  basis_stim_HAM: 0.030408778236257
  basis_stim_RF: 0.000201178751375
  basis_stim_VAS: 0.033382791982204
  basis_stim_BFSH: 0.002026679377026
  basis_stim_GAS: 0.006818211291121
  basis_stim_SOL: 0.001141229105197
  basis_stim_TA: 0.023766444935868
  cl_gain_GLU: 0.001030660225848
  cl_gain_VAS: 0.000609163672865
  cl_gain_SOL: 0.000154152777915
  cl_lat_gain_HAB: 0.0001112412002620313
  pko_gain_HAM: 7.0084044639e-05
  pko_lBFSH_offset_VAS: 5.080684947593116
  pko_gain_VAS: 0.09665841875031
  pko_lBFSH_offset_BFSH: 2.870300019986082
  pko_gain_BFSH: 0.812585678592052
  pko_gain_GAS: 0.000977890689071
  fmch_gain_RF: 2.201963664035377
  fmch_gain_HAM: 0.233171395293302
  lat_trunk_kp_HAB: 4.269296408336134
  lat_trunk_kd_HAB: 0.516492706663585
  lat_trunk_kp_HAD: 0.312203130963664
  lat_trunk_kd_HAD: 0.263275466881572
gains:
  cd_early: 0.371992217346335
  cv_early: 0.094042862512862
  cd_lat_early: 0.011596978802569
  cv_lat_early: 0.401925897590226
  cd_late: 0.770760424617186
  cv_late: 0.194626637917364
  cd_lat_late: 0.011596978802569
  cv_lat_late: 0.401925897590226
control:
  initial_speed_m_s: 1.3279463164918166
  swing_duration_s: 0.6392128526350385
  propulsion_m_s2: 0.15142825421683012
  stance_hip_reference_rad: 2.7860843223515026
  late_swing_hip_target_rad: 2.397766509797286
  late_swing_knee_target_rad: 6.283185307179586
  swing_ankle_target_rad: 2.3522104636953447
  early_swing_hip_target_rad: 4.280430453810181
  early_swing_knee_target_rad: 3.3880183852782153
library: own.library.csv
library_method: simplex
