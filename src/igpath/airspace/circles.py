"""Circular zones as polygons that contain them, so a clearance kept from one is kept from both.

A published circle is the set of points within ``radius`` metres (geodesic) of its centre.
In an azimuthal equidistant projection centred on it distances from the centre are exact, so
the circle is a true circle there, and a regular polygon whose *edges* are tangent to a
slightly larger circle contains it. That projection is polar coordinates of the geodesic from
the centre — (distance, azimuth) — so it is computed with :class:`pyproj.Geod` alone (``fwd``
places a vertex, ``inv`` measures a point), without building a projection per circle. The
polygon is handed on in lon/lat with edges straight in lon/lat (RFC 7946), which bow a little
in the projection; each edge is therefore sampled, and the polygon is grown until every
sampled edge stays outside the circle by a margin.
"""

from __future__ import annotations

import math
from functools import cache
from typing import Any

import numpy as np

from ..errors import InvalidInputError
from ..io.projection import MAX_RADIUS_M

__all__ = ["circle_polygon", "DEFAULT_TOLERANCE_M", "MIN_SIDES", "MAX_SIDES"]

#: How far (metres) a circle's polygon may reach beyond the circle, by default.
DEFAULT_TOLERANCE_M = 1.0

#: Fewest and most sides of a circle's polygon.
MIN_SIDES, MAX_SIDES = 16, 2048

# Points sampled inside each lon/lat edge when checking it stays outside the circle.
_EDGE_SAMPLES = 8
# Kept between every sampled edge and the circle: the sub-chords' own bow and rounding.
_MARGIN_M = 1e-3


def circle_polygon(center: np.ndarray, radius_m: float, *,
                   tolerance_m: float = DEFAULT_TOLERANCE_M) -> np.ndarray:
    """Return a lon/lat polygon that contains a geodesic circle, at most ~``tolerance_m`` bigger.

    Parameters
    ----------
    center : numpy.ndarray
        (lon, lat) degrees.
    radius_m : float
        Metres, > 0 and at most :data:`~igpath.io.projection.MAX_RADIUS_M`.
    tolerance_m : float
        How far beyond the circle the polygon's edges may reach (more sides for less);
        the side count is kept between :data:`MIN_SIDES` and :data:`MAX_SIDES`.

    Returns
    -------
    numpy.ndarray
        The ring, (lon, lat) degrees, shape (N, 2), counter-clockwise, not closed. Every
        point of every edge (straight in lon/lat) lies at least ``radius_m`` (geodesic)
        from ``center``.

    Raises
    ------
    InvalidInputError
        On a bad radius or tolerance, or a polygon that would reach the antimeridian
        (zones crossing it are not supported, as for polygons).

    Examples
    --------
    >>> from igpath.io.projection import LocalProjection
    >>> ring = circle_polygon(np.array([-0.45, 51.47]), 500.0)
    >>> proj = LocalProjection(-0.45, 51.47)
    >>> d = np.hypot(*proj.forward(ring).T)
    >>> bool(d.min() > 500.0), bool(d.max() < 502.0), len(ring)
    (True, True, 50)
    """
    if not (math.isfinite(radius_m) and 0.0 < radius_m <= MAX_RADIUS_M):
        raise InvalidInputError(f"circle radius: must be > 0 and at most {MAX_RADIUS_M:g} m, "
                                f"got {radius_m!r}")
    if not (math.isfinite(tolerance_m) and tolerance_m > 0.0):
        raise InvalidInputError(f"tolerance_m: must be > 0, got {tolerance_m!r}")
    lon, lat = float(center[0]), float(center[1])
    sides = math.ceil(math.pi / math.acos(radius_m / (radius_m + tolerance_m)))
    sides = int(min(max(sides, MIN_SIDES), MAX_SIDES))
    # Azimuths clockwise from north, listed from 90° down, so the ring runs counter-clockwise.
    azimuths = np.mod(90.0 - 360.0 * np.arange(sides) / sides, 360.0)
    need = radius_m + _MARGIN_M + 1e-9 * radius_m
    pad = _MARGIN_M + 1e-9 * radius_m  # room for the edges' bow: usually one pass suffices
    for _ in range(6):
        # The edges of a regular polygon with vertices at R lie at R·cos(π/n) from the centre.
        vertex_r = (radius_m + _MARGIN_M + pad) / math.cos(math.pi / sides)
        lons, lats, _ = _geod().fwd(np.full(sides, lon), np.full(sides, lat), azimuths,
                                    np.full(sides, vertex_r))
        ring = np.column_stack([lons, lats])
        if _crosses_antimeridian(ring):  # its lon/lat-straight edges would go round the world
            raise InvalidInputError(
                f"circle at ({lon:g}, {lat:g}) radius {radius_m:g} m: reaches the antimeridian "
                "(longitude ±180); zones crossing it are not supported")
        closest = _closest_edge_distance(lon, lat, ring)
        if closest >= need:
            return ring
        pad += 2.0 * (need - closest)
    raise InvalidInputError(  # pragma: no cover - only for a circle the projection cannot hold
        f"circle at ({lon:g}, {lat:g}) radius {radius_m:g} m: cannot be bounded by a polygon")


def _crosses_antimeridian(ring: np.ndarray) -> bool:
    """Return True when a ring touches longitude ±180 or an edge spans more than 180°."""
    dlon = np.diff(np.vstack([ring, ring[:1]])[:, 0])
    return bool(np.any(np.abs(ring[:, 0]) >= 180.0) or np.any(np.abs(dlon) > 180.0))


def _closest_edge_distance(lon: float, lat: float, ring: np.ndarray) -> float:
    """Smallest distance (metres) from the centre to the ring's lon/lat-straight edges, sampled.

    Samples are placed in the centre's azimuthal equidistant frame by their geodesic distance
    and azimuth, where the distance to each chord between samples is measured.
    """
    nxt = np.roll(ring, -1, axis=0)
    t = np.arange(_EDGE_SAMPLES + 1)[:, None, None] / _EDGE_SAMPLES
    pts = (ring[None] + t * (nxt - ring)[None]).reshape(-1, 2)  # lon/lat-straight edges
    n = len(pts)
    az, _, dist = _geod().inv(np.full(n, lon), np.full(n, lat), pts[:, 0], pts[:, 1])
    rad = np.radians(np.asarray(az))
    dist = np.asarray(dist)
    xy = np.column_stack([dist * np.sin(rad), dist * np.cos(rad)])
    xy = xy.reshape(_EDGE_SAMPLES + 1, -1, 2)
    a, b = xy[:-1].reshape(-1, 2), xy[1:].reshape(-1, 2)
    ab = b - a
    t_min = np.clip(-np.einsum("ij,ij->i", a, ab) / np.einsum("ij,ij->i", ab, ab), 0.0, 1.0)
    nearest = a + t_min[:, None] * ab
    return float(np.hypot(nearest[:, 0], nearest[:, 1]).min())


@cache
def _geod() -> Any:
    from pyproj import Geod

    return Geod(ellps="WGS84")
