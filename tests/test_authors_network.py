"""The authors' force-sharing network, the planner's default (data/force_network_authors.npz,
converted from their public repository by tools/original_model/authors_network.py).

- Provenance: converting the authors' CSV files again gives the shipped file to the bit (where a
  copy of their repository is at hand: FLEXGAIT_AUTHORS_REPO or the project's mirror).
- Against the original's own block: fed the inputs the original's network block had in a walk, the
  kernel gives its outputs. The two forms are the same algebra (sigmoid(z) = (1 + tanh(z/2)) / 2);
  what differs is rounding in sums of 1000 terms of float64, about 1e-16 x 1000 x the 1e3-1e4 N
  magnitudes, so 1e-7 N is a generous bound (needs the original built, tools/original_model).
- Against the exact quadratic programme (eq. 6) it approximates: the authors trained it by least
  squares, and the original was tuned with its errors, so it is characterized, not corrected. On
  requests the QP meets exactly (hip, knee and ankle torques up to 60 N m in the knee and ankle
  ranges of walking), the torque it realizes is off by 7 % of the request in the median, 16 % at
  the 95th percentile (measured 2026-12-24); the test bounds the median at 10 % and the 95th
  percentile at 25 %.
"""
from __future__ import annotations

import os
import pathlib
import sys

import numpy as np
import pytest

from flexgait_supraspinal.force_sharing import DEFAULT_NETWORK, SHIPPED_NETWORKS, default_network_path

ROOT = pathlib.Path(__file__).resolve().parents[1]
NETWORK = default_network_path("authors")
AUTHORS_REPO = pathlib.Path(os.environ.get("FLEXGAIT_AUTHORS_REPO",
                                           "/work/.mirror/Rachidramadan1990+FlexibleGait/repo"))
sys.path.insert(0, str(ROOT / "tools" / "original_model"))

AUTHORS_TORQUE_SCALE_N_M = 960.0      # their inputs: torques / 960 N m, angles / 3.0543 rad
AUTHORS_ANGLE_SCALE_RAD = 3.0543


def _sharing():
    from flexgait_sim.params import load_model
    from flexgait_supraspinal.force_sharing import ForceSharing
    return ForceSharing(load_model("human_3d"), network=str(NETWORK))


@pytest.mark.skipif(not (ROOT / ".original_model" / "original_model.so").exists(),
                    reason="the original model is not built (tools/original_model/build.sh)")
def test_the_kernel_gives_the_originals_network_block_outputs():
    from flexgait_bringup.inprocess import InProcessRunner
    from flexgait_bringup.parameter_set import ParameterSet
    from original import OriginalModel, simscape_state

    fs = _sharing()
    om = OriginalModel()
    om.start(simscape_state(InProcessRunner(ParameterSet.reference()).plant))
    seen = 0.0
    for i in range(1, 20001):         # 0.2 s: the first stance loaded, forces up to 700 N
        assert om.step(1e-5) == 0
        if i % 2000 == 0:
            om.refresh()
            x = om.signal("cr0yh2nv4q")                  # the block's inputs: 3 torques, 2 angles
            theirs = om.signal("mebszomwmi")[2:]         # its 9 sagittal forces (after HAB, HAD)
            ours = fs.solve_network(x[:3] * AUTHORS_TORQUE_SCALE_N_M, x[3] * AUTHORS_ANGLE_SCALE_RAD,
                                    x[4] * AUTHORS_ANGLE_SCALE_RAD)
            np.testing.assert_allclose(ours, theirs, rtol=0, atol=1e-7)
            seen = max(seen, float(np.max(theirs)))
    assert seen > 300.0


def test_the_authors_network_approximates_the_exact_force_sharing():
    fs = _sharing()
    rng = np.random.default_rng(3)
    rel = []
    while len(rel) < 200:
        tau = rng.uniform(-60.0, 60.0, 3)
        knee, ankle = rng.uniform(2.6, 3.2), rng.uniform(1.3, 1.9)
        R = fs.sagittal_moment_arms(knee, ankle)
        exact = fs.solve_exact(tau, knee, ankle)
        if np.max(np.abs(R @ exact - tau)) > 1e-6:          # a request no force pattern meets
            continue
        net = fs.solve_network(tau, knee, ankle)
        rel.append(np.max(np.abs(R @ net - tau)) / np.max(np.abs(tau)))
    assert np.median(rel) < 0.10, np.percentile(rel, [50, 95])
    assert np.percentile(rel, 95) < 0.25, np.percentile(rel, [50, 95])


def test_the_default_network_is_the_authors():
    assert DEFAULT_NETWORK == SHIPPED_NETWORKS["authors"] == NETWORK.name
    assert _sharing().network.hidden == 1000


@pytest.mark.skipif(not AUTHORS_REPO.exists(), reason="no copy of the authors' repository (FLEXGAIT_AUTHORS_REPO)")
def test_the_shipped_file_is_the_conversion_of_the_authors_weights(tmp_path):
    import authors_network as an
    W, Z = (an.read_authors_file(AUTHORS_REPO, n) for n in an.FILES)
    out = an.convert(W, Z, tmp_path / "n.npz")
    with np.load(out) as a, np.load(NETWORK) as b:
        assert sorted(a.files) == sorted(b.files)
        for k in a.files:
            assert np.array_equal(a[k], b[k]), k
