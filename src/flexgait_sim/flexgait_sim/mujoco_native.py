"""MuJoCo's C functions called from inside numba kernels.

Each call through the Python bindings costs a Python round trip, and a kernel that must return
to Python between two MuJoCo calls pays numba's argument unboxing again (about 50 ns per array
argument). The planner's heavy tick makes five MuJoCo calls between seven kernels; calling
MuJoCo from inside one kernel makes it one round trip (bench/planner_tick.py).

The functions are those of the very library the ``mujoco`` bindings loaded (same file, so
``dlopen`` returns the same handle and the same global state). Their addresses and the
``mjModel*``/``mjData*`` addresses travel as int64 run-time arguments, never as compile-time
constants, so the kernels stay cacheable across processes (numba ``cache=True``).

Caution: MuJoCo reports a fatal error through ``mju_error``, which the bindings turn into a C++
exception. Raised inside a kernel, that would abort the process instead of raising in Python. The
functions used here (kinematics, inverse dynamics, Jacobians, mass matrix on fixed small models)
only fail that way on an arena overflow, which these models' fixed sizes rule out; warnings
(``mju_warning``) do not throw.
"""
from __future__ import annotations

import ctypes
import pathlib

import mujoco
import numpy as np
from llvmlite import ir
from numba import cfunc, types
from numba.extending import intrinsic

from flexgait_common.compiled import kernel

# slots of the function-address table FN (function_table())
MJ_STEP, MJ_KINEMATICS, MJ_INVERSE, MJ_COM_POS, MJ_MAKE_M, MJ_JAC_SITE, MJ_FULL_M, MJ_STEP1, MJ_STEP2 = range(9)
_NAMES = ("mj_step", "mj_kinematics", "mj_inverse", "mj_comPos", "mj_makeM", "mj_jacSite", "mj_fullM",
          "mj_step1", "mj_step2")

_table: np.ndarray | None = None


def _library() -> ctypes.CDLL:
    folder = pathlib.Path(mujoco.__file__).parent
    candidates = sorted(folder.glob(f"libmujoco.so.{mujoco.__version__}")) or sorted(folder.glob("libmujoco*.so*")) \
        or sorted(folder.glob("libmujoco*.dylib"))
    if not candidates:
        raise RuntimeError(f"no libmujoco shared library next to the mujoco bindings in {folder}")
    return ctypes.CDLL(str(candidates[0]))


def function_table() -> np.ndarray:
    """int64 addresses of the MuJoCo functions, indexed by the MJ_* slots."""
    global _table
    if _table is None:
        lib = _library()
        _table = np.array([ctypes.cast(getattr(lib, n), ctypes.c_void_p).value for n in _NAMES], dtype=np.int64)
    return _table


def address(obj) -> int:
    """The C address of an ``MjModel`` or ``MjData``."""
    return int(obj._address)


_VP = ir.IntType(8).as_pointer()


@intrinsic
def call_model_data(typingctx, fn, m, d):
    """void fn(const mjModel* m, mjData* d): mj_step (1, 2), mj_kinematics, mj_inverse, mj_comPos, mj_makeM."""
    sig = types.void(types.int64, types.int64, types.int64)

    def codegen(context, builder, signature, args):
        fa, ma, da = args
        fnty = ir.FunctionType(ir.VoidType(), [_VP, _VP])
        builder.call(builder.inttoptr(fa, fnty.as_pointer()), [builder.inttoptr(ma, _VP), builder.inttoptr(da, _VP)])
        return context.get_dummy_value()
    return sig, codegen


def _data_ptr(context, builder, arrty, value):
    return context.make_array(arrty)(context, builder, value=value).data


@intrinsic
def call_jac_site(typingctx, fn, m, d, jacp, jacr, site):
    """mj_jacSite(m, d, jacp (3, nv), jacr (3, nv), site): both C-contiguous float64."""
    for arr in (jacp, jacr):
        if not (isinstance(arr, types.Array) and arr.dtype == types.float64 and arr.layout == "C"):
            return None
    sig = types.void(types.int64, types.int64, types.int64, jacp, jacr, types.int64)

    def codegen(context, builder, signature, args):
        fa, ma, da, jp, jr, s = args
        dp = ir.DoubleType().as_pointer()
        fnty = ir.FunctionType(ir.VoidType(), [_VP, _VP, dp, dp, ir.IntType(32)])
        builder.call(builder.inttoptr(fa, fnty.as_pointer()),
                     [builder.inttoptr(ma, _VP), builder.inttoptr(da, _VP),
                      _data_ptr(context, builder, signature.args[3], jp),
                      _data_ptr(context, builder, signature.args[4], jr), builder.trunc(s, ir.IntType(32))])
        return context.get_dummy_value()
    return sig, codegen


@intrinsic
def call_full_m(typingctx, fn, m, d, dst):
    """mj_fullM(m, d, dst (nv, nv)): the dense mass matrix, C-contiguous float64."""
    if not (isinstance(dst, types.Array) and dst.dtype == types.float64 and dst.layout == "C"):
        return None
    sig = types.void(types.int64, types.int64, types.int64, dst)

    def codegen(context, builder, signature, args):
        fa, ma, da, out = args
        dp = ir.DoubleType().as_pointer()
        fnty = ir.FunctionType(ir.VoidType(), [_VP, _VP, dp])
        builder.call(builder.inttoptr(fa, fnty.as_pointer()),
                     [builder.inttoptr(ma, _VP), builder.inttoptr(da, _VP),
                      _data_ptr(context, builder, signature.args[3], out)])
        return context.get_dummy_value()
    return sig, codegen


@kernel
def replay_inputs(Q, D, X, B, qfrc, damping, xfrc, biasprm, step_fn, m, d):
    """mj_step once per recorded tick k with qfrc_applied = Q[k], dof_damping = D[k],
    xfrc_applied = X[k] and actuator_biasprm = B[k] (the simscape contact's re-aimed actuators;
    the arrays of ``d`` and ``m`` passed as ``qfrc``, ``xfrc``, ``damping``, ``biasprm``): MuJoCo
    alone on a plant's recorded inputs, without any Python cost per step (the benchmarks' physics
    floor). Given the same start state it retraces the plant's trajectory bit for bit."""
    for k in range(Q.shape[0]):
        qfrc[:] = Q[k]
        damping[:] = D[k]
        xfrc[:, :] = X[k]
        biasprm[:, :] = B[k]
        call_model_data(step_fn, m, d)


@cfunc("float64()", cache=True)
def _no_time():
    return 0.0


def no_stage_timers() -> None:
    """Stop MuJoCo from reading the clock around each stage of every step (call after making an
    ``MjData``).

    The Python bindings install a default ``mjcb_time`` (a steady-clock read; mujoco 4.0.1 does it
    once, later sources again for an MjData made while none is set), and MuJoCo then times each
    stage of mj_step, mj_forward and mj_inverse into ``mjData.timer``: about 20 clock reads a
    step, 5 % of the in-process loop's time here (perf, 2026-12-17: ``clock_gettime`` under
    ``mj_fwdPosition`` and ``mj_invPosition``; the loop ran 1.056x faster without, median of 16
    interleaved pairs). Nothing in flexgait reads those timers. This installs a compiled timer that
    returns 0, so the stage durations read 0 (their counts still count), and the bindings never
    replace a timer that is set. A timer set from Python (``mujoco.set_mjcb_time``) is kept. The
    physics does not depend on it: the same bits.
    """
    if mujoco.get_mjcb_time() is not None:
        return
    ctypes.c_void_p.in_dll(_library(), "mjcb_time").value = _no_time.address
