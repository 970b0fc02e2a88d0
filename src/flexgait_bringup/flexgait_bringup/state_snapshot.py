"""Capture and restore the whole mutable state of a simulation's object tree, in place.

Why in place: the compiled kernels of the plant and the planner are handed their arrays and the
addresses of their MuJoCo data once (bound argument tuples), so a restored simulation must put the
saved values back into the very same arrays and ``MjData`` structs, never into copies.

What is state: every writeable numpy array (contents), every ``mujoco.MjData`` (``mj_copyData``), every
attribute of the project's own objects (``flexgait*`` modules, recursively), and lists, dicts and
deques of plain data (deep-copied on capture and copied back in place on every restore, so one
snapshot can be restored any number of times). Everything else (numbers, strings, slices, ``MjModel``, frozen
dataclasses such as the control parameters, functions, kernels) is kept by reference: it is either
immutable or never changed while the simulation runs. An attribute added after the capture is
removed on restore.

The test ``test_a_run_resumed_from_a_snapshot_equals_the_uninterrupted_run`` checks a runner
resumed from a snapshot against the uninterrupted run, bit for bit.
"""
from __future__ import annotations

import collections
import copy
import dataclasses

import mujoco
import numpy as np

_PLAIN = (int, float, complex, bool, str, bytes, type(None), slice, range)


def _is_plain(v) -> bool:
    """Data that a deep copy reproduces faithfully and that no kernel holds by address."""
    if isinstance(v, _PLAIN):
        return True
    if isinstance(v, (list, tuple, set, frozenset, collections.deque)):
        return all(_is_plain(e) for e in v)
    if isinstance(v, dict):
        return all(_is_plain(k) and _is_plain(e) for k, e in v.items())
    return False


def _is_own_mutable(v) -> bool:
    mod = type(v).__module__ or ""
    if not mod.startswith("flexgait") or not hasattr(v, "__dict__"):
        return False
    if dataclasses.is_dataclass(v) and type(v).__dataclass_params__.frozen:
        return False
    return True


def capture(v, memo: dict | None = None):
    """A restorable record of ``v``'s state (see the module docstring for what counts)."""
    memo = {} if memo is None else memo
    key = id(v)
    if key in memo:
        return memo[key]
    if isinstance(v, np.ndarray):
        # a read-only array is a constant (the model's tables); nothing can have changed it
        rec = ("array", v, v.copy()) if v.flags.writeable else ("ref", v, None)
    elif isinstance(v, mujoco.MjData):
        saved = mujoco.MjData(v.model)
        mujoco.mj_copyData(saved, v.model, v)
        rec = ("mjdata", v, saved)
    elif isinstance(v, (list, dict, collections.deque, set)) and _is_plain(v):
        rec = ("deep", v, copy.deepcopy(v))
    elif isinstance(v, list):
        rec = ("list", v, [None] * len(v))
        memo[key] = rec
        rec[2][:] = [capture(e, memo) for e in v]
        return rec
    elif isinstance(v, tuple) and not _is_plain(v):
        rec = ("tuple", v, [None] * len(v))
        memo[key] = rec
        rec[2][:] = [capture(e, memo) for e in v]
        return rec
    elif isinstance(v, dict):
        rec = ("dict", v, {})
        memo[key] = rec
        rec[2].update({k: capture(e, memo) for k, e in v.items()})
        return rec
    elif _is_own_mutable(v):
        rec = ("object", v, {})
        memo[key] = rec
        rec[2].update({k: capture(e, memo) for k, e in vars(v).items()})
        return rec
    else:
        rec = ("ref", v, None)
    memo[key] = rec
    return rec


def restore(rec, done: set | None = None):
    """Put the state recorded by :func:`capture` back; returns the object to hold (the same one
    for arrays, MuJoCo data, containers and the project's objects)."""
    done = set() if done is None else done
    kind, v, saved = rec
    if kind == "ref":
        return v
    if id(rec) in done:
        return v
    done.add(id(rec))
    if kind == "deep":           # in place, so that every holder of the container sees it
        fresh = copy.deepcopy(saved)
        if isinstance(v, list):
            v[:] = fresh
        else:
            v.clear()
            (v.extend if isinstance(v, collections.deque) else v.update)(fresh)
    elif kind == "array":
        v[...] = saved
    elif kind == "mjdata":
        mujoco.mj_copyData(v, v.model, saved)
    elif kind == "list":
        v[:] = [restore(e, done) for e in saved]
    elif kind == "tuple":
        for e in saved:
            restore(e, done)
    elif kind == "dict":
        v.clear()
        v.update({k: restore(e, done) for k, e in saved.items()})
    elif kind == "object":
        for k in [k for k in vars(v) if k not in saved]:
            delattr(v, k)
        for k, e in saved.items():
            setattr(v, k, restore(e, done))
    return v
