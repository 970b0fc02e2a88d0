"""The walking objective of an optimization stage: normalized vector -> 20 s walk -> cost."""
from __future__ import annotations

import numpy as np

from ..parameter_set import ParameterSet
from .evaluation import EvalConfig, EvalResult, evaluate
from .layout import StageLayout


class WalkObjective:
    """Picklable: each worker process builds its own simulation on first use."""

    def __init__(self, cfg: EvalConfig, base: ParameterSet, layout: StageLayout):
        self.cfg = cfg
        self.base = base
        self.layout = layout
        self.base_full = base.to_vector()

    def full_vector(self, z) -> np.ndarray:
        return self.layout.denormalize(np.asarray(z, float), self.base_full)

    def parameter_set(self, z) -> ParameterSet:
        return self.base.from_vector(self.full_vector(z))

    def __call__(self, z) -> EvalResult:
        return evaluate(self.full_vector(z), self.cfg, self.base)
