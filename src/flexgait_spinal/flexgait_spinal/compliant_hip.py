"""Force-modulated compliant hip (FMCH): trunk pitch balance by the stance leg's biarticular
hip muscles (Sharbafi & Seyfarth 2015; paper eqs. 9-11; MODEL_REFERENCE 3.4 and 4.2).

    eq. 10:  S_RF  = [ G_RF  F_s (theta_hip - theta_ref)]^+
             S_HAM = [-G_HAM F_s (theta_hip - theta_ref)]^+

theta_hip is the internal stance hip angle [rad] (pi = straight, larger = extended) and
theta_ref the descending reference (parameter 42). A hip more extended than the reference
(the trunk leans back over the thigh) drives RF, which flexes the hip; a more flexed hip drives
HAM, which extends it. The original also limits both to 1.

Leg load F_s, from the forces and torque moment arms r(phi) of VAS (knee) and SOL (ankle):
    paper eq. 11:  F_s = (F_VAS r_VAS + F_SOL r_SOL) / 0.032 m              [N]
    original:      F_s = T_hat / 0.032 m, T_hat = (F_VAS r_VAS + F_SOL r_SOL)
                                                  / (F_max,VAS r_VAS + F_max,SOL r_SOL)   [1/m]
                   with T_hat low-passed (5 ms) before the division.
"""
from __future__ import annotations

from flexgait_common.compiled import kernel

PARAMETERS = ("fmch_gain_RF", "fmch_gain_HAM")   # spinal parameters 22-23


@kernel
def leg_torque(F_VAS_n, F_SOL_n, r_VAS_m, r_SOL_m):
    """Extensor torque of the stance leg's monoarticular anti-gravity muscles F_VAS r_VAS + F_SOL r_SOL [N m]."""
    return F_VAS_n * r_VAS_m + F_SOL_n * r_SOL_m


@kernel
def leg_torque_normalized(F_VAS_n, F_SOL_n, r_VAS_m, r_SOL_m, F_max_VAS_n, F_max_SOL_n):
    """T_hat = (F_VAS r_VAS + F_SOL r_SOL) / (F_max,VAS r_VAS + F_max,SOL r_SOL), in [0, ~1] (original, 3.4)."""
    return leg_torque(F_VAS_n, F_SOL_n, r_VAS_m, r_SOL_m) / leg_torque(F_max_VAS_n, F_max_SOL_n, r_VAS_m, r_SOL_m)


@kernel
def compliant_hip(F_s, theta_hip_rad, theta_ref_rad, gain_RF, gain_HAM, upper):
    """(S_RF, S_HAM) of eq. 10, each limited to [0, upper] (original: upper = 1; paper: no limit, inf)."""
    e = F_s * (theta_hip_rad - theta_ref_rad)
    return min(max(gain_RF * e, 0.0), upper), min(max(-gain_HAM * e, 0.0), upper)
