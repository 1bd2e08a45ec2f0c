"""The .html map in headless Chromium, offline: drawn, no script error, not blank."""

import html
import re

import numpy as np
import pytest
from _chromium import dump_dom, screenshot
from _mission_clients import as_output

from igpath.io import write_output
from igpath.io.formats import html_map
from igpath.io.mission import GeoMission, MissionZone

HOSTILE = "</script><img src=x onerror=\"igpathReport('injected')\"> & <b>"


def _attrs(dom, cls, attr):
    tags = re.findall(rf'<path [^>]*class="{cls}[ "][^>]*>', dom)
    return [html.unescape(m) for t in tags for m in re.findall(rf'{attr}="([^"]*)"', t)]


def _errors(dom):
    match = re.search(r'<pre id="igpath-errors">(.*?)</pre>', dom, re.S)
    assert match, "the error collector is missing"
    return html.unescape(match.group(1))


@pytest.fixture(scope="module")
def mission(planned):
    sc, res = planned
    zones = list(sc.zones) + [
        MissionZone(HOSTILE, circle=(-0.47, 51.47, 300.0), lower_m=50.0, upper_m=120.0,
                    restriction="REQ_AUTHORISATION", reason="authorisation required"),
        MissionZone("Park", [np.array([[-0.44, 51.46], [-0.43, 51.46], [-0.43, 51.465]])],
                    restriction="NO_RESTRICTION", avoided=False, reason="no restriction")]
    alts = np.linspace(40.0, 80.0, len(res.lonlat)).round(1)
    return GeoMission(res.lonlat, zones, altitudes=alts, name="Heathrow test",
                      properties={"method": "igp", "length_m": res.result.length,
                                  "min_clearance_m": res.clearance_m})


@pytest.fixture(scope="module")
def page(mission, tmp_path_factory):
    path = tmp_path_factory.mktemp("map") / "route.html"
    write_output(path, as_output(mission))
    return path


@pytest.fixture(scope="module")
def dom(page, tmp_path_factory):
    return dump_dom(page, tmp_path_factory.mktemp("profile"))


def test_the_page_is_self_contained(page):
    text = page.read_text()
    assert not re.search(r'<(script|link|img)[^>]+(src|href)=', text)
    assert "Leaflet 1.9.4" in text  # inlined, with its copyright line
    assert "sourceMappingURL" not in text


def test_it_draws_offline_without_a_script_error(dom):
    assert _errors(dom) == ""
    assert 'data-igpath-ready="1"' in dom


def test_every_zone_is_drawn_with_its_tooltip(dom, mission):
    names = _attrs(dom, "igpath-zone", "data-name")
    assert names == [z.name or z.label for z in mission.zones]
    tips = _attrs(dom, "igpath-zone", "data-tooltip")
    assert tips[-2] == (f"{HOSTILE} | REQ_AUTHORISATION, 50 m to 120 m above home | "
                        "avoided: authorisation required")
    assert tips[-1] == "Park | NO_RESTRICTION, ground to unlimited | ignored: no restriction"
    assert all("NO_FLY, ground to unlimited | avoided: no-fly zone" in t for t in tips[:-2])


def test_the_route_and_each_waypoint_altitude_are_drawn(dom, mission):
    assert _attrs(dom, "igpath-route", "data-waypoints") == [str(len(mission.route))]
    alts = [float(a) for a in _attrs(dom, "igpath-waypoint", "data-altitude")]
    assert alts == mission.altitudes.tolist()
    labels = _attrs(dom, "igpath-waypoint", "data-label")
    assert labels[0] == "start: take-off to 40 m" and labels[-1] == "goal: 80 m, then land"
    assert dom.count('class="leaflet-tooltip igpath-label') == len(mission.route)


