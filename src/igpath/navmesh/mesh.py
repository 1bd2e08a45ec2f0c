"""The navigation mesh: a constrained Delaunay triangulation of the free space.

Free space is a box (the flight area) minus the obstacles. Every ring of every obstacle
(outer rings and holes) and the box's four sides are the constraint edges of one CDT
(``pythoncdt``); a triangle is free when it lies inside an odd number of rings (inside the
box, outside the obstacles, or inside an obstacle's hole). The triangulation keeps every
triangle, free or not, so point location can walk across obstacles; the search sees only
free triangles (``adjacent`` is -1 across an obstacle edge). A large map with a street
across its middle is triangulated as two strips at once and stitched
(:mod:`igpath.navmesh.strips`): then only the triangles inside the box are kept.

What the search needs per vertex is precomputed: ``corner`` (the free space turns there by
more than a straight angle, so a shortest path may bend there) and the *pinch* vertices,
where free space touches itself at a single point (two polygons touching at a vertex with
clearance 0): a path may pass through such a point from one fan of triangles to another that
no edge connects. ``component`` labels triangles connected through free edges or vertices,
so a goal in enclosed free space is ``NO_PATH`` at once.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import shapely

from ..errors import PlanningFailure
from .derive import derive_mesh
from .distinct import distinct_points, first_ids
from .jit import kernel as _kernel
from .strips import in_two_strips

__all__ = ["NavMesh", "build_navmesh", "cdt", "constraints", "inserted", "obstacle_rings",
           "free_box"]

#: Relative slack on "more than a straight angle": a nearly flat vertex counts as a corner
#: (bending there is harmless; missing a bend would lose the shortest path).
_FLAT_SLACK = 1e-9


@dataclass(eq=False)
class NavMesh:
    """A triangulated free space with the adjacency the Polyanya search walks.

    Attributes
    ----------
    vertices : numpy.ndarray
        Coordinates, shape (V, 2).
    triangles : numpy.ndarray
        Counter-clockwise vertex indices, shape (T, 3). Edge ``k`` of triangle ``t`` runs from
        ``triangles[t, k]`` to ``triangles[t, (k + 1) % 3]``.
    neighbours : numpy.ndarray
        The triangle across edge ``k`` (any, free or not; -1 at the outside), shape (T, 3).
    adjacent : numpy.ndarray
        The free triangle across edge ``k`` of a free triangle, else -1, shape (T, 3).
    adjacent_edge : numpy.ndarray
        The index of the same edge inside ``adjacent[t, k]`` (-1 where there is none).
    free : numpy.ndarray of bool
        Whether each triangle is free space.
    corner : numpy.ndarray of bool
        Vertices where a shortest path may bend.
    component : numpy.ndarray
        A connected-component label per triangle (-1 for non-free ones).
    fans : dict
        For each pinch vertex, its fans of free triangles (lists of triangle indices).
    wedge : numpy.ndarray
        For every vertex, the vertices next to it along the free space's boundary: column 0
        clockwise (free space lies counter-clockwise of it), column 1 counter-clockwise; -1
        where there is no single free wedge (pinch vertices, vertices without free space).
    box : tuple of float
        The free space's outer box ``(xmin, ymin, xmax, ymax)``.
    """

    vertices: np.ndarray
    triangles: np.ndarray
    neighbours: np.ndarray
    adjacent: np.ndarray
    adjacent_edge: np.ndarray
    free: np.ndarray
    corner: np.ndarray
    component: np.ndarray
    fans: dict[int, list[list[int]]]
    box: tuple[float, float, float, float]
    wedge: np.ndarray = field(repr=False, default=None)  # type: ignore
    incident: tuple[np.ndarray, np.ndarray] = field(repr=False, default=None)  # type: ignore

    @property
    def free_count(self) -> int:
        """The number of free triangles."""
        return int(self.free.sum())

    def triangles_at(self, vertex: int) -> np.ndarray:
        """Return the triangles (free or not) that have ``vertex`` as a corner."""
        start, order = self.incident
        return order[start[vertex]:start[vertex + 1]] // 3


def free_box(lo: np.ndarray, hi: np.ndarray, pad_fraction: float = 0.05
             ) -> tuple[float, float, float, float]:
    """Return a box around ``lo``–``hi`` grown on every side, never touching what it holds.

    Parameters
    ----------
    lo, hi : numpy.ndarray
        Corners of what the box must hold strictly inside, shape (2,).
    pad_fraction : float
        The margin, as a share of the larger side (at least 1 unit of the local frame's
        scale of the coordinates).

    Returns
    -------
    tuple of float
        ``(xmin, ymin, xmax, ymax)``.
    """
    span = float(max(hi[0] - lo[0], hi[1] - lo[1]))
    scale = float(max(np.abs(lo).max(), np.abs(hi).max()))
    pad = max(span * pad_fraction, scale * 1e-6, 1e-9)
    return (float(lo[0]) - pad, float(lo[1]) - pad, float(hi[0]) + pad, float(hi[1]) + pad)


def obstacle_rings(geoms: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Return the vertices of every ring of ``geoms`` and the ring each belongs to.

    Closing points and repeated consecutive points are dropped.

    Parameters
    ----------
    geoms : numpy.ndarray of shapely.Polygon
        The obstacles.

    Returns
    -------
    coords : numpy.ndarray
        Shape (N, 2).
    ring : numpy.ndarray
        Ring index of each point, non-decreasing, shape (N,).
    """
    geoms = np.asarray(geoms, dtype=object)
    geoms = geoms[~shapely.is_empty(geoms)] if len(geoms) else geoms
    if len(geoms) == 0:
        return np.empty((0, 2)), np.empty(0, dtype=np.intp)
    rings = shapely.get_rings(geoms)
    coords, ring = shapely.get_coordinates(rings, return_index=True)
    keep = np.empty(len(ring), dtype=np.bool_)
    _kept_points(coords, ring, keep)
    return coords[keep], ring[keep]


