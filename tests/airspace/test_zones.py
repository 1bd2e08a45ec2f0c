"""The neutral zone model: restrictions, limits, volumes, labels."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely

from igpath import InvalidInputError
from igpath.airspace.zones import (
    FEET_M,
    GeoZone,
    Limit,
    Restriction,
    VerticalReference,
    ZoneVolume,
)

_AGL0 = Limit(0.0, VerticalReference.AGL)
_AGL120 = Limit(120.0, VerticalReference.AGL)


@pytest.mark.parametrize("text, member", [
    ("PROHIBITED", Restriction.PROHIBITED), ("REQ_AUTHORISATION", Restriction.REQ_AUTHORISATION),
    ("REQ_AUTHORIZATION", Restriction.REQ_AUTHORISATION),
    (" conditional ", Restriction.CONDITIONAL),
    ("No_Restriction", Restriction.NO_RESTRICTION)])
def test_restrictions_in_either_spelling(text: str, member: Restriction) -> None:
    assert Restriction.parse(text, "restriction") is member


@pytest.mark.parametrize("value", ["FORBIDDEN", "", None, 3, ["PROHIBITED"]])
def test_unknown_restrictions_are_refused_listing_the_choices(value: object) -> None:
    with pytest.raises(InvalidInputError, match="^feature 2: restriction: .*PROHIBITED, "
                                                "REQ_AUTHORISATION, CONDITIONAL, NO_RESTRICTION"):
        Restriction.parse(value, "feature 2: restriction")


def test_a_foot_is_exact() -> None:
    assert FEET_M == 0.3048 and 400 * FEET_M == pytest.approx(121.92, abs=1e-12)


def test_limits_print_their_reference() -> None:
    assert str(Limit(50.0, VerticalReference.AMSL)) == "50 m AMSL"
    assert str(Limit(math.inf, VerticalReference.AGL)) == "unlimited"


def test_a_volume_is_a_polygon_or_a_circle_not_both() -> None:
    ring = np.array([[0, 0], [1, 0], [0, 1]], float)
    with pytest.raises(InvalidInputError):
        ZoneVolume(_AGL0, _AGL120)
    with pytest.raises(InvalidInputError):
        ZoneVolume(_AGL0, _AGL120, exterior=ring, center=np.array([0.0, 0.0]), radius_m=5.0)


def test_polygon_footprint_keeps_holes_and_circle_footprint_contains_the_circle() -> None:
    outer = np.array([[0, 0], [0.01, 0], [0.01, 0.01], [0, 0.01]], float)
    hole = np.array([[0.004, 0.004], [0.004, 0.006], [0.006, 0.006], [0.006, 0.004]], float)
    poly = ZoneVolume(_AGL0, _AGL120, exterior=outer, holes=(hole,))
    rings = poly.footprint()
    assert len(rings) == 2 and rings[1] is hole and not poly.is_circle
    assert "1 hole(s)" in poly.describe()
    circle = ZoneVolume(_AGL0, _AGL120, center=np.array([5.0, 45.0]), radius_m=100.0)
    (ring,) = circle.footprint()
    assert circle.is_circle and "circle r=100 m" in circle.describe()
    # A point 99.9 m north of the centre is inside; the centre too.
    north = np.array([5.0, 45.0 + 99.9 / 111_132.0])
    assert shapely.Polygon(ring).contains(shapely.points([[5.0, 45.0], north])).all()


def test_labels_name_index_key_and_name() -> None:
    vol = ZoneVolume(_AGL0, _AGL120, center=np.array([0.0, 0.0]), radius_m=1.0)
    zone = GeoZone(3, "EGX1", "Park", Restriction.PROHIBITED, (vol,), key="EGX1#2")
    assert zone.label == "feature 3 (EGX1#2 'Park')"
    assert GeoZone(0, "", "", Restriction.PROHIBITED, (vol,)).label == "feature 0"
