"""A covered target whose neighbours do not combine into a valid set is refused saying so (the
soak's random schedule met one in the self-selected body's seven-point library)."""
import numpy as np

from flexgait_bringup.parameter_set import ParameterSet
from flexgait_supraspinal.control_parameters import GaitRequestError
from flexgait_supraspinal.gait_commands import GaitRequest, resolve


def test_a_covered_target_whose_neighbours_do_not_combine_is_refused_saying_so():
    # the five-nearest recombination (least-norm weights) can leave a parameter's range inside the
    # covered region too, where the neighbours' sets differ much: the refusal must not call such a
    # target an extrapolation. A 0.25 steps/min x 0.005 m scan of the cover of the shipped
    # self-selected library finds such targets (one is 113.27 steps/min, 0.679 m)
    library = ParameterSet.load("self_selected").gait_library()
    g = library.gait
    found = 0
    for c in np.arange(g[:, 0].min(), g[:, 0].max(), 0.25):
        for s in np.arange(g[:, 1].min(), g[:, 1].max(), 0.005):
            if not library.covers(c, s):
                continue
            try:
                resolve(GaitRequest.target(float(c), float(s)), library, keep_initial_speed=1.25)
            except GaitRequestError as exc:
                found += 1
                assert exc.field == "cadence_steps_per_min, step_length_m"
                assert exc.reason.startswith("the library's neighbours of this target do not combine into a valid set")
                assert "extrapolate" not in exc.reason
    assert found > 0
