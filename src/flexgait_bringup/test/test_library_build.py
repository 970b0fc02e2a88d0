"""``flexgait library build`` without SETs: the basis-library campaign (issue 22, point 1).

The region and lattice against hand-worked cases, the warm start on a body whose gait is affine in
its control parameters (where the recombination must hit the target exactly), checkpoint and
resume on that stand-in body (no simulation), refusals, and one end-to-end run of the real body
with --smoke durations.
"""
from __future__ import annotations

import argparse
import functools
import json
import math
import subprocess
import sys

import numpy as np
import pytest

from flexgait_bringup.experiments import library_build as lb
from flexgait_bringup.optimize.analytic import AffineGaitBody
from flexgait_bringup.parameter_set import ParameterSet

# ------------------------------------------------------------------------------------- region


def test_margin_zero_lattice_is_the_hand_counted_19():
    # cadence 91, 102, ..., 135 x step length 0.625, 0.700, ..., 0.925 in the 7.3 polygon. The
    # lower speed chord (106.2, 0.625)-(91, 0.7284) crosses s = 0.70 at c = 106.2 - 15.2 * 0.075 /
    # 0.1034 = 95.2 (so 91 is out, 102 in); the upper chord (116.8, 0.925)-(135, 0.8) crosses
    # s = 0.85 at c = 116.8 + 18.2 * 0.075 / 0.125 = 127.7 (135 out); c = 91 is the left edge (in).
    want = [(113, 0.625), (124, 0.625), (135, 0.625),
            (102, 0.7), (113, 0.7), (124, 0.7), (135, 0.7),
            (91, 0.775), (102, 0.775), (113, 0.775), (124, 0.775), (135, 0.775),
            (91, 0.85), (102, 0.85), (113, 0.85), (124, 0.85),
            (91, 0.925), (102, 0.925), (113, 0.925)]
    assert lb.lattice_targets(0.0, (11.0, 0.075)) == [(float(c), s) for c, s in want]


def test_the_margin_moves_the_cadence_and_step_length_edges_by_a_tenth_of_their_interval():
    poly = lb.region_polygon(0.10)
    # the corners between axis-parallel edges move by 0.1 x 44 steps/min and 0.1 x 0.3 m
    assert poly[0] == pytest.approx([86.6, 0.955]) and poly[3] == pytest.approx([139.4, 0.595])
    t = set(lb.lattice_targets(0.10, (4.4, 0.03)))
    assert (86.6, 0.955) in t and (139.4, 0.595) in t
    # the short-slow corner lies below the moved speed chord, the long-fast one above it
    assert (86.6, 0.595) not in t and (139.4, 0.955) not in t
    assert set(lb.lattice_targets(0.0, (4.4, 0.03))) < t


def test_offset_and_area_of_a_square_and_of_the_region():
    sq = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float)
    assert lb.polygon_area(lb.offset_polygon(sq, 0.1)) == pytest.approx(1.44)
    assert lb.polygon_area(lb.clip_convex(sq, sq + 0.5)) == pytest.approx(0.25)
    # a convex polygon offset by m: A + perimeter m + m^2 sum tan(exterior angle / 2)
    from flexgait_supraspinal.gait_region import HUMAN_REGION_POLYGON, normalize_gait

    p = normalize_gait(*np.array(HUMAN_REGION_POLYGON).T)
    e = np.roll(p, -1, axis=0) - p
    heading = np.arctan2(e[:, 1], e[:, 0])
    turn = np.abs((np.roll(heading, -1) - heading + np.pi) % (2 * np.pi) - np.pi)
    a0 = abs(lb.polygon_area(p))
    want = a0 + np.hypot(e[:, 0], e[:, 1]).sum() * 0.1 + 0.01 * np.tan(turn / 2).sum()
    assert abs(lb.polygon_area(lb.offset_polygon(p, 0.1))) == pytest.approx(want, rel=1e-12)
    # covered: the region's own vertices cover all of it, and the margin-0 polygon a0 / want of the widened one
    v = np.array(HUMAN_REGION_POLYGON)
    assert lb.covered_fraction(v, 0.0) == pytest.approx(1.0)
    assert lb.covered_fraction(v, 0.1) == pytest.approx(a0 / want)
    assert lb.covered_fraction(v[:2], 0.0) == 0.0


