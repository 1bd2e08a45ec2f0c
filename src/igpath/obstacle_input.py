"""Raw obstacles read all at once: checked with NumPy and GEOS array calls, not one by one.

:class:`~igpath.workspace.Workspace` checks its obstacles when it is built, but builds the
convex covers (Algorithm 1) only when a planner asks for them. The checks are those of
:func:`~igpath.obstacles.convex_covers` — coordinates (:func:`~igpath.geometry.coercion.
as_vertices`) and a cover of positive area (:func:`~igpath.geometry.hull.convex_hull`) — done
here on every ring at once. Any doubt (a bad coordinate, a ring with few points, a cover of
tiny area) is settled by the per-obstacle code itself, which raises the very error it always
raised, for the first bad obstacle: the fast path only lets through what that code accepts.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import shapely

from .errors import InvalidInputError
from .geometry.coercion import MAX_COORDINATE, as_vertices
from .geometry.hull import convex_hull
from .obstacles import convex_covers

__all__ = ["ObstacleInput", "read_obstacles"]

# A cover whose area is below this share of its extent squared is checked exactly: far above
# Algorithm 1's own threshold (1e-12), so rounding in GEOS's area never lets one through.
_SUSPECT_AREA = 1e-6


@dataclass(frozen=True, eq=False)
class ObstacleInput:
    """Raw obstacles, checked, in two groups: vertex rings and Shapely geometries.

    Attributes
    ----------
    count : int
        How many input obstacles there are.
    ring_coords : numpy.ndarray
        The vertices of every obstacle given as points, world coordinates, shape (M, 2).
    ring_index : numpy.ndarray
        Which ring (row of ``ring_owner``) each vertex belongs to, non-decreasing, (M,).
    ring_owner : numpy.ndarray
        The input index of each ring, increasing.
    shape_geoms : numpy.ndarray of shapely.Geometry
        The obstacles given as Shapely (Multi)Polygons, as given.
    shape_owner : numpy.ndarray
        The input index of each of those.
    exterior_coords : numpy.ndarray
        Every exterior vertex of every obstacle (both groups), world coordinates: what the
        convex covers are built from, so their extent is this one.
    """

    count: int
    ring_coords: np.ndarray
    ring_index: np.ndarray
    ring_owner: np.ndarray
    shape_geoms: np.ndarray
    shape_owner: np.ndarray
    exterior_coords: np.ndarray

    def polygons(self, origin: np.ndarray) -> np.ndarray:
        """Return one geometry per input, in input order, in the frame centred on ``origin``.

        Vertex rings become Polygons (closed if open); Shapely inputs keep their holes and
        parts. Nothing is repaired here.
        """
        out = np.empty(self.count, dtype=object)
        if len(self.ring_owner):
            rings = shapely.linearrings(self.ring_coords - origin, indices=self.ring_index)
            out[self.ring_owner] = shapely.polygons(rings)
        if len(self.shape_owner):
            # The subtraction is exact near a well-chosen origin (see local_origin).
            out[self.shape_owner] = shapely.transform(self.shape_geoms, lambda xy: xy - origin)
        return out


def read_obstacles(raw: Any) -> ObstacleInput:
    """Check raw obstacles as :func:`~igpath.obstacles.convex_covers` does, all at once.

    Parameters
    ----------
    raw : iterable
        Point sequences, (N, 2) arrays, or Shapely (Multi)Polygons.

    Returns
    -------
    ObstacleInput

    Raises
    ------
    InvalidInputError
        Exactly what :func:`~igpath.obstacles.convex_covers` raises for the same input.

    Examples
    --------
    >>> read_obstacles([[(0, 0), (1, 0), (0, 1)]]).count
    1
    >>> read_obstacles([[(0, 0), (1, 1), (2, 2)]])
    Traceback (most recent call last):
    ...
    igpath.errors.InvalidInputError: obstacle 0: zero area (all vertices are collinear)
    """
    try:
        found = _gather(raw)
    except InvalidInputError:
        found = None
    if found is None:
        convex_covers(raw)  # raises the per-obstacle path's error, for the first bad obstacle
        raise InvalidInputError("obstacles: could not be read")  # pragma: no cover
    checked, part, part_owner = found
    # Every coordinate is good now, so the per-obstacle path would raise for the first
    # obstacle (then part) whose cover has no area: check the doubtful ones in that order.
    doubtful = np.flatnonzero(_doubtful_covers(checked.exterior_coords, part, len(part_owner)))
    if len(doubtful):
        starts = np.searchsorted(part, np.arange(len(part_owner) + 1))
        for p in doubtful[np.argsort(part_owner[doubtful], kind="stable")].tolist():
            coords = checked.exterior_coords[starts[p]:starts[p + 1]]
            convex_hull(coords, f"obstacle {int(part_owner[p])}")
    return checked


def _gather(raw: Any) -> tuple[ObstacleInput, np.ndarray, np.ndarray] | None:
    """Return the input, each exterior vertex's part and each part's owner; None on doubt.

    None (or an error) for anything the per-obstacle path would refuse: it is then asked.
    """
    if isinstance(raw, str | bytes) or not hasattr(raw, "__iter__"):
        return None
    items = list(raw)
    rings: list[np.ndarray] = []
    ring_owner: list[int] = []
    shapes: list[Any] = []
    shape_owner: list[int] = []
    for index, item in enumerate(items):
        geom_type = getattr(item, "geom_type", None)
        if geom_type in ("Polygon", "MultiPolygon"):
            shapes.append(item)
            shape_owner.append(index)
        elif geom_type is not None:
            return None
        elif (type(item) is np.ndarray and item.dtype == np.float64 and item.ndim == 2
              and item.shape[1] == 2):
            rings.append(item)  # finiteness and size are checked below, for all at once
            ring_owner.append(index)
        else:
            rings.append(as_vertices(item, f"obstacle {index}"))
            ring_owner.append(index)
    shape_geoms = np.fromiter(shapes, dtype=object, count=len(shapes))  # no probing of each
    owners = np.asarray(ring_owner, dtype=np.intp), np.asarray(shape_owner, dtype=np.intp)
    exteriors = _exteriors(shape_geoms)
    if exteriors is None:
        return None
    ext_coords, ext_part, ext_owner = exteriors
    sizes = np.array([len(r) for r in rings], dtype=np.intp)
    ring_coords = np.concatenate(rings) if rings else np.empty((0, 2))
    ring_index = np.repeat(np.arange(len(rings)), sizes)
    all_coords = np.concatenate([ring_coords, ext_coords])
    if not _coordinates_ok(all_coords):
        return None
    part = np.concatenate([ring_index, ext_part + len(rings)])
    part_owner = np.concatenate([owners[0], owners[1][ext_owner]])
    checked = ObstacleInput(len(items), ring_coords, ring_index, owners[0], shape_geoms,
                            owners[1], all_coords)
    return checked, part, part_owner


def _exteriors(geoms: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
    """Return the exterior vertices of every part of ``geoms``, each one's part, each part's geom.

    None for anything the per-obstacle path refuses (empty geometries or parts, a third
    coordinate).
    """
    if len(geoms) == 0:
        return np.empty((0, 2)), np.empty(0, dtype=np.intp), np.empty(0, dtype=np.intp)
    if shapely.is_empty(geoms).any() or shapely.has_z(geoms).any():
        return None
    parts, owner = shapely.get_parts(geoms, return_index=True)
    if shapely.is_empty(parts).any():
        return None
    coords, index = shapely.get_coordinates(shapely.get_exterior_ring(parts), return_index=True)
    return coords, index, owner


def _coordinates_ok(coords: np.ndarray) -> bool:
    """Return whether every coordinate is finite and within ±MAX_COORDINATE."""
    return bool(np.isfinite(coords).all() and (np.abs(coords) <= MAX_COORDINATE).all())


def _doubtful_covers(coords: np.ndarray, part: np.ndarray, n_parts: int) -> np.ndarray:
    """Return, per part, whether its convex cover might have no area (Algorithm 1's test).

    ``part`` is non-decreasing. A part not flagged surely passes :func:`convex_hull`.
    """
    counts = np.bincount(part, minlength=n_parts)
    doubt = counts < 3
    ok = np.flatnonzero(~doubt)
    if len(ok) == 0:
        return doubt
    kept = coords[~doubt[part]]
    sub = np.repeat(np.arange(len(ok)), counts[ok])
    hulls = shapely.convex_hull(shapely.multipoints(kept, indices=sub))
    starts = np.r_[0, np.cumsum(counts[ok])[:-1]]  # one run of vertices per part
    lo, hi = np.minimum.reduceat(kept, starts), np.maximum.reduceat(kept, starts)
    extent = (hi - lo).max(axis=1)
    scale = np.maximum(np.abs(lo), np.abs(hi)).max(axis=1)
    # Tiny obstacles far from 0 too: there GEOS's and Algorithm 1's areas round differently.
    sure = ((shapely.get_type_id(hulls) == 3)
            & (shapely.area(hulls) > _SUSPECT_AREA * extent * extent)
            & (extent > 1e-6 * scale))
    doubt[ok] = ~sure
    return doubt
