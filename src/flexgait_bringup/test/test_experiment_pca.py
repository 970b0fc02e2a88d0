"""`flexgait experiment pca`: the explained variance of a library's control parameters."""
from __future__ import annotations

import numpy as np
import pytest

from experiment_cli import walk_then_refuse
from flexgait_bringup.experiments.pca import PcaInputError, control_matrix, explained_variance
from flexgait_supraspinal.library import load_library


def test_points_on_a_line_have_one_component():
    # every row a multiple of one direction: the first component explains everything
    d = np.array([1.0, -2.0, 0.5])
    X = np.outer(np.linspace(-1, 1, 9), d) + np.array([3.0, 1.0, 0.0])
    for n in ("raw", "range", "zscore"):
        r = explained_variance(X, n)
        assert r[0] == pytest.approx(1.0) and r[1:] == pytest.approx([0.0, 0.0], abs=1e-12)


def test_independent_columns_share_the_variance_as_their_scaling_says():
    # a 2 x 2 grid of (+-1, +-3): uncorrelated columns, variances 1 and 9 -> raw 0.1 / 0.9; both
    # range and zscore scale them equal -> 0.5 / 0.5
    X = np.array([[a, b] for a in (-1.0, 1.0) for b in (-3.0, 3.0)])
    assert explained_variance(X, "raw") == pytest.approx([0.9, 0.1])
    assert explained_variance(X, "range") == pytest.approx([0.5, 0.5])
    assert explained_variance(X, "zscore") == pytest.approx([0.5, 0.5])


def test_the_original_librarys_control_parameters_are_the_papers_eight():
    X, names = control_matrix(load_library())
    assert X.shape == (98, 8)
    assert "v_init" not in names and len(set(names)) == 8
    # the one swing-ankle target is stored twice; only one copy is kept
    assert sum(n.endswith("_ankle") for n in names) == 1


def test_refusals_name_what_is_wrong():
    with pytest.raises(PcaInputError, match="allowed raw, range, zscore or all"):
        explained_variance(np.eye(3), "pearson")
    with pytest.raises(PcaInputError, match="at least 2 library rows"):
        explained_variance(np.ones((1, 3)), "raw")
    with pytest.raises(PcaInputError, match="do not vary"):
        explained_variance(np.ones((4, 3)), "raw")


def test_the_command_writes_its_table_figure_and_summary(tmp_path):
    p, s = walk_then_refuse("pca", ["--library", "original"], tmp_path, ["--normalize", "nope"], "--normalize 'nope'",
                            timeout=120)
    assert "two components" in p.stdout and "paper: two below 65 %" in p.stdout
    for n in ("raw", "range", "zscore"):
        c = s["cumulative"][n]
        assert len(c) == 8 and c[-1] == pytest.approx(1.0) and all(a <= b + 1e-12 for a, b in zip(c, c[1:]))
    assert (tmp_path / "pca.png").stat().st_size > 1000 and (tmp_path / "pca.csv").read_text().count("\n") == 9
