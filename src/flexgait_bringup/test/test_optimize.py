"""The optimizer machinery (issue 7): costs, CMA-ES loop, checkpoint/resume, backends.

Nothing here optimizes the walking model; the walking objective is touched only by a one-
generation CLI run of a few 1 s walks that checks the result file and its provenance.
"""
from __future__ import annotations

import math
import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest
import yaml

from flexgait_bringup.optimize.analytic import ShiftedEllipsoid
from flexgait_bringup.optimize.backends import LocalPoolBackend, SerialBackend
from flexgait_bringup.optimize.cmaes import CMAOptimizer
from flexgait_bringup.optimize.costs import (C0, C1, C2, C3, DELTA_CAD_STEPS_PER_MIN, DELTA_V_M_S, Measures,
                                             cost_self_selected, cost_target)

CAD_T, SL_T = 115.0, 0.75
V_T = CAD_T * SL_T / 60.0          # 1.4375 m/s


def walk(speed=V_T, cad=CAD_T, d=0.3, fell=False, x=12.0):
    return Measures(fell=fell, x_fall_m=x, speed_m_s=speed, cadence_steps_per_min=cad, d_steady=d)


# ---------------------------------------------------------------- eq. 14


def test_eq14_fall_costs_c0_minus_distance():
    assert cost_self_selected(walk(fell=True, x=7.5)) == pytest.approx(C0 - 7.5)


def test_eq14_walk_costs_half_c0_plus_steadiness():
    assert cost_self_selected(walk(d=0.42)) == pytest.approx(C0 / 2 + 0.42)


def test_eq14_any_walk_beats_any_fall():
    # the worst walk (undefined steadiness) against the best fall of a 20 s run (< 60 m)
    worst_walk = cost_self_selected(walk(d=math.inf))
    best_fall = cost_self_selected(walk(fell=True, x=59.0))
    assert worst_walk < best_fall


# ---------------------------------------------------------------- eq. 15


def test_eq15_fall_branch():
    # a fall costs c0 - x_fall whatever speed and cadence were reached
    assert cost_target(walk(fell=True, x=3.0, speed=V_T, cad=CAD_T), CAD_T, SL_T) == pytest.approx(C0 - 3.0)


def test_eq15_speed_branch():
    # 0.1 m/s too slow (cadence on target): c1 + |dv|
    assert cost_target(walk(speed=V_T - 0.1), CAD_T, SL_T) == pytest.approx(C1 + 0.1)
    # the speed branch wins over a cadence error too
    assert cost_target(walk(speed=V_T + 0.05, cad=CAD_T + 10), CAD_T, SL_T) == pytest.approx(C1 + 0.05)


def test_eq15_cadence_branch():
    # speed inside its 0.02 m/s margin, cadence 5 steps/min high: c2 + |dcad|
    assert cost_target(walk(speed=V_T + 0.01, cad=CAD_T + 5), CAD_T, SL_T) == pytest.approx(C2 + 5)


def test_eq15_steadiness_branch():
    # both inside their margins: c3 + d_steady
    assert cost_target(walk(speed=V_T - 0.015, cad=CAD_T + 1.5, d=0.2), CAD_T, SL_T) == pytest.approx(C3 + 0.2)


def test_eq15_margins_are_strict_inequalities():
    # |dv| > delta_v selects the speed branch, so exactly delta_v is inside the margin (the cadence
    # error then decides). Offsets chosen so they are exact in binary floating point around V_T.
    eps = 1e-9
    inside = cost_target(walk(speed=V_T + DELTA_V_M_S - eps, cad=CAD_T + DELTA_CAD_STEPS_PER_MIN - eps, d=0.1),
                         CAD_T, SL_T)
    assert inside == pytest.approx(C3 + 0.1)
    just_out_v = cost_target(walk(speed=V_T + DELTA_V_M_S + 1e-6), CAD_T, SL_T)
    assert just_out_v == pytest.approx(C1 + DELTA_V_M_S + 1e-6)
    just_out_c = cost_target(walk(cad=CAD_T - DELTA_CAD_STEPS_PER_MIN - 1e-6), CAD_T, SL_T)
    assert just_out_c == pytest.approx(C2 + DELTA_CAD_STEPS_PER_MIN + 1e-6)


