"""The shipped walking parameter sets still do what their provenance says.

Each set records the cost and measures of its 20 s evaluation when it was found. The model is
deterministic, so the same code must give the same numbers to the last bit; a change anywhere in
plant, spinal cord, planner or measures that alters a trajectory shows up here first (and then
the sets must be re-validated, or re-optimized, and their files updated).
"""
from __future__ import annotations


import pytest
import yaml

from flexgait_bringup.experiments.recheck_sets import evaluation_config, recorded_measures
from flexgait_bringup.optimize.evaluation import evaluate
from flexgait_bringup.parameter_set import ParameterSet, shipped_path

SETS = sorted(p.stem for p in shipped_path("x").parent.glob("*.yaml"))


def test_the_self_selected_set_is_shipped():
    assert "self_selected" in SETS


@pytest.mark.parametrize("name", SETS)
def test_a_shipped_set_reproduces_its_recorded_evaluation(name):
    prov = yaml.safe_load(shipped_path(name).read_text())["provenance"]
    recorded = recorded_measures(prov)
    assert recorded, f"{name}: no recorded 20 s measures in its provenance"
    ps = ParameterSet.load(name)
    r = evaluate(ps.to_vector(), evaluation_config(prov), ps)
    assert not r.fell
    for key in ("cost", "x_fall_m", "speed_m_s", "cadence_steps_per_min", "step_length_m", "d_steady"):
        assert getattr(r, key) == recorded[key], key


def _names_a_library(name: str) -> bool:
    return bool(yaml.safe_load(shipped_path(name).read_text()).get("library"))


def test_only_switch_in_sets_stand_outside_a_gait_library():
    # a set found by switch-in evaluations is kept out of the library on purpose (adding it would
    # change the gait that library targets such as `make walk`'s interpolate); every other set
    # must belong to one
    outside = [n for n in SETS if not _names_a_library(n)]
    for name in outside:
        prov = yaml.safe_load(shipped_path(name).read_text())["provenance"]
        assert prov.get("switch_in", {}).get("from"), f"{name} names no gait library and is no switch-in set"
    assert len(outside) < len(SETS)


@pytest.mark.parametrize("name", [n for n in SETS if _names_a_library(n)])
def test_a_shipped_set_names_a_library_it_belongs_to(name):
    ps = ParameterSet.load(name)
    from flexgait_supraspinal.library import GaitLibrary

    lib = GaitLibrary.load(ps.library)
    # the library's rows are gaits of this body, the set's own among them
    assert ps.control in [p.parameters for p in lib.points]


def test_a_set_names_how_its_library_is_interpolated_and_keeps_it_through_save(tmp_path):
    import dataclasses

    from flexgait_bringup.parameter_set import ParameterSetError

    ps = ParameterSet.load("self_selected")
    assert ps.library_method == "simplex"                       # the shipped body's choice (GAIT_LIBRARY.md)
    assert ParameterSet.reference().library_method == "original"  # the paper's, where a set says nothing
    back = ParameterSet.load(ps.save(tmp_path / "copy.yaml"))
    assert back.library_method == "simplex" and back.library == ps.library
    assert ParameterSet.load(dataclasses.replace(ps, library_method="original").save(tmp_path / "o.yaml")
                             ).library_method == "original"
    bad = tmp_path / "bad.yaml"
    bad.write_text((tmp_path / "copy.yaml").read_text().replace("library_method: simplex", "library_method: spline"))
    with pytest.raises(ParameterSetError, match="library_method 'spline'.*allowed original, paper, nearest, simplex"):
        ParameterSet.load(bad)
