"""A circle's polygon contains the circle (every edge outside it), and not by much."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st
from pyproj import Geod

from igpath import InvalidInputError
from igpath.airspace.circles import MAX_SIDES, MIN_SIDES, circle_polygon
from igpath.io.projection import LocalProjection

_GEOD = Geod(ellps="WGS84")


def _geodesic_circle(lon: float, lat: float, radius: float, n: int = 2000) -> np.ndarray:
    az = np.linspace(0.0, 360.0, n, endpoint=False)
    lons, lats, _ = _GEOD.fwd(np.full(n, lon), np.full(n, lat), az, np.full(n, radius))
    return np.column_stack([lons, lats])


def _edge_points(ring: np.ndarray, per_edge: int = 50) -> np.ndarray:
    """Points along every edge, straight in lon/lat (the edges as handed on)."""
    nxt = np.roll(ring, -1, axis=0)
    t = np.linspace(0.0, 1.0, per_edge, endpoint=False)[:, None, None]
    return (ring[None] + t * (nxt - ring)[None]).reshape(-1, 2)


@settings(max_examples=40)
@given(lon=st.floats(-179.0, 179.0), lat=st.floats(-80.0, 80.0),
       radius=st.sampled_from([1.0, 30.0, 500.0, 5_000.0, 50_000.0, 200_000.0]),
       tolerance=st.sampled_from([0.1, 1.0, 10.0]))
def test_every_edge_lies_outside_the_circle(lon: float, lat: float, radius: float,
                                            tolerance: float) -> None:
    try:
        ring = circle_polygon(np.array([lon, lat]), radius, tolerance_m=tolerance)
    except InvalidInputError as exc:
        # Refused only near the antimeridian: a slightly larger circle reaches it.
        assert "reaches the antimeridian" in str(exc)
        lons = _geodesic_circle(lon, lat, radius * 1.02 + tolerance + 1.0)[:, 0]
        assert np.abs(np.diff(lons)).max() > 180.0 or np.abs(lons).max() >= 180.0
        return
    assert MIN_SIDES <= len(ring) <= MAX_SIDES
    # Geodesic distance from the centre of points along every lon/lat-straight edge.
    pts = _edge_points(ring)
    n = len(pts)
    _, _, dist = _GEOD.inv(np.full(n, lon), np.full(n, lat), pts[:, 0], pts[:, 1])
    assert dist.min() >= radius
    # ... and the polygon is not much bigger than asked (sides capped for huge circles).
    sides = len(ring)
    allowed = max(tolerance, radius * (1 / math.cos(math.pi / sides) - 1)) + 0.01
    assert dist.max() <= radius / math.cos(math.pi / sides) + allowed
    # The geodesic circle itself is inside the polygon (planar in lon/lat, as RFC 7946 reads).
    poly = shapely.Polygon(ring)
    assert poly.is_valid
    assert shapely.contains(poly, shapely.points(_geodesic_circle(lon, lat, radius))).all()


def test_counter_clockwise_and_projected_distance_exact_at_the_centre() -> None:
    ring = circle_polygon(np.array([-0.45, 51.47]), 500.0)
    assert shapely.LinearRing(ring).is_ccw
    xy = LocalProjection(-0.45, 51.47).forward(ring)
    r = np.hypot(xy[:, 0], xy[:, 1])
    assert np.ptp(r) < 1e-6 and 500.0 < r.min() < 502.0


def test_a_smaller_tolerance_gives_more_sides() -> None:
    c = np.array([10.0, 45.0])
    assert len(circle_polygon(c, 1000.0, tolerance_m=0.1)) > len(circle_polygon(c, 1000.0))


@pytest.mark.parametrize("radius", [0.0, -5.0, math.nan, math.inf, 3e5])
def test_bad_radii_are_refused(radius: float) -> None:
    with pytest.raises(InvalidInputError, match="radius"):
        circle_polygon(np.array([0.0, 0.0]), radius)


def test_a_bad_tolerance_is_refused() -> None:
    with pytest.raises(InvalidInputError, match="tolerance_m"):
        circle_polygon(np.array([0.0, 0.0]), 10.0, tolerance_m=0.0)


def test_a_circle_across_the_antimeridian_is_refused() -> None:
    with pytest.raises(InvalidInputError, match=r"circle at \(179\.9, 0\) radius 50000 m: "
                                                r"reaches the antimeridian"):
        circle_polygon(np.array([179.9, 0.0]), 50_000.0)
    assert len(circle_polygon(np.array([179.0, 0.0]), 50_000.0)) >= MIN_SIDES  # 111 km away
