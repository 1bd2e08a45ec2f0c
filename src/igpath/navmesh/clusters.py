"""Unions and buffers of many polygons, one overlapping cluster at a time.

``shapely.union_all`` of 100,000 footprints takes tens of seconds, although most of them
touch nothing: the cost is in merging everything into one geometry. Here an STRtree finds
the pairs that meet, the pairs' connected components are unioned separately, and untouched
polygons pass through as they are. The result is the same point set as one union (the parts
of different clusters are disjoint), as a MultiPolygon of the parts.
"""

from __future__ import annotations

import numpy as np
import shapely

from .derive import components

__all__ = ["union_by_cluster", "buffer_by_cluster", "boundary_distance", "keeps_clear",
           "grows_no_more", "own_pairs"]


def _objects(items: list | np.ndarray) -> np.ndarray:
    """Return ``items`` as a 1-D object array (``np.asarray`` probes every geometry: slow)."""
    if isinstance(items, np.ndarray):
        return items.astype(object, copy=False).reshape(-1)
    return np.fromiter(items, dtype=object, count=len(items))


def _parts(geoms: np.ndarray | list) -> np.ndarray:
    parts = shapely.get_parts(_objects(geoms))
    return parts[shapely.get_type_id(parts) == 3]


def union_by_cluster(geoms: np.ndarray | list) -> shapely.Geometry:
    """Return the union of ``geoms`` (polygons), computed per cluster of ones that meet.

    Parameters
    ----------
    geoms : array_like of shapely.Polygon or MultiPolygon
        Valid polygonal geometries.

    Returns
    -------
    shapely.Geometry
        A MultiPolygon (or an empty Polygon when there is nothing), the same point set as
        ``shapely.union_all(geoms)``.
    """
    polys = _parts(geoms) if len(geoms) else np.empty(0, object)
    if len(polys) == 0:
        return shapely.Polygon()
    tree = shapely.STRtree(polys)
    left, right = tree.query(polys, predicate="intersects")
    pair = left < right
    label = components(len(polys), left[pair], right[pair])
    order = np.argsort(label, kind="stable")
    sorted_label = label[order]
    starts = np.flatnonzero(np.r_[True, sorted_label[1:] != sorted_label[:-1]])
    ends = np.r_[starts[1:], len(order)]
    out = []
    for a, b in zip(starts.tolist(), ends.tolist(), strict=True):
        if b - a == 1:
            out.append(polys[order[a]])
        else:
            out.extend(_parts([shapely.union_all(polys[order[a:b]])]))
    return shapely.multipolygons(_objects(out))


def buffer_by_cluster(geom: shapely.Geometry, radius: float, quad_segs: int | None = None
                      ) -> shapely.Geometry:
    """Return ``shapely.buffer(geom, radius, quad_segs=quad_segs)``, part by part.

    Parameters
    ----------
    geom : shapely.Geometry
        Polygonal.
    radius : float
        Growth (> 0).
    quad_segs : int or None
        Segments per quarter circle; None for corners cut by one edge tangent to the circle
        (a mitre join with limit 1).

    Returns
    -------
    shapely.Geometry
        A MultiPolygon of the grown parts, those that meet unioned.
    """
    if quad_segs is None:
        grown = shapely.buffer(_parts([geom]), radius, join_style="mitre", mitre_limit=1.0)
    else:
        grown = shapely.buffer(_parts([geom]), radius, quad_segs=quad_segs)
    return union_by_cluster(grown)


def boundary_distance(grown: shapely.Geometry, inner: shapely.Geometry) -> float:
    """Return the distance from the boundary of ``grown`` to ``inner`` (inf if either is empty).

    The same number as ``shapely.distance(grown.boundary, inner)``, from each grown part's
    nearest inner part.
    """
    outer, core = _parts([grown]), _parts([inner])
    if len(outer) == 0 or len(core) == 0:
        return float("inf")
    # Each grown part holds the inner parts it grew from; the nearest inner part to its
    # boundary is one of those or one within reach of it (its bounding box, grown by the
    # distance to its own parts).
    tree = shapely.STRtree(core)
    rings = shapely.boundary(outer)
    own_outer, own_core = tree.query(outer, predicate="intersects")
    near = np.full(len(outer), np.inf)
    np.minimum.at(near, own_outer, shapely.distance(rings[own_outer], core[own_core]))
    reach = np.where(np.isfinite(near), near, 0.0)
    cand_outer, cand_core = tree.query(rings, predicate="dwithin", distance=float(reach.max()))
    if len(cand_outer):
        np.minimum.at(near, cand_outer, shapely.distance(rings[cand_outer], core[cand_core]))
    missing = ~np.isfinite(near)
    if missing.any():  # pragma: no cover - a grown part always holds an inner one
        _, dist = tree.query_nearest(rings[missing], return_distance=True, all_matches=False)
        near[missing] = dist
    return float(near.min())


