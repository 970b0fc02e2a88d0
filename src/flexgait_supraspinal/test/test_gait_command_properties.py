"""Property-based tests of the gait-command path (Hypothesis; a fixed seed, bounded examples).

A generated GaitCommand message (every field: any float including subnormals, +-huge, NaN and
inf; any mode, id and string) goes the way the supraspinal node takes it, in-process:
GaitRequest.from_msg -> ScheduledCommand.build -> GaitSchedule -> Supraspinal.set_control and step at its tick ->
the ActiveGait and GaitCommandStatus messages. Each command is either refused, naming fields
the command has with a reason that holds for the values sent, or accepted and applied without
an exception.
"""
from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings

from flexgait_msgs.msg import ActiveGait, GaitCommandStatus
from flexgait_sim.params import load_model
from flexgait_sim.plant import Plant
from flexgait_supraspinal.control_parameters import FIELD_NAMES, FIELDS, GaitRequestError
from flexgait_supraspinal.gait_commands import (COMMAND_FIELDS, MAX_APPLY_AT_S, MODE_PARAMETERS, MODE_TARGET,
                                                GaitRequest, GaitSchedule, ScheduledCommand, resolve)
from flexgait_supraspinal.library import TARGET_LIMITS, load_library
from flexgait_supraspinal.planner import Supraspinal
from flexgait_supraspinal.planner_parameters import PlannerParameters

from gait_command_strategies import gait_commands

