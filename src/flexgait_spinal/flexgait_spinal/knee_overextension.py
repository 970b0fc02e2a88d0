"""Prevent knee overextension (Song & Geyer 2015 module M2; MODEL_REFERENCE 4.2).

    S_HAM  = G_HAM F_HAM                    (force feedback, hip pathway)
    S_VAS  = -G_VAS  [x - x_VAS]^+          (VAS inhibited)
    S_BFSH =  G_BFSH [x - x_BFSH]^+         (BFSH excited)
    S_GAS  = G_GAS F_GAS                    (force feedback, ankle pathway)

The signal x differs between the forms:
  original: x = l_ce,BFSH / l_opt,BFSH (knee pathway). With the published thresholds
            (5.08 and 2.87) the two length paths never fire, because x stays near 1;
  paper:    x = the internal knee angle [rad] (pi = straight, larger = extended; knee pathway),
            the Song & Geyer form, whose threshold sits near 165 deg. With the same values the
            BFSH path fires above 2.87 rad (164.5 deg) and the VAS path (5.08 rad) never.
"""
from __future__ import annotations

from flexgait_common.compiled import kernel

PARAMETERS = ("pko_gain_HAM", "pko_lBFSH_offset_VAS", "pko_gain_VAS",   # spinal parameters 16-21
              "pko_lBFSH_offset_BFSH", "pko_gain_BFSH", "pko_gain_GAS")


@kernel
def knee_overextension(F_HAM_n, x, F_GAS_n, gain_HAM, threshold_VAS, gain_VAS, threshold_BFSH, gain_BFSH,
                       gain_GAS):
    """(S_HAM, S_VAS, S_BFSH, S_GAS) of module M2 for one stance leg; x as in the module docstring."""
    s_ham = gain_HAM * F_HAM_n
    s_vas = -gain_VAS * max(x - threshold_VAS, 0.0)
    s_bfsh = gain_BFSH * max(x - threshold_BFSH, 0.0)
    s_gas = gain_GAS * F_GAS_n
    return s_ham, s_vas, s_bfsh, s_gas
