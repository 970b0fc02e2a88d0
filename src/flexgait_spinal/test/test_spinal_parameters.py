"""Spinal parameter sets: the declared layout, named access, exact round trips and error messages."""
import numpy as np
import pytest
import yaml

from flexgait_spinal.parameters import NAMES, SpinalParameterError, SpinalParameters, parameter_set_path


@pytest.fixture(scope="module")
def ref():
    return SpinalParameters.load("reference")


def test_layout_is_the_reference_index_order(ref):
    # MODEL_REFERENCE 4.4: 1-11 BasisStim (HAB..TA), 12-14 CompliantLeg, 15 CompliantLegLat,
    # 16-21 PreventKneeOverextension, 22-23 BalanceTrunk, 24-27 BalanceTrunkLat
    assert len(NAMES) == 27 and SpinalParameters.names == NAMES
    assert NAMES[0] == "basis_stim_HAB" and NAMES[10] == "basis_stim_TA"
    assert NAMES[11:14] == ("cl_gain_GLU", "cl_gain_VAS", "cl_gain_SOL")
    assert NAMES[14] == "cl_lat_gain_HAB"
    assert NAMES[15] == "pko_gain_HAM" and NAMES[20] == "pko_gain_GAS"
    assert NAMES[21:23] == ("fmch_gain_RF", "fmch_gain_HAM")
    assert NAMES[23] == "lat_trunk_kp_HAB" and NAMES[26] == "lat_trunk_kd_HAD"
    assert [s.index for s in ref.specs] == list(range(1, 28))


def test_values_match_the_published_table(ref):
    # spot checks against MODEL_REFERENCE section 11 (printed with 5 significant digits)
    for name, published in [("basis_stim_VAS", 0.033383), ("cl_gain_VAS", 6.0916e-4), ("cl_lat_gain_HAB", 1.1124e-4),
                            ("pko_lBFSH_offset_VAS", 5.0807), ("pko_lBFSH_offset_BFSH", 2.8703),
                            ("fmch_gain_RF", 2.20196), ("lat_trunk_kp_HAB", 4.26930), ("lat_trunk_kd_HAD", 0.26328)]:
        assert ref[name] == pytest.approx(published, rel=2e-5), name


def test_named_access(ref):
    v = ref.to_vector()
    assert ref["cl_gain_SOL"] == v[13]
    assert ref.as_dict()["fmch_gain_HAM"] == v[22]
    np.testing.assert_array_equal(ref.group("compliant_leg"), v[11:14])
    q = ref.replace(cl_gain_VAS=0.0)
    assert q["cl_gain_VAS"] == 0.0 and q["cl_gain_GLU"] == ref["cl_gain_GLU"]
    with pytest.raises(KeyError, match="unknown spinal parameter 'cl_gain_XYZ'.*cl_gain_GLU"):
        ref["cl_gain_XYZ"]
    with pytest.raises(KeyError, match="unknown parameter group"):
        ref.group("nope")


def test_vector_round_trip_is_exact(ref):
    v = ref.to_vector()
    q = ref.from_vector(v)
    assert np.array_equal(q.to_vector(), v) and q == ref
    # any finite vector survives bit for bit (values with full 53-bit mantissas)
    rng = np.random.default_rng(7)
    w = rng.uniform(-1.0, 1.0, 27) * 10.0 ** rng.integers(-8, 3, 27)
    assert ref.from_vector(w).to_vector().tobytes() == w.tobytes()
    # the vector returned is a copy: editing it leaves the set alone
    v[0] = 123.0
    assert ref["basis_stim_HAB"] != 123.0


def test_file_round_trip_is_exact(ref, tmp_path):
    rng = np.random.default_rng(3)
    lo, hi = ref.bounds()
    p = ref.from_vector(lo + (hi - lo) * rng.random(27))   # full-precision values inside the box
    path = p.save(tmp_path / "set.yaml")
    q = SpinalParameters.load(path)
    assert q == p and q.to_vector().tobytes() == p.to_vector().tobytes()
    assert q.constants == ref.constants


def test_bounds_follow_the_stated_rules(ref):
    lo, hi = ref.bounds()
    v = ref.to_vector()
    assert np.all(lo <= v) and np.all(v <= hi)
    for k, name in enumerate(NAMES):
        if name.startswith("basis_stim_"):
            assert (lo[k], hi[k]) == (0.0, 0.1)
        elif "offset" in name:
            # thresholds: 0.5 .. 1.5 x reference, three significant digits
            assert lo[k] == pytest.approx(0.5 * v[k], rel=5e-3) and hi[k] == pytest.approx(1.5 * v[k], rel=5e-3)
        else:
            # gains: 0 .. about 5 x reference, two significant digits
            assert lo[k] == 0.0 and hi[k] == pytest.approx(5.0 * v[k], rel=5e-2)


