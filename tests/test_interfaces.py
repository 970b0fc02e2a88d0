"""Interfaces across processes, the package set, and the rule that model cores never import rclpy."""
import ast
import json
import math
import os
import pathlib
import subprocess
import sys
import time

import pytest

from conftest import spawn_python, wait_for

ROOT = pathlib.Path(__file__).resolve().parents[1]

PUBLISHER = r'''
import math, time, rclpy
from rclpy.qos import QoSProfile, ReliabilityPolicy, DurabilityPolicy, HistoryPolicy
import flexgait_msgs.msg as M
qos = QoSProfile(reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST, depth=10,
                 durability=DurabilityPolicy.TRANSIENT_LOCAL)
rclpy.init(); node = rclpy.create_node("iface_pub")
def stamp(m, k):
    m.header.stamp.sec, m.header.stamp.nanosec = 3, 1000 * k
msgs = {}
m = M.ControlParameters(); m.swing_duration_s = 0.58; m.propulsion_m_s2 = 0.44; msgs["ControlParameters"] = m
m = M.GaitCommand(); stamp(m, 1); m.command_id = 7; m.mode = M.GaitCommand.MODE_PARAMETERS
m.parameters.stance_hip_reference_rad = 2.9355; m.apply_at_s = 12.5; m.source = "test"; msgs["GaitCommand"] = m
m = M.GaitCommandStatus(); stamp(m, 2); m.command_id = 7; m.accepted = False; m.field = "cadence_steps_per_min"
m.reason = "must be in (0, 300]"; m.applied_at_s = math.nan; msgs["GaitCommandStatus"] = m
m = M.ActiveGait(); stamp(m, 3); m.source = "explicit"; m.neighbour_rows = [3, 61, 7]; m.command_id = 9
m.parameters.early_swing_knee_target_rad = 4.0416; msgs["ActiveGait"] = m
m = M.AfferentSignals(); stamp(m, 4); m.layout_id = "fg1-x"; m.sample_period_s = 0.001; m.n_samples = 2
m.muscle_length_m = [0.1 * i for i in range(44)]; m.muscle_velocity_m_s = [-0.5] * 44; m.muscle_force_n = [900.0] * 44
m.joint_angle_rad = [3.0] * 16; m.joint_velocity_rad_s = [1.0] * 16; m.joint_acceleration_rad_s2 = [2.0] * 16
m.foot_contact = [1, 0, 0, 1]; m.foot_load_n = [700.0, 0.0, 10.0, 650.0]; m.trunk_position_m = [0.0, 0.1, 1.3] * 2
m.trunk_orientation = [1.0, 0.0, 0.0, 0.0] * 2; m.trunk_velocity_m_s = [1.2, 0, 0] * 2
m.trunk_angular_velocity_rad_s = [0, 0.1, 0] * 2; m.center_of_mass_m = [0, 0, 1.0] * 2
m.center_of_pressure_m = [0.1, 0.1, 0.0, math.nan, math.nan, math.nan]; msgs["AfferentSignals"] = m
m = M.MuscleStimulation(); stamp(m, 5); m.layout_id = "fg1-x"; m.n_samples = 1; m.stimulation = [0.05] * 22
m.sample_period_s = 0.001; msgs["MuscleStimulation"] = m
m = M.DescendingCommand(); stamp(m, 6); m.n_samples = 1; m.threshold_m = [0.09] * 22; m.threshold_rate_m_s = [0.0] * 22
m.stance_hip_reference_rad = [2.9, 2.9]; m.leg_phase = [M.DescendingCommand.PHASE_STANCE, M.DescendingCommand.PHASE_LATE_SWING]
msgs["DescendingCommand"] = m
m = M.GaitEvent(); stamp(m, 7); m.event = M.GaitEvent.TOE_OFF; m.leg = M.GaitEvent.RIGHT; m.step_index = 12; msgs["GaitEvent"] = m
m = M.GaitMetrics(); stamp(m, 8); m.step_index = 12; m.step_length_m = 0.86; m.cadence_steps_per_min = 101.0
m.mean_speed_m_s = 1.45; msgs["GaitMetrics"] = m
m = M.Heartbeat(); stamp(m, 9); m.node = "plant"; m.sim_time_s = 4.2; m.state = M.Heartbeat.STATE_RUNNING; msgs["Heartbeat"] = m
m = M.BodyState(); stamp(m, 10); m.nq, m.nv, m.n_samples = 15, 14, 1; m.qpos = [0.5] * 15; m.qvel = [0.1] * 14
m.activation = [0.2] * 22; m.ground_reaction_n = [0, 0, 400.0, 1, 2, 380.0]; m.foot_contact = [1, 1]; msgs["BodyState"] = m
pubs = {k: node.create_publisher(type(v), f"/iface/{k}", qos) for k, v in msgs.items()}
t0 = time.monotonic()
while time.monotonic() - t0 < 20:
    for k, p in pubs.items():
        p.publish(msgs[k])
    rclpy.spin_once(node, timeout_sec=0.1)
'''


