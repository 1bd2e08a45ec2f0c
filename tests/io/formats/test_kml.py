"""The KML writer: the route in 3-D, zones extruded between their limits."""

import xml.etree.ElementTree as ET

import numpy as np
from _mission_clients import as_output

from igpath.io import write_output
from igpath.io.formats.kml import kml_document
from igpath.io.geojson import NoFlyZone
from igpath.io.mission import GeoMission, MissionZone

K = {"k": "http://www.opengis.net/kml/2.2"}
SQUARE = np.array([[-0.486, 51.402], [-0.484, 51.402], [-0.484, 51.404], [-0.486, 51.404]])


def _coords(el):
    return np.array([[float(v) for v in c.split(",")]
                     for c in el.findtext("k:coordinates", namespaces=K).split()])


def test_kml_parses_and_holds_route_and_zones(planned, tmp_path):
    sc, res = planned
    alts = np.linspace(40.0, 90.0, len(res.lonlat))
    mission = GeoMission(res.lonlat, sc.zones, altitudes=alts)
    path = tmp_path / "route.kml"
    write_output(path, as_output(mission))
    root = ET.parse(path).getroot()
    assert root.tag == "{http://www.opengis.net/kml/2.2}kml"
    placemarks = root.findall(".//k:Placemark", K)
    names = [p.findtext("k:name", namespaces=K) for p in placemarks]
    assert names[-3:] == ["Route", "Start", "Goal"]
    route = placemarks[-3].find("k:LineString", K)
    assert route.findtext("k:altitudeMode", namespaces=K) == "relativeToGround"
    assert route.findtext("k:extrude", namespaces=K) == "1"
    coords = _coords(route)
    np.testing.assert_allclose(coords[:, :2], mission.route, atol=1e-9)
    np.testing.assert_allclose(coords[:, 2], alts, atol=1e-3)
    np.testing.assert_allclose(_coords(placemarks[-1].find("k:Point", K))[0, 2], 90.0)
    zones = placemarks[:-3]
    assert [p.findtext("k:name", namespaces=K) for p in zones] == [z.name for z in sc.zones]
    for p, z in zip(zones, sc.zones, strict=True):
        rings = p.findall(".//k:outerBoundaryIs/k:LinearRing", K)
        assert len(rings) == len(z.rings)
        for el, ring in zip(rings, z.rings, strict=True):
            np.testing.assert_allclose(_coords(el)[:, :2], np.vstack([ring, ring[:1]]),
                                       atol=1e-9)
        assert {e.text for e in p.findall(".//k:altitudeMode", K)} == {"clampToGround"}


def _zone_polygons(zone):
    root = ET.fromstring(kml_document(GeoMission(np.array([[-0.5, 51.4], [-0.45, 51.43]]),
                                                 [zone])))
    return root.find(".//k:Folder/k:Placemark", K).findall(".//k:Polygon", K)


def test_a_zone_from_the_ground_is_extruded_to_its_ceiling():
    (poly,) = _zone_polygons(MissionZone("low", [SQUARE], upper_m=120.0))
    assert poly.findtext("k:extrude", namespaces=K) == "1"
    assert poly.findtext("k:altitudeMode", namespaces=K) == "relativeToGround"
    np.testing.assert_allclose(_coords(poly.find(".//k:LinearRing", K))[:, 2], 120.0)


def test_a_floating_zone_has_floor_ceiling_and_walls():
    polys = _zone_polygons(MissionZone("ring", [SQUARE], lower_m=50.0, upper_m=120.0))
    assert len(polys) == 2 + len(SQUARE)
    floor, ceiling, *walls = (_coords(p.find(".//k:LinearRing", K)) for p in polys)
    np.testing.assert_allclose(floor[:, 2], 50.0)
    np.testing.assert_allclose(ceiling[:, 2], 120.0)
    for wall in walls:
        assert sorted(set(wall[:, 2])) == [50.0, 120.0]
    assert all(p.findtext("k:extrude", namespaces=K) is None for p in polys)


def test_kml_keeps_holes_and_draws_circles():
    ring = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], float)
    hole = np.array([[0.4, 0.4], [0.6, 0.4], [0.6, 0.6]])
    zone = NoFlyZone(0, [ring], holes=[[hole]])
    root = ET.fromstring(kml_document(GeoMission(np.array([[-1, 0], [2, 0]], float), [zone])))
    assert len(root.findall(".//k:innerBoundaryIs", K)) == 1
    (circle,) = _zone_polygons(MissionZone("c", circle=(-0.47, 51.42, 150.0)))
    assert len(_coords(circle.find(".//k:LinearRing", K))) == 65


def test_zone_descriptions_say_limits_and_why():
    root = ET.fromstring(kml_document(GeoMission(
        np.array([[-0.5, 51.4], [-0.45, 51.43]]),
        [MissionZone("ring", [SQUARE], lower_m=50.0, upper_m=120.0, restriction="PROHIBITED",
                     reason="prohibited zone")])))
    text = root.find(".//k:Folder/k:Placemark", K).findtext("k:description", namespaces=K)
    assert text == "PROHIBITED: prohibited zone; 50 m to 120 m above home"