@_kernel
def _kept_points(coords: np.ndarray, ring: np.ndarray, keep: np.ndarray) -> None:
    # Drop each ring's closing point and any point equal to the one before it (same ring).
    n = len(ring)
    for i in range(n):
        last = i == n - 1 or ring[i + 1] != ring[i]
        same = (i > 0 and ring[i - 1] == ring[i] and coords[i, 0] == coords[i - 1, 0]
                and coords[i, 1] == coords[i - 1, 1])
        keep[i] = not last and not same


@_kernel
def _ring_edges(ring: np.ndarray, index: np.ndarray, edges: np.ndarray) -> int:
    # Each point to the next of its ring (the last back to the first), as distinct-point
    # ids, lower first; edges that collapse to a point are left out.
    count, first = 0, 0
    for i in range(len(ring)):
        if i > 0 and ring[i] != ring[i - 1]:
            first = i
        nxt = i + 1 if i + 1 < len(ring) and ring[i + 1] == ring[i] else first
        a, b = index[i], index[nxt]
        if a != b:
            edges[count, 0], edges[count, 1] = min(a, b), max(a, b)
            count += 1
    return count

def _fans(vertex: int, tris: np.ndarray, tri: np.ndarray, adjacent: np.ndarray
          ) -> list[list[int]]:
    """Group the free triangles around ``vertex`` into fans joined by free edges at it."""
    members = set(tris.tolist())
    fans: list[list[int]] = []
    seen: set[int] = set()
    for t0 in tris.tolist():
        if t0 in seen:
            continue
        fan, todo = [], [t0]
        seen.add(t0)
        while todo:
            t = todo.pop()
            fan.append(t)
            for k in range(3):
                a, b = tri[t, k], tri[t, (k + 1) % 3]
                n = adjacent[t, k]
                if vertex in (a, b) and n >= 0 and n in members and n not in seen:
                    seen.add(n)
                    todo.append(n)
        fans.append(fan)
    return fans


def constraints(geoms: np.ndarray, box: tuple[float, float, float, float]
                ) -> tuple[np.ndarray, np.ndarray]:
    """Return the CDT's input: the distinct points of the box and the rings, and the edges.

    Parameters
    ----------
    geoms : numpy.ndarray of shapely.Polygon
        The obstacles (as :func:`build_navmesh` takes them).
    box : tuple of float
        ``(xmin, ymin, xmax, ymax)``.

    Returns
    -------
    points : numpy.ndarray
        Shape (N, 2), distinct, in order of first occurrence: the box's corners, then the
        rings' points.
    edges : numpy.ndarray
        Distinct constraint edges ``(u, v)`` with ``u < v``, in ring order, shape (E, 2).
    """
    xmin, ymin, xmax, ymax = box
    coords, ring = obstacle_rings(geoms)
    corners = np.array([[xmin, ymin], [xmax, ymin], [xmax, ymax], [xmin, ymax]])
    # The box is ring 0, ahead of the obstacles' rings: the points are in ring order as they
    # come, no sort needed.
    all_xy = np.concatenate([corners, coords])
    ring = np.concatenate([np.zeros(4, dtype=np.int64), ring + 1])
    points, index = distinct_points(all_xy)
    edges = np.empty((len(ring), 2), dtype=np.int64)
    edges = edges[:_ring_edges(ring, index, edges)]
    if len(points) == len(all_xy):  # no point shared, so no edge either
        return points, edges
    return points, edges[first_ids(edges)[1]]


def inserted(points: np.ndarray, edges: np.ndarray) -> object:
    """Return pythoncdt's triangulation of the points and constraint edges.

    The part of a mesh's build that lets go of the GIL (the insertions): the strips'
    worker runs only this (see :mod:`igpath.navmesh.strips`).
    """
    import pythoncdt

    t = pythoncdt.Triangulation(pythoncdt.VertexInsertionOrder.AUTO,
                                pythoncdt.IntersectingConstraintEdges.TRY_RESOLVE, 0.0)
    t.insert_vertices(np.ascontiguousarray(points, dtype=np.float64))
    t.insert_edges(np.ascontiguousarray(edges, dtype=np.uintc))
    return t


