"""``igpath plan`` 3-D routes (ED-269 and 3-D GeoJSON) in the files a pilot loads, end to end.

Each mission written by the command line is read back by real clients — MAVSDK's importers
behind the fake PX4 on loopback, pymavlink's loader — and compared item by item with the
planned 3-D path printed to ``route.json`` (its altitudes above home), and the ED-269 map
is opened in headless Chromium, offline.
"""

import html
import json
import re
from pathlib import Path

import numpy as np
import pytest
from _chromium import dump_dom, screenshot

from igpath.cli import main

EXAMPLES = Path(__file__).parents[3] / "examples"
SQUARE = [[0.0, -0.002], [0.004, -0.002], [0.004, 0.002], [0.0, 0.002], [0.0, -0.002]]
# One ED-269 zone from 50 to 120 m: with β = 15 a drone cruising at 40 m descends to 35 m to
# pass beneath it, so the route has three altitudes; a ground-to-90 m zone is fenced.
ED269_3D = {"title": "made-up", "features": [
    {"identifier": "RING", "name": "Ring", "restriction": "PROHIBITED", "geometry": [
        {"uomDimensions": "M", "lowerLimit": 50, "upperLimit": 120,
         "lowerVerticalReference": "AGL", "upperVerticalReference": "AGL",
         "horizontalProjection": {"type": "Polygon", "coordinates": [SQUARE]}}]},
    {"identifier": "CORE", "name": "Core", "restriction": "PROHIBITED", "geometry": [
        {"uomDimensions": "M", "lowerLimit": 0, "upperLimit": 90,
         "lowerVerticalReference": "AGL", "upperVerticalReference": "AGL",
         "horizontalProjection": {"type": "Circle", "center": [0.002, 0.006],
                                  "radius": 150}}]}]}
GEO_3D = {"type": "FeatureCollection", "features": [
    {"type": "Feature", "properties": {"name": "tower", "height_m": 40},
     "geometry": {"type": "Polygon", "coordinates": [[[0.002, -0.02], [0.006, -0.02],
                                                      [0.006, 0.02], [0.002, 0.02],
                                                      [0.002, -0.02]]]}}]}
FLIGHT = ["--start", "-0.003,0", "--goal", "0.007,0", "--clearance", "10"]


def _planned(tmp_path, doc, name, *options):
    src = tmp_path / name
    src.write_text(json.dumps(doc))
    outs = {s: tmp_path / f"route{s}" for s in (".json", ".plan", ".waypoints", ".html", ".kml",
                                              ".geojson")}
    argv = ["plan", str(src), *FLIGHT, *options]
    for path in outs.values():
        argv += ["-o", str(path)]
    assert main(argv) == 0
    route = np.array(json.loads(outs[".json"].read_text())["results"][0]["path_lonlat"])
    return route, outs


@pytest.fixture(scope="module")
def ed269_route(tmp_path_factory):
    return _planned(tmp_path_factory.mktemp("ed269"), ED269_3D, "zones.json", "--altitude", "40",
                    "--vertical-clearance", "15")


def _expected(route):
    """What the mission should hold, from the planned path alone: take-off to the top of
    the climb at the start, a waypoint per later point at its altitude, land at the goal."""
    k = 0
    while k + 1 < len(route) and np.all(route[k + 1, :2] == route[0, :2]):
        k += 1
    items = [(22, route[0, 1], route[0, 0], route[k, 2])]
    items += [(16, lat, lon, z) for lon, lat, z in route[k + 1:]]
    return items + [(21, route[-1, 1], route[-1, 0], 0.0)]


def _as_rows(items):
    return [(i.command, i.x, i.y, i.z) for i in items]


def _want(route):
    return [(c, round(lat * 1e7), round(lon * 1e7), pytest.approx(z, abs=1e-4))
            for c, lat, lon, z in _expected(route)]


def test_the_ed269_route_changes_altitude(ed269_route):
    route, _ = ed269_route
    assert route[:, 2].tolist() == [40.0, 35.0, 35.0, 40.0]


def test_mavsdk_imports_the_ed269_missions_at_the_planned_altitudes(ed269_route, mission_raw):
    route, outs = ed269_route
    plan = mission_raw.import_qgroundcontrol_mission(str(outs[".plan"]))
    assert _as_rows(plan.mission_items) == _want(route)
    wpl = mission_raw.import_mission_planner_mission(str(outs[".waypoints"]))
    home, *items = _as_rows(wpl.mission_items)  # MAVSDK keeps the home row (0 m: unknown)
    assert home == (16, round(route[0, 1] * 1e7), round(route[0, 0] * 1e7), 0.0)
    assert items == _want(route)
    # The ground-to-90 m circle covers every altitude flown: fenced. The ring is flown under.
    fence = plan.geofence_items
    assert [i.command for i in fence] == [5004] and fence[0].param1 == pytest.approx(150.0)


