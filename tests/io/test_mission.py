import json
import math
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from pymavlink import mavwp

from igpath import InvalidInputError
from igpath.io.geoenv import GeoEnvironment
from igpath.io.geojson import read_geojson
from igpath.io.mission import (
    MAV_CMD_DO_CHANGE_SPEED,
    MAV_CMD_NAV_WAYPOINT,
    GeoMission,
    kml_document,
    plan_document,
    waypoints_text,
)
from igpath.io.results import PlanOutput, write_output

EXAMPLE = Path(__file__).parents[2] / "examples" / "heathrow-illustrative.geojson"
KML = {"k": "http://www.opengis.net/kml/2.2"}


@pytest.fixture(scope="module")
def planned():
    sc = read_geojson(EXAMPLE)
    res = GeoEnvironment(sc, 30.0).plan()
    assert res.success
    return sc, res


def _mission(planned, **options):
    sc, res = planned
    return GeoMission(res.lonlat, sc.zones, **options)


def _output(mission):
    return PlanOutput([], [], np.zeros(2), [], geo=mission)


def load_waypoints(path):
    loader = mavwp.MAVWPLoader()
    count = loader.load(str(path))
    return count, [loader.wp(i) for i in range(loader.count())]


@pytest.mark.parametrize("speed", [None, 7.5])
def test_waypoints_load_in_pymavlink(planned, tmp_path, speed):
    mission = _mission(planned, altitude=45.0, speed=speed, acceptance_radius=3.0,
                       home_altitude=25.0)
    path = tmp_path / "m.waypoints"
    write_output(path, _output(mission))
    count, items = load_waypoints(path)
    route = mission.route
    extra = 0 if speed is None else 1
    assert count == 1 + extra + len(route)
    home = items[0]
    assert (home.seq, home.current, home.frame, home.command) == (0, 1, 0, MAV_CMD_NAV_WAYPOINT)
    assert (home.x, home.y, home.z) == pytest.approx((route[0, 1], route[0, 0], 25.0), abs=1e-6)
    if speed is not None:
        sp = items[1]
        assert (sp.command, sp.frame, sp.param2) == (MAV_CMD_DO_CHANGE_SPEED, 2, speed)
    wps = items[1 + extra:]
    assert [w.seq for w in wps] == list(range(1 + extra, count))
    assert all(w.command == MAV_CMD_NAV_WAYPOINT and w.frame == 3 for w in wps)
    assert all(w.autocontinue == 1 and w.current == 0 for w in wps)
    assert all(w.param2 == 3.0 for w in wps)
    np.testing.assert_allclose([[w.x, w.y] for w in wps], route[:, ::-1], rtol=0, atol=1e-6)
    np.testing.assert_allclose([w.z for w in wps], 45.0, atol=1e-6)


def test_waypoints_text_is_twelve_tab_separated_columns(planned):
    lines = waypoints_text(_mission(planned)).splitlines()
    assert lines[0] == "QGC WPL 110"
    assert all(len(line.split("\t")) == 12 for line in lines[1:])


@settings(max_examples=25, deadline=None)
@given(st.lists(st.tuples(st.floats(-179.9, 179.9), st.floats(-89.9, 89.9)),
                min_size=2, max_size=12),
       st.floats(1.0, 500.0))
def test_any_route_round_trips_through_pymavlink(tmp_path_factory, points, altitude):
    mission = GeoMission(np.array(points), (), altitude=altitude)
    path = tmp_path_factory.mktemp("wp") / "r.waypoints"
    write_output(path, _output(mission))
    count, items = load_waypoints(path)
    assert count == len(points) + 1
    np.testing.assert_allclose([[w.y, w.x] for w in items[1:]], points, rtol=0, atol=1e-6)
    np.testing.assert_allclose([w.z for w in items[1:]], altitude, atol=1e-6)


def test_plan_file_structure_field_by_field(planned, tmp_path):
    sc, _ = planned
    mission = _mission(planned, altitude=60.0, speed=8.0, acceptance_radius=2.0)
    path = tmp_path / "m.plan"
    write_output(path, _output(mission))
    doc = json.loads(path.read_text())
    assert doc["fileType"] == "Plan" and doc["version"] == 1
    assert doc["groundStation"] == "QGroundControl"
    assert doc["rallyPoints"] == {"points": [], "version": 2}
    m = doc["mission"]
    assert m["version"] == 2 and m["globalPlanAltitudeMode"] == 1
    assert m["cruiseSpeed"] == 8.0 and m["hoverSpeed"] == 8.0
    route = mission.route
    assert m["plannedHomePosition"] == [route[0, 1], route[0, 0], 0.0]
    speed, *wps = m["items"]
    assert speed["command"] == MAV_CMD_DO_CHANGE_SPEED and speed["params"][1] == 8.0
    assert len(wps) == len(route)
    for seq, (item, (lon, lat)) in enumerate(zip(wps, route, strict=True), start=2):
        assert item["type"] == "SimpleItem"
        assert item["command"] == 16 and item["frame"] == 3
        assert item["AltitudeMode"] == 1 and item["Altitude"] == 60.0
        assert item["AMSLAltAboveTerrain"] is None
        assert item["autoContinue"] is True and item["doJumpId"] == seq
        hold, accept, pass_radius, yaw, ilat, ilon, alt = item["params"]
        assert (hold, accept, pass_radius, yaw) == (0.0, 2.0, 0.0, None)
        assert (ilat, ilon, alt) == (lat, lon, 60.0)  # parsed back exactly
    fence = doc["geoFence"]
    assert fence["version"] == 2 and fence["circles"] == []
    rings = [r for z in sc.zones for r in z.rings]  # the MultiPolygon gives two polygons
    assert len(fence["polygons"]) == len(rings) == len(sc.zones) + 1
    for poly, ring in zip(fence["polygons"], rings, strict=True):
        assert poly["inclusion"] is False and poly["version"] == 1
        assert poly["polygon"] == ring[:, ::-1].tolist()  # [lat, lon]


