"""Fixtures of the spinal-cord tests: the model, cords of either form, and a rig that feeds a cord
hand-made input sequences and records what it puts out."""
from __future__ import annotations

import math

import numpy as np
import pytest

from flexgait_sim.muscles import C_EPS, F_MAX, L_SLACK, mtu_geometry
from flexgait_sim.params import load_model
from flexgait_spinal.cord import LEG_SIGNAL_NAMES, SpinalCord


@pytest.fixture(scope="session")
def model():
    return load_model("human_3d")


@pytest.fixture
def make_cord(model):
    def make(form="original", **kw):
        return SpinalCord(model, form=form, **kw)
    return make


class Rig:
    """Builds inputs for a cord and runs it; every muscle and joint is addressed by name."""

    def __init__(self, cord: SpinalCord):
        self.cord = cord
        self.al = cord.afferent_layout
        self.dl = cord.descending_layout
        self.lay = cord.layout

    def afferent(self) -> np.ndarray:
        """A quiet sample: every fibre at its optimal length, at rest, tendons slack (F = 0), upright
        trunk (identity quaternion), hips straight, knees and ankles where VAS and SOL have their
        largest moment arm r_max (phi = phi_max of their variable-arm model)."""
        a = self.al.empty()
        a[self.al.l_ce] = self.cord.muscles.l_opt
        a[self.al.trunk_quat] = (1.0, 0.0, 0.0, 0.0)
        for leg in ("l", "r"):
            a[self.phi(f"hip_flex_{leg}")] = math.pi
            a[self.phi(f"knee_{leg}")] = self.arm("VAS").phi_max
            a[self.phi(f"ankle_{leg}")] = self.arm("SOL").phi_max
        return a

    def set_tendon_force(self, a: np.ndarray, name: str, force_n: float) -> None:
        """Give muscle ``name`` the tendon force ``force_n`` in the sample ``a`` at its joint angles
        (set those first): the force afferent and the fibre length l_ce = l_MTU(phi) - l_se whose
        tendon carries that force (the original's leg load reads the muscle model's force)."""
        ms = self.cord.muscles
        l_mtu, r = np.zeros(ms.n), np.zeros((ms.n, 2))
        mtu_geometry(a[self.al.phi], ms.MP, ms.PJ, ms.PM, ms.PP, l_mtu, r)
        i = self.lay.muscle(name)
        l_slack, f_max, eps = ms.MP[i, L_SLACK], ms.MP[i, F_MAX], ms.C[C_EPS]
        a[self.force(name)] = force_n
        a[self.lce(name)] = l_mtu[i] - l_slack * (1.0 + eps * math.sqrt(force_n / f_max))

    def command(self, phase=(1, 1)) -> np.ndarray:
        """A command that keeps every stretch reflex silent: lambda = l_ce + 0.1 m gives a drive of
        K_l * (-0.1 m) = -0.5 at rest, clipped to 0."""
        d = self.dl.empty()
        d[self.dl.threshold] = self.cord.muscles.l_opt + 0.1
        d[self.dl.hip_ref] = math.pi
        d[self.dl.phase] = phase
        return d

    def arm(self, muscle_type: str, pair: int = 0):
        m = next(m for m in self.cord.model_params.muscles if m.name == muscle_type)
        return m.joints[pair]

    def fmax(self, muscle_type: str) -> float:
        return next(m for m in self.cord.model_params.muscles if m.name == muscle_type).f_max

    def lopt(self, muscle_type: str) -> float:
        return next(m for m in self.cord.model_params.muscles if m.name == muscle_type).l_opt

    # named indices into the samples
    def m(self, name: str) -> int:
        return self.lay.muscle(name)

    def force(self, name: str) -> int:
        return self.al.force.start + self.lay.muscle(name)

    def lce(self, name: str) -> int:
        return self.al.l_ce.start + self.lay.muscle(name)

    def phi(self, name: str) -> int:
        return self.al.phi.start + self.lay.joint(name)

    def run(self, ticks: int, afferent_at, command_at, batch: int = 0):
        """Reset with the samples of tick -1, then step ticks 0..ticks-1.

        ``afferent_at(t)`` / ``command_at(t)``: the sample generated at tick t. batch = 0 pushes each
        tick's samples right before its step; batch = B pushes B-sample batches whenever step(t)
        is not yet computable. Returns (outputs (ticks, 6, n_muscles), leg signals (ticks, 2, 5),
        stimulation (ticks, n_muscles)).
        """
        c = self.cord
        c.reset(afferent_at(-1), command_at(-1))
        outs, sigs, stims = [], [], []
        pushed = 0
        for t in range(ticks):
            if batch == 0:
                c.push_afferent(t, afferent_at(t))
                c.push_descending(t, command_at(t))
            else:
                while c.ready_until() < t:
                    c.push_afferent(pushed, np.array([afferent_at(k) for k in range(pushed, pushed + batch)]))
                    c.push_descending(pushed, np.array([command_at(k) for k in range(pushed, pushed + batch)]))
                    pushed += batch
            stims.append(c.step(t))
            outs.append(c.output_array.copy())
            sigs.append(np.array([c.leg_signals[n] for n in LEG_SIGNAL_NAMES]).T)
        return np.array(outs), np.array(sigs), np.array(stims)


@pytest.fixture
def rig():
    return Rig