def test_eq15_branches_are_ordered():
    # every branch must cost less than the one above it, however bad its error term:
    # fall > speed error > cadence error > steadiness
    fall = cost_target(walk(fell=True, x=59.0), CAD_T, SL_T)
    speed = cost_target(walk(speed=V_T + 1e6), CAD_T, SL_T)
    cad = cost_target(walk(cad=CAD_T + 1e6), CAD_T, SL_T)
    steady = cost_target(walk(d=math.inf), CAD_T, SL_T)
    nan_speed = cost_target(walk(speed=float("nan")), CAD_T, SL_T)
    assert fall > speed > cad > steady
    assert C1 < nan_speed < fall


# ---------------------------------------------------------------- CMA-ES machinery

CENTER = (0.3, 0.7, 0.55, 0.2, 0.45)


def test_cma_converges_on_an_analytic_function(tmp_path):
    f = ShiftedEllipsoid(CENTER)
    opt = CMAOptimizer(np.full(5, 0.5), 0.2, seed=4, checkpoint=tmp_path / "e.ckpt", log=lambda *_: None)
    st = opt.run(120, SerialBackend(f), progress=False, target_cost=1e-10)
    # the start costs 18.8 (axis 3 weighs 10^2.25 = 178 with offset 0.3; axis 4 weighs 1000 with 0.05);
    # converging means reaching 1e-10, i.e. every coordinate within ~1e-5 of the centre
    assert f(np.full(5, 0.5)) > 1.0
    assert st.best_cost <= 1e-10
    np.testing.assert_allclose(st.best_z, CENTER, atol=1e-4)
    assert st.history[-1].evaluations == st.evaluations == sum(opt.es.popsize for _ in st.history)


def test_cma_respects_the_unit_box(tmp_path):
    # the optimum lies outside [0, 1] on axis 0: the best point found must sit on the bound
    f = ShiftedEllipsoid((1.3, 0.5, 0.5))
    seen = []

    def g(z):
        seen.append(np.asarray(z).copy())
        return f(z)

    opt = CMAOptimizer(np.full(3, 0.5), 0.2, seed=2, log=lambda *_: None)
    st = opt.run(60, SerialBackend(g), progress=False)
    assert all((z >= 0.0).all() and (z <= 1.0).all() for z in seen)
    assert st.best_z[0] == pytest.approx(1.0, abs=1e-3)


def test_accept_check_decides_the_reported_best():
    # the check refuses every point with z0 < 0.5 while the optimum has z0 = 0.3: the reported best
    # must be the best *accepted* point, on the boundary z0 = 0.5 of the accepted region
    f = ShiftedEllipsoid(CENTER)
    opt = CMAOptimizer(np.full(5, 0.6), 0.2, seed=3, log=lambda *_: None)
    st = opt.run(80, SerialBackend(f), progress=False, accept=lambda z, r: z[0] >= 0.5, max_checks=20)
    assert st.rejected > 0
    assert st.best_z[0] >= 0.5
    assert st.best_z[0] == pytest.approx(0.5, abs=0.02)
    assert st.best_cost == pytest.approx(f(st.best_z))


class Recorder:
    """A serial backend that remembers every candidate it was asked to evaluate."""

    def __init__(self, f):
        self.f, self.asked = f, []
        self.workers = 1

    def map(self, zs):
        zs = [np.asarray(z).copy() for z in zs]
        self.asked.extend(zs)
        return [self.f(z) for z in zs]


