"""astar's blocked mask against GEOS cell by cell, on polygons that graze the cell lines."""

import numpy as np
import pytest
import shapely
import shapely.affinity
from hypothesis import given, settings
from hypothesis import strategies as st

from igpath.planning import raster
from igpath.planning.raster import rasterize


class _Shapes:
    """The two things rasterize reads of an ObstacleSet."""

    def __init__(self, geoms):
        self.geoms = np.array(geoms, dtype=object)

    def __len__(self):
        return len(self.geoms)


def _brute(geoms, origin, res, shape):
    rows, cols = shape
    out = np.zeros(shape, dtype=bool)
    for r in range(rows):
        for c in range(cols):
            x0, y0 = origin[0] + c * res, origin[1] + r * res
            cell = shapely.box(x0, y0, x0 + res, y0 + res)
            out[r, c] = any(cell.intersects(g) for g in geoms)
    return out


def _polygons(rng, count, snap):
    """Random convex hulls, some with vertices on the cell lines (exact touches)."""
    out = []
    for centre in rng.uniform(2, 18, (count, 2)):
        pts = centre + rng.uniform(-2.0, 2.0, (7, 2))
        if snap:
            pts = np.round(pts * 2) / 2  # on the 0.5 lattice: corners and edges on cell lines
        hull = shapely.convex_hull(shapely.MultiPoint(pts))
        if isinstance(hull, shapely.Polygon):
            out.append(hull)
    return out


@settings(max_examples=20, deadline=None)
@given(seed=st.integers(0, 100_000), res=st.sampled_from([1.0, 0.5, 0.7, 0.25]),
       snap=st.booleans(), frame=st.sampled_from([(1.0, 0.0), (1e3, 5e5), (1e-3, 0.0)]))
def test_the_mask_is_geos_cell_by_cell(seed, res, snap, frame):
    scale, offset = frame
    rng = np.random.default_rng(seed)
    geoms = [shapely.affinity.affine_transform(g, [scale, 0, 0, scale, offset, offset])
             for g in _polygons(rng, 5, snap)]
    origin = np.array([offset, offset]) + scale * rng.uniform(-0.5, 0.5, 2)
    shape = (int(22 / res), int(22 / res))
    mask = rasterize(_Shapes(geoms), origin, res * scale, shape)
    np.testing.assert_array_equal(mask, _brute(geoms, origin, res * scale, shape))
    assert mask.any()


def test_concave_polygons_and_holes_are_left_to_geos(monkeypatch):
    ell = shapely.Polygon([(1, 1), (6, 1), (6, 2.5), (2.5, 2.5), (2.5, 6), (1, 6)])
    ring = shapely.Polygon([(8, 1), (14, 1), (14, 7), (8, 7)], [[(9, 2), (13, 2), (13, 6), (9, 6)]])
    calls = []
    real = raster._geos_meets

    def counting(geom, *args):
        calls.append(geom)
        return real(geom, *args)

    monkeypatch.setattr(raster, "_geos_meets", counting)
    origin, shape = np.zeros(2), (8, 16)
    mask = rasterize(_Shapes([ell, ring]), origin, 1.0, shape)
    np.testing.assert_array_equal(mask, _brute([ell, ring], origin, 1.0, shape))
    assert [g.equals(x) for g, x in zip(calls, [ell, ring], strict=True)] == [True, True]
    assert not mask[4, 4] and not mask[4, 11]  # inside the L's notch and the ring's hole


def test_convex_polygons_need_geos_only_near_ties():
    geoms = _polygons(np.random.default_rng(3), 6, snap=False)
    ring = raster._strictly_convex_ring(geoms[0], 1e-10 * 400)
    assert ring is not None
    side = np.arange(0.0, 20.0, 0.5)  # the columns' x and the rows' y
    meets, sure = raster._convex_meets(ring, np.array(geoms[0].bounds), side, side,
                                       side + 0.5, side + 0.5, 1e-10 * 400)
    assert meets.shape == sure.shape == (40, 40) and sure.mean() > 0.99
    x0, y0 = np.meshgrid(side, side)
    truth = shapely.intersects(geoms[0], shapely.box(x0, y0, x0 + 0.5, y0 + 0.5))
    np.testing.assert_array_equal(meets[sure], truth[sure])


@pytest.mark.parametrize("clockwise", [False, True])
def test_a_clockwise_ring_is_read_counter_clockwise(clockwise):
    square = shapely.Polygon([(1, 1), (3, 1), (3, 3), (1, 3)][::-1 if clockwise else 1])
    ring = raster._strictly_convex_ring(square, 1e-9)
    assert shapely.Polygon(ring).exterior.is_ccw
