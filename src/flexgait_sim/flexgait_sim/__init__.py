"""flexgait_sim: the plant (MuJoCo body, Hill-type muscles, sensors) and the shared model layout."""
from . import _numba_cache

_numba_cache.configure()
