import math
import re
from pathlib import Path

import matplotlib
import numpy as np
import pytest
import shapely
from _zones import zone_collection
from pyproj import Geod

from igpath import InvalidInputError
from igpath.io.geoenv import GeoEnvironment
from igpath.io.geojson import parse_geojson, read_geojson
from igpath.io.projection import LocalProjection

matplotlib.use("Agg")

GEOD = Geod(ellps="WGS84")
EXAMPLE = Path(__file__).parents[2] / "examples" / "heathrow-illustrative.geojson"
STEP = 0.5  # metres between samples of the route and of the zone edges


def _ring_samples(ring):
    """Sample a lon/lat-straight closed ring (RFC 7946 edges) every ~STEP metres."""
    closed = np.vstack([ring, ring[:1]])
    out = []
    for p, q in zip(closed[:-1], closed[1:], strict=True):
        _, _, length = GEOD.inv(*p, *q)
        n = max(1, math.ceil(length / STEP))
        t = np.arange(n)[:, None] / n
        out.append(p + t * (q - p))
    return np.concatenate(out)


def _route_samples(route, near):
    """Sample the route flown as geodesics: every 40 m, then every STEP where ``near`` says."""
    out = []
    for a, b in zip(route[:-1], route[1:], strict=True):
        az, _, length = GEOD.inv(*a, *b)
        coarse = np.append(np.arange(0.0, length, 40.0), length)
        lon, lat, _ = GEOD.fwd(np.full(len(coarse), a[0]), np.full(len(coarse), a[1]),
                               np.full(len(coarse), az), coarse)
        keep = near(np.column_stack([lon, lat]))
        for d in coarse[keep]:
            fine = np.clip(np.arange(d - 20.0, d + 20.0 + STEP, STEP), 0.0, length)
            flon, flat, _ = GEOD.fwd(np.full(len(fine), a[0]), np.full(len(fine), a[1]),
                                     np.full(len(fine), az), fine)
            out.append(np.column_stack([flon, flat]))
        out.append(np.column_stack([lon, lat]))
    return np.concatenate(out)


def geodesic_clearance(genv, route, zone_index):
    """The smallest geodesic distance from the flown route to a zone, and whether it enters."""
    zone = genv.zones[zone_index]
    c = genv.zone_clearance[zone_index]
    reach = c * 1.01 + 1.0  # farther than this counts as "clear" (inf)
    holes = [h for hs in zone.holes for h in hs]
    edges = np.concatenate([_ring_samples(r) for r in zone.rings + holes])
    edges_xy = genv.projection.forward(edges)
    hull = shapely.MultiPoint(edges_xy).convex_hull

    def near(lonlat):
        return shapely.distance(shapely.points(genv.projection.forward(lonlat)), hull) < reach + 40

    samples = _route_samples(route, near)
    inside = shapely.MultiPolygon([shapely.Polygon(r, zone.holes[k] if zone.holes else None)
                                   for k, r in enumerate(zone.rings)])
    enters = bool(shapely.contains(inside, shapely.points(samples)).any())
    tree = shapely.STRtree(shapely.points(edges_xy))
    r_idx, e_idx = tree.query(shapely.points(genv.projection.forward(samples)),
                              predicate="dwithin", distance=reach)
    if len(r_idx) == 0:
        return math.inf, enters
    _, _, dist = GEOD.inv(samples[r_idx, 0], samples[r_idx, 1], edges[e_idx, 0], edges[e_idx, 1])
    return float(np.min(dist)), enters


def _check_guarantee(genv, res):
    assert res.success, res.result.message
    # sampling both curves every STEP metres overstates a distance d by at most STEP²/(4d)
    for z in range(len(genv.zones)):
        c = genv.zone_clearance[z]
        measured, enters = geodesic_clearance(genv, res.lonlat, z)
        assert not enters
        assert measured - STEP**2 / (4 * max(c, 1.0)) >= c, (z, measured, c)
        assert res.zone_clearance_m[z] >= c
        assert measured >= res.zone_clearance_m[z] - 1e-3  # the reported bound is a bound


#: The paper's planner on the paper's model, and the default: polyanya on the exact shapes.
MODELS = [("igp", "hull"), ("polyanya", "polygon")]


