# Liveness and progress of one node, on /flexgait/heartbeat (10 Hz, wall clock).

std_msgs/Header header      # stamp: wall-clock time
string node                 # node name
float64 sim_time_s          # the node's simulated time
uint8 state                 # STATE_*
string detail
int32 pid                   # the node's process id, meaningful to a peer with the same host_id:
string host_id              # boot id and pid namespace ("" when unknown); a monitor on the same
                            # host that finds the process gone reports the node at once

uint8 STATE_STARTING = 0
uint8 STATE_RUNNING = 1
uint8 STATE_DONE = 2
uint8 STATE_ERROR = 3
