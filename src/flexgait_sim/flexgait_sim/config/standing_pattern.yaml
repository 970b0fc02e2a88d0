# Constant stimulation pattern (both legs) with which the 3D body stands.
# Written by `python -m flexgait_sim.standing --search`.
stimulation:
  HAB: 0.02851889220529187
  HAD: 0.10386625889133154
  HFL: 0.00291588764660027
  GLU: 0.16102713141585
  HAM: 0.5617970214984583
  RF: 0.2755672317700237
  VAS: 0.23623951718370553
  BFSH: 0.027362461372194332
  GAS: 0.0060073488987365375
  SOL: 0.02388203389729009
  TA: 0.3572042918177384
posture_deg:
  hip_flex: 178.07093696004117
  hip_abd: 0.0
  knee: 174.99091055010678
  ankle: 76.51504295698832
found_by: CMA-ES (pycma), seed 1, 2750 evaluations, 313 s
standing_time_s: 6.2490000000000006
mean_trunk_drop_m: 0.05391478511608182
duration_s: 10.0
