"""flexgait_sim: the body (MuJoCo skeleton, Hill-type muscles, ground contact, sensors) and the plant node."""
import flexgait_common  # noqa: F401  (points numba's cache at this code version's folder before any kernel compiles)