@pytest.mark.parametrize("method, model", MODELS + [("visgraph", "polygon")])
def test_example_keeps_every_zones_clearance_geodesically(method, model):
    sc = read_geojson(EXAMPLE)
    genv = GeoEnvironment(sc, 30.0)
    res = genv.plan(method, model=model)
    assert res.model.value == model and res.result.method == method
    assert {genv.zone_clearance[i] for i in range(len(sc.zones))} == {30.0, 60.0, 100.0}
    _check_guarantee(genv, res)
    assert res.lonlat[0].tolist() == sc.start.tolist()
    assert res.lonlat[-1].tolist() == sc.goal.tolist()


def _square(lon, lat, half_deg):
    return [[[lon - half_deg, lat - half_deg / 2], [lon + half_deg, lat - half_deg / 2],
             [lon + half_deg, lat + half_deg / 2], [lon - half_deg, lat + half_deg / 2],
             [lon - half_deg, lat - half_deg / 2]]]


_collection = zone_collection


def _strip(west, east, lat, half_lat):
    return [[[west, lat - half_lat], [east, lat - half_lat], [east, lat + half_lat],
             [west, lat + half_lat], [west, lat - half_lat]]]


def _wide_scenario():
    # A 17 km strip ~180 km west of the centre (a far zone east sets the centre) at 60° N:
    # the route wraps around it, and there the
    # projection stretches north-south distances by ~1.4e-4, i.e. 8 cm of 600 m.
    return _collection([(_strip(-3.45, -3.15, 60.1, 0.003), {"clearance_m": 600}),
                        (_square(3.3, 60.1, 0.02), {})], (-3.6, 60.1), (-3.0, 60.1))


@pytest.mark.parametrize("method, model", MODELS)
def test_wide_scenario_where_the_projection_scale_matters(method, model):
    genv = GeoEnvironment(_wide_scenario(), 150.0)
    assert genv.scale > 1 + 1e-4
    res = genv.plan(method, model=model)
    _check_guarantee(genv, res)
    # The route is tight there: 1 cm allowance, ~1.5 cm for the edges' curvature (hull: two
    # tangent edges per right-angle corner); the polygon model cuts a corner by one tangent
    # edge, whose ends lie up to 1 / cos(22.5°) farther out.
    tight = 600.05 if model == "hull" else 600 / math.cos(math.pi / 8) + 0.05
    assert geodesic_clearance(genv, res.lonlat, 0)[0] < tight


def test_the_geodesic_check_catches_a_missing_scale_factor(monkeypatch):
    # Planned as if the projection had no distortion, the same route falls short.
    monkeypatch.setattr(LocalProjection, "max_scale", lambda self, radius, azimuths=72: 1.0)
    # The hull model's tangent growth is tight enough to see the 8 cm.
    genv = GeoEnvironment(_wide_scenario(), 150.0)
    res = genv.plan("igp", model="hull")
    measured, _ = geodesic_clearance(genv, res.lonlat, 0)
    assert measured < 600.0 - 0.04


@pytest.mark.parametrize("method, model", MODELS)
def test_long_legs_are_split_onto_the_planned_segment(method, model):
    sc = _collection([(_square(0.0, 60.0, 0.01), {})], (-2.0, 60.5), (2.0, 60.5))
    genv = GeoEnvironment(sc, 50.0)
    res = genv.plan(method, model=model)
    assert res.success
    path = res.result.path
    assert len(path) > 2  # one 220 km leg, split so its geodesic stays on the segment
    direction = (path[-1] - path[0]) / np.linalg.norm(path[-1] - path[0])
    offsets = (path - path[0]) @ np.array([-direction[1], direction[0]])
    assert np.abs(offsets).max() < 1e-6
    _check_guarantee(genv, res)


