"""The QGroundControl .plan writer, field by field and through MAVSDK's importer."""

import json

import numpy as np
import pytest
from _mission_clients import as_output, assert_same_items, expected_items, imported_items
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from igpath.io import write_output
from igpath.io.formats.qgc_plan import plan_document
from igpath.io.mission import GeoMission, MissionZone

FENCE_VERTEX_EXCLUSION, FENCE_CIRCLE_EXCLUSION = 5002, 5004
SQUARE = np.array([[-0.486, 51.402], [-0.484, 51.402], [-0.484, 51.404], [-0.486, 51.404]])


def test_plan_file_structure_field_by_field(planned, tmp_path):
    sc, res = planned
    mission = GeoMission(res.lonlat, sc.zones, altitude=60.0, speed=8.0, acceptance_radius=2.0,
                         home_altitude=25.0)
    path = tmp_path / "m.plan"
    write_output(path, as_output(mission))
    doc = json.loads(path.read_text())
    assert doc["fileType"] == "Plan" and doc["version"] == 1
    assert doc["groundStation"] == "QGroundControl"
    assert doc["rallyPoints"] == {"points": [], "version": 2}
    m = doc["mission"]
    assert m["version"] == 2 and m["globalPlanAltitudeMode"] == 1
    assert m["cruiseSpeed"] == 8.0 and m["hoverSpeed"] == 8.0
    route = mission.route
    assert m["plannedHomePosition"] == [route[0, 1], route[0, 0], 25.0]
    takeoff, speed, *wps, land = m["items"]
    assert takeoff["command"] == 22 and takeoff["params"][4:] == [route[0, 1], route[0, 0], 60.0]
    assert takeoff["Altitude"] == 60.0 and takeoff["AltitudeMode"] == 1
    assert speed["command"] == 178 and speed["params"][1] == 8.0 and "Altitude" not in speed
    assert len(wps) == len(route) - 1
    for seq, (item, (lon, lat)) in enumerate(zip(wps, route[1:], strict=True), start=3):
        assert item["type"] == "SimpleItem"
        assert item["command"] == 16 and item["frame"] == 3
        assert item["AltitudeMode"] == 1 and item["Altitude"] == 60.0
        assert item["AMSLAltAboveTerrain"] is None
        assert item["autoContinue"] is True and item["doJumpId"] == seq
        hold, accept, pass_radius, yaw, ilat, ilon, alt = item["params"]
        assert (hold, accept, pass_radius, yaw) == (0.0, 2.0, 0.0, None)
        assert (ilat, ilon, alt) == (lat, lon, 60.0)  # parsed back exactly
    assert land["command"] == 21 and land["params"][4:] == [route[-1, 1], route[-1, 0], 0.0]
    fence = doc["geoFence"]
    assert fence["version"] == 2 and fence["circles"] == []
    rings = [r for z in sc.zones for r in z.rings]  # the MultiPolygon gives two polygons
    assert len(fence["polygons"]) == len(rings) == len(sc.zones) + 1
    for poly, ring in zip(fence["polygons"], rings, strict=True):
        assert poly["inclusion"] is False and poly["version"] == 1
        assert poly["polygon"] == ring[:, ::-1].tolist()  # [lat, lon]


def _import(mission_raw, tmp_path, mission):
    path = tmp_path / "m.plan"
    write_output(path, as_output(mission))
    return mission_raw.import_qgroundcontrol_mission(str(path))


@pytest.mark.parametrize("end", ["land", "rtl", "loiter", "none"])
@pytest.mark.parametrize("speed", [None, 6.0])
def test_mavsdk_imports_the_items_igpath_wrote(planned, mission_raw, tmp_path, end, speed):
    sc, res = planned
    mission = GeoMission(res.lonlat, sc.zones, altitude=45.0, speed=speed,
                         acceptance_radius=4.0, end=end)
    data = _import(mission_raw, tmp_path, mission)
    assert_same_items(imported_items(data.mission_items), expected_items(mission))
    assert [i.seq for i in data.mission_items] == list(range(len(data.mission_items)))
    assert all(i.autocontinue == 1 and i.mission_type == 0 for i in data.mission_items)
    assert data.rally_items == []


def test_mavsdk_imports_3d_altitudes(mission_raw, tmp_path):
    route = np.array([[-0.50, 51.40, 30.0], [-0.49, 51.41, 120.0], [-0.48, 51.41, 45.5],
                      [-0.47, 51.40, 45.5]])
    data = _import(mission_raw, tmp_path, GeoMission(route))
    assert [(i.command, i.z) for i in data.mission_items] == [
        (22, 30.0), (16, 120.0), (16, 45.5), (16, 45.5), (21, 0.0)]


def test_mavsdk_imports_the_geofence(mission_raw, tmp_path):
    zones = [MissionZone("square", [SQUARE]),
             MissionZone("circle", circle=(-0.47, 51.42, 150.0)),
             MissionZone("ring above", [SQUARE + 0.01], lower_m=200.0),  # flown under
             MissionZone("ignored", [SQUARE - 0.01], avoided=False)]
    mission = GeoMission(np.array([[-0.5, 51.4], [-0.45, 51.43]]), zones, altitude=60.0)
    fence = _import(mission_raw, tmp_path, mission).geofence_items
    assert [i.command for i in fence] == [FENCE_VERTEX_EXCLUSION] * 4 + [FENCE_CIRCLE_EXCLUSION]
    assert all(i.mission_type == 1 and i.param1 == 4 for i in fence[:4])
    assert [(i.x, i.y) for i in fence[:4]] == [(round(lat * 1e7), round(lon * 1e7))
                                               for lon, lat in SQUARE]
    assert (fence[4].x, fence[4].y, fence[4].param1) == (514200000, -4700000, 150.0)


@settings(max_examples=15, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.lists(st.tuples(st.floats(-179.9, 179.9), st.floats(-89.9, 89.9),
                          st.floats(1.0, 500.0)), min_size=2, max_size=10),
       st.sampled_from(["land", "rtl", "loiter", "none"]))
def test_any_3d_route_round_trips_through_mavsdk(mission_raw, tmp_path, points, end):
    mission = GeoMission(np.array(points), end=end)
    data = _import(mission_raw, tmp_path, mission)
    assert_same_items(imported_items(data.mission_items), expected_items(mission))


def test_plan_document_is_json_without_nan(planned):
    sc, res = planned
    json.dumps(plan_document(GeoMission(res.lonlat, sc.zones)), allow_nan=False)
