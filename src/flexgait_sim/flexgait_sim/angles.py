"""The one place where internal (Geyer) joint angles meet MuJoCo hinge angles.

Internal angles phi (MODEL_REFERENCE section 2.3), used by muscles, reflexes and planners:
  hip_flex: angle between trunk and thigh, pi = straight, larger = extended
  hip_abd:  0 = neutral, positive = abduction (both legs)
  knee:     pi = straight, larger = extended
  ankle:    angle between shank and foot, pi/2 = neutral, larger = plantarflexed
A positive internal torque increases phi.

MuJoCo hinges q are zero in upright straight stance; per joint ``phi = offset + sign * q``
(offsets and signs are declared in the model file), hence ``phi_dot = sign * q_dot`` and the
generalized force for an internal torque is ``tau_q = sign * tau_phi``.
"""
from __future__ import annotations

import numpy as np

from .params import ModelParams


class AngleMap:
    """Vectorized conversion over all actuated joints in channel order."""

    def __init__(self, p: ModelParams):
        per_leg_sign = np.array([j.sign for j in p.joints])
        per_leg_offset = np.array([j.offset for j in p.joints])
        self.sign = np.tile(per_leg_sign, len(p.legs))
        self.offset = np.tile(per_leg_offset, len(p.legs))
        lim = np.array([j.limit for j in p.joints])
        self.limit_low = np.tile(lim[:, 0], len(p.legs))
        self.limit_high = np.tile(lim[:, 1], len(p.legs))

    def phi_from_q(self, q):
        """Internal angles from MuJoCo hinge angles."""
        return self.offset + self.sign * q

    def q_from_phi(self, phi):
        """MuJoCo hinge angles from internal angles."""
        return (np.asarray(phi) - self.offset) * self.sign

    def phidot_from_qdot(self, qdot):
        return self.sign * qdot

    def qdot_from_phidot(self, phidot):
        return self.sign * np.asarray(phidot)

    def qfrc_from_tau(self, tau_phi):
        """Generalized force on the hinges for internal-convention joint torques."""
        return self.sign * tau_phi

    def tau_from_qfrc(self, qfrc):
        return self.sign * np.asarray(qfrc)
