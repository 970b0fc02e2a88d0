"""`recheck_sets --write`: the regeneration path of the shipped sets' recorded evaluations."""
from __future__ import annotations

import shutil

import pytest
import yaml

from flexgait_bringup.experiments import recheck_sets
from flexgait_bringup.parameter_set import ParameterSet, shipped_path


def test_write_records_the_new_evaluation_and_keeps_the_old_one(tmp_path, monkeypatch):
    src = shipped_path("self_selected")
    copy = tmp_path / "self_selected.yaml"
    shutil.copy(src, copy)
    named = yaml.safe_load(src.read_text()).get("library")
    if named:                                       # the set's library, next to the copy as it is shipped
        shutil.copy(src.with_name(named), tmp_path / named)
    monkeypatch.setattr(recheck_sets, "shipped_path", lambda name: tmp_path / f"{name}.yaml")
    before = yaml.safe_load(copy.read_text())
    new20 = {"cost": 501.0, "fell": False, "x_fall_m": 20.0, "speed_m_s": 1.0, "cadence_steps_per_min": 100.0,
             "step_length_m": 0.6, "d_steady": 1.0, "wall_s": 3.0}
    check = dict(new20, x_fall_m=100.0)
    recheck_sets.write_recheck({"set": "self_selected", "eval20": new20, "eval_check": check}, "a test change")
    after = yaml.safe_load(copy.read_text())
    prov = after["provenance"]
    key = "measures_20s" if "measures_20s" in before["provenance"] else "measures"
    assert prov[key] == {k: v for k, v in new20.items() if k != "wall_s"}        # wall time is not a result
    assert prov["check"]["x_fall_m"] == 100.0
    entry = prov["rechecked"][0]
    assert entry["why"] == "a test change" and entry[f"previous_{key}"] == before["provenance"][key]
    assert entry["previous_check"] == before["provenance"].get("check")
    # the parameters themselves are untouched, and the file still loads as a parameter set
    assert after["spinal"] == before["spinal"] and after["control"] == before["control"]
    assert ParameterSet.load(copy).control == ParameterSet.load(src).control
    assert copy.read_text().startswith("#")                                   # the header comment kept


def test_write_needs_a_reason():
    assert recheck_sets.main(["--write"]) == 2
    with pytest.raises(SystemExit):
        recheck_sets.main(["--sets", "no_such_set", "--bogus"])
