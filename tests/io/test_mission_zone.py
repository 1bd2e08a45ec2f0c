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
    ({"circle": (0.0, 0.0, -5.0)}, "circle radius must be > 0"),
    ({"rings": [SQUARE], "lower_m": 120.0, "upper_m": 50.0}, "lower_m 120 is not below"),
    ({"rings": [SQUARE], "upper_m": "high"}, "upper_m: expected a finite number"),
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
