"""airspace.planning: the selection's avoided volumes as 3-D zones, planned and checked."""

import math
from datetime import UTC, datetime
from pathlib import Path

import numpy as np
import pytest
import shapely

from igpath.airspace import parse_ed269, read_zones, select_zones
from igpath.airspace.planning import AirspaceEnvironment, selection_scenario
from igpath.errors import InvalidInputError

EXAMPLE = Path(__file__).parents[2] / "examples" / "ed269-example.json"
SATURDAY_EVENING = datetime(2022, 6, 18, 20, tzinfo=UTC)
START, GOAL = (-0.505, 51.470), (-0.430, 51.4745)


def _volume(lower, upper, ring):
    return {"uomDimensions": "M", "lowerLimit": lower, "upperLimit": upper,
            "lowerVerticalReference": "AGL", "upperVerticalReference": "AGL",
            "horizontalProjection": {"type": "Polygon", "coordinates": [ring]}}


SQUARE = [[0.0, -0.002], [0.004, -0.002], [0.004, 0.002], [0.0, 0.002], [0.0, -0.002]]


def _zones(*volumes, restriction="PROHIBITED"):
    return parse_ed269({"features": [{"identifier": "Z1", "name": "Square",
                                      "restriction": restriction,
                                      "geometry": list(volumes)}]}).zones


def test_selection_scenario_keeps_a_floor_above_the_ground_and_a_finite_ceiling_only():
    zones = _zones(_volume(0, 120, SQUARE), _volume(50, 100000, SQUARE))
    sel = select_zones(zones, band=(0, 200))
    sc = selection_scenario(sel)
    assert [z.properties.get("lower_m") for z in sc.zones] == [None, 50.0]
    assert [z.properties.get("upper_m") for z in sc.zones] == [120.0, 100000.0]
    assert [z.label for z in sc.zones] == ["feature 0 (Z1 'Square') volume 0",
                                           "feature 0 (Z1 'Square') volume 1"]
    assert all(z.decision.avoided for z in sc.zones)


def test_only_avoided_volumes_become_zones():
    sel = select_zones(read_zones(EXAMPLE).zones, at=SATURDAY_EVENING, authorised=["EXA0004"],
                       home_amsl_m=25.0, band=(0, 40))
    sc = selection_scenario(sel)
    assert [z.decision for z in sc.zones] == sel.avoided
    assert {z.properties["identifier"] for z in sc.zones} == {"EXA0001", "EXA0002", "EXA0006"}


def test_the_band_is_ground_to_cruise_by_default_and_beta_is_the_selection_margin():
    zones = _zones(_volume(50, 120, SQUARE))
    low = AirspaceEnvironment(zones, 10.0, start=(-0.003, 0.0), goal=(0.007, 0.0), altitude=40,
                              vertical_clearance=5)
    assert low.selection.band == (0.0, 40.0) and not low.selection.decisions[0].avoided
    res = low.plan()
    assert res.success and res.altitudes_m.tolist() == [40.0, 40.0]  # straight under it
    # With β = 15 the floor (50 − 15 = 35) reaches into the band: avoided, and the layered
    # planner descends to 35 m to pass beneath it (cheaper than the detour).
    high = AirspaceEnvironment(zones, 10.0, start=(-0.003, 0.0), goal=(0.007, 0.0),
                               altitude=40, vertical_clearance=15)
    assert high.selection.decisions[0].avoided
    res = high.plan()
    assert res.success and res.altitudes_m.tolist() == [40.0, 35.0, 35.0, 40.0]
    assert shapely.LineString(res.lonlat[1:3]).intersects(shapely.Polygon(SQUARE))
    level = AirspaceEnvironment(zones, 10.0, start=(-0.003, 0.0), goal=(0.007, 0.0),
                                altitude=40, band=(40, 40), vertical_clearance=15)
    around = level.plan()  # held at 40 m: around the square
    assert around.success and np.all(around.altitudes_m == 40.0)
    assert not shapely.LineString(around.lonlat).intersects(shapely.Polygon(SQUARE))


def test_a_band_lets_the_route_climb_over_a_low_zone():
    zones = _zones(_volume(0, 30, [[0.0, -0.05], [0.004, -0.05], [0.004, 0.05], [0.0, 0.05],
                                   [0.0, -0.05]]))
    genv = AirspaceEnvironment(zones, 10.0, start=(-0.003, 0.0), goal=(0.007, 0.0), altitude=20,
                               band=(0, 120), vertical_clearance=5)
    res = genv.plan("layered")
    assert res.success and res.altitudes_m.max() == pytest.approx(35.0)
    assert res.result.climb == pytest.approx(15.0) and res.result.descent == pytest.approx(15.0)


def test_the_example_route_keeps_its_clearance_from_every_avoided_volume():
    genv = AirspaceEnvironment(read_zones(EXAMPLE).zones, 30.0, start=START, goal=GOAL,
                               at=SATURDAY_EVENING, authorised=["EXA0004"], home_amsl_m=25.0,
                               altitude=40, vertical_clearance=5)
    res = genv.plan()
    assert res.success and res.clearance_m >= 30.0
    assert np.all(res.altitudes_m == 40.0)
    route = genv.projection.forward(res.lonlat)
    for volume in genv.selection.avoided_volumes():
        footprint = volume.footprint_in(genv.projection)
        # Metres in the planning frame overstate true distances by at most genv.scale.
        assert shapely.distance(shapely.LineString(route), footprint) >= 30.0 * (1 - 1e-6)


def test_a_start_inside_an_avoided_zone_names_it():
    with pytest.raises(InvalidInputError, match=r"start .* inside no-fly zone feature 0 "
                                                r"\(EXA0001 'Example prison \(made-up\)'\) "
                                                r"\(ground to 121.92 m"):
        AirspaceEnvironment(read_zones(EXAMPLE).zones, 30.0, start=(-0.485, 51.472), goal=GOAL,
                            altitude=40)


@pytest.mark.parametrize("kwargs, match", [
    ({"altitude": math.nan}, "altitude"),
    ({"at": datetime(2022, 6, 18, 20)}, "has no timezone"),
    ({"band": (50, 10)}, "band"),
    ({"home_amsl_m": math.inf}, "home AMSL"),
])
def test_bad_flight_settings_are_refused(kwargs, match):
    settings = {"altitude": 40.0, **kwargs}
    with pytest.raises(InvalidInputError, match=match):
        AirspaceEnvironment(read_zones(EXAMPLE).zones, 30.0, start=START, goal=GOAL, **settings)


def test_the_default_band_reaches_the_highest_end():
    zones = _zones(_volume(50, 120, SQUARE))
    env = AirspaceEnvironment(zones, 10.0, start=(-0.003, 0.0), goal=(0.007, 0.0), altitude=40,
                              start_altitude=90, vertical_clearance=5)
    assert env.selection.band == (0.0, 90.0) and env.selection.decisions[0].avoided
    res = env.plan()
    assert res.success and res.altitudes_m[0] == 90.0 and res.altitudes_m[-1] == 40.0
    with pytest.raises(InvalidInputError, match="start altitude"):
        AirspaceEnvironment(zones, 10.0, start=(-0.003, 0.0), goal=(0.007, 0.0),
                            start_altitude=float("nan"))
