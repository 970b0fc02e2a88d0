"""flexgait_sim: the body (MuJoCo skeleton, Hill-type muscles, ground contact, sensors) and the plant node."""
from flexgait_common import compiled  # noqa: F401  (sets numba's cache folder before any kernel compiles)
