# Liveness and progress of one node, on /flexgait/heartbeat (10 Hz, wall clock).

std_msgs/Header header      # stamp: wall-clock time
string node                 # node name
float64 sim_time_s          # the node's simulated time
uint8 state                 # STATE_*
string detail

uint8 STATE_STARTING = 0
uint8 STATE_RUNNING = 1
uint8 STATE_DONE = 2
uint8 STATE_ERROR = 3