def test_checkpoint_resume_gives_the_uninterrupted_sequence(tmp_path):
    f = ShiftedEllipsoid(CENTER)
    x0 = np.full(5, 0.5)
    full = Recorder(f)
    CMAOptimizer(x0, 0.2, seed=9, checkpoint=tmp_path / "a.ckpt", log=lambda *_: None).run(12, full, progress=False)

    first = Recorder(f)
    CMAOptimizer(x0, 0.2, seed=9, checkpoint=tmp_path / "b.ckpt", log=lambda *_: None).run(5, first, progress=False)
    # draw unrelated numbers from numpy's global generator between the two halves, as any other
    # code in a new process would: the checkpoint must restore the generator state itself
    np.random.seed(12345)
    np.random.rand(17)
    second = Recorder(f)
    opt = CMAOptimizer(x0, 0.2, seed=9, checkpoint=tmp_path / "b.ckpt", resume=True, log=lambda *_: None)
    assert len(opt.state.history) == 5
    st = opt.run(12, second, progress=False)

    resumed = first.asked + second.asked
    assert len(resumed) == len(full.asked)
    for a, b in zip(full.asked, resumed):
        np.testing.assert_array_equal(a, b)
    assert [g.best for g in st.history] == [g.best for g in _history(tmp_path / "a.ckpt")]


def _history(ckpt):
    import pickle

    with open(ckpt, "rb") as fh:
        return pickle.load(fh).history


def _run_with(backend, seed=5, gens=8):
    opt = CMAOptimizer(np.full(5, 0.5), 0.2, seed=seed, log=lambda *_: None)
    try:
        st = opt.run(gens, backend, progress=False)
    finally:
        backend.close()
    return [g.best for g in st.history], [g.median for g in st.history], st.best_z


def test_local_pool_gives_the_serial_results():
    f = ShiftedEllipsoid(CENTER)
    serial = _run_with(SerialBackend(f))
    pool = _run_with(LocalPoolBackend(f, workers=2))
    assert serial[0] == pool[0] and serial[1] == pool[1]
    np.testing.assert_array_equal(serial[2], pool[2])


def test_ray_backend_gives_the_local_pool_results(tmp_path):
    pytest.importorskip("ray")
    from flexgait_bringup.optimize.backends import RayBackend

    os.environ["RAY_USAGE_STATS_ENABLED"] = "0"
    f = ShiftedEllipsoid(CENTER)
    pool = _run_with(LocalPoolBackend(f, workers=2))
    # a private local Ray instance on loopback, started and shut down by the backend
    ray = _run_with(RayBackend(f, "local", workers=2))
    assert pool[0] == ray[0] and pool[1] == ray[1]
    np.testing.assert_array_equal(pool[2], ray[2])


# ---------------------------------------------------------------- the walking objective


def test_walk_evaluation_is_deterministic():
    from flexgait_bringup.optimize.evaluation import EvalConfig
    from flexgait_bringup.optimize.layout import StageLayout
    from flexgait_bringup.optimize.objective import WalkObjective
    from flexgait_bringup.parameter_set import ParameterSet
    from flexgait_bringup.verbs.walk import default_parameter_set

    start = ParameterSet.load(default_parameter_set())
    layout = StageLayout.build("target", start)
    obj = WalkObjective(EvalConfig(stage="target", duration_s=2.0, cadence_target=CAD_T, step_length_target=SL_T),
                        start, layout)
    z = layout.normalize(start.to_vector())
    # the starting point maps back onto the shipped set exactly (only free entries are touched)
    np.testing.assert_allclose(obj.full_vector(z), start.to_vector(), rtol=0, atol=1e-12)
    a, b = obj(z), obj(z)
    # bit-identical apart from the wall time (assert_equal treats NaN as equal to NaN)
    np.testing.assert_equal(a.to_dict() | {"wall_s": 0}, b.to_dict() | {"wall_s": 0})
    assert not a.fell and a.sim_s == pytest.approx(2.0)


def _switch_objective(duration_s, switch_at_s, frozen=("control.initial_speed_m_s",), with_rest=False,
                      start_set="self_selected"):
    from flexgait_bringup.optimize.evaluation import EvalConfig
    from flexgait_bringup.optimize.layout import StageLayout
    from flexgait_bringup.optimize.objective import WalkObjective
    from flexgait_bringup.parameter_set import ParameterSet

    start = ParameterSet.load(start_set)
    layout = StageLayout.build("target", start, frozen=frozen)
    cfg = EvalConfig(stage="target", duration_s=duration_s, cadence_target=CAD_T, step_length_target=SL_T,
                     switch_from=str(start_set) if switch_at_s else "", switch_at_s=tuple(switch_at_s),
                     switch_with_rest=with_rest)
    return WalkObjective(cfg, start, layout), layout.normalize(start.to_vector())


