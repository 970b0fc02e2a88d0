"""ControlParameters: layouts, round trips, raw-angle conventions and validation messages."""
import json
import math

import numpy as np
import pytest

from flexgait_supraspinal.control_parameters import (
    FIELD_NAMES,
    FIELDS,
    LIBRARY_PARAMETER_COLUMNS,
    ControlParameterError,
    ControlParameters,
    check_value,
    reference_parameter_vector,
)

PI = math.pi


def _example() -> ControlParameters:
    # every value distinct, so that a swapped pair of fields cannot round-trip unnoticed
    return ControlParameters(
        initial_speed_m_s=1.3, swing_duration_s=0.61, propulsion_m_s2=0.37, stance_hip_reference_rad=2.83,
        late_swing_hip_target_rad=2.69, late_swing_knee_target_rad=6.2, swing_ankle_target_rad=2.57,
        early_swing_hip_target_rad=4.26, early_swing_knee_target_rad=3.88)


def test_field_names_and_order_are_those_of_the_message():
    # The message definition is the interface; the dataclass must mirror it field for field.
    from flexgait_msgs.msg import ControlParameters as Msg

    assert list(Msg.get_fields_and_field_types()) == list(FIELD_NAMES)


def test_reference_default_is_the_assign_parameters_gait():
    # MODEL_REFERENCE section 11: p37 = pi + 0.9, p40 = 2 pi, p44 = 0.58 s, v_init = 1.25 m/s,
    # and the ankle p38 = p41 = 2.833489 (printed to 6 decimals).
    d = ControlParameters.reference_default()
    assert d.initial_speed_m_s == 1.25
    assert d.swing_duration_s == 0.58
    assert d.early_swing_knee_target_rad == pytest.approx(PI + 0.9, abs=1e-12)
    assert d.late_swing_knee_target_rad == pytest.approx(2 * PI, abs=1e-12)
    assert d.swing_ankle_target_rad == pytest.approx(2.833489, abs=5e-7)
    assert d.stance_hip_reference_rad == pytest.approx(2.935491, abs=5e-7)
    assert d.propulsion_m_s2 == pytest.approx(0.440993, abs=5e-7)
    assert d.early_swing_hip_target_rad == pytest.approx(4.043475, abs=5e-7)
    assert d.late_swing_hip_target_rad == pytest.approx(2.702549, abs=5e-7)


def test_library_vector_layout_and_round_trip():
    cp = _example()
    v = cp.to_library_vector()
    # AssignDataset column order: v_init, stepDur, propulsion, theta0, Target13 (hip, knee,
    # ankle), Target02 (hip, knee, ankle); the ankle appears in columns 7 and 10.
    expected = [1.3, 0.61, 0.37, 2.83, 2.69, 6.2, 2.57, 4.26, 3.88, 2.57]
    assert list(v) == expected
    assert len(LIBRARY_PARAMETER_COLUMNS) == 10
    assert ControlParameters.from_library_vector(v) == cp


def test_library_vector_with_two_different_ankles_is_refused():
    v = _example().to_library_vector()
    v[9] += 0.01
    with pytest.raises(ControlParameterError, match="Target13_ankle .* Target02_ankle .* differ") as e:
        ControlParameters.from_library_vector(v)
    assert e.value.field == "swing_ankle_target_rad"


def test_library_vector_with_a_nan_second_ankle_is_refused_as_not_finite():
    # only one ankle value is kept, so a NaN in the second entry must not get lost
    v = _example().to_library_vector()
    v[9] = float("nan")
    with pytest.raises(ControlParameterError, match="swing_ankle_target_rad = nan is not a finite number"):
        ControlParameters.from_library_vector(v)


def test_library_vector_of_wrong_length_is_refused():
    with pytest.raises(ControlParameterError, match="expected 10 numbers .*v_init, stepDur"):
        ControlParameters.from_library_vector([1.0] * 9)


def test_parameter_vector_positions_and_round_trip():
    cp = _example()
    base = reference_parameter_vector()
    vec = cp.to_parameter_vector()
    # assign_parameters.m (MODEL_REFERENCE 4.4), 1-based p_i at position i - 1:
    # p36 early hip, p37 early knee, p38 = p41 ankle, p39 late hip, p40 late knee,
    # p42 theta0, p43 a_x, p44 T_sw.
    assert vec.shape == (45,)
    assert vec[35] == 4.26 and vec[36] == 3.88 and vec[37] == 2.57 and vec[40] == 2.57
    assert vec[38] == 2.69 and vec[39] == 6.2
    assert vec[41] == 2.83 and vec[42] == 0.37 and vec[43] == 0.61
    # the spinal (p1-p27), balance (p28-p35) and lateral (p45) entries are left alone
    untouched = [i for i in range(45) if not 35 <= i <= 43]
    assert np.array_equal(vec[untouched], base[untouched])
    back = ControlParameters.from_parameter_vector(vec, initial_speed_m_s=1.3)
    assert back == cp


