"""Experiments resume where they stopped (run_jobs' journal): a rerun with the same settings walks
only the jobs missing and returns what an uninterrupted run returns."""
from __future__ import annotations

import json
import pathlib

import pytest

from flexgait_bringup.experiments import JOURNAL, run_jobs


def _square(job):
    """A stand-in walk: x -> {x, x**2 / 3} (a float that JSON must carry exactly); it leaves a file
    per call in ``calls`` and fails on ``fail_at`` while ``flag`` exists (an interruption)."""
    x, calls, fail_at, flag = job
    pathlib.Path(calls, f"{x}").write_text("")
    if x == fail_at and pathlib.Path(flag).exists():
        raise KeyboardInterrupt("interrupted")
    return {"x": x, "y": x * x / 3.0}


def _jobs(tmp_path, n=8, fail_at=-1):
    calls = tmp_path / "calls"
    calls.mkdir(exist_ok=True)
    flag = tmp_path / "flag"
    return [(x, str(calls), fail_at, str(flag)) for x in range(n)], calls, flag


def _called(calls) -> set:
    out = {int(p.name) for p in calls.iterdir()}
    for p in calls.iterdir():
        p.unlink()
    return out


def test_an_interrupted_run_resumes_with_the_jobs_missing_only(tmp_path):
    jobs, calls, flag = _jobs(tmp_path, fail_at=5)
    whole = run_jobs(_square, jobs, 1)                       # no folder: no journal, all jobs
    assert whole == [{"x": x, "y": x * x / 3.0} for x in range(8)] and _called(calls) == set(range(8))
    run = tmp_path / "run"
    run.mkdir()
    flag.write_text("")
    with pytest.raises(KeyboardInterrupt):
        run_jobs(_square, jobs, 1, run, {"grid": "coarse"})
    assert _called(calls) == set(range(6))                   # 0-4 done and journaled, 5 interrupted
    flag.unlink()
    assert run_jobs(_square, jobs, 1, run, {"grid": "coarse"}) == whole      # the same bits, from JSON
    assert _called(calls) == {5, 6, 7}
    assert run_jobs(_square, jobs, 2, run, {"grid": "coarse"}) == whole      # all there: nothing walks
    assert _called(calls) == set()


def test_other_settings_or_job_counts_start_afresh(tmp_path):
    jobs, calls, _ = _jobs(tmp_path)
    run = tmp_path / "run"
    run.mkdir()
    run_jobs(_square, jobs, 2, run, {"duration_s": 20.0})
    assert _called(calls) == set(range(8))
    run_jobs(_square, jobs, 2, run, {"duration_s": 10.0})
    assert _called(calls) == set(range(8))
    run_jobs(_square, jobs[:5], 1, run, {"duration_s": 10.0})
    assert _called(calls) == set(range(5))
    head = json.loads((run / JOURNAL).read_text().splitlines()[0])
    assert head == {"settings": {"duration_s": 10.0}, "jobs": 5}


def test_a_line_cut_off_by_the_interruption_runs_its_job_again(tmp_path):
    jobs, calls, _ = _jobs(tmp_path)
    run = tmp_path / "run"
    run.mkdir()
    whole = run_jobs(_square, jobs, 1, run, {})
    _called(calls)
    lines = (run / JOURNAL).read_text().splitlines()
    (run / JOURNAL).write_text("\n".join(lines[:-2] + [lines[-2][:9]]))   # job 6 cut mid-line, 7 lost
    assert run_jobs(_square, jobs, 1, run, {}) == whole
    assert _called(calls) == {6, 7}
    # the cut line stays apart from the records appended after it: a third run walks nothing
    assert run_jobs(_square, jobs, 1, run, {}) == whole and _called(calls) == set()


def test_the_generalization_command_resumes_to_the_same_table(tmp_path):
    # the real wiring: the coarse grid's 19 walks (1 s each), its journal cut to 10 jobs, then the
    # same command again: the table equals the uninterrupted one's, byte for byte
    from flexgait_bringup.experiments.generalization import run

    out = tmp_path / "g"
    run("original", "coarse", 1.0, str(out), 2)
    table = (out / "generalization.csv").read_bytes()
    lines = (out / JOURNAL).read_text().splitlines()
    assert len(lines) == 20
    (out / JOURNAL).write_text("\n".join(lines[:11]) + "\n")
    (out / "generalization.csv").unlink()
    run("original", "coarse", 1.0, str(out), 2)
    assert (out / "generalization.csv").read_bytes() == table
    assert len((out / JOURNAL).read_text().splitlines()) == 20
