"""The NumPy interior test against GEOS's exact predicate, on segments that graze."""

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st

from igpath.bench.interiors import ConvexInteriors


def _random_convex(rng, count, scale=1.0, offset=(0.0, 0.0)):
    out = []
    for centre in rng.uniform(0, 20, (count, 2)):
        pts = centre + rng.uniform(-1.5, 1.5, (8, 2))
        hull = shapely.convex_hull(shapely.MultiPoint(pts))
        out.append(np.asarray(offset) + scale * np.asarray(hull.exterior.coords)[:-1])
    return out


def _segments(rng, rings, k):
    """Segments that graze: vertex to vertex, along edges, through corners, and random."""
    corners = np.vstack(rings)
    lo, hi = corners.min(axis=0), corners.max(axis=0)
    a, b = [], []
    for _ in range(k):
        kind = rng.integers(4)
        if kind == 0:
            p, q = corners[rng.integers(len(corners), size=2)]
        elif kind == 1:
            ring = rings[rng.integers(len(rings))]
            i = int(rng.integers(len(ring)))
            p, q = ring[i], ring[(i + 1) % len(ring)]
            t = rng.uniform(-1.0, 2.0)
            q = p + t * (q - p)
        elif kind == 2:
            p = corners[rng.integers(len(corners))]
            q = lo + rng.uniform(size=2) * (hi - lo)
        else:
            p, q = lo + rng.uniform(size=(2, 2)) * (hi - lo)
        if not np.array_equal(p, q):
            a.append(p)
            b.append(q)
    return np.array(a), np.array(b)


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 100_000),
       frame=st.sampled_from([(1.0, (0.0, 0.0)), (1e3, (5e5, 4e6)), (1e-3, (0.0, 0.0))]))
def test_the_numpy_interior_test_never_contradicts_geos(seed, frame):
    scale, offset = frame
    rng = np.random.default_rng(seed)
    rings = _random_convex(rng, 5, scale, offset)
    rings[0] = rings[0][::-1]  # clockwise input too
    test = ConvexInteriors(rings)
    a, b = _segments(rng, rings, 200)
    seg, poly = np.meshgrid(np.arange(len(a)), np.arange(len(rings)), indexing="ij")
    seg, poly = seg.ravel(), poly.ravel()
    free, blocked = test.verdict(a[seg], b[seg], poly)
    geoms = np.array([shapely.Polygon(r) for r in rings])
    truth = shapely.relate_pattern(shapely.linestrings(np.stack([a[seg], b[seg]], axis=1)),
                                   geoms[poly], "T********")
    assert not (free & truth).any()
    assert not (blocked & ~truth).any()
    # The candidates drop only pairs that cannot meet.
    kept = set(zip(*test.candidates(a, b), strict=True))
    dropped = [i for i, pair in enumerate(zip(seg.tolist(), poly.tolist(), strict=True))
               if pair not in kept]
    assert not truth[dropped].any()


@pytest.mark.parametrize("scale, offset", [(1.0, (0.0, 0.0)), (1e3, (5e5, 4e6)),
                                           (1e-3, (0.0, 0.0))])
def test_the_numpy_test_decides_nearly_all_segments_between_random_points(scale, offset):
    # Grazing segments are often too close to call (GEOS decides them); segments between
    # random points, the soak's usual case, are nearly all decided, or it would be no help.
    decided = []
    for seed in range(20):
        rng = np.random.default_rng(seed)
        rings = _random_convex(rng, 5, scale, offset)
        lo, hi = np.vstack(rings).min(axis=0), np.vstack(rings).max(axis=0)
        p, q = lo + rng.uniform(size=(2, 200, 2)) * (hi - lo)
        seg, poly = np.meshgrid(np.arange(len(p)), np.arange(len(rings)), indexing="ij")
        free, blocked = ConvexInteriors(rings).verdict(p[seg.ravel()], q[seg.ravel()],
                                                       poly.ravel())
        decided.append((free | blocked).mean())
    assert np.mean(decided) > 0.95


def test_a_polygon_that_is_not_strictly_convex_is_left_to_geos():
    # A square with a vertex in the middle of an edge, and an L shape: never decided here.
    square = np.array([[0, 0], [1, 0], [2, 0], [2, 2], [0, 2.0]])
    ell = np.array([[4, 0], [6, 0], [6, 1], [5, 1], [5, 2], [4, 2.0]])
    test = ConvexInteriors([square, ell])
    assert not test.convex.any()
    a = np.array([[-1, 1.0], [3, 1.5]])
    b = np.array([[3, 1.0], [7, 1.5]])
    free, blocked = test.verdict(a, b, np.array([0, 1]))
    assert not free.any() and not blocked.any()


def test_simple_cases_are_decided():
    square = np.array([[0, 0], [2, 0], [2, 2], [0, 2.0]])
    test = ConvexInteriors([square])
    a = np.array([[-1, 1.0], [0, 0], [0, 0], [-1, -1], [3, 0], [-1, 3]])
    b = np.array([[3, 1.0], [2, 2], [2, 0], [3, 3], [3, 5], [3, 3]])
    free, blocked = test.verdict(a, b, np.zeros(len(a), dtype=int))
    # through; the diagonal; along an edge; through corner to corner; away; above
    assert blocked.tolist() == [True, True, False, True, False, False]
    assert free.tolist() == [False, False, True, False, True, True]
