"""packed_args (one int64 argument in place of many arrays) and the kernel options of compiled."""
import numpy as np
import pytest

from flexgait_common.compiled import kernel
from flexgait_common.packed_args import Pack, f64_1d, f64_2d, f64_3d, i64_1d, i64_2d
from flexgait_sim.plant import Plant


@kernel
def _touch(P):
    a, b, c, i, j = f64_1d(P, 0), f64_2d(P, 1), f64_3d(P, 2), i64_1d(P, 3), i64_2d(P, 4)
    a[1] += 1.0
    b[1, 2] = a[0] + b[0, 0]
    c[1, 0, 1] = float(i[2] + j[1, 0])
    return a.shape[0] * 1000 + b.shape[1] * 100 + c.shape[2] * 10 + j.shape[0]


SPEC = ((np.float64, 1), (np.float64, 2), (np.float64, 3), (np.int64, 1), (np.int64, 2))


def test_the_kernel_sees_the_packed_arrays_themselves():
    a, b, c = np.array([2.0, 5.0, 0.0]), np.arange(6.0).reshape(2, 3), np.zeros((2, 2, 4))
    i, j = np.array([7, 8, 9]), np.array([[1, 2], [30, 40]])
    pack = Pack((a, b, c, i, j), SPEC)
    shapes = _touch(pack.P)
    # the shapes as packed: a (3), b (2, 3), c (2, 2, 4), j (2, 2)
    assert shapes == 3 * 1000 + 3 * 100 + 4 * 10 + 2
    # writes land in the original arrays (views, no copies): a[1] = 5 + 1, b[1, 2] = a[0] + b[0, 0]
    # = 2 + 0, c[1, 0, 1] = i[2] + j[1, 0] = 9 + 30
    assert a[1] == 6.0 and b[1, 2] == 2.0 and c[1, 0, 1] == 39.0


@pytest.mark.parametrize("bad, message", [
    (np.zeros(3, dtype=np.float32), "expects float64"),
    (np.zeros((3, 1)), "with 2 dims, the kernel expects float64 with 1"),
    (np.zeros(6)[::2], "not C-contiguous"),
])
def test_a_pack_refuses_arrays_the_kernel_would_misread(bad, message):
    others = (np.zeros((2, 3)), np.zeros((2, 2, 4)), np.zeros(3, dtype=np.int64), np.zeros((2, 2), dtype=np.int64))
    with pytest.raises(TypeError, match=message):
        Pack((bad,) + others, SPEC)
    with pytest.raises(ValueError, match="4 arrays for a spec of 5"):
        Pack(others, SPEC)


@kernel
def _divide(a, b):
    return a / b


def test_kernels_divide_by_zero_as_ieee_754_says():
    # error_model="numpy": 1/0 = inf and 0/0 = nan (a Python-model kernel would raise); what the
    # plant then reports as its non-finite abort condition
    assert _divide(1.0, 0.0) == np.inf
    assert np.isnan(_divide(0.0, 0.0))


def test_tick_takes_any_stimulation_numpy_can_read():
    # the tick kernel copies the stimulation in itself; a list, a scalar that numpy broadcasts and
    # a float32 array of the same values must drive the plant exactly as the float64 array does
    # (0.25 is exact in float32, so all four hold the same numbers)
    runs = {}
    for name, stim in (("array", np.full(22, 0.25)), ("list", [0.25] * 22), ("scalar", 0.25),
                       ("float32", np.full(22, 0.25, dtype=np.float32))):
        p = Plant("human_3d")
        for _ in range(20):
            p.tick(stim)
        runs[name] = p.data.qpos.copy()
    for name in ("list", "scalar", "float32"):
        assert np.array_equal(runs[name], runs["array"]), name
    with pytest.raises(ValueError, match="one value per muscle"):
        Plant("human_3d").tick(np.zeros(21))
