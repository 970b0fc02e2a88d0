"""Gait library: file format, the human region, the covered region, the three interpolation
methods (with the worked vectors of MODEL_REFERENCE 7.2), refusals, and the CLI verb."""
import csv
import json
import math

import numpy as np
import pytest

from flexgait_supraspinal import gait_region
from flexgait_supraspinal.control_parameters import ControlParameterError, ControlParameters
from flexgait_supraspinal.library import (
    COLUMNS,
    BasisPoint,
    GaitLibrary,
    GaitTargetError,
    LibraryFileError,
    interpolate,
    library_from_points,
    load_library,
)


@pytest.fixture(scope="module")
def lib() -> GaitLibrary:
    return load_library()


# --- the shipped library ---------------------------------------------------------------------

def test_shipped_library_has_the_original_98_points_and_their_ranges(lib):
    # MODEL_REFERENCE 7.1 prints min and max of every column of dataset.mat (98 x 12).
    assert len(lib) == 98
    s = lib.summary()["ranges"]
    printed = {  # column: (min, max, printed decimals)
        "v_init": (1.0789, 1.6141, 4), "stepDur": (0.5000, 0.7723, 4), "propulsion": (0.0, 1.4831, 4),
        "theta0": (2.7000, 3.0242, 4), "Target13_hip": (1.7889, 3.2758, 4), "Target13_knee": (6.28146, 6.28319, 5),
        "Target13_ankle": (1.9890, 3.1398, 4), "Target02_hip": (4.0218, 4.7483, 4),
        "Target02_knee": (2.7841, 4.8000, 4), "Target02_ankle": (1.9890, 3.1398, 4),
        "cadence_steps_per_min": (87.635, 138.404, 3), "step_length_m": (0.52288, 0.96515, 5),
    }
    for col, (lo, hi, dec) in printed.items():
        tol = 0.5 * 10 ** -dec
        assert s[col][0] == pytest.approx(lo, abs=tol), col
        assert s[col][1] == pytest.approx(hi, abs=tol), col


def test_shipped_library_says_where_each_row_comes_from(lib):
    # Each row is labelled as the original model's and keeps its dataset.mat row number, so
    # that the 1-based row numbers of MODEL_REFERENCE 7.2 can be traced.
    for i, p in enumerate(lib.points):
        assert p.source.startswith("original model")
        assert "ramadan_2021.slx" in p.measurement
        assert p.notes == f"dataset.mat row {i + 1} (1-based)"


def test_the_original_library_has_no_duplicate_gait_points(lib):
    # needed by the "basis point maps to itself" argument below (a unique nearest point)
    assert len(np.unique(lib.gait, axis=0)) == len(lib)


def test_human_region_counts_of_the_original_library(lib):
    # MODEL_REFERENCE 7.1: 83 of the 98 points lie inside the repo's polygon, 81 inside the
    # exact intersection of the three intervals.
    c, s = lib.gait[:, 0], lib.gait[:, 1]
    assert int(gait_region.in_human_region(c, s).sum()) == 83
    assert int(gait_region.in_human_region(c, s, exact=True).sum()) == 81
    assert lib.summary()["inside_human_region_polygon"] == 83


@pytest.mark.parametrize("cad, sl, inside", [
    (113.0, 0.775, True),   # centre of both intervals; speed 113 * 0.775 / 60 = 1.46 m/s
    (100.0, 0.925, True),   # on the top edge (boundaries count as inside)
    (91.0, 0.625, False),   # corner of the intervals, but speed 0.95 m/s < 1.105
    (135.0, 0.925, False),  # speed 2.08 m/s > 1.80
    (140.0, 0.700, False),  # cadence above 135
])
def test_human_region_point_tests(cad, sl, inside):
    assert gait_region.in_human_region(cad, sl) is inside
    assert gait_region.in_human_region(cad, sl, exact=True) is inside


def test_human_region_polygon_vertices_lie_on_its_boundary():
    for c, s in gait_region.HUMAN_REGION_POLYGON:
        assert gait_region.in_human_region(c, s)


def test_convex_hull_drops_interior_and_collinear_points():
    square = [(0, 0), (2, 0), (2, 2), (0, 2)]
    pts = square + [(1, 1), (1, 0), (0.5, 1.5)]  # interior point, edge midpoint, interior
    hull = gait_region.convex_hull(pts)
    assert sorted(map(tuple, hull.tolist())) == sorted(map(tuple, np.array(square, float).tolist()))
    with pytest.raises(ValueError, match="collinear"):
        gait_region.convex_hull([(0, 0), (1, 1), (2, 2)])


