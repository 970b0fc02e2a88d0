"""The plant core: model generation, passive dynamics, energy, symmetry, standing, errors."""
import math

import mujoco
import numpy as np
import pytest

from flexgait_common.layout import Layout
from flexgait_sim import mjcf
from flexgait_sim.angles import AngleMap
from flexgait_sim.params import ModelFileError, load_model
from flexgait_sim.plant import Plant
from flexgait_sim.standing import load_pattern, reset_standing, standing_posture, standing_time


@pytest.fixture(scope="module")
def params():
    return load_model()


def test_model_generated_from_the_file(params):
    m = mjcf.build_model(params)
    seg = params.section("segments")
    # total mass: trunk + 2 (thigh + shank + foot) = 53.5 + 2 (8.5 + 3.5 + 1.25) = 80 kg
    expected_mass = seg["trunk"]["mass_kg"] + 2 * sum(seg[s]["mass_kg"] for s in ("thigh", "shank", "foot"))
    assert sum(m.body_mass) == pytest.approx(expected_mass)
    assert expected_mass == pytest.approx(80.0)
    # 6 free-trunk DoF + 2 legs x 4 joints = 14 DoF; 4 contact points per foot: with the simscape
    # contact (default) three force actuators each and no contact pair, with MuJoCo's contact each
    # sphere paired with the floor
    assert m.nv == 14
    assert mjcf.contact_model(params) == "simscape"
    assert (m.npair, m.nu) == (0, 8 * 3)
    mj = mjcf.build_model(load_model(overrides={"contact": {"model": "mujoco"}}))
    assert (mj.npair, mj.nu) == (8, 0)
    sag = mjcf.build_model(load_model(sagittal=True))
    # sagittal: trunk x, z, pitch + 2 legs x (hip flex, knee, ankle) = 9 DoF
    assert sag.nv == 9


def test_straight_leg_geometry(params):
    """With all hinges at zero the sole lies hip-to-sole = thigh + shank + ankle height = 1.00 m
    below the hip, and the hips sit 0.35 m below the trunk reference point."""
    p = Plant(params)
    d = p.data
    d.qpos[:] = 0.0
    d.qpos[2] = 2.0
    d.qpos[3] = 1.0
    mujoco.mj_forward(p.model, d)
    hip = p.body_point("hip_l")
    heel = p.body_point("heel_l")
    assert hip[2] == pytest.approx(2.0 - 0.35)
    assert hip[1] == pytest.approx(0.10)
    assert hip[2] - heel[2] == pytest.approx(0.46 + 0.46 + 0.08)
    assert p.body_point("ball_l")[0] - heel[0] == pytest.approx(0.20)


def test_angle_map_round_trip_and_neutral_posture(params):
    am = AngleMap(params)
    phi = np.array([2.9, 0.1, 3.0, 1.7, 3.3, -0.05, 2.5, 1.4])
    assert am.phi_from_q(am.q_from_phi(phi)) == pytest.approx(phi)
    # hinges at zero = upright straight stance: hip pi, abduction 0, knee pi, ankle pi/2
    assert am.phi_from_q(np.zeros(8)) == pytest.approx([math.pi, 0, math.pi, math.pi / 2] * 2)


def test_hinge_directions_match_internal_angles(params):
    """A positive internal hip angle change is extension: the foot moves backward (-x). A positive
    ankle change is plantarflexion: the ball moves down. Abduction moves each foot outward."""
    p = Plant(params)
    base = standing_posture(knee_deg=170)

    def points(**delta):
        post = dict(base)
        for k, v in delta.items():
            post[k] += v
        p.reset(joint_angles=post, trunk_velocity=[0, 0, 0], trunk_position=[0, 0, 2.0], trunk_rpy=[0, 0, 0])
        return p.body_points()

    ref = points()
    assert points(hip_flex_l=0.1)["ankle_l"][0] < ref["ankle_l"][0]
    assert points(ankle_l=0.1)["ball_l"][2] < ref["ball_l"][2]
    assert points(hip_abd_l=0.1)["ankle_l"][1] > ref["ankle_l"][1]   # left leg moves to +y
    assert points(hip_abd_r=0.1)["ankle_r"][1] < ref["ankle_r"][1]   # right leg moves to -y
    assert points(knee_l=-0.3)["ankle_l"][0] < ref["ankle_l"][0]     # knee flexion swings the shank back


