"""`flexgait experiment transitions`: its paths, per-segment bookkeeping and summary."""
from __future__ import annotations

import pytest

from experiment_cli import walk_then_refuse
from flexgait_bringup.experiments.transitions import _path_run, _rows, basis_paths, paths, summarize
from flexgait_supraspinal.gait_region import normalize_gait
from flexgait_supraspinal.library import load_library


def test_six_paths_of_seven_covered_targets_three_at_a_ratio_three_at_a_speed():
    lib = load_library()
    ps = paths(lib)
    assert len(ps) == 6 and all(len(p["targets"]) == 7 for p in ps)
    for p in ps:
        assert all(lib.covers(c, s) for c, s in p["targets"])
    for p in ps[:3]:            # cadence / step length constant, speed rising
        r = [c / s for c, s in p["targets"]]
        assert max(r) - min(r) < 1e-9 * max(r)
        v = [c * s for c, s in p["targets"]]
        assert v == sorted(v) and v[-1] > v[0]
    for p in ps[3:]:            # speed constant, the ratio changing
        v = [c * s / 60 for c, s in p["targets"]]
        assert max(v) - min(v) < 1e-9
        r = [c / s for c, s in p["targets"]]
        assert r[-1] > r[0]


def test_basis_paths_take_the_nearest_unused_basis_point_to_each_target_and_walk_its_own_set():
    # the paper's paths are basis points: for each evenly spaced target of a line, the nearest
    # basis point (normalized gait space) not already on the path; walked with its own set (the
    # first from rest with its own initial speed, the others keeping it), its label the target
    import numpy as np

    lib = load_library()
    for line, bp in zip(paths(lib), basis_paths(lib)):
        rows = bp["rows"]
        assert len(rows) == 7 and len(set(rows)) == 7 and bp["kind"] == line["kind"]
        for k, (c, s) in enumerate(line["targets"]):
            cn, sn = normalize_gait(c, s)         # the library's normalized gait space
            dist = np.hypot(lib.gait_normalized[:, 0] - cn, lib.gait_normalized[:, 1] - sn)
            free = [r for r in np.argsort(dist, kind="stable") if r not in rows[:k]]
            assert rows[k] == free[0]
        assert bp["targets"] == [tuple(map(float, lib.gait[r])) for r in rows]
        ps, sched, n, refused = _path_run(bp, lib, 20.0)
        assert n == 7 and refused == "" and ps.control == lib.points[rows[0]].parameters
        v0 = lib.points[rows[0]].parameters.initial_speed_m_s
        assert [c.resolved.control for c in sched] == [lib.points[r].parameters.replace(initial_speed_m_s=v0) for r in rows[1:]]


def test_the_summary_counts_falls_per_path_and_the_papers_mean_and_max_errors():
    # path 1: two segments with errors (+1 steps/min, -0.01 m) and (-2, +0.03); path 2 falls in
    # its first segment: 1 of 2 paths fell; mean (max) |error| 1.5 (2) steps/min, 0.02 (0.03) m
    rows = [{"path": 1, "fell": False, "error_cadence": 1.0, "error_step_length_m": -0.01},
            {"path": 1, "fell": False, "error_cadence": -2.0, "error_step_length_m": 0.03},
            {"path": 2, "fell": True, "error_cadence": None, "error_step_length_m": None}]
    s = summarize(rows)
    assert s["paths"] == 2 and s["paths_fell"] == [2] and s["segments_measured"] == 2
    assert s["abs_error_cadence_mean_max"] == pytest.approx((1.5, 2.0))
    assert s["abs_error_step_length_m_mean_max"] == pytest.approx((0.02, 0.03))


class _Steady:
    """Measures of a walk at 100 steps/min and 0.7 m by the original's moving averages at every
    time, and 98 steps/min, 0.71 m per step in every window (the two measures differ on a real walk)."""

    def original_window(self, t):
        return {"cadence_steps_per_min": 100.0, "mean_step_length_m": 0.7, "mean_speed_m_s": 100.0 * 0.7 / 60}

    def window_stats(self, t0, t1):
        return {"cadence_steps_per_min": 98.0, "step_length_m": 0.71}


def test_a_path_ends_before_a_target_the_interpolation_refuses():
    # targets 100/0.70, 105/0.72, 110/0.74: the third refused, so two walked segments (errors
    # 0 and -5 steps/min, 0 and -0.02 m) and a refused row; the path neither fell nor was whole
    path = {"kind": "test", "targets": [(100.0, 0.70), (105.0, 0.72), (110.0, 0.74)]}
    rows = _rows(1, path, 20.0, False, float("nan"), _Steady(), 2, "knee target out of range")
    assert [r["segment"] for r in rows] == [1, 2, 3]
    assert [r["error_cadence"] for r in rows] == [0.0, -5.0, None]
    assert [r["error_step_length_m"] for r in rows] == [0.0, pytest.approx(-0.02), None]
    # the per-step means of the segment's last 10 s beside them, not in the errors
    assert [r["per_step_cadence_steps_per_min"] for r in rows] == [98.0, 98.0, None]
    assert [r["per_step_step_length_m"] for r in rows] == [0.71, 0.71, None]
    assert rows[2]["refused"] == "knee target out of range" and rows[2]["fell"] is None
    s = summarize(rows)
    assert s["paths_fell"] == [] and s["paths_refused"] == [1] and s["segments_measured"] == 2
    # a fall in segment 2 ends the rows there, the refusal is not reached
    rows = _rows(2, path, 20.0, True, 31.0, _Steady(), 2, "knee target out of range")
    assert len(rows) == 2 and rows[1]["fell"] and summarize(rows)["paths_refused"] == []


def test_the_command_walks_the_paths_and_writes_its_results(tmp_path):
    p, s = walk_then_refuse("transitions", ["--segment", "0.5", "--workers", "1"], tmp_path,
                            ["--segment", "nan"], "--segment nan")
    assert s["paths"] == 6 and len(s["targets"]) == 6 and "paths walked whole without a fall" in p.stdout
    lines = (tmp_path / "transitions.csv").read_text().splitlines()
    assert lines[0].startswith("path,kind,segment") and len(lines) >= 7      # at least one segment a path
    steps = (tmp_path / "transitions_steps.csv").read_text().splitlines()
    assert steps[0] == "path,t_s,cadence_steps_per_min,step_length_m" and len(steps) > 1
    assert (tmp_path / "transitions.png").stat().st_size > 0               # figs. 5-6


def test_an_unknown_kind_of_path_point_is_refused_before_anything_walks(tmp_path):
    from flexgait_bringup.experiments.transitions import TransitionsInputError, run

    with pytest.raises(TransitionsInputError, match="--points grid: not allowed; expected basis"):
        run("original", 20.0, str(tmp_path / "out"), 1, points="grid")
    with pytest.raises(TransitionsInputError, match="--blend -1: not allowed; expected seconds >= 0"):
        run("original", 20.0, str(tmp_path / "out"), 1, blend_s=-1)
    assert not (tmp_path / "out").exists()


def test_blend_sets_the_planners_switch_blend_of_the_path():
    # --blend S: the path's parameter set carries gait_transition_s = S; without it, the planner's own
    lib = load_library()
    bp = basis_paths(lib)[0]
    own = _path_run(bp, lib, 20.0)[0].planner.constants["gait_transition_s"]
    jump = _path_run(dict(bp, blend_s=0.0), lib, 20.0)[0].planner.constants["gait_transition_s"]
    assert own == 2.0 and jump == 0.0
