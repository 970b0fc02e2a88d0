"""`flexgait experiment random-transitions`: start points, target draws and success counting."""
from __future__ import annotations

import numpy as np
import pytest

from experiment_cli import walk_then_refuse
from flexgait_bringup.experiments.random_transitions import (RandomTransitionsInputError, schedule, start_rows,
                                                             summarize)
from flexgait_supraspinal.library import load_library


def test_start_points_are_the_three_nearest_the_median_speed():
    lib = load_library()
    rows = start_rows(lib)
    v = lib.gait[:, 0] * lib.gait[:, 1] / 60
    dist = np.abs(v - np.median(v))
    assert len(set(rows)) == 3 and max(dist[rows]) <= np.sort(dist)[2] + 1e-12


def test_start_points_that_fall_without_a_switch_are_passed_over(monkeypatch):
    # the bookkeeping of the check (the walks are stubbed: which rows fall is the stub's): of the
    # rows nearest the median speed, nearest first, the first three that stand are the starts, and
    # those passed over are reported with their fall times; fewer than three is refused
    from flexgait_bringup.experiments import random_transitions as rt

    lib = load_library()
    order = start_rows(lib, None)
    falls = {order[0]: 3.5, order[2]: 40.0}
    monkeypatch.setattr(rt, "_stands", lambda job: (job[1], falls.get(job[1])))
    chosen, skipped = rt.walking_start_rows(lib, 120.0, workers=1)
    assert chosen == [order[1], order[3], order[4]]
    assert skipped == [(order[0], 3.5), (order[2], 40.0)]
    monkeypatch.setattr(rt, "_stands", lambda job: (job[1], 1.0 if job[1] not in order[:2] else None))
    with pytest.raises(RandomTransitionsInputError, match="fewer than three basis points walk 120 s"):
        rt.walking_start_rows(lib, 120.0, workers=1)


@pytest.mark.parametrize("interval", [1.0, 10.0])
def test_each_target_lies_within_the_interval_of_the_previous_and_inside_the_cover(interval):
    lib = load_library()
    start = start_rows(lib)[0]
    t = schedule(lib, start, interval, 5, seed=3)
    prev = tuple(lib.gait[start])
    for c, s in t:
        assert abs(c - prev[0]) <= interval and abs(s - prev[1]) <= interval / 100 + 1e-12
        assert lib.covers(c, s)
        prev = (c, s)
    assert schedule(lib, start, interval, 5, seed=3) == t          # a seed gives the same walk
    assert schedule(lib, start, interval, 5, seed=4) != t


def test_a_draw_whose_interpolation_is_invalid_is_drawn_again():
    # five neighbours that do not surround a target can extrapolate a swing target out of its
    # range inside the cover too: such a point is covered yet not commandable. A 0.5 steps/min x
    # 0.005 m scan of the own library's cover finds one
    from flexgait_bringup.experiments.random_transitions import commandable
    from flexgait_bringup.experiments.transfer import load
    from flexgait_supraspinal.control_parameters import ControlParameterError

    _, own = load("own")
    g = own.gait
    bad = None
    for c in np.arange(g[:, 0].min(), g[:, 0].max(), 0.5):
        for s in np.arange(g[:, 1].min(), g[:, 1].max(), 0.005):
            if bad is None and own.covers(c, s):
                try:
                    own.interpolate(c, s, method="original")
                except ControlParameterError:
                    bad = (float(c), float(s))
    assert bad is not None
    assert not commandable(own, *bad)
    start = start_rows(own)[0]
    for seed in range(3):
        for c, s in schedule(own, start, 10.0, 5, seed=seed):
            assert commandable(own, c, s)


def test_success_is_counted_per_interval():
    rows = [{"interval": 1.0, "fell": False}, {"interval": 1.0, "fell": True}, {"interval": 10.0, "fell": True}]
    s = summarize(rows)
    assert s["walks"] == 3 and s["success_rate"] == {"1": 0.5, "10": 0.0} and s["successes"] == {"1": 1, "10": 0}


def test_the_command_runs_and_refuses_bad_counts(tmp_path):
    _, s = walk_then_refuse("random-transitions", ["--walks", "1", "--duration", "1", "--workers", "1"], tmp_path,
                            ["--walks", "0"], "--walks 0")
    assert s["walks"] == 15 and set(s["success_rate"]) == {"1", "3", "5", "7.5", "10"}
    assert (tmp_path / "random_transitions.png").stat().st_size > 0          # fig. 7
    with pytest.raises(RandomTransitionsInputError, match="1000 draws"):
        # a one-point library covers nothing around its point: no draw can land inside
        class Tiny:
            gait = np.array([[100.0, 0.7]])

            def covers(self, c, s):
                return False
        schedule(Tiny(), 0, 1.0, 1, seed=0)
