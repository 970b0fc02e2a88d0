"""Conduction delays through the cord: an input step generated at t0 reaches the stimulation at
exactly t0 + delay, for every pathway, batched and unbatched.

Expected delays, derived from the original model (MODEL_REFERENCE 4.1, 4.2, 4.5): the stance force
feedback takes one-way transport delays of 2.5 ms (hip muscles), 5 ms (knee), 10 ms (ankle); the
BFSH length of knee overextension 5 ms; the trunk roll of the lateral reflex 15 + 2.5 ms. The
stretch reflex's fibre lengths and velocities and the FMCH hip angle and leg load have low-pass
filters but no transport delay in the original: here they take two ticks, the shortest loop with
which the node graph's plant steps two ticks a batch. The original has no efferent delay and
neither has the pathway table, so a force pathway's afferent delay is its whole loop,
ceil(loop / tick) - efferent ticks (0); the descending delay is one tick: the original has none,
one tick is the least a link into the cord can take.
"""
import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from flexgait_common.delays import DelayError
from flexgait_spinal.cord import R_CL, R_FMCH, R_LAT, R_PKO, R_STR

LOOP_S = {"hip": 0.0025, "knee": 0.005, "ankle": 0.010}     # force feedback, sensor to muscle
# from the signal's generation to the cord's output: a trunk-roll step reaches the lateral reflex
# first through its rate (a filtered derivative of the undelayed roll, then 2.5 ms), the roll
# itself after 15 + 2.5 ms (test_spinal_stance_modules)
# (the paper form's rate comes from the angular velocity, so a roll step arrives with the roll)
CORD_S = {"trunk": 0.0025, "trunk_paper": 0.015 + 0.0025, "bfsh": 0.005}
# the joint whose reflexes a muscle belongs to (section 4.2: hip muscles short, knee mid, ankle long;
# GAS is fed back with the long delay, HAM and RF with the short one)
GROUP = {"HAB": "hip", "HAD": "hip", "HFL": "hip", "GLU": "hip", "HAM": "hip", "RF": "hip",
         "VAS": "knee", "BFSH": "knee", "GAS": "ankle", "SOL": "ankle", "TA": "ankle"}
T0 = 60                    # past the longest start-up (the trunk roll: 35 ticks of zeros)
FORMS = ["original", "paper"]
FEEDS = [0, 1, 7]          # 0: push right before each step; B: batches of B samples


def expected_ticks(cord, group):
    """Ticks from an afferent signal's generation to the cord's output, by pathway."""
    tick = cord.tick_s
    if group in LOOP_S:
        return math.ceil(LOOP_S[group] / tick - 1e-9) - cord.pathways.efferent_ticks
    if group in CORD_S:
        return math.ceil(CORD_S[group] / tick - 1e-9)
    return 2                   # "spindle", "joint": no transport delay in the original; the graph's batch


def first_change(series):
    """Index of the first entry that differs from entry 0 (None if none)."""
    idx = np.flatnonzero(series != series[0])
    return int(idx[0]) if idx.size else None


def test_expected_delays_are_the_briefs(make_cord):
    cord = make_cord()
    # the pathway table, in ticks of the table's own tick, against the original's delays
    al = cord.afferent_layout
    d = cord.afferent_delay_ticks
    for g, muscle in (("hip", "GLU_r"), ("knee", "VAS_r"), ("ankle", "SOL_r")):
        assert d[al.force.start + cord.layout.muscle(muscle)] == expected_ticks(cord, g)
    assert (d[al.l_ce] == 2).all() and (d[al.v_ce] == 2).all() and (d[al.phi] == 2).all()
    assert cord.descending_delay_ticks == 1 and cord.pathways.efferent_ticks == 0