@pytest.mark.parametrize("method, model", MODELS)
def test_per_zone_clearance_overrides_the_global_one(method, model):
    # Two zones 100 m apart (east-west) at the equator; the route runs north between them.
    half = 0.001
    gap = 100.0 / 111_320.0
    west = [[[-gap / 2 - 2 * half, -half], [-gap / 2, -half], [-gap / 2, half],
             [-gap / 2 - 2 * half, half], [-gap / 2 - 2 * half, -half]]]
    east = [[[x + gap + 2 * half, y] for x, y in west[0]]]
    start, goal = (0.0, -0.004), (0.0, 0.004)
    tight = _collection([(west, {"clearance_m": 20}), (east, {"clearance_m": 20})], start, goal)
    res = GeoEnvironment(tight, 80.0).plan(method, model=model)
    assert len(res.lonlat) == 2  # 20 m each side fits the 100 m gap: straight through
    loose = _collection([(west, {}), (east, {})], start, goal)
    genv = GeoEnvironment(loose, 80.0)
    res_loose = genv.plan(method, model=model)
    assert res_loose.result.length > res.result.length + 100  # 80 m each side does not
    _check_guarantee(genv, res_loose)


@pytest.mark.parametrize("method, model", MODELS)
def test_zero_clearance_still_stays_out(method, model):
    sc = _collection([(_square(0.0, 45.0, 0.01), {})], (-0.02, 45.0), (0.02, 45.0))
    genv = GeoEnvironment(sc, 0.0)
    res = genv.plan(method, model=model)
    measured, enters = geodesic_clearance(genv, res.lonlat, 0)
    assert res.success and not enters and measured > 0


def test_endpoint_errors_name_the_zone():
    sc = _collection([(_square(0.0, 0.0, 0.01), {"name": "A", "clearance_m": 50})],
                     (-0.02, 0.0), (0.02, 0.0))
    with pytest.raises(InvalidInputError, match=r"start \(0, 0\) lies inside no-fly zone "
                                                r"feature 0 \('A'\)"):
        GeoEnvironment(sc, 10.0, start=(0.0, 0.0))
    with pytest.raises(InvalidInputError, match=r"goal \(0.01, 0.005\) lies inside no-fly "
                                                r"zone feature 0 \('A'\)"):
        GeoEnvironment(sc, 10.0, goal=(0.01, 0.005))  # on the edge is inside: not a margin
    sc.start = None
    with pytest.raises(InvalidInputError, match="no start: give a Point feature with property "
                                                "role 'start', or --start LON,LAT"):
        GeoEnvironment(sc, 10.0)
    with pytest.raises(InvalidInputError, match="safety: geographic scenarios use 'inflate'"):
        GeoEnvironment(sc, 10.0, start=(-0.02, 0.0), safety="paper")
    with pytest.raises(InvalidInputError, match="clearance: must be >= 0"):
        GeoEnvironment(sc, -1.0, start=(-0.02, 0.0))
    with pytest.raises(InvalidInputError, match="start: latitude 100"):
        GeoEnvironment(sc, 1.0, start=(0.0, 100.0))


@pytest.mark.parametrize("method, model", MODELS)
def test_goal_within_a_zones_clearance_is_reached_by_the_shortest_way(method, model):
    # 0.0103° east of a 0.01° square: ~33 m outside zone 'A', whose clearance is 50 m.
    sc = _collection([(_square(0.0, 0.0, 0.01), {"name": "A", "clearance_m": 50})],
                     (-0.02, 0.0), (0.02, 0.0))
    genv = GeoEnvironment(sc, 10.0, goal=(0.0103, 0.0))
    res = genv.plan(method, model=model)
    assert res.success, res.result.message
    legs = res.result.stats["margin_legs_goal"]
    assert legs >= 1 and "margin_legs_start" not in res.result.stats
    measured, enters = geodesic_clearance(genv, res.lonlat, 0)
    assert not enters
    # The reported clearance is a true lower bound, and the way in is what sets it.
    assert res.clearance_m <= measured + 0.05
    assert 30.0 < measured < 35.0
    assert res.result.stats["reduced_clearance_goal"] == pytest.approx(res.clearance_m)
    assert re.search(r"goal lay within the clearance 50 m of no-fly zone feature 0 \('A'\) "
                     r"\(3\d\.\d m from no-fly zone feature 0 \('A'\)\); reached by the "
                     r"shortest way in \(1\d\.\d m\); clearance reduced to 3\d\.\d m",
                     res.result.message), res.result.message
    # The rest of the route keeps the full 50 m: only the last legs come closer.
    rest, _ = geodesic_clearance(genv, res.lonlat[:len(res.lonlat) - legs], 0)
    assert rest >= 50.0 - 0.01 or (model == "polygon" and rest >= 50.0 - 0.1)
    # The way in is straight east-west: the goal is due east of the zone's east edge.
    way = genv.projection.forward(res.lonlat[-1 - legs:])
    assert np.ptp(way[:, 1]) < 1e-6
    assert len(res.lonlat) == len(res.result.path)


