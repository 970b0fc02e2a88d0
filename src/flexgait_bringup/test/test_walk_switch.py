"""``flexgait walk --switch-to``: live switches to the control section of another parameter set."""
from __future__ import annotations

import json
import math
import subprocess
import sys

import pytest
import yaml

from flexgait_bringup.inprocess import usable_cpus
from flexgait_bringup.parameter_set import ParameterSet


def _walk(*args, timeout=300):
    cmd = [sys.executable, "-m", "flexgait_bringup.cli", "walk", "--runner", "inprocess", "--no-record", "--json",
           *args]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)


def _summary(p):
    assert p.returncode == 0, p.stderr
    return json.loads(p.stdout.strip().splitlines()[-1])


def test_switch_to_the_gait_in_force_changes_nothing():
    # the planner takes the new control parameters at the switch; identical ones must leave the
    # deterministic run bit-identical (no hidden reset at a switch)
    plain = _summary(_walk("--duration", "4"))
    switched = _summary(_walk("--duration", "4", "--switch-to", "2", "self_selected"))
    for k in ("distance_m", "cadence_steps_per_min", "step_length_m", "fell"):
        assert plain[k] == switched[k], k


def test_switch_to_another_control_set_changes_the_run(tmp_path):
    # a set that differs from the running one in its control section only (a longer swing) is
    # switched in at 2 s, so the run must end elsewhere than the unswitched one
    from flexgait_bringup.parameter_set import shipped_path

    raw = yaml.safe_load(shipped_path("self_selected").read_text())
    other = ParameterSet.load("self_selected").control.to_dict()
    other["swing_duration_s"] *= 1.05
    raw["control"] = other
    raw["name"] = "longer_swing"
    raw["library"] = str(shipped_path("self_selected").parent / raw["library"])   # the copy lives elsewhere
    f = tmp_path / "longer_swing.yaml"
    f.write_text(yaml.safe_dump(raw))
    plain = _summary(_walk("--duration", "4"))
    switched = _summary(_walk("--duration", "4", "--switch-to", "2", str(f)))
    assert plain["distance_m"] != switched["distance_m"]


@pytest.mark.skipif(usable_cpus() < 2, reason="threads=2 needs two processors")
def test_threads_two_is_refused_where_it_does_not_apply():
    # with recording or on the graph the flag would do nothing, so it is refused rather than
    # ignored; with the shipped delay table (one-tick spindle afferents, as the original's stretch
    # reflex has no transport delay) the pipelined threads cannot run, and the refusal says why
    # (that the two threads give the bits of one is test_fused_loop's, on a table that allows them)
    cmd = [sys.executable, "-m", "flexgait_bringup.cli", "walk", "--runner", "inprocess", "--duration", "1",
           "--threads", "2"]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    assert p.returncode == 2 and "--threads 2" in p.stderr and "--no-record" in p.stderr
    p = _walk("--duration", "1", "--threads", "2")
    assert p.returncode == 2 and "spinal afferent delays of at least two" in p.stderr


def _other_body_set(tmp_path):
    """The self-selected set with one spinal parameter changed: a set of another body."""
    from flexgait_bringup.parameter_set import shipped_path

    raw = yaml.safe_load(shipped_path("self_selected").read_text())
    name = next(iter(raw["spinal"]))
    raw["spinal"][name] *= 1.01
    raw["name"] = "other_body"
    raw["library"] = str(shipped_path("self_selected").parent / raw["library"])
    f = tmp_path / "other_body.yaml"
    f.write_text(yaml.safe_dump(raw))
    return f


def test_switch_to_a_set_for_another_body_is_refused(tmp_path):
    p = _walk("--duration", "2", "--switch-to", "1", str(_other_body_set(tmp_path)))
    assert p.returncode == 2
    assert "other_body" in p.stderr and "spinal parameters or balance gains" in p.stderr


def test_exact_links_walk_in_process_only():
    a = _summary(_walk("--duration", "2", "--exact-links"))
    b = _summary(_walk("--duration", "2"))
    assert not a["fell"] and a["distance_m"] != b["distance_m"]     # another delay table, another walk
    p = subprocess.run([sys.executable, "-m", "flexgait_bringup.cli", "walk", "--runner", "graph", "--exact-links",
                        "--duration", "2", "--no-record"], capture_output=True, text=True, timeout=60)
    assert p.returncode == 2 and "--exact-links" in p.stderr


def test_switch_to_a_missing_set_is_refused():
    p = _walk("--duration", "2", "--switch-to", "1", "no_such_set")
    assert p.returncode == 2 and "no_such_set" in p.stderr


def test_switch_to_time_outside_the_run_is_refused():
    p = _walk("--duration", "2", "--switch-to", "5", "self_selected")
    assert p.returncode == 2 and "--switch-to" in p.stderr


def _library(*args, timeout=300):
    cmd = [sys.executable, "-m", "flexgait_bringup.cli", "library", "build", *args]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)


def test_library_build_measures_each_set(tmp_path):
    from flexgait_supraspinal.library import load_library

    from flexgait_bringup.parameter_set import shipped_path

    raw = yaml.safe_load(shipped_path("self_selected").read_text())
    raw["control"]["swing_duration_s"] *= 1.05
    raw["name"] = "longer_swing"
    raw["library"] = str(shipped_path("self_selected").parent / raw["library"])
    f = tmp_path / "longer_swing.yaml"
    f.write_text(yaml.safe_dump(raw))
    out = tmp_path / "lib.csv"
    p = _library("self_selected", str(f), "--out", str(out), "--duration", "12")
    assert p.returncode == 0, p.stderr
    lib = load_library(out)
    assert len(lib) == 2 and [pt.source for pt in lib.points] == ["set:self_selected", "set:longer_swing"]
    # each row carries its set's control parameters unchanged
    assert lib.points[0].parameters == ParameterSet.load("self_selected").control
    # a longer swing (5 %) at an unchanged stance gives fewer steps per minute
    assert lib.points[1].cadence_steps_per_min < lib.points[0].cadence_steps_per_min


