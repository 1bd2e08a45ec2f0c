"""The end-point pair kernel: both points placed in the local frame when both are free."""

import numpy as np
import shapely
from hypothesis import given
from hypothesis import strategies as st

from igpath.generate import random_convex_polygon
from igpath.kernels.endpoints import free_pair, free_pair_grown
from igpath.obstacles import ObstacleSet


def _set(polys):
    return ObstacleSet.from_convex(polys, [(k,) for k in range(len(polys))])


@given(st.integers(0, 10_000), st.sampled_from([(0.0, 0.0), (5.0e5, 4.0e6)]),
       st.booleans())
def test_free_pair_is_two_free_points_inside_the_bounds(seed, origin, bounded):
    rng = np.random.default_rng(seed)
    polys = [random_convex_polygon(rng, rng.uniform(0, 20, 2), 2.0, 6) for _ in range(4)]
    obs = _set(polys)
    pack = obs.kernel_pack()
    ox, oy = origin
    box = (bounded, -1.0 + ox, -1.0 + oy, 21.0 + ox, 21.0 + oy)
    verts = np.concatenate(polys)
    for _ in range(8):
        pts = [rng.uniform(-3, 23, 2) if rng.random() < 0.7 else verts[rng.integers(len(verts))]
               for _ in range(2)]
        world = [p + np.array(origin) for p in pts]
        got = free_pair(*world[0], *world[1], ox, oy, *box, *pack)
        local = [w - np.array(origin) for w in world]
        inside = [not bounded or (box[1] <= w[0] <= box[3] and box[2] <= w[1] <= box[4])
                  for w in world]
        covered = [bool(shapely.contains_xy(shapely.union_all(obs.geoms), *p)) for p in local]
        if len(got) == 2:  # certified: both inside the bounds and in no obstacle's interior
            assert all(inside) and not any(covered)
            np.testing.assert_array_equal(got, np.array(local))
        else:  # refused: one is outside, inside, or on a boundary (too close to call)
            on_edge = [bool(shapely.intersects_xy(shapely.union_all(obs.geoms).boundary, *p))
                       for p in local]
            assert not all(inside) or any(covered) or any(on_edge)


def test_free_pair_grown_also_asks_the_grown_covers():
    square = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    big = np.array([[-1.0, -1.0], [2.0, -1.0], [2.0, 2.0], [-1.0, 2.0]])
    inner, grown = _set([square]), _set([big])
    no_box = (False, 0.0, 0.0, 0.0, 0.0)
    args = (0.0, 0.0, *no_box, *inner.kernel_pack(), *grown.kernel_pack())
    assert len(free_pair_grown(5.0, 5.0, 1.5, 1.5, *args)) == 0  # the goal in the margin
    assert len(free_pair(5.0, 5.0, 1.5, 1.5, 0.0, 0.0, *no_box, *inner.kernel_pack())) == 2
    np.testing.assert_array_equal(free_pair_grown(5.0, 5.0, 3.0, -2.0, *args),
                                  [[5.0, 5.0], [3.0, -2.0]])
