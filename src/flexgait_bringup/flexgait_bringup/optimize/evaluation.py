"""One evaluation: a 20 s in-process walk for a parameter vector, its measures and its cost.

Deterministic: the same vector gives the same cost on any machine with the same code (the model
has no noise source; the seed is recorded for provenance).

A switch-in evaluation (``switch_from`` set) asks what a live gait switch needs: the model walks
with the ``switch_from`` set, the gait command switches it to the candidate's control set at each
of ``switch_at_s``, and each run goes on for ``duration_s`` after its switch; the measures are
those of each run's last 10 s and the evaluation costs as much as its worst switch. With
``switch_with_rest`` the candidate's own ``duration_s`` walk from rest (the plain evaluation) is
one more run of that worst-of: the set must reach its target from rest (stage 2) and be reachable
by a switch. Workers keep one runner each and swap parameters into it, so an evaluation costs the
simulation, not the model construction. The walk before a switch is the same for every candidate,
so each worker walks it once, keeps a snapshot of the runner at each switch time and resumes each
switch from it (bit-identical to walking it again: test_runner_snapshot); ``sim_s`` still counts
the whole of each run scored, ``wall_s`` what it cost.
"""
from __future__ import annotations

import math
import os
import time
from dataclasses import asdict, dataclass

import numpy as np

from flexgait_supraspinal.gait_commands import ScheduledCommand

from ..inprocess import InProcessRunner
from ..parameter_set import ParameterSet
from .costs import Measures, cost_self_selected, cost_target

DURATION_S = 20.0
WINDOW_S = 10.0


@dataclass
class EvalConfig:
    stage: str                       # "self-selected" | "target"
    duration_s: float = DURATION_S
    cadence_target: float = float("nan")
    step_length_target: float = float("nan")
    model: str = "human_3d"
    sagittal: bool = False
    spinal_form: str = "original"
    switch_from: str = ""            # parameter set walked before the switch ("" = walk from rest)
    switch_at_s: tuple = ()          # switch times [s] of a switch-in evaluation
    switch_with_rest: bool = False   # a switch-in evaluation also scores the walk from rest


@dataclass
class EvalResult:
    cost: float
    fell: bool
    fall_time_s: float
    x_fall_m: float
    speed_m_s: float
    cadence_steps_per_min: float
    step_length_m: float
    d_steady: float
    sim_s: float
    wall_s: float
    error: str = ""
    # largest direction of travel off +x over any 10 s window [deg] (GaitMeasures; nan if shorter);
    # of a switch-in evaluation: the largest over all its runs
    max_turn_deg: float = float("nan")
    # switch-in evaluation: the switch time of the run reported (the worst one; 0 = the walk from rest)
    switch_at_s: float = float("nan")

    def to_dict(self) -> dict:
        return asdict(self)


_RUNNERS: dict = {}


def _broken(t0: float, error: str, sim_s: float = 0.0, switch_at_s: float = float("nan")) -> EvalResult:
    """A parameter vector outside a validation range or a numerically broken run: as bad as
    falling at once (cost c0, no distance)."""
    return EvalResult(cost=1000.0, fell=True, fall_time_s=0.0, x_fall_m=0.0, speed_m_s=float("nan"),
                      cadence_steps_per_min=float("nan"), step_length_m=float("nan"), d_steady=float("inf"),
                      sim_s=sim_s, wall_s=time.perf_counter() - t0, error=error, switch_at_s=switch_at_s)


def _run(r: InProcessRunner, duration_s: float, schedule=None, resume=None):
    """``(result, None)``, or ``(None, error)`` for a numerically broken run (which counts as a fall)."""
    try:
        return r.run(duration_s, schedule, resume=resume), None
    except (ValueError, FloatingPointError, RuntimeError) as exc:
        return None, f"{type(exc).__name__}: {exc}"


def _runner(cfg: EvalConfig, base: ParameterSet) -> InProcessRunner:
    key = (cfg.model, cfg.sagittal, cfg.spinal_form, os.getpid())
    r = _RUNNERS.get(key)
    if r is None:
        r = InProcessRunner(base, cfg.model, sagittal=cfg.sagittal, spinal_form=cfg.spinal_form)
        _RUNNERS[key] = r
    return r


_FROM_SETS: dict = {}
_SNAPSHOTS: dict = {}


def _start_snapshots(r: InProcessRunner, cfg: EvalConfig, start: ParameterSet) -> dict:
    """{switch time: snapshot of ``r`` walking ``start`` from rest until then}, walked once per worker."""
    key = (id(r), cfg.switch_from, tuple(float(t) for t in cfg.switch_at_s))
    snaps = _SNAPSHOTS.get(key)
    if snaps is None:
        r.set_parameters(start)
        snaps = _SNAPSHOTS[key] = r.snapshots_at(key[2], name=f"switch_from: {cfg.switch_from}")
    return snaps