def test_passive_drop_falls_and_soft_limits_hold(params):
    """With zero stimulation the body collapses (fall detected within 1 s). The soft limits keep
    every joint within the 20 deg abort margin beyond its range while it falls; without them the
    ankles go far past it (the feet fold under the body's weight)."""
    worst = {}
    for limits in (True, False):
        p = Plant(params, soft_limits=limits)
        reset_standing(p)
        w = 0.0
        t_fall = None
        for _ in range(1000):
            p.tick(np.zeros(22))
            w = max(w, float(np.max(np.maximum(p.phi - p.hi, p.lo - p.phi))))
            if p.fallen:
                t_fall = p.time
                break
        assert t_fall is not None and t_fall < 1.0
        worst[limits] = math.degrees(w)
    margin = params.section("soft_limits")["abort_beyond_deg"]
    assert worst[True] < margin
    assert worst[False] > worst[True]


def test_energy_conserved_without_muscles_damping_contacts():
    """Muscles, soft limits (the only damping) and contacts off: a free multibody under gravity
    conserves kinetic + potential energy. With RK4 (local error O(h^5)) the drift over 2 s
    stays below 1e-4 J while 15 kJ are exchanged between the two forms; with the first-order
    semi-implicit Euler and the plant's own implicitfast (the same without damping) it stays below
    0.1 % of the exchange. MuJoCo's contact (switched off) stands in for the simscape contact,
    whose actuators need implicitfast."""
    drifts = {}
    for integrator in ("RK4", "Euler", "implicitfast"):
        p = Plant(load_model(overrides={"world": {"mujoco": {"integrator": integrator}},
                                        "contact": {"model": "mujoco"}}), muscles=False, soft_limits=False)
        m, d = p.model, p.data
        m.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_CONTACT)
        m.opt.enableflags |= int(mujoco.mjtEnableBit.mjENBL_ENERGY)
        p.reset(push=False)
        d.qvel[3:6] = [0.3, -0.5, 0.2]
        d.qvel[6:] = [2.0, 0.5, -3.0, 1.0, -1.5, -0.4, 2.5, -2.0]
        mujoco.mj_forward(m, d)
        p._run_kernel(0)
        e0 = d.energy.sum()
        ke0 = d.energy[1]
        drift = 0.0
        for _ in range(int(round(2.0 / p.dt))):
            if integrator == "RK4":      # the plant splits its step (mj_step1/2), which RK4 does not support
                mujoco.mj_step(m, d)
            else:
                p.tick(np.zeros(22))
            drift = max(drift, abs(d.energy.sum() - e0))
        exchange = abs(d.energy[1] - ke0)
        drifts[integrator] = (drift, exchange)
    assert drifts["RK4"][1] > 1e4
    assert drifts["RK4"][0] < 1e-4
    assert drifts["Euler"][0] < 1e-3 * drifts["Euler"][1]
    assert drifts["implicitfast"][0] < 1e-3 * drifts["implicitfast"][1]


def test_symmetric_stimulation_keeps_left_and_right_symmetric(params):
    """A mirror-symmetric body in a mirror-symmetric state with the same stimulation on both legs
    stays symmetric: left and right internal angles equal, no lateral drift, no roll. Only
    floating-point round-off (different summation order of the legs) separates them."""
    p = Plant(params)
    stim11, posture = load_pattern()
    reset_standing(p, posture)
    stim = np.tile(stim11, 2)
    lay = p.layout
    for _ in range(1000):
        s = p.tick(stim)
    phi = s[p.afferent_layout.phi]
    assert phi[lay.leg_joints(0)] == pytest.approx(phi[lay.leg_joints(1)], abs=1e-6)
    assert s[p.afferent_layout.trunk_pos][1] == pytest.approx(0.0, abs=1e-6)
    F = s[p.afferent_layout.force]
    assert F[lay.leg_muscles(0)] == pytest.approx(F[lay.leg_muscles(1)], rel=1e-6, abs=1e-6)


