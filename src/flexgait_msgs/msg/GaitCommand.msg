# An operator's request for a new gait, on /gait_command.
# The supraspinal planner answers every command on /gait_command_status and, when it accepts
# it, switches to the new control parameters at its next tick, whatever the gait phase.

uint8 MODE_TARGET = 0       # interpolate control parameters for (cadence, step_length) from the gait library
uint8 MODE_PARAMETERS = 1   # use the explicit control-parameter set in `parameters`

std_msgs/Header header      # stamp: wall or simulated time of the request (informative only)
uint32 command_id           # chosen by the sender; echoed in GaitCommandStatus
uint8 mode                  # MODE_TARGET or MODE_PARAMETERS
float64 cadence_steps_per_min   # target cadence [steps/min] (MODE_TARGET)
float64 step_length_m           # target step length [m] (MODE_TARGET)
bool allow_extrapolation        # MODE_TARGET: accept targets outside the library's covered region
ControlParameters parameters    # MODE_PARAMETERS: the set to apply (initial_speed_m_s is ignored after t = 0)
float64 apply_at_s              # simulated time at which to apply it; 0 (or a past time) = at the planner's next tick
string source                   # free text: who sent it (e.g. "cli", "schedule")
