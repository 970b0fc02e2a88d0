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
    planner, a0 = _planner(setup, 0.1)           # 100 ticks at 1 ms, heavy ticks every 2 ms
    old = planner.control
    new = _other(old)
    k = _run(planner, a0, 10)                    # k = 10, an even (heavy) tick
    planner.set_control(new)
    assert planner.control_target is old          # nothing applied before the next step
    k = _run(planner, a0, 50, k)                  # ticks 10..59: the last heavy one is 58
    # u = (58 - 10 + 2) / 100 = 0.5 at the last update: every field halfway
    assert planner.control_target is new
    assert planner.control.swing_duration_s == pytest.approx(old.swing_duration_s + 0.05, abs=1e-12)
    assert planner.control.propulsion_m_s2 == pytest.approx(old.propulsion_m_s2 + 0.25, abs=1e-12)
    assert planner.control.initial_speed_m_s == old.initial_speed_m_s
    _run(planner, a0, 50, k)                      # through tick 109: u reaches 1 at tick 108
    assert planner.control is new and planner.control_target is new


def test_a_command_during_a_transition_starts_from_the_blend(setup):
    planner, a0 = _planner(setup, 0.1)
    old = planner.control
    k = _run(planner, a0, 10)
    planner.set_control(_other(old))
    k = _run(planner, a0, 50, k)
    halfway = planner.control
    planner.set_control(old)                      # back again, from the halfway blend
    k2 = _run(planner, a0, 1, k)
    # the first update of the new transition: u = 2/100 from halfway towards old
    expected = halfway.swing_duration_s + 0.02 * (old.swing_duration_s - halfway.swing_duration_s)
    assert planner.control.swing_duration_s == pytest.approx(expected, abs=1e-12)
    _run(planner, a0, 110, k2)
    assert planner.control is old


def test_reset_cancels_a_transition(setup):
    planner, a0 = _planner(setup, 0.1)
    old = planner.control
    k = _run(planner, a0, 10)
    planner.set_control(_other(old))
    _run(planner, a0, 20, k)
    planner.control = old
    planner.reset(a0)
    assert planner.control_target is old
    _run(planner, a0, 200)
    assert planner.control is old
