"""Hypothesis strategies for GaitCommand messages: every field, any float (subnormals, +-huge,
NaN, inf), any mode, id and string; hostile one field in four, so that both outcomes (refused,
accepted) are common. Used in-process (test_gait_command_properties.py) and against a running
graph (tests/test_graph_hostile_commands.py)."""
from __future__ import annotations

import math

from hypothesis import strategies as st

from flexgait_msgs.msg import GaitCommand
from flexgait_supraspinal.control_parameters import FIELD_NAMES, FIELDS
from flexgait_supraspinal.gait_commands import MAX_APPLY_AT_S, MODE_PARAMETERS, MODE_TARGET
from flexgait_supraspinal.library import TARGET_LIMITS

INF = math.inf
huge = st.sampled_from([1e308, -1e308, 1.7976931348623157e308, -1.7976931348623157e308, 5e-324, -5e-324,
                        2.2250738585072014e-308, INF, -INF, math.nan, 0.0, -0.0])
any_float = st.one_of(st.floats(allow_nan=True, allow_infinity=True, allow_subnormal=True), huge)


def around(low: float, high: float):
    """Floats in and about [low, high]: the bounds, their neighbours, inside, and anything."""
    edges = [low, high, math.nextafter(low, -INF), math.nextafter(low, INF), math.nextafter(high, -INF),
             math.nextafter(high, INF), low - 1e-4, high + 1e-4]
    return st.one_of(st.floats(low, high), st.sampled_from(edges), any_float)


@st.composite
def gait_commands(draw):
    m = GaitCommand()
    m.command_id = draw(st.integers(0, 2 ** 32 - 1))
    # hostile one time in four, per field (an explicit draw: one_of does not weight its branches)
    hostile = lambda: draw(st.integers(0, 3)) == 0   # noqa: E731
    m.mode = draw(st.integers(0, 255) if hostile() else st.sampled_from([MODE_TARGET, MODE_PARAMETERS]))
    m.source = draw(st.text(max_size=40))
    m.allow_extrapolation = draw(st.booleans())
    m.apply_at_s = draw(around(0.0, MAX_APPLY_AT_S) if hostile() else st.one_of(st.just(0.0), st.floats(0.0, 0.05)))
    # targets: inside the library's region often, anywhere sometimes
    m.cadence_steps_per_min = draw(around(*TARGET_LIMITS["cadence_steps_per_min"][:2]) if hostile()
                                   else st.floats(85.0, 140.0))
    m.step_length_m = draw(around(*TARGET_LIMITS["step_length_m"][:2]) if hostile() else st.floats(0.5, 1.0))
    # an explicit set: each field valid except a drawn few (often none)
    bad = draw(st.sets(st.sampled_from(FIELD_NAMES), max_size=3))
    for f in FIELDS:
        v = draw(around(f.low, f.high)) if f.name in bad else draw(st.floats(f.low, f.high))
        setattr(m.parameters, f.name, v)
    return m