def test_every_message_type_crosses_between_two_processes():
    """A second process publishes one of each flexgait_msgs type; this process receives each over
    DDS (on loopback, this run's domain) and checks the fields it set."""
    import rclpy
    from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

    import flexgait_msgs.msg as M

    names = ["ControlParameters", "GaitCommand", "GaitCommandStatus", "ActiveGait", "AfferentSignals",
             "MuscleStimulation", "DescendingCommand", "GaitEvent", "GaitMetrics", "Heartbeat", "BodyState"]
    pub = spawn_python(PUBLISHER)
    got = {}
    rclpy.init()
    try:
        node = rclpy.create_node("iface_sub")
        qos = QoSProfile(reliability=ReliabilityPolicy.RELIABLE, history=HistoryPolicy.KEEP_LAST, depth=10,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL)
        for n in names:
            node.create_subscription(getattr(M, n), f"/iface/{n}", lambda m, n=n: got.setdefault(n, m), qos)
        t0 = time.monotonic()
        while len(got) < len(names) and time.monotonic() - t0 < 20:
            rclpy.spin_once(node, timeout_sec=0.05)
        node.destroy_node()
    finally:
        rclpy.shutdown()
        pub.kill()
        pub.wait()
    assert sorted(got) == sorted(names)
    assert got["ControlParameters"].swing_duration_s == 0.58
    g = got["GaitCommand"]
    assert (g.command_id, g.mode, g.apply_at_s, g.source) == (7, M.GaitCommand.MODE_PARAMETERS, 12.5, "test")
    assert g.parameters.stance_hip_reference_rad == 2.9355
    s = got["GaitCommandStatus"]
    assert (s.accepted, s.field) == (False, "cadence_steps_per_min") and math.isnan(s.applied_at_s)
    assert list(got["ActiveGait"].neighbour_rows) == [3, 61, 7]
    a = got["AfferentSignals"]
    assert a.n_samples == 2 and len(a.muscle_length_m) == 44 and a.muscle_length_m[10] == pytest.approx(1.0)
    assert list(a.foot_contact) == [1, 0, 0, 1] and math.isnan(a.center_of_pressure_m[3])
    assert a.header.stamp.sec == 3 and a.header.stamp.nanosec == 4000
    assert list(got["MuscleStimulation"].stimulation) == [0.05] * 22
    d = got["DescendingCommand"]
    assert list(d.leg_phase) == [0, 2] and list(d.stance_hip_reference_rad) == [2.9, 2.9]
    assert (got["GaitEvent"].event, got["GaitEvent"].leg) == (M.GaitEvent.TOE_OFF, M.GaitEvent.RIGHT)
    assert got["GaitMetrics"].cadence_steps_per_min == 101.0
    assert (got["Heartbeat"].node, got["Heartbeat"].state) == ("plant", M.Heartbeat.STATE_RUNNING)
    b = got["BodyState"]
    assert (b.nq, b.nv) == (15, 14) and list(b.ground_reaction_n)[2] == 400.0


def _imports(path: pathlib.Path) -> set[str]:
    tree = ast.parse(path.read_text())
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out |= {a.name.split(".")[0] for a in node.names}
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            out.add(node.module.split(".")[0])
    return out


# the node shells (``*_node.py``) and flexgait_common.ros, the ROS side they share, may import
# rclpy; nothing else in these packages
ROS_PART = {"flexgait_common": "ros"}


def _cores(pkg: str) -> tuple[pathlib.Path, list[pathlib.Path]]:
    src = ROOT / "src" / pkg / pkg
    ros = ROS_PART.get(pkg)
    return src, [f for f in src.rglob("*.py") if not f.name.endswith("_node.py")
                 and (ros is None or f.relative_to(src).parts[0] != ros)]


