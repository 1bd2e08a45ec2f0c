"""Algorithm 1 and the merge: raw obstacles to pairwise disjoint convex covers.

Raw obstacles — point sequences, (N, 2) arrays, Shapely Polygons or MultiPolygons, in any
winding, concave, self-intersecting or with duplicate vertices — are normalised once into
counter-clockwise convex polygons. Obstacles whose covers overlap or touch are replaced by
the hull of their union, repeatedly, because no path passes between touching obstacles.
:class:`igpath.obstacles.ObstacleSet` holds the result (and re-exports these functions).
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np
import shapely
from shapely import STRtree

from ..errors import InvalidInputError
from .coercion import as_vertices
from .hull import convex_hull

__all__ = ["split_raw_obstacles", "convex_covers", "merge_touching", "polygon_array"]


def split_raw_obstacles(raw: Iterable[Any]) -> list[tuple[int, np.ndarray]]:
    """Split raw obstacles into vertex arrays, each tagged with its input index.

    A MultiPolygon gives one array per part (its parts are separate obstacles that share the
    input index); a Polygon gives its exterior ring (holes cannot be flown into in the convex
    model).

    Parameters
    ----------
    raw : iterable
        Obstacles as point sequences, (N, 2) arrays, or Shapely (Multi)Polygons.

    Returns
    -------
    list of (int, numpy.ndarray)
        ``(input index, vertices)`` pairs.

    Raises
    ------
    InvalidInputError
        If an obstacle is not a polygon-like input; the message names it by index.
    """
    if isinstance(raw, str | bytes) or not isinstance(raw, Iterable):
        raise InvalidInputError("obstacles: expected a sequence of polygons")
    out: list[tuple[int, np.ndarray]] = []
    for index, item in enumerate(raw):
        what = f"obstacle {index}"
        geom_type = getattr(item, "geom_type", None)
        if geom_type == "Polygon":
            if item.is_empty:
                raise InvalidInputError(f"{what}: empty polygon")
            out.append((index, as_vertices(np.asarray(item.exterior.coords), what)))
        elif geom_type == "MultiPolygon":
            if item.is_empty:
                raise InvalidInputError(f"{what}: empty multipolygon")
            for part_no, part in enumerate(item.geoms):
                part_what = f"{what} (part {part_no})"
                out.append((index, as_vertices(np.asarray(part.exterior.coords), part_what)))
        elif geom_type is not None:
            raise InvalidInputError(f"{what}: a {geom_type} is not a polygon")
        else:
            out.append((index, as_vertices(item, what)))
    return out


def convex_covers(raw: Iterable[Any]) -> tuple[list[np.ndarray], list[tuple[int, ...]]]:
    """Apply Algorithm 1 to every raw obstacle: its smallest convex cover, counter-clockwise.

    Parameters
    ----------
    raw : iterable
        Obstacles, as accepted by :func:`split_raw_obstacles`.

    Returns
    -------
    hulls : list of numpy.ndarray
        One convex polygon per obstacle (per part of a MultiPolygon).
    sources : list of tuple of int
        The input index each hull came from.

    Raises
    ------
    InvalidInputError
        On degenerate obstacles (fewer than 3 distinct vertices, zero area, bad coordinates).
    """
    hulls, sources = [], []
    for index, vertices in split_raw_obstacles(raw):
        hulls.append(convex_hull(vertices, f"obstacle {index}"))
        sources.append((index,))
    return hulls, sources


def merge_touching(
    hulls: Sequence[np.ndarray], sources: Sequence[tuple[int, ...]]
) -> tuple[list[np.ndarray], list[tuple[int, ...]]]:
    """Replace every group of touching or overlapping convex polygons by the hull of its union.

    Repeats until no two polygons touch (a merged hull may reach a third polygon).

    Parameters
    ----------
    hulls : sequence of numpy.ndarray
        Convex polygons, counter-clockwise.
    sources : sequence of tuple of int
        Input indices behind each polygon.

    Returns
    -------
    hulls, sources : list, list
        Pairwise disjoint convex polygons and the sorted input indices behind each.
    """
    hulls, sources = list(hulls), [tuple(s) for s in sources]
    while len(hulls) > 1:
        geoms = polygon_array(hulls)
        tree = STRtree(geoms)
        left, right = tree.query(geoms, predicate="intersects")
        pairs = left < right
        if not pairs.any():
            break
        groups = _connected_groups(len(hulls), left[pairs], right[pairs])
        new_hulls, new_sources = [], []
        for members in groups:
            if len(members) == 1:
                new_hulls.append(hulls[members[0]])
                new_sources.append(sources[members[0]])
                continue
            points = np.concatenate([hulls[m] for m in members])
            new_hulls.append(convex_hull(points, "merged obstacle"))
            new_sources.append(tuple(sorted({i for m in members for i in sources[m]})))
        hulls, sources = new_hulls, new_sources
    return hulls, sources


def polygon_array(rings: Sequence[np.ndarray]) -> np.ndarray:
    """Return a 1-D object array of Shapely polygons (rings may differ in length)."""
    if len(rings) == 0:
        return np.empty(0, dtype=object)
    # One vectorised construction (linearrings closes each ring) instead of one per ring.
    sizes = [len(r) for r in rings]
    ring_index = np.repeat(np.arange(len(rings)), sizes)
    return shapely.polygons(shapely.linearrings(np.concatenate(rings), indices=ring_index))


def _connected_groups(n: int, left: np.ndarray, right: np.ndarray) -> list[list[int]]:
    """Return the connected components of ``range(n)`` under edges ``left[k]–right[k]``."""
    parent = list(range(n))

    def find(i: int) -> int:
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    for a, b in zip(left.tolist(), right.tolist(), strict=True):
        ra, rb = find(a), find(b)
        if ra != rb:
            parent[max(ra, rb)] = min(ra, rb)
    groups: dict[int, list[int]] = {}
    for i in range(n):
        groups.setdefault(find(i), []).append(i)
    return list(groups.values())