def _pathway_cases(r, cord):
    """(name, expected delay, baseline afferent, afferent after the step, command before, command
    after, (row, muscle) observed)."""
    al, dl = cord.afferent_layout, cord.descending_layout
    base = r.afferent()
    cmd = r.command((1, 0))                       # right stance throughout
    cases = []

    def aff_case(name, group, edit, row, muscle, base_a=None):
        a0 = base.copy() if base_a is None else base_a
        a1 = a0.copy()
        edit(a1)
        cases.append((name, expected_ticks(cord, group), a0, a1, cmd, cmd, (row, r.m(muscle))))

    aff_case("GLU force (hip)", "hip", lambda a: a.__setitem__(r.force("GLU_r"), 100.0), R_CL, "GLU_r")
    aff_case("VAS force (knee)", "knee", lambda a: a.__setitem__(r.force("VAS_r"), 100.0), R_CL, "VAS_r")
    aff_case("SOL force (ankle)", "ankle", lambda a: a.__setitem__(r.force("SOL_r"), 100.0), R_CL, "SOL_r")
    aff_case("trunk roll (trunk)", "trunk" if cord.form == "original" else "trunk_paper",
             lambda a: a.__setitem__(al.trunk_quat, Rotation.from_euler("x", -0.02).as_quat()[[3, 0, 1, 2]]),
             R_LAT, "HAB_r")
    # joint signals, read through the modules that use them (with some leg load so FMCH is live; the
    # original's leg load is the muscle model's own VAS and SOL force, from l_ce and the joint angles)
    loaded = base.copy()
    r.set_tendon_force(loaded, "VAS_r", 1000.0)
    r.set_tendon_force(loaded, "SOL_r", 1000.0)
    aff_case("hip angle (joint)", "joint", lambda a: a.__setitem__(r.phi("hip_flex_r"), math.pi - 0.05), R_FMCH,
             "HAM_r", loaded)
    aff_case("ankle angle (joint)", "joint", lambda a: a.__setitem__(r.phi("ankle_r"), 1.6), R_FMCH, "HAM_r",
             _with(loaded, r.phi("hip_flex_r"), math.pi - 0.05))
    if cord.form == "paper":
        aff_case("knee angle (joint)", "joint", lambda a: a.__setitem__(r.phi("knee_r"), 3.0), R_PKO, "BFSH_r")
    else:
        aff_case("BFSH length (bfsh)", "bfsh", lambda a: a.__setitem__(r.lce("BFSH_r"), 3.5 * r.lopt("BFSH")),
                 R_PKO, "BFSH_r")
    # descending: the threshold of one muscle, and the FMCH reference
    c1 = cmd.copy()
    c1[dl.threshold.start + r.m("TA_l")] -= 0.15      # drive 5 * (0.15 - 0.1) = 0.25 > 0
    cases.append(("threshold (descending)", cord.descending_delay_ticks, base, base, cmd, c1, (R_STR, r.m("TA_l"))))
    c2 = cmd.copy()
    c2[dl.hip_ref.start + 1] = math.pi + 0.05
    # a reference above the (straight) hip angle: the hip is now more flexed than wanted -> HAM
    cases.append(("hip reference (descending)", cord.descending_delay_ticks, loaded, loaded, cmd, c2,
                  (R_FMCH, r.m("HAM_r"))))
    return cases


def _with(a, idx, value):
    b = a.copy()
    b[idx] = value
    return b


@pytest.mark.parametrize("form", FORMS)
@pytest.mark.parametrize("batch", FEEDS)
def test_every_pathway_delays_a_step_by_exactly_its_delay(make_cord, rig, form, batch):
    cord = make_cord(form)
    r = rig(cord)
    for name, delay, a0, a1, c0, c1, (row, i) in _pathway_cases(r, cord):
        outs, _, _ = r.run(T0 + 40, lambda t: a1 if t >= T0 else a0, lambda t: c1 if t >= T0 else c0, batch=batch)
        s = outs[:, row, i]
        assert first_change(s) == T0 + delay, f"{name}: expected the step at tick {T0 + delay}"
        assert s[T0 + delay] != s[T0 + delay - 1]


@pytest.mark.parametrize("form", FORMS)
def test_each_muscle_gets_its_joint_groups_delay(make_cord, rig, form):
    # a spindle-length step of one muscle, l_ce + 0.05 m against lambda = l_ce - 0.01 m (drive
    # 5 * 0.01 = 0.05 -> 5 * 0.06 = 0.3, never clipped, so the original's low-pass changes it in its
    # first tick too) shows up in that muscle's stretch reflex, and only there, after the spindle's
    # one tick; the muscle's force channel takes its group's delay
    cord = make_cord(form)
    r = rig(cord)
    cmd = r.command((1, 1))
    cmd[cord.descending_layout.threshold] -= 0.11
    for i, name in enumerate(cord.layout.muscles):
        a0 = r.afferent()
        a1 = a0.copy()
        a1[cord.afferent_layout.l_ce.start + i] += 0.05
        outs, _, _ = r.run(T0 + 15, lambda t: a1 if t >= T0 else a0, lambda t: cmd)
        delay = expected_ticks(cord, GROUP[name.rsplit("_", 1)[0]])
        assert first_change(outs[:, R_STR, i]) == T0 + expected_ticks(cord, "spindle"), name
        assert outs[0, R_STR, i] == pytest.approx(0.05, rel=1e-12)
        others = np.delete(outs[:, R_STR, :], i, axis=1)
        assert (others == others[0]).all(), f"{name}: the step leaked into other muscles"
        assert cord.afferent_delay_ticks[cord.afferent_layout.force.start + i] == delay