def test_plan_without_speed_has_only_waypoints(planned):
    doc = plan_document(_mission(planned))
    assert {i["command"] for i in doc["mission"]["items"]} == {MAV_CMD_NAV_WAYPOINT}
    assert [i["doJumpId"] for i in doc["mission"]["items"]] == list(
        range(1, len(doc["mission"]["items"]) + 1))


def test_geojson_route_reads_back(planned, tmp_path):
    sc, _ = planned
    mission = _mission(planned, properties={"method": "igp"})
    path = tmp_path / "route.geojson"
    write_output(path, _output(mission))
    back = read_geojson(path)
    assert back.start.tolist() == mission.route[0].tolist()
    assert back.goal.tolist() == mission.route[-1].tolist()
    assert [z.feature - 3 for z in back.zones] == [z.feature for z in sc.zones]
    for a, b in zip(back.zones, sc.zones, strict=True):
        assert a.name == b.name and a.clearance_m == b.clearance_m
        assert all(np.array_equal(ra, rb) for ra, rb in zip(a.rings, b.rings, strict=True))
    data = json.loads(path.read_text())
    line = data["features"][0]
    assert line["properties"]["role"] == "route" and line["properties"]["method"] == "igp"
    assert line["geometry"]["coordinates"] == mission.route.tolist()
    # and reading back plans the same route
    again = GeoEnvironment(back, 30.0).plan()
    np.testing.assert_allclose(again.lonlat, mission.route, atol=1e-9)


def test_kml_parses_and_holds_route_and_zones(planned, tmp_path):
    sc, _ = planned
    mission = _mission(planned, altitude=80.0)
    path = tmp_path / "route.kml"
    write_output(path, _output(mission))
    root = ET.parse(path).getroot()
    assert root.tag == "{http://www.opengis.net/kml/2.2}kml"
    placemarks = root.findall(".//k:Placemark", KML)
    names = [p.findtext("k:name", namespaces=KML) for p in placemarks]
    assert names[-3:] == ["Route", "Start", "Goal"]
    route = placemarks[-3].find("k:LineString", KML)
    assert route.findtext("k:altitudeMode", namespaces=KML) == "relativeToGround"
    coords = np.array([[float(v) for v in c.split(",")]
                       for c in route.findtext("k:coordinates", namespaces=KML).split()])
    np.testing.assert_allclose(coords[:, :2], mission.route, atol=1e-9)
    np.testing.assert_allclose(coords[:, 2], 80.0)
    zones = placemarks[:-3]
    assert [p.findtext("k:name", namespaces=KML) for p in zones] == [z.name for z in sc.zones]
    for p, z in zip(zones, sc.zones, strict=True):
        rings = p.findall(".//k:outerBoundaryIs/k:LinearRing/k:coordinates", KML)
        assert len(rings) == len(z.rings)
        for text, ring in zip(rings, z.rings, strict=True):
            pts = np.array([[float(v) for v in c.split(",")[:2]] for c in text.text.split()])
            np.testing.assert_allclose(pts, np.vstack([ring, ring[:1]]), atol=1e-9)


def test_kml_keeps_holes():
    ring = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float)
    hole = np.array([[0.4, 0.4], [0.6, 0.4], [0.6, 0.6]])
    from igpath.io.geojson import NoFlyZone

    zone = NoFlyZone(0, [ring], holes=[[hole]])
    root = ET.fromstring(kml_document(GeoMission(np.array([[-1, 0], [2, 0]], float), [zone])))
    assert len(root.findall(".//k:innerBoundaryIs", KML)) == 1


def test_mission_files_need_a_geographic_plan(tmp_path):
    out = PlanOutput([], [], np.zeros(2), [])
    for suffix in (".plan", ".waypoints", ".geojson", ".kml"):
        with pytest.raises(InvalidInputError, match="need a geographic scenario"):
            write_output(tmp_path / f"m{suffix}", out)
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(("options", "reason"), [
    ({"altitude": 0.0}, "altitude: must be > 0"),
    ({"altitude": math.nan}, "altitude: expected a finite number"),
    ({"speed": -1.0}, "speed: must be > 0"),
    ({"acceptance_radius": -2.0}, "acceptance_radius: must be >= 0"),
    ({"route": np.zeros((1, 2))}, "route: expected"),
    ({"route": [[0, 0], [1]]}, "route: wrong shape"),
    ({"route": "ab"}, "route: expected numbers"),
    ({"home_altitude": "x"}, "home_altitude: expected a finite number"),
])
def test_mission_options_are_checked(options, reason):
    kwargs = {"route": np.array([[0.0, 0.0], [0.1, 0.1]]), **options}
    with pytest.raises(InvalidInputError, match=reason):
        GeoMission(**kwargs)

