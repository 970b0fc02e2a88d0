"""experiments/gait_direction: the original library's gait-space directions and shifted walks."""
from __future__ import annotations

import math

import pytest

from flexgait_bringup.experiments import gait_direction as gd
from flexgait_bringup.inprocess import InProcessRunner
from flexgait_bringup.parameter_set import ParameterSet
from flexgait_supraspinal.control_parameters import ControlParameterError, ControlParameters
from flexgait_supraspinal.library import BasisPoint, load_library, library_from_points


def test_the_fit_recovers_parameters_that_are_linear_in_the_gait(tmp_path):
    # a library whose every control parameter is an exact linear function of the row's gait,
    # p = base + c * (cadence - 110) + s * (step_length - 0.7), at the original rows' gaits (which
    # span the plane): least squares must return 10 c per 10 steps/min and 0.1 s per 0.1 m
    base = ParameterSet.load("self_selected").control.to_dict()
    names = list(base)
    c = {n: 1e-4 * (i + 1) for i, n in enumerate(names)}
    s = {n: -2e-3 * (i + 1) for i, n in enumerate(names)}
    c["late_swing_knee_target_rad"] = s["late_swing_knee_target_rad"] = 0.0   # at its upper bound
    c["swing_ankle_target_rad"], s["swing_ankle_target_rad"] = 5e-4, 1e-2
    pts = []
    for p in load_library().points:
        cad, sl = p.cadence_steps_per_min, p.step_length_m
        ctl = ControlParameters(**{n: base[n] + c[n] * (cad - 110.0) + s[n] * (sl - 0.7) for n in names})
        pts.append(BasisPoint(ctl, cad, sl, source="synthetic"))
    f = library_from_points(pts).write(tmp_path / "linear.csv")
    d = gd.directions(f)
    for n in names:
        assert d["cadence"][n] == pytest.approx(10.0 * c[n], abs=1e-9), n
        assert d["step_length"][n] == pytest.approx(0.1 * s[n], abs=1e-9), n


def test_the_original_library_raises_cadence_with_a_shorter_swing():
    # what the paper's library shows by eye (fig. 5: faster gaits have shorter swings): the fit's
    # swing duration falls as the cadence rises
    d = gd.directions()
    assert d["cadence"]["swing_duration_s"] < 0.0


def test_no_shift_walks_the_set_itself_and_a_shift_out_of_range_is_refused():
    row = gd.walk(("self_selected", "cadence", 0.0, 3.0, 45.0))
    own = InProcessRunner(ParameterSet.load("self_selected")).run(3.0).summary()
    assert (row["cadence_steps_per_min"], row["step_length_m"], row["speed_m_s"]) == \
        (own["cadence_steps_per_min"], own["step_length_m"], own["speed_m_s"])
    # 50 x 10 steps/min asks for about 3.7 m/s more initial speed and a 3 s shorter swing, far
    # outside the allowed ranges: refused with the first field's name and range, not walked
    far = gd.walk(("self_selected", "cadence", 50.0, 3.0, 45.0))
    assert "fell" not in far and "out of range" in far["refused"] and "allowed" in far["refused"]
    with pytest.raises(ControlParameterError):
        gd.shifted(ParameterSet.load("self_selected").control, gd.directions()["cadence"], 50.0)


def test_start_control_prints_flags_that_rebuild_the_shifted_set(capsys):
    assert gd.main(["self_selected", "--start-control", "0.5"]) == 0
    flags = capsys.readouterr().out.split()
    values = dict(f.split("=") for f in flags if f != "--start-control")
    want = gd.shifted(ParameterSet.load("self_selected").control, gd.directions()["cadence"], 0.5).to_dict()
    assert values and all(math.isclose(float(v), want[k], rel_tol=1e-8) for k, v in values.items())