def cdt(points: np.ndarray, edges: np.ndarray, t: object = None
        ) -> tuple[object, np.ndarray, np.ndarray, np.ndarray]:
    """Run pythoncdt on the points and constraint edges (see :func:`constraints`).

    Parameters
    ----------
    points, edges : numpy.ndarray
        The CDT's input.
    t : pythoncdt.Triangulation, optional
        Their triangulation (:func:`inserted`) when it was made already.

    Returns
    -------
    triangulation : pythoncdt.Triangulation
        The CDT itself (its super-triangle's three vertices first, then ``points`` in order).
    xy, tri, nb : numpy.ndarray
        Its vertices, counter-clockwise triangles and their neighbours (-1 for none).
    """
    import pythoncdt

    t = inserted(points, edges) if t is None else t
    vv = t.vertices_array()
    tt = t.triangles_array()
    # Packed records (two doubles; three vertices then three neighbours, uint32) are viewed
    # as plain arrays, not copied field by field.
    if vv.dtype.itemsize == 16 and vv.dtype.names == ("x", "y"):
        xy = vv.view(np.float64).reshape(-1, 2)
    else:  # pragma: no cover - another pythoncdt layout
        xy = np.column_stack([vv["x"], vv["y"]])
    if tt.dtype.itemsize == 24 and tt.dtype.names == ("vertices", "neighbors"):
        raw = tt.view(np.uint32).reshape(-1, 6)
    else:  # pragma: no cover - another pythoncdt layout
        raw = np.column_stack([tt["vertices"], tt["neighbors"]])
    # The triangles' six uint32 fields (vertices, then neighbours) widened in one pass.
    tri = np.empty((len(raw), 3), dtype=np.int64)
    nb = np.empty((len(raw), 3), dtype=np.int64)
    _widen(raw, int(pythoncdt.NO_NEIGHBOR), tri, nb)
    return t, xy, tri, nb


@_kernel
def _widen(raw: np.ndarray, none: int, tri: np.ndarray, nb: np.ndarray) -> None:
    for t in range(len(raw)):
        for k in range(3):
            tri[t, k] = raw[t, k]
            nb[t, k] = -1 if raw[t, 3 + k] == none else raw[t, 3 + k]


def _triangulate(points: np.ndarray, edges: np.ndarray, t: object = None
                 ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Return the CDT's vertices, triangles, neighbours (-1 for none) and free flags.

    ``t`` is the points' triangulation when it was made already (:func:`inserted`).
    """
    from .parity import free_by_parity  # imports numba: only when a mesh is built

    t, xy, tri, nb = cdt(points, edges, t)
    free = None
    # The CDT numbers its super-triangle's three vertices first, then ours in order.
    if len(xy) >= len(points) + 3 and np.array_equal(xy[3:3 + len(points)], points):
        free = free_by_parity(tri, nb, len(xy), edges + 3, 3)
    if free is None:
        free = np.asarray(t.calculate_triangle_depths(), dtype=np.int64) % 2 == 1
    return xy, tri, nb, free


def build_navmesh(geoms: np.ndarray, box: tuple[float, float, float, float]) -> NavMesh:
    """Triangulate the box minus ``geoms`` (holes of a polygon are free space).

    Parameters
    ----------
    geoms : numpy.ndarray of shapely.Polygon
        Pairwise interior-disjoint obstacles (they may touch at points), inside ``box``.
    box : tuple of float
        ``(xmin, ymin, xmax, ymax)``, strictly around every obstacle.

    Returns
    -------
    NavMesh
        One CDT, or two strips' CDTs stitched along a vertical line between the obstacles
        when the map is large enough (:func:`igpath.navmesh.strips.in_two_strips`).

    Raises
    ------
    PlanningFailure
        When the CDT cannot triangulate the rings (crossing edges it could not split: not
        the planners' unioned obstacles).
    """
    xmin, ymin, xmax, ymax = box
    geoms = np.asarray(geoms, dtype=object)
    points, edges = constraints(geoms, box)
    try:
        strips = in_two_strips(geoms, box, points, edges, inserted, _triangulate)
        xy, tri, nb, free = strips if strips is not None else _triangulate(points, edges)
    except RuntimeError as exc:  # crossing rings the CDT could not split
        raise PlanningFailure(f"the navigation mesh could not be triangulated: {exc}") from None
    d = derive_mesh(xy, tri, nb, free, math.pi * (1 - _FLAT_SLACK))
    adjacent, start, order, corner = d["adjacent"], d["start"], d["order"], d["corner"]
    fans: dict[int, list[list[int]]] = {}
    for vtx in np.flatnonzero(d["fans"] >= 2).tolist():  # a pinch: free space meets itself
        around = order[start[vtx]:start[vtx + 1]] // 3
        fans[vtx] = _fans(vtx, around[free[around]], tri, adjacent)
        corner[vtx] = True
    wedge = d["wedge"]
    wedge[list(fans)] = -1
    return NavMesh(xy, tri, nb, adjacent, d["adjacent_edge"], free, corner, d["component"],
                   fans, (float(xmin), float(ymin), float(xmax), float(ymax)), wedge,
                   (start, order))
