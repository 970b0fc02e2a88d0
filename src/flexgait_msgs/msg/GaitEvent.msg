# A gait event detected from the foot contacts, on /gait/events.

uint8 HEEL_STRIKE = 0   # contact onset
uint8 TOE_OFF = 1       # contact end
uint8 LEFT = 0
uint8 RIGHT = 1

std_msgs/Header header  # stamp: simulated time of the event
uint8 event
uint8 leg
uint32 step_index       # counts heel strikes of both legs since the start
