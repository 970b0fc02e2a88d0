"""`flexgait experiment transfer`: its bookkeeping, on a few short walks and hand-made results."""
from __future__ import annotations

import csv
import json

import pytest

from flexgait_bringup import cli
from flexgait_bringup.experiments import transfer as tr
from flexgait_supraspinal.library import library_from_points, load_library


@pytest.fixture(scope="module")
def lib():
    return load_library()


@pytest.fixture(scope="module")
def walked(lib):
    """Rows 1-3 of the original library, 2 s each, in this process."""
    return tr.transfer_rows(lib, [1, 2, 3], 2.0, workers=1)


def _result(row, fell=False, cadence=None, step=None, rec_cadence=100.0, rec_step=0.86, fall_time_s=None, speed=None):
    r = {"row": row, "fell": fell, "fall_time_s": fall_time_s, "fall_reason": "x" if fell else None,
         "cadence_steps_per_min": cadence, "step_length_m": step, "speed_m_s": speed,
         "recorded_cadence_steps_per_min": rec_cadence, "recorded_step_length_m": rec_step,
         "held_out": row % 2 == 0, "per_step_cadence_steps_per_min": cadence, "per_step_step_length_m": step}
    r["near_recorded"] = tr.near_recorded(r)
    return r


# --- rows -------------------------------------------------------------------------------------------
def test_rows_spec_lists_numbers_and_ranges():
    assert tr.parse_rows("1,5,7-9", 98) == [1, 5, 7, 8, 9]
    assert tr.parse_rows(" 7 - 9 , 1", 98) == [1, 7, 8, 9]
    assert tr.parse_rows(None, 4) == [1, 2, 3, 4] == tr.parse_rows("all", 4)
    # an overlap walks a row once, in row order
    assert tr.parse_rows("3,1-3", 98) == [1, 2, 3]


@pytest.mark.parametrize("spec", ["0", "99", "97-99", "0-2"])
def test_rows_outside_the_library_are_refused_naming_the_range(spec):
    with pytest.raises(tr.TransferInputError, match=r"out of range; allowed rows 1-98"):
        tr.parse_rows(spec, 98)


@pytest.mark.parametrize("spec", ["", "1,", "a", "1-", "-3", "1.5", "1;2", "5-3"])
def test_malformed_rows_specs_are_refused(spec):
    with pytest.raises(tr.TransferInputError, match="--rows"):
        tr.parse_rows(spec, 98)


@pytest.mark.parametrize("d", [0.0, -1.0, float("nan"), float("inf")])
def test_durations_that_are_not_finite_and_positive_are_refused(d):
    with pytest.raises(tr.TransferInputError, match="finite positive number of seconds"):
        tr.check_duration(d)


def test_unknown_library_names_and_missing_files_are_refused(tmp_path):
    with pytest.raises(tr.TransferInputError, match="allowed: original, own or the path of a library CSV"):
        tr.load("orignal")
    with pytest.raises(tr.TransferInputError, match="not found"):
        tr.load(str(tmp_path / "none.csv"))


def test_own_names_the_library_of_the_shipped_default_set():
    # 'own' is the library the default set's target commands interpolate in, next to the set
    from flexgait_bringup.parameter_set import ParameterSet, shipped_path

    import yaml

    src = shipped_path("self_selected")
    path = src.with_name(yaml.safe_load(src.read_text())["library"])
    with path.open() as f:
        rows = list(csv.DictReader(f))
    name, lib = tr.load("own")
    assert name == "own" and len(lib) == len(rows) > 0
    assert ParameterSet.load("self_selected").library is not None


# --- near the recorded gait, odd and even rows ------------------------------------------------------
def test_near_recorded_by_hand():
    # recorded 100 steps/min, 0.86 m: 101.5 / 0.84 is 1.5 steps/min and 0.02 m off (near);
    # 103 / 0.86 is 3 steps/min off (not near); 100 / 0.92 is 0.06 m off (not near)
    assert _result(1, cadence=101.5, step=0.84)["near_recorded"] is True
    assert _result(1, cadence=103.0, step=0.86)["near_recorded"] is False
    assert _result(1, cadence=100.0, step=0.92)["near_recorded"] is False
    # a fall is never near (None: it does not apply), even at the recorded gait
    assert _result(1, fell=True, cadence=100.0, step=0.86, fall_time_s=3.0)["near_recorded"] is None
    # a walk without a measured gait is not near
    assert _result(1)["near_recorded"] is False


def test_summary_counts_odd_and_even_rows_apart():
    results = [_result(1, cadence=101.5, step=0.84),               # odd, walks, near
               _result(2, cadence=103.0, step=0.86),               # even, walks
               _result(3, fell=True, fall_time_s=2.0),             # odd, falls
               _result(4, fell=True, fall_time_s=5.0),             # even, falls
               _result(5, fell=True, fall_time_s=3.0),             # odd, falls
               _result(6, cadence=100.0, step=0.86)]               # even, walks, near
    s = tr.summarize(results)
    assert (s["rows"], s["walking"], s["near_recorded"]) == (6, 3, 2)
    assert (s["odd_walking"], s["odd_rows"], s["even_walking"], s["even_rows"]) == (1, 3, 2, 3)
    assert s["median_fall_time_s"] == 3.0
    assert tr.summary_line("original", s, 20.0, 11.2) == (
        "transfer original: 3/6 walk 20 s (odd 1/3, even 2/3); 2 within 2 steps/min and 0.05 m; "
        "median fall 3.0 s; wall 11 s")
    assert tr.summarize(results[:2])["median_fall_time_s"] is None


