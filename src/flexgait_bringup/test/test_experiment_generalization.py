"""`flexgait experiment generalization`: its lattice, success rule and error bookkeeping."""
from __future__ import annotations

import pytest

from experiment_cli import walk_then_refuse
from flexgait_bringup.experiments.generalization import GeneralizationInputError, summarize, targets


def test_the_coarse_lattice_is_the_papers_19_points_inside_the_widened_region():
    pts = targets("coarse")
    assert len(pts) == 19
    # the widened intervals: cadence 91-135 +- 4.4, step length 0.625-0.925 +- 0.03, speed 1.105-1.80 +- 0.0695
    for c, s in pts:
        assert 86.6 - 1e-9 <= c <= 139.4 + 1e-9 and 0.595 - 1e-9 <= s <= 0.955 + 1e-9
        assert 1.0355 - 1e-9 <= c * s / 60 <= 1.8695 + 1e-9
    assert (86.6, 0.775) in [(round(c, 4), round(s, 4)) for c, s in pts]      # a corner of the cadence range
    assert len(targets("fine")) == 329
    # the paper's names by count: 19 is the coarse lattice; 340 the fine one (329 here, no evenly
    # spaced lattice under the paper's rule has 340)
    assert targets("19") == pts and len(targets("340")) == 329
    with pytest.raises(GeneralizationInputError, match="allowed coarse, fine, basis"):
        targets("100")


def test_the_basis_grid_is_the_librarys_points_each_given_its_own_set():
    from flexgait_supraspinal.library import load_library

    lib = load_library()
    pts = targets("basis", lib)
    assert len(pts) == len(lib) == 98 and pts[5] == (lib.points[5].cadence_steps_per_min, lib.points[5].step_length_m)
    # at its own point a basis set is returned unchanged by both methods (weights all 0, or one 1)
    for k in (0, 5, 97):
        for method in ("original", "simplex"):
            assert lib.interpolate(*pts[k], method=method).parameters == lib.points[k].parameters
    with pytest.raises(GeneralizationInputError, match="name the library"):
        targets("basis")


def test_success_and_errors_are_counted_as_the_paper_does():
    # two stable walks with errors (+1, -0.02) and (-3, +0.04), one fall, one refused target:
    # 2 stable; |errors| mean 2 +- 1 steps/min and 0.03 +- 0.01 m (population SD)
    base = {"fall_time_s": None, "cadence_steps_per_min": 0.0, "step_length_m": 0.0, "refused": ""}
    rs = [dict(base, fell=False, error_cadence=1.0, error_step_length_m=-0.02),
          dict(base, fell=False, error_cadence=-3.0, error_step_length_m=0.04),
          dict(base, fell=True, fall_time_s=2.0, error_cadence=None, error_step_length_m=None),
          dict(base, fell=None, error_cadence=None, error_step_length_m=None, refused="outside")]
    s = summarize(rs)
    assert (s["targets"], s["stable"], s["refused"]) == (4, 2, 1)
    assert s["abs_error_cadence_mean_sd"] == pytest.approx((2.0, 1.0))
    assert s["abs_error_step_length_m_mean_sd"] == pytest.approx((0.03, 0.01))


def test_the_command_walks_the_coarse_grid_and_writes_its_results(tmp_path):
    p, s = walk_then_refuse("generalization", ["--grid", "coarse", "--duration", "0.5"], tmp_path,
                            ["--duration", "-5"], "--duration -5")
    assert s["targets"] == 19 and 0 <= s["stable"] <= 19 and "of 19 stable" in p.stdout
    assert (tmp_path / "generalization.csv").read_text().count("\n") == 20


