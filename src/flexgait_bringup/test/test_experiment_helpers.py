"""Small helpers of the experiments, against values worked out by hand."""
from __future__ import annotations

import math

import pytest

from flexgait_bringup.experiments.start_ensemble import factors
from flexgait_bringup.experiments.trunk_lean import trunk_pitch_deg


@pytest.mark.parametrize("deg", [-30.0, 0.0, 12.5, 33.9, 80.0])
def test_trunk_pitch_of_a_rotation_about_the_lateral_axis_is_its_angle(deg):
    # a rotation by theta about world y is (cos theta/2, 0, sin theta/2, 0); it tips the body z
    # axis forward (towards +x) by theta
    h = math.radians(deg) / 2.0
    assert trunk_pitch_deg((math.cos(h), 0.0, math.sin(h), 0.0)) == pytest.approx(deg, abs=1e-9)


def test_trunk_pitch_ignores_a_turn_about_the_vertical():
    # yaw alone leaves the body z axis vertical
    h = math.radians(70.0) / 2.0
    assert trunk_pitch_deg((math.cos(h), 0.0, 0.0, math.sin(h))) == pytest.approx(0.0, abs=1e-12)


def test_the_start_ensemble_is_the_nominal_walk_and_symmetric_factors():
    f = factors(17, 0.9957)
    assert len(f) == 17 and f[0] == 1.0
    assert f[1] == pytest.approx(0.9957) and f[-1] == pytest.approx(1.0043)
    # symmetric about 1: factor k and factor -k average to 1
    assert [(a + b) / 2 for a, b in zip(f[1:], reversed(f[1:]))] == pytest.approx([1.0] * 16)
    assert factors(1, 0.99) == [1.0]