def test_pymavlink_reads_the_ed269_waypoints(ed269_route):
    from pymavlink import mavwp

    route, outs = ed269_route
    loader = mavwp.MAVWPLoader()
    assert loader.load(str(outs[".waypoints"])) == len(_expected(route)) + 1  # + home
    got = [(w.command, w.z) for w in (loader.wp(k) for k in range(1, loader.count()))]
    assert got == [(c, pytest.approx(z)) for c, _, _, z in _expected(route)]


def test_the_ed269_kml_and_geojson_carry_the_altitudes(ed269_route):
    route, outs = ed269_route
    line = next(f for f in json.loads(outs[".geojson"].read_text())["features"]
                if f["geometry"]["type"] == "LineString")
    assert line["properties"]["altitudes_m"] == route[:, 2].tolist()
    kml = outs[".kml"].read_text()
    assert ",35" in kml and ",40" in kml


def test_a_3d_geojson_climb_reaches_mavsdk_at_its_altitudes(tmp_path, mission_raw):
    route, outs = _planned(tmp_path, GEO_3D, "tower.geojson", "--method", "layered",
                           "--altitude", "20", "--band", "0,150")
    assert route[:, 2].max() == pytest.approx(50.0)  # over the 40 m tower with β = 10
    plan = mission_raw.import_qgroundcontrol_mission(str(outs[".plan"]))
    assert _as_rows(plan.mission_items) == _want(route)
    assert [i.command for i in plan.geofence_items] == []  # flown over: not fenced


def test_an_ed269_route_that_climbs_at_the_start_takes_off_to_the_top(tmp_path, mission_raw):
    # Cheap climbs in a band up to 130 m: up over everything at the start, down at the end.
    src = EXAMPLES / "ed269-example.json"
    plan, out = tmp_path / "up.plan", tmp_path / "up.json"
    assert main(["plan", str(src), "--start", "-0.505,51.470", "--goal", "-0.430,51.4745",
                 "--altitude", "40", "--band", "0,130", "--clearance", "30",
                 "--vertical-clearance", "5", "--climb-cost", "0.1", "--descent-cost", "0.1",
                 "-o", str(plan), "-o", str(out)]) == 0
    route = np.array(json.loads(out.read_text())["results"][0]["path_lonlat"])
    assert route[1, :2].tolist() == route[0, :2].tolist() and route[1, 2] > 120
    items = mission_raw.import_qgroundcontrol_mission(str(plan)).mission_items
    assert _as_rows(items) == _want(route)
    assert items[0].command == 22 and items[0].z == pytest.approx(route[1, 2])


def _attrs(dom, cls, attr):
    tags = re.findall(rf'<path [^>]*class="{cls}[ "][^>]*>', dom)
    return [html.unescape(m) for t in tags for m in re.findall(rf'{attr}="([^"]*)"', t)]


def test_the_ed269_example_map_opens_in_chromium(tmp_path, capsys):
    page = tmp_path / "route.html"
    assert main(["plan", str(EXAMPLES / "ed269-example.json"), "--start", "-0.505,51.470",
                 "--goal", "-0.430,51.4745", "--at", "2022-06-18T20:00:00Z", "--authorised",
                 "EXA0004", "--altitude", "40", "--home-amsl", "25", "--clearance", "30",
                 "--vertical-clearance", "5", "-o", str(page)]) == 0
    capsys.readouterr()
    dom = dump_dom(page, tmp_path / "profile")
    errors = re.search(r'<pre id="igpath-errors">(.*?)</pre>', dom, re.S)
    assert errors and html.unescape(errors.group(1)) == ""
    assert 'data-igpath-ready="1"' in dom
    tips = _attrs(dom, "igpath-zone", "data-tooltip")
    assert len(tips) == 8  # one per volume, avoided or ignored
    assert any("ignored: authorised (EXA0004)" in t for t in tips)
    assert any("ignored: 50–120 m above home is above the flight band" in t for t in tips)
    assert any("ignored: not active at 2022-06-18T20:00:00Z" in t for t in tips)
    assert sum("avoided: PROHIBITED, active at 2022-06-18T20:00:00Z" in t for t in tips) == 3
    assert len(_attrs(dom, "igpath-route", "data-waypoints")) == 1
    png = screenshot(page, tmp_path / "profile", tmp_path / "shot.png")
    import matplotlib.image

    rgb = (matplotlib.image.imread(png)[..., :3] * 255).astype(np.uint8)
    assert len(np.unique(rgb.reshape(-1, 3), axis=0)) > 20  # drawn, not blank
