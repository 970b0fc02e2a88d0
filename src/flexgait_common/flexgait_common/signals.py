"""Layout of the afferent sample: the vector of body signals the nervous system reads.

One sample per control tick, a flat float64 vector with named slices, used alike by the plant
(which writes it), the delay lines, the messages (flexgait_msgs/AfferentSignals) and the
spinal and supraspinal cores. Channel order within each field follows ``layout.Layout``.
"""
from __future__ import annotations

import numpy as np

from .layout import Layout

# (field, size per muscle / joint / fixed)
_FIELDS = (
    ("l_ce", "m"), ("v_ce", "m"), ("force", "m"),           # spindle length/velocity, GTO force
    ("phi", "j"), ("phidot", "j"), ("phiddot", "j"),        # internal joint angles and rates
    ("contact", 2), ("load", 2),                            # per foot: flag, vertical GRF [N]
    ("trunk_pos", 3), ("trunk_quat", 4), ("trunk_vel", 3), ("trunk_angvel", 3),
    ("com", 3), ("cop", 3),
)


class AfferentLayout:
    """Named slices of the afferent sample vector (``sample[al.phi]`` -> joint angles)."""

    def __init__(self, layout: Layout):
        self.layout = layout
        off = 0
        self.fields = {}
        for name, kind in _FIELDS:
            n = layout.n_muscles if kind == "m" else layout.n_joints if kind == "j" else int(kind)
            self.fields[name] = slice(off, off + n)
            setattr(self, name, slice(off, off + n))
            off += n
        self.size = off
        # offsets for compiled kernels, in _FIELDS order
        self.offsets = np.array([self.fields[n].start for n, _ in _FIELDS], dtype=np.int64)

    def empty(self, n_samples: int | None = None) -> np.ndarray:
        shape = (self.size,) if n_samples is None else (n_samples, self.size)
        return np.zeros(shape)

    def view(self, sample: np.ndarray) -> dict:
        """Dict of named arrays over one sample (no copies)."""
        return {k: sample[..., s] for k, s in self.fields.items()}


FIELD_INDEX = {name: i for i, (name, _) in enumerate(_FIELDS)}


class DescendingLayout:
    """Named slices of the descending-command vector (supraspinal -> spinal cord).

    threshold: stretch-reflex threshold lambda per muscle [m]; threshold_rate: d lambda/dt [m/s];
    hip_ref: FMCH stance hip reference per leg (internal angle) [rad]; phase: per leg
    0 = stance, 1 = early swing, 2 = late swing (as float, see DescendingCommand.msg).
    """

    PHASE_STANCE, PHASE_EARLY_SWING, PHASE_LATE_SWING = 0, 1, 2

    def __init__(self, layout: Layout):
        n = layout.n_muscles
        self.layout = layout
        self.threshold = slice(0, n)
        self.threshold_rate = slice(n, 2 * n)
        self.hip_ref = slice(2 * n, 2 * n + 2)
        self.phase = slice(2 * n + 2, 2 * n + 4)
        self.size = 2 * n + 4
        self.fields = {"threshold": self.threshold, "threshold_rate": self.threshold_rate,
                       "hip_ref": self.hip_ref, "phase": self.phase}

    def empty(self, n_samples: int | None = None) -> np.ndarray:
        shape = (self.size,) if n_samples is None else (n_samples, self.size)
        return np.zeros(shape)