def test_the_simplex_method_is_walked_and_recorded_and_an_unknown_method_refused(tmp_path):
    from flexgait_supraspinal.control_parameters import ControlParameterError
    from flexgait_supraspinal.library import load_library

    p, s = walk_then_refuse("generalization", ["--grid", "coarse", "--duration", "0.5", "--method", "simplex"],
                            tmp_path, ["--method", "linear"], "--method 'linear'")
    assert s["method"] == "simplex" and "original-simplex, coarse grid" in p.stdout
    # a target is refused exactly where the library's simplex recombination gives no valid set
    lib = load_library()
    invalid = 0
    for c, sl in targets("coarse"):
        try:
            lib.interpolate(c, sl, method="simplex", allow_extrapolation=True)
        except ControlParameterError:
            invalid += 1
    assert s["refused"] == invalid


def test_switch_from_walks_the_set_then_switches_and_refuses_a_switch_outside_the_walk(tmp_path):
    p, s = walk_then_refuse("generalization", ["--grid", "coarse", "--duration", "1.0", "--method", "simplex",
                                               "--switch-from", "self_selected", "--switch-at", "0.5"],
                            tmp_path, ["--switch-at", "1.5"], "--switch-at 1.5")
    assert (s["switch_from"], s["switch_at_s"]) == ("self_selected", 0.5)
    assert "switched at 0.5 s from self_selected" in p.stdout
    # a walk of 1 s that starts as the shipped set walks: it does not fall before its switch
    import csv

    rows = list(csv.DictReader((tmp_path / "generalization.csv").open()))
    assert len(rows) == 19
    assert all(r["fall_time_s"] == "" or float(r["fall_time_s"]) > 0.5 for r in rows)


def test_a_campaign_points_error_is_zero_because_label_and_error_use_one_measure():
    # A campaign labels its point with the original's measures of the 20 s eq. 15 walk from rest;
    # the experiment walks the same set from rest and measures it the same way, so the error at
    # that point is exactly zero (the per-step means, another measure, differ).
    from flexgait_bringup.experiments.generalization import _walk
    from flexgait_supraspinal.library import GaitLibrary

    from flexgait_bringup.verbs.walk import default_parameter_set
    from flexgait_bringup.parameter_set import ParameterSet

    lib = GaitLibrary.load(ParameterSet.load(default_parameter_set()).library)
    k = next(i for i, p in enumerate(lib.points) if p.source.startswith("campaign:"))
    r = _walk((k + 1, targets("basis", lib)[k], lib, 20.0, "simplex", None))
    assert r["fell"] is False and r["error_cadence"] == 0.0 and r["error_step_length_m"] == 0.0
    assert r["per_step_cadence_steps_per_min"] is not None


def test_write_library_keeps_the_basis_points_that_walked_as_they_were(tmp_path):
    # the bookkeeping of --write-library: rows 2 and 4 of five fell (results as the walks give
    # them, in row order), so rows 1, 3, 5 are written, their sets and labels bit for bit, the
    # check in their notes; a grid other than basis is refused before anything walks
    from flexgait_bringup.experiments.generalization import GeneralizationInputError, _write_walking, run
    from flexgait_supraspinal.library import GaitLibrary, library_from_points, load_library

    lib = library_from_points(load_library().points[:5])
    results = [{"fell": f} for f in (False, True, False, True, False)]
    path = _write_walking(lib, results, str(tmp_path / "kept.csv"), 25.0, ("self_selected", 10.0, None))
    kept = GaitLibrary.load(path)
    assert [p.parameters for p in kept.points] == [lib.points[k].parameters for k in (0, 2, 4)]
    assert (kept.gait == lib.gait[[0, 2, 4]]).all()
    assert all("kept: walks 25 s with a live switch into it at 10 s from self_selected" in p.notes for p in kept.points)
    with pytest.raises(GeneralizationInputError, match="fewer than the 3"):
        _write_walking(lib, [{"fell": True}] * 4 + [{"fell": False}], str(tmp_path / "few.csv"), 20.0, None)
    with pytest.raises(GeneralizationInputError, match="--grid basis only"):
        run("original", "coarse", 0.5, str(tmp_path / "out"), 1, write_library=str(tmp_path / "x.csv"))
    assert not (tmp_path / "out").exists()