def test_parameter_vector_with_a_given_base_and_default_v_init():
    base = np.arange(1.0, 46.0)  # p_i = i, so any misplaced entry shows
    vec = _example().to_parameter_vector(base)
    assert vec[0] == 1.0 and vec[34] == 35.0 and vec[44] == 45.0
    assert base[35] == 36.0  # the caller's base is not modified
    # without v_init the reference 1.25 m/s is used (assign_parameters.m has no v_init entry)
    assert ControlParameters.from_parameter_vector(vec).initial_speed_m_s == 1.25


def test_parameter_vector_with_unequal_ankles_is_refused():
    vec = _example().to_parameter_vector()
    vec[40] = 2.0
    with pytest.raises(ControlParameterError, match=r"p38 .* p41 .* differ"):
        ControlParameters.from_parameter_vector(vec)


def test_dict_and_json_round_trip_exactly():
    cp = ControlParameters.reference_default()
    assert ControlParameters.from_dict(cp.to_dict()) == cp
    # JSON prints floats with repr, which reads back to the same double
    assert ControlParameters.from_json(cp.to_json()) == cp
    assert list(json.loads(cp.to_json())) == list(FIELD_NAMES)


def test_msg_round_trip():
    from flexgait_msgs.msg import ControlParameters as Msg

    cp = _example()
    assert ControlParameters.from_msg(cp.fill_msg(Msg())) == cp


def test_dict_with_missing_or_unknown_keys_is_refused():
    d = _example().to_dict()
    del d["propulsion_m_s2"]
    d["propulsion"] = 0.3
    with pytest.raises(ControlParameterError, match="missing propulsion_m_s2; unknown propulsion; expected exactly"):
        ControlParameters.from_dict(d)


def test_bad_json_is_refused():
    with pytest.raises(ControlParameterError, match="not valid JSON"):
        ControlParameters.from_json("{swing_duration_s: 0.5")


def test_swing_targets_follow_the_raw_conventions():
    # MODEL_REFERENCE 5.2: swh = hip - pi, swk = clip(knee - pi, 0, pi), swa = ankle - pi.
    d = ControlParameters.reference_default()
    early = d.swing_targets("early")
    assert early.knee_internal_rad == pytest.approx(0.9, abs=1e-12)  # p37 = pi + 0.9
    assert early.thigh_flexion_world_rad == pytest.approx(d.early_swing_hip_target_rad - PI)
    late = d.swing_targets("late")
    assert late.knee_internal_rad == pytest.approx(PI, abs=1e-12)  # p40 = 2 pi: straight knee
    assert late.ankle_rad == early.ankle_rad == pytest.approx(2.833489 - PI, abs=5e-7)
    # A raw knee below pi (the library holds 2.78) clips to 0; above 2 pi clips to pi.
    assert d.replace(early_swing_knee_target_rad=2.78).swing_targets("early").knee_internal_rad == 0.0
    assert d.replace(late_swing_knee_target_rad=6.5).swing_targets("late").knee_internal_rad == PI
    with pytest.raises(ValueError, match="phase must be 'early' or 'late'"):
        d.swing_targets("mid")


@pytest.mark.parametrize("value, what", [
    (float("nan"), "not a finite number"),
    (float("inf"), "not a finite number"),
    (-0.1, "out of range"),
    (2.5, "out of range"),
    ("fast", "not a number"),
    (None, "not a number"),
])
def test_bad_swing_duration_names_field_value_and_range(value, what):
    with pytest.raises(ControlParameterError) as e:
        _example().replace(swing_duration_s=value)
    msg = str(e.value)
    assert e.value.field == "swing_duration_s"
    assert msg.startswith("swing_duration_s = ")
    assert what in msg
    assert "allowed [0.2, 1.5] s" in msg


def test_range_messages_name_multiples_of_pi():
    # a knee given in degrees (e.g. 180) is the typical convention error the ranges catch
    with pytest.raises(ControlParameterError, match=r"late_swing_knee_target_rad = 180 rad is out of range: "
                                                    r"allowed \[pi/2 = 1.5708, 5pi/2 = 7.8540\] rad"):
        _example().replace(late_swing_knee_target_rad=180.0)


def test_negative_initial_speed_is_refused_but_zero_is_allowed():
    # v_init = 0 means no initial push; a negative speed would push the model backwards.
    assert _example().replace(initial_speed_m_s=0.0).initial_speed_m_s == 0.0
    with pytest.raises(ControlParameterError, match=r"initial_speed_m_s = -1 m/s is out of range: allowed \[0, 3\] m/s"):
        _example().replace(initial_speed_m_s=-1.0)


def test_unknown_field_is_refused():
    with pytest.raises(ControlParameterError, match="unknown control parameter"):
        check_value("step_duration", 0.5)
    with pytest.raises(ControlParameterError, match="unknown control parameter.*step_duration"):
        _example().replace(step_duration=0.5)


def test_every_range_holds_the_reference_default_with_margin():
    # The declared ranges are meant to be wide: the reference gait lies strictly inside each.
    d = ControlParameters.reference_default()
    for spec in FIELDS:
        v = getattr(d, spec.name)
        assert spec.low < v < spec.high, spec.name
