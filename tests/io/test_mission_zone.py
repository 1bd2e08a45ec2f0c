"""MissionZone: checked on construction; circles as containing polygons; zones from readers."""

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st
from pyproj import Geod

from igpath import InvalidInputError
from igpath.io.geojson import NoFlyZone
from igpath.io.mission_zone import MissionZone, as_mission_zone
from igpath.io.projection import LocalProjection

SQUARE = np.array([[-0.486, 51.402], [-0.484, 51.402], [-0.484, 51.404], [-0.486, 51.404]])


def test_zones_from_geojson_keep_limits_from_their_properties():
    zone = NoFlyZone(3, [SQUARE], name="ring", properties={"lower_m": 50, "upper_m": 120})
    mz = as_mission_zone(zone)
    assert (mz.feature, mz.name, mz.lower_m, mz.upper_m) == (3, "ring", 50.0, 120.0)
    assert mz.restriction == "NO_FLY" and mz.avoided and mz.reason == "no-fly zone"
    assert mz.limits_text() == "50 m to 120 m above home"
    assert as_mission_zone(NoFlyZone(0, [SQUARE])).limits_text() == "ground to unlimited"
    assert as_mission_zone(mz) is mz


@pytest.mark.parametrize(("kwargs", "reason"), [
    ({}, "needs a polygon or a circle"),
    ({"circle": (0.0, 0.0, -5.0)}, "circle radius: must be > 0"),
    ({"circle": (0.0, 95.0, 5.0)}, "circle latitude: must be >= -90 and <= 90"),
    ({"rings": [SQUARE], "lower_m": 120.0, "upper_m": 50.0}, "lower_m 120 is not below"),
    ({"rings": [SQUARE], "upper_m": "high"}, "upper_m: expected a number"),
    ({"rings": [SQUARE], "lower_m": np.inf}, "lower_m cannot be inf"),
])
def test_bad_zones_are_refused(kwargs, reason):
    with pytest.raises(InvalidInputError, match=reason):
        MissionZone("z", **kwargs)


@settings(max_examples=20, deadline=None)
@given(st.floats(-170, 170), st.floats(-70, 70), st.floats(1.0, 20_000.0))
def test_a_circle_becomes_a_polygon_that_contains_it(lon, lat, radius):
    zone = MissionZone("c", circle=(lon, lat, radius))
    (ring,) = zone.polygon_rings()
    proj = LocalProjection(lon, lat)
    poly = shapely.Polygon(proj.forward(ring))
    assert poly.exterior.is_ccw
    az = np.linspace(0, 360, 720, endpoint=False)
    clon, clat, _ = Geod(ellps="WGS84").fwd(np.full(720, lon), np.full(720, lat), az,
                                            np.full(720, radius))
    circle = proj.forward(np.column_stack([clon, clat]))
    assert bool(np.all(shapely.covers(poly, shapely.points(circle))))


def test_unbounded_limits_are_none():
    zone = MissionZone("z", [SQUARE], lower_m=-np.inf, upper_m=np.inf)
    assert (zone.lower_m, zone.upper_m) == (None, None)
    with pytest.raises(InvalidInputError, match="upper_m: must be finite, got nan"):
        MissionZone("z", [SQUARE], upper_m=np.nan)


def test_a_volume_decision_becomes_one_zone():
    # The shape of igpath.airspace's per-volume decision, without importing it.
    from types import SimpleNamespace as NS

    source = NS(index=4, identifier="EGR001", name="Park", restriction=NS(value="CONDITIONAL"),
                properties={"message": "m"})
    circle = NS(zone=source, volume=NS(center=np.array([-0.47, 51.42]), radius_m=250.0),
                avoided=True, reason="conditional zone", bottom_m=0.0, top_m=np.inf)
    polygon = NS(zone=source, volume=NS(center=None, exterior=SQUARE, holes=()), avoided=False,
                 reason="not active at 2022-06-18T20:00:00Z", bottom_m=50.0, top_m=120.0)
    a, b = as_mission_zone(circle), as_mission_zone(polygon)
    assert (a.name, a.feature, a.restriction, a.circle, a.rings) == (
        "Park", 4, "CONDITIONAL", (-0.47, 51.42, 250.0), [])
    assert (a.lower_m, a.upper_m, a.avoided, a.reason) == (0.0, None, True, "conditional zone")
    assert a.limits_text() == "ground to unlimited"
    assert b.circle is None and np.array_equal(b.rings[0], SQUARE) and b.holes == [[]]
    assert (b.lower_m, b.upper_m, b.avoided) == (50.0, 120.0, False)
    assert b.limits_text() == "50 m to 120 m above home"
