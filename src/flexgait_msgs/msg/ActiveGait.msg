# The control-parameter set in force, latched (transient-local) on /gait/active.

std_msgs/Header header          # stamp: simulated time at which this set took effect
ControlParameters parameters
string source                   # "default", "library:<file> target", "explicit", "file:<path>"
float64 target_cadence_steps_per_min   # NaN when the set was given explicitly
float64 target_step_length_m           # NaN when the set was given explicitly
int32[] neighbour_rows                 # library rows used for interpolation (0-based), empty otherwise
uint32 command_id                      # the command that caused it (0 = start-up default)
