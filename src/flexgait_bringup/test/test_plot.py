"""flexgait plot: the standard figures of a run, the stride and step data behind them, bad input."""
from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

import visual_fixtures as vf
from flexgait_bringup import cli
from flexgait_bringup.visual import VisualWarning, plot_bag, plot_targets
from flexgait_bringup.visual.figures import FIGURES
from flexgait_bringup.visual.run import load_run
from flexgait_bringup.visual.strides import (Kinematics, debounce, heel_strikes, mean_sd, normalize, step_table,
                                             strides)


@pytest.fixture(scope="module")
def walk_bag(tmp_path_factory):
    return vf.record_walk(tmp_path_factory.mktemp("walk"), duration_s=2.0)


@pytest.fixture(scope="module")
def synthetic_bag(tmp_path_factory):
    return vf.record_synthetic(tmp_path_factory.mktemp("syn"), "syn", duration_s=4.0)


def _png_size(path):
    import imageio.v3 as iio

    img = iio.imread(path)
    return img.shape[1], img.shape[0]


def test_plot_writes_every_figure_from_a_short_run(walk_bag, tmp_path, capsys):
    out = tmp_path / "figs"
    assert cli.main(["plot", str(walk_bag), "--out", str(out)]) == 0
    printed = capsys.readouterr().out.split()
    assert [p.rsplit("/", 1)[1] for p in printed] == [f"{n}.png" for n in FIGURES]
    for name in FIGURES:
        w, h = _png_size(out / f"{name}.png")
        # every figure is at least 8 x 5.5 inches at 110 dpi
        assert w >= 880 and h >= 600, name


def test_default_figure_directory_and_target_png(synthetic_bag):
    paths = plot_bag(synthetic_bag)
    assert paths == [synthetic_bag / "figures" / f"{n}.png" for n in FIGURES]
    p = plot_targets(synthetic_bag)
    assert p == synthetic_bag / "syn_cadence_step_length.png" and _png_size(p)[0] >= 880


def test_bag_without_body_state_is_refused(tmp_path, capsys):
    bag = vf.record_synthetic(tmp_path, "nobody", duration_s=1.0, with_body=False)
    assert cli.main(["plot", str(bag), "--out", str(tmp_path / "f")]) == 2
    err = capsys.readouterr().err
    assert "no /body_state messages" in err and "/gait/metrics" in err
    assert not (tmp_path / "f").exists()
    assert cli.main(["plot", str(tmp_path / "missing")]) == 2
    assert "no such file or directory" in capsys.readouterr().err


def test_strides_of_the_synthetic_gait(synthetic_bag):
    run = load_run(synthetic_bag)
    hs = heel_strikes(run)
    # left strikes at 0.1 + i s, right half a stride later, while t < 4 s
    assert hs[0] == pytest.approx([0.1, 1.1, 2.1, 3.1]) and hs[1] == pytest.approx([0.6, 1.6, 2.6, 3.6])
    # the body state ends at 3.99 s: every consecutive pair is a complete stride
    assert np.ravel(strides(hs[0], 0.0, 3.99)) == pytest.approx([0.1, 1.1, 1.1, 2.1, 2.1, 3.1])
    kin = Kinematics(run.params)
    knee = np.degrees(kin.joint_angles(run.body.qpos)[:, kin.layout.joint("knee_l")])
    m, sd = mean_sd(normalize(run.body.t, knee, strides(hs[0], 0.0, 3.99)))
    # hinge q = 0.3 (1 - cos 2 pi phase) flexes the knee: internal angle 180 - deg(q). Linear
    # interpolation of 100 samples per stride errs by at most h^2/8 max|q''| = (0.01^2 / 8)
    # 0.3 (2 pi)^2 rad = 0.0085 deg; the strides start on samples, so they are identical (SD 0)
    ph = np.linspace(0, 1, 101)
    assert m == pytest.approx(180 - np.degrees(0.3 * (1 - np.cos(2 * np.pi * ph))), abs=0.02)
    assert np.abs(sd).max() < 1e-6


def test_steps_from_contacts_when_no_events_were_recorded(tmp_path):
    run = load_run(vf.record_synthetic(tmp_path, "noevents", duration_s=4.0, with_events=False))
    hs = heel_strikes(run)
    # contact onsets: a foot is in contact for the first 60 % of its stride
    assert hs[0] == pytest.approx([0.1, 1.1, 2.1, 3.1]) and hs[1] == pytest.approx([0.6, 1.6, 2.6, 3.6])
    steps = step_table(run)
    assert [s["leg"] for s in steps] == [0, 1] * 4
    # 0.5 s between strikes: 120 steps/min (the first step has no predecessor)
    assert math.isnan(steps[0]["cadence_steps_per_min"])
    assert [s["cadence_steps_per_min"] for s in steps[1:]] == pytest.approx([120.0] * 7)
    # at a left strike the left knee is straight: both heels at the same x, step length 0. At a
    # right strike (left phase 0.5) the left knee is flexed by q = 0.6 rad about the knee axis
    # (+y), which swings the left heel (0.04 behind, 0.46 + 0.08 below the knee, relative x -0.04)
    # to x = -0.04 cos q - 0.54 sin q: 0.54 sin q - 0.04 (1 - cos q) = 0.2979 m behind the right heel
    q = 0.6
    expected = 0.54 * math.sin(q) - 0.04 * (1 - math.cos(q))
    assert [s["step_length_m"] for s in steps[0::2]] == pytest.approx([0.0] * 4, abs=1e-9)
    assert [s["step_length_m"] for s in steps[1::2]] == pytest.approx([expected] * 4, abs=1e-6)


def test_debounce_drops_contact_chatter():
    # 0.31 is 10 ms after 0.3: chatter; 1.3 is a new stride
    assert list(debounce([0.3, 0.31, 1.3, 0.0])) == [0.0, 0.3, 1.3]


def test_plot_without_model_text_warns(tmp_path, capsys):
    bag = vf.record_synthetic(tmp_path, "nomodel", duration_s=1.0, with_model=False)
    assert cli.main(["plot", str(bag), "--out", str(tmp_path / "f"), "--quiet"]) == 0
    err = capsys.readouterr().err
    assert "warning" in err and "no model parameter text" in err
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        load_run(bag)
    assert any(issubclass(w.category, VisualWarning) for w in caught)
