"""launch_testing-style fixtures: start the node set as processes, wait for them, read what they
recorded, tear them down by PID and check exit codes and logs afterwards.

Every process inherits the session's environment (the root conftest.py sets
ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST and a ROS_DOMAIN_ID of this test run's own).
"""
from __future__ import annotations

import os
import pathlib
import subprocess
import sys
import time

import numpy as np
import pytest

from flexgait_bringup.graph import GraphLauncher
from flexgait_bringup.parameter_set import ParameterSet
from flexgait_bringup.recording import BagReader
from flexgait_common.delays import Pathways
from flexgait_common.layout import Layout
from flexgait_common.ros.ros_io import AfferentCodec, DescendingCodec, StimulationCodec
from flexgait_common.signals import AfferentLayout, DescendingLayout
from flexgait_sim.params import load_model

TICK_S = Pathways.load().tick_s     # the control tick of the shipped delay table


def walking_parameters() -> ParameterSet:
    from flexgait_bringup.verbs.walk import default_parameter_set

    return ParameterSet.load(default_parameter_set())


class GraphRun:
    """One run of the node set; ``check_clean()`` is the post-shutdown check."""

    def __init__(self, tmp: pathlib.Path, name: str, duration_s: float, *, record=True, overrides=None,
                 parameters: ParameterSet | None = None, pace="fast", spinal_form="original"):
        self.work = tmp / f"{name}-work"
        self.bag_dir = tmp / "bags"
        self.launcher = GraphLauncher(self.work, parameters or walking_parameters(), duration_s=duration_s,
                                      pace=pace, record=record, bag_dir=self.bag_dir, run_id=name,
                                      manifest={"test": name}, node_overrides=overrides or {},
                                      spinal_form=spinal_form)
        self.result = None

    def start(self, schedule=None):
        self.launcher.start(schedule)
        return self

    def wait(self, timeout_s=120.0):
        self.result = self.launcher.wait(timeout_s=timeout_s)
        return self.result

    @property
    def bag(self) -> pathlib.Path:
        return self.bag_dir / self.launcher.run_id

    def log(self, node: str) -> str:
        p = self.launcher.log_path(node)
        return p.read_text(errors="replace") if p.exists() else ""

    def check_clean(self):
        assert self.result is not None and self.result.ok, f"run failed: {self.result and self.result.message}"
        for node, code in self.result.exit_codes.items():
            assert code == 0, f"{node} exited with {code}:\n{self.log(node)[-2000:]}"
            assert "Traceback" not in self.log(node), f"{node} logged a traceback:\n{self.log(node)[-2000:]}"


@pytest.fixture
def graph(tmp_path):
    runs = []

    def make(name, duration_s, **kw):
        r = GraphRun(tmp_path, name, duration_s, **kw)
        runs.append(r)
        return r

    yield make
    for r in runs:   # teardown by PID, whatever the test did
        for p in r.launcher.procs.values():
            if p.poll() is None:
                p.kill()


class Streams:
    """Per-tick samples of the signal topics of a bag."""

    def __init__(self, bag):
        p = load_model()
        lay = Layout.from_params(p)
        self.al, self.dl = AfferentLayout(lay), DescendingLayout(lay)
        codecs = {"/afferent": AfferentCodec(self.al, TICK_S), "/efferent": StimulationCodec(lay, TICK_S),
                  "/descending": DescendingCodec(self.dl, TICK_S)}
        self.ticks = {t: {} for t in codecs}
        self.batches = {t: [] for t in codecs}       # samples per message, in order
        for topic, _, msg in BagReader(bag).messages(topics=list(codecs)):
            k0, x = codecs[topic].from_msg(msg)
            self.batches[topic].append(x.shape[0])
            for i in range(x.shape[0]):
                self.ticks[topic][k0 + i] = x[i]

    def array(self, topic: str) -> np.ndarray:
        d = self.ticks[topic]
        n = max(d) + 1 if d else 0
        assert sorted(d) == list(range(n)), f"{topic}: ticks missing in the bag"
        return np.array([d[k] for k in range(n)])


def first_difference(a: np.ndarray, b: np.ndarray) -> int | None:
    n = min(len(a), len(b))
    for k in range(n):
        if not np.array_equal(a[k], b[k], equal_nan=True):
            return k
    return None


def spawn_python(code: str, **kw) -> subprocess.Popen:
    """A separate Python process (same environment) running ``code``."""
    return subprocess.Popen([sys.executable, "-c", code], env=os.environ.copy(), stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True, **kw)


def wait_for(cond, timeout_s: float, what: str, step_s: float = 0.05):
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout_s:
        v = cond()
        if v:
            return v
        time.sleep(step_s)
    raise AssertionError(f"timed out after {timeout_s} s waiting for {what}")