# --------------------------------------------------------------------------------- warm start


def _affine_library(body, shifts):
    from flexgait_supraspinal.library import BasisPoint, library_from_points

    pts = []
    for ds, dp, dv in shifts:
        c = body.base.control.replace(swing_duration_s=body.base.control.swing_duration_s + ds,
                                      propulsion_m_s2=body.base.control.propulsion_m_s2 + dp,
                                      initial_speed_m_s=body.base.control.initial_speed_m_s + dv)
        cad, sl = body.gait(c)
        pts.append(BasisPoint(c, cad, sl, source="affine test"))
    return library_from_points(pts)


SHIFTS = [(0, 0, 0), (0.03, 0, 0), (-0.03, 0, 0), (0, 0.2, 0), (0, 0, 0.3), (0.02, -0.1, -0.2)]


def test_warm_start_recombination_hits_the_target_of_an_affine_body():
    body = AffineGaitBody(ParameterSet.load("self_selected"))
    pool = _affine_library(body, SHIFTS)
    control, info = lb.warm_start(pool, 108.0, 0.72)
    # five neighbours with affine weights: an affine gait map is reproduced exactly
    assert info["method"] == "original" and len(info["rows"]) == 5 and sum(info["coefficients"]) == pytest.approx(1)
    rows, _ = pool.nearest(108.0, 0.72, k=5)
    assert info["rows"] == [int(r) for r in rows]
    assert body.gait(control) == pytest.approx((108.0, 0.72), abs=1e-9)
    # fewer than three known points: the nearest one's set, unchanged
    two = _affine_library(body, SHIFTS[1:3])
    control, info = lb.warm_start(two, 100.0, 0.70)
    assert info["method"] == "nearest" and control == two.points[int(two.nearest(100.0, 0.70, k=1)[0][0])].parameters


# ----------------------------------------------------------------------------- campaign, resume


def _args(tmp_path, *extra):
    from flexgait_bringup.verbs.library import add_arguments

    p = argparse.ArgumentParser()
    add_arguments(p)
    return p.parse_args(["build", "--out", str(tmp_path / "camp"), "--start-library", str(tmp_path / "start.csv"),
                         "--margin", "0", "--spacing", "11,0.075", "--popsize", "4", "--budget-evals", "8",
                         "--workers", "1", "--seed", "7", *extra])


def _setup(tmp_path):
    body = AffineGaitBody(ParameterSet.load("self_selected"))
    _affine_library(body, SHIFTS).write(tmp_path / "start.csv")


def _campaign(tmp_path, *extra, **body_kw):
    return lb.prepare(_args(tmp_path, *extra), "test", functools.partial(AffineGaitBody, **body_kw))


def _outcome(camp):
    """The records without what depends on the clock."""
    skip = {"wall_s", "core_hours", "date", "code_version"}
    return [{k: v for k, v in r.items() if k not in skip} for r in camp.records]


def _continuous(tmp_path, n, *extra):
    camp = _campaign(tmp_path / "a", *extra)
    lb.run(camp, lb.Evaluators(workers=1), max_targets=n, log=lambda *_: None)
    return camp


