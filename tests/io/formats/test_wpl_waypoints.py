"""The QGC WPL 110 .waypoints writer, through pymavlink's loader and MAVSDK's importer."""

import numpy as np
import pytest
from _mission_clients import as_output, assert_same_items, expected_items, imported_items
from hypothesis import given, settings
from hypothesis import strategies as st
from pymavlink import mavwp

from igpath.io import write_output
from igpath.io.formats.wpl_waypoints import waypoints_text
from igpath.io.mission import GeoMission

HOME_ROW = {"command": 16, "frame": 0, "params": (0.0, 0.0, 0.0, 0.0)}


def load_waypoints(path):
    loader = mavwp.MAVWPLoader()
    count = loader.load(str(path))
    return count, [loader.wp(i) for i in range(loader.count())]


@pytest.mark.parametrize("speed", [None, 7.5])
def test_waypoints_load_in_pymavlink(planned, tmp_path, speed):
    sc, res = planned
    mission = GeoMission(res.lonlat, sc.zones, altitude=45.0, speed=speed, acceptance_radius=3.0,
                         home_altitude=25.0)
    path = tmp_path / "m.waypoints"
    write_output(path, as_output(mission))
    count, items = load_waypoints(path)
    route = mission.route
    extra = 0 if speed is None else 1
    assert count == 1 + 1 + extra + (len(route) - 1) + 1  # home, take-off, speed, wps, land
    home, takeoff = items[0], items[1]
    assert (home.seq, home.current, home.frame, home.command) == (0, 1, 0, 16)
    assert (home.x, home.y, home.z) == pytest.approx((route[0, 1], route[0, 0], 25.0), abs=1e-6)
    assert (takeoff.command, takeoff.frame, takeoff.z) == (22, 3, 45.0)
    if speed is not None:
        sp = items[2]
        assert (sp.command, sp.frame, sp.param2) == (178, 2, speed)
    wps, land = items[2 + extra:-1], items[-1]
    assert [w.seq for w in wps] == list(range(2 + extra, count - 1))
    assert all(w.command == 16 and w.frame == 3 for w in wps)
    assert all(w.autocontinue == 1 and w.current == 0 for w in wps)
    assert all(w.param2 == 3.0 for w in wps)
    np.testing.assert_allclose([[w.x, w.y] for w in wps], route[1:, ::-1], rtol=0, atol=1e-6)
    np.testing.assert_allclose([w.z for w in wps], 45.0, atol=1e-6)
    assert (land.command, land.z) == (21, 0.0)
    assert (land.x, land.y) == pytest.approx((route[-1, 1], route[-1, 0]), abs=1e-6)


def test_waypoints_text_is_twelve_tab_separated_columns(planned):
    sc, res = planned
    lines = waypoints_text(GeoMission(res.lonlat, sc.zones)).splitlines()
    assert lines[0] == "QGC WPL 110"
    assert all(len(line.split("\t")) == 12 for line in lines[1:])


@pytest.mark.parametrize("end", ["land", "rtl", "loiter", "none"])
def test_mavsdk_imports_the_same_items_as_the_plan(planned, mission_raw, tmp_path, end):
    sc, res = planned
    mission = GeoMission(np.column_stack([res.lonlat, np.linspace(30, 90, len(res.lonlat))]),
                         sc.zones, speed=5.0, end=end, home_altitude=12.0)
    path = tmp_path / "m.waypoints"
    write_output(path, as_output(mission))
    data = mission_raw.import_mission_planner_mission(str(path))
    got = imported_items(data.mission_items)
    home = mission.route[0]
    want = [{**HOME_ROW, "x": round(home[1] * 1e7), "y": round(home[0] * 1e7), "z": 12.0}]
    # .waypoints has no "leave the yaw alone": it writes the .plan's NaN yaw as 0.
    want += [{**row, "params": tuple(0.0 if p != p else p for p in row["params"])}
             for row in expected_items(mission)]
    assert_same_items(got, want)


@settings(max_examples=25, deadline=None)
@given(st.lists(st.tuples(st.floats(-179.9, 179.9), st.floats(-89.9, 89.9)),
                min_size=2, max_size=12),
       st.floats(1.0, 500.0))
def test_any_route_round_trips_through_pymavlink(tmp_path_factory, points, altitude):
    mission = GeoMission(np.array(points), (), altitude=altitude, end="none")
    path = tmp_path_factory.mktemp("wp") / "r.waypoints"
    write_output(path, as_output(mission))
    count, items = load_waypoints(path)
    flown = items[2:]  # after home and take-off
    assert count == len(items) == 2 + len(flown)
    np.testing.assert_allclose([[items[1].y, items[1].x]], [points[0]], rtol=0, atol=1e-6)
    k = 0  # a repeat of the start is part of the take-off (a vertical climb there)
    while k + 1 < len(points) and points[k + 1] == points[0]:
        k += 1
    np.testing.assert_allclose(np.reshape([[w.y, w.x] for w in flown], (-1, 2)),
                               np.reshape(points[k + 1:], (-1, 2)), rtol=0, atol=1e-6)
    np.testing.assert_allclose([w.z for w in items[1:]], altitude, atol=1e-6)
