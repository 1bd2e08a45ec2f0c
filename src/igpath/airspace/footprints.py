"""Footprints from lon/lat to a local metric frame, still containing the zone.

A zone's edges are straight in lon/lat (RFC 7946), so in a projection they bow a little
off the chords between their projected ends (a 4 km east-west edge at 51° N bows ~0.35 m).
Each edge is split until its pieces bow about ``bow_m``; the polygon of the projected
pieces is then grown by 1.5 times the largest bow left (a short piece bows like a
parabola, most at its middle), so it contains every point of the true edges. The same
allowance keeps holes from growing: they shrink by it.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import shapely

from ..errors import InvalidInputError
from ..io.projection import LocalProjection

__all__ = ["project_footprint", "DEFAULT_BOW_M"]

#: Pieces of a projected edge bow about this much (metres) off their chords.
DEFAULT_BOW_M = 0.01


def project_footprint(rings: Sequence[np.ndarray], projection: LocalProjection, *,
                      bow_m: float = DEFAULT_BOW_M) -> shapely.Polygon:
    """Return a metric polygon that contains a lon/lat footprint (exterior, then holes).

    Parameters
    ----------
    rings : sequence of numpy.ndarray
        (lon, lat) rings, open, shape (N, 2): the exterior first, then holes.
    projection : LocalProjection
        The frame, metres.
    bow_m : float
        How far (metres) projected edge pieces may bow off their chords before the
        polygon is grown by what is left.

    Returns
    -------
    shapely.Polygon
        Valid; every point of the lon/lat footprint (edges straight in lon/lat) lies in it.

    Examples
    --------
    >>> proj = LocalProjection(0.0, 51.0)
    >>> ring = np.array([[-0.05, 51.0], [0.05, 51.0], [0.05, 51.02], [-0.05, 51.02]])
    >>> poly = project_footprint([ring], proj)
    >>> mid = proj.forward(np.array([[0.0, 51.0], [0.0, 51.02]]))  # middles of long edges
    >>> bool(poly.covers(shapely.points(mid)).all())
    True
    """
    if not (math.isfinite(bow_m) and bow_m > 0):
        raise InvalidInputError(f"bow_m: must be > 0, got {bow_m!r}")
    pieces, bows = zip(*(_densified(np.asarray(r, float), projection, bow_m) for r in rings),
                       strict=True)
    polygon = shapely.Polygon(pieces[0], list(pieces[1:]))
    grow = 1.5 * max(bows)
    if grow > 0:
        # A mitred offset contains the round one; sharp corners are bevelled farther out.
        polygon = polygon.buffer(grow, join_style="mitre", mitre_limit=2.0)
    if not polygon.is_valid or polygon.is_empty or polygon.geom_type != "Polygon":
        polygon = shapely.make_valid(polygon)
        if polygon.geom_type != "Polygon":
            raise InvalidInputError("footprint: not a single polygon once projected")
    return polygon


def _densified(ring: np.ndarray, projection: LocalProjection, bow_m: float
               ) -> tuple[np.ndarray, float]:
    """Project a ring, splitting edges whose image bows off its chord; return the bow left."""
    p, q = ring, np.roll(ring, -1, axis=0)
    bow = _bow(p, q, projection)
    # The bow grows as the square of the length: ceil(sqrt(b / bow_m)) equal pieces.
    counts = np.maximum(1, np.ceil(np.sqrt(bow / bow_m))).astype(int)
    if np.any(counts > 1):
        p = np.concatenate([p[i] + (np.arange(n)[:, None] / n) * (q[i] - p[i])
                            for i, n in enumerate(counts.tolist())])
        q = np.roll(p, -1, axis=0)
        bow = _bow(p, q, projection)
    return projection.forward(p), float(bow.max())


def _bow(p: np.ndarray, q: np.ndarray, projection: LocalProjection) -> np.ndarray:
    a, b, m = np.split(projection.forward(np.concatenate([p, q, (p + q) / 2])), 3)
    chord = b - a
    norm = np.maximum(np.hypot(chord[:, 0], chord[:, 1]), 1e-300)
    return np.abs(chord[:, 0] * (m - a)[:, 1] - chord[:, 1] * (m - a)[:, 0]) / norm