def _switch_from_set(cfg: EvalConfig, base: ParameterSet) -> ParameterSet:
    ps = _FROM_SETS.get(cfg.switch_from)
    if ps is None:
        ps = ParameterSet.load(cfg.switch_from)
        if not ps.same_body_and_gains(base):
            raise ValueError(f"switch_from: {cfg.switch_from} has another body, spinal or planner section than the "
                             f"optimized set; a live switch changes the control section only")
        _FROM_SETS[cfg.switch_from] = ps
    return ps


def evaluate(full_vector, cfg: EvalConfig, base: ParameterSet) -> EvalResult:
    """Simulate ``cfg.duration_s`` with the parameter set ``base.from_vector(full_vector)``
    (or, for a switch-in evaluation, each switch into its control set; the worst one counts)."""
    if cfg.switch_from:
        return _evaluate_switch_in(full_vector, cfg, base)
    t0 = time.perf_counter()
    try:
        ps = base.from_vector(np.asarray(full_vector, float))
    except ValueError as exc:   # outside a validation range: as bad as falling at once
        return _broken(t0, str(exc))
    r = _runner(cfg, base)
    r.set_parameters(ps)
    res, err = _run(r, cfg.duration_s)
    if err:
        return _broken(t0, err)
    return _result(res, cfg, t0)


def _evaluate_switch_in(full_vector, cfg: EvalConfig, base: ParameterSet) -> EvalResult:
    t0 = time.perf_counter()
    start = _switch_from_set(cfg, base)
    try:
        ps = base.from_vector(np.asarray(full_vector, float))
    except ValueError as exc:
        return _broken(t0, str(exc))
    # the initial speed acts at t = 0 only: the walk before the switch is the start set's own
    control = ps.control.replace(initial_speed_m_s=start.control.initial_speed_m_s)
    r = _runner(cfg, base)
    worst, sim_s, turns = None, 0.0, []
    if cfg.switch_with_rest:
        r.set_parameters(ps)
        res, err = _run(r, cfg.duration_s)
        if err:
            return _broken(t0, err, switch_at_s=0.0)
        sim_s += res.duration_s
        worst = _result(res, cfg, t0)
        worst.switch_at_s = 0.0
        turns.append(worst.max_turn_deg)
    snaps = _start_snapshots(r, cfg, start)
    for t_switch in cfg.switch_at_s:
        switch = ScheduledCommand.explicit(float(t_switch), control, "candidate")
        res, err = _run(r, float(t_switch) + cfg.duration_s, [switch], resume=snaps[float(t_switch)])
        if err:
            return _broken(t0, err, sim_s=sim_s, switch_at_s=float(t_switch))
        sim_s += res.duration_s
        one = _result(res, cfg, t0)
        one.switch_at_s = float(t_switch)
        turns.append(one.max_turn_deg)
        if worst is None or one.cost > worst.cost:
            worst = one
    worst.sim_s, worst.wall_s = sim_s, time.perf_counter() - t0
    # the largest turn of any run (not only the worst run's), so a check on it sees every switch
    worst.max_turn_deg = max((t for t in turns if math.isfinite(t)), default=float("nan"))
    return worst


def _result(res, cfg: EvalConfig, t0: float) -> EvalResult:
    """Eq. 14 or 15 on a finished run's measures."""
    m = res.measures
    # the original measures: 10 s moving averages evaluated at the end of the run (section 6.1)
    speed, cad, sl = m.mean_speed_m_s, m.cadence_steps_per_min, m.mean_step_length_m
    meas = Measures(fell=res.fell, x_fall_m=max(0.0, res.distance_m), speed_m_s=speed, cadence_steps_per_min=cad,
                    d_steady=m.d_steady)
    if cfg.stage == "self-selected":
        cost = cost_self_selected(meas)
    else:
        cost = cost_target(meas, cfg.cadence_target, cfg.step_length_target)
    return EvalResult(cost=float(cost), fell=res.fell, fall_time_s=res.fall_time_s if res.fell else float("nan"),
                      x_fall_m=float(res.distance_m), speed_m_s=speed, cadence_steps_per_min=cad, step_length_m=sl,
                      d_steady=m.d_steady, sim_s=res.duration_s, wall_s=time.perf_counter() - t0,
                      max_turn_deg=math.degrees(m.max_travel_deviation_rad()))
