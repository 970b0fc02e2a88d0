"""Generated hostile gait commands against a running graph (issue 25): every one is answered as
the in-process command path answers it, no node dies, and the walker keeps walking."""
from __future__ import annotations

import json
import math
import os
import pathlib
import subprocess
import sys
import time

import pytest
from hypothesis import given, settings

from flexgait_supraspinal.control_parameters import GaitRequestError
from flexgait_supraspinal.gait_commands import GaitRequest, resolve

from conftest import wait_for

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "src" / "flexgait_supraspinal" / "test"))
from gait_command_strategies import gait_commands  # noqa: E402

pytestmark = pytest.mark.ros

N_COMMANDS = 120
DURATION_S = 20.0


def generated_commands(n: int) -> list:
    """``n`` commands from the strategy, the same ones every run (derandomized)."""
    out = []

    @settings(max_examples=n, derandomize=True, database=None, deadline=None)
    @given(gait_commands())
    def collect(m):
        out.append(m)

    collect()
    return out[:n]


def test_generated_hostile_commands_are_all_answered_and_the_walker_walks_on(graph):
    r = graph("hostile", DURATION_S, pace="realtime", record=False).start()
    library = r.launcher.parameters.gait_library()
    msgs = generated_commands(N_COMMANDS)
    assert len(msgs) == N_COMMANDS
    expected = {}
    for i, m in enumerate(msgs):
        m.command_id = 5000 + i
        try:
            resolve(GaitRequest.from_msg(m), library,
                    keep_initial_speed=r.launcher.parameters.control.initial_speed_m_s)
            # accepted: keep it pending past the run's end, so that a generated explicit set (valid,
            # but no gait) cannot make the walker fall; the planner still schedules it
            m.apply_at_s = DURATION_S + 100.0 + i
            expected[m.command_id] = (True, "")
        except GaitRequestError as exc:
            expected[m.command_id] = (False, exc.field)
    n_acc = sum(a for a, _ in expected.values())
    assert 10 <= n_acc <= N_COMMANDS - 50, n_acc          # both outcomes, mostly hostile
    wait_for(lambda: "simulation starts" in r.log("plant"), 90, "the plant to start")

    import rclpy
    from flexgait_msgs.msg import GaitCommand, GaitCommandStatus
    from flexgait_common.ros.qos import COMMAND_QOS, STATUS_QOS
    from flexgait_common.topics import TOPICS

    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    try:
        node = rclpy.create_node("hostile_sender", context=ctx)
        ex = rclpy.executors.SingleThreadedExecutor(context=ctx)
        ex.add_node(node)
        answers = {}
        node.create_subscription(GaitCommandStatus, TOPICS["gait_status"],
                                 lambda a: answers.__setitem__(a.command_id, a), STATUS_QOS)
        pub = node.create_publisher(GaitCommand, TOPICS["gait_command"], COMMAND_QOS)
        t0 = time.monotonic()
        while pub.get_subscription_count() < 1 and time.monotonic() - t0 < 20:
            ex.spin_once(timeout_sec=0.05)
        for m in msgs:
            pub.publish(m)
            ex.spin_once(timeout_sec=0.0)
        # the CLI case of the issue: a time that validated and then overflowed the planner
        cli = subprocess.run([sys.executable, "-m", "flexgait_bringup.cli", "gait", "set", "--cadence", "110",
                              "--step-length", "0.69", "--at", "1e308", "--json"], capture_output=True, text=True,
                             timeout=60, env=os.environ.copy())
        t0 = time.monotonic()
        while len([k for k in answers if k in expected]) < N_COMMANDS and time.monotonic() - t0 < 30:
            ex.spin_once(timeout_sec=0.05)
        node.destroy_node()
    finally:
        rclpy.shutdown(context=ctx)
    got = {k: (a.accepted, a.field) for k, a in answers.items() if k in expected}
    assert len(got) == N_COMMANDS, f"{N_COMMANDS - len(got)} commands unanswered"
    assert got == expected
    for k, a in answers.items():
        if k in expected and a.accepted:
            assert a.applied_at_s > DURATION_S
        elif k in expected:
            assert a.reason and math.isnan(a.applied_at_s)
    assert cli.returncode == 3, (cli.returncode, cli.stdout, cli.stderr[-2000:])
    out = json.loads(cli.stdout.strip().splitlines()[-1])
    assert out["accepted"] is False and out["field"] == "apply_at_s" and "[0, 1e+06] s" in out["reason"], out
    for name, p in r.launcher.procs.items():
        assert p.poll() is None, f"{name} died during the commands:\n{r.log(name)[-2000:]}"
    res = r.wait(timeout_s=120)
    r.check_clean()
    assert res.summary["fell"] is False and res.summary["duration_s"] >= DURATION_S - 1e-9, res.summary