def test_stands_five_seconds_with_the_shipped_constant_pattern(params):
    stim11, posture = load_pattern()
    t, _ = standing_time(Plant(params), stim11, 5.0, posture)
    assert t == pytest.approx(5.0)


def test_initial_push_reaches_the_target_speed():
    """For t <= 50 ms a force 7000 (v_init - v_x) N pushes the trunk. With about 80 kg behind it
    the speed error decays with tau ~ 80/7000 s = 11 ms, so after 50 ms (4.4 tau) about 1 % of the
    initial 0.3 m/s error is left; the body hangs free here, so nothing else acts along x."""
    p = Plant()
    p.reset(initial_speed=1.5, trunk_position=[0.0, 0.0, 3.0])
    lay = p.afferent_layout
    for _ in range(int(round(0.05 / p.dt))):
        s = p.tick(np.full(22, 0.01))
    assert s[lay.trunk_vel][0] == pytest.approx(1.5, abs=0.02)
    assert p.par[2] == 0.0  # the push is over


def test_fall_conditions():
    p = Plant()
    p.reset(trunk_position=[0.0, 0.0, 0.95], trunk_velocity=[0, 0, 0])
    assert p.fallen == "trunk reference below the minimum height"


def test_bad_model_file_and_bad_input(tmp_path):
    with pytest.raises(ModelFileError, match="not found"):
        load_model(tmp_path / "missing.yaml")
    bad = tmp_path / "bad.yaml"
    text = load_model().path.read_text().replace("f_max_n: 6000", "f_max_n: -6000")
    bad.write_text(text)
    with pytest.raises(ModelFileError, match=r"muscle VAS.*f_max_n.*positive"):
        load_model(bad)
    with pytest.raises(ModelFileError, match="unknown model"):
        load_model("no_such_model")
    with pytest.raises(ValueError, match="initial_speed.*not allowed"):
        Plant().reset(initial_speed=float("nan"))


def test_layout_is_declared_once(params):
    lay = Layout.from_params(params)
    assert lay.n_muscles == 22 and lay.n_joints == 8
    assert lay.muscle("SOL_r") == 11 + 9
    assert lay.layout_id == Layout.from_params(load_model(sagittal=True)).layout_id
    with pytest.raises(KeyError, match="unknown muscle"):
        lay.muscle("SOL_x")


def test_the_compiled_tick_equals_mj_step_through_the_bindings(params):
    """Plant.tick calls mj_step1, the contact kernel and mj_step2 from inside its kernel
    (flexgait_sim.mujoco_native); the same tick done by hand, the steps through the Python bindings
    and the kernels from Python, must give the same state bit for bit: same library, same inputs,
    same order. 300 ticks of varying stimulation cover the initial push, landing and foot contacts."""
    a, b = Plant(params), Plant(params)
    a.reset(initial_speed=1.2)
    b.reset(initial_speed=1.2)
    rng = np.random.default_rng(7)
    for _ in range(300):
        s = rng.uniform(0.01, 0.6, a.muscles.n)
        sa = a.tick(s).copy()
        b.stimulation[:] = s
        mujoco.mj_step1(b.model, b.data)
        b._contact_now()
        mujoco.mj_step2(b.model, b.data)
        b.tick_index += 1
        b.time = b.tick_index * b.dt
        b._run_kernel(1)
        assert np.array_equal(sa, b.sample)
    assert np.array_equal(a.data.qpos, b.data.qpos) and np.array_equal(a.l_ce, b.l_ce)
    assert a.time == b.time and np.abs(a.data.qvel).max() > 0.1   # it moved


