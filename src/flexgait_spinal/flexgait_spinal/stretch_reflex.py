"""The generic stretch reflex, the one shared definition (spinal cord and inverse model).

Every muscle, both legs, always on (MODEL_REFERENCE 4.1). Convention: the descending command is
the threshold length lambda [m] of the reflex, u = -lambda in the paper's notation; l_ce [m] and
v_ce [m/s] are the contractile element's length and lengthening velocity (not normalized).

    paper eq. 12:         S_STR = [K_l (l_ce + u) + K_v (v_ce + du/dt) - h]^+
                                = [K_l (l_ce - lambda) + K_v (v_ce - dlambda/dt) - h]^+
    original ([S] 4.1):   S_STR = clip(K_l (l_ce - lambda) + K_v (v_ce - dlambda/dt), 0, 1)
    inversion (eq. 8):    u = (S + h)/K_l - l_ce,  i.e.  lambda = l_ce - (S + h)/K_l

The functions are numba-compiled and accept scalars or arrays (element-wise), from Python and
from other compiled code. Which signals (delayed, low-pass filtered) go in is the caller's
business: flexgait_spinal.cord feeds them per form (docs/SPINAL.md).
"""
from __future__ import annotations

import numpy as np

from flexgait_common.compiled import kernel


@kernel
def stretch_reflex_drive(l_ce_m, v_ce_m_s, threshold_m, threshold_rate_m_s, K_l_per_m, K_v_s_per_m, h):
    """The unlimited drive K_l (l_ce - lambda) + K_v (v_ce - dlambda/dt) - h (inside eq. 12's bracket)."""
    return K_l_per_m * (l_ce_m - threshold_m) + K_v_s_per_m * (v_ce_m_s - threshold_rate_m_s) - h


@kernel
def stretch_reflex_paper(l_ce_m, v_ce_m_s, threshold_m, threshold_rate_m_s, K_l_per_m, K_v_s_per_m, h):
    """Paper eq. 12: S_STR = [K_l (l_ce - lambda) + K_v (v_ce - dlambda/dt) - h]^+ (no upper limit)."""
    return np.maximum(stretch_reflex_drive(l_ce_m, v_ce_m_s, threshold_m, threshold_rate_m_s,
                                           K_l_per_m, K_v_s_per_m, h), 0.0)


@kernel
def stretch_reflex_original(l_ce_m, v_ce_m_s, threshold_m, threshold_rate_m_s, K_l_per_m, K_v_s_per_m):
    """Implemented form [S] (MODEL_REFERENCE 4.1): S_STR = clip(K_l (l_ce - lambda) + K_v (v_ce - dlambda/dt), 0, 1).

    No resting level (h = 0). The original feeds it 2.5 ms low-passed l_ce, v_ce and lambda and
    a 2.5 ms filtered derivative of lambda.
    """
    d = stretch_reflex_drive(l_ce_m, v_ce_m_s, threshold_m, threshold_rate_m_s, K_l_per_m, K_v_s_per_m, 0.0)
    return np.minimum(np.maximum(d, 0.0), 1.0)


@kernel
def threshold_from_stimulation(stimulation, l_ce_m, K_l_per_m, h):
    """Inversion of the length term (paper eq. 8, MODEL_REFERENCE 5.7): lambda = l_ce - (S + h)/K_l [m].

    With this lambda (and dlambda/dt = v_ce) the unlimited drive equals S exactly; the original
    uses h = 0.
    """
    return l_ce_m - (stimulation + h) / K_l_per_m


@kernel
def descending_command_u(threshold_m):
    """The paper's descending command u = -lambda [m] (eq. 8/12 notation)."""
    return -threshold_m