def _longer_swing(obj, z, fraction):
    """``z`` with the swing duration ``fraction`` longer than the gait in force (normalized units)."""
    i = obj.layout.free_names.index("control.swing_duration_s")
    z = z.copy()
    z[i] += fraction * obj.base.control.swing_duration_s / (obj.layout.upper[i] - obj.layout.lower[i])
    return z


def test_switch_in_evaluation_of_the_set_in_force_is_the_plain_walk(tmp_path):
    # switching the gait in force to itself changes nothing (the transition blends a + u (b - a)
    # with b = a, bit-exact): a switch at 1 s plus 2 s after it is the plain 3 s walk. The set in
    # force is the self-selected one as the optimizer's normalized vector decodes it (the round
    # trip lower + (x - lower) / (upper - lower) * (upper - lower) may move a value by an ulp)
    from flexgait_bringup.parameter_set import ParameterSet

    obj, z = _switch_objective(3.0, [])
    ps = ParameterSet.load("self_selected")
    decoded = ps.from_vector(obj.layout.denormalize(z, ps.to_vector()))
    path = decoded.save(tmp_path / "decoded.yaml")
    switched, z = _switch_objective(2.0, [1.0], start_set=path)
    plain, _ = _switch_objective(3.0, [], start_set=path)
    a, b = switched(z), plain(z)
    assert a.switch_at_s == 1.0 and a.sim_s == pytest.approx(3.0)
    np.testing.assert_equal(a.to_dict() | {"wall_s": 0, "switch_at_s": 0},
                            b.to_dict() | {"wall_s": 0, "switch_at_s": 0})


def test_switch_in_evaluation_costs_its_worst_switch():
    # a swing 15 % longer than the gait in force, switched in at 1 s or at 1.5 s: the two runs
    # differ, and the evaluation is the costlier of the two single-switch evaluations
    both, z = _switch_objective(1.5, [1.0, 1.5])
    z = _longer_swing(both, z, 0.15)
    r = both(z)
    singles = [_switch_objective(1.5, [t])[0](z) for t in (1.0, 1.5)]
    assert singles[0].to_dict()["x_fall_m"] != singles[1].to_dict()["x_fall_m"]
    worst = max(singles, key=lambda s: s.cost)
    assert r.cost == worst.cost and r.switch_at_s == worst.switch_at_s
    assert r.sim_s == pytest.approx(2.5 + 3.0)


def test_switch_in_evaluation_reports_the_largest_turn_of_all_its_runs():
    # the 100 s check refuses a set that turns after any switch, so the evaluation's max_turn_deg
    # is the largest over its runs, not only the worst-cost run's (11 s after each switch: the
    # turn needs a 10 s window; a 2 % longer swing walks on after both switches, a 5 % one falls)
    both, z = _switch_objective(11.0, [1.0, 2.0])
    z = _longer_swing(both, z, 0.02)
    r = both(z)
    singles = [_switch_objective(11.0, [t])[0](z) for t in (1.0, 2.0)]
    assert all(np.isfinite(s.max_turn_deg) for s in singles)
    assert singles[0].max_turn_deg != singles[1].max_turn_deg
    assert r.max_turn_deg == max(s.max_turn_deg for s in singles)


def test_switch_in_with_rest_adds_the_walk_from_rest_to_the_worst_of():
    # the same longer swing: with_rest scores the candidate's own 1.5 s walk from rest as one more
    # run, so the evaluation is the costliest of that plain evaluation and the switch-in one, and
    # its simulated time is the sum of both
    with_rest, z = _switch_objective(1.5, [1.0], with_rest=True)
    z = _longer_swing(with_rest, z, 0.15)
    r = with_rest(z)
    switch_only = _switch_objective(1.5, [1.0])[0](z)
    rest_only = _switch_objective(1.5, [])[0](z)
    worst = max((rest_only, switch_only), key=lambda s: s.cost)
    assert r.cost == worst.cost and r.x_fall_m == worst.x_fall_m
    assert r.switch_at_s == (0.0 if worst is rest_only else 1.0)
    assert r.sim_s == pytest.approx(1.5 + 2.5)