@pytest.mark.parametrize("form", FORMS)
def test_batched_and_unbatched_feeding_agree_exactly(make_cord, rig, form):
    # smooth, non-trivial inputs with phase switches; every feeding pattern gives the same run
    cord = make_cord(form)
    r = rig(cord)
    al, dl = cord.afferent_layout, cord.descending_layout
    rng = np.random.default_rng(11)
    amp = rng.uniform(0.5, 1.5, al.size)
    base = r.afferent()

    def aff(t):
        a = base.copy()
        s = np.sin(0.05 * max(t, -1) * amp)
        a[al.l_ce] += 0.02 * s[al.l_ce]
        a[al.v_ce] = 0.3 * s[al.v_ce]
        a[al.force] = 500.0 * (1.0 + s[al.force])
        a[al.phi] += 0.1 * s[al.phi]
        a[al.trunk_quat] = Rotation.from_euler("xy", [0.03 * s[0], 0.1]).as_quat()[[3, 0, 1, 2]]
        a[al.trunk_angvel] = 0.2 * s[al.trunk_angvel]
        return a

    def cmd(t):
        phase = (0, 1) if (max(t, 0) // 40) % 2 == 0 else (2, 0)
        d = r.command(phase)
        d[dl.threshold] = base[al.l_ce] - 0.01 + 0.005 * np.cos(0.07 * t)
        d[dl.threshold_rate] = -0.035 * np.sin(0.07 * t)
        d[dl.hip_ref] = 2.9
        return d
    runs = [r.run(150, aff, cmd, batch=b) for b in (0, 1, 5, 64)]
    for other in runs[1:]:
        for x, y in zip(runs[0], other):
            assert np.array_equal(x, y)
    assert np.ptp(runs[0][2]) > 0.1     # the run does something


def test_ready_until(make_cord, rig):
    cord = make_cord()
    r = rig(cord)
    cord.reset(r.afferent(), r.command())
    # a tick t can be computed once every input of tick t - delay is there; with nothing pushed
    # the initial samples serve ticks up to (shortest delay - 1) of each line
    a_min, D = int(cord.afferent_delay_ticks.min()), cord.descending_delay_ticks
    assert a_min == 2                        # the spindle and joint signals
    assert cord.ready_until() == min(a_min - 1, D - 1)
    cord.push_afferent(0, np.array([r.afferent()] * 10))
    assert cord.ready_until() == min(9 + a_min, D - 1)       # now the descending line limits it
    cord.push_descending(0, np.array([r.command()] * 10))
    last = min(9 + a_min, 9 + D)
    assert cord.ready_until() == last
    for t in range(last + 1):
        cord.step(t)
    with pytest.raises(DelayError, match="not available"):
        cord.step(last + 1)


def test_feeding_errors(make_cord, rig):
    cord = make_cord()
    r = rig(cord)
    with pytest.raises(RuntimeError, match="call reset"):
        cord.push_afferent(0, r.afferent())
    with pytest.raises(ValueError, match="initial_afferent: expected an afferent sample of"):
        cord.reset(r.afferent()[:-1], r.command())
    with pytest.raises(ValueError, match="initial_descending: leg phase must be 0"):
        cord.reset(r.afferent(), r.command((0, 3)))
    cord.reset(r.afferent(), r.command())
    with pytest.raises(ValueError, match="push_afferent: expected .* values per sample, got 5"):
        cord.push_afferent(0, np.zeros(5))
    with pytest.raises(ValueError, match="push_descending: expected a sample"):
        cord.push_descending(0, np.zeros((2, 3, 4)))
    with pytest.raises(DelayError, match="expected tick 0, got 3"):
        cord.push_afferent(3, r.afferent())
    with pytest.raises(DelayError, match="too far ahead"):
        cord.push_afferent(0, np.array([r.afferent()] * 400))
    with pytest.raises(ValueError, match="ticks must be consecutive; expected tick 0, got 1"):
        cord.step(1)
    with pytest.raises(ValueError, match="form: 'fancy' is not a form"):
        make_cord("fancy")


def test_bad_phase_and_nonfinite_inputs_are_named(make_cord, rig):
    cord = make_cord()
    r = rig(cord)
    cord.reset(r.afferent(), r.command())
    bad = r.command((0, 1))
    bad[cord.descending_layout.phase.start] = 0.5
    # generated at tick 5, read at 5 + D (the descending delay)
    D = cord.descending_delay_ticks
    cord.push_descending(0, np.array([r.command()] * 5 + [bad]))
    cord.push_afferent(0, np.array([r.afferent()] * 10))
    for t in range(5 + D):
        cord.step(t)
    with pytest.raises(ValueError, match=f"read at tick {5 + D}: leg phase must be 0 .*got \\[0.5, 1.0\\]"):
        cord.step(5 + D)
    cord = make_cord()
    cord.reset(r.afferent(), r.command((1, 0)))
    a = r.afferent()
    a[r.force("VAS_r")] = np.nan
    cord.push_afferent(0, np.array([a] * 10))
    cord.push_descending(0, np.array([r.command((1, 0))] * 10))
    # the NaN force, generated from tick 0 on, arrives over the knee pathway; it feeds the
    # compliant leg (VAS) (the FMCH leg load is the muscle model's own force from l_ce and phi)
    k = expected_ticks(cord, "knee")
    for t in range(k):
        cord.step(t)
    with pytest.raises(ValueError, match=f"step {k}: non-finite stimulation for VAS_r;"):
        cord.step(k)
