"""flexgait_common: what the body (flexgait_sim) and the nervous system (flexgait_spinal,
flexgait_supraspinal) share. Plain Python and numpy, no ROS; the ROS side (node base class, QoS,
message codecs) is the subpackage flexgait_common.ros, which only node shells and tools import.

Importing the package imports nothing else: a process that compiles no kernel (the bag player,
which reads cdr through the recorder) does not load numba, whose cache folder compiled.py sets.
"""
