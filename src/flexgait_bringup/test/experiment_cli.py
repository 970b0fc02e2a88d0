"""The experiment tests' run of `flexgait experiment NAME` as a user would: a child process."""
from __future__ import annotations

import json
import subprocess
import sys


def run_experiment(name: str, argv: list[str], timeout: float):
    """`flexgait experiment NAME ARGV` in a child process, its output captured as text."""
    return subprocess.run([sys.executable, "-m", "flexgait_bringup.cli", "experiment", name, *argv],
                          capture_output=True, text=True, timeout=timeout)


def walk_then_refuse(name: str, argv: list[str], out, bad: list[str], says: str, *, timeout: float = 300):
    """Run experiment ``name`` with ``argv`` into the folder ``out``: it must succeed. Then once
    more with the arguments ``bad`` added (the last of a repeated option counts): it must exit 2
    with ``says`` in its error and make no folder. Returns the first run's process and its
    summary.json."""
    p = run_experiment(name, [*argv, "--out", str(out)], timeout)
    assert p.returncode == 0, p.stderr
    summary = json.loads((out / "summary.json").read_text())
    refused = run_experiment(name, [*argv, *bad, "--out", str(out / "x")], 120)
    assert refused.returncode == 2 and says in refused.stderr and not (out / "x").exists(), refused.stderr
    return p, summary
