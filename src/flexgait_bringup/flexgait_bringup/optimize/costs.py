"""The optimization costs of the paper (eqs. 14 and 15), as plain functions of the gait measures.

Eq. 14 (self-selected gait):  J = c0 - x_fall            if the model fell
                              J = c0/2 + d_steady        otherwise
Eq. 15 (target gait):         J = c0 - x_fall                              if fell
                              J = c1 + |v - v_tar|                         if |v - v_tar| > delta_v
                              J = c2 + |cad - cad_tar|                     if |cad - cad_tar| > delta_cad
                              J = c3 + d_steady                            otherwise
with c0 = 1000, c1 = 500, c2 = 250, c3 = 125, delta_v = 0.02 m/s, delta_cad = 2 steps/min and
v_tar = cad_tar * sl_tar / 60. Speeds and cadences are measured over the last 10 s of a 20 s run.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

C0, C1, C2, C3 = 1000.0, 500.0, 250.0, 125.0
DELTA_V_M_S = 0.02
DELTA_CAD_STEPS_PER_MIN = 2.0


@dataclass(frozen=True)
class Measures:
    fell: bool
    x_fall_m: float            # distance walked before falling (or in the whole run) [m]
    speed_m_s: float           # over the last 10 s
    cadence_steps_per_min: float
    d_steady: float            # steadiness (section 6.2), inf when undefined


# A run that does not fall must always cost less than one that does. A fall costs at least
# c0 - x_fall >= 1000 - 60 (no 20 s run covers 60 m), so the steadiness term of a standing run is
# capped at 400 m, far above any real value (sums of a few body-point distances, below 1 m for
# anything like walking); an undefined d_steady (fewer than three stride comparisons) takes the cap.
D_STEADY_CAP_M = 400.0


def _steady(d: float, cap: float) -> float:
    return min(d, cap) if math.isfinite(d) else cap


def cost_self_selected(m: Measures) -> float:
    """Eq. 14."""
    if m.fell:
        return C0 - m.x_fall_m
    return C0 / 2.0 + _steady(m.d_steady, D_STEADY_CAP_M)


def cost_target(m: Measures, cadence_target: float, step_length_target: float) -> float:
    """Eq. 15."""
    if m.fell:
        return C0 - m.x_fall_m
    v_tar = cadence_target * step_length_target / 60.0
    dv = abs(m.speed_m_s - v_tar) if math.isfinite(m.speed_m_s) else C1 - C2 - 1.0
    if dv > DELTA_V_M_S:
        return C1 + min(dv, C1 - C2 - 1.0)
    dc = abs(m.cadence_steps_per_min - cadence_target) if math.isfinite(m.cadence_steps_per_min) else C2 - C3 - 1.0
    if dc > DELTA_CAD_STEPS_PER_MIN:
        return C2 + min(dc, C2 - C3 - 1.0)
    return C3 + _steady(m.d_steady, C3 - 1.0)
