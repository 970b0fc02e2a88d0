"""The gait-command path of the supraspinal node, in-process: the defects of issue 25."""
import pytest

from flexgait_supraspinal.control_parameters import (ControlParameterError, ControlParameters, GaitRequestError,
                                                     check_value, format_value)
from flexgait_supraspinal.gait_commands import (MAX_APPLY_AT_S, MODE_PARAMETERS, MODE_TARGET, GaitRequest, GaitSchedule,
                                                ScheduledCommand, apply_tick, check_apply_at, resolve,
                                                schedule_messages)
from flexgait_supraspinal.library import GaitTargetError, check_target, load_library

TICK_S = 0.001


@pytest.fixture(scope="module")
def library():
    return load_library()


def _target(c=110.0, s=0.69, **kw):
    return GaitRequest(cadence_steps_per_min=c, step_length_m=s, **kw)


@pytest.mark.parametrize("at", [1e308, float.fromhex("0x1.fffffffffffffp+1023"), MAX_APPLY_AT_S * (1 + 1e-15), 1e7])
def test_an_apply_time_beyond_the_limit_is_refused_naming_apply_at_s(library, at):
    # 1e308 s passed the old check (finite, >= 0) and overflowed in the tick computation
    with pytest.raises(GaitRequestError) as e:
        resolve(_target(apply_at_s=at), library, keep_initial_speed=1.25)
    assert e.value.field == "apply_at_s"
    assert f"[0, {MAX_APPLY_AT_S:g}] s" in e.value.reason
    assert "= 1e+06 s is out of range" not in e.value.reason     # never printed as the limit itself


def test_the_latest_allowed_apply_time_schedules_an_exact_tick(library):
    command = ScheduledCommand.build(_target(apply_at_s=MAX_APPLY_AT_S), library, keep_initial_speed=1.25)
    sched = GaitSchedule()
    item = sched.add(command, next_tick=0, tick_s=TICK_S)
    assert item.tick == 10 ** 9
    assert sched.due(10 ** 9 - 1) == [] and len(sched) == 1      # pending until its tick
    assert sched.due(10 ** 9) == [item] and len(sched) == 0


@pytest.mark.parametrize("at,expected", [(0.0, 7), (-0.0, 7), (5e-324, 7), (0.0034, 7), (0.0071, 8), (0.007, 7)])
def test_a_past_or_present_apply_time_applies_at_the_next_tick(at, expected):
    assert apply_tick(check_apply_at(at), next_tick=7, tick_s=TICK_S) == expected


@pytest.mark.parametrize("at", [float("nan"), float("inf"), -float("inf"), -1e-300, -1.0, "1", None, True])
def test_an_apply_time_that_is_not_a_time_is_refused(at):
    with pytest.raises(GaitRequestError) as e:
        check_apply_at(at)
    assert e.value.field == "apply_at_s" and "allowed a simulated time in [0," in e.value.reason


def test_a_cadence_just_above_its_limit_is_printed_as_it_is():
    with pytest.raises(GaitTargetError) as e:
        check_target(300.0001, 0.7)
    assert e.value.field == "cadence_steps_per_min"
    assert "= 300.0001 is not allowed" in e.value.reason and "(0, 300]" in e.value.reason
    assert "= 300 is not allowed" not in e.value.reason
    assert check_target(300.0, 0.7) == (300.0, 0.7)


def test_a_control_parameter_just_outside_its_range_is_printed_as_it_is():
    with pytest.raises(ControlParameterError, match=r"swing_duration_s = 1\.5000001 s is out of range"):
        check_value("swing_duration_s", 1.5000001)
    with pytest.raises(ControlParameterError, match=r"swing_duration_s = 3 s is out of range"):
        check_value("swing_duration_s", 3.0)     # short where short is exact


@pytest.mark.parametrize("x,bounds,text", [(300.0001, (0, 300), "300.0001"), (299.99999999, (0, 300), "299.99999999"),
                                           (1234.56789, (0, 300), "1234.57"), (3.0, (0, 1.5), "3"),
                                           (-2.455105844991599, (-2, 5), "-2.45511")])
def test_format_value_keeps_a_value_on_its_side_of_the_bounds(x, bounds, text):
    assert format_value(x, *bounds) == text


@pytest.mark.parametrize("c,s", [(65.0, 0.05), (35.0, 2.75), (200.0, 1.5), (60.0, 0.2)])
def test_a_far_extrapolated_target_is_refused_naming_the_commands_target_fields(library, c, s):
    # the library's interpolate names the control parameter that left its range (before: the
    # command was refused for initial_speed_m_s, a field it does not have)
    with pytest.raises(GaitRequestError) as e:
        resolve(_target(c, s, allow_extrapolation=True), library, keep_initial_speed=1.25)
    assert e.value.field == "cadence_steps_per_min, step_length_m"
    assert "too far outside the library to extrapolate" in e.value.reason and "out of range" in e.value.reason