# --- interpolation ---------------------------------------------------------------------------

@pytest.mark.parametrize("method", ["original", "paper", "nearest"])
def test_every_basis_point_maps_to_itself(lib, method):
    # At a basis point's own gait, the nearest row is that row (distance 0, gait points are
    # unique), so n'_des = 0, the weights are 0 and m = m_1 exactly.
    for i, p in enumerate(lib.points):
        r = lib.interpolate(p.cadence_steps_per_min, p.step_length_m, method=method)
        assert r.neighbour_rows[0] == i
        assert r.parameters == p.parameters
        assert r.nearest_distance == 0.0


# MODEL_REFERENCE 7.2, computed there by an independent transcription of LinearCombinationsNN.m;
# rows are 1-based there, and p is printed to 4 decimals in library column order plus (cad, sl).
WORKED = [
    ((112.0, 0.76), [62, 65, 48, 90, 47],
     [1.2640, 0.6477, 0.2654, 2.9208, 2.5443, 6.2832, 2.3444, 4.1594, 3.8746, 2.3444, 112, 0.76]),
    ((111.0, 0.85), [25, 53, 57, 38, 66],
     [1.3332, 0.5556, 0.5753, 2.8853, 3.0872, 6.2832, 2.6919, 4.3180, 4.3907, 2.6919, 111, 0.85]),
]


@pytest.mark.parametrize("target, rows_1based, p", WORKED)
def test_original_method_reproduces_the_worked_vectors(lib, target, rows_1based, p):
    r = lib.interpolate(*target, method="original")
    assert list(r.neighbour_rows) == [k - 1 for k in rows_1based]
    assert r.parameters.to_library_vector() == pytest.approx(p[:10], abs=5e-5)
    assert (r.predicted_cadence_steps_per_min, r.predicted_step_length_m) == pytest.approx(p[10:], abs=1e-9)
    assert r.direction_rank == 2 and r.inside_covered_region
    # the affine weights of the combination sum to 1 by construction (m = m_1 + sum w_i (m_i - m_1))
    assert sum(r.coefficients) == pytest.approx(1.0, abs=1e-12)


def _affine_library(tmp_path=None):
    """A synthetic library whose parameters are an exact affine function of the gait, on a
    jittered grid (jitter avoids distance ties and collinear neighbour sets)."""
    base = ControlParameters.reference_default().to_library_vector()
    rng = np.random.default_rng(7)
    slope_c = np.array([0.004, -0.003, 0.01, 0.002, -0.01, 0.0, 0.005, 0.004, 0.01, 0.005])  # per step/min
    slope_s = np.array([0.5, 0.2, -0.5, 0.3, 1.0, 0.0, -0.4, 0.8, 1.0, -0.4])  # per m
    assert slope_c[6] == slope_c[9] and slope_s[6] == slope_s[9]  # one ankle value

    def m(c, s):
        return base + slope_c * (c - 110.0) + slope_s * (s - 0.75)

    pts = []
    for c in (95.0, 105.0, 115.0, 125.0):
        for s in (0.65, 0.75, 0.85):
            c_j, s_j = c + rng.uniform(-2, 2), s + rng.uniform(-0.02, 0.02)
            pts.append(BasisPoint(ControlParameters.from_library_vector(m(c_j, s_j)), c_j, s_j, "synthetic"))
    return library_from_points(pts), m


@pytest.mark.parametrize("method", ["original", "paper"])
def test_interpolation_reproduces_an_affine_parameter_map(method):
    # If m = A n + b exactly, then m'_i = A n'_i, so m_1 + sum alpha_i m'_i = A (n_1 + sum alpha_i n'_i) + b
    # = A n_des + b whenever the directions span the plane; the original's range normalization is
    # affine and its 1/|n'_i| scaling applies to both parts, so the same holds there.
    lib, m = _affine_library()
    for c, s in [(108.3, 0.71), (118.0, 0.80), (100.0, 0.78)]:
        r = lib.interpolate(c, s, method=method)
        assert r.direction_rank == 2
        assert r.parameters.to_library_vector() == pytest.approx(m(c, s), abs=1e-9)
        assert (r.predicted_cadence_steps_per_min, r.predicted_step_length_m) == pytest.approx((c, s), abs=1e-9)


