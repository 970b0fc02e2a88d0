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


# The shape of the array whose slot starts at P[b], one builder per number of dimensions: numba
# needs the shape as a tuple of a length known when it compiles.
@kernel(inline="always")
def _shape_1d(P, b):
    return (P[b + 1],)


@kernel(inline="always")
def _shape_2d(P, b):
    return (P[b + 1], P[b + 2])


@kernel(inline="always")
def _shape_3d(P, b):
    return (P[b + 1], P[b + 2], P[b + 3])


def _accessor(name: str, pointer, shape):
    """The kernel ``name(P, k)``: array k of the pack as a C array, its data read through
    ``pointer`` (which fixes the dtype) and its shape through ``shape`` (which fixes the dims)."""
    def view(P, k):
        b = SLOT * k
        return nb.carray(pointer(P[b]), shape(P, b))
    # numba names a kernel's cache files after its qualified name: one name per accessor keeps
    # each in files of its own instead of all sharing those of _accessor.<locals>.view. The
    # kernels that call an accessor inline it and cache as usual; an accessor called from Python
    # itself compiles afresh in each process (numba cannot key a closure's entry reproducibly)
    view.__name__ = view.__qualname__ = name
    return kernel(inline="always")(view)


# Array k of a pack as a C array of the accessor's dtype and dimensions: f64_2d(P, k) is a 2-d
# float64 array, and so on.
f64_1d = _accessor("f64_1d", _f64, _shape_1d)
f64_2d = _accessor("f64_2d", _f64, _shape_2d)
f64_3d = _accessor("f64_3d", _f64, _shape_3d)
i64_1d = _accessor("i64_1d", _i64, _shape_1d)
i64_2d = _accessor("i64_2d", _i64, _shape_2d)
i32_1d = _accessor("i32_1d", _i32, _shape_1d)
