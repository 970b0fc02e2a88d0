# Descending commands of the supraspinal planner to the spinal cord, on /descending.
# The spinal cord applies the sample stamped t at t + the descending conduction delay.
# Batches: n_samples samples every sample_period_s from header.stamp; row-major [sample][channel];
# muscle order identified by layout_id (see AfferentSignals).

uint8 PHASE_STANCE = 0
uint8 PHASE_EARLY_SWING = 1
uint8 PHASE_LATE_SWING = 2

std_msgs/Header header
string layout_id
float64 sample_period_s
uint32 n_samples
float64[] threshold_m                  # stretch-reflex threshold lambda per muscle [m] (paper eq. 8: u = -lambda)
float64[] threshold_rate_m_s           # d lambda / dt per muscle [m/s]
float64[] stance_hip_reference_rad     # FMCH reference theta0 per leg (left, right), internal hip angle [rad]
uint8[] leg_phase                      # per leg (left, right): PHASE_*
