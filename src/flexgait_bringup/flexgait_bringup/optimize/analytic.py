"""Cheap analytic objectives that exercise the optimizer machinery without a simulation.

They live in the package (not in a test file) so that spawned pool workers and Ray actors can
unpickle them by reference.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass
class ShiftedEllipsoid:
    """f(z) = sum_i 10^(3 i/(n-1)) (z_i - c_i)^2: minimum 0 at z = c, condition number 1000.

    Ill-conditioned enough that CMA-ES must adapt its covariance to converge in few generations,
    which is the part of the machinery (ask/tell, bounds, checkpoints) the tests exercise.
    """

    center: tuple

    def __call__(self, z) -> float:
        z = np.asarray(z, float)
        c = np.asarray(self.center, float)
        n = len(c)
        w = 10.0 ** (3.0 * np.arange(n) / max(n - 1, 1))
        return float(np.sum(w * (z - c) ** 2))
