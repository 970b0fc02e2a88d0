"""The bag's record of gait switches is complete (issue 25): after a burst of 50 commands, the
recorded /gait/switches holds exactly the switches the planner accepted and applied, each with its
command id, source, apply time and control set, while the latched /gait/active keeps fewer."""
from __future__ import annotations

import math
import re

import pytest

from flexgait_bringup.recording import BagReader
from flexgait_supraspinal.control_parameters import ControlParameters
from flexgait_supraspinal.gait_commands import GaitRequest, ScheduledCommand

pytestmark = pytest.mark.ros

N = 50


def test_every_accepted_switch_of_a_burst_is_in_the_bag(graph):
    r = graph("switches", 4.0, pace="fast", record=True)
    ps = r.launcher.parameters
    lib = ps.gait_library()
    points = [tuple(map(float, g)) for g in lib.gait]
    keep_v = ps.control.initial_speed_m_s
    # 50 commands sent at once: two by two at the same simulated time, 20 ms apart, all learned gaits
    schedule = [ScheduledCommand.build(GaitRequest.target(*points[i % len(points)], apply_at_s=0.5 + 0.02 * (i // 2)),
                                       lib, keep_initial_speed=keep_v) for i in range(N)]
    r.start(schedule)
    res = r.wait(timeout_s=180)
    r.check_clean()
    assert res.summary["fell"] is False, res.summary
    bag = BagReader(r.bag)
    switches = [m for _, _, m in bag.messages(topics=["/gait/switches"])]
    statuses = [m for _, _, m in bag.messages(topics=["/gait_command_status"])]
    accepted = [s.command_id for s in statuses if s.accepted]
    # the planner's own count, from its log at the end of the run
    m = re.search(r"gait commands: (\d+) accepted, (\d+) refused; (\d+) switches applied, (\d+) still pending",
                  r.log("supraspinal"))
    assert m, r.log("supraspinal")[-2000:]
    n_acc, n_ref, n_applied, n_pending = map(int, m.groups())
    assert (n_acc, n_ref, n_applied, n_pending) == (N, 0, N, 0)
    assert len(accepted) == n_acc
    assert len(switches) == n_applied, (len(switches), n_applied)
    # in the order applied, each once, with what the command said and what the planner made of it
    assert [s.sequence for s in switches] == list(range(1, N + 1))
    assert [s.command_id for s in switches] == list(range(1, N + 1))
    for s, c in zip(switches, schedule):
        assert s.command_source == "schedule" and s.source.startswith("library:")
        assert abs(s.applied_at_s - c.t_s) < 1e-9 and s.accepted_at_s <= s.applied_at_s
        assert abs(s.header.stamp.sec + s.header.stamp.nanosec * 1e-9 - s.applied_at_s) < 1e-9
        assert (s.target_cadence_steps_per_min, s.target_step_length_m) == (c.request.cadence_steps_per_min,
                                                                            c.request.step_length_m)
        assert ControlParameters.from_msg(s.parameters) == c.control
    # what the latched topic kept, for comparison (it cannot hold them all)
    active = [a.command_id for _, _, a in bag.messages(topics=["/gait/active"]) if a.command_id]
    print(f"{len(switches)} switches recorded on /gait/switches, {len(active)} of them on /gait/active")
    assert len(active) <= len(switches)
    assert all(math.isfinite(s.applied_at_s) for s in switches)


def test_the_recorder_subscribes_to_the_switches_with_the_planners_qos():
    from flexgait_bringup import recorder_node
    from flexgait_supraspinal import supraspinal_node
    from flexgait_supraspinal.switch_record import SWITCH_DEPTH

    assert recorder_node.SWITCH_QOS == supraspinal_node.SWITCH_QOS
    assert supraspinal_node.SWITCH_QOS.depth == SWITCH_DEPTH >= 1000


def test_a_start_up_schedule_longer_than_the_topic_keeps_is_refused_before_any_node_starts(tmp_path):
    """The planner receives a start-up schedule as a late joiner of a transient-local topic that
    keeps its last COMMAND_DEPTH messages: a longer one would silently lose its first commands."""
    from flexgait_bringup.graph import GraphLauncher
    from flexgait_bringup.parameter_set import ParameterSet
    from flexgait_bringup.verbs.walk import default_parameter_set
    from flexgait_common.topics import COMMAND_DEPTH

    ps = ParameterSet.load(default_parameter_set())
    lib = ps.gait_library()
    c = ScheduledCommand.build(GaitRequest.target(*map(float, lib.gait[0]), apply_at_s=1.0), lib,
                               keep_initial_speed=ps.control.initial_speed_m_s)
    g = GraphLauncher(tmp_path, ps, duration_s=1.0, record=False)
    with pytest.raises(ValueError, match=f"at most {COMMAND_DEPTH}"):
        g.start([c] * (COMMAND_DEPTH + 1))
    assert g.procs == {}
