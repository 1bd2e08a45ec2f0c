"""GeoEnvironment3D: zones between their limits, buildings with heights, geodesic clearance."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from pyproj import Geod

from igpath import InvalidInputError
from igpath.io.geoenv import GeoEnvironment
from igpath.io.geojson import parse_geojson
from igpath.options import ObstacleModel
from igpath.threed.geo import GeoEnvironment3D, zone_limits

GEOD = Geod(ellps="WGS84")
# About 450 m east-west by 4.4 km north-south at the equator: a long wall across the way.
WALL = [[[0.002, -0.02], [0.006, -0.02], [0.006, 0.02], [0.002, 0.02], [0.002, -0.02]]]
START, GOAL = (-0.002, 0.0), (0.010, 0.0)


def scenario(props):
    return parse_geojson({"type": "FeatureCollection", "features": [
        {"type": "Feature", "properties": props,
         "geometry": {"type": "Polygon", "coordinates": WALL}}]})


@pytest.mark.parametrize("props, limits", [
    ({}, (-math.inf, math.inf)),
    ({"height_m": 40}, (-math.inf, 40.0)),
    ({"lower_m": 50, "upper_m": 120}, (50.0, 120.0)),
    ({"lower_m": 50}, (50.0, math.inf)),
    ({"upper_m": 90, "name": "CTR"}, (-math.inf, 90.0)),
])
def test_zone_limits(props, limits):
    assert zone_limits(scenario(props).zones[0]) == limits


@pytest.mark.parametrize("props, message", [
    ({"height_m": 40, "upper_m": 50}, "feature 0: give height_m .* not both"),
    ({"lower_m": 90, "upper_m": 50}, r"feature 0: lower_m \(90\) must be below upper_m \(50\)"),
    ({"height_m": "tall"}, "feature 0: height_m: expected a number"),
    ({"height_m": 0}, "feature 0: height_m must be > 0"),
    ({"lower_m": 1e400}, "feature 0: lower_m"),
])
def test_bad_zone_limits_name_the_feature(props, message):
    with pytest.raises(InvalidInputError, match=message):
        GeoEnvironment3D(scenario(props), 10.0, start=START, goal=GOAL)


def geodesic_gap(lonlat_a, lonlat_b, ring, n=60):
    """Smallest geodesic distance from the geodesic a-b (sampled) to the ring's edges."""
    leg = np.array([lonlat_a, *GEOD.npts(*lonlat_a, *lonlat_b, n), lonlat_b])
    closed = np.vstack([ring, ring[:1]])
    edge = np.concatenate([p + np.linspace(0, 1, 400)[:, None] * (q - p)
                           for p, q in zip(closed[:-1], closed[1:], strict=True)])
    best = math.inf
    for lon, lat in leg:
        _, _, d = GEOD.inv(np.full(len(edge), lon), np.full(len(edge), lat), edge[:, 0],
                           edge[:, 1])
        best = min(best, float(d.min()))
    return best


@pytest.mark.parametrize("climb_cost, over", [(0.5, True), (100.0, False)])
def test_a_building_is_climbed_over_or_flown_around(climb_cost, over):
    genv = GeoEnvironment3D(scenario({"height_m": 40, "name": "tower"}), 10.0, start=START,
                            goal=GOAL, altitude=20, band=(0, 150), vertical_clearance=5)
    res = genv.plan("layered", climb_cost=climb_cost, descent_cost=climb_cost)
    assert res.success, res.result.message
    assert len(res.lonlat) == len(res.altitudes_m) == len(res.result.path)
    assert np.array_equal(res.lonlat[0], START) and np.array_equal(res.lonlat[-1], GOAL)
    assert (res.altitudes_m.max() >= 45) == over
    ring = np.array(WALL[0][:-1], float)
    for k in range(len(res.lonlat) - 1):
        z = res.altitudes_m[k]
        if z == res.altitudes_m[k + 1] and z < 45:  # a leg the building is met at
            assert geodesic_gap(res.lonlat[k], res.lonlat[k + 1], ring) >= 10.0 * (1 - 1e-6)
    if not over:
        assert res.clearance_m >= 10.0


