"""inflate_convex: every point outside the grown polygon keeps at least α from the original."""

import math

import numpy as np
import pytest
import shapely
from hypothesis import given
from hypothesis import strategies as st

from igpath.geometry.hull import convex_hull, signed_area
from igpath.geometry.inflation import inflate_convex, inflate_polygon


@st.composite
def convex_polygons(draw):
    """Random convex polygons, from round to thin slivers with sharp corners."""
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    n = draw(st.integers(3, 12))
    scale = draw(st.sampled_from([0.01, 1.0, 30.0]))
    stretch = draw(st.sampled_from([1.0, 0.2, 0.02]))
    pts = rng.normal(size=(n, 2)) * [scale, scale * stretch]
    theta = rng.uniform(0, 2 * math.pi)
    rot = np.array([[math.cos(theta), -math.sin(theta)], [math.sin(theta), math.cos(theta)]])
    pts = pts @ rot.T + rng.uniform(-50, 50, 2)
    try:
        return convex_hull(pts)
    except ValueError:
        from hypothesis import reject

        reject()


alphas = st.sampled_from([0.001, 0.1, 0.5, 2.0, 25.0])


@given(convex_polygons(), alphas, st.integers(1, 6))
def test_boundary_keeps_clearance(ring, alpha, arcs):
    grown = inflate_convex(ring, alpha, arcs)
    original = shapely.Polygon(ring)
    boundary = shapely.Polygon(grown).exterior
    # the nearest point of the grown boundary is still α away (relative rounding only)
    assert boundary.distance(original) >= alpha * (1 - 1e-9)


@given(convex_polygons(), alphas, st.integers(1, 6))
def test_contains_the_disc_offset(ring, alpha, arcs):
    grown = shapely.Polygon(inflate_convex(ring, alpha, arcs))
    assert grown.is_valid
    # buffer puts its arc vertices on the circle, so its polygon is inside the true offset
    offset = shapely.Polygon(ring).buffer(alpha * (1 - 1e-9), quad_segs=16)
    assert grown.buffer(1e-9 * alpha).contains(offset)


@given(convex_polygons(), alphas, st.integers(1, 6))
def test_convex_ccw_and_tight(ring, alpha, arcs):
    grown = inflate_convex(ring, alpha, arcs)
    assert grown.shape[1] == 2 and grown.dtype == np.float64
    assert signed_area(grown) > 0
    poly = shapely.Polygon(grown)
    assert poly.convex_hull.area == pytest.approx(poly.area, rel=1e-9)
    # not grown more than the corner cut allows: every vertex within α / cos(π / (4 arcs))
    original = shapely.Polygon(ring)
    worst = max(original.distance(shapely.Point(v)) for v in grown)
    assert worst <= alpha / math.cos(math.pi / (4 * arcs)) * (1 + 1e-6)


def test_more_arc_segments_hug_the_offset_closer():
    square = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=float)
    areas = [shapely.Polygon(inflate_convex(square, 1.0, k)).area for k in (1, 2, 4, 8)]
    assert areas == sorted(areas, reverse=True)
    exact = 1 + 4 * 1.0 + math.pi  # square + edge strips + a full disc
    assert areas[-1] == pytest.approx(exact, rel=1e-2)
    assert all(a > exact for a in areas)


def test_zero_clearance_is_the_polygon_itself():
    tri = np.array([[0, 0], [2, 0], [1, 1]], dtype=float)
    assert np.array_equal(inflate_convex(tri, 0.0), tri)


def test_square_example_edges_at_exactly_alpha():
    square = np.array([[0, 0], [2, 0], [2, 2], [0, 2]], dtype=float)
    grown = shapely.Polygon(inflate_convex(square, 0.5))
    assert grown.exterior.distance(shapely.Polygon(square)) == pytest.approx(0.5, rel=1e-8)
    assert grown.bounds == pytest.approx((-0.5, -0.5, 2.5, 2.5), rel=1e-8)


