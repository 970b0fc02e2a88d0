"""The running graph under bad input and failures: malformed gait commands, a killed node."""
import glob
import json
import math
import os
import pathlib
import re
import signal
import subprocess
import sys
import tempfile
import time

import pytest

from flexgait_bringup.recording import BagReader

from conftest import spawn_python, wait_for

pytestmark = pytest.mark.ros

FUZZ = r'''
import math, sys, time, json, random
import rclpy
from flexgait_msgs.msg import GaitCommand, GaitCommandStatus, ActiveGait
from flexgait_common.ros.qos import COMMAND_QOS, LATCHED_QOS, STATUS_QOS
from flexgait_common.topics import TOPICS
rng = random.Random(7)
# invalid for every target: not finite, not positive, or far beyond any human gait
bad_targets = [float("nan"), float("inf"), -float("inf"), -5.0, 0.0, -1e-9, 1e9, 1e300, 3000.0]
# invalid for every control-parameter field (all ranges lie within [-2, 5 pi])
bad_values = [float("nan"), float("inf"), -float("inf"), -5.0, 1e9, -1e300, 3000.0]
fields = ["initial_speed_m_s", "swing_duration_s", "propulsion_m_s2", "stance_hip_reference_rad",
          "late_swing_hip_target_rad", "late_swing_knee_target_rad", "swing_ankle_target_rad",
          "early_swing_hip_target_rad", "early_swing_knee_target_rad"]
good = dict(initial_speed_m_s=1.25, swing_duration_s=0.58, propulsion_m_s2=0.44, stance_hip_reference_rad=2.935,
            late_swing_hip_target_rad=2.70, late_swing_knee_target_rad=6.283, swing_ankle_target_rad=2.83,
            early_swing_hip_target_rad=4.04, early_swing_knee_target_rad=4.04)
def command(i):
    m = GaitCommand(); m.command_id = 1000 + i; m.source = "fuzz"
    kind = i % 5
    if kind == 0:      # a bad cadence
        m.mode = 0; m.cadence_steps_per_min = rng.choice(bad_targets); m.step_length_m = 0.8
    elif kind == 1:    # a bad step length
        m.mode = 0; m.cadence_steps_per_min = 110.0; m.step_length_m = rng.choice(bad_targets)
    elif kind == 2:    # an empty parameter set
        m.mode = 1
    elif kind == 3:    # one bad field in an otherwise good set
        m.mode = 1
        for k, v in good.items(): setattr(m.parameters, k, v)
        setattr(m.parameters, rng.choice(fields), rng.choice(bad_values))
    else:              # an unknown mode or a bad application time
        if i % 2: m.mode = 7
        else:
            m.mode = 0; m.cadence_steps_per_min = 110.0; m.step_length_m = 0.8; m.apply_at_s = float("nan")
    return m
rclpy.init()
node = rclpy.create_node("fuzzer")
answers = {}
actives = []
node.create_subscription(GaitCommandStatus, TOPICS["gait_status"], lambda m: answers.__setitem__(m.command_id, m), STATUS_QOS)
node.create_subscription(ActiveGait, TOPICS["gait_active"], lambda m: actives.append(m.command_id), LATCHED_QOS)
pub = node.create_publisher(GaitCommand, TOPICS["gait_command"], COMMAND_QOS)
t0 = time.monotonic()
while pub.get_subscription_count() < 2 and time.monotonic() - t0 < 20: rclpy.spin_once(node, timeout_sec=0.05)
for i in range(200):
    pub.publish(command(i)); rclpy.spin_once(node, timeout_sec=0.0)
t0 = time.monotonic()
while len(answers) < 200 and time.monotonic() - t0 < 30: rclpy.spin_once(node, timeout_sec=0.05)
out = {"n": len(answers), "accepted": sum(a.accepted for a in answers.values()),
       "no_field": sum(1 for a in answers.values() if not a.accepted and not a.field),
       "fields": sorted({a.field for a in answers.values()}),
       "sample_reasons": [answers[k].reason for k in sorted(answers)[:5]], "actives": actives}
print("RESULT " + json.dumps(out), flush=True)
'''


def _sim_time(run) -> float:
    m = re.findall(r"run over|simulation starts", run.log("plant"))
    return len(m)


