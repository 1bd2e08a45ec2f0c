import math
import re
from pathlib import Path

import matplotlib
import numpy as np
import pytest
import shapely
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
    reach = c + 1.0  # farther than this counts as "clear" (inf)
    edges = np.concatenate([_ring_samples(r) for r in zone.rings])
    edges_xy = genv.projection.forward(edges)
    hull = shapely.MultiPoint(edges_xy).convex_hull

    def near(lonlat):
        return shapely.distance(shapely.points(genv.projection.forward(lonlat)), hull) < reach + 40

    samples = _route_samples(route, near)
    inside = shapely.MultiPolygon([shapely.Polygon(r) for r in zone.rings])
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


def test_example_keeps_every_zones_clearance_geodesically():
    sc = read_geojson(EXAMPLE)
    genv = GeoEnvironment(sc, 30.0)
    res = genv.plan()
    assert {genv.zone_clearance[i] for i in range(len(sc.zones))} == {30.0, 60.0, 100.0}
    _check_guarantee(genv, res)
    assert res.lonlat[0].tolist() == sc.start.tolist()
    assert res.lonlat[-1].tolist() == sc.goal.tolist()


def _square(lon, lat, half_deg):
    return [[[lon - half_deg, lat - half_deg / 2], [lon + half_deg, lat - half_deg / 2],
             [lon + half_deg, lat + half_deg / 2], [lon - half_deg, lat + half_deg / 2],
             [lon - half_deg, lat - half_deg / 2]]]


def _collection(zones, start, goal):
    feats = [{"type": "Feature", "properties": props,
              "geometry": {"type": "Polygon", "coordinates": coords}} for coords, props in zones]
    feats += [{"type": "Feature", "properties": {"role": role},
               "geometry": {"type": "Point", "coordinates": list(p)}}
              for role, p in (("start", start), ("goal", goal))]
    return parse_geojson({"type": "FeatureCollection", "features": feats})


def _strip(west, east, lat, half_lat):
    return [[[west, lat - half_lat], [east, lat - half_lat], [east, lat + half_lat],
             [west, lat + half_lat], [west, lat - half_lat]]]


def _wide_scenario():
    # A 17 km strip ~180 km west of the centre (a far zone east sets the centre) at 60° N:
    # the route wraps around it, and there the
    # projection stretches north-south distances by ~1.4e-4, i.e. 8 cm of 600 m.
    return _collection([(_strip(-3.45, -3.15, 60.1, 0.003), {"clearance_m": 600}),
                        (_square(3.3, 60.1, 0.02), {})], (-3.6, 60.1), (-3.0, 60.1))


def test_wide_scenario_where_the_projection_scale_matters():
    genv = GeoEnvironment(_wide_scenario(), 150.0)
    assert genv.scale > 1 + 1e-4
    res = genv.plan()
    _check_guarantee(genv, res)
    # the route is tight there: 1 cm allowance, ~1.5 cm for the edges' curvature
    assert geodesic_clearance(genv, res.lonlat, 0)[0] < 600.05


def test_the_geodesic_check_catches_a_missing_scale_factor(monkeypatch):
    # Planned as if the projection had no distortion, the same route falls short.
    monkeypatch.setattr(LocalProjection, "max_scale", lambda self, radius, azimuths=72: 1.0)
    genv = GeoEnvironment(_wide_scenario(), 150.0)
    res = genv.plan()
    measured, _ = geodesic_clearance(genv, res.lonlat, 0)
    assert measured < 600.0 - 0.04


def test_long_legs_are_split_onto_the_planned_segment():
    sc = _collection([(_square(0.0, 60.0, 0.01), {})], (-2.0, 60.5), (2.0, 60.5))
    genv = GeoEnvironment(sc, 50.0)
    res = genv.plan()
    assert res.success
    path = res.result.path
    assert len(path) > 2  # one 220 km leg, split so its geodesic stays on the segment
    direction = (path[-1] - path[0]) / np.linalg.norm(path[-1] - path[0])
    offsets = (path - path[0]) @ np.array([-direction[1], direction[0]])
    assert np.abs(offsets).max() < 1e-6
    _check_guarantee(genv, res)