def test_the_stage_timers_are_off_and_the_physics_does_not_depend_on_them(params):
    """A Plant turns MuJoCo's stage timers off (mujoco_native.no_stage_timers): after steps the
    timers count their calls but read no time. A plant stepped with the bindings' own clock back
    in place follows the same trajectory bit for bit (the timers only write mjData.timer), and a
    timer set from Python is left alone."""
    from flexgait_sim.mujoco_native import _library, no_stage_timers
    import ctypes

    a = Plant(params)
    a.reset(initial_speed=1.2)
    s = np.full(a.muscles.n, 0.2)
    for _ in range(50):
        a.tick(s)
    step = mujoco.mjtTimer.mjTIMER_STEP
    assert a.data.timer[step].number == 50 and a.data.timer[step].duration == 0.0
    # a clock of our own, read through Python: MuJoCo times with it again
    calls = []

    def clock():
        calls.append(1)
        return float(len(calls))

    var = ctypes.c_void_p.in_dll(_library(), "mjcb_time")
    ours = var.value
    mujoco.set_mjcb_time(clock)
    try:
        no_stage_timers()              # keeps the Python timer
        assert mujoco.get_mjcb_time() is clock
        b = Plant(params)
        b.reset(initial_speed=1.2)
        for _ in range(50):
            b.tick(s)
        assert len(calls) > 50 and b.data.timer[step].duration > 0.0
    finally:
        mujoco.set_mjcb_time(None)
        var.value = ours
    assert np.array_equal(a.data.qpos, b.data.qpos) and np.array_equal(a.l_ce, b.l_ce)


@pytest.mark.parametrize("own_memory", [False, True])
def test_a_tick_in_parts_equals_the_whole_tick(own_memory):
    # the two-thread loop runs a plant tick as tick_head, the muscles in two ranges (in any order,
    # possibly on two threads; the second thread's range in memory of its own with own_memory)
    # and tick_tail; the muscles are independent, so every array of the plant must end each tick
    # with the bits of plant_tick itself (but for the muscle integration's scratch rows, which the own
    # memory replaces for its range)
    from flexgait_sim.plant import muscles_part, muscles_part_own, plant_tick, tick_head, tick_tail

    a, b = Plant(), Plant()
    for p in (a, b):
        p.reset(initial_speed=1.2)
    rng = np.random.default_rng(3)
    n = a.layout.n_muscles
    nj = b._kargs[5].shape[0]
    phi_other = np.zeros(nj)
    own = np.full((8, max(n, nj)), np.nan)     # nan: a value read before it is written would show

    def second_range():
        if own_memory:
            muscles_part_own(b._pack.P, b.dt, 11, n, own)
        else:
            muscles_part(b._pack.P, b.dt, 11, n, phi_other)

    for k in range(1, 301):
        stim = rng.uniform(0.01, 0.6, n)
        t = k * a.dt
        plant_tick(a._pack.P, stim, t, a.dt)
        tick_head(b._pack.P, stim, t, b.dt)
        if k % 2:      # either half first
            muscles_part(b._pack.P, b.dt, 0, 11, b._kargs[21][11, :nj])
            second_range()
        else:
            second_range()
            muscles_part(b._pack.P, b.dt, 0, 11, b._kargs[21][11, :nj])
        tick_tail(b._pack.P, b.dt)
    scratch = [12, 14, 15, 16, 17] if own_memory else []     # W's l_MTU buffer and work rows
    for i, (x, y) in enumerate(zip(a._kargs, b._kargs)):
        if isinstance(x, np.ndarray):
            if i == 21:
                x, y = np.delete(x, scratch, axis=0), np.delete(y, scratch, axis=0)
            assert np.array_equal(x, y, equal_nan=True)
    assert np.array_equal(a.data.qpos, b.data.qpos) and np.array_equal(a.data.qvel, b.data.qvel)


def test_a_reset_does_not_depend_on_the_run_before_it(params):
    """The ticks rewrite arrays of the MuJoCo model too (the soft limits' joint damping, the
    simscape contact's actuator biases): a reset must clear them, or the initial sample (its
    joint accelerations) and everything after it would carry the previous run's last state."""
    p = Plant(params)
    rng = np.random.default_rng(3)
    S = rng.uniform(0.01, 0.3, (300, p.muscles.n))
    runs = []
    for _ in range(2):
        s0 = p.reset(initial_speed=1.2).copy()
        for k in range(len(S)):
            p.tick(S[k])
        runs.append((s0, p.sample.copy()))
    assert np.array_equal(runs[0][0], runs[1][0])
    assert np.array_equal(runs[0][1], runs[1][1])