def test_malformed_gait_commands_are_rejected_and_the_gait_continues(graph):
    r = graph("fuzz", 30.0, pace="realtime", record=False).start()
    wait_for(lambda: "simulation starts" in r.log("plant"), 60, "the plant to start")
    fz = spawn_python(FUZZ)
    out, _ = fz.communicate(timeout=120)
    line = [x for x in out.splitlines() if x.startswith("RESULT ")]
    assert line, out[-3000:]
    res = json.loads(line[0][7:])
    assert res["n"] == 200, res                      # every command answered
    assert res["accepted"] == 0, res                 # none accepted
    assert res["no_field"] == 0, res                 # every rejection names the field
    assert set(res["fields"]) <= {"cadence_steps_per_min", "step_length_m", "parameters", "mode", "apply_at_s",
                                  "initial_speed_m_s", "swing_duration_s", "propulsion_m_s2",
                                  "stance_hip_reference_rad", "late_swing_hip_target_rad",
                                  "late_swing_knee_target_rad", "swing_ankle_target_rad",
                                  "early_swing_hip_target_rad", "early_swing_knee_target_rad"}, res
    assert all(("allowed" in s) or ("must" in s) or ("needs" in s) for s in res["sample_reasons"]), res
    assert res["actives"] == [0], res                # the start-up gait is the only one ever in force
    # no node died, and the gait goes on: stop the run now and check every exit
    for name, p in r.launcher.procs.items():
        assert p.poll() is None, f"{name} died during the fuzzing:\n{r.log(name)[-2000:]}"
    codes = r.launcher.stop()
    assert all(c == 0 for c in codes.values()), (codes, {n: r.log(n)[-1500:] for n in codes})


def _log_times(text: str, pattern: str) -> list[float]:
    """Wall-clock stamps of ROS log lines matching ``pattern``."""
    return [float(m.group(1)) for m in re.finditer(r"\[(\d+\.\d+)\] \[[^\]]+\]: .*" + pattern, text)]


@pytest.mark.parametrize("victim", ["plant", "spinal_cord", "supraspinal"])
def test_a_killed_node_is_reported_within_two_seconds(tmp_path, victim):
    """SIGKILL one node of a `flexgait walk`: the others report it within 2 s of wall time, the walk
    exits non-zero naming it, and the bag recorded so far stays readable."""
    env = os.environ.copy()
    run_id = f"kill-{victim}-{os.getpid()}"
    walk = subprocess.Popen([sys.executable, "-m", "flexgait_bringup.cli", "walk", "--duration", "60", "--pace",
                             "realtime", "--record", str(tmp_path), "--run-id", run_id],
                            env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    exes = {"plant": "flexgait_sim/plant", "spinal_cord": "flexgait_spinal/spinal_cord",
            "supraspinal": "flexgait_supraspinal/supraspinal", "recorder": "flexgait_bringup/recorder"}
    bag = tmp_path / run_id
    logs = bag / "logs"

    def running_pid(name):
        # this walk's own node only (-P: a child of its launcher), never another run's on the machine
        out = subprocess.run(["pgrep", "-P", str(walk.pid), "-f", f"lib/{exes[name]} "], capture_output=True,
                             text=True).stdout.split()
        pids = [int(p) for p in out if int(p) != os.getpid()]
        return pids[0] if pids else None

    def reported(name):
        # while the walk runs, the logs are in its work folder; it moves them into the bag at the end
        live = glob.glob(os.path.join(tempfile.gettempdir(), f"flexgait-{run_id}-*", "logs", f"{name}.log"))
        return any(f"node '{victim}' stopped responding" in pathlib.Path(p).read_text(errors="replace")
                   for p in live + [str(logs / f"{name}.log")] if os.path.exists(p))

    try:
        pid = wait_for(lambda: running_pid(victim), 60, f"{victim} to start")
        wait_for(lambda: (bag / "metadata.yaml").exists() and BagReader(bag).topics().get("/afferent")
                 and BagReader(bag).topics()["/afferent"].count > 50, 60, "the run to be under way")
        survivors = {n: running_pid(n) for n in exes if n != victim}
        t_kill = time.time()
        os.kill(pid, signal.SIGKILL)
        # a survivor that has not reported by the deadline gets SIGUSR1: the nodes' faulthandler
        # writes every thread's stack into its log, so a failure below shows where it was stuck
        while time.time() < t_kill + 2.0 and not all(reported(n) for n in survivors):
            time.sleep(0.05)
        for n, p in survivors.items():
            if p is not None and not reported(n):
                try:
                    os.kill(p, signal.SIGUSR1)
                except ProcessLookupError:
                    pass
        out, err = walk.communicate(timeout=60)
    finally:
        if walk.poll() is None:
            walk.kill()
    assert walk.returncode != 0
    assert f"node '{victim}' died" in err, err[-3000:]
    delays = {}
    for other in survivors:
        times = _log_times((logs / f"{other}.log").read_text(errors="replace"),
                           f"node '{victim}' stopped responding")
        assert times, f"{other} did not report {victim}:\n{(logs / f'{other}.log').read_text()[-1500:]}"
        delays[other] = times[0] - t_kill
    late = {n: (logs / f"{n}.log").read_text(errors="replace")[-4000:] for n, d in delays.items() if d >= 2.0}
    assert not late, (delays, late)      # the late ones' logs end with their stacks at the deadline
    # the walk's work folder is gone; the nodes' parameter files are in the bag next to the logs
    assert not glob.glob(os.path.join(tempfile.gettempdir(), f"flexgait-{run_id}-*"))
    assert (bag / "params" / f"{victim}.params.yaml").exists()
    r = BagReader(bag)
    assert r.topics()["/afferent"].count > 50
    n = sum(1 for _ in r.messages(topics=["/afferent"]))
    assert n == r.topics()["/afferent"].count
