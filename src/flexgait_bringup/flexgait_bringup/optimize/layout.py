"""Which parameters are free in which optimization stage, and their search boxes.

The optimizer works in normalized coordinates z in [0, 1]^n: p = lower + z (upper - lower).
Stage "self-selected" (paper section 3.1): all 43 parameters (27 spinal, 8 balance gains, 8
control) plus the initial speed. Stage "target" (section 3.2): the 8 control parameters and the
initial speed, the rest frozen at the starting set.

Search boxes: spinal parameters and gains use the boxes declared in their parameter files;
the control parameters use the range of the original 98-gait library widened by half its width
on each side (clipped to the validation ranges), i.e. the region where walking sets are known
to exist, with room beyond it.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from flexgait_supraspinal.control_parameters import FIELD_NAMES, FIELDS
from flexgait_supraspinal.library import load_library

from ..parameter_set import ParameterSet

STAGES = ("self-selected", "target")


def control_search_box() -> tuple[np.ndarray, np.ndarray]:
    """Per control parameter: the original library's range widened by half its width each side."""
    lib = load_library()
    rows = np.array([[getattr(p.parameters, n) for n in FIELD_NAMES] for p in lib.points])
    spec = {f.name: f for f in FIELDS}
    lo, hi = [], []
    for j, n in enumerate(FIELD_NAMES):
        a, b = float(rows[:, j].min()), float(rows[:, j].max())
        w = max(b - a, 1e-3)
        lo.append(max(spec[n].low, a - 0.5 * w))
        hi.append(min(spec[n].high, b + 0.5 * w))
    return np.array(lo), np.array(hi)


@dataclass
class StageLayout:
    stage: str
    names: list[str]            # full-vector names (ParameterSet.names())
    free: np.ndarray            # indices of the free entries
    lower: np.ndarray           # search box of the free entries
    upper: np.ndarray

    @classmethod
    def build(cls, stage: str, start: ParameterSet, frozen: tuple = ()) -> "StageLayout":
        """``frozen``: full-vector names kept at the starting set's values (a switch-in
        optimization freezes ``control.initial_speed_m_s``, which acts at t = 0 only)."""
        if stage not in STAGES:
            raise ValueError(f"stage: '{stage}' is not one of {', '.join(STAGES)}")
        names = ParameterSet.names(start.spinal)
        lo_all, hi_all = start.bounds()
        c_lo, c_hi = control_search_box()
        nc = len(FIELD_NAMES)
        lo_all[-nc:], hi_all[-nc:] = c_lo, c_hi
        if stage == "self-selected":
            free = np.arange(len(names))
        else:
            free = np.arange(len(names) - nc, len(names))
        unknown = [n for n in frozen if n not in names]
        if unknown:
            raise ValueError(f"frozen: {', '.join(unknown)} not among the parameter names")
        free = np.array([i for i in free if names[i] not in frozen], dtype=int)
        x0 = start.to_vector()
        lo, hi = lo_all[free].copy(), hi_all[free].copy()
        # the box must hold the starting point
        lo = np.minimum(lo, x0[free])
        hi = np.maximum(hi, x0[free])
        return cls(stage=stage, names=names, free=free, lower=lo, upper=hi)

    @property
    def free_names(self) -> list[str]:
        return [self.names[i] for i in self.free]

    def normalize(self, full: np.ndarray) -> np.ndarray:
        return (full[self.free] - self.lower) / (self.upper - self.lower)

    def denormalize(self, z: np.ndarray, base_full: np.ndarray) -> np.ndarray:
        full = base_full.copy()
        full[self.free] = self.lower + np.clip(z, 0.0, 1.0) * (self.upper - self.lower)
        return full
