# flexgait walking parameter set (flexgait_bringup.parameter_set)
name: self_selected
provenance:
  what: 'row 66 of the original model''s basis library (dataset.mat of the authors''
    repository, recorded there at 105.6 steps/min, 0.851 m) with the original''s reference
    spinal parameters and gains (assign_parameters.m): the original''s own parameters,
    unchanged; the basis gait nearest the paper''s self-selected gait (101 steps/min,
    0.86 m) among those that walk here'
  why: '2026-12-24: the body''s trunk got the original''s mass centre and roll inertia
    (docs/FIDELITY.md); every set optimized on the previous body fell or lost its
    meaning (parameter_sets/retired/README.md)'
  how:
  - 'flexgait experiment transfer --library original --duration 100 --write-library
    self_selected.library.csv: row 66 walks 100 s'
  - 'its initial speed x (1 -0.5 %, -0.3 %, -0.1 %, +0.1 %, +0.3 %, +0.5 %): 6 of
    6 walk 100 s'
  - '2026-12-24, with the authors'' force-sharing network as the default: row 66 walks
    100 s in the transfer again, and 7 of 7 starts (initial speed x 1, 0.995-1.005)
    walk 100 s (python -m flexgait_bringup.experiments.start_ensemble self_selected
    --duration 100 --members 7 --low 0.995)'
  - '2026-12-24, with no efferent delay: row 66 walks 100 s in the transfer, and 7
    of 7 starts walk 100 s (the same ensemble)'
  stage: self-selected
  source_row: 66
  written: '2026-12-24T20:56:01.046968+00:00'
  measures_20s:
    cost: 502.79704998623436
    fell: false
    fall_time_s: .nan
    x_fall_m: 29.356939181911383
    speed_m_s: 1.4625408723683309
    cadence_steps_per_min: 102.96735604857336
    step_length_m: 0.8522356571018868
    d_steady: 2.7970499862343727
    sim_s: 20.0
    error: ''
    max_turn_deg: 4.215013349830658
    switch_at_s: .nan
  check:
    cost: 502.4716314377989
    fell: false
    fall_time_s: .nan
    x_fall_m: 142.7042415047772
    speed_m_s: 1.4732597902773168
    cadence_steps_per_min: 102.66679551898127
    step_length_m: 0.8609949007349336
    d_steady: 2.4716314377989073
    sim_s: 100.0
    error: ''
    max_turn_deg: 26.61737737042532
    switch_at_s: .nan
  rechecked:
  - date: '2026-12-25'
    why: 'force-sharing kernel: vectorizable tanh series and fixed-order halving-tree
      sums (4ac0855); the same network to rounding, trajectories differ in the last
      bits'
    code_version: 4ac0855-dirty
    previous_measures_20s:
      cost: 502.05569014653025
      fell: false
      fall_time_s: .nan
      x_fall_m: 29.355436616082947
      speed_m_s: 1.4621586106715556
      cadence_steps_per_min: 103.16285857124393
      step_length_m: 0.8503982717744063
      d_steady: 2.0556901465302406
      sim_s: 20.0
      error: ''
      max_turn_deg: 4.44914416028013
      switch_at_s: .nan
    previous_check:
      cost: 502.6076663596807
      fell: false
      fall_time_s: .nan
      x_fall_m: 145.8755736533504
      speed_m_s: 1.4648032546526735
      cadence_steps_per_min: 102.7529730101576
      step_length_m: 0.855334816156339
      d_steady: 2.6076663596807004
      sim_s: 100.0
      error: ''
      max_turn_deg: 12.005892680044962
      switch_at_s: .nan
  - date: '2026-12-24'
    why: the efferent link has no delay (as the original), the cord's spindle, joint
      and trunk afferents two ticks; every reflex loop's total unchanged, the planner's
      loop 1 ms instead of 1.5 (docs/DELAYS.md)
    code_version: 343f1d8-dirty
    previous_measures_20s:
      cost: 502.59578597428305
      fell: false
      fall_time_s: .nan
      x_fall_m: 29.38204990767415
      speed_m_s: 1.4615315177775483
      cadence_steps_per_min: 102.75047206654571
      step_length_m: 0.8534451404744864
      d_steady: 2.5957859742830256
      sim_s: 20.0
      error: ''
      max_turn_deg: 5.554608818102891
      switch_at_s: .nan
    previous_check:
      cost: 501.3763303038522
      fell: false
      fall_time_s: .nan
      x_fall_m: 144.39650620510432
      speed_m_s: 1.4647994266921995
      cadence_steps_per_min: 102.75415224697146
      step_length_m: 0.8553227648678533
      d_steady: 1.376330303852241
      sim_s: 100.0
      error: ''
      max_turn_deg: 15.445444951579557
      switch_at_s: .nan
  - date: '2026-12-24'
    why: the planner's default force-sharing network is now the authors' (their published
      weights, with which the original was tuned; docs/FIDELITY.md)
    code_version: f9170de-dirty
    previous_measures_20s:
      cost: 502.4608595523148
      fell: false
      fall_time_s: .nan
      x_fall_m: 29.019951137223032
      speed_m_s: 1.45202390373604
      cadence_steps_per_min: 103.15459713232384
      step_length_m: 0.8445715134964412
      d_steady: 2.4608595523147807
      sim_s: 20.0
      error: ''
      max_turn_deg: 8.341975400416477
      switch_at_s: .nan
    previous_check:
      cost: 502.92867973429196
      fell: false
      fall_time_s: .nan
      x_fall_m: 142.89691766357348
      speed_m_s: 1.441498948013504
      cadence_steps_per_min: 102.8699605982496
      step_length_m: 0.8407696122154626
      d_steady: 2.9286797342919892
      sim_s: 100.0
      error: ''
      max_turn_deg: 21.121420143852063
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
  initial_speed_m_s: 1.3563794975304395
  swing_duration_s: 0.65
  propulsion_m_s2: 0.31243539728997444
  stance_hip_reference_rad: 2.8976436492499267
  late_swing_hip_target_rad: 2.958349121869176
  late_swing_knee_target_rad: 6.283185307179586
  swing_ankle_target_rad: 2.4
  early_swing_hip_target_rad: 4.227479050783643
  early_swing_knee_target_rad: 3.505994588753822
library: own.library.csv
library_method: simplex
