# The eight high-level control parameters of Ramadan, Meischein & Reimann (2022), section 3,
# plus the initial walking speed (used once, at t = 0; not a control parameter).
#
# Angle convention: the original model's "raw" target values, kept so that library files,
# interpolation (paper appendix A2) and published parameter vectors carry over unchanged:
#   *_hip_target_rad  = desired world thigh flexion angle (positive forward) + pi
#   *_knee_target_rad = desired internal knee angle (pi = straight) + pi, clipped to [0, pi] after -pi
#   swing_ankle_target_rad = desired internal ankle angle (pi/2 = neutral, larger = plantarflexed) + pi
# stance_hip_reference_rad is an internal hip angle (pi = straight, larger = extended).
# Field order follows the columns of the basis-point library CSV.

float64 initial_speed_m_s           # v_init, forward speed the initial push establishes [m/s]
float64 swing_duration_s            # T_sw, total planned swing time (early swing lasts 0.6 T_sw) [s]
float64 propulsion_m_s2             # a_x, desired forward trunk acceleration during stance [m/s^2]
float64 stance_hip_reference_rad    # theta0, stance hip reference for the FMCH reflex [rad]
float64 late_swing_hip_target_rad   # Target13 hip (raw) [rad]
float64 late_swing_knee_target_rad  # Target13 knee (raw; 2 pi = straight) [rad]
float64 swing_ankle_target_rad      # Target ankle (raw), the same for early and late swing [rad]
float64 early_swing_hip_target_rad  # Target02 hip (raw) [rad]
float64 early_swing_knee_target_rad # Target02 knee (raw) [rad]
