# Constant stimulation pattern (both legs) with which the 3D body stands.
# Written by `python -m flexgait_sim.standing --search`.
stimulation:
  HAB: 0.02986883893551349
  HAD: 0.00525509039403202
  HFL: 0.006147535041530453
  GLU: 0.07583201546857805
  HAM: 0.909574938988808
  RF: 0.015839974405914527
  VAS: 0.3720588409571501
  BFSH: 0.0050213056133332915
  GAS: 0.00546530775848407
  SOL: 0.012512498103164571
  TA: 0.030962699478988425
posture_deg:
  hip_flex: 177.5991297025151
  hip_abd: 0.0
  knee: 172.40916398100572
  ankle: 75.08819823690722
found_by: CMA-ES (pycma), seed 2, 4400 evaluations, 412 s
standing_time_s: 6.0
mean_trunk_drop_m: 0.07308743548365224
duration_s: 6.0
