# Constant stimulation pattern (both legs) with which the 3D body stands.
# Written by `python -m flexgait_sim.standing --search`.
stimulation:
  HAB: 0.01600879040930963
  HAD: 0.06628646467354998
  HFL: 0.0010476671338587118
  GLU: 0.03817038435323918
  HAM: 0.6282346342536911
  RF: 0.32202066200025775
  VAS: 0.31057618627654354
  BFSH: 0.12443758518921764
  GAS: 0.004946396367137341
  SOL: 0.08350922864512321
  TA: 0.5440015305487641
posture_deg:
  hip_flex: 177.74019829055632
  hip_abd: 0.0
  knee: 173.29831101628955
  ankle: 88.8499568317745
found_by: CMA-ES (pycma), seed 1, 1650 evaluations, 92 s
standing_time_s: 5.884
mean_trunk_drop_m: 0.046836518028695644
duration_s: 6.0