@pytest.mark.parametrize("method", ["original", "paper"])
@pytest.mark.parametrize("n_points", [3, 4])
def test_a_small_library_interpolates_with_all_its_points(method, n_points):
    # a library being built up (3 or 4 learned gaits) uses every point; the affine-map argument
    # above holds for any neighbour set whose directions span the plane, and 3 non-collinear
    # points do
    full, m = _affine_library()
    pts = [full.points[i] for i in (0, 5, 10, 7)[:n_points]]
    lib = library_from_points(pts)
    c = float(np.mean([p.cadence_steps_per_min for p in pts]))
    s = float(np.mean([p.step_length_m for p in pts]))   # the centroid lies inside their hull
    r = lib.interpolate(c, s, method=method)
    assert len(r.neighbour_rows) == n_points and r.direction_rank == 2
    assert r.parameters.to_library_vector() == pytest.approx(m(c, s), abs=1e-9)


def test_a_two_point_library_cannot_interpolate():
    full, _ = _affine_library()
    lib = library_from_points(full.points[:2])
    with pytest.raises(LibraryFileError, match="at least 3 basis points"):
        lib.interpolate(100.0, 0.7, method="original", allow_extrapolation=True)


def test_paper_method_measures_distance_in_raw_units_and_original_in_normalized_units():
    # Target (110, 0.75); A is 1 step/min away in cadence, B 0.05 m in step length.
    # Raw distances: A 1.0, B 0.05 -> B nearest. Normalized (cadence / 44, step length / 0.3):
    # A 1/44 = 0.023, B 0.05/0.3 = 0.167 -> A nearest. Three far points make up the five.
    base = ControlParameters.reference_default()
    gaits = [(111.0, 0.75), (110.0, 0.80), (100.0, 0.65), (125.0, 0.70), (105.0, 0.90)]
    lib = library_from_points(BasisPoint(base, c, s, "synthetic") for c, s in gaits)
    assert lib.interpolate(110.0, 0.75, method="original").neighbour_rows[0] == 0
    assert lib.interpolate(110.0, 0.75, method="paper").neighbour_rows[0] == 1
    assert lib.interpolate(110.0, 0.75, method="nearest").neighbour_rows == (0,)


def test_nearest_method_returns_the_nearest_row_unchanged(lib):
    # (112, 0.76): the worked example's nearest row is 62 (1-based)
    r = lib.interpolate(112.0, 0.76, method="nearest")
    assert r.neighbour_rows == (61,)
    assert r.parameters == lib.points[61].parameters
    assert r.coefficients == (1.0,)


def test_module_level_interpolate_uses_the_shipped_library():
    r = interpolate(112.0, 0.76)
    assert r.neighbour_rows == (61, 64, 47, 89, 46)


def test_original_method_gives_a_valid_set_everywhere_in_the_covered_region(lib):
    # The control-parameter ranges were chosen wide enough that interpolation inside the
    # library never trips them; check it on a 2 steps/min x 0.02 m grid over the hull.
    n = 0
    for c in np.arange(86.0, 141.0, 2.0):
        for s in np.arange(0.52, 0.98, 0.02):
            if lib.covers(c, s):
                lib.interpolate(c, s, method="original")
                n += 1
    assert n > 300  # the hull spans roughly 45 steps/min x 0.35 m, i.e. well over 300 grid points


# --- refusals --------------------------------------------------------------------------------

@pytest.mark.parametrize("cad, sl, field, shown", [
    (float("nan"), 0.8, "cadence_steps_per_min", "nan"),
    (float("inf"), 0.8, "cadence_steps_per_min", "inf"),
    (110.0, -0.7, "step_length_m", "-0.7"),
    (0.0, 0.8, "cadence_steps_per_min", "= 0 "),
    (110.0, float("nan"), "step_length_m", "nan"),
    ("fast", 0.8, "cadence_steps_per_min", "'fast'"),
])
def test_invalid_targets_are_refused_naming_field_and_range(lib, cad, sl, field, shown):
    with pytest.raises(GaitTargetError) as e:
        lib.interpolate(cad, sl, allow_extrapolation=True)  # refused even when extrapolating
    assert e.value.field == field
    msg = str(e.value)
    assert f"target {field} " in msg and shown in msg
    assert "expected a finite number in (0, 300] steps/min" in msg or "expected a finite number in (0, 3] m" in msg