@pytest.mark.parametrize("method, model", MODELS)
def test_start_and_goal_in_one_zones_clearance(method, model):
    sc = _collection([(_square(0.0, 0.0, 0.01), {"name": "A", "clearance_m": 50})],
                     (0.0103, 0.0), (0.0103, 0.002))
    genv = GeoEnvironment(sc, 10.0)
    res = genv.plan(method, model=model)
    assert res.success and "start lay within" in res.result.message
    assert "goal lay within" in res.result.message
    same = GeoEnvironment(sc, 10.0, goal=(0.0103, 0.0)).plan(method, model=model)
    assert same.success and len(same.lonlat) == 2
    assert "start and goal (one point)" in same.result.message


def test_no_zones_flies_straight():
    sc = parse_geojson({"type": "FeatureCollection", "features": []})
    res = GeoEnvironment(sc, 30.0, start=(10.0, 50.0), goal=(10.1, 50.1)).plan()
    assert res.success and len(res.lonlat) == 2 and res.clearance_m == math.inf


NOTCH = [[[0, 0], [0.01, 0], [0.01, 0.01], [0.008, 0.01], [0.008, 0.002], [0.002, 0.002],
          [0.002, 0.01], [0, 0.01], [0, 0]]]  # a U open to the north, ~1.1 km wide


def test_endpoint_in_a_concave_zones_notch_is_explained_in_the_hull_model():
    sc = _collection([(NOTCH, {})], (-0.01, 0.0), (0.02, 0.0))
    genv = GeoEnvironment(sc, 1.0, start=(0.005, 0.008))  # the exact shape: no error
    with pytest.raises(InvalidInputError, match="inside the convex cover of no-fly zone feature 0"):
        genv.plan("igp", model="hull")
    with pytest.raises(InvalidInputError, match="inside the convex cover"):
        genv.plan("polyanya", model="hull")


@pytest.mark.parametrize("method", ["polyanya", "visgraph"])
def test_a_start_in_a_u_shaped_zones_notch_plans_on_the_exact_shape(method):
    sc = _collection([(NOTCH, {"clearance_m": 30})], (0.005, 0.008), (0.02, 0.0))
    genv = GeoEnvironment(sc, 10.0)
    res = genv.plan(method)  # the default model where the method has it: exact shapes
    assert res.model.value == "polygon"
    _check_guarantee(genv, res)
    # Out of the notch northwards, then around the U's east arm to the goal.
    assert res.lonlat[1:-1, 1].max() > 0.01
    other = genv.plan("visgraph" if method == "polyanya" else "polyanya")
    assert other.result.length == pytest.approx(res.result.length, rel=1e-9)  # both exact


def test_a_hole_in_a_zone_is_free_airspace():
    outer = _square(0.0, 0.0, 0.01)[0]
    hole = [[-0.004, -0.002], [0.004, -0.002], [0.004, 0.002], [-0.004, 0.002], [-0.004, -0.002]]
    sc = _collection([([outer, hole], {"name": "ring"})], (-0.003, 0.0), (0.003, 0.0))
    genv = GeoEnvironment(sc, 20.0)
    res = genv.plan()
    _check_guarantee(genv, res)
    assert len(res.lonlat) == 2  # straight across the hole, 20 m from its edges
    with pytest.raises(InvalidInputError, match="inside the convex cover of no-fly zone"):
        genv.plan("igp", model="hull")
    # The goal outside: the hole is enclosed by the zone, no way out.
    out = GeoEnvironment(sc, 20.0, goal=(0.03, 0.0)).plan()
    assert out.result.status.value == "no_path"
    with pytest.raises(InvalidInputError, match=r"start \(0, 0.003\) lies inside no-fly zone"):
        GeoEnvironment(sc, 20.0, start=(0.0, 0.003))  # in the zone, beside the hole