def test_per_zone_clearance_overrides_the_global_one():
    # Two zones 100 m apart (east-west) at the equator; the route runs north between them.
    half = 0.001
    gap = 100.0 / 111_320.0
    west = [[[-gap / 2 - 2 * half, -half], [-gap / 2, -half], [-gap / 2, half],
             [-gap / 2 - 2 * half, half], [-gap / 2 - 2 * half, -half]]]
    east = [[[x + gap + 2 * half, y] for x, y in west[0]]]
    start, goal = (0.0, -0.004), (0.0, 0.004)
    tight = _collection([(west, {"clearance_m": 20}), (east, {"clearance_m": 20})], start, goal)
    res = GeoEnvironment(tight, 80.0).plan()
    assert len(res.lonlat) == 2  # 20 m each side fits the 100 m gap: straight through
    loose = _collection([(west, {}), (east, {})], start, goal)
    genv = GeoEnvironment(loose, 80.0)
    res_loose = genv.plan()
    assert res_loose.result.length > res.result.length + 100  # 80 m each side does not
    _check_guarantee(genv, res_loose)


def test_zero_clearance_still_stays_out():
    sc = _collection([(_square(0.0, 45.0, 0.01), {})], (-0.02, 45.0), (0.02, 45.0))
    genv = GeoEnvironment(sc, 0.0)
    res = genv.plan()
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


def test_goal_within_a_zones_clearance_is_reached_by_the_shortest_way():
    # 0.0103° east of a 0.01° square: ~33 m outside zone 'A', whose clearance is 50 m.
    sc = _collection([(_square(0.0, 0.0, 0.01), {"name": "A", "clearance_m": 50})],
                     (-0.02, 0.0), (0.02, 0.0))
    genv = GeoEnvironment(sc, 10.0, goal=(0.0103, 0.0))
    res = genv.plan()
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
    assert rest >= 50.0 - 0.01
    # The way in is straight east-west: the goal is due east of the zone's east edge.
    way = genv.projection.forward(res.lonlat[-1 - legs:])
    assert np.ptp(way[:, 1]) < 1e-6
    assert len(res.lonlat) == len(res.result.path)


def test_start_and_goal_in_one_zones_clearance():
    sc = _collection([(_square(0.0, 0.0, 0.01), {"name": "A", "clearance_m": 50})],
                     (0.0103, 0.0), (0.0103, 0.002))
    genv = GeoEnvironment(sc, 10.0)
    res = genv.plan()
    assert res.success and "start lay within" in res.result.message
    assert "goal lay within" in res.result.message
    same = GeoEnvironment(sc, 10.0, goal=(0.0103, 0.0)).plan()
    assert same.success and len(same.lonlat) == 2
    assert "start and goal (one point)" in same.result.message


def test_no_zones_flies_straight():
    sc = parse_geojson({"type": "FeatureCollection", "features": []})
    res = GeoEnvironment(sc, 30.0, start=(10.0, 50.0), goal=(10.1, 50.1)).plan()
    assert res.success and len(res.lonlat) == 2 and res.clearance_m == math.inf


def test_endpoint_in_a_concave_zones_notch_is_explained():
    notch = [[[0, 0], [0.01, 0], [0.01, 0.01], [0.008, 0.01], [0.008, 0.002], [0.002, 0.002],
              [0.002, 0.01], [0, 0.01], [0, 0]]]
    sc = _collection([(notch, {})], (-0.01, 0.0), (0.02, 0.0))
    with pytest.raises(InvalidInputError, match="inside the convex cover of no-fly zone feature 0"):
        GeoEnvironment(sc, 1.0, start=(0.005, 0.008))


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
