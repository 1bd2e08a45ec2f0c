"""The mission model: items in flying order, altitudes, end actions, zones and fencing."""

import math

import numpy as np
import pytest

from igpath import InvalidInputError
from igpath.io.mission import (
    MAV_CMD_DO_CHANGE_SPEED,
    MAV_CMD_NAV_LAND,
    MAV_CMD_NAV_LOITER_UNLIM,
    MAV_CMD_NAV_RETURN_TO_LAUNCH,
    MAV_CMD_NAV_TAKEOFF,
    MAV_CMD_NAV_WAYPOINT,
    EndAction,
    GeoMission,
    MissionOptions,
    MissionZone,
    check_mission_options,
    mission_items,
)

ROUTE = np.array([[-0.50, 51.40], [-0.49, 51.41], [-0.48, 51.41], [-0.47, 51.40]])
SQUARE = np.array([[-0.486, 51.402], [-0.484, 51.402], [-0.484, 51.404], [-0.486, 51.404]])


@pytest.mark.parametrize(("end", "last"), [
    ("land", [MAV_CMD_NAV_LAND]), ("rtl", [MAV_CMD_NAV_RETURN_TO_LAUNCH]),
    ("loiter", [MAV_CMD_NAV_LOITER_UNLIM]), ("none", [])])
def test_items_take_off_fly_the_route_and_end(end, last):
    items = mission_items(GeoMission(ROUTE, altitude=45.0, end=end))
    assert [i.command for i in items] == [MAV_CMD_NAV_TAKEOFF] + [MAV_CMD_NAV_WAYPOINT] * 3 + last
    takeoff = items[0]
    assert takeoff.params[4:] == (51.40, -0.50, 45.0)
    for item, (lon, lat) in zip(items[1:4], ROUTE[1:], strict=True):
        assert item.params[4:] == (lat, lon, 45.0) and item.frame == 3
    if end == "land":
        assert items[-1].params[4:] == (51.40, -0.47, 0.0)
    if end == "loiter":
        assert items[-1].params[4:] == (51.40, -0.47, 45.0)
    if end == "rtl":
        assert items[-1].params == (0.0,) * 7 and items[-1].frame == 2


def test_speed_comes_after_take_off_and_acceptance_radius_on_every_waypoint():
    items = mission_items(GeoMission(ROUTE, speed=7.5, acceptance_radius=3.0))
    assert [i.command for i in items[:2]] == [MAV_CMD_NAV_TAKEOFF, MAV_CMD_DO_CHANGE_SPEED]
    assert items[1].params[:3] == (1.0, 7.5, -1.0)
    assert all(i.params[1] == 3.0 for i in items if i.command == MAV_CMD_NAV_WAYPOINT)


def test_each_waypoint_flies_at_its_own_altitude():
    alts = [30.0, 80.0, 80.0, 40.0]
    for mission in (GeoMission(np.column_stack([ROUTE, alts])),
                    GeoMission(ROUTE, altitudes=alts)):
        items = mission_items(mission)
        assert [i.params[6] for i in items] == [30.0, 80.0, 80.0, 40.0, 0.0]
        np.testing.assert_array_equal(mission.route3d[:, 2], alts)


def test_a_climb_at_the_start_is_the_take_off_and_a_descent_onto_the_goal_the_landing():
    route = np.array([[-0.5, 51.4, 0.0], [-0.5, 51.4, 50.0], [-0.49, 51.4, 50.0],
                      [-0.48, 51.4, 50.0], [-0.48, 51.4, 0.0]])
    items = mission_items(GeoMission(route))
    assert [i.command for i in items] == [22, 16, 16, 21]
    assert items[0].params[6] == 50.0
    with pytest.raises(InvalidInputError, match="waypoint 4 is at 0 m"):
        mission_items(GeoMission(route, end="loiter"))


@pytest.mark.parametrize(("kwargs", "reason"), [
    ({"route": np.column_stack([ROUTE, [0.0, 10, 10, 10]])}, "take-off altitude"),
    ({"route": np.column_stack([ROUTE, [10.0, -1, 10, 10]])}, "waypoint 1 has altitude -1"),
    ({"route": np.column_stack([ROUTE, [10.0, np.nan, 10, 10]])}, "waypoint 1 has altitude nan"),
    ({"route": ROUTE, "altitudes": [1.0, 2.0]}, "one per waypoint"),
    ({"route": ROUTE, "altitude": 0.0}, "altitude: must be > 0"),
    ({"route": ROUTE, "altitude": math.nan}, "altitude: must be > 0 .*got nan"),
    ({"route": ROUTE, "altitude": "60"}, "altitude: expected a number, got '60'"),
    ({"route": ROUTE, "altitude": True}, "altitude: expected a number, got True"),
    ({"route": ROUTE, "altitude": math.inf}, "altitude: must be finite, got inf"),
    ({"route": ROUTE, "speed": -1.0}, "speed: must be > 0"),
    ({"route": ROUTE, "acceptance_radius": -2.0}, "acceptance_radius: must be >= 0"),
    ({"route": ROUTE, "end": "crash"}, "end: .*'land', 'rtl', 'loiter', 'none'"),
    ({"route": np.zeros((1, 2))}, "route: expected"),
    ({"route": [[0, 0], [1]]}, "route: wrong shape"),
    ({"route": "ab"}, "route: expected numbers"),
    ({"route": ROUTE, "home_altitude": "x"}, "home_altitude: expected a number"),
])
def test_bad_missions_are_refused_naming_the_input(kwargs, reason):
    with pytest.raises(InvalidInputError, match=reason):
        GeoMission(**kwargs)


def test_options_accept_numpy_scalars_and_convert_once():
    options = check_mission_options(altitude=np.float32(50), speed=np.int64(4), end="loiter")
    assert options == MissionOptions(50.0, 4.0, 0.0, EndAction.LOITER, 0.0)
    assert type(options.altitude) is float and type(options.speed) is float
    with pytest.raises(InvalidInputError, match="mission: unknown option 'height'; valid "
                                                "options: altitude, speed"):
        check_mission_options(height=50)


def test_only_zones_covering_the_whole_flight_are_fenced():
    zones = [MissionZone("all", [SQUARE]), MissionZone("low", [SQUARE], upper_m=120.0),
             MissionZone("ring", [SQUARE], lower_m=50.0, upper_m=300.0),
             MissionZone("tall", [SQUARE], upper_m=500.0),
             MissionZone("free", [SQUARE], avoided=False, reason="NO_RESTRICTION")]
    fenced = GeoMission(np.column_stack([ROUTE, [40.0, 150, 150, 40]]), zones).fenced_zones()
    assert [z.name for z in fenced] == ["all", "tall"]