def test_resume_after_one_point_gives_the_continuous_campaign(tmp_path):
    for d in ("a", "b"):
        (tmp_path / d).mkdir()
        _setup(tmp_path / d)
    full = _continuous(tmp_path, 3)
    lines = []
    part = _campaign(tmp_path / "b")
    lb.run(part, lb.Evaluators(workers=1), max_targets=1, log=lines.append)
    assert len(part.records) == 1 and (tmp_path / "b" / "camp" / lb.LIBRARY).exists()
    again = _campaign(tmp_path / "b", "--resume")
    lb.run(again, lb.Evaluators(workers=1), max_targets=2, log=lines.append)
    assert _outcome(again) == _outcome(full)
    # the targets go outward from the known points: the first is the lattice point nearest to them
    assert [r["index"] for r in full.records] == [r["index"] for r in again.records]
    assert all(r["status"] == "accepted" for r in full.records)
    # each accepted point is within eq. 15's margins of its target (the stop rule, cost <= 127)
    for r in full.records:
        assert r["cost"] == pytest.approx(125.1) and abs(r["gait"][0] - r["target"][0]) <= 2.0 and r["within_margins"]
    from flexgait_supraspinal.library import load_library

    a, b = load_library(tmp_path / "a" / "camp" / lb.LIBRARY), load_library(tmp_path / "b" / "camp" / lb.LIBRARY)
    assert np.array_equal(a.parameter_matrix, b.parameter_matrix) and np.array_equal(a.gait, b.gait)
    assert len(a) == 3 and a.points[0].source == f"campaign:camp#{full.records[0]['index']}"
    # one progress line per target, with the counts and the compute
    assert len(lines) == 3 and lines[-1].startswith("[  3/19]") and "accepted 3" in lines[-1] and "covered" in lines[-1]
    prov = json.loads((tmp_path / "b" / "camp" / lb.PROVENANCE).read_text())
    assert prov["seed"] == 7 and len(prov["commands"]) == 2 and prov["compute"]["done"] == 3
    assert len(prov["points"]) == 3 and all(p["evaluations"] >= 4 for p in prov["points"])


def test_a_campaign_moved_with_its_start_library_resumes(tmp_path):
    # the start library counts by its content, not its path: a clone elsewhere resumes the campaign
    import shutil

    for d in ("a", "b"):
        (tmp_path / d).mkdir()
        _setup(tmp_path / d)
    full = _continuous(tmp_path, 2)
    part = _campaign(tmp_path / "b")
    lb.run(part, lb.Evaluators(workers=1), max_targets=1, log=lambda *_: None)
    shutil.move(str(tmp_path / "b"), str(tmp_path / "moved"))
    again = _campaign(tmp_path / "moved", "--resume")
    lb.run(again, lb.Evaluators(workers=1), max_targets=1, log=lambda *_: None)
    assert _outcome(again) == _outcome(full)
    # another library's content is still refused
    (tmp_path / "moved" / "start.csv").write_text((tmp_path / "moved" / "start.csv").read_text().replace(",0.65,", ",0.66,", 1))
    with pytest.raises(lb.CampaignInputError, match="start_library_digest"):
        _campaign(tmp_path / "moved", "--resume")


def test_resume_in_the_middle_of_a_target_gives_the_continuous_campaign(tmp_path):
    for d in ("a", "b"):
        (tmp_path / d).mkdir()
        _setup(tmp_path / d)
    # no early stop: every target runs its two generations of 4
    full = _continuous(tmp_path, 2, "--target-cost", "0")
    assert [r["evaluations"] for r in full.records] == [8, 8]
    # interrupted in the second target's second generation (its first is in the checkpoint)
    part = _campaign(tmp_path / "b", "--target-cost", "0", interrupt_after=8 + 6)
    with pytest.raises(KeyboardInterrupt):
        lb.run(part, lb.Evaluators(workers=1), max_targets=2, log=lambda *_: None)
    assert len(part.records) == 1 and part.state["current"] == full.records[1]["index"]
    assert (tmp_path / "b" / "camp" / lb.CHECKPOINT).exists()
    again = _campaign(tmp_path / "b", "--target-cost", "0", "--resume")
    lb.run(again, lb.Evaluators(workers=1), max_targets=1, log=lambda *_: None)
    assert _outcome(again) == _outcome(full)
    assert not (tmp_path / "b" / "camp" / lb.CHECKPOINT).exists()


