"""Gait switches in the planner: a jump, or a linear blend over ``gait_transition_s``."""
from __future__ import annotations

import numpy as np
import pytest

from flexgait_sim.plant import Plant
from flexgait_sim.params import load_model
from flexgait_supraspinal.control_parameters import ControlParameters
from flexgait_supraspinal.planner import Supraspinal
from flexgait_supraspinal.planner_parameters import PlannerParameters


@pytest.fixture(scope="module")
def setup():
    p = load_model("human_3d")
    a0 = Plant(p).reset(initial_speed=1.2).copy()
    return p, a0


def _planner(setup, transition_s):
    p, a0 = setup
    planner = Supraspinal(p, PlannerParameters.load().with_constants(gait_transition_s=transition_s))
    planner.reset(a0)
    return planner, a0


def _run(planner, a0, ticks, first=0):
    for k in range(first, first + ticks):
        planner.push_afferent(k, a0)
        planner.step(k)
    return first + ticks


def _other(cp: ControlParameters) -> ControlParameters:
    return cp.replace(swing_duration_s=cp.swing_duration_s + 0.1, propulsion_m_s2=cp.propulsion_m_s2 + 0.5)


def test_without_transition_the_set_jumps_at_the_next_step(setup):
    planner, a0 = _planner(setup, 0.0)
    new = _other(planner.control)
    k = _run(planner, a0, 10)
    planner.set_control(new)
    _run(planner, a0, 1, k)
    assert planner.control is new and planner.control_applied_tick == k


def test_transition_blends_linearly_and_ends_on_the_new_set(setup):
    planner, a0 = _planner(setup, 0.1)
    T, per = planner.transition_ticks, planner.period_ticks   # the blend's ticks, heavy ticks every `per`
    assert T == round(0.1 / planner.tick_s)
    old = planner.control
    new = _other(old)
    k0 = 10 * per                                # a heavy tick
    k = _run(planner, a0, k0)
    planner.set_control(new)
    assert planner.control_target is old          # nothing applied before the next step
    k = _run(planner, a0, T // 2, k)              # ticks k0 ... k0 + T/2 - 1
    last = (k - 1) // per * per                   # the last heavy tick run
    u = (last - k0 + per) / T                     # the blend fraction at its update
    assert planner.control_target is new
    assert planner.control.swing_duration_s == pytest.approx(old.swing_duration_s + 0.1 * u, abs=1e-12)
    assert planner.control.propulsion_m_s2 == pytest.approx(old.propulsion_m_s2 + 0.5 * u, abs=1e-12)
    assert planner.control.initial_speed_m_s == old.initial_speed_m_s
    _run(planner, a0, T // 2 + per, k)            # u reaches 1
    assert planner.control is new and planner.control_target is new


def test_a_command_during_a_transition_starts_from_the_blend(setup):
    planner, a0 = _planner(setup, 0.1)
    T, per = planner.transition_ticks, planner.period_ticks
    old = planner.control
    k = _run(planner, a0, 10 * per)
    planner.set_control(_other(old))
    k = _run(planner, a0, T // 2, k)
    halfway = planner.control
    planner.set_control(old)                      # back again, from the halfway blend
    k2 = _run(planner, a0, per, k)
    # the first update of the new transition: u = per / T from halfway towards old
    expected = halfway.swing_duration_s + per / T * (old.swing_duration_s - halfway.swing_duration_s)
    assert planner.control.swing_duration_s == pytest.approx(expected, abs=1e-12)
    _run(planner, a0, T + per, k2)
    assert planner.control is old
