"""The route .geojson writer: it reads back as the same scenario and plans the same route."""

import json

import numpy as np
import shapely
from _mission_clients import as_output

from igpath.io import write_output
from igpath.io.formats.route_geojson import route_geojson
from igpath.io.geoenv import GeoEnvironment
from igpath.io.geojson import read_geojson
from igpath.io.mission import GeoMission, MissionZone


def test_geojson_route_reads_back(planned, tmp_path):
    sc, res = planned
    mission = GeoMission(res.lonlat, sc.zones, properties={"method": "igp"})
    path = tmp_path / "route.geojson"
    write_output(path, as_output(mission))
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
    assert line["properties"]["end"] == "land"
    assert line["properties"]["altitudes_m"] == [60.0] * len(mission.route)
    assert line["geometry"]["coordinates"] == mission.route.tolist()
    again = GeoEnvironment(back, 30.0).plan("igp", model="hull")  # as the fixture planned
    np.testing.assert_allclose(again.lonlat, mission.route, atol=1e-9)


def test_circles_are_written_as_polygons_around_them_and_ignored_zones_left_out():
    circle = MissionZone("c", circle=(-0.47, 51.42, 150.0))
    ignored = MissionZone("free", [np.array([[0, 0], [1, 0], [1, 1]], float)], avoided=False)
    doc = route_geojson(GeoMission(np.array([[-0.5, 51.4], [-0.45, 51.43]]), [circle, ignored]))
    zones = [f for f in doc["features"] if f["geometry"]["type"] == "Polygon"]
    assert len(zones) == 1 and zones[0]["properties"] == {"name": "c"}
    ring = np.array(zones[0]["geometry"]["coordinates"][0])
    assert np.array_equal(ring[0], ring[-1])
    assert shapely.Polygon(ring).contains(shapely.Point(-0.47, 51.42))


def test_3d_altitudes_are_kept():
    route = np.array([[-0.5, 51.4, 30.0], [-0.49, 51.41, 90.0]])
    props = route_geojson(GeoMission(route))["features"][0]["properties"]
    assert props["altitudes_m"] == [30.0, 90.0] and "altitude_m" not in props
