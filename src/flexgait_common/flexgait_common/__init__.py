"""flexgait_common: what the body (flexgait_sim) and the nervous system (flexgait_spinal,
flexgait_supraspinal) share. Plain Python and numpy, no ROS; the ROS side (node base class, QoS,
message codecs) is the subpackage flexgait_common.ros, which only node shells and tools import."""
from . import _numba_cache

_numba_cache.configure()