def test_an_extrapolated_initial_speed_the_switch_never_uses_does_not_refuse_it(library):
    # (65, 0.05) extrapolates v_init out of range (as well as other fields); find a target whose
    # only invalid field is v_init: the switch keeps the running v_init, so it is accepted
    only_vinit = []
    for c in range(30, 301, 5):
        for s10 in range(1, 30):
            try:
                library.interpolate(float(c), s10 / 10, allow_extrapolation=True)
            except ControlParameterError as exc:
                if exc.field == "initial_speed_m_s":
                    try:
                        library.interpolate(float(c), s10 / 10, allow_extrapolation=True, initial_speed_m_s=1.25)
                    except ControlParameterError:
                        continue
                    only_vinit.append((float(c), s10 / 10))
    assert only_vinit, "no target of the grid extrapolates v_init alone out of range"
    for c, s in only_vinit[:5]:
        res = resolve(_target(c, s, allow_extrapolation=True), library, keep_initial_speed=1.25)
        assert res.control.initial_speed_m_s == 1.25


def test_an_all_zero_explicit_set_is_refused_in_the_command_path():
    from flexgait_supraspinal.control_parameters import FIELD_NAMES

    with pytest.raises(GaitRequestError) as e:
        resolve(GaitRequest(mode=1, parameters={n: 0.0 for n in FIELD_NAMES}), keep_initial_speed=1.25)
    assert e.value.field == "parameters" and "empty" in e.value.reason


# ---------------------------------------------------------------- one request type, on the wire


@pytest.mark.parametrize("request_", [
    GaitRequest.target(115.0, 0.75, apply_at_s=12.5, allow_extrapolation=True, source="cli", command_id=7),
    GaitRequest.target(float("inf"), -0.0, source="fuzz \u00e9", command_id=2 ** 32 - 1),
    GaitRequest.explicit(ControlParameters.reference_default(), apply_at_s=3.0, source="schedule", command_id=1),
], ids=["target", "hostile target", "explicit set"])
def test_a_request_comes_back_from_its_message_as_it_was(request_):
    back = GaitRequest.from_msg(request_.to_msg())
    assert repr(back) == repr(request_)       # repr: nan equals nan there, -0.0 stays -0.0


def test_an_explicit_set_travels_bit_for_bit():
    cp = ControlParameters.reference_default().replace(swing_duration_s=0.4 + 1e-15)
    back = GaitRequest.from_msg(GaitRequest.explicit(cp).to_msg())
    assert ControlParameters.from_dict(back.parameters) == cp


def test_a_request_naming_an_unknown_parameter_is_not_sent():
    with pytest.raises(GaitRequestError, match="unknown control parameter 'stride'") as e:
        GaitRequest(MODE_PARAMETERS, parameters={"stride": 1.0}).to_msg()
    assert e.value.field == "parameters"


def test_a_schedule_goes_out_numbered_in_its_order(library):
    cmds = [ScheduledCommand.build(_target(110.0, 0.69, apply_at_s=2.0), library, keep_initial_speed=1.25),
            ScheduledCommand.explicit(1.0, ControlParameters.reference_default(), source="set:x")]
    msgs = schedule_messages(cmds)
    assert [(m.command_id, m.source, m.mode, m.apply_at_s) for m in msgs] == \
        [(1, "schedule", MODE_TARGET, 2.0), (2, "schedule", MODE_PARAMETERS, 1.0)]
    assert [GaitRequest.from_msg(m).apply_at_s for m in msgs] == [c.t_s for c in cmds]


# ---------------------------------------------------------------- the one first-tick rule


@pytest.mark.parametrize("at", [0.0, 0.0005, 0.00051, 0.0015, 0.1 + 0.2, 2.5004, 15.0, 3599.9995])
def test_the_schedule_applies_a_command_at_the_first_tick_at_or_after_its_time(at):
    command = ScheduledCommand.explicit(at, ControlParameters.reference_default())
    sched = GaitSchedule()
    item = sched.add(command, next_tick=0, tick_s=0.0005)
    assert item.tick == apply_tick(at, 0, 0.0005) == sched.next_tick()
    assert item.tick * 0.0005 >= at - 1e-12 and (item.tick - 1) * 0.0005 < at
    assert sched.due(item.tick - 1) == [] and sched.due(item.tick) == [item] and sched.next_tick() is None


def test_a_switch_at_an_invalid_time_is_refused_when_it_is_made():
    with pytest.raises(GaitRequestError) as e:
        ScheduledCommand.explicit(-1.0, ControlParameters.reference_default())
    assert e.value.field == "apply_at_s"
