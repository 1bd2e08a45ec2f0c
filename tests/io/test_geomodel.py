"""The zones per obstacle model: exact shapes inside their covers, growth kept, holes free."""

import numpy as np
import pytest
import shapely
from _zones import zone_collection
from hypothesis import given, settings
from hypothesis import strategies as st

from igpath import InvalidInputError, ObstacleModel
from igpath.io.geoenv import GeoEnvironment

POLY, HULL = ObstacleModel.POLYGON, ObstacleModel.HULL


def _scenario(zones, start=(-0.03, 0.0), goal=(0.03, 0.0)):
    return zone_collection(zones, start, goal)


def _closed(points):
    return [list(map(float, p)) for p in points] + [list(map(float, points[0]))]


# A star-shaped (so simple) ring around a centre: concave for most draws.
@st.composite
def _star(draw, centre):
    n = draw(st.integers(5, 9))
    radii = draw(st.lists(st.floats(0.002, 0.006), min_size=n, max_size=n))
    angles = np.sort(np.array(draw(st.permutations(range(32)))[:n])) * (2 * np.pi / 32)
    return [(centre[0] + r * np.cos(a), centre[1] + r * np.sin(a))
            for r, a in zip(radii, angles, strict=True)]


@settings(max_examples=15)
@given(_star((0.0, 0.0)), _star((0.015, 0.004)), st.floats(0.0, 80.0))
def test_exact_shapes_lie_inside_their_covers(a, b, clearance):
    sc = _scenario([([_closed(a)], {"clearance_m": 40.0}), ([_closed(b)], {})])
    genv = GeoEnvironment(sc, clearance)
    exact, cover = genv.zone_model(POLY), genv.zone_model(HULL)
    for z in range(2):
        # The hull of the same projected pieces holds the exact shape (a metre of slack for
        # GEOS's predicates on nearly shared edges is far more than needed).
        assert shapely.buffer(cover.zone_geoms[z], 1e-6).covers(exact.zone_geoms[z])
        assert exact.bulge[z] == pytest.approx(cover.bulge[z])  # no holes: same edges
    # The planning obstacles keep each zone's own clearance from its exact shape, alpha more.
    ws = exact.env.workspace
    alpha = exact.env.clearance
    grown = ws.grown_covers(POLY)
    for z, geom in enumerate(exact.zone_geoms):
        local = shapely.transform(geom, lambda xy: xy - ws.origin)
        need = exact.map_clearance[z]
        for part in grown.geoms:
            if shapely.intersects(part, local):
                assert shapely.distance(part.exterior, local) >= need * (1 - 1e-9)
        assert need >= alpha


def test_a_zone_grown_to_its_own_clearance_keeps_it_from_its_exact_shape():
    u_shape = _closed([(0, 0), (0.01, 0), (0.01, 0.01), (0.008, 0.01), (0.008, 0.002),
                       (0.002, 0.002), (0.002, 0.01), (0, 0.01)])
    box = _closed([(0.02, 0), (0.025, 0), (0.025, 0.005), (0.02, 0.005)])
    genv = GeoEnvironment(_scenario([([u_shape], {"clearance_m": 100.0}), ([box], {})]), 10.0)
    zm = genv.zone_model(POLY)
    extra = zm.map_clearance[0] - zm.env.clearance
    assert extra > 89.0
    grown_u = zm.env.input_polygons[0]
    assert shapely.distance(shapely.boundary(grown_u), zm.zone_geoms[0]) >= extra * (1 - 1e-9)
    # The notch (0.6 km wide) stays open at 100 m: the grown U is still concave.
    assert shapely.area(shapely.convex_hull(grown_u)) > 1.2 * shapely.area(grown_u)
    assert zm.part_zone == [0, 1] and zm.zone_set.sources == ((0,), (1,))
    assert genv.merged_zones(POLY) == []


def test_holes_count_towards_the_bulge_and_stay_free():
    outer = _closed([(-0.05, -0.05), (0.05, -0.05), (0.05, 0.05), (-0.05, 0.05)])
    hole = _closed([(-0.04, -0.04), (0.04, -0.04), (0.04, 0.04), (-0.04, 0.04)])
    sc = _scenario([([outer, hole], {})], start=(-0.01, 0.0), goal=(0.01, 0.0))
    genv = GeoEnvironment(sc, 20.0)
    exact = genv.zone_model(POLY)
    assert len(exact.zone_geoms[0].interiors) == 1
    assert exact.bulge[0] >= genv.zone_model(HULL).bulge[0]
    assert genv.plan().success


def test_a_ring_folding_onto_itself_has_no_exact_shape():
    # East, north, and back the same way: no area at all once repaired (each edge is split
    # alike both ways), although its points span a triangle (its convex cover).
    fold = _closed([(0, 0), (0.01, 0), (0.01, 0.01), (0.01, 0)])
    genv = GeoEnvironment(_scenario([([fold], {"name": "F"})], start=(-0.03, 0.02)), 5.0)
    with pytest.raises(InvalidInputError, match=r"feature 0 \('F'\): zero area"):
        genv.zone_model(POLY)
    assert genv.plan("igp", model="hull").success  # its cover is a triangle: flown around


def test_the_model_defaults_to_exact_shapes_where_the_method_has_them():
    genv = GeoEnvironment(_scenario([]), 10.0)
    assert genv.model_for("polyanya") is POLY and genv.model_for("visgraph") is POLY
    assert genv.model_for("igp") is HULL and genv.model_for("traditional") is HULL
    assert genv.model_for("polyanya", "hull") is HULL
    with pytest.raises(InvalidInputError, match="model"):
        genv.model_for("polyanya", "convex")
    with pytest.raises(InvalidInputError, match="method"):
        genv.model_for("nope")
