"""Split a projected route's legs until each one's geodesic stays close to its map segment.

A route is planned in a local projection as straight map segments; the aircraft flies
geodesics between the waypoints. Each leg whose geodesic strays more than ``ε/2``
(``EDGE_ALLOWANCE_M / 2``) from its map segment is split at its midpoint, which lies on the
segment (free space), until none does (see step 4 of :mod:`igpath.io.geoenv`).
"""

from __future__ import annotations

import numpy as np
import shapely

from .geomodel import EDGE_ALLOWANCE_M
from .projection import LocalProjection

__all__ = ["split_legs", "MAX_SPLIT_DEPTH"]

#: Halvings of one leg at most (a leg of 1,000 km ends in pieces under 1 m).
MAX_SPLIT_DEPTH = 20


def split_legs(projection: LocalProjection, path: np.ndarray) -> np.ndarray:
    """Return ``path`` (map metres) with legs split until each geodesic stays within ε/2.

    Parameters
    ----------
    projection : LocalProjection
        The projection the path is in.
    path : numpy.ndarray
        Waypoints, shape (N, 2), map metres.

    Returns
    -------
    numpy.ndarray
        The waypoints with the split points inserted; the given ones are kept exactly.
    """
    out = [path[0]]
    for a, b in zip(path[:-1], path[1:], strict=True):
        out.extend(_split(projection, a, b, 0))
    return np.array(out)


def _split(projection: LocalProjection, a: np.ndarray, b: np.ndarray, depth: int
           ) -> list[np.ndarray]:
    if depth >= MAX_SPLIT_DEPTH or _deviation(projection, a, b) <= EDGE_ALLOWANCE_M / 2:
        return [b]
    mid = (a + b) / 2
    return _split(projection, a, mid, depth + 1) + _split(projection, mid, b, depth + 1)


def _deviation(projection: LocalProjection, a: np.ndarray, b: np.ndarray) -> float:
    """Largest map distance from the geodesic a–b (sampled) to the straight segment a–b."""
    length = float(np.hypot(*(b - a)))
    if length < 100.0:  # a geodesic bows ~L²/R² off a chord: nothing at this length
        return 0.0
    ends = projection.inverse(np.vstack([a, b]))
    inner = projection.geodesic_points(ends[0], ends[1], 7)
    pts = projection.forward(inner)
    seg = shapely.linestrings(np.vstack([a, b]))
    return float(shapely.distance(shapely.points(pts), seg).max())
