# flexgait walking parameter set (flexgait_bringup.parameter_set)
name: target_115_0.75
library: self_selected.library.csv   # the gait library of this body (flexgait library build)
provenance:
  what: 'target gait 115 steps/min, 0.75 m: the 8 control parameters and v_init of
    self_selected re-optimized by CMA-ES on eq. 15 (20 s walks), spinal parameters
    and gains frozen; accepted only if it also walks 100 s without falling and within
    45 deg of +x (the ''check'' entry)'
  how: flexgait optimize --stage target --cadence 115 --step-length 0.75 --from self_selected
    --generations 150 --sigma 0.1 --workers 2 --seed 3 --target-cost 127 (docs/OPTIMIZATION.md)
  code_version_note: code_version is the commit checked out at the run's last save;
    test_shipped_sets.py reproduces the 20 s evaluation bit for bit at the commit
    that ships it
  cores: 2
  written: '2026-12-13T19:27:28.791228+00:00'
  stage: target
  cost: 126.76163220182872
  measures:
    cost: 126.76163220182872
    fell: false
    fall_time_s: .nan
    x_fall_m: 27.217857259036695
    speed_m_s: 1.4270275875193708
    cadence_steps_per_min: 113.0977487679301
    step_length_m: 0.7570588821078378
    d_steady: 1.761632201828717
    sim_s: 20.0
    wall_s: 1.591788937000274
    error: ''
    max_turn_deg: 18.870241269805625
  seed: 3
  evaluations: 780
  generations: 78
  wall_s: 676.8499870689984
  backend: local
  code_version: c23fa07
  check:
    cost: 500.0222673834784
    fell: false
    fall_time_s: .nan
    x_fall_m: 135.5478440475586
    speed_m_s: 1.4152326165216218
    cadence_steps_per_min: 111.60580150656928
    step_length_m: 0.7608381987767827
    d_steady: 2.5542219449513324
    sim_s: 100.0
    wall_s: 8.503642486999524
    error: ''
    max_turn_deg: 27.272868304626122
  rejected_by_check: 50
  started_from: self_selected
  sigma0: 0.1
  target:
    cadence_steps_per_min: 115.0
    step_length_m: 0.75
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
  initial_speed_m_s: 1.118643607500678
  swing_duration_s: 0.5963818184105084
  propulsion_m_s2: 1.1652999371507615
  stance_hip_reference_rad: 2.8772348343386307
  late_swing_hip_target_rad: 2.691892483382379
  late_swing_knee_target_rad: 6.281792258631886
  swing_ankle_target_rad: 3.675056492462199
  early_swing_hip_target_rad: 4.557236734806251
  early_swing_knee_target_rad: 2.854287646597225