def test_a_frozen_parameter_leaves_the_search():
    from flexgait_bringup.optimize.layout import StageLayout
    from flexgait_bringup.parameter_set import ParameterSet

    start = ParameterSet.load("self_selected")
    assert "control.initial_speed_m_s" in StageLayout.build("target", start).free_names
    frozen = StageLayout.build("target", start, frozen=("control.initial_speed_m_s",))
    assert "control.initial_speed_m_s" not in frozen.free_names and len(frozen.free) == 8
    with pytest.raises(ValueError, match="control.no_such"):
        StageLayout.build("target", start, frozen=("control.no_such",))


def test_optimize_cli_writes_a_parameter_set_with_provenance(tmp_path):
    out = tmp_path / "t.yaml"
    cmd = [sys.executable, "-m", "flexgait_bringup.cli", "optimize", "--stage", "target", "--cadence", "115",
           "--step-length", "0.75", "--generations", "1", "--popsize", "3", "--duration", "1.0", "--check-duration", "2", "--workers", "1",
           "--seed", "7", "--start-control", "swing_duration_s=0.58", "--out", str(out)]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    assert "gen    1" in p.stdout + p.stderr
    data = yaml.safe_load(out.read_text())
    prov = data["provenance"]
    # the start was the default set with its swing duration changed, and the provenance says so
    assert prov["started_from"] == "default with swing_duration_s=0.58"
    for key in ("stage", "cost", "measures", "seed", "evaluations", "wall_s", "cores", "code_version"):
        assert key in prov, key
    assert prov["seed"] == 7 and prov["evaluations"] == 3 and prov["stage"] == "target"
    # a 1 s walk has no 10 s window: the cost is the speed branch or worse, never the steadiness one
    assert prov["cost"] > C2
    # the result passed the extra walk check, recorded with it (2 s, no fall)
    assert prov["check"]["sim_s"] == pytest.approx(2.0) and prov["check"]["fell"] is False
    assert out.with_suffix(".convergence.png").stat().st_size > 1000
    assert out.with_suffix(".ckpt").exists()


@pytest.mark.parametrize("args, needle", [
    (["--stage", "target", "--cadence", "-5", "--step-length", "0.7"], "--cadence"),
    (["--stage", "target", "--cadence", "100", "--step-length", "nan"], "--step-length"),
    (["--stage", "self-selected", "--from", "/nonexistent/set.yaml"], "/nonexistent/set.yaml"),
    (["--stage", "target", "--cadence", "100", "--step-length", "0.7", "--switch-from", "self_selected",
      "--switch-at", "9,nan"], "--switch-at"),
    (["--stage", "target", "--cadence", "100", "--step-length", "0.7", "--switch-from", "/nonexistent/from.yaml"],
     "/nonexistent/from.yaml"),
    (["--stage", "self-selected", "--switch-from", "self_selected"], "--switch-from needs stage target"),
    (["--stage", "target", "--cadence", "100", "--step-length", "0.7", "--switch-with-rest"],
     "--switch-with-rest needs --switch-from"),
    (["--stage", "target", "--cadence", "100", "--step-length", "0.7", "--check-all-switches"],
     "--check-all-switches needs --switch-from"),
    (["--stage", "self-selected", "--check-ensemble", "3"], "--check-ensemble"),
    (["--stage", "target", "--cadence", "100", "--step-length", "0.7", "--start-control", "swing_duration_s=fast"],
     "--start-control"),
    (["--stage", "target", "--cadence", "100", "--step-length", "0.7", "--start-control", "no_such_parameter=1"],
     "no_such_parameter"),
    (["--stage", "target", "--cadence", "100", "--step-length", "0.7", "--start-control", "swing_duration_s=nan"],
     "swing_duration_s"),
    (["--stage", "target", "--cadence", "100", "--step-length", "0.7", "--switch-from", "self_selected",
      "--check-ensemble", "2"], "--check-ensemble"),
    (["--stage", "self-selected", "--check-periods", "5"], "--check-periods"),
    (["--stage", "self-selected", "--check-periods", "4", "--check-duration", "0"], "--check-periods"),
    (["--stage", "target", "--cadence", "100", "--step-length", "0.7", "--switch-from", "self_selected",
      "--check-periods", "2"], "--check-periods"),
])
def test_optimize_cli_rejects_bad_input(tmp_path, args, needle):
    cmd = [sys.executable, "-m", "flexgait_bringup.cli", "optimize", *args, "--out", str(tmp_path / "x.yaml")]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    assert p.returncode == 2
    assert needle in p.stderr