def test_a_target_whose_candidates_fail_the_check_is_recorded_and_left_out(tmp_path):
    _setup(tmp_path)
    # every step shorter than 0.8 m "falls" in the check: the first targets (near the start
    # library's 0.70 m) find nothing
    camp = _campaign(tmp_path, min_step_length_m=0.8)
    lb.run(camp, lb.Evaluators(workers=1), max_targets=1, log=lambda *_: None)
    r = camp.records[0]
    assert r["status"] == "failed" and r["target"][1] < 0.8 and r["gait"] is None and r["evaluations"] == 8
    assert not (tmp_path / "camp" / lb.LIBRARY).exists()
    assert lb.summary_lines(camp)[0].endswith("1 of 19 targets done, 0 accepted (0 within eq. 15's speed and "
                                              "cadence margins of their targets), region covered 0.0 %")


def _eq15_by_hand(gait, target, d_steady=0.1):
    # eq. 15 with the affine body's d_steady: speed tier (0.02 m/s), cadence tier (2 steps/min), else c3
    v, v_tar = gait[0] * gait[1] / 60, target[0] * target[1] / 60
    if abs(v - v_tar) > 0.02:
        return 500 + abs(v - v_tar)
    if abs(gait[0] - target[0]) > 2:
        return 250 + abs(gait[0] - target[0])
    return 125 + d_steady


def test_given_targets_and_the_best_warm_start(tmp_path):
    _setup(tmp_path)
    targets = [(104.0, 0.70), (112.0, 0.66)]
    camp = _campaign(tmp_path, "--warm-start", "best", *[a for c, s in targets for a in ("--target", f"{c},{s}")])
    assert [tuple(t) for t in camp.targets] == targets and camp.state["settings"]["warm_start"] == "best"
    pool = camp.pool()
    lb.run(camp, lb.Evaluators(workers=1), max_targets=1, log=lambda *_: None)
    r = camp.records[0]
    w = r["warm_start"]
    # the candidates: both recombinations, then the five nearest points' own sets
    assert w["method"] == "best" and [c["method"] for c in w["candidates"][:2]] == ["original", "simplex"]
    rows, _ = pool.nearest(*r["target"], k=5)
    assert [c["rows"] for c in w["candidates"][2:]] == [[int(x)] for x in rows]
    # on an affine body both recombinations hit the target (c3 + d_steady); a point's own set costs
    # what its gait costs by eq. 15 worked by hand
    assert [c["cost"] for c in w["candidates"][:2]] == [pytest.approx(125.1)] * 2
    for c in w["candidates"][2:]:
        assert c["cost"] == pytest.approx(_eq15_by_hand(pool.gait[c["rows"][0]], r["target"]))
    assert w["chosen"] == 0      # the first of equal costs
    # the evaluations count the candidates too (the CMA stopped at its first generation of 4)
    assert r["evaluations"] == 4 + len(w["candidates"])
    # resumed, the campaign keeps its settings and the given targets
    again = _campaign(tmp_path, "--resume", "--warm-start", "best",
                      *[a for c, s in targets for a in ("--target", f"{c},{s}")])
    lb.run(again, lb.Evaluators(workers=1), log=lambda *_: None)
    assert [x["target"] for x in again.records] == [list(t) for t in targets]
    with pytest.raises(lb.CampaignInputError, match="warm_start: 'best' there, 'recombination' now"):
        _campaign(tmp_path, "--resume", *[a for c, s in targets for a in ("--target", f"{c},{s}")])


