"""The node set started by hand, as a user of the real ROS 2 tools would (`ros2 run PKG EXE
--ros-args --params-file F` for each node, here through `flexgait run`, its stand-in), from the
parameter files `flexgait graph params` writes: the run ends by itself, every node exits 0 and
the bag is finalized with the whole run."""
from __future__ import annotations

import subprocess
import sys

from flexgait_bringup.recording import BagReader

NODES = [("recorder", "flexgait_bringup", "recorder"), ("supraspinal", "flexgait_supraspinal", "supraspinal"),
         ("spinal_cord", "flexgait_spinal", "spinal_cord"), ("plant", "flexgait_sim", "plant")]


def test_nodes_started_by_hand_run_and_stop_together(tmp_path):
    cli = [sys.executable, "-m", "flexgait_bringup.cli"]
    p = subprocess.run(cli + ["graph", "params", "--out", str(tmp_path), "--duration", "2", "--pace", "fast",
                              "--record", str(tmp_path / "bags")], capture_output=True, text=True, timeout=60)
    assert p.returncode == 0, p.stderr
    # the printed commands are the ros2 run lines, one per node
    assert sum(line.startswith("ros2 run flexgait_") for line in p.stdout.splitlines()) == 4
    procs = {}
    for name, pkg, exe in NODES:
        log = open(tmp_path / f"{name}.log", "wb")
        procs[name] = subprocess.Popen(cli + ["run", pkg, exe, "--ros-args", "--params-file",
                                              str(tmp_path / f"{name}.params.yaml")], stdout=log,
                                       stderr=subprocess.STDOUT)
    try:
        codes = {name: pr.wait(timeout=120) for name, pr in procs.items()}
    finally:
        for pr in procs.values():
            if pr.poll() is None:
                pr.kill()
    logs = {n: (tmp_path / f"{n}.log").read_text(errors="replace") for n in procs}
    assert codes == {n: 0 for n in procs}, {n: logs[n][-800:] for n in procs}
    assert "run over (plant done)" in logs["spinal_cord"] and "run over (plant done)" in logs["supraspinal"]
    bags = list((tmp_path / "bags").iterdir())
    assert len(bags) == 1
    r = BagReader(bags[0])
    assert r.complete and not r.truncated
    # the bag spans the whole run: /clock is stamped from 0 to the 2 s duration
    assert abs(r.duration_s - 2.0) < 0.02
