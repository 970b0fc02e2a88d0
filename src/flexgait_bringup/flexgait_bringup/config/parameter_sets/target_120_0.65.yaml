# flexgait walking parameter set (flexgait_bringup.parameter_set)
name: target_120_0.65
library: self_selected.library.csv   # the gait library of this body (flexgait library build)
provenance:
  what: 'target gait 120 steps/min, 0.65 m: the 8 control parameters and v_init of
    self_selected re-optimized by CMA-ES on eq. 15 (20 s walks), spinal parameters
    and gains frozen; accepted only if it also walks 100 s without falling and within
    45 deg of +x (the ''check'' entry)'
  how: flexgait optimize --stage target --cadence 120 --step-length 0.65 --from self_selected
    --generations 150 --sigma 0.1 --workers 2 --seed 3 --target-cost 127 (docs/OPTIMIZATION.md)
  code_version_note: code_version is the commit checked out at the run's last save;
    test_shipped_sets.py reproduces the 20 s evaluation bit for bit at the commit
    that ships it
  cores: 2
  written: '2026-12-13T20:10:37.296684+00:00'
  stage: target
  cost: 127.40921366257702
  measures:
    cost: 127.40921366257702
    fell: false
    fall_time_s: .nan
    x_fall_m: 25.830003154647308
    speed_m_s: 1.3059756423536637
    cadence_steps_per_min: 119.4423529970175
    step_length_m: 0.656036460895713
    d_steady: 2.4092136625770135
    sim_s: 20.0
    wall_s: 1.5443237960007536
    error: ''
    max_turn_deg: 5.238116952347985
  seed: 3
  evaluations: 1500
  generations: 150
  wall_s: 1499.5133111950017
  backend: local
  code_version: ef707f0
  check:
    cost: 500.0453600112451
    fell: false
    fall_time_s: .nan
    x_fall_m: 130.37274591359613
    speed_m_s: 1.254639988754862
    cadence_steps_per_min: 118.28007075614153
    step_length_m: 0.6364419537801385
    d_steady: 2.8770861107568653
    sim_s: 100.0
    wall_s: 6.742527058999258
    error: ''
    max_turn_deg: 10.474331736326025
  rejected_by_check: 25
  started_from: self_selected
  sigma0: 0.1
  target:
    cadence_steps_per_min: 120.0
    step_length_m: 0.65
  sagittal: false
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
  initial_speed_m_s: 1.0300540603378099
  swing_duration_s: 0.5379993576686343
  propulsion_m_s2: 0.4221188691054897
  stance_hip_reference_rad: 2.9396004133895506
  late_swing_hip_target_rad: 2.9608267198422906
  late_swing_knee_target_rad: 6.282769190824706
  swing_ankle_target_rad: 3.6005361814370147
  early_swing_hip_target_rad: 4.469669584157336
  early_swing_knee_target_rad: 2.8773291631857125