def test_a_target_that_ends_at_a_known_points_own_set_adds_no_row(tmp_path):
    from flexgait_supraspinal.library import load_library

    _setup(tmp_path)
    known = load_library(tmp_path / "start.csv")
    c, s = (float(x) for x in known.gait[2])
    # at a known gait the recombination is that point's own set (its weights are all 0), the
    # affine body walks it at cost c3 + d_steady and no candidate can cost less
    camp = _campaign(tmp_path, "--target", f"{c!r},{s!r}", "--target", "104,0.70")
    lb.run(camp, lb.Evaluators(workers=1), max_targets=1, log=lambda *_: None)
    r = camp.records[0]
    assert r["target"] == [c, s] and r["status"] == "failed" and r["control"] is None
    assert r["why"].startswith("its best candidate is known point 2's own set")
    assert not (tmp_path / "camp" / lb.LIBRARY).exists()


def test_a_campaign_from_before_the_warm_start_and_target_settings_resumes(tmp_path):
    _setup(tmp_path)
    _campaign(tmp_path)
    path = tmp_path / "camp" / lb.STATE
    st = json.loads(path.read_text())
    for k in ("warm_start", "targets"):
        del st["settings"][k]
    path.write_text(json.dumps(st))
    assert len(_campaign(tmp_path, "--resume").targets) == 19
    with pytest.raises(lb.CampaignInputError, match="warm_start: 'recombination' there, 'best' now"):
        _campaign(tmp_path, "--resume", "--warm-start", "best")


# ---------------------------------------------------------------------------------- refusals


@pytest.mark.parametrize("extra, words", [
    (("--margin", "-0.1"), "--margin -0.1"),
    (("--margin", "nan"), "--margin nan"),
    (("--spacing", "0,0.03"), "--spacing"),
    (("--spacing", "five"), "--spacing"),
    (("--region", "fast"), "--region 'fast'"),
    (("--budget-evals", "0"), "--budget-evals 0"),
    (("--from", "no_such_set"), "--from"),
    (("--resume",), "is not there"),
    (("--target", "100"), "--target '100'"),
    (("--target", "nan,0.7"), "--target 'nan,0.7'"),
    (("--target", "100,-0.7"), "step_length_m"),
    (("--target", "100,0.7", "--target", "100,0.70"), "given twice"),
])
def test_bad_input_is_refused_with_the_reason(tmp_path, extra, words):
    _setup(tmp_path)
    with pytest.raises(lb.CampaignInputError, match=None) as e:
        _campaign(tmp_path, *extra)
    assert words in str(e.value)


def test_an_out_file_name_is_refused_for_a_campaign(tmp_path):
    _setup(tmp_path)
    args = _args(tmp_path)
    args.out = str(tmp_path / "lib.csv")
    with pytest.raises(lb.CampaignInputError, match="a campaign writes a folder"):
        lb.prepare(args, "test", AffineGaitBody)
    assert not (tmp_path / "lib.csv").exists()


def test_missing_start_library_and_a_campaign_in_the_way_are_refused(tmp_path):
    with pytest.raises(lb.CampaignInputError, match="not found"):
        _campaign(tmp_path)      # no start.csv written
    _setup(tmp_path)
    _campaign(tmp_path)
    with pytest.raises(lb.CampaignInputError, match="already holds a campaign"):
        _campaign(tmp_path)
    with pytest.raises(lb.CampaignInputError, match="seed: 7 there, 8 now"):
        _campaign(tmp_path, "--resume", "--seed", "8")


def test_campaign_and_set_options_do_not_mix(tmp_path, capsys):
    from flexgait_bringup.verbs.library import main

    args = _args(tmp_path, "--duration", "20")
    assert main(args) == 2 and "--duration is for SETs" in capsys.readouterr().err
    args = _args(tmp_path)
    args.sets = ["self_selected"]
    assert main(args) == 2 and "campaign options, not allowed with SETs" in capsys.readouterr().err


# ------------------------------------------------------------------------------ the real body


