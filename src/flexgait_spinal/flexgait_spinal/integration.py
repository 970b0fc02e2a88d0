"""Integration of the stretch reflex and the stance modules into one stimulation per muscle.

    paper eq. 13:   stance  S = S_STR + [S_stance]^+          swing  S = S_STR
    original [S]:   stance  S = clip(S_STR + clip(B + S_stance, 0.01, 1), 0.001, 1)
                    swing   S = clip(S_STR, 0.001, 1)
(MODEL_REFERENCE 4.3). S_stance is the sum of the stance modules acting on the muscle
(VAS = CL + PKO, HAM = PKO + FMCH, HAB = CL_lat + lateral balance, HAD = lateral balance, HFL and
TA none) and B the muscle's basis stimulation (parameters 1-11), applied in stance only.
The paper form's result is finally limited to the muscle model's stimulation range (the plant
and the efferent message accept [0.001, 1] only); eq. 13 itself has no upper limit.
"""
from __future__ import annotations

from flexgait_common.compiled import kernel

# The muscles the spinal cord knows, in the order of the basis stimulations p1-p11.
SPINAL_MUSCLES = ("HAB", "HAD", "HFL", "GLU", "HAM", "RF", "VAS", "BFSH", "GAS", "SOL", "TA")
PARAMETERS = tuple(f"basis_stim_{m}" for m in SPINAL_MUSCLES)   # spinal parameters 1-11


@kernel
def integrate_original(S_str, S_stance, basis, stance, module_lo, module_hi, out_lo, out_hi):
    """Original form of one muscle: clip(S_STR + clip(B + S_stance, lo_m, hi_m), lo, hi) in stance,
    clip(S_STR, lo, hi) in swing."""
    s = S_str
    if stance:
        s += min(max(basis + S_stance, module_lo), module_hi)
    return min(max(s, out_lo), out_hi)


@kernel
def integrate_paper(S_str, S_stance, stance, out_lo, out_hi):
    """Paper eq. 13 for one muscle, S_STR + [S_stance]^+ in stance and S_STR in swing, then limited to
    the muscle model's range [out_lo, out_hi]."""
    s = S_str
    if stance:
        s += max(S_stance, 0.0)
    return min(max(s, out_lo), out_hi)
