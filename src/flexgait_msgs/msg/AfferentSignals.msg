# Sensor signals of the body, published by the plant on /afferent: what the spinal cord
# (afferent pathway) and the supraspinal layer (ascending pathway) receive. Each receiver applies
# its pathway's conduction delay to the stamps (see docs/DELAYS.md).
#
# Batches: one message carries n_samples consecutive samples taken every sample_period_s,
# the first at header.stamp (simulated time, /clock). Arrays are row-major:
# [sample][channel], i.e. element (k, i) is at k * n_channels + i.
#
# Channel order: muscles and joints in the order declared by the model parameter file
# (the models folder of flexgait_sim); layout_id identifies that order (a hash of the names) and
# receivers refuse a layout they do not know.
# Joint angles are the model's internal (Geyer) angles: hip pi = straight, larger = extended;
# hip roll 0 = neutral, positive = abduction (both legs); knee pi = straight; ankle pi/2 =
# neutral, larger = plantarflexed.
# Frames: world, x forward, y left, z up (MuJoCo convention).

std_msgs/Header header
string layout_id
float64 sample_period_s
uint32 n_samples

# per muscle (n_muscles channels)
float64[] muscle_length_m              # contractile-element length l_ce [m]  (spindle)
float64[] muscle_velocity_m_s          # contractile-element velocity v_ce, lengthening > 0 [m/s] (spindle)
float64[] muscle_force_n               # tendon force F_MTU [N] (Golgi tendon organ)
# per joint (n_joints channels)
float64[] joint_angle_rad              # internal angle [rad]
float64[] joint_velocity_rad_s         # [rad/s]
float64[] joint_acceleration_rad_s2    # over the last step [rad/s^2]
# per foot (2 channels: left, right)
uint8[] foot_contact                   # 1 when any contact sphere of the foot touches the ground
float64[] foot_load_n                  # vertical ground reaction force [N]
# trunk (vestibular and visual estimates)
float64[] trunk_position_m             # trunk reference point, 3 per sample [m]
float64[] trunk_orientation            # unit quaternion w, x, y, z, 4 per sample
float64[] trunk_velocity_m_s           # linear velocity of the trunk reference point, 3 per sample [m/s]
float64[] trunk_angular_velocity_rad_s # in the world frame, 3 per sample [rad/s]
# whole body
float64[] center_of_mass_m             # 3 per sample [m]
float64[] center_of_pressure_m         # 3 per sample [m]; NaN while no foot touches the ground