def test_the_check_ensemble_spreads_the_initial_speed_evenly_around_the_nominal_walk():
    from flexgait_bringup.verbs.optimize import ensemble_factors

    f = ensemble_factors(6)
    # six factors over +-0.5 %, 0.2 % apart, symmetric about 1, none of them 1 (the nominal check)
    assert f[0] == pytest.approx(0.995) and f[-1] == pytest.approx(1.005)
    assert np.diff(f) == pytest.approx([0.002] * 5)
    assert all(abs(x - 1.0) > 1e-6 for x in f)
    assert ensemble_factors(0) == []
    with pytest.raises(ValueError, match="odd"):
        ensemble_factors(3)


def _ensemble(n_walk, n_fall, cadence, heading_speed):
    # members whose measures are (cadence, step, x speed, heading speed, direction); the fallen
    # ones carry nan, as a fallen walk's window does, and must not count in the means
    walk = [(False, [cadence + d, 0.65, heading_speed, heading_speed + d / 100, 5.0]) for d in (-0.1, 0.1)] * (n_walk // 2)
    return walk + [(True, [math.nan] * 5)] * n_fall


def test_the_rate_check_uses_the_paper_margins_on_the_ensemble_means():
    from flexgait_bringup.optimize.rate_check import judge

    # the +-0.1 steps/min member offsets cancel in the mean: the differences are exactly the
    # differences of the centres; inside the margins (1.9 steps/min, 0.019 m/s) passes
    ok = judge({0.001: _ensemble(10, 0, 111.9, 1.219), 0.002: _ensemble(10, 0, 110.0, 1.2),
                0.004: _ensemble(10, 0, 108.1, 1.181)}, 0.002)
    assert ok.ok and ok.reason == ""
    assert ok.d_cadence[0.001] == pytest.approx(1.9) and ok.d_heading_speed_m_s[0.004] == pytest.approx(-0.019)
    # outside either margin fails and says which period and which measure
    bad = judge({0.001: _ensemble(10, 0, 110.0, 1.221), 0.002: _ensemble(10, 0, 110.0, 1.2),
                 0.004: _ensemble(10, 0, 107.9, 1.2)}, 0.002)
    assert not bad.ok and "1 ms: heading speed +0.0210" in bad.reason and "4 ms: cadence -2.10" in bad.reason
    # one fall more than the default period has fails; as many does not
    falls = judge({0.001: _ensemble(10, 1, 110.0, 1.2), 0.002: _ensemble(10, 1, 110.0, 1.2),
                   0.004: _ensemble(10, 2, 110.0, 1.2)}, 0.002)
    assert not falls.ok and falls.reason == "4 ms: 2 of 12 walks fall (the default 1)"
    assert falls.falls[0.001] == [1, 11]
    # an ensemble in which fewer than two walk has no means: it fails, it does not pass by nan
    assert not judge({0.002: _ensemble(10, 0, 110.0, 1.2), 0.004: _ensemble(0, 0, 110.0, 1.2) + [(False, [110.0] * 5)]},
                     0.002).ok


def test_the_selection_form_of_the_rate_check_adds_the_standard_error():
    from flexgait_bringup.optimize.rate_check import judge

    # members at heading speed c +- 0.001 (ten of them): each mean's standard error is
    # 0.001 sqrt(10/9) / sqrt(10) = 0.001/3, the difference's sqrt(2) times that, 0.000471;
    # a 0.0198 m/s difference passes on its mean and fails once one standard error is added
    ens = {0.002: _ensemble(10, 0, 110.0, 1.2), 0.004: _ensemble(10, 0, 110.0, 1.2198)}
    se = math.sqrt(2) * 0.001 / 3
    assert judge(ens, 0.002).ok
    bad = judge(ens, 0.002, se_factor=1.0)
    assert not bad.ok and f"(+- {se:.4f})" in bad.reason
    assert judge({0.002: ens[0.002], 0.004: _ensemble(10, 0, 110.0, 1.2 + 0.0199 - se)}, 0.002, se_factor=1.0).ok


def test_a_period_walk_at_the_default_period_is_the_plain_walk_and_leaves_the_set_alone():
    from flexgait_bringup.inprocess import InProcessRunner
    from flexgait_bringup.optimize.rate_check import period_walk
    from flexgait_bringup.parameter_set import ParameterSet

    ps = ParameterSet.load("self_selected")
    v0, period = ps.control.initial_speed_m_s, ps.planner.constants["planner_period_s"]
    fell, m, _ = period_walk(ps, period, 1.0, 2.0)
    res = InProcessRunner(ParameterSet.load("self_selected")).run(2.0)
    w = res.measures.window_stats(1.0, 2.0)
    assert fell == res.fell
    assert m[:4] == [w["cadence_steps_per_min"], w["step_length_m"], w["speed_m_s"], w["heading_speed_m_s"]]
    assert m[4] == abs(w["travel_direction_deg"])
    period_walk(ps, 2 * period, 1.01, 1.0)
    assert ps.control.initial_speed_m_s == v0 and ps.planner.constants["planner_period_s"] == period


def test_the_period_check_of_the_optimizer_records_its_verdict():
    from flexgait_bringup.parameter_set import ParameterSet
    from flexgait_bringup.verbs.optimize import _check_periods

    class Objective:                      # the one method _check_periods asks of a WalkObjective
        def parameter_set(self, z):
            return ParameterSet.load("self_selected")

    z = np.zeros(3)
    verdicts = {}
    ok, r = _check_periods(Objective(), z, 2, "nominal", verdicts)
    v = verdicts[z.tobytes()]
    # three walks (x 1 and two factors) at the periods the check takes for the set's period: at
    # the shipped one-tick period (no half of it exists) one, two and four ticks
    from flexgait_bringup.optimize.rate_check import check_periods_of
    from flexgait_common.delays import Pathways

    tick = Pathways.load().tick_s
    periods = check_periods_of(ParameterSet.load("self_selected"))
    assert ParameterSet.load("self_selected").planner.constants["planner_period_s"] == tick
    assert periods == [tick, 2 * tick, 4 * tick]
    names = {f"{p:g}" for p in periods}
    assert r == "nominal" and v["members_per_period"] == 3 and v["se_factor"] == 1.0
    assert set(v["falls"]) == names and all(m == 3 for _, m in v["falls"].values())
    assert ok == v["ok"] and ok == (v["reason"] == "")
    assert set(v["d_heading_speed_m_s"]) == names - {f"{tick:g}"}
    # the optimizer runs the check's walks on its pool: every walk is deterministic, so the same verdict
    pool = LocalPoolBackend(ShiftedEllipsoid(CENTER), 2)     # any picklable objective: run() does not use it
    try:
        on_pool = {}
        _check_periods(Objective(), z, 2, "nominal", on_pool, pool.run)
    finally:
        pool.close()
    assert on_pool == verdicts


def test_the_rate_check_refuses_a_period_the_control_tick_cannot_run():
    from flexgait_bringup.optimize.rate_check import rate_check
    from flexgait_bringup.parameter_set import ParameterSet

    # half a control tick: the planner would round it back to a tick. A set with a two-tick period
    # is checked at one, two and four ticks; asked for half a tick explicitly, the check refuses
    from flexgait_bringup.optimize.rate_check import check_periods_of
    from flexgait_common.delays import Pathways

    tick = Pathways.load().tick_s
    ps = ParameterSet.load("self_selected")
    ps.planner = ps.planner.with_constants(planner_period_s=2 * tick)
    assert check_periods_of(ps) == [tick, 2 * tick, 4 * tick]
    with pytest.raises(ValueError, match=f"{tick / 2 * 1e3:g} ms is not allowed"):
        check_periods_of(ps, [tick / 2, tick])
    with pytest.raises(ValueError, match=f"{tick / 2 * 1e3:g} ms is not allowed"):
        rate_check(ps, [], periods_s=[tick / 2, tick])
