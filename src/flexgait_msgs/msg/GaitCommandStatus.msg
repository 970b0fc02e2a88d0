# The planner's answer to one GaitCommand, on /gait_command_status.

std_msgs/Header header          # stamp: simulated time at which the planner decided
uint32 command_id               # the command's command_id
bool accepted
string field                    # when rejected: the offending field (e.g. "cadence_steps_per_min")
string reason                   # human-readable: what was wrong and what is allowed
float64 applied_at_s            # when accepted: simulated time of the tick that applied it [s]
