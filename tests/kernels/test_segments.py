"""The certified segment kernels against Shapely (GEOS) as the oracle.

Wherever a kernel decides (not UNSURE) it must give GEOS's answer; shapes are drawn to be
degenerate on purpose: segments through vertices, along edges, touching at a point, grazing,
collinear with an edge, points on the boundary, at the origin and at UTM-sized coordinates.
"""

from fractions import Fraction

import numpy as np
import pytest
import shapely
from hypothesis import example, given
from hypothesis import strategies as st

from igpath import kernels
from igpath.geometry.hull import convex_hull
from igpath.kernels.segments import (
    BLOCKED,
    FREE,
    INDEX_FROM,
    UNSURE,
    first_entry,
    orient_sign,
    pack_convex,
    segment_states,
)
from igpath.obstacles import ObstacleSet

OFFSETS = [(0.0, 0.0), (5.0e5, 4.0e6), (-3.1e-7, 2.0e-7)]
SCALES = [1.0, 1e-3, 1e3]


def _exact_orient(p, q, r):
    p, q, r = ([Fraction(float(c)) for c in v] for v in (p, q, r))
    det = (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0])
    return (det > 0) - (det < 0)


@st.composite
def polygon_and_segment(draw):
    """A convex polygon from grid points, and a segment whose ends stress its boundary."""
    pts = draw(st.lists(st.tuples(st.integers(0, 8), st.integers(0, 8)), min_size=3,
                        max_size=8, unique=True))
    arr = np.array(pts, dtype=float)
    area = shapely.MultiPoint(arr).convex_hull.area
    if area == 0:
        arr = np.array([[0, 0], [4, 0], [0, 4]], dtype=float)
    offset = np.array(draw(st.sampled_from(OFFSETS)))
    scale = draw(st.sampled_from(SCALES))
    hull_unit = convex_hull(arr)

    def end():
        kind = draw(st.sampled_from(["vertex", "grid", "edge", "random"]))
        if kind == "vertex":
            return hull_unit[draw(st.integers(0, len(hull_unit) - 1))]
        if kind == "grid":
            return np.array([draw(st.integers(-2, 10)), draw(st.integers(-2, 10))], float)
        if kind == "edge":
            k = draw(st.integers(0, len(hull_unit) - 1))
            t = draw(st.sampled_from([0.5, 0.25, 1 / 3, 2.0, -1.0]))
            a, b = hull_unit[k], hull_unit[(k + 1) % len(hull_unit)]
            return a + t * (b - a)
        return np.array([draw(st.floats(-2, 10)), draw(st.floats(-2, 10))])

    a, b = end(), end()
    to_world = lambda p: offset + scale * p  # noqa: E731
    return to_world(hull_unit), to_world(a), to_world(b)


def _oracle(poly, a, b):
    seg = shapely.Point(a) if np.array_equal(a, b) else shapely.LineString([a, b])
    return bool(shapely.relate_pattern(seg, shapely.Polygon(poly), "T********"))


@given(polygon_and_segment())
@example((np.array([[0., 0.], [2., 0.], [2., 2.], [0., 2.]]), np.array([-1., 0.]),
          np.array([3., 0.])))  # along an edge
@example((np.array([[0., 0.], [2., 0.], [2., 2.], [0., 2.]]), np.array([-1., -1.]),
          np.array([3., 3.])))  # through two vertices (the diagonal)
@example((np.array([[0., 0.], [2., 0.], [2., 2.], [0., 2.]]), np.array([1., 1.]),
          np.array([1., 1.])))  # a point inside
@example((np.array([[0., 0.], [2., 0.], [2., 2.], [0., 2.]]), np.array([2., 1.]),
          np.array([2., 1.])))  # a point on an edge
@example((np.array([[0., 0.], [2., 0.], [1., 1.]]), np.array([-1., 2.]),
          np.array([3., 0.])))  # touching the apex
def test_segment_state_agrees_with_geos(case):
    poly, a, b = case
    pack = pack_convex([poly])
    assert pack.certified.all()
    state = int(segment_states(float(a[0]), float(a[1]), float(b[0]), float(b[1]), *pack)[0])
    assert state in (FREE, BLOCKED, UNSURE)
    if state != UNSURE:
        assert (state == BLOCKED) == _oracle(poly, a, b)


def test_most_random_segments_are_decided():
    """The filter is not vacuous: generic segments are decided without GEOS."""
    rng = np.random.default_rng(0)
    decided = agreed = 0
    for _ in range(400):
        poly = convex_hull(rng.uniform(0, 10, (7, 2)))
        a, b = rng.uniform(-2, 12, 2), rng.uniform(-2, 12, 2)
        state = segment_states(a[0], a[1], b[0], b[1], *pack_convex([poly]))[0]
        if state != UNSURE:
            decided += 1
            agreed += (state == BLOCKED) == _oracle(poly, a, b)
    assert decided == 400 and agreed == 400


