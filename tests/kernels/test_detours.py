"""Algorithm 2's compiled chains give NumPy's detours bit for bit (points and lengths)."""

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from igpath import kernels
from igpath.geometry.hull import convex_hull
from igpath.kernels.detours import numpy_sum
from igpath.obstacles import inflate_all
from igpath.planning.single_obstacle import side_detours


def _same(got, want):
    assert (got is None) == (want is None)
    if want is not None:
        assert got.side == want.side and got.length == want.length
        np.testing.assert_array_equal(got.points, want.points)


@given(st.integers(0, 100_000), st.sampled_from([(0.0, 0.0), (5.0e5, 4.0e6)]),
       st.sampled_from(["random", "grid", "grown"]), st.sampled_from(["free", "vertex"]))
def test_side_detours_identical_to_numpy(seed, offset, kind, ends):
    rng = np.random.default_rng(seed)
    if kind == "grid":
        poly = convex_hull(rng.integers(0, 5, (8, 2)).astype(float)
                           if seed % 7 else np.array([[0, 0], [4, 0], [4, 4], [0, 4.]]))
    else:
        poly = convex_hull(rng.uniform(0, 10, (9, 2)))
        if kind == "grown":  # many vertices: lengths summed over more than 8 legs
            poly = inflate_all([poly], 0.7, 8)[0]
    poly = poly + np.array(offset)
    if ends == "vertex":
        s, t = poly[rng.integers(len(poly))], poly[rng.integers(len(poly))]
        s = s + (s - poly.mean(axis=0)) * rng.choice([0.0, 0.5])
    else:
        s, t = offset + rng.uniform(-8, 18, 2), offset + rng.uniform(-8, 18, 2)
    with kernels.use(False):
        want = side_detours(s, t, poly)
    got = side_detours(s, t, poly)
    _same(got[0], want[0])
    _same(got[1], want[1])


@given(st.lists(st.floats(0, 1e6), max_size=700))
def test_numpy_sum_order(values):
    a = np.array(values, dtype=np.float64)
    assert numpy_sum(a) == a.sum()


def test_numpy_sum_long_arrays():
    rng = np.random.default_rng(5)
    for n in (129, 136, 255, 1000, 4097):
        a = rng.uniform(0, 1, n) * 10.0 ** rng.uniform(-6, 6, n)
        assert numpy_sum(a) == a.sum()