def test_the_screenshot_is_not_blank(page, tmp_path):
    import matplotlib.image

    png = screenshot(page, tmp_path / "profile", tmp_path / "shot.png")
    rgb = (matplotlib.image.imread(png)[..., :3] * 255).round().astype(int)
    assert rgb.shape[:2] == (700, 1000)
    colours, counts = np.unique(rgb.reshape(-1, 3), axis=0, return_counts=True)
    assert len(colours) > 100 and counts.max() < 0.97 * rgb.shape[0] * rgb.shape[1]

    def near(hex_colour):
        target = np.array([int(hex_colour[i:i + 2], 16) for i in (1, 3, 5)])
        return int((np.abs(rgb - target).max(axis=2) <= 12).sum())

    assert near("#1f4fd1") > 200  # the route
    assert near(html_map.RESTRICTION_COLOURS["NO_FLY"]) > 200  # zone outlines
    assert near(html_map.RESTRICTION_COLOURS["REQ_AUTHORISATION"]) > 50


def test_a_script_error_would_be_caught(mission, tmp_path, monkeypatch):
    # The collector is what the tests above trust: show that it reports a real error.
    monkeypatch.setattr(html_map, "_PAGE_SCRIPT", html_map._PAGE_SCRIPT.replace(
        "var map = L.map(", "notAFunction(); var map = L.map("))
    path = tmp_path / "broken.html"
    write_output(path, as_output(mission))
    errors = _errors(dump_dom(path, tmp_path / "profile"))
    assert "notAFunction is not defined" in errors


def test_a_route_without_zones_and_with_many_waypoints_draws(tmp_path):
    lon = np.linspace(-0.5, -0.4, 60)
    route = np.column_stack([lon, 51.4 + 0.01 * np.sin(lon * 200), np.full(60, 30.0)])
    path = tmp_path / "plain.html"
    write_output(path, as_output(GeoMission(route, end="loiter")))
    dom = dump_dom(path, tmp_path / "profile")
    assert _errors(dom) == "" and 'data-igpath-ready="1"' in dom
    assert _attrs(dom, "igpath-zone", "data-name") == []
    assert len(_attrs(dom, "igpath-waypoint", "data-altitude")) == 60
    assert 'class="leaflet-tooltip igpath-label' not in dom  # labels on hover only


def test_an_ed269_selection_from_the_file_to_the_map(tmp_path):
    # The README's walk-through: ED-269 zones selected for one flight, a 2-D route at 40 m
    # around the volumes that meet the flight band, the mission and the map.
    from datetime import UTC, datetime
    from pathlib import Path

    from igpath.airspace import read_zones, select_zones
    from igpath.io.geoenv import GeoEnvironment
    from igpath.io.geojson import GeoScenario, NoFlyZone

    example = Path(__file__).parents[3] / "examples" / "ed269-example.json"
    sel = select_zones(read_zones(example).zones, at=datetime(2026, 6, 20, 12, tzinfo=UTC),
                       authorised=["EXA0004"], home_amsl_m=25.0, band=(0, 40))
    avoid = GeoScenario([NoFlyZone(k, [v.rings[0]], name=v.label)
                         for k, v in enumerate(sel.avoided_volumes())])
    res = GeoEnvironment(avoid, 30.0, start=(-0.505, 51.470), goal=(-0.420, 51.4705)).plan()
    assert res.success
    mission = GeoMission(res.lonlat, sel.decisions, altitude=40.0)
    page = tmp_path / "ed269.html"
    write_output(page, as_output(mission))
    dom = dump_dom(page, tmp_path / "profile")
    assert _errors(dom) == ""
    tips = _attrs(dom, "igpath-zone", "data-tooltip")
    assert len(tips) == len(sel.decisions)
    assert any("REQ_AUTHORISATION" in t and "ignored: authorised (EXA0004)" in t for t in tips)
    assert any("50 m to 120 m above home | ignored: 50–120 m above home is above" in t
               for t in tips)
    assert any("ignored: not active at 2026-06-20T12:00:00Z" in t for t in tips)
    fenced = {z.name for z in mission.fenced_zones()}
    assert fenced == {v.decision.zone.name for v in sel.avoided_volumes()}
