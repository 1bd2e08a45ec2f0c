"""Segment and point predicates against polygon obstacles, on Shapely's exact predicates.

Paths touch obstacles at their vertices and slide along their edges; only a segment that
enters an obstacle's *interior* is blocked. GEOS evaluates these predicates exactly on the
floating-point input, so a segment between two obstacle vertices is judged without a
tolerance that would have to scale with the coordinates.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import shapely

__all__ = ["cross", "cross_xy", "vector_cross", "segment_geometry", "segment_enters_interior",
           "INTERIORS_MEET"]

#: DE-9IM pattern: the interiors of the two geometries meet.
INTERIORS_MEET = "T********"


def cross_xy(ux: Any, uy: Any, vx: Any, vy: Any) -> Any:
    """Return the z-component of u × v from the components: ``ux·vy − uy·vx``.

    The one 2-D cross product of the package; the component form lets the vectorised
    geometry pass coordinate arrays of any (broadcastable) shape without stacking them.

    Parameters
    ----------
    ux, uy, vx, vy : float or numpy.ndarray
        The two vectors' components.

    Returns
    -------
    float or numpy.ndarray
        > 0 where v lies counter-clockwise of u.

    Examples
    --------
    >>> float(cross_xy(1.0, 0.0, 0.0, 1.0))
    1.0
    """
    return ux * vy - uy * vx


def vector_cross(u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Return u × v for vectors along the last axis (shape (..., 2)), broadcasting.

    Examples
    --------
    >>> vector_cross(np.array([[1., 0.], [0., 1.]]), np.array([0., 1.])).tolist()
    [1.0, 0.0]
    """
    return cross_xy(u[..., 0], u[..., 1], v[..., 0], v[..., 1])


def cross(o: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    """Return the z-component of (a - o) × (b - o): > 0 when o→a→b turns left.

    Parameters
    ----------
    o, a, b : numpy.ndarray
        Points, shape (2,).

    Returns
    -------
    float
        Twice the signed area of the triangle o, a, b.

    Examples
    --------
    >>> cross(np.array([0., 0.]), np.array([1., 0.]), np.array([0., 1.]))
    1.0
    """
    return float(cross_xy(a[0] - o[0], a[1] - o[1], b[0] - o[0], b[1] - o[1]))


def segment_enters_interior(
    a: np.ndarray, b: np.ndarray, polygons: np.ndarray | shapely.Geometry
) -> np.ndarray:
    """Return, for each polygon, whether the segment a–b meets its interior.

    Touching a vertex or running along an edge does not count.

    Parameters
    ----------
    a, b : numpy.ndarray
        The segment's end points, shape (2,).
    polygons : shapely.Polygon or array of them
        The obstacles.

    Returns
    -------
    numpy.ndarray of bool
        One flag per polygon (a 0-d array for a single polygon).

    Examples
    --------
    >>> square = shapely.box(0, 0, 1, 1)
    >>> bool(segment_enters_interior(np.array([-1., .5]), np.array([2., .5]), square))
    True
    >>> bool(segment_enters_interior(np.array([-1., 0.]), np.array([2., 0.]), square))
    False
    """
    return np.asarray(shapely.relate_pattern(segment_geometry(a, b), polygons, INTERIORS_MEET))


def segment_geometry(a: np.ndarray, b: np.ndarray) -> shapely.Geometry:
    """Return the segment a–b as a LineString (a Point when a == b)."""
    if a[0] == b[0] and a[1] == b[1]:
        return shapely.points(a)
    return shapely.linestrings(np.array([a, b]))
