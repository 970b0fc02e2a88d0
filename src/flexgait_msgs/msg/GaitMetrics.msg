# Gait measures, on /gait/metrics, published at every heel strike.

std_msgs/Header header                 # stamp: simulated time of the heel strike
uint32 step_index
uint8 leg                              # GaitEvent.LEFT / RIGHT: the leg that struck
float64 step_length_m                  # heel-to-heel distance along the heading at this double-support onset [m]
float64 step_time_s                    # since the previous heel strike of the other leg [s]
float64 cadence_steps_per_min          # 60 / step_time_s
float64 speed_m_s                      # mean forward trunk speed over this step [m/s]
float64 mean_cadence_steps_per_min     # running means over the last window_s
float64 mean_step_length_m
float64 mean_speed_m_s
float64 window_s
float64 distance_m                     # forward trunk displacement since t = 0 [m]
