"""Two compiled loops that run at once on two threads and wait for each other, tick by tick.

The in-process runner can run the planner on a second thread (flexgait_bringup/fused_loop.py):
each side publishes the last tick it finished in a shared int64 array and spins until the other
side's counter allows its next tick. Plain loads of such a counter in a spin loop may be hoisted
out of the loop by the compiler (nothing in the loop writes it), so the counters are read with an
acquire load and written with a release store: everything a side wrote before it published tick k
(ring rows, commands) is visible to the other side once it reads k. ``cpu_pause`` is the x86
spin-wait hint (other processors: nothing).
"""
from __future__ import annotations

import platform

import numpy as np
from llvmlite import ir
from numba import types
from numba.core import cgutils
from numba.extending import intrinsic

from .compiled import kernel

_X86 = platform.machine().lower() in ("x86_64", "amd64", "i386", "i686")


def _element_pointer(context, builder, arrty, arr, idx):
    ary = context.make_array(arrty)(context, builder, value=arr)
    return builder.gep(ary.data, [idx])


def _int64_array(arr):
    return isinstance(arr, types.Array) and arr.dtype == types.int64 and arr.ndim == 1


@intrinsic
def load_acquire(typingctx, arr, i):
    """arr[i] (int64, 1-d) read with acquire ordering."""
    if not _int64_array(arr):
        return None
    sig = types.int64(arr, types.intp)

    def codegen(context, builder, signature, args):
        a, idx = args
        return builder.load_atomic(_element_pointer(context, builder, signature.args[0], a, idx), "acquire", 8)
    return sig, codegen


@intrinsic
def store_release(typingctx, arr, i, v):
    """arr[i] = v (int64, 1-d) written with release ordering."""
    if not _int64_array(arr):
        return None
    sig = types.void(arr, types.intp, types.int64)

    def codegen(context, builder, signature, args):
        a, idx, val = args
        builder.store_atomic(val, _element_pointer(context, builder, signature.args[0], a, idx), "release", 8)
        return context.get_dummy_value()
    return sig, codegen


@intrinsic
def cpu_pause(typingctx):
    """The processor's spin-wait hint (x86 ``pause``), so a waiting thread yields the core's
    pipeline and leaves the loop quickly when the counter changes."""
    sig = types.void()

    def codegen(context, builder, signature, args):
        if _X86:
            fnty = ir.FunctionType(ir.VoidType(), [])
            builder.call(cgutils.get_or_insert_function(builder.module, fnty, "llvm.x86.sse2.pause"), [])
        return context.get_dummy_value()
    return sig, codegen


@intrinsic
def compare_exchange(typingctx, arr, i, expected, new):
    """Atomically: if arr[i] == expected, arr[i] = new and True; else False (int64, 1-d;
    acquire-release ordering). Two threads that both try to claim the same piece of work get one
    True between them."""
    if not _int64_array(arr):
        return None
    sig = types.boolean(arr, types.intp, types.int64, types.int64)

    def codegen(context, builder, signature, args):
        a, idx, exp, val = args
        ptr = _element_pointer(context, builder, signature.args[0], a, idx)
        res = builder.cmpxchg(ptr, exp, val, "acq_rel", "acquire")
        return builder.extract_value(res, 1)
    return sig, codegen


@intrinsic
def cpu_yield(typingctx):
    """``sched_yield()`` from the C library (by name, so compiled code that calls it still
    caches): a thread that has waited long gives its processor to the one it waits for, which
    matters only where the two share one processor."""
    sig = types.void()

    def codegen(context, builder, signature, args):
        fnty = ir.FunctionType(ir.IntType(32), [])
        builder.call(cgutils.get_or_insert_function(builder.module, fnty, "sched_yield"), [])
        return context.get_dummy_value()
    return sig, codegen


@intrinsic
def cycle_count(typingctx):
    """The processor's time-stamp counter (x86 ``rdtsc`` through ``llvm.readcyclecounter``; 0
    where there is none): for timing only (the bench's timelines of a two-thread tick, the two
    threads' muscle split), never for anything a result depends on."""
    sig = types.int64()

    def codegen(context, builder, signature, args):
        fnty = ir.FunctionType(ir.IntType(64), [])
        return builder.call(cgutils.get_or_insert_function(builder.module, fnty, "llvm.readcyclecounter"), [])
    return sig, codegen


@intrinsic
def cpu_nap(typingctx, microseconds):
    """``usleep(microseconds)`` from the C library (by name, as ``cpu_yield``): a thread that has
    waited long for work that may not come soon stops spinning."""
    if not isinstance(microseconds, types.Integer):
        return None
    sig = types.void(microseconds)

    def codegen(context, builder, signature, args):
        fnty = ir.FunctionType(ir.IntType(32), [ir.IntType(32)])
        us = builder.trunc(args[0], ir.IntType(32)) if args[0].type.width > 32 else args[0]
        builder.call(cgutils.get_or_insert_function(builder.module, fnty, "usleep"), [us])
        return context.get_dummy_value()
    return sig, codegen


CACHE_LINE_BYTES = 64


def padded_zeros(n: int, dtype=np.float64) -> np.ndarray:
    """n zeros that share no cache line with any other array: state that one thread of a
    two-thread loop writes every tick, where a neighbour written by the other thread would move
    the line between the processors at every store."""
    pad = CACHE_LINE_BYTES // np.dtype(dtype).itemsize
    return np.zeros(n + 2 * pad, dtype=dtype)[pad:pad + n]


# spins (x86 pause, about 20 ns each) before a waiting thread yields its processor: waits on two
# processors last a few microseconds, on one they would last the rest of a time slice. After many
# more it naps: a worker waiting between two calls of a run (a few hundred microseconds of Python)
# and, at the end of a run, until it is told to end
SPINS_BEFORE_YIELD, SPINS_BEFORE_NAP, NAP_US = 2000, 200000, 50


@kernel(inline="always")
def spin_wait(spins):
    """One round of a spin-wait that has run ``spins`` rounds: pause, yield once it is long, nap
    once it is very long; returns spins + 1."""
    if spins < SPINS_BEFORE_YIELD:
        cpu_pause()
    elif spins < SPINS_BEFORE_NAP:
        cpu_yield()
    else:
        cpu_nap(NAP_US)
    return spins + 1


@kernel(inline="always")
def wait_for_tick(S, done, end, k):
    """Wait until the other thread's counter S[done] (the last tick it did) reaches k - 1; False if
    S[end] (the last tick it will do) is before k. A thread publishes its end before its last done
    tick, so seeing that tick means seeing the end too."""
    spins = 0
    while True:
        if load_acquire(S, end) < k:
            return False
        if load_acquire(S, done) >= k - 1:
            break
        spins = spin_wait(spins)
    return load_acquire(S, end) >= k


@kernel(inline="always")
def stamp(trace, k, column):
    """trace[k, column] = the time-stamp counter, where ``trace`` (empty unless a bench asks for a
    timeline) has a row for tick k."""
    if k < trace.shape[0]:
        trace[k, column] = cycle_count()
