"""A projected footprint contains every point of its lon/lat edges, holes included."""

from __future__ import annotations

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st

from igpath import InvalidInputError
from igpath.airspace.footprints import project_footprint
from igpath.io.projection import LocalProjection


def _edge_points(ring: np.ndarray, per_edge: int = 400) -> np.ndarray:
    """Points along the lon/lat-straight edges, in ring order."""
    nxt = np.roll(ring, -1, axis=0)
    t = np.linspace(0.0, 1.0, per_edge, endpoint=False)[None, :, None]
    return (ring[:, None, :] + t * (nxt - ring)[:, None, :]).reshape(-1, 2)


@settings(max_examples=30)
@given(lon=st.floats(-170, 170), lat=st.floats(-70, 70), size=st.floats(0.001, 0.3),
       offset=st.tuples(st.floats(-1.0, 1.0), st.floats(-1.0, 1.0)),
       spike=st.floats(0.01, 1.0))
def test_the_projected_polygon_contains_the_lon_lat_edges(lon, lat, size, offset, spike) -> None:
    # A concave ring with a sharp spike and a hole, away from the projection's centre.
    c = np.array([lon, lat])
    outer = c + size * np.array([[-1, -1], [1, -1], [1, 1], [0.0, 0.2], [-spike * 0.05, 1.0],
                                 [-1, 1]])
    hole = c + size * np.array([[-0.5, -0.5], [-0.5, -0.2], [0.5, -0.2], [0.5, -0.5]])
    proj = LocalProjection(lon + offset[0], lat + offset[1] * 0.5)
    poly = project_footprint([outer, hole], proj)
    assert poly.is_valid and len(poly.interiors) == 1
    pts = proj.forward(_edge_points(outer))
    assert poly.covers(shapely.points(pts)).all()
    # The hole's edges stay out of the polygon's interior (the hole only shrinks).
    hole_pts = proj.forward(_edge_points(hole))
    inside_hole = shapely.Polygon(hole_pts).buffer(-0.5)  # the true hole, dense, shrunk
    assert not inside_hole.is_empty and not poly.intersects(inside_hole)
    assert poly.covers(shapely.points(hole_pts)).all()


def test_a_long_edge_far_from_the_centre_is_covered() -> None:
    proj = LocalProjection(0.0, 51.0)
    ring = np.array([[0.5, 51.5], [1.5, 51.5], [1.5, 51.6], [0.5, 51.6]])
    poly = project_footprint([ring], proj)
    assert poly.covers(shapely.points(proj.forward(_edge_points(ring)))).all()
    # ... and is not grown by more than a few centimetres.
    assert poly.area < shapely.Polygon(proj.forward(_edge_points(ring, 50))).buffer(0.05).area


def test_a_bad_bow_is_refused() -> None:
    with pytest.raises(InvalidInputError, match="bow_m"):
        project_footprint([np.array([[0, 0], [1, 0], [0, 1]], float)], LocalProjection(0, 0),
                          bow_m=0.0)
