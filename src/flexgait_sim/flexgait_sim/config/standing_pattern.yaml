# Constant stimulation pattern (both legs) with which the 3D body stands.
# Written by `python -m flexgait_sim.standing --search`.
stimulation:
  HAB: 0.007107302223063833
  HAD: 0.03539031238152272
  HFL: 0.0031482629909439027
  GLU: 0.948144222543275
  HAM: 0.06463778292473579
  RF: 0.0011258155175997327
  VAS: 0.9998522328665205
  BFSH: 0.01118246566229414
  GAS: 0.02767142124866082
  SOL: 0.0374037550701449
  TA: 0.026327103196047495
posture_deg:
  hip_flex: 178.73824512076817
  hip_abd: 0.0
  knee: 174.13168082421257
  ankle: 79.04731888785078
found_by: CMA-ES (pycma), seed 1, 1650 evaluations, 198 s
standing_time_s: 5.23
mean_trunk_drop_m: 0.03410596654790341
duration_s: 6.0
