"""A walk must not depend on which BLAS kernels the machine's CPU selects.

OpenBLAS (numpy's, and scipy's that numba's ``@`` and ``np.linalg`` call) picks its kernels by
CPU at start-up, and kernels for different instruction sets sum dot products in different orders.
Until 2026-12-17 the planner's propulsion solve and the gait measures' dot products went through
it, so the same seed and schedule gave another trajectory on another CPU (the shipped sets'
recorded evaluations reproduced on AVX-512 machines only; a last-bit change makes the
self-selected gait fall within 100 s on some kernels and not on others).

``OPENBLAS_CORETYPE`` forces a kernel family; every x86-64 CPU runs the Prescott (SSE3) kernels
and every AVX CPU the Sandybridge ones. The same walk with a gait switch, under the CPU's own
choice and the forced ones, must give the same bits: the final state, the command, and the
run summary (gait measures included).
"""
from __future__ import annotations

import json
import os
import platform
import subprocess
import sys

import pytest

_SCRIPT = r"""
import hashlib, json
import numpy as np
from flexgait_bringup.inprocess import InProcessRunner
from flexgait_supraspinal.gait_commands import ScheduledCommand
from flexgait_bringup.parameter_set import ParameterSet
ps = ParameterSet.load("self_selected")
to = ParameterSet.load("original_row_91")
r = InProcessRunner(ps)
res = r.run(4.0, [ScheduledCommand.explicit(2.0, to.control, "switch")])
h = hashlib.sha256()
for a in (r.plant.data.qpos, r.plant.data.qvel, r.plant.sample, r.planner.command):
    h.update(np.ascontiguousarray(a).tobytes())
s = res.summary()
s.pop("wall_s"); s.pop("realtime_factor")
print(json.dumps({"state": h.hexdigest(), "summary": s}, sort_keys=True))
"""


def _core_types() -> list[str]:
    flags = ""
    try:
        with open("/proc/cpuinfo") as f:
            flags = next((line for line in f if line.startswith("flags")), "")
    except OSError:
        pass
    kinds = ["Prescott"]
    if " avx " in f" {flags.split(':', 1)[-1].strip()} ":
        kinds.append("Sandybridge")
    return kinds


@pytest.mark.skipif(platform.machine() not in ("x86_64", "AMD64") or not sys.platform.startswith("linux"),
                    reason="OPENBLAS_CORETYPE names x86-64 kernel families")
def test_a_walk_gives_the_same_bits_whatever_blas_kernels_the_cpu_selects():
    outs = {}
    for kind in [None] + _core_types():
        env = dict(os.environ)
        env.pop("OPENBLAS_CORETYPE", None)
        if kind:
            env["OPENBLAS_CORETYPE"] = kind
        p = subprocess.run([sys.executable, "-c", _SCRIPT], env=env, capture_output=True, text=True, timeout=600)
        assert p.returncode == 0, p.stderr[-2000:]
        outs[kind or "cpu default"] = json.loads(p.stdout.strip().splitlines()[-1])
    ref = outs["cpu default"]
    assert not ref["summary"]["fell"]
    for kind, out in outs.items():
        assert out == ref, f"OPENBLAS_CORETYPE={kind} changed the walk"
