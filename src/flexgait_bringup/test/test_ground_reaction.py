"""The reported ground reaction force is the force that moved the body: momentum balance.

Newton for the whole body: the change of its linear momentum over an interval equals the impulse
of the external forces, here gravity and the ground (the initial push ends at 0.05 s). So the
impulse of the plant's reported per-foot GRF must equal 80 kg x the change of the centre-of-mass
velocity horizontally, and that plus m g T vertically. This is independent of the contact law:
it checks that what the plant reports (and publishes on /foot_wrench and BodyState) is what the
implicit step applied. The law evaluated at the step's start velocity failed it by 437 N s over
9 s of walking (friction in stick has a slope of ~1e5 N s/m).
"""
from __future__ import annotations

import mujoco
import numpy as np
import pytest

from flexgait_bringup.inprocess import InProcessRunner
from flexgait_bringup.parameter_set import ParameterSet

G = 9.81


@pytest.mark.parametrize("name, duration_s", [("self_selected", 4.0), ("reference", 3.5)])
def test_the_ground_impulse_equals_the_change_of_momentum(name, duration_s):
    ps = ParameterSet.reference() if name == "reference" else ParameterSet.load(name)
    run = InProcessRunner(ps)
    m = run.plant.model
    aux = mujoco.MjData(m)
    mass = float(m.body_subtreemass[0])
    rows = []

    def on_tick(r, s):
        p = r.plant
        rows.append((p.grf.sum(axis=0).copy(), p.data.qpos.copy(), p.data.qvel.copy()))

    res = run.run(duration_s, on_tick=on_tick)
    assert not res.fell or res.fall_time_s > 1.5

    def com_velocity(q, v):
        aux.qpos[:], aux.qvel[:] = q, v
        mujoco.mj_forward(m, aux)
        mujoco.mj_subtreeVel(m, aux)
        return aux.subtree_linvel[0].copy()

    # from 0.5 s (after the push) to the end; the GRF of sample k is the force over step k -> k+1
    k0, dt = int(round(0.5 / run.tick_s)), run.tick_s
    impulse = np.sum([g for g, _, _ in rows[k0:-1]], axis=0) * dt
    dp = mass * (com_velocity(*rows[-1][1:]) - com_velocity(*rows[k0][1:]))
    t = (len(rows) - 1 - k0) * dt
    vertical = mass * G * t
    # what is left is the O(dt) mismatch of evaluating the momentum at the step's end configuration
    # (measured: at most 0.3 N s over these 3-3.5 s): bound it at 0.05 % of the weight's impulse
    # (1.2-1.4 N s here), a hundredth of the error the start-velocity law made
    tol = 5e-4 * vertical
    assert abs(impulse[0] - dp[0]) < tol, (impulse, dp)
    assert abs(impulse[1] - dp[1]) < tol, (impulse, dp)
    assert abs(impulse[2] - vertical - dp[2]) < tol, (impulse, vertical, dp)
