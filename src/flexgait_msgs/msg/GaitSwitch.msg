# One accepted gait command taking effect, on /gait/switches: the complete record of which gait
# was active when. /gait/active is latched (the set in force, for late joiners) and keeps only the
# last message; this topic carries every switch (reliable, transient-local, deep history), and the
# recorder keeps them all.

std_msgs/Header header          # stamp: simulated time of the tick that applied it
uint32 sequence                 # 1, 2, ...: switches applied by this planner so far, this one included
uint32 command_id               # the GaitCommand's command_id
string command_source           # the GaitCommand's source (e.g. "cli", "schedule")
string source                   # where the set came from: "library:<file> target", "explicit"
float64 accepted_at_s           # simulated time of the planner's next tick when it accepted the command
float64 applied_at_s            # simulated time of the tick that applied it (= header.stamp)
float64 target_cadence_steps_per_min   # NaN when the set was given explicitly
float64 target_step_length_m           # NaN when the set was given explicitly
int32[] neighbour_rows                 # library rows used for interpolation (0-based), empty otherwise
ControlParameters parameters           # the set switched to (the blend towards it starts at this tick)