def test_target_outside_the_covered_region_is_refused_with_the_covered_ranges(lib):
    # cadence 150 exceeds the library's largest cadence 138.404 (MODEL_REFERENCE 7.1), so the
    # target is outside the hull; the message gives the ranges printed to 1 and 3 decimals.
    with pytest.raises(GaitTargetError) as e:
        lib.interpolate(150.0, 0.8)
    msg = str(e.value)
    assert "cadence 150 steps/min, step length 0.8 m" in msg
    assert "87.6-138.4 steps/min" in msg and "0.523-0.965 m" in msg
    assert "allow_extrapolation=True" in msg
    r = lib.interpolate(150.0, 0.8, allow_extrapolation=True)
    assert r.extrapolated and not r.inside_covered_region and not r.inside_human_region


def test_target_inside_the_ranges_but_outside_the_hull_is_refused(lib):
    # (90, 0.55) lies within the library's cadence and step-length ranges but in the corner of
    # short slow steps the paper says was rarely found. Every library point satisfies
    # s + 0.0088 (c - 90) > 0.74, so their convex hull does too; the target gives 0.55.
    g = lib.gait
    assert np.all(g[:, 1] + 0.0088 * (g[:, 0] - 90.0) > 0.74)
    assert 0.55 + 0.0088 * (90.0 - 90.0) < 0.74
    assert not lib.covers(90.0, 0.55)
    with pytest.raises(GaitTargetError, match="outside the region"):
        lib.interpolate(90.0, 0.55)


def test_unknown_method_is_refused(lib):
    with pytest.raises(ValueError, match="method must be one of original, paper, nearest"):
        lib.interpolate(112.0, 0.76, method="linear")


def test_far_extrapolation_that_leaves_a_parameter_range_is_refused():
    # In the affine library T_sw falls by 0.003 s per step/min from 0.58 s at 110 steps/min, so
    # at 250 steps/min it would be 0.58 - 0.42 = 0.16 s < 0.2 s, the lower limit.
    lib, m = _affine_library()
    assert m(250.0, 0.75)[1] < 0.2
    with pytest.raises(ControlParameterError, match=r"interpolation \(original\) .* swing_duration_s .* out of range"):
        lib.interpolate(250.0, 0.75, allow_extrapolation=True)


# --- files -----------------------------------------------------------------------------------

def test_write_then_load_round_trips_exactly(lib, tmp_path):
    p = lib.write(tmp_path / "lib.csv")
    back = GaitLibrary.load(p)
    assert np.array_equal(back.parameter_matrix, lib.parameter_matrix)
    assert np.array_equal(back.gait, lib.gait)
    assert back.points == lib.points


def _write_rows(path, header, rows):
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(header)
        w.writerows(rows)
    return path


def _good_row():
    v = ControlParameters.reference_default().to_library_vector()
    return [repr(float(x)) for x in v] + ["101", "0.86", "test", "", "", ""]


def test_missing_file_is_reported(tmp_path):
    with pytest.raises(LibraryFileError, match="gait library file not found: .*nope.csv"):
        GaitLibrary.load(tmp_path / "nope.csv")


def test_missing_column_is_reported(tmp_path):
    header = [c for c in COLUMNS if c != "theta0"]
    row = [x for c, x in zip(COLUMNS, _good_row()) if c != "theta0"]
    p = _write_rows(tmp_path / "l.csv", header, [row])
    with pytest.raises(LibraryFileError, match="missing column\\(s\\) theta0; expected the columns v_init"):
        GaitLibrary.load(p)


def test_the_reference_csv_layout_without_provenance_is_reported(tmp_path):
    # the 12-column layout of MODEL_REFERENCE's CSV names the gait columns without units
    header = list(COLUMNS[:10]) + ["cadence", "step_length"]
    p = _write_rows(tmp_path / "l.csv", header, [_good_row()[:12]])
    with pytest.raises(LibraryFileError, match="missing column\\(s\\) cadence_steps_per_min, step_length_m, source"):
        GaitLibrary.load(p)


