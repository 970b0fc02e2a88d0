"""How flexgait compiles its model kernels: one decorator for every numba kernel of the cores.

    @kernel                      numba.njit(cache=True, error_model="numpy")
    @kernel(inline="always")     the same, inlined into its callers at numba-IR level

``error_model="numpy"``: a float division by zero yields inf or nan as IEEE 754 prescribes instead
of raising ZeroDivisionError. Under numba's default (Python) error model every ``/`` is guarded by a
compare and a branch, which costs time in the dependent division chains of the muscle and reflex
laws and keeps LLVM from vectorizing loops over the muscles. Every division that does not divide by
zero gives the same bits under both models, so trajectories do not change (measured: the in-process
walk's afferent hash and the shipped sets' recorded evaluations are unchanged). A division by zero
inside a kernel now shows as a non-finite state, which the plant reports as the non-finite abort
condition (plant.FALL_NONFINITE) instead of an exception from deep inside a compiled tick.

``cache=True``: compiled code is kept on disk (folder chosen in _numba_cache, keyed by the source).
"""
from __future__ import annotations

import numba as nb

from . import _numba_cache

# the cache folder of this code version, set before any kernel is compiled (every kernel of the
# project is decorated through this module or imports it first)
_numba_cache.configure()

_OPTIONS = {"cache": True, "error_model": "numpy"}


def kernel(fn=None, **options):
    """Compile ``fn`` with the project's kernel options (``options`` may add e.g. inline="always")."""
    if fn is None:
        return nb.njit(**_OPTIONS, **options)
    return nb.njit(fn, **_OPTIONS, **options)
