"""Minimal-jerk swing plans with continuous replanning (Flash & Hogan 1985; MODEL_REFERENCE 5.3).

A plan moves x from the sensed state (x0, v0, a0) to the goal (xT, 0, 0) in the remaining time T:
    x(t) = a0_ + a1 t + a2 t^2 + a3 t^3 + a4 t^4 + a5 t^5,   a0_ = x0, a1 = v0, a2 = a0/2
with [a3, a4, a5] from the end conditions x(T) = xT, x'(T) = 0, x''(T) = 0:
    a3 = (20 dx - (12 v0 + 8 vT) T - (3 a0 - aT) T^2) / (2 T^3)      (here vT = aT = 0)
    a4 = (-30 dx + (16 v0 + 14 vT) T + (3 a0 - 2 aT) T^2) / (2 T^4)
    a5 = (12 dx - 6 (v0 + vT) T - (a0 - aT) T^2) / (2 T^5),            dx = xT - x0
The jerk at the plan's start is 6 a3 = (60 dx - 36 v0 T - 9 a0 T^2) / T^3.

Two evaluation forms (named option ``form``):
  "original": what the original model computes. While T >= t_freeze (30 ms) the plan is
      recomputed from the sensed state every tick and the output jerk is 6 a3; below t_freeze
      the coefficients last computed are held and the jerk follows that frozen plan,
      j = 6 a3 + 24 a4 t' + 60 a5 t'^2, t' = t_freeze - T. The jerk is integrated into the desired
      acceleration (the integrator is reset at phase switches), so the commanded acceleration is
      the planner's own state, not the sensed one.
  "textbook": replanning as in model-predictive use of a minimal-jerk plan: the desired
      acceleration is the fresh plan's acceleration one planner tick ahead,
      a(dt) = a0 + 6 a3 dt + 12 a4 dt^2 + 20 a5 dt^3, from the sensed state; below t_freeze the
      frozen plan is followed in the same way (its acceleration at the current time).
The default is "original": the published control parameters were optimized with it.
"""
from __future__ import annotations

import numpy as np

from flexgait_common.compiled import kernel

FORMS = ("original", "textbook")


@kernel
def quintic_coefficients(x0, v0, a0, xT, T, out):
    """[a0_, a1, a2, a3, a4, a5] of the plan from (x0, v0, a0) to (xT, 0, 0) in time T (closed form)."""
    dx = xT - x0
    T2 = T * T
    T3 = T2 * T
    out[0] = x0
    out[1] = v0
    out[2] = 0.5 * a0
    out[3] = (20.0 * dx - 12.0 * v0 * T - 3.0 * a0 * T2) / (2.0 * T3)
    out[4] = (-30.0 * dx + 16.0 * v0 * T + 3.0 * a0 * T2) / (2.0 * T3 * T)
    out[5] = (12.0 * dx - 6.0 * v0 * T - a0 * T2) / (2.0 * T3 * T2)


@kernel
def plan_jerk(coef, t):
    return 6.0 * coef[3] + 24.0 * coef[4] * t + 60.0 * coef[5] * t * t


@kernel
def plan_acceleration(coef, t):
    return 2.0 * coef[2] + 6.0 * coef[3] * t + 12.0 * coef[4] * t * t + 20.0 * coef[5] * t * t * t


@kernel
def minjerk_step(x, v, a, xT, T_rem, coef, acc_state, dt, t_freeze, textbook):
    """One planner tick for one DoF; updates ``coef`` (held when frozen) and ``acc_state``.

    Returns the desired acceleration [rad/s^2] (unsaturated). ``acc_state`` is the jerk
    integrator of the original form (reset by the caller at phase switches).
    """
    frozen = T_rem < t_freeze
    if not frozen:
        quintic_coefficients(x, v, a, xT, T_rem, coef)
        tp = 0.0
    else:
        tp = t_freeze - T_rem
    if textbook:
        if frozen:
            return plan_acceleration(coef, tp)
        return plan_acceleration(coef, dt)
    acc_state[0] += plan_jerk(coef, tp) * dt
    return acc_state[0]