@pytest.mark.parametrize("column, text, expected", [
    ("stepDur", "0.5x", "line 3: column stepDur: '0.5x' is not a number"),
    ("propulsion", "nan", "line 3: column propulsion: 'nan' is not a finite number"),
    ("step_length_m", "-0.8", "line 3: column step_length_m: -0.8 must be > 0"),
    ("Target02_ankle", "2.0", "line 3: Target13_ankle = .* and Target02_ankle = 2.0 differ"),
    ("stepDur", "3.0", "line 3: swing_duration_s = 3 s is out of range"),
    ("source", "", "line 3: column source is empty"),
])
def test_corrupt_row_is_reported_with_line_and_column(tmp_path, column, text, expected):
    bad = _good_row()
    bad[COLUMNS.index(column)] = text
    p = _write_rows(tmp_path / "l.csv", COLUMNS, [_good_row(), bad])  # header line 1, rows lines 2, 3
    with pytest.raises(LibraryFileError, match=expected):
        GaitLibrary.load(p)


def test_row_with_wrong_cell_count_and_empty_files_are_reported(tmp_path):
    p = _write_rows(tmp_path / "l.csv", COLUMNS, [_good_row()[:-1]])
    with pytest.raises(LibraryFileError, match="line 2: 15 cells, the header has 16"):
        GaitLibrary.load(p)
    (tmp_path / "e.csv").write_text("")
    with pytest.raises(LibraryFileError, match="empty file"):
        GaitLibrary.load(tmp_path / "e.csv")
    _write_rows(tmp_path / "h.csv", COLUMNS, [])
    with pytest.raises(LibraryFileError, match="no basis points follow"):
        GaitLibrary.load(tmp_path / "h.csv")


# --- the CLI verb ----------------------------------------------------------------------------

def _cli(argv, capsys):
    from flexgait_bringup.cli import main

    rc = main(argv)
    out, err = capsys.readouterr()
    return rc, out, err


def test_cli_interpolate_prints_named_parameters(capsys):
    rc, out, err = _cli(["library", "interpolate", "--cadence", "112", "--step-length", "0.76"], capsys)
    assert rc == 0 and err == ""
    assert "rows 61 64 47 89 46" in out  # worked vector 1, 0-based
    # p(2) = stepDur = 0.6477 in the worked vector
    line = next(x for x in out.splitlines() if x.strip().startswith("swing_duration_s"))
    assert float(line.split()[1]) == pytest.approx(0.6477, abs=5e-5)


def test_cli_interpolate_json(capsys):
    rc, out, _ = _cli(["library", "interpolate", "--cadence", "111", "--step-length", "0.85", "--json"], capsys)
    assert rc == 0
    d = json.loads(out)
    assert d["neighbour_rows"] == [24, 52, 56, 37, 65]  # worked vector 2, 0-based
    assert d["early_swing_knee_target_rad"] == pytest.approx(4.3907, abs=5e-5)  # p(9)
    assert d["swing_ankle_target_rad"] == pytest.approx(2.6919, abs=5e-5)  # p(7) = p(10)


@pytest.mark.parametrize("argv, fragment", [
    (["--cadence", "150", "--step-length", "0.8"], "outside the region"),
    (["--cadence", "nan", "--step-length", "0.8"], "target cadence_steps_per_min = nan"),
    (["--cadence", "110", "--step-length", "-1"], "target step_length_m = -1"),
    (["--cadence", "110", "--step-length", "0.8", "--library", "/nonexistent/lib.csv"], "not found"),
])
def test_cli_refusals_exit_2_with_the_message(capsys, argv, fragment):
    rc, out, err = _cli(["library", "interpolate"] + argv, capsys)
    assert rc == 2 and out == ""
    assert fragment in err


def test_cli_extrapolation_flag(capsys):
    rc, out, _ = _cli(["library", "interpolate", "--cadence", "150", "--step-length", "0.8",
                       "--allow-extrapolation"], capsys)
    assert rc == 0 and "EXTRAPOLATED" in out


def test_cli_show(capsys):
    rc, out, _ = _cli(["library", "show"], capsys)
    assert rc == 0
    assert "points      98" in out
    assert "83 inside the polygon, 81 inside the exact" in out  # MODEL_REFERENCE 7.1
    rc, out, _ = _cli(["library", "show", "--json"], capsys)
    assert json.loads(out)["points"] == 98


# --- the simplex method ------------------------------------------------------------------------