@given(st.lists(st.tuples(st.integers(-3, 3), st.integers(-3, 3)), min_size=3, max_size=3),
       st.sampled_from(OFFSETS), st.sampled_from(SCALES))
def test_orient_sign_is_exact_or_unsure(pts, offset, scale):
    p, q, r = (np.array(offset) + scale * np.array(v, float) for v in pts)
    s = orient_sign(p[0], p[1], q[0], q[1], r[0], r[1])
    assert s in (-1, 0, 1, UNSURE)
    if s != UNSURE:
        assert s == _exact_orient(p, q, r)


def test_orient_sign_near_collinear_at_utm_is_unsure_not_wrong():
    p = np.array([5.0e5, 4.0e6])
    q = p + np.array([1.0, 1.0])
    r = p + np.array([2.0, 2.0 + 2 ** -30])  # left of p->q by a hair
    s = orient_sign(p[0], p[1], q[0], q[1], r[0], r[1])
    assert s in (_exact_orient(p, q, r), UNSURE)
    assert orient_sign(p[0], p[1], q[0], q[1], q[0], q[1]) == 0  # r == q exactly


def test_uncertified_polygons_are_left_to_geos():
    # A reflex corner by a hair: not certified convex, so every state is UNSURE or FREE (box).
    poly = np.array([[0.0, 0.0], [1.0, 1e-17], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]])
    pack = pack_convex([poly])
    assert not pack.certified[0]
    assert segment_states(-1.0, 1.0, 3.0, 1.0, *pack)[0] == UNSURE
    assert segment_states(5.0, 5.0, 6.0, 6.0, *pack)[0] == FREE


def _random_set(rng, count, offset=(0.0, 0.0)):
    polys = []
    for k in range(count):
        centre = np.array([k % 12, k // 12], float) * 4 + rng.uniform(-0.3, 0.3, 2)
        polys.append(convex_hull(centre + rng.uniform(-1.4, 1.4, (6, 2))) + np.array(offset))
    return ObstacleSet.from_convex(polys, [(k,) for k in range(count)])


@pytest.mark.parametrize("count", [20, 150])  # 150: candidates from the grid of boxes
@pytest.mark.parametrize("offset", [(0.0, 0.0), (5.0e5, 4.0e6)])
def test_obstacle_set_answers_are_the_same_with_and_without_kernels(offset, count):
    rng = np.random.default_rng(1)
    obs = _random_set(rng, count, offset)
    assert (obs.kernel_pack().grid[2] > 0) == (count >= INDEX_FROM)
    verts = np.concatenate(obs.vertices)
    # Ends: vertices (touching, along edges, through other vertices) and random points.
    ends = np.vstack([verts[rng.integers(0, len(verts), 120)],
                      np.array(offset) + rng.uniform(-2, 50, (60, 2))])
    i, j = rng.integers(0, len(ends), (2, 600))
    a, b = ends[i], ends[j]
    with kernels.use(False):
        want = obs.blocked_segments(a, b)
        want_first = [obs.first_blocking(p, q) for p, q in zip(a, b, strict=True)]
        want_each = [obs.blocking(p, q).tolist() for p, q in zip(a[:150], b[:150], strict=True)]
    assert kernels.enabled()
    np.testing.assert_array_equal(obs.blocked_segments(a, b), want)
    assert [obs.first_blocking(p, q) for p, q in zip(a, b, strict=True)] == want_first
    assert [obs.blocking(p, q).tolist() for p, q in zip(a[:150], b[:150], strict=True)] == want_each
    assert want.any() and not want.all()


def test_first_entry_orders_by_entry():
    squares = [np.array([[x, 0], [x + 1, 0], [x + 1, 1], [x, 1]], float) for x in (4, 1, 7)]
    pack = pack_convex(squares)
    assert first_entry(0.0, 0.5, 10.0, 0.5, *pack) == 1
    assert first_entry(10.0, 0.5, 0.0, 0.5, *pack) == 2
    assert first_entry(0.0, 2.0, 10.0, 2.0, *pack) == -1


@pytest.mark.parametrize("offset", [(0.0, 0.0), (5.0e5, 4.0e6)])
def test_containing_is_the_same_with_and_without_kernels(offset):
    rng = np.random.default_rng(4)
    obs = _random_set(rng, 60, offset)
    verts = np.concatenate(obs.vertices)
    edge_mid = (verts[:-1] + verts[1:]) / 2
    free = np.array(offset) + rng.uniform(-2, 40, (200, 2))
    points = np.vstack([verts[::3], edge_mid[::3], free])
    with kernels.use(False):
        want = [obs.containing(p).tolist() for p in points]
    assert [obs.containing(p).tolist() for p in points] == want
    assert any(want) and not all(want)
    # Asked twice in a row (the remembered answer), and alternating with another point.
    for p, w in zip(points[::7], want[::7], strict=True):
        assert obs.containing(p).tolist() == w
        assert obs.containing(p).tolist() == w
        assert obs.containing(points[0]).tolist() == want[0]
