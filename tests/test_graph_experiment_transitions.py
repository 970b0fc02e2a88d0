"""`flexgait experiment transitions --runner graph` (issue 22, point 3): a path walked through the
ROS 2 node graph, its switches sent over /gait_command and recorded, gives the same rows as the
in-process runner, and the path's bag holds the switches it made."""
from __future__ import annotations

import csv

import pytest

from flexgait_bringup.experiments import transitions
from flexgait_bringup.recording import BagReader

pytestmark = pytest.mark.ros

SEGMENT_S = 0.6     # seven gaits of 0.6 s: six switches in 4.2 s, while the walk still stands


def _rows(folder, name="transitions.csv"):
    with open(folder / name, newline="") as f:
        return list(csv.DictReader(f))


def test_a_path_through_the_graph_equals_the_inprocess_path_and_is_recorded(tmp_path):
    g = transitions.run("original", SEGMENT_S, str(tmp_path / "graph"), None, runner="graph", which="1")
    p = transitions.run("original", SEGMENT_S, str(tmp_path / "inprocess"), 1, runner="inprocess", which="1")
    rows_g, rows_p = _rows(tmp_path / "graph"), _rows(tmp_path / "inprocess")
    # the same bits: every field of every segment, fall time included, as written to the CSV
    assert rows_g == rows_p and len(rows_g) >= 1
    # and every step of the figure: heel-strike time, cadence and step length
    steps_g = _rows(tmp_path / "graph", "transitions_steps.csv")
    assert steps_g == _rows(tmp_path / "inprocess", "transitions_steps.csv") and len(steps_g) >= 2
    assert g["runner"] == "graph" and p["runner"] == "inprocess" and g["paths_walked"] == [1]
    # the bag of the path holds the switches that fell before its end (a fall ends the walk)
    bag = BagReader(tmp_path / "graph" / "bags" / "path1")
    assert bag.complete and not bag.problems
    switches = [m for _, _, m in bag.messages(topics=["/gait/switches"])]
    ended_s = float(rows_g[-1]["fall_time_s"]) if rows_g[-1]["fall_time_s"] else 7 * SEGMENT_S
    expected = sum(1 for i in range(1, 7) if i * SEGMENT_S < ended_s - 1e-9)
    assert len(switches) == expected


@pytest.mark.parametrize("bad, allowed", [("runner", "inprocess, graph"), ("paths", "from 1 to 6")])
def test_a_bad_runner_or_path_list_is_refused(tmp_path, bad, allowed):
    kw = {"runner": "ros"} if bad == "runner" else {"which": "0,7"}
    with pytest.raises(transitions.TransitionsInputError, match=allowed):
        transitions.run("original", SEGMENT_S, str(tmp_path), 1, **kw)
    assert not any(tmp_path.iterdir())
