"""segment_enters_interior, cross and segment_geometry, against an exact oracle on integers."""

from fractions import Fraction

import numpy as np
import pytest
import shapely
from hypothesis import given, reject
from hypothesis import strategies as st

from igpath import InvalidInputError
from igpath.geometry.hull import convex_hull
from igpath.geometry.predicates import cross, segment_enters_interior, segment_geometry


def enters_interior_exact(a, b, ring):
    """Does a + t (b - a), t in [0, 1], lie strictly inside every edge's half-plane for some t?

    The interior of a counter-clockwise convex polygon is the intersection of the open
    half-planes left of its edges; each is linear in t, so this is a 1-D feasibility test,
    done exactly with fractions.
    """
    lo, hi = Fraction(0), Fraction(1)
    lo_open = hi_open = False
    n = len(ring)
    for i in range(n):
        p, q = ring[i], ring[(i + 1) % n]
        ex, ey = Fraction(q[0] - p[0]), Fraction(q[1] - p[1])
        # side(t) = ex*(a_y + t d_y - p_y) - ey*(a_x + t d_x - p_x) > 0
        c0 = ex * (Fraction(a[1]) - Fraction(p[1])) - ey * (Fraction(a[0]) - Fraction(p[0]))
        c1 = ex * (Fraction(b[1]) - Fraction(a[1])) - ey * (Fraction(b[0]) - Fraction(a[0]))
        if c1 == 0:
            if c0 <= 0:
                return False
            continue
        root = -c0 / c1
        if c1 > 0:  # t > root
            if root > lo or (root == lo and not lo_open):
                lo, lo_open = root, True
        else:  # t < root
            if root < hi or (root == hi and not hi_open):
                hi, hi_open = root, True
    if lo < hi:
        return True
    return lo == hi and not lo_open and not hi_open


coords = st.integers(-12, 12)
points = st.tuples(coords, coords)


@st.composite
def convex_polygons(draw):
    pts = draw(st.lists(points, min_size=3, max_size=10, unique=True))
    try:
        return convex_hull(np.array(pts, dtype=float))
    except InvalidInputError:  # collinear draw
        reject()


@given(convex_polygons(), points, points)
def test_matches_exact_oracle(ring, a, b):
    a, b = np.array(a, float), np.array(b, float)
    got = bool(segment_enters_interior(a, b, shapely.Polygon(ring)))
    assert got == enters_interior_exact(a, b, ring.tolist())


@given(convex_polygons())
def test_edges_and_diagonals(ring):
    poly = shapely.Polygon(ring)
    n = len(ring)
    for i in range(n):
        # an edge runs along the boundary: not blocked, in either direction
        assert not segment_enters_interior(ring[i], ring[(i + 1) % n], poly)
        assert not segment_enters_interior(ring[(i + 1) % n], ring[i], poly)
        # a diagonal between non-adjacent vertices cuts through the interior
        for j in range(i + 2, n):
            if (j + 1) % n == i:
                continue
            assert segment_enters_interior(ring[i], ring[j], poly)


SQUARE = shapely.box(0, 0, 2, 2)


@pytest.mark.parametrize(
    "a, b, expected",
    [
        ((-1, 1), (3, 1), True),     # straight through
        ((-1, 0), (3, 0), False),    # along the bottom edge, beyond both ends
        ((-1, -1), (3, 3), True),    # through two opposite corners
        ((-1, 1), (1, 3), False),    # touches the corner (0, 2) only
        ((0.5, 0.5), (1.5, 1.5), True),  # wholly inside
        ((-1, 1), (0, 1), False),    # ends on the boundary from outside
        ((-1, 1), (0.1, 1), True),   # ends just inside
        ((3, 3), (5, 5), False),     # far away
        ((0, 0), (2, 2), True),      # diagonal
        ((1, 1), (1, 1), True),      # a point inside
        ((2, 1), (2, 1), False),     # a point on the boundary
    ],
)
def test_square_cases(a, b, expected):
    assert bool(segment_enters_interior(np.array(a, float), np.array(b, float), SQUARE)) is expected


def test_array_of_polygons_gives_one_flag_each():
    polys = np.array([SQUARE, shapely.box(5, 0, 6, 2), shapely.box(10, 10, 11, 11)])
    flags = segment_enters_interior(np.array([-1.0, 1.0]), np.array([7.0, 1.0]), polys)
    assert flags.dtype == bool
    assert flags.tolist() == [True, True, False]


def test_cross_sign_is_orientation():
    o, a = np.array([0.0, 0.0]), np.array([1.0, 0.0])
    assert cross(o, a, np.array([0.0, 1.0])) == 1.0
    assert cross(o, a, np.array([0.0, -1.0])) == -1.0
    assert cross(o, a, np.array([5.0, 0.0])) == 0.0
    assert cross(o, np.array([3.0, 0.0]), np.array([0.0, 4.0])) == 12.0


def test_segment_geometry():
    line = segment_geometry(np.array([0.0, 0.0]), np.array([3.0, 4.0]))
    assert line.geom_type == "LineString" and line.length == 5.0
    point = segment_geometry(np.array([1.0, 2.0]), np.array([1.0, 2.0]))
    assert point.geom_type == "Point" and (point.x, point.y) == (1.0, 2.0)


def test_the_vector_forms_of_the_cross_product_agree_with_the_point_form():
    from igpath.geometry.predicates import cross_xy, vector_cross

    rng = np.random.default_rng(3)
    o, a, b = rng.normal(size=(3, 50, 2)) * 1e3
    many = vector_cross(a - o, b - o)
    assert many.shape == (50,)
    assert many.tolist() == [cross(o[k], a[k], b[k]) for k in range(50)]  # bit for bit
    assert cross_xy(a[:, 0], a[:, 1], b[:, 0], b[:, 1]).tolist() == vector_cross(a, b).tolist()
    assert np.allclose(vector_cross(a, b), np.cross(np.c_[a, 0 * a[:, :1]],
                                                    np.c_[b, 0 * b[:, :1]])[:, 2])
