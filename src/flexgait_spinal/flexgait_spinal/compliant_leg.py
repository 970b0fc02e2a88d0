"""Compliant leg: positive force feedback of the stance leg's extensors (MODEL_REFERENCE 4.2).

Geyer & Herr 2010 / Song & Geyer 2015 module M1; the same in both forms. Forces are tendon
forces F_MTU [N] (Golgi tendon organs) as they arrive through the afferent pathway of their
muscle (hip, knee, ankle delays); gains are per newton.
"""
from __future__ import annotations

from flexgait_common.compiled import kernel

PARAMETERS = ("cl_gain_GLU", "cl_gain_VAS", "cl_gain_SOL")   # spinal parameters 12-14
LATERAL_PARAMETERS = ("cl_lat_gain_HAB",)                     # spinal parameter 15


@kernel
def compliant_leg(F_GLU_n, F_VAS_n, F_SOL_n, gain_GLU, gain_VAS, gain_SOL):
    """(S_GLU, S_VAS, S_SOL) = (G_GLU F_GLU, G_VAS F_VAS, G_SOL F_SOL)."""
    return gain_GLU * F_GLU_n, gain_VAS * F_VAS_n, gain_SOL * F_SOL_n


@kernel
def compliant_leg_lateral(F_HAB_n, gain_HAB):
    """S_HAB = G_HAB F_HAB, the frontal-plane counterpart (hip abductors hold the pelvis)."""
    return gain_HAB * F_HAB_n