def test_ends_under_a_zone_are_fine_inside_it_are_refused():
    sc = scenario({"lower_m": 100, "upper_m": 300, "name": "TMA"})
    under = GeoEnvironment3D(sc, 10.0, start=(0.004, 0.0), goal=GOAL, altitude=60)
    assert under.plan().success
    with pytest.raises(InvalidInputError, match=r"start \(0.004, 0\) at 150 m lies inside "
                                                r"no-fly zone feature 0 \('TMA'\)"):
        GeoEnvironment3D(sc, 10.0, start=(0.004, 0.0), goal=GOAL, altitude=150)
    # 5 m under the floor, within β = 10 m of it: left straight down to 90 m, and said.
    drifted = GeoEnvironment3D(sc, 10.0, start=(0.004, 0.0), goal=GOAL, altitude=95,
                               band=(0, 200), goal_altitude=60)
    res = drifted.plan()
    assert res.success, res.result.message
    assert res.altitudes_m[:2].tolist() == [95.0, 90.0]
    assert np.array_equal(res.lonlat[1], res.lonlat[0])
    assert "start lay within the clearance" in res.result.message
    assert "vertical 5" in res.result.message
    assert res.clearance_m == 0.0  # straight under the zone: no horizontal distance kept
    with pytest.raises(InvalidInputError, match="start: altitude 60 lies outside the band"):
        GeoEnvironment3D(sc, 10.0, start=START, goal=GOAL, altitude=60, band=(100, 200))


def test_single_level_with_igp():
    genv = GeoEnvironment3D(scenario({"height_m": 40}), 10.0, start=START, goal=GOAL,
                            altitude=20, band=(0, 150))
    res = genv.plan("igp", climb_cost=0.1, descent_cost=0.1, model="hull")  # the paper's
    assert res.success and res.result.stats["cruise"] == pytest.approx(50.0)  # 40 + β (10)


# A U-shaped zone up to 120 m, open to the north: about 670 m wide, its notch 220 m wide.
U_RING = [[0.0, 0.0], [0.006, 0.0], [0.006, 0.006], [0.004, 0.006], [0.004, 0.002],
          [0.002, 0.002], [0.002, 0.006], [0.0, 0.006], [0.0, 0.0]]


def u_scenario():
    return parse_geojson({"type": "FeatureCollection", "features": [
        {"type": "Feature", "properties": {"upper_m": 120, "name": "U"},
         "geometry": {"type": "Polygon", "coordinates": [U_RING]}}]})


def test_a_start_in_a_u_zones_notch_plans_by_default_and_not_in_the_hull_model():
    notch, goal = (0.003, 0.005), (0.003, -0.004)
    genv = GeoEnvironment3D(u_scenario(), 20.0, start=notch, goal=goal, altitude=60,
                            band=(0, 100))
    assert genv.model.value == "polygon"
    res = genv.plan()
    assert res.success, res.result.message
    assert res.clearance_m >= 20.0
    # Out of the notch to the north and around the U, at 60 m (under its 120 m ceiling).
    assert set(res.altitudes_m.tolist()) == {60.0}
    assert max(lat for _, lat in res.lonlat) > 0.006
    u = shapely.Polygon(U_RING)
    for a, b in zip(res.lonlat[:-1], res.lonlat[1:], strict=True):
        assert not shapely.LineString([a, b]).intersects(u)
        assert geodesic_gap(a, b, np.array(U_RING[:-1], float)) >= 20.0 * (1 - 1e-6)
    with pytest.raises(InvalidInputError, match=r"lies inside the convex cover of no-fly zone "
                                                r"feature 0 \('U'\)"):
        GeoEnvironment3D(u_scenario(), 20.0, start=notch, goal=goal, altitude=60,
                         band=(0, 100), model="hull")
    with pytest.raises(InvalidInputError, match="model: method 'igp' supports only 'hull'"):
        genv.plan("igp")


def test_a_drone_beside_a_zone_within_its_clearance_is_led_out_sideways():
    # 10 m west of the U (clearance 20 m) at 60 m: out by the shortest way, westwards.
    start = (-0.00009, 0.003)
    genv = GeoEnvironment3D(u_scenario(), 20.0, start=start, goal=(-0.003, 0.003),
                            altitude=60, band=(0, 100))
    res = genv.plan()
    assert res.success, res.result.message
    assert "start lay within the clearance of no-fly zone feature 0 ('U')" in res.result.message
    assert res.result.stats["reduced_clearance_start_m"] == pytest.approx(10.0, abs=0.2)
    assert res.lonlat[1][0] < start[0] and res.altitudes_m[1] == 60.0