def test_the_written_library_holds_the_rows_that_walked_ahead_with_the_gait_measured_here(lib, tmp_path):
    # 100 steps/min of 0.84 m is 1.40 m/s forward if the walk kept its heading (cadence x step / 60)
    results = [_result(1, cadence=100.0, step=0.84, speed=1.40),    # walks ahead: kept
               _result(2, cadence=100.0, step=0.84, speed=1.27),    # 91 % of 1.40: kept
               _result(3, cadence=100.0, step=0.84, speed=-0.6),    # turned back: left out
               _result(4, fell=True, fall_time_s=3.0),              # fell: left out
               _result(5, cadence=110.0, step=0.70, speed=1.283),   # kept
               _result(7, cadence=120.0, step=0.60, speed=1.20)]    # kept
    w = tr.walking_library(lib, results, "a test", "2026-12-24")
    assert [p.source for p in w.points] == [f"{lib.points[r - 1].source} (row {r})" for r in (1, 2, 5, 7)]
    assert [p.parameters for p in w.points] == [lib.points[r - 1].parameters for r in (1, 2, 5, 7)]
    assert [(p.cadence_steps_per_min, p.step_length_m) for p in w.points] == [(100.0, 0.84), (100.0, 0.84),
                                                                               (110.0, 0.70), (120.0, 0.60)]
    back = load_library(w.write(tmp_path / "lib.csv"))
    assert [p.parameters for p in back.points] == [p.parameters for p in w.points]
    # fewer than three rows that walk: no library
    assert tr.walking_library(lib, results[:3], "a test", "2026-12-24") is None


# --- walks ------------------------------------------------------------------------------------------
def test_each_row_walked_carries_its_recorded_gait(lib, walked, tmp_path):
    assert [r["row"] for r in walked] == [1, 2, 3]
    path = tr.write_csv(walked, tmp_path / "t.csv")
    with path.open() as fh:
        rows = list(csv.DictReader(fh))
    assert list(rows[0]) == list(tr.COLUMNS) and len(rows) == 3
    for r, got in zip(rows, walked):
        pt = lib.points[int(r["row"]) - 1]      # the CLI's rows count from 1, the library from 0
        assert float(r["recorded_cadence_steps_per_min"]) == pt.cadence_steps_per_min
        assert float(r["recorded_step_length_m"]) == pt.step_length_m
        assert r["held_out"] == str(int(r["row"]) % 2 == 0)
        assert r["near_recorded"] == ("" if got["fell"] else str(got["near_recorded"]))


def test_worker_processes_give_the_same_rows_in_the_asked_order(lib, walked):
    assert tr.transfer_rows(lib, [3, 1], 2.0, workers=2) == [walked[2], walked[0]]


def test_figure_is_written(walked, tmp_path):
    fallen = dict(walked[0], fell=True, fall_time_s=1.0, near_recorded=None)
    p = tr.plot([fallen] + walked[1:], tmp_path / "t.png", "title")
    assert p.stat().st_size > 1000


# --- the command ------------------------------------------------------------------------------------
def test_command_end_to_end(tmp_path, capsys):
    out = tmp_path / "out"
    rc = cli.main(["experiment", "transfer", "--library", "original", "--rows", "4,5", "--duration", "1",
                   "--workers", "1", "--out", str(out)])
    assert rc == 0
    line = capsys.readouterr().out.strip().splitlines()[-1]
    assert line.startswith("transfer original: ") and " walk 1 s (odd " in line
    with (out / "transfer.csv").open() as fh:
        assert [r["row"] for r in csv.DictReader(fh)] == ["4", "5"]
    s = json.loads((out / "summary.json").read_text())
    assert s["line"] == line and s["requested_rows"] == [4, 5] and s["rows"] == 2
    assert (s["odd_rows"], s["even_rows"]) == (1, 1)
    assert (out / "transfer.png").stat().st_size > 1000


def test_command_takes_a_library_file_and_names_its_rows(lib, tmp_path, capsys):
    path = library_from_points(lib.points[:3]).write(tmp_path / "small.csv")
    rc = cli.main(["experiment", "transfer", "--library", str(path), "--rows", "4", "--out", str(tmp_path / "o")])
    assert rc == 2
    assert "row 4 is out of range; allowed rows 1-3" in capsys.readouterr().err


@pytest.mark.parametrize("argv, message", [
    (["--library", "orignal"], "not a known library name"),
    (["--rows", "0"], "allowed rows 1-98"),
    (["--rows", "1-x"], "is not a row number or a range"),
    (["--duration", "-2"], "finite positive number of seconds"),
    (["--workers", "0"], "at least 1"),
])
def test_command_refuses_bad_input(argv, message, tmp_path, capsys):
    assert cli.main(["experiment", "transfer", "--out", str(tmp_path / "o"), *argv]) == 2
    err = capsys.readouterr().err
    assert err.startswith("flexgait experiment transfer: ") and message in err
    assert not (tmp_path / "o").exists()     # refused before anything is written