# thousands of examples in seconds, the same ones every run (derandomize: the seed is fixed)
EXAMPLES = 1500
SETTINGS = settings(max_examples=EXAMPLES, derandomize=True, database=None, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
TICKS_PER_COMMAND = 4       # the planner ticks run after each command (the short blend below ends in them)

def _value_allowed(name: str, v: float) -> bool:
    spec = {f.name: f for f in FIELDS}[name]
    return math.isfinite(v) and spec.low <= v <= spec.high


def check_refusal(msg, exc: GaitRequestError, library) -> None:
    """The refusal names fields the command has, and what it says of them holds."""
    mode = int(msg.mode)
    fields = exc.field.split(", ")
    own = COMMAND_FIELDS.get(mode, ("mode", "apply_at_s"))
    assert exc.field and all(f in own for f in fields), (exc.field, mode)
    assert exc.reason, exc.field
    at = msg.apply_at_s
    if fields == ["apply_at_s"]:
        assert not (math.isfinite(at) and 0.0 <= at <= MAX_APPLY_AT_S), at
        return
    assert math.isfinite(at) and 0.0 <= at <= MAX_APPLY_AT_S, (exc.field, at)   # apply_at_s is checked first
    if fields == ["mode"]:
        assert mode not in (MODE_TARGET, MODE_PARAMETERS)
    elif mode == MODE_TARGET:
        c, s = msg.cadence_steps_per_min, msg.step_length_m
        if len(fields) == 1:                 # one target value outside its limits
            low, high, _ = TARGET_LIMITS[fields[0]]
            v = c if fields[0] == "cadence_steps_per_min" else s
            assert not (math.isfinite(v) and low < v <= high), (fields, v)
            assert f"({low:g}, {high:g}]" in exc.reason
        else:                                # outside the library, too far to extrapolate, or neighbours that do not combine
            if library.covers(c, s):
                assert "do not combine into a valid set" in exc.reason, (c, s, exc.reason)
            elif "extrapolate" in exc.reason:
                assert msg.allow_extrapolation
            else:
                assert not msg.allow_extrapolation and "outside the region" in exc.reason
    else:
        values = {n: getattr(msg.parameters, n) for n in FIELD_NAMES}
        if fields == ["parameters"]:
            assert all(v == 0.0 for v in values.values())
        else:
            assert len(fields) == 1 and not _value_allowed(fields[0], values[fields[0]]), (fields, values)
            assert str(FIELDS[FIELD_NAMES.index(fields[0])].allowed()) in exc.reason


class CommandPath:
    """The supraspinal node's handling of commands and its pump, without ROS."""

    def __init__(self):
        self.params = load_model("human_3d")
        self.a0 = Plant(self.params).reset(initial_speed=1.25).copy()
        # the node's planner, with a 4 ms blend instead of 2 s: each accepted set is blended in
        # (Supraspinal._advance_transition) and reached within the ticks run per command
        self.planner = Supraspinal(self.params, PlannerParameters.load().with_constants(gait_transition_s=0.004))
        self.planner.reset(self.a0)
        self.library = load_library()
        self.schedule = GaitSchedule()
        self.next_tick = 0
        self.accepted = self.refused = self.applied = self.pending_far = 0
        self.refused_fields: dict[str, int] = {}

    def command(self, msg) -> None:
        req = GaitRequest.from_msg(msg)
        status = GaitCommandStatus()
        status.command_id = req.command_id
        try:
            command = ScheduledCommand.build(req, self.library,
                                             keep_initial_speed=self.planner.control.initial_speed_m_s)
        except GaitRequestError as exc:
            check_refusal(msg, exc, self.library)
            status.accepted, status.field, status.reason, status.applied_at_s = False, exc.field, exc.reason, math.nan
            self.refused += 1
            self.refused_fields[exc.field] = self.refused_fields.get(exc.field, 0) + 1
            return
        item = self.schedule.add(command, self.next_tick, self.planner.tick_s)
        assert item.tick >= self.next_tick and isinstance(item.tick, int)
        assert item.tick * self.planner.tick_s >= req.apply_at_s - self.planner.tick_s
        status.accepted, status.applied_at_s = True, item.tick * self.planner.tick_s
        self.accepted += 1
        if item.tick > self.next_tick + TICKS_PER_COMMAND:
            self.pending_far += 1

    def pump(self, ticks: int) -> None:
        for k in range(self.next_tick, self.next_tick + ticks):
            self.planner.push_afferent(k, self.a0)
            for item in self.schedule.due(k):
                resolved = item.command.resolved
                self.planner.set_control(resolved.control)
                self.applied += 1
                m = ActiveGait()
                resolved.control.fill_msg(m.parameters)
                m.source = resolved.source
                m.target_cadence_steps_per_min = resolved.target_cadence
                m.target_step_length_m = resolved.target_step_length
                m.neighbour_rows = [int(r) for r in resolved.neighbour_rows]
                m.command_id = item.command.request.command_id
            out = self.planner.step(k)
            assert out.shape == (self.planner.dl.size,)
        self.next_tick += ticks
        self.planner.control_target.fill_msg(ActiveGait().parameters)


@pytest.fixture(scope="module")
def path():
    return CommandPath()


def test_every_generated_command_is_refused_naming_its_field_or_applied(path):
    @SETTINGS
    @given(gait_commands())
    def one(msg):
        path.command(msg)
        path.pump(TICKS_PER_COMMAND)

    one()
    # the generator reaches both outcomes and every kind of refusal, or the property says little
    assert path.accepted + path.refused >= EXAMPLES
    assert path.accepted >= 0.2 * EXAMPLES, (path.accepted, path.refused_fields)
    assert path.applied >= 0.15 * EXAMPLES, path.applied
    kinds = set(path.refused_fields)
    for needed in ("apply_at_s", "mode", "cadence_steps_per_min", "step_length_m",
                   "cadence_steps_per_min, step_length_m"):
        assert needed in kinds, (needed, path.refused_fields)
    assert any(k in FIELD_NAMES for k in kinds), path.refused_fields
    assert np.isfinite(path.planner.command).all()
    print(f"{path.accepted} accepted ({path.applied} applied, {path.pending_far} pending beyond the ticks run), "
          f"{path.refused} refused: {path.refused_fields}")


def test_a_burst_of_commands_in_one_tick_applies_the_last_in_arrival_order():
    # several commands due at the same tick: all are applied, in the order they arrived, and
    # the last is the set in force. A path of its own: the generated commands above may leave
    # switches pending (a later apply_at_s) that fall due at the same tick.
    path = CommandPath()
    msgs = []
    for i, (c, s) in enumerate(path.library.gait[:3]):      # basis points: inside the region
        msgs.append(GaitRequest.target(c, s, command_id=900 + i).to_msg())
    before = path.applied
    for m in msgs:
        path.command(m)
    due = [x.command.request.command_id for x in path.schedule.pending() if x.tick <= path.next_tick]
    assert due == [900, 901, 902]
    path.pump(TICKS_PER_COMMAND + 2)
    assert path.applied - before >= 3
    last = resolve(GaitRequest.from_msg(msgs[-1]), path.library,
                   keep_initial_speed=path.planner.control.initial_speed_m_s)
    assert path.planner.control_target == last.control
