"""Algorithm 1 of the paper: the smallest convex polygon covering an obstacle (its convex hull)."""

from __future__ import annotations

import numpy as np
import shapely

from ..errors import InvalidInputError

__all__ = ["convex_hull", "signed_area"]


def signed_area(vertices: np.ndarray) -> float:
    """Return the signed area of a ring (positive when counter-clockwise).

    Parameters
    ----------
    vertices : numpy.ndarray
        Shape (N, 2), without a repeated closing vertex.

    Returns
    -------
    float
        Half the shoelace sum.

    Examples
    --------
    >>> signed_area(np.array([[0, 0], [1, 0], [0, 1]], float))
    0.5
    """
    # Relative to a vertex: far from zero (UTM), raw products would cancel catastrophically.
    x, y = vertices[:, 0] - vertices[0, 0], vertices[:, 1] - vertices[0, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y))


def convex_hull(points: np.ndarray, what: str = "polygon") -> np.ndarray:
    """Return the convex hull of ``points``: counter-clockwise, no closing vertex, no collinear.

    This is what the paper's Algorithm 1 computes for a concave, self-intersecting or
    otherwise irregular obstacle: the smallest convex polygon that covers it.

    Parameters
    ----------
    points : numpy.ndarray
        Shape (N, 2), finite. Order, winding, duplicates and a closing vertex do not matter.
    what : str
        How to name the input in an error message.

    Returns
    -------
    numpy.ndarray
        Hull vertices, shape (M, 2), M >= 3, counter-clockwise.

    Raises
    ------
    InvalidInputError
        If there are fewer than 3 distinct points or they are all collinear.

    Examples
    --------
    >>> convex_hull(np.array([[0, 0], [2, 0], [1, 1], [2, 2], [0, 2]], float))
    array([[0., 0.],
           [2., 0.],
           [2., 2.],
           [0., 2.]])
    """
    distinct = np.unique(points, axis=0)
    if len(distinct) < 3:
        raise InvalidInputError(f"{what}: fewer than 3 distinct vertices ({len(distinct)})")
    hull = shapely.convex_hull(shapely.multipoints(distinct))
    if hull.geom_type != "Polygon" or hull.area <= 0.0:
        raise InvalidInputError(f"{what}: zero area (all vertices are collinear)")
    ring = np.asarray(hull.exterior.coords, dtype=np.float64)[:-1]
    if signed_area(ring) < 0:
        ring = ring[::-1]
    # Start at the lowest-then-leftmost vertex so the representation is canonical.
    first = int(np.lexsort((ring[:, 0], ring[:, 1]))[0])
    ring = np.roll(ring, -first, axis=0)
    # Tiny relative area means numerically collinear: treat like exact collinearity.
    extent = float(np.ptp(distinct, axis=0).max())
    if abs(signed_area(ring)) <= 1e-12 * extent * extent:
        raise InvalidInputError(f"{what}: zero area (all vertices are collinear)")
    return np.ascontiguousarray(ring)