def _inside_targets(lib, n, seed):
    """n targets drawn uniformly from the gait box and kept where the library covers them."""
    rng = np.random.default_rng(seed)
    g = lib.gait
    out = []
    while len(out) < n:
        c, s = rng.uniform(g[:, 0].min(), g[:, 0].max()), rng.uniform(g[:, 1].min(), g[:, 1].max())
        if lib.covers(c, s):
            out.append((float(c), float(s)))
    return out


def test_simplex_maps_every_basis_point_to_its_own_set_bit_for_bit(lib):
    for i, p in enumerate(lib.points):
        r = lib.interpolate(p.cadence_steps_per_min, p.step_length_m, method="simplex")
        assert r.neighbour_rows == (i,) and r.coefficients == (1.0,)
        assert r.parameters == p.parameters


def test_simplex_is_a_convex_combination_that_reproduces_the_target_inside_the_cover(lib):
    # Barycentric coordinates of a point in a triangle are >= 0, sum to 1, and combine the
    # vertices' gaits into the point itself (linear precision); a convex combination keeps each
    # parameter between the smallest and largest of its three vertices.
    for c, s in _inside_targets(lib, 200, seed=3):
        r = lib.interpolate(c, s, method="simplex")
        w, rows = np.array(r.coefficients), list(r.neighbour_rows)
        assert len(rows) == 3 and r.direction_rank == 2
        assert w.min() >= -1e-12 and w.sum() == pytest.approx(1.0, abs=1e-12)
        assert (r.predicted_cadence_steps_per_min, r.predicted_step_length_m) == pytest.approx((c, s), rel=1e-9)
        m = lib.parameter_matrix[rows]
        v = r.parameters.to_library_vector()
        assert np.all(v >= m.min(axis=0) - 1e-12) and np.all(v <= m.max(axis=0) + 1e-12)
        assert r.parameters.swing_ankle_target_rad == v[6] == v[9]   # the two ankle columns stay one


def test_simplex_extrapolates_from_the_least_extrapolating_triangle(lib):
    # Outside the cover some weight is negative; every triangle of the triangulation is solved
    # here again with a 3 x 3 linear system, and none has a larger smallest weight than the one
    # the method picked.
    from scipy.spatial import Delaunay

    from flexgait_supraspinal.gait_region import normalize_gait

    tri = Delaunay(lib.gait_normalized)
    for c, s in [(80.0, 0.75), (145.0, 0.70), (110.0, 1.02), (100.0, 0.50)]:
        assert not lib.covers(c, s)
        with pytest.raises(GaitTargetError):
            lib.interpolate(c, s, method="simplex")
        r = lib.interpolate(c, s, method="simplex", allow_extrapolation=True)
        assert min(r.coefficients) < 0 and sum(r.coefficients) == pytest.approx(1.0, abs=1e-12)
        t = normalize_gait(c, s)
        best = max(np.linalg.solve(np.vstack([lib.gait_normalized[k].T, np.ones(3)]), np.append(t, 1.0)).min()
                   for k in tri.simplices)
        assert min(r.coefficients) == pytest.approx(best, abs=1e-9)


def test_simplex_sets_do_not_change_when_a_point_is_added_outside_their_triangle(lib):
    # A point added beyond the cover changes the triangles near it and no other: a target in a
    # triangle both triangulations share gets the same set bit for bit (a walk is chaotic in the
    # last bits, so a grown library must not move the gaits it already had).
    p = lib.points[0]
    grown = library_from_points(list(lib.points) + [BasisPoint(p.parameters, 75.0, 1.10, "test")])
    same = 0
    for c, s in _inside_targets(lib, 100, seed=5):
        a = lib.interpolate(c, s, method="simplex")
        b = grown.interpolate(c, s, method="simplex")
        if sorted(a.neighbour_rows) == sorted(b.neighbour_rows):
            same += 1
            assert a.coefficients == b.coefficients and a.parameters == b.parameters
    assert same >= 80     # the new point is far from most of the cover


def test_simplex_refuses_a_library_whose_points_span_no_triangle():
    p = load_library().points[0]
    line = [BasisPoint(p.parameters, 100.0 + k, 0.7 + 0.01 * k, "test") for k in range(4)]
    with pytest.raises(LibraryFileError, match="simplex"):
        library_from_points(line).interpolate(101.5, 0.715, method="simplex", allow_extrapolation=True)