def test_library_build_refuses_a_falling_set_and_mixed_bodies(tmp_path):
    p = _library("reference", "--out", str(tmp_path / "a.csv"), "--duration", "12")
    # the original's reference vector falls at 5.3 s here (its own code, run here, at 8.2 s; docs/FIDELITY.md)
    assert p.returncode == 2 and "falls at" in p.stderr and "reference" in p.stderr
    p = _library("self_selected", str(_other_body_set(tmp_path)), "--out", str(tmp_path / "b.csv"))
    assert p.returncode == 2 and "one body" in p.stderr
    assert not (tmp_path / "a.csv").exists() and not (tmp_path / "b.csv").exists()


def test_switch_robustness_experiment_counts_walks_and_falls():
    from flexgait_bringup.experiments.switch_robustness import run

    ss = ParameterSet.load("self_selected")
    ref = ParameterSet.load("reference")
    # switching the self-selected gait to itself walks on (3 s runs)
    rows = run(ss, ss, [1.0], [0.0, 2.0], duration_s=3.0)
    assert [r["ok"] for r in rows] == [True, True] and all(r["end_s"] == 3.0 for r in rows)
    # the original's reference vector falls at 5.3 s on this body: a run that falls is not ok
    rows = run(ref, ref, [1.0], [0.0], duration_s=10.0)
    assert rows[0]["fell"] and not rows[0]["ok"] and rows[0]["end_s"] < 10.0


def test_switch_robustness_rows_do_not_depend_on_the_workers():
    from flexgait_bringup.experiments.switch_robustness import run

    ss = ParameterSet.load("self_selected")
    other = ParameterSet(spinal=ss.spinal, planner=ss.planner, name="longer_swing", library=ss.library,
                         control=ss.control.replace(swing_duration_s=ss.control.swing_duration_s * 1.05))
    # each worker walks the start gait once and resumes its switches from snapshots (equal to
    # walking them from rest: test_runner_snapshot); how the switch times are shared among the
    # workers must change nothing in the rows, nor their order
    one = run(ss, other, [1.5, 1.0, 2.0], [0.0, 2.0], duration_s=3.0, workers=1)
    two = run(ss, other, [1.5, 1.0, 2.0], [0.0, 2.0], duration_s=3.0, workers=2)
    assert one == two and [(r["transition_s"], r["switch_s"]) for r in one] == \
        [(0.0, 1.5), (0.0, 1.0), (0.0, 2.0), (2.0, 1.5), (2.0, 1.0), (2.0, 2.0)]


def test_library_targets_walks_what_the_interpolation_gives():
    from flexgait_bringup.experiments.library_targets import evaluate
    from flexgait_bringup.inprocess import InProcessRunner

    ss = ParameterSet.load("self_selected")
    lib = ss.gait_library()
    point = next(p for p in lib.points if p.parameters == ss.control)
    c, s = point.cadence_steps_per_min, point.step_length_m
    # a basis point interpolates to its own control parameters (test_library), so the experiment's
    # walk from rest is the set's own walk, measure for measure, and switching the set into itself
    # walks on
    row = evaluate(ss, lib, c, s, [1.0], duration_s=4.0)
    own = InProcessRunner(ss).run(4.0).summary()
    assert (row["cadence_target"], row["step_length_target"]) == (c, s)
    assert row["rest_fell"] is False and row["rest_walks"] is True
    assert (row["rest_cadence"], row["rest_step_length_m"], row["rest_speed_m_s"]) == \
        (own["cadence_steps_per_min"], own["step_length_m"], own["speed_m_s"])
    assert (row["switches_ok"], row["switches"]) == (1, 1)


def test_library_targets_lists_a_target_outside_the_region_as_refused(capsys):
    from flexgait_bringup.experiments.library_targets import main

    # 100 steps/min with 0.60 m steps (short and slow) lies outside the shipped library, whose
    # gaits at 95-106 steps/min step 0.83-0.97 m but one (0.61 m at 104.6): refused with the
    # library's message, not walked
    assert main(["--targets", "100:0.60", "--json", "--workers", "1"]) == 0
    row = json.loads(capsys.readouterr().out)["rows"][0]
    assert (row["cadence_target"], row["step_length_target"]) == (100.0, 0.60)
    assert "outside the region" in row["refused"] and "rest_fell" not in row


def test_the_walk_summary_names_both_speeds():
    from flexgait_bringup.report import summary_text

    # x speed is progress along +x, the heading speed the gait's own speed (GaitMeasures.window_stats);
    # a walk 30 deg off +x at 1.2 m/s along its heading makes 1.2 cos 30 deg = 1.039 m/s along +x
    text = summary_text({"fell": False, "duration_s": 30.0, "distance_m": 31.2, "cadence_steps_per_min": 110.0,
                         "step_length_m": 0.65, "speed_m_s": 1.2 * math.cos(math.radians(30.0)),
                         "heading_speed_m_s": 1.2, "max_turn_deg": 30.0})
    assert "speed 1.039 m/s along +x, 1.200 m/s along the heading" in text
    # a summary without it (a bag recorded before it existed) says n/a rather than failing
    assert "n/a along the heading" in summary_text({"fell": False, "speed_m_s": 1.0})