@pytest.mark.parametrize("model", ["polygon", "hull"])
def test_a_start_within_a_zones_own_larger_clearance_is_led_out_as_in_2d(model):
    # The U asks 60 m (its clearance_m), the rest 20 m: 30 m west of it, the start lies in
    # the 40 m by which the U's prism is grown beyond α, not in the U.
    sc = parse_geojson({"type": "FeatureCollection", "features": [
        {"type": "Feature", "properties": {"upper_m": 120, "name": "U", "clearance_m": 60},
         "geometry": {"type": "Polygon", "coordinates": [U_RING]}},
        {"type": "Feature", "properties": {"name": "far"}, "geometry": {"type": "Polygon",
         "coordinates": [[[0.01, 0.01], [0.011, 0.01], [0.011, 0.011], [0.01, 0.01]]]}}]})
    start, goal = (-0.00027, 0.003), (-0.003, 0.003)
    genv = GeoEnvironment3D(sc, 20.0, start=start, goal=goal, altitude=60, band=(0, 100),
                            model=model)
    res = genv.plan()
    assert res.success, res.result.message
    assert "start lay within the clearance of no-fly zone feature 0 ('U')" in res.result.message
    assert res.result.stats["reduced_clearance_start_m"] == pytest.approx(30.0, abs=0.5)
    assert set(res.altitudes_m.tolist()) == {60.0} and res.lonlat[1][0] < start[0]
    ring = np.array(U_RING[:-1], float)
    u = shapely.Polygon(U_RING)
    for k, (a, b) in enumerate(zip(res.lonlat[:-1], res.lonlat[1:], strict=True)):
        assert not shapely.LineString([a, b]).intersects(u)
        if k > 0:  # beyond the way out, the U's own 60 m
            assert geodesic_gap(a, b, ring) >= 60.0 * (1 - 1e-6)
    # The route's bound holds for the way too, as in 2-D: what the way keeps, not 60 m.
    assert res.clearance_m == res.zone_clearance_m[0] == \
        res.result.stats["reduced_clearance_start_m"]
    # The same start in 2-D is led out the same way, to the same point.
    flat = GeoEnvironment(sc, 20.0, start=start, goal=goal).plan("visgraph", model=model)
    assert flat.success
    assert res.lonlat[1] == pytest.approx(flat.lonlat[1], abs=1e-9)
    with pytest.raises(InvalidInputError, match="lies inside no-fly zone feature 0"):
        GeoEnvironment3D(sc, 20.0, start=(0.001, 0.003), goal=goal, altitude=60,
                         band=(0, 100), model=model)


@pytest.mark.parametrize("model", ["polygon", "hull"])
def test_for_ends_shares_the_zones_and_equals_an_environment_for_those_ends(model):
    sc = scenario({"height_m": 40})
    box = [(-0.004, -0.01), (-0.004, 0.01), (0.012, -0.01), (0.012, 0.01)]
    base = GeoEnvironment3D(sc, 10.0, start=START, goal=GOAL, altitude=60, extent=box,
                            model=model)
    for (s, zs), (g, zg) in [((START, 20.0), (GOAL, 30.0)), ((GOAL, 60.0), (START, 10.0)),
                             (((-0.003, 0.005), 25.0), ((0.011, -0.004), 25.0))]:
        shared = base.for_ends(s, g, start_altitude=zs, goal_altitude=zg)
        own = GeoEnvironment3D(sc, 10.0, start=s, goal=g, start_altitude=zs, goal_altitude=zg,
                               extent=box, model=model)
        a, b = shared.plan(), own.plan()
        assert a.success and a.result.cost == b.result.cost
        np.testing.assert_array_equal(a.lonlat, b.lonlat)
        np.testing.assert_array_equal(a.altitudes_m, b.altitudes_m)
        assert shared.environment(shared.model) is base.environment(base.model)
    with pytest.raises(InvalidInputError, match=r"start \(0.004, 0\) at 20 m lies inside "
                                                r"no-fly zone feature 0"):
        base.for_ends((0.004, 0.0), GOAL, start_altitude=20.0)
    assert base.for_ends((0.004, 0.0), GOAL, start_altitude=55.0).plan().success  # above it


def test_views_of_a_hull_environment_share_the_exact_model_built_by_one():
    sc = scenario({"height_m": 40})
    box = [(-0.004, -0.01), (-0.004, 0.01), (0.012, -0.01), (0.012, 0.01)]
    base = GeoEnvironment3D(sc, 10.0, start=START, goal=GOAL, altitude=20, extent=box,
                            model="hull")
    first = base.for_ends(START, GOAL, start_altitude=20.0, goal_altitude=30.0)
    assert first.plan(model="polygon").success
    second = base.for_ends(GOAL, START)
    assert second.environment(ObstacleModel.POLYGON) is first.environment(ObstacleModel.POLYGON)
