"""Discrete first-order filters: the original model's low-pass "delay stand-ins".

Continuous forms (MODEL_REFERENCE 1, 4.5): low-pass y' = (u - y)/T; filtered derivative
d = s/(T s + 1) u = (u - y)/T with y the low-pass of u with the same T.

Discretization, one control tick dt: the exact solution of y' = (u - y)/T over the tick with u
held at the value just sampled, y_k = y_{k-1} + a (u_k - y_{k-1}), a = 1 - exp(-dt/T). It is
stable for any dt/T and responds in the tick the (delayed) input changes, so a filter adds its
lag T on top of a transport delay without an extra tick. The filtered derivative is then
d_k = (u_k - y_k)/T, the continuous one sampled under the same hold.
"""
from __future__ import annotations

import math

from flexgait_common.compiled import kernel


def lpf_coefficient(dt_s: float, time_constant_s: float) -> float:
    """a = 1 - exp(-dt/T) of the discrete first-order low-pass (T = 0: no filtering, a = 1)."""
    if not (math.isfinite(dt_s) and dt_s > 0.0):
        raise ValueError(f"dt_s: expected a finite positive tick, got {dt_s!r}")
    if not (math.isfinite(time_constant_s) and time_constant_s >= 0.0):
        raise ValueError(f"time_constant_s: expected a finite value >= 0, got {time_constant_s!r}")
    if time_constant_s == 0.0:
        return 1.0
    return 1.0 - math.exp(-dt_s / time_constant_s)


@kernel(inline="always")
def lpf_update(state, u, a):
    """y_k = y_{k-1} + a (u_k - y_{k-1})."""
    return state + a * (u - state)


@kernel(inline="always")
def filtered_derivative(u, lpf_state, time_constant_s):
    """d_k = (u_k - y_k)/T with y_k the already updated low-pass state of u (same T)."""
    return (u - lpf_state) / time_constant_s