def test_from_vector_rejects_bad_vectors(ref):
    with pytest.raises(SpinalParameterError, match="expected 27 spinal parameter values.*got 26"):
        ref.from_vector(np.zeros(26))
    bad = ref.to_vector()
    bad[13] = np.nan
    with pytest.raises(SpinalParameterError, match="not finite: cl_gain_SOL"):
        ref.from_vector(bad)


def _write(tmp_path, mutate):
    raw = yaml.safe_load(parameter_set_path("reference").read_text())
    mutate(raw)
    p = tmp_path / "bad.yaml"
    p.write_text(yaml.safe_dump(raw, sort_keys=False))
    return p


def _entry(raw, name):
    return next(e for e in raw["parameters"] if e["name"] == name)


@pytest.mark.parametrize("mutate, message", [
    (lambda r: r["parameters"].pop(4), r"missing parameters \['basis_stim_HAM'\]"),
    (lambda r: _entry(r, "cl_gain_VAS").update(name="cl_gain_VASX"),
     r"unknown parameter 'cl_gain_VASX'; allowed: basis_stim_HAB"),
    (lambda r: r["parameters"].append(dict(_entry(r, "cl_gain_GLU"))), r"'cl_gain_GLU' appears twice"),
    (lambda r: _entry(r, "cl_gain_SOL").update(index=3), r"cl_gain_SOL.index: expected 14"),
    (lambda r: _entry(r, "fmch_gain_RF").update(value=50.0),
     r"fmch_gain_RF.value: 50.0 lies outside its bounds \[0.0, 11.0\]"),
    (lambda r: _entry(r, "fmch_gain_RF").update(value="big"), r"fmch_gain_RF.value: expected a number, got 'big'"),
    (lambda r: _entry(r, "fmch_gain_RF").pop("upper"), r"fmch_gain_RF: missing key 'upper'"),
    (lambda r: _entry(r, "fmch_gain_RF").update(lower=2.0, upper=1.0), r"expected lower < upper"),
    (lambda r: _entry(r, "fmch_gain_RF").update(colour="red"), r"unknown keys \['colour'\]"),
    (lambda r: r.pop("stretch_reflex"), r"missing section 'stretch_reflex'"),
    (lambda r: r["stretch_reflex"].update(K_l_per_m=0.0), r"stretch_reflex.K_l_per_m: expected a number > 0"),
    (lambda r: r["original_form"].update(output_clip=[0.5]), r"output_clip: expected \[lower, upper\]"),
    (lambda r: r["original_form"].update(stance_module_clip=[1.0, 0.01]),
     r"stance_module_clip: expected lower < upper"),
    (lambda r: r["original_form"].pop("leg_load_filter_time_constant_s"),
     r"missing key 'leg_load_filter_time_constant_s'"),
    (lambda r: r.update(parameters={"a": 1}), r"'parameters' must be a list of 27 entries"),
])
def test_bad_entries_are_named(tmp_path, mutate, message):
    with pytest.raises(SpinalParameterError, match=message):
        SpinalParameters.load(_write(tmp_path, mutate))


def test_missing_and_corrupt_files(tmp_path):
    with pytest.raises(SpinalParameterError, match="spinal parameter file not found: .*nope.yaml"):
        SpinalParameters.load(tmp_path / "nope.yaml")
    with pytest.raises(SpinalParameterError, match=r"unknown spinal parameter set 'fancy'.*\['reference'\]"):
        SpinalParameters.load("fancy")
    p = tmp_path / "corrupt.yaml"
    p.write_text("parameters: [ {index: 1, name: \n")
    with pytest.raises(SpinalParameterError, match="cannot read spinal parameter file"):
        SpinalParameters.load(p)
    p.write_text("- just\n- a list\n")
    with pytest.raises(SpinalParameterError, match="expected a mapping at the top level"):
        SpinalParameters.load(p)


def test_original_form_refuses_a_resting_level(tmp_path, make_cord):
    p = SpinalParameters.load(_write(tmp_path, lambda r: r["stretch_reflex"].update(h=0.05)))
    with pytest.raises(SpinalParameterError, match="original form has no resting level"):
        make_cord("original", parameters=p)
    assert make_cord("paper", parameters=p).parameters.constants.h == 0.05