@pytest.mark.parametrize("pkg", ["flexgait_common", "flexgait_sim", "flexgait_spinal", "flexgait_supraspinal"])
def test_model_cores_never_import_rclpy(pkg):
    src, cores = _cores(pkg)
    assert len(cores) >= 5
    offenders = [str(f.relative_to(ROOT)) for f in cores if "rclpy" in _imports(f)]
    assert not offenders, f"core modules import rclpy: {offenders}"
    # and importing the core package itself does not pull rclpy in
    code = (f"import sys, importlib; import {pkg}; "
            + "".join(f"importlib.import_module('{pkg}.{f.stem}'); " for f in cores if f.stem != "__init__"
                      and f.parent == src)
            + "print('rclpy' in sys.modules)")
    out = subprocess.run(["python", "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr[-2000:]
    assert out.stdout.strip().splitlines()[-1] == "False"


def test_the_shared_package_keeps_its_ros_part_apart_and_needs_no_other_package():
    _, cores = _cores("flexgait_common")
    others = {"flexgait_sim", "flexgait_spinal", "flexgait_supraspinal", "flexgait_bringup"}
    offenders = []
    for f in cores:
        for node in ast.walk(ast.parse(f.read_text())):
            if isinstance(node, ast.ImportFrom):
                names = [("." * node.level) + (node.module or "")] + [("." * node.level) + a.name for a in node.names]
            elif isinstance(node, ast.Import):
                names = [a.name for a in node.names]
            else:
                continue
            if any(n in (".ros", "flexgait_common.ros") or n.startswith((".ros.", "flexgait_common.ros."))
                   or n.split(".")[0] in others for n in names):
                offenders.append(f"{f.relative_to(ROOT)}:{node.lineno}")
    assert not offenders, f"ROS-free modules of flexgait_common import its ROS part or another package: {offenders}"


def test_colcon_lists_the_six_packages_with_their_dependencies():
    out = subprocess.run(["colcon", "graph"], cwd=ROOT, capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    text = out.stdout
    for pkg in ("flexgait_msgs", "flexgait_common", "flexgait_sim", "flexgait_spinal", "flexgait_supraspinal",
                "flexgait_bringup"):
        assert pkg in text
    info = subprocess.run(["colcon", "info", "flexgait_bringup"], cwd=ROOT, capture_output=True, text=True, timeout=60)
    for dep in ("flexgait_msgs", "flexgait_common", "flexgait_sim", "flexgait_spinal", "flexgait_supraspinal"):
        assert dep in info.stdout
    # the layered dependencies: every package needs the shared one, which needs none of them;
    # spinal needs the body's muscle model, the planner both
    sup = subprocess.run(["colcon", "info", "flexgait_supraspinal"], cwd=ROOT, capture_output=True, text=True,
                         timeout=60).stdout
    assert "flexgait_spinal" in sup and "flexgait_sim" in sup and "flexgait_bringup" not in sup.split("dependencies")[1]
    common = subprocess.run(["colcon", "info", "flexgait_common"], cwd=ROOT, capture_output=True, text=True,
                            timeout=60).stdout.split("dependencies")[1]
    assert not any(p in common for p in ("flexgait_sim", "flexgait_spinal", "flexgait_supraspinal", "flexgait_bringup"))


def test_a_plain_colcon_install_carries_every_data_file(tmp_path):
    """A user with a full ROS 2 install builds without --symlink-install: every parameter file,
    library, network and model of the Python packages must then be copied into the install."""
    env = {k: v for k, v in os.environ.items() if k != "COLCON_DEFAULTS_FILE"}
    b = subprocess.run(["colcon", "--log-base", str(tmp_path / "log"), "build", "--base-paths", "src",
                        "--build-base", str(tmp_path / "build"), "--install-base", str(tmp_path / "install"),
                        "--packages-skip", "flexgait_msgs"], cwd=ROOT, capture_output=True, text=True, timeout=300,
                       env=env)
    assert b.returncode == 0, b.stdout + b.stderr
    data = [p for p in (ROOT / "src").glob("flexgait_*/flexgait_*/**/*")
            if p.is_file() and p.suffix in (".yaml", ".csv", ".npz", ".json") and "test" not in p.parts]
    assert len(data) >= 10
    for p in data:
        rel = p.relative_to(ROOT / "src" / p.relative_to(ROOT / "src").parts[0])
        installed = tmp_path / "install" / p.relative_to(ROOT / "src").parts[0] / "lib" / \
            f"python{sys.version_info.major}.{sys.version_info.minor}" / "site-packages" / rel
        assert installed.is_file() and not installed.is_symlink(), f"{rel} is not installed"
