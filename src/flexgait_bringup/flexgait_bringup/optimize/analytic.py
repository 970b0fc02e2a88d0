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


# Gait of the stand-in body: (cadence [steps/min], step length [m]) = reference + G (m - m_ref),
# m the control fields of ControlParameters (FIELD_NAMES order); -1.6 steps/min per 10 ms of swing
# duration is the slope this body shows (docs/OPTIMIZATION.md).
AFFINE_GAIT_SLOPES = {
    "cadence": {"swing_duration_s": -160.0, "propulsion_m_s2": 4.0},
    "step_length": {"initial_speed_m_s": 0.2, "propulsion_m_s2": 0.05, "stance_hip_reference_rad": 0.3},
}
_AFFINE_CALLS = [0]


class AffineGaitBody:
    """A stand-in body for the library campaign (``experiments.library_build``): no simulation; the
    gait is an affine function of the control parameters (:data:`AFFINE_GAIT_SLOPES` about
    ``reference_gait`` at the base set), eq. 15 costs it with d_steady = 0.1, and the walk check
    refuses step lengths below ``min_step_length_m``. ``interrupt_after``: raise KeyboardInterrupt
    at that evaluation (counted in this process), to test resumption."""

    def __init__(self, base, eval_s=20.0, check_s=100.0, max_turn_deg=45.0, reference_gait=(110.0, 0.70),
                 min_step_length_m=0.0, interrupt_after=None):
        from flexgait_supraspinal.control_parameters import FIELD_NAMES

        self.base, self.eval_s, self.check_s, self.max_turn_deg = base, eval_s, check_s, max_turn_deg
        self.reference_gait, self.min_step_length_m = reference_gait, min_step_length_m
        self.interrupt_after = interrupt_after
        if interrupt_after is not None:
            _AFFINE_CALLS[0] = 0
        self.m_ref = np.array([getattr(base.control, n) for n in FIELD_NAMES])
        self.slopes = np.array([[AFFINE_GAIT_SLOPES[g].get(n, 0.0) for n in FIELD_NAMES]
                                for g in ("cadence", "step_length")])

    def gait(self, control) -> tuple[float, float]:
        from flexgait_supraspinal.control_parameters import FIELD_NAMES

        m = np.array([getattr(control, n) for n in FIELD_NAMES])
        c, s = np.asarray(self.reference_gait) + self.slopes @ (m - self.m_ref)
        return float(c), float(s)

    def objective(self, cadence, step_length, start):
        from .layout import StageLayout

        return AffineGaitObjective(self, cadence, step_length, start, StageLayout.build("target", start))

    def check(self, objective, z) -> dict:
        c, s = self.gait(objective.parameter_set(z).control)
        ok = s >= self.min_step_length_m
        return {"passed": ok, "verdict": f"walks {self.check_s:g} s" if ok else "falls (step length below the limit)",
                "duration_s": self.check_s}

    def describe(self) -> str:
        return "affine stand-in body (test)"


class AffineGaitObjective:
    """Eq. 15 on :class:`AffineGaitBody`'s gait; the layout and vectors of ``WalkObjective``."""

    def __init__(self, body, cadence, step_length, base, layout):
        self.body, self.cadence, self.step_length, self.base, self.layout = body, cadence, step_length, base, layout
        self.base_full = base.to_vector()

    def full_vector(self, z):
        return self.layout.denormalize(np.asarray(z, float), self.base_full)

    def parameter_set(self, z):
        return self.base.from_vector(self.full_vector(z))

    def __call__(self, z):
        from .costs import Measures, cost_target
        from .evaluation import EvalResult

        _AFFINE_CALLS[0] += 1
        if self.body.interrupt_after is not None and _AFFINE_CALLS[0] >= self.body.interrupt_after:
            _AFFINE_CALLS[0] = 0
            raise KeyboardInterrupt
        c, s = self.body.gait(self.parameter_set(z).control)
        v = c * s / 60.0
        cost = cost_target(Measures(False, 20 * v, v, c, 0.1), self.cadence, self.step_length)
        return EvalResult(cost=cost, fell=False, fall_time_s=float("nan"), x_fall_m=20 * v, speed_m_s=v,
                          cadence_steps_per_min=c, step_length_m=s, d_steady=0.1, sim_s=0.0, wall_s=0.0)
