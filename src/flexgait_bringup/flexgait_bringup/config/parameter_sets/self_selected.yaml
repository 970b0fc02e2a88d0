# flexgait walking parameter set (flexgait_bringup.parameter_set)
name: self_selected
library: self_selected.library.csv   # the gait library of this body (flexgait library build)
provenance:
  what: 'the self-selected walking set: all 43 parameters (27 spinal, 8 balance gains,
    8 control) plus the initial speed, found by CMA-ES on eq. 14 (20 s walks)'
  how:
  - 'run 1: flexgait optimize --stage self-selected --from reference --sigma 0.05
    --seed 1 --workers 2 (60 generations, 900 evaluations, 470 s; with an earlier
    training of the force network)'
  - 'run 2: flexgait optimize --stage self-selected --from <run 1 best> --sigma 0.03
    --seed 2 --workers 2; this set is the best of generation 45 (675 evaluations,
    734 s of evaluation on 2 cores)'
  population: 15
  cores: 2
  cost_eq14_20s: 501.66287422847967
  measures_20s:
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
  walk_100s:
    fell: false
    duration_s: 100.0
    distance_m: 99.40611616333543
    cadence_steps_per_min: 108.43373493975895
    step_length_m: 0.5900160937503443
    speed_m_s: 1.028044831671744
  code_version_at_check: 54099a1
  note: a later generation of run 2 had a lower cost but walks in a circle (net distance
    -25 m in 100 s); this one walks straight
  written: '2026-12-13T18:53:53.330000+00:00'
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
  initial_speed_m_s: 1.2388036808990204
  swing_duration_s: 0.610039102982832
  propulsion_m_s2: 0.7066992048179
  stance_hip_reference_rad: 3.0167802746265395
  late_swing_hip_target_rad: 3.149331335720946
  late_swing_knee_target_rad: 6.283298855587481
  swing_ankle_target_rad: 2.931215716290951
  early_swing_hip_target_rad: 4.247741451046474
  early_swing_knee_target_rad: 3.156384277122474