@pytest.mark.parametrize("quad_segs", [1, 2, 4, 8])
@pytest.mark.parametrize("clearance", [0.05, 0.5, 3.0])
def test_inflate_polygon_keeps_the_clearance_around_concave_shapes_and_holes(quad_segs,
                                                                            clearance):
    from igpath.geometry.inflation import inflate_polygon

    ring = shapely.box(0, 0, 10, 10).difference(shapely.box(2, 2, 8, 8))
    notch = shapely.Polygon([(12, 0), (20, 0), (20, 8), (17, 8), (17, 3), (15, 3), (15, 8),
                             (12, 8)])
    union = shapely.union_all([ring, notch])
    grown = inflate_polygon(union, clearance, quad_segs)
    assert shapely.distance(grown.boundary, union) >= clearance
    # It holds the true offset (a fine buffer lies inside it, chords and all).
    fine = shapely.buffer(union, clearance * (1 - 1e-6), quad_segs=64)
    assert shapely.difference(fine, grown).area <= 1e-9 * fine.area


# A 50 m sliver, 1e-7 m wide at its base, at UTM-sized coordinates: GEOS's mitre join breaks
# down at its tip (the grown boundary touches it), so the growth falls back to rounded corners.
NEEDLE = [(3999999.999999975, 4000000.0000000433), (3999999.676794919, 4000000.159807621),
          (3999999.890192379, 3999999.590192379), (4000000.000000025, 3999999.9999999567),
          (4000043.301270189, 4000025.0)]


def test_a_needle_far_from_the_origin_is_still_grown_by_the_clearance():
    needle = shapely.Polygon(NEEDLE)
    mitred = shapely.buffer(needle, 0.001 * (1 + 1e-9), join_style="mitre", mitre_limit=1.0)
    assert shapely.distance(mitred.boundary, needle) < 0.001  # the breakdown this is about
    grown = inflate_polygon(needle, 0.001)
    assert shapely.distance(grown.boundary, needle) >= 0.001
    assert grown.contains(needle)


def test_a_needle_far_from_the_origin_plans_in_the_polygon_model():
    import igpath

    env = igpath.Environment([[(0, 0), (1, 0), (0, 1)], NEEDLE], clearance=0.001)
    start, goal = (3999990.0, 3999990.0), (4000060.0, 4000020.0)
    lengths = []
    for method in ("visgraph", "polyanya"):
        res = env.plan(start, goal, method, model="polygon")
        assert res.success and res.min_clearance >= 0.001 * (1 - 1e-7)
        assert shapely.distance(shapely.LineString(res.path), shapely.Polygon(NEEDLE)) >= \
            0.001 * (1 - 1e-6)
        lengths.append(res.length)
    assert lengths[0] == pytest.approx(lengths[1], rel=1e-9)


#: A C-shaped wall (scale 1e-3) whose slit, 8.1e-5 wide, closes when grown by 1e-4: GEOS's
#: mitre join filled the closed-off cavity here (found by the contract suite in CI).
C_SLIT = [[0.009348672513996747, 0.005813138608064009],
          [0.014186861391935993, 0.010651327486003254],
          [0.012447732263607679, 0.012390456614331568],
          [0.012094178873014404, 0.012036903223738295],
          [0.013479754610749444, 0.010651327486003254],
          [0.009348672513996747, 0.006520245389250556],
          [0.006520245389250556, 0.009348672513996747],
          [0.010651327486003254, 0.013479754610749444],
          [0.012036903223738295, 0.012094178873014404],
          [0.01239045661433157, 0.012447732263607679],
          [0.010651327486003254, 0.014186861391935993],
          [0.005813138608064009, 0.009348672513996747]]


def test_growth_keeps_the_cavity_a_closing_slit_encloses():
    wall = shapely.Polygon(C_SLIT)
    grown = inflate_polygon(wall, 1e-4)
    inside = shapely.Point(0.01, 0.01)  # 2e-3 from the wall, in the cavity
    assert not grown.contains(inside)
    assert shapely.distance(grown.boundary, wall) >= 1e-4
    exact = wall.buffer(1e-4, quad_segs=64)  # the true offset, nearly: about the same area
    assert grown.area <= exact.area * 1.05 and not exact.contains(inside)


def test_growth_of_an_l_keeps_its_tangent_corners():
    ell = shapely.Polygon([(0, 0), (2, 0), (2, 1), (1, 1), (1, 2), (0, 2)])
    grown = inflate_polygon(ell, 0.1)
    assert len(shapely.get_parts(grown)) == 1
    assert shapely.get_num_coordinates(grown) == 12  # 11 vertices, closed: not rounded