def own_pairs(grown: shapely.Geometry, inner: shapely.Geometry
              ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Return the grown parts, the inner parts and the (grown, inner) pairs that meet.

    :func:`keeps_clear` and :func:`grows_no_more` both need them (given once, a tree and a
    query fewer: ~0.3 s at 100,000 parts). No pairs when either side has no polygon.
    """
    outer, core = _parts([grown]), _parts([inner])
    if len(outer) == 0 or len(core) == 0:
        none = np.empty(0, dtype=np.intp)
        return outer, core, none, none
    own_outer, own_core = shapely.STRtree(outer).query(core, predicate="intersects")[::-1]
    return outer, core, own_outer, own_core


def keeps_clear(grown: shapely.Geometry, inner: shapely.Geometry, distance: float,
                pairs: tuple | None = None) -> bool:
    """Return whether the boundary of ``grown`` keeps ``distance`` from ``inner``.

    The same answer as ``boundary_distance(grown, inner) >= distance``, from the pairs of a
    grown part and the inner parts inside it only. When every grown part's boundary keeps
    ``distance`` from its own inner parts, each of those lies in its part with the disc of
    ``distance`` around it, and the parts' interiors are disjoint: so any other boundary is
    farther from it than that too.

    Parameters
    ----------
    grown, inner : shapely.Geometry
        Polygonal; ``grown`` as :func:`buffer_by_cluster` returns it.
    distance : float
        The distance to keep (> 0).
    pairs : tuple, optional
        :func:`own_pairs` of the same two, when the caller has them.

    Returns
    -------
    bool
    """
    outer, core, own_outer, own_core = own_pairs(grown, inner) if pairs is None else pairs
    if len(outer) == 0 or len(core) == 0:
        return True
    if len(np.unique(own_core)) < len(core):  # an inner part outside every grown one
        return boundary_distance(grown, inner) >= distance
    rings = shapely.boundary(outer)
    return bool((shapely.distance(rings[own_outer], core[own_core]) >= distance).all())


def grows_no_more(grown: shapely.Geometry, inner: shapely.Geometry, radius: float,
                  pairs: tuple | None = None) -> bool:
    """Return whether no grown part holds more area than growing its inner parts can add.

    Growing a polygon of area A, perimeter L and n vertices by r (any join: mitre, bevel or
    round, corners within ~1.5 r) gives at most A + L·r + 2·n·r² (overlaps only take area
    away). A part above that bound has filled space it should have left free: GEOS's mitre
    join can fill the cavity that growth closes off (a C-shape whose slit closes), where
    rounded corners keep it as a hole.

    Parameters
    ----------
    grown, inner : shapely.Geometry
        Polygonal; ``grown`` as :func:`buffer_by_cluster` returns it from ``inner``.
    radius : float
        The growth (> 0).
    pairs : tuple, optional
        :func:`own_pairs` of the same two, when the caller has them.

    Returns
    -------
    bool
    """
    outer, core, own_outer, own_core = own_pairs(grown, inner) if pairs is None else pairs
    if len(outer) == 0 or len(core) == 0:
        return True
    each = (shapely.area(core) + shapely.length(core) * radius
            + 2.0 * shapely.get_num_coordinates(core) * radius**2)
    bound = np.zeros(len(outer))
    # An inner part meets its own grown part only (the grown parts' interiors are disjoint).
    first = np.full(len(core), -1)
    first[own_core[::-1]] = own_outer[::-1]
    np.add.at(bound, first[first >= 0], each[first >= 0])
    return bool((shapely.area(outer) <= bound * (1 + 1e-9)).all())
