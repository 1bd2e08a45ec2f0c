"""Circular zones as polygons that contain them, so a clearance kept from one is kept from both.

A published circle is the set of points within ``radius`` metres (geodesic) of its centre.
In an azimuthal equidistant projection centred on it (:class:`~igpath.io.projection.
LocalProjection`) distances from the centre are exact, so the circle is a true circle there,
and a regular polygon whose *edges* are tangent to a slightly larger circle contains it.
The polygon is handed on in lon/lat with edges straight in lon/lat (RFC 7946), which bow a
little in the projection; each edge is therefore sampled, and the polygon is grown until
every sampled edge stays outside the circle by a margin.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import InvalidInputError
from ..io.projection import MAX_RADIUS_M, LocalProjection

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

    Examples
    --------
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
    proj = LocalProjection(lon, lat)
    sides = math.ceil(math.pi / math.acos(radius_m / (radius_m + tolerance_m)))
    sides = int(min(max(sides, MIN_SIDES), MAX_SIDES))
    angles = 2.0 * math.pi * np.arange(sides) / sides
    unit = np.column_stack([np.cos(angles), np.sin(angles)])  # counter-clockwise
    need = radius_m + _MARGIN_M + 1e-9 * radius_m
    pad = 0.0
    for _ in range(6):
        # The edges of a regular polygon with vertices at R lie at R·cos(π/n) from the centre.
        vertex_r = (radius_m + _MARGIN_M + pad) / math.cos(math.pi / sides)
        ring = proj.inverse(unit * vertex_r)
        closest = _closest_edge_distance(proj, ring)
        if closest >= need:
            return ring
        pad += 2.0 * (need - closest)
    raise InvalidInputError(  # pragma: no cover - only for a circle the projection cannot hold
        f"circle at ({lon:g}, {lat:g}) radius {radius_m:g} m: cannot be bounded by a polygon")


def _closest_edge_distance(proj: LocalProjection, ring: np.ndarray) -> float:
    """Smallest distance (metres) from the centre to the ring's lon/lat-straight edges, sampled."""
    nxt = np.roll(ring, -1, axis=0)
    t = np.arange(_EDGE_SAMPLES + 1)[:, None, None] / _EDGE_SAMPLES
    pts = ring[None] + t * (nxt - ring)[None]  # (samples + 1, n, 2), lon/lat-straight edges
    xy = proj.forward(pts.reshape(-1, 2)).reshape(pts.shape)
    a, b = xy[:-1].reshape(-1, 2), xy[1:].reshape(-1, 2)
    ab = b - a
    t_min = np.clip(-np.einsum("ij,ij->i", a, ab) / np.einsum("ij,ij->i", ab, ab), 0.0, 1.0)
    nearest = a + t_min[:, None] * ab
    return float(np.hypot(nearest[:, 0], nearest[:, 1]).min())
