"""Hand a compiled kernel many arrays in one argument.

numba's dispatcher unboxes every array argument on every call, about 50 ns each (measured: an
empty kernel of 35 arguments costs 1.8 us a call). The plant's tick passes 30 arrays, every
millisecond, always the same ones. A kernel called that way can instead take one int64 array,
a *pack*, that holds each array's data address and shape, and view the arrays again with
``numba.carray`` (C layout, no copy).

Rules that keep this safe: every packed array must be C-contiguous, of the dtype and number of
dimensions the kernel expects (``Pack`` checks them against the kernel's declared spec), and must
outlive the pack and never be rebound to new memory while the pack is in use (the ``Pack`` keeps
references; the plant restores its arrays in place, see state_snapshot).
"""
from __future__ import annotations

import numba as nb
import numpy as np
from numba import types
from numba.extending import intrinsic

from .compiled import kernel

SLOT = 4   # int64 entries per array: address, shape[0], shape[1], shape[2]


class Pack:
    """The int64 pack ``P`` of ``arrays`` (kept referenced as long as the pack lives), followed by
    the integers ``extra`` (from index SLOT * len(arrays) on: addresses, counts)."""

    def __init__(self, arrays, spec, extra=()):
        arrays = tuple(arrays)
        if len(arrays) != len(spec):
            raise ValueError(f"pack: {len(arrays)} arrays for a spec of {len(spec)}")
        self.arrays = arrays
        self.P = np.zeros(SLOT * len(arrays) + len(extra), dtype=np.int64)
        self.P[SLOT * len(arrays):] = extra
        for k, (a, (dtype, ndim)) in enumerate(zip(arrays, spec)):
            if not isinstance(a, np.ndarray) or a.dtype != np.dtype(dtype) or a.ndim != ndim:
                raise TypeError(f"pack: array {k} is {getattr(a, 'dtype', type(a))} with "
                                f"{getattr(a, 'ndim', '?')} dims, the kernel expects {np.dtype(dtype)} with {ndim}")
            if ndim > SLOT - 1:
                raise TypeError(f"pack: array {k} has {ndim} dims; a pack holds at most {SLOT - 1}")
            if not a.flags.c_contiguous:
                raise TypeError(f"pack: array {k} is not C-contiguous")
            self.P[SLOT * k] = a.ctypes.data
            self.P[SLOT * k + 1:SLOT * k + 1 + ndim] = a.shape


def _pointer_intrinsic(element):
    ptr = types.CPointer(element)

    @intrinsic
    def to_pointer(typingctx, address):
        sig = ptr(types.int64)

        def codegen(context, builder, signature, args):
            return builder.inttoptr(args[0], context.get_value_type(ptr))
        return sig, codegen
    return to_pointer


_f64 = _pointer_intrinsic(types.float64)
_i64 = _pointer_intrinsic(types.int64)
_i32 = _pointer_intrinsic(types.int32)


# Array k of the pack as a C array of the accessor's dtype and dimensions. One accessor per kind,
# spelled out: numba types each call statically, and generated variants would share one cache name.
@kernel(inline="always")
def f64_1d(P, k):
    b = SLOT * k
    return nb.carray(_f64(P[b]), (P[b + 1],))


@kernel(inline="always")
def f64_2d(P, k):
    b = SLOT * k
    return nb.carray(_f64(P[b]), (P[b + 1], P[b + 2]))


@kernel(inline="always")
def f64_3d(P, k):
    b = SLOT * k
    return nb.carray(_f64(P[b]), (P[b + 1], P[b + 2], P[b + 3]))


@kernel(inline="always")
def i64_1d(P, k):
    b = SLOT * k
    return nb.carray(_i64(P[b]), (P[b + 1],))


@kernel(inline="always")
def i64_2d(P, k):
    b = SLOT * k
    return nb.carray(_i64(P[b]), (P[b + 1], P[b + 2]))


@kernel(inline="always")
def i32_1d(P, k):
    b = SLOT * k
    return nb.carray(_i32(P[b]), (P[b + 1],))

