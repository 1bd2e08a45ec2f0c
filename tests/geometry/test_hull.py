"""convex_hull (Algorithm 1) against a brute-force hull written here."""

import itertools

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from igpath import InvalidInputError
from igpath.geometry.hull import convex_hull, signed_area


def _cross(o, a, b):
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])


def brute_force_hull_vertices(points):
    """Corners of the hull: endpoints of every pair (p, q) with all points left of or on p→q,
    the ones on the line lying between p and q (exact on integer coordinates)."""
    pts = sorted({(int(x), int(y)) for x, y in points})
    corners = set()
    for p, q in itertools.permutations(pts, 2):
        ok = True
        for r in pts:
            c = _cross(p, q, r)
            if c < 0:
                ok = False
                break
            if c == 0:
                # collinear: must lie within the segment p–q
                if not (min(p[0], q[0]) <= r[0] <= max(p[0], q[0])
                        and min(p[1], q[1]) <= r[1] <= max(p[1], q[1])):
                    ok = False
                    break
        if ok:
            corners.update([p, q])
    return corners


int_points = st.lists(
    st.tuples(st.integers(-20, 20), st.integers(-20, 20)), min_size=3, max_size=25
)


def _non_collinear(pts):
    distinct = sorted(set(pts))
    return len(distinct) >= 3 and any(
        _cross(distinct[0], distinct[1], r) != 0 for r in distinct[2:]
    )


@given(int_points.filter(_non_collinear))
def test_hull_vertices_match_brute_force(pts):
    hull = convex_hull(np.array(pts, dtype=float))
    assert {tuple(map(int, v)) for v in hull} == brute_force_hull_vertices(pts)
    assert len(hull) == len(brute_force_hull_vertices(pts))  # no vertex twice


@given(int_points.filter(_non_collinear))
def test_hull_is_ccw_strictly_convex_without_closing_vertex(pts):
    hull = convex_hull(np.array(pts, dtype=float))
    assert hull.dtype == np.float64 and hull.ndim == 2 and hull.shape[1] == 2
    assert len(hull) >= 3
    assert not np.array_equal(hull[0], hull[-1])
    assert signed_area(hull) > 0
    n = len(hull)
    for i in range(n):
        assert _cross(hull[i], hull[(i + 1) % n], hull[(i + 2) % n]) > 0  # strict left turn


@given(int_points.filter(_non_collinear), st.randoms(use_true_random=False))
def test_hull_ignores_order_winding_duplicates_and_closing(pts, rnd):
    base = convex_hull(np.array(pts, dtype=float))
    shuffled = list(pts) + [pts[0]] * 2
    rnd.shuffle(shuffled)
    shuffled.append(shuffled[0])  # a closing vertex
    other = convex_hull(np.array(shuffled[::-1], dtype=float))
    assert {tuple(v) for v in other} == {tuple(v) for v in base}
    assert signed_area(other) == pytest.approx(signed_area(base))


@given(int_points.filter(_non_collinear))
def test_hull_covers_every_input_point(pts):
    import shapely

    hull = shapely.Polygon(convex_hull(np.array(pts, dtype=float)))
    assert all(hull.covers(shapely.Point(p)) for p in pts)


def test_concave_polygon_becomes_its_cover():
    # An L shape: the reflex vertex (1, 1) disappears.
    ell = np.array([[0, 0], [2, 0], [2, 1], [1, 1], [1, 2], [0, 2]], dtype=float)
    hull = convex_hull(ell)
    assert {tuple(v) for v in hull} == {(0, 0), (2, 0), (2, 1), (1, 2), (0, 2)}
    assert signed_area(hull) == pytest.approx(3.5)


def test_collinear_points_on_an_edge_are_dropped():
    pts = np.array([[0, 0], [1, 0], [2, 0], [2, 2], [0, 2], [0, 1]], dtype=float)
    assert len(convex_hull(pts)) == 4


@pytest.mark.parametrize(
    "pts, reason",
    [
        ([[0, 0], [1, 1]], "fewer than 3 distinct"),
        ([[0, 0], [1, 1], [0, 0], [1, 1]], "fewer than 3 distinct"),
        ([[0, 0], [1, 1], [2, 2], [5, 5]], "collinear"),
        ([[0, 0], [1, 1e-17], [2, 0]], "collinear"),
    ],
)
def test_degenerate_input_raises_naming_it(pts, reason):
    with pytest.raises(InvalidInputError, match=reason) as info:
        convex_hull(np.array(pts, dtype=float), "obstacle 7")
    assert "obstacle 7" in str(info.value)


def test_signed_area_sign_follows_winding():
    sq = np.array([[0, 0], [3, 0], [3, 2], [0, 2]], dtype=float)
    assert signed_area(sq) == 6.0
    assert signed_area(sq[::-1]) == -6.0


@pytest.mark.parametrize("offset", [1e7, 5e8, -3e9])
@given(int_points.filter(_non_collinear))
def test_far_from_zero_hull_is_still_right(offset, pts):
    """Far-off coordinates (UTM northings, say) must not cost the area's sign or the hull."""
    small = np.array(pts, dtype=float) * 0.01  # a polygon a fraction of a unit across
    far = small + offset  # rounded to the far coordinates' precision
    hull = convex_hull(far)
    assert signed_area(hull) > 0
    near = convex_hull(far - offset)  # the same points, exactly (Sterbenz), near zero
    assert signed_area(hull) == pytest.approx(signed_area(near), rel=1e-6)
    n = len(hull)
    local = hull - offset
    for i in range(n):
        assert _cross(local[i], local[(i + 1) % n], local[(i + 2) % n]) > 0