def test_a_smoke_campaign_of_the_real_body_runs_end_to_end(tmp_path):
    out = tmp_path / "camp"
    cmd = [sys.executable, "-m", "flexgait_bringup.cli", "library", "build", "--out", str(out), "--smoke",
           "--max-targets", "1", "--popsize", "2", "--budget-evals", "2", "--workers", "1"]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    st = json.loads((out / lb.STATE).read_text())
    assert len(st["targets"]) == 113 and len(st["records"]) == 1 and st["settings"]["check_s"] == 11.0
    r = st["records"][0]
    assert r["evaluations"] == 2 and r["warm_start"]["method"] == "original"
    assert "[  1/113] target" in p.stdout and "core-h" in p.stdout
    # the same command again is refused; with --resume it takes the next target
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    assert p.returncode == 2 and "--resume continues it" in p.stderr
    p = subprocess.run(cmd + ["--resume"], capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    st = json.loads((out / lb.STATE).read_text())
    assert [x["index"] for x in st["records"]][:1] == [r["index"]] and len(st["records"]) == 2
    assert "[  2/113] target" in p.stdout and len(st["sessions"]) == 2  # the refused run is none
    if r["status"] == "accepted":
        from flexgait_supraspinal.library import load_library

        lib = load_library(out / lb.LIBRARY)
        acc = [x for x in st["records"] if x["status"] == "accepted"]
        assert len(lib) == len(acc) and lib.gait[0] == pytest.approx(r["gait"]) and math.isfinite(r["cost"])


def test_the_local_pool_gives_the_serial_records(tmp_path):
    # two spawned workers on the stand-in body (no walks): each target's objective travels with its jobs
    for d in ("a", "b"):
        (tmp_path / d).mkdir()
        _setup(tmp_path / d)
    serial = _continuous(tmp_path, 2, "--target-cost", "0")
    pooled = _campaign(tmp_path / "b", "--target-cost", "0")
    ev = lb.Evaluators(workers=2)
    try:
        lb.run(pooled, ev, max_targets=2, log=lambda *_: None)
    finally:
        ev.close()
    assert [r["cores"] for r in pooled.records] == [2, 2]
    skip = {"cores"}
    assert [{k: v for k, v in r.items() if k not in skip} for r in _outcome(pooled)] == \
        [{k: v for k, v in r.items() if k not in skip} for r in _outcome(serial)]


def test_ray_gives_the_serial_records(tmp_path):
    pytest.importorskip("ray")
    for d in ("a", "b"):
        (tmp_path / d).mkdir()
        _setup(tmp_path / d)
    serial = _continuous(tmp_path, 1, "--target-cost", "0")
    on_ray = _campaign(tmp_path / "b", "--target-cost", "0")
    ev = lb.Evaluators(workers=1, ray_address="local")   # actors per target, Ray's own local instance
    lb.run(on_ray, ev, max_targets=1, log=lambda *_: None)
    ev.close()
    assert _outcome(on_ray) == _outcome(serial)


def test_sigterm_and_a_shell_ignored_sigint_end_the_campaign_resumably(tmp_path):
    # a campaign started with `nohup ... &` inherits SIGINT ignored: SIGTERM must still end it as
    # Ctrl-C does (exit 130, the resume hint), with the state it last wrote
    import signal
    import time

    out = tmp_path / "camp"
    cmd = [sys.executable, "-m", "flexgait_bringup.cli", "library", "build", "--out", str(out), "--smoke",
           "--popsize", "2", "--budget-evals", "200", "--workers", "1"]
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                         preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_IGN))
    deadline = time.monotonic() + 240
    while not (out / lb.STATE).exists() and p.poll() is None and time.monotonic() < deadline:
        time.sleep(0.2)
    time.sleep(2.0)                      # inside the first target's evaluations
    p.send_signal(signal.SIGTERM)
    _, err = p.communicate(timeout=120)
    assert p.returncode == 130, err
    assert "interrupted; --resume continues" in err
    st = json.loads((out / lb.STATE).read_text())
    assert len(st["targets"]) == 113