def test_a_self_crossing_zone_is_repaired_not_dropped():
    bowtie = [[[0, 0], [0.01, 0.01], [0.01, 0], [0, 0.01], [0, 0]]]  # two triangles
    sc = _collection([(bowtie, {})], (-0.005, 0.005), (0.015, 0.005))
    genv = GeoEnvironment(sc, 10.0)
    res = genv.plan()
    assert res.success
    # Not through the waist (0.005, 0.005) where the two triangles touch: around them.
    zm = genv.zone_model("polygon")
    assert len(shapely.get_parts(zm.zone_geoms[0])) == 2
    line = shapely.linestrings(res.result.path)
    assert shapely.distance(line, zm.zone_geoms[0]) >= 10.0


def test_given_end_points_replace_the_files_in_the_extent_check():
    sc = _collection([(_square(0.0, 0.0, 0.01), {})], (-9.0, 0.0), (0.02, 0.0))
    with pytest.raises(InvalidInputError, match=r"start \(feature 1\): lies \d+ km"):
        GeoEnvironment(sc, 1.0)
    assert GeoEnvironment(sc, 1.0, start=(-0.02, 0.0)).plan().success
    with pytest.raises(InvalidInputError, match=r"^(start|goal): lies \d+ km"):
        GeoEnvironment(sc, 1.0, start=(-0.02, 0.0), goal=(5.0, 0.0))


def test_degenerate_zone_is_named():
    sc = _collection([(_square(0.0, 0.0, 0.01), {})], (-0.02, 0.0), (0.02, 0.0))
    tiny = sc.zones[0].rings[0] * 1e-12  # a sub-micrometre zone is a point after projection
    sc.zones[0].rings[0] = tiny
    with pytest.raises(InvalidInputError, match="feature 0"):
        GeoEnvironment(sc, 1.0)


def test_plot_has_metre_axes_and_a_scale_bar():
    from mpl_toolkits.axes_grid1.anchored_artists import AnchoredSizeBar

    genv = GeoEnvironment(read_geojson(EXAMPLE), 30.0)
    ax = genv.plot(genv.plan(), title="t")
    assert ax.get_xlabel().endswith("(m)") and ax.get_ylabel().endswith("(m)")
    assert any(isinstance(a, AnchoredSizeBar) for a in ax.artists)
    import matplotlib.pyplot as plt

    plt.close(ax.figure)


# -- one projection for many end points (a batch) ------------------------------------------------
#: The corners of a box around the Heathrow example's zones that every end point below lies in.
CORNERS = [(-0.52, 51.46), (-0.52, 51.49), (-0.40, 51.46), (-0.40, 51.49)]


@pytest.mark.parametrize("method, model", MODELS)
def test_for_ends_equals_an_environment_built_for_those_ends(method, model):
    scenario = read_geojson(EXAMPLE)
    base = GeoEnvironment(scenario, 30.0, extent=CORNERS)
    rng = np.random.default_rng(7)
    planned = 0
    for _ in range(6):
        s = rng.uniform([-0.52, 51.46], [-0.40, 51.49])
        g = rng.uniform([-0.52, 51.46], [-0.40, 51.49])
        try:
            own = GeoEnvironment(scenario, 30.0, start=s, goal=g, extent=CORNERS)
        except InvalidInputError as exc:  # an end point in a zone: for_ends says the same
            with pytest.raises(InvalidInputError, match=re.escape(str(exc))):
                base.for_ends(s, g)
            continue
        shared = base.for_ends(s, g)
        a, b = shared.plan(method, model=model), own.plan(method, model=model)
        assert a.result.status is b.result.status and a.result.length == b.result.length
        np.testing.assert_array_equal(a.lonlat, b.lonlat)
        assert a.zone_clearance_m == b.zone_clearance_m
        if a.success:
            planned += 1
            _check_guarantee(shared, a)
    assert planned >= 3
    # The shared zone models were built once, by whichever view needed them first.
    assert base.zone_model(model) is base.for_ends(*CORNERS[:2]).zone_model(model)


