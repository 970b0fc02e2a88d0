# The plant's full mechanical state, on /body_state, for recording, replay and rendering.
# Not a neural signal: nothing in the nervous system reads it.
# Batches: n_samples samples every sample_period_s from header.stamp; row-major [sample][channel].

std_msgs/Header header
string model_digest            # flexgait model digest (the run manifest names the parameter file)
float64 sample_period_s
uint32 n_samples
uint32 nq                      # MuJoCo generalized positions per sample
uint32 nv                      # MuJoCo generalized velocities per sample
float64[] qpos                 # [n_samples * nq] MuJoCo qpos of the plant model (free joint: x y z qw qx qy qz)
float64[] qvel                 # [n_samples * nv]
float64[] activation           # [n_samples * n_muscles] muscle activation A (muscle order: layout_id)
string layout_id
float64[] ground_reaction_n    # [n_samples * 6] left (x y z), right (x y z) world-frame ground reaction force [N]
uint8[] foot_contact           # [n_samples * 2] left, right
