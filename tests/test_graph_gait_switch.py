"""A live gait switch in the node graph: the planner resolves a target gait in the body's own
library, reports it on /gait/active, the model walks on, and the graph's run equals the
in-process runner's."""
from __future__ import annotations

import json
import math
import subprocess
import sys

from flexgait_bringup.parameter_set import ParameterSet
from flexgait_bringup.recording import BagReader
from flexgait_supraspinal.gait_commands import GaitRequest, resolve

# 117 steps/min, 0.80 m: inside the shipped library (its convex hull), no basis point of it, in a
# stretch where switches from the self-selected gait walk on (docs/GAIT_LIBRARY.md, "This
# body's library"); the switch at 5 s comes while the self-selected gait is still settling
TARGET = (117.0, 0.80)
SWITCH = ["--switch", "5", *map(str, TARGET)]


def _walk(tmp_path, runner, record):
    cmd = [sys.executable, "-m", "flexgait_bringup.cli", "walk", "--runner", runner, "--duration", "20", "--json",
           *SWITCH] + (["--record", str(tmp_path / runner)] if record else ["--no-record"])
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=240)
    assert p.returncode == 0, p.stderr[-3000:]
    return json.loads(p.stdout.strip().splitlines()[-1])


def test_graph_switches_to_a_library_target_and_walks_on(tmp_path):
    g = _walk(tmp_path, "graph", record=True)
    i = _walk(tmp_path, "inprocess", record=False)
    assert g["fell"] is False and i["fell"] is False
    # one model, two runners: the same switch gives the same walk to the last bit
    assert g["distance_m"] == i["distance_m"]
    # /gait/active announces the switch with its target, at the commanded simulated time
    msgs = [m for _, _, m in BagReader(g["bag"]).messages(topics=["/gait/active"])]
    switched = [m for m in msgs if math.isfinite(m.target_cadence_steps_per_min)]
    assert switched, "no /gait/active with a target"
    m = switched[-1]
    assert (m.target_cadence_steps_per_min, m.target_step_length_m) == TARGET
    # the rows the set's interpolation method combines for that target, resolved here again
    ps = ParameterSet.load("self_selected")
    rows = resolve(GaitRequest.target(*TARGET), ps.gait_library(), ps.library_method).neighbour_rows
    assert "library" in m.source and list(m.neighbour_rows) == list(rows) and len(rows) > 1
    assert abs(m.header.stamp.sec + m.header.stamp.nanosec * 1e-9 - 5.0) < 1e-9
    # the planner's answer to the start-up schedule is in the bag too (a recorder that joined after
    # the answer still gets it: the status topic keeps its history for late joiners)
    answers = [m for _, _, m in BagReader(g["bag"]).messages(topics=["/gait_command_status"])]
    assert [(a.command_id, a.accepted) for a in answers] == [(1, True)]
    assert abs(answers[0].applied_at_s - 5.0) < 1e-9