def test_for_ends_leads_out_of_a_margin_like_the_constructor():
    sc = _collection([(_square(0.0, 0.0, 0.01), {"name": "A", "clearance_m": 50})],
                     (-0.02, 0.0), (0.02, 0.0))
    box = [(-0.03, -0.01), (-0.03, 0.01), (0.03, -0.01), (0.03, 0.01)]
    base = GeoEnvironment(sc, 10.0, extent=box)
    shared = base.for_ends((-0.02, 0.0), (0.0103, 0.0)).plan()
    own = GeoEnvironment(sc, 10.0, goal=(0.0103, 0.0), extent=box).plan()
    assert shared.success and shared.result.message == own.result.message
    assert shared.clearance_m == own.clearance_m and "goal lay within" in own.result.message
    with pytest.raises(InvalidInputError, match=r"start \(0, 0\) lies inside no-fly zone "
                                                r"feature 0 \('A'\)"):
        base.for_ends((0.0, 0.0), (0.02, 0.0))


def test_for_ends_refuses_a_point_outside_the_prepared_area():
    sc = _collection([(_square(0.0, 0.0, 0.01), {"name": "A"})], (-0.02, 0.0), (0.02, 0.0))
    base = GeoEnvironment(sc, 10.0)
    with pytest.raises(InvalidInputError, match=r"goal \(0.5, 0\) lies outside the area this "
                                                r"environment was prepared for .*include it "
                                                r"in extent"):
        base.for_ends((-0.02, 0.0), (0.5, 0.0))
    wide = GeoEnvironment(sc, 10.0, extent=[(-0.6, -0.1), (0.6, 0.1)])
    assert wide.for_ends((-0.02, 0.0), (0.5, 0.0)).plan().success
    with pytest.raises(InvalidInputError, match=r"goal: latitude 91"):
        base.for_ends((-0.02, 0.0), (0.0, 91.0))


@pytest.mark.parametrize("extent, message", [
    ([(0.0, 0.0, 1.0)], r"extent point 0: expected a 2-D point \(x, y\), got shape \(3,\)"),
    ([], r"extent: expected \(lon, lat\) rows"),
    ([(0.0, 0.0), (200.0, 0.0)], r"extent point 1: longitude 200"),
    ([(0.0, 0.0), (100.0, 0.0)], r"local projection holds at most 250 km"),
])
def test_bad_extent_is_named(extent, message):
    sc = _collection([(_square(0.0, 0.0, 0.01), {"name": "A"})], (-0.02, 0.0), (0.02, 0.0))
    with pytest.raises(InvalidInputError, match=message):
        GeoEnvironment(sc, 10.0, extent=extent)


def test_for_ends_refuses_what_the_constructor_refuses_across_the_antimeridian():
    x0 = 179.99
    sq = [[[x0, -.002], [x0 + .004, -.002], [x0 + .004, .002], [x0, .002], [x0, -.002]]]
    sc = _collection([(sq, {})], (179.985, 0.0), (179.998, 0.0))
    box = [(179.98, -0.01), (179.999, 0.01)]
    base = GeoEnvironment(sc, 10.0, extent=box)
    with pytest.raises(InvalidInputError, match="straddles the antimeridian"):
        GeoEnvironment(sc, 10.0, goal=(-179.9999, 0.0), extent=box)
    with pytest.raises(InvalidInputError, match=r"goal \(-179.9999, 0\) lies outside the area"):
        base.for_ends((179.985, 0.0), (-179.9999, 0.0))
    with pytest.raises(InvalidInputError, match=r"start \(179.97, 0\) lies outside the area"):
        base.for_ends((179.97, 0.0), (179.998, 0.0))  # near, but outside the prepared box


@pytest.mark.parametrize("extent", [[("0.1", "0.2")], [(True, 0.0)]])
def test_extent_points_are_checked_like_end_points(extent):
    sc = _collection([(_square(0.0, 0.0, 0.01), {"name": "A"})], (-0.02, 0.0), (0.02, 0.0))
    with pytest.raises(InvalidInputError, match="extent point 0"):
        GeoEnvironment(sc, 10.0, extent=extent)
