"""Does a gait depend on the planner's period? Ensembles of short walks at the default period and
at half and double it, compared by their means (docs/PLANNER.md, "The planner's rate").

One 10 s walk is a poor witness: 0.5 % changes of the initial speed (it acts in the first second
only) move its measures by about as much as the period does. So each period walks an ensemble
(the same initial-speed factors for every period), and the means are compared with the tolerance
the paper uses for "walking at a gait" (eq. 15): 2 steps/min in cadence and 0.02 m/s in speed,
here the heading speed (the mean of v . heading, what the original's speed measure averages),
and no more falls than the default period has.

``bench/planner_rate.py`` prints the study; ``flexgait optimize --check-periods N`` refuses a
candidate that fails it, with one standard error added to each difference (SELECTION_SE_FACTOR):
a candidate picked because one ensemble passed by the means alone failed on another (docs/PLANNER.md).
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np

from .costs import DELTA_CAD_STEPS_PER_MIN, DELTA_V_M_S

# the per-walk measures over the last half of the walk, in this order
KEYS = ("cadence_steps_per_min", "step_length_m", "speed_m_s", "heading_speed_m_s", "travel_direction_deg")
# the paper's margins of eq. 15 (costs.py), the speed one applied to the heading speed
CADENCE_TOLERANCE = DELTA_CAD_STEPS_PER_MIN
SPEED_TOLERANCE_M_S = DELTA_V_M_S
# the optimizer's check: |difference| + this many combined standard errors within the tolerance
SELECTION_SE_FACTOR = 1.0


def period_walk(ps, period_s: float, v_scale: float, duration_s: float, pathways=None):
    """(fell, measures in KEYS order over [duration/2, duration], wall s per simulated s) of one
    in-process walk of the parameter set ``ps`` with the planner's heavy part every ``period_s``
    and the initial speed scaled by ``v_scale``; the direction of travel is given as its size
    (the model has no heading goal: left and right alike)."""
    from ..inprocess import InProcessRunner

    # a new set: the sections are replaced, never changed in place, so the caller's stays as it was
    ps = dataclasses.replace(ps, planner=ps.planner.with_constants(planner_period_s=float(period_s)),
                             control=ps.control.replace(initial_speed_m_s=ps.control.initial_speed_m_s * v_scale))
    kw = {"pathways": pathways} if pathways is not None else {}
    res = InProcessRunner(ps, **kw).run(duration_s)
    w = res.measures.window_stats(duration_s / 2, duration_s)
    m = [float(w[k]) for k in KEYS]
    m[4] = abs(m[4])
    return bool(res.fell), m, res.wall_s / res.duration_s


def mean_se(rows):
    """Mean and standard error of the mean per measure over the (fell, measures) rows that walk."""
    a = np.array([m for fell, m in rows if not fell], float)
    if len(a) < 2:
        return np.full(len(KEYS), math.nan), np.full(len(KEYS), math.nan)
    return a.mean(0), a.std(0, ddof=1) / math.sqrt(len(a))


@dataclass
class RateVerdict:
    """The verdict of :func:`judge` on ensembles walked at several planner periods: ``ok`` when no
    period falls more often than the default and its gait stays within the tolerances (``reason``
    says which did not)."""
    ok: bool
    default_period_s: float
    # per period [s]: falls, members, and the differences of the cadence and heading-speed means
    # from the default period's
    falls: dict = field(default_factory=dict)
    d_cadence: dict = field(default_factory=dict)
    d_heading_speed_m_s: dict = field(default_factory=dict)
    reason: str = ""

    def to_dict(self) -> dict:
        return {"ok": self.ok, "default_period_s": self.default_period_s, "reason": self.reason,
                "falls": {f"{k:g}": v for k, v in self.falls.items()},
                "d_cadence_steps_per_min": {f"{k:g}": v for k, v in self.d_cadence.items()},
                "d_heading_speed_m_s": {f"{k:g}": v for k, v in self.d_heading_speed_m_s.items()}}


def judge(ensembles: dict, default_period_s: float, se_factor: float = 0.0) -> RateVerdict:
    """The verdict on ensembles {period_s: [(fell, measures), ...]}: every other period has no more
    falls than the default and its cadence and heading-speed means within the tolerances of the
    default's (a difference that is not a number, too few walkers, fails). With ``se_factor`` k > 0
    a difference d must satisfy |d| + k se <= tolerance, se the two means' combined standard error:
    a selection (the optimizer's check) then does not pick candidates because their ensemble's
    noise happened to favour them."""
    ref, ref_se = mean_se(ensembles[default_period_s])
    v = RateVerdict(ok=True, default_period_s=default_period_s)
    ref_falls = sum(f for f, _ in ensembles[default_period_s])
    reasons = []
    for p, rows in ensembles.items():
        falls = sum(f for f, _ in rows)
        v.falls[p] = [falls, len(rows)]
        if p == default_period_s:
            continue
        m, se = mean_se(rows)
        dc, dv = float(m[0] - ref[0]), float(m[3] - ref[3])
        sc = se_factor * math.hypot(se[0], ref_se[0]) if se_factor else 0.0
        sv = se_factor * math.hypot(se[3], ref_se[3]) if se_factor else 0.0
        v.d_cadence[p], v.d_heading_speed_m_s[p] = dc, dv
        if falls > ref_falls:
            reasons.append(f"{p * 1e3:g} ms: {falls} of {len(rows)} walks fall (the default {ref_falls})")
        if not abs(dc) + sc <= CADENCE_TOLERANCE:
            reasons.append(f"{p * 1e3:g} ms: cadence {dc:+.2f}" + (f" (+- {sc:.2f})" if se_factor else "") + " steps/min")
        if not abs(dv) + sv <= SPEED_TOLERANCE_M_S:
            reasons.append(f"{p * 1e3:g} ms: heading speed {dv:+.4f}" + (f" (+- {sv:.4f})" if se_factor else "") + " m/s")
    v.ok = not reasons
    v.reason = "; ".join(reasons)
    return v


def check_periods_of(ps, periods_s=None) -> list[float]:
    """The periods [s] the check walks: ``periods_s``, or half, one and two times the set's planner
    period (one and two, and four, where the period is one control tick already and has no half).
    ValueError naming the period if one is not a whole number of control ticks: the planner
    would round it silently, and a "halved" one-tick period would be the default again."""
    from flexgait_common.delays import Pathways

    default = float(ps.planner.constants["planner_period_s"])
    tick_s = Pathways.load().tick_s
    if periods_s:
        periods = [float(p) for p in periods_s]
    elif default / 2 >= tick_s - 1e-12 and abs(default / 2 / tick_s - round(default / 2 / tick_s)) < 1e-9:
        periods = [default / 2, default, default * 2]
    else:
        periods = [default, default * 2, default * 4]
    for p in periods:
        if not (p >= tick_s - 1e-12 and abs(p / tick_s - round(p / tick_s)) < 1e-9):
            raise ValueError(f"a planner period of {p * 1e3:g} ms is not allowed in the period check (a whole "
                             f"number of {tick_s * 1e3:g} ms control ticks, at least one)")
    return periods


def _walk_job(job):
    ps, period_s, v_scale, duration_s = job
    return period_walk(ps, period_s, v_scale, duration_s)[:2]


def rate_check(ps, factors, duration_s: float = 10.0, periods_s=None, run=None, se_factor: float = 0.0) -> RateVerdict:
    """Walk ``ps`` at its planner period and at half and double it (or ``periods_s``, the default
    included), each with the initial speed scaled by 1 and by every factor, and judge.
    ``run(fn, jobs)`` maps the walks (an optimizer backend's ``run``; default: serially here)."""
    default = float(ps.planner.constants["planner_period_s"])
    periods = check_periods_of(ps, periods_s)
    scales = [1.0] + [float(f) for f in factors]
    jobs = [(ps, p, s, duration_s) for p in periods for s in scales]
    rows = (run or (lambda fn, js: [fn(j) for j in js]))(_walk_job, jobs)
    n = len(scales)
    ensembles = {p: [tuple(r) for r in rows[i * n:(i + 1) * n]] for i, p in enumerate(periods)}
    return judge(ensembles, default, se_factor)
