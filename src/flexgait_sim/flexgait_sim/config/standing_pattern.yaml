# Constant stimulation pattern (both legs) with which the 3D body stands.
# Written by `python -m flexgait_sim.standing --search`.
stimulation:
  HAB: 0.01733069253003938
  HAD: 0.037740129749554915
  HFL: 0.014947706622215203
  GLU: 0.1943146201507088
  HAM: 0.9951273880382154
  RF: 0.02665327475740867
  VAS: 0.6490043718849486
  BFSH: 0.09351209530997516
  GAS: 0.004888893699254335
  SOL: 0.0594626377192586
  TA: 0.011382804058310218
posture_deg:
  hip_flex: 179.70233451352482
  hip_abd: 0.0
  knee: 174.49772050146282
  ankle: 84.47412039157979
found_by: CMA-ES (pycma), seed 2, 4400 evaluations, 338 s
standing_time_s: 6.0
mean_trunk_drop_m: 0.05332223754634855
duration_s: 6.0
