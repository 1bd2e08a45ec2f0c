"""Which polygons can be nearest to a path, found through the box grid: the checker's clearance.

The checker reports the clearance GEOS measures (the least ``shapely.distance`` from the
path to an obstacle). :func:`igpath.kernels.pathcheck.nearest_candidates` looks at every
polygon's box; at 10,000 obstacles and more that costs milliseconds, and so does GEOS's tree.
:func:`grid_candidates` finds the same kind of candidate set through the box grid of
:mod:`igpath.kernels.segments`: an upper bound on the clearance from the polygons in the
path's own cells, then every polygon whose box lies within that bound (plus the allowance)
of a leg, walking each leg's cells grown by it. Each candidate's distance is computed in
float64 over all its rings, holes included; those within twice the allowance
(:func:`igpath.kernels.pathcheck.candidate_tolerance`'s) of the least are returned, so GEOS,
measuring only them, gives the value it gives over all obstacles.

As in :func:`~igpath.kernels.pathcheck.nearest_candidates`, a leg inside a polygon is not
looked for: the checker has shown that no leg enters one.

numba's cache keys on this file only: touch it after changing ``segments.py``,
``pathcheck.py`` or ``rings.py``.
"""

from __future__ import annotations

import math

import numpy as np

from .compile import kernel, leaf_kernel
from .pathcheck import _box_gap, _crosses, _geos_box_gap2, leg_ring_least
from .rings import _point_inside
from .segments import UNSURE, _cell_range, _piece_box, _pieces, orient_sign

__all__ = ["grid_candidates", "ring_leg_distance", "geos_rings_distance",
           "geos_distance_among"]


@leaf_kernel
def _point_segment2(px, py, ax, ay, bx, by):  # pragma: no cover - compiled
    # The squared distance from p to the segment a–b.
    dx = bx - ax
    dy = by - ay
    wx = px - ax
    wy = py - ay
    dd = dx * dx + dy * dy
    t = 0.0
    if dd > 0.0:
        t = min(1.0, max(0.0, (wx * dx + wy * dy) / dd))
    ex = wx - t * dx
    ey = wy - t * dy
    return ex * ex + ey * ey


@leaf_kernel
def ring_leg_distance(ax, ay, bx, by, xs, ys, ring_off, r0, r1):  # pragma: no cover
    """Return the float64 distance from the segment a–b to the rings r0:r1 (0 on a crossing)."""
    best = np.inf
    for r in range(r0, r1):
        lo, hi = ring_off[r], ring_off[r + 1]
        for k in range(lo, hi):
            k1 = k + 1 if k + 1 < hi else lo
            cx, cy, dx, dy = xs[k], ys[k], xs[k1], ys[k1]
            if _crosses(ax, ay, bx, by, cx, cy, dx, dy):
                return 0.0
            best = min(best, _point_segment2(ax, ay, cx, cy, dx, dy),
                       _point_segment2(bx, by, cx, cy, dx, dy),
                       _point_segment2(cx, cy, ax, ay, bx, by),
                       _point_segment2(dx, dy, ax, ay, bx, by))
    return math.sqrt(best)


@leaf_kernel
def _path_scale(path):  # pragma: no cover - compiled
    scale = 0.0
    for i in range(len(path)):
        scale = max(scale, abs(path[i, 0]), abs(path[i, 1]))
    return scale


@leaf_kernel
def _visit_leg(i, path, reach, xs, ys, ring_off, poly_ring, boxes, grid, cell_start,
               cell_items, dist, seen, legs_of, best, tol):  # pragma: no cover - compiled
    """Measure leg i to the polygons whose boxes may lie within ``reach`` of it; return best.

    ``reach`` < 0: the polygons of the leg's own cells only (for a first bound). Else
    ``legs_of[k]`` is widened to hold leg i when polygon k's box lies within ``reach`` of
    the leg's (the first and last such legs, in order).
    """
    ax, ay, bx, by = path[i, 0], path[i, 1], path[i + 1, 0], path[i + 1, 1]
    cell = grid[2]
    nx, ny = int(grid[3]), int(grid[4])
    pieces, pad = _pieces(ax, ay, bx, by, cell)
    grow = pad + max(reach, 0.0)
    for p in range(pieces):
        lox, hix, loy, hiy = _piece_box(p, pieces, ax, ay, bx, by, grow)
        i0, i1 = _cell_range(lox, hix, grid[0], cell, nx)
        j0, j1 = _cell_range(loy, hiy, grid[1], cell, ny)
        for ci in range(i0, i1 + 1):
            for cj in range(j0, j1 + 1):
                c = ci * ny + cj
                for q in range(cell_start[c], cell_start[c + 1]):
                    k = cell_items[q]
                    if legs_of[k, 1] == i or (reach < 0.0 and seen[k] == i):
                        continue  # met with this leg already (in another cell or piece)
                    gap = _box_gap(ax, ay, bx, by, boxes[k])
                    if reach >= 0.0 and gap <= reach:
                        if legs_of[k, 0] < 0:
                            legs_of[k, 0] = i
                        legs_of[k, 1] = i
                    if seen[k] == i:
                        continue  # measured to this leg in the first pass
                    if gap > min(best, dist[k]) + 2.0 * tol:
                        continue  # farther than the best so far, with the margin
                    seen[k] = i
                    d = ring_leg_distance(ax, ay, bx, by, xs, ys, ring_off, poly_ring[k],
                                          poly_ring[k + 1])
                    if d < dist[k]:
                        dist[k] = d
                        best = min(best, d)
    return best


@leaf_kernel
def _bound_near_start(path, xs, ys, ring_off, poly_ring, boxes, grid, cell_start, cell_items,
                      dist, tol):  # pragma: no cover - compiled
    """Return an upper bound on the clearance when no polygon shares a cell with the path.

    Squares of cells around the first waypoint, doubling, until one holds a polygon; that
    polygon's distance to the whole path bounds the least.
    """
    cell = grid[2]
    nx, ny = int(grid[3]), int(grid[4])
    px, py = path[0, 0], path[0, 1]
    reach = cell
    best = np.inf
    while best == np.inf:
        i0, i1 = _cell_range(px - reach, px + reach, grid[0], cell, nx)
        j0, j1 = _cell_range(py - reach, py + reach, grid[1], cell, ny)
        for ci in range(i0, i1 + 1):
            for cj in range(j0, j1 + 1):
                c = ci * ny + cj
                for q in range(cell_start[c], cell_start[c + 1]):
                    k = cell_items[q]
                    for i in range(len(path) - 1):
                        d = ring_leg_distance(path[i, 0], path[i, 1], path[i + 1, 0],
                                              path[i + 1, 1], xs, ys, ring_off, poly_ring[k],
                                              poly_ring[k + 1])
                        if d < dist[k]:
                            dist[k] = d
                    best = min(best, dist[k])
        if i0 == 0 and j0 == 0 and i1 == nx - 1 and j1 == ny - 1:
            break  # the whole grid seen
        reach *= 2.0
    return best


@kernel
def grid_candidates(path, xs, ys, ring_off, poly_ring, boxes, grid, cell_start, cell_items,
                    scale):  # pragma: no cover - compiled
    """Return the polygons that may be nearest to the polyline ``path``, a reach, their legs.

    Those within ``2 tol`` of the least computed distance, with ``tol = 1e-9 (s + scale + 1)``
    (``s`` the path's largest |coordinate|, ``scale`` the boxes'), the allowance of
    :func:`igpath.kernels.pathcheck.candidate_tolerance`. The reach, the least plus
    ``4 tol``, exceeds GEOS's clearance by ``3 tol`` or more: a leg whose box is farther
    than that from a polygon's cannot be nearest to it (:func:`geos_rings_distance`). The
    legs: per candidate, the first and last leg whose box lies within that reach of its box
    (the legs outside that range are farther). Without a grid every polygon is measured.
    """
    n = len(boxes)
    tol = 1e-9 * (_path_scale(path) + scale + 1.0)
    dist = np.full(n, np.inf)
    best = np.inf
    legs = len(path) - 1
    seen = np.full(n, -1, dtype=np.int64)  # the last leg measured to each polygon
    legs_of = np.full((n, 2), -1, dtype=np.int64)  # legs within reach: first, last
    if grid[2] <= 0.0:
        for i in range(legs):
            ax, ay, bx, by = path[i, 0], path[i, 1], path[i + 1, 0], path[i + 1, 1]
            for k in range(n):
                if _box_gap(ax, ay, bx, by, boxes[k]) > min(best, dist[k]) + 2.0 * tol:
                    continue
                d = ring_leg_distance(ax, ay, bx, by, xs, ys, ring_off, poly_ring[k],
                                      poly_ring[k + 1])
                if d < dist[k]:
                    dist[k] = d
                    best = min(best, d)
        near = np.flatnonzero(dist <= best + 2.0 * tol)
        span = np.empty((len(near), 2), dtype=np.int64)
        span[:, 0], span[:, 1] = 0, legs - 1
        return near, best + 4.0 * tol, span
    for i in range(legs):  # a first bound: the polygons sharing a cell with the path
        best = _visit_leg(i, path, -1.0, xs, ys, ring_off, poly_ring, boxes, grid, cell_start,
                          cell_items, dist, seen, legs_of, best, tol)
    if best == np.inf:
        best = _bound_near_start(path, xs, ys, ring_off, poly_ring, boxes, grid, cell_start,
                                 cell_items, dist, tol)
    reach = best + 4.0 * tol  # every polygon that can be within 2 tol of the least
    for i in range(legs):
        best = _visit_leg(i, path, reach, xs, ys, ring_off, poly_ring, boxes, grid, cell_start,
                          cell_items, dist, seen, legs_of, best, tol)
    near = np.flatnonzero(dist <= best + 2.0 * tol)
    return near, best + 4.0 * tol, legs_of[near]


# -- GEOS's distance to a polygon with holes, operation for operation --------------------------
# As igpath.kernels.pathcheck.geos_polygon_distance for one ring, and GEOS's DistanceOp for a
# polygon: 0 when the line's first point is not in the polygon's exterior; else its facet
# distance over the rings in GEOS's order (shell, then holes), each ring skipped when the
# line's envelope is farther than the least so far, then leg by leg and edge by edge with the
# same envelope tests. The rings are walked as GEOS has them (RingPack.gxs / gys).


@leaf_kernel
def _outside(px, py, xs, ys, ring_off, r0, r1):  # pragma: no cover - compiled
    """1 if p is certainly in the polygon's exterior, 0 if not (boundary or interior), UNSURE."""
    for r in range(r0, r1):
        lo, hi = ring_off[r], ring_off[r + 1]
        for k in range(lo, hi):
            k1 = k + 1 if k + 1 < hi else lo
            cx, cy, dx, dy = xs[k], ys[k], xs[k1], ys[k1]
            if min(cx, dx) <= px <= max(cx, dx) and min(cy, dy) <= py <= max(cy, dy):
                s = orient_sign(cx, cy, dx, dy, px, py)
                if s == UNSURE:
                    return UNSURE
                if s == 0:
                    return 0  # on this edge
    inside = _point_inside(px, py, xs, ys, ring_off, r0, r1)
    return UNSURE if inside == UNSURE else 1 - inside


@leaf_kernel
def geos_rings_distance(path, xs, ys, ring_off, r0, r1, box, reach, first, last
                        ):  # pragma: no cover - compiled
    """Return ``shapely.distance(LineString(path), polygon)`` for the rings r0:r1.

    ``xs``/``ys`` hold the rings as GEOS has them (not closed), shell first; ``box`` is the
    polygon's bounding box. -1.0 where the first point's side is not certified or GEOS
    would divide by an underflowed zero (the caller asks GEOS).

    Legs whose box is farther than ``reach`` from the polygon's are left out (``inf``: none
    is), and so are those outside legs ``first``–``last`` (which the caller knows to be
    farther). When GEOS's answer is below ``reach`` by far more than the rounding, that changes
    nothing: such a leg's distances all exceed GEOS's answer, so they are never the least;
    they only lower GEOS's running least, which makes it skip pairs — but a pair skipped only
    thanks to them has an envelope gap above ``reach``, so it is not the least either.
    Every pair GEOS measures is measured here, and the extra ones are farther: the same least.
    """
    out = _outside(path[0, 0], path[0, 1], xs, ys, ring_off, r0, r1)
    if out == UNSURE:
        return -1.0
    if out == 0:
        return 0.0
    pminx, pminy, pmaxx, pmaxy = np.inf, np.inf, -np.inf, -np.inf
    for i in range(len(path)):
        pminx, pmaxx = min(pminx, path[i, 0]), max(pmaxx, path[i, 0])
        pminy, pmaxy = min(pminy, path[i, 1]), max(pmaxy, path[i, 1])
    least = np.inf
    reach2 = reach * reach
    for r in range(r0, r1):
        lo, hi = ring_off[r], ring_off[r + 1]
        rminx, rminy, rmaxx, rmaxy = box[0], box[1], box[2], box[3]
        if r > r0:  # a hole's own envelope
            rminx, rminy, rmaxx, rmaxy = np.inf, np.inf, -np.inf, -np.inf
            for k in range(lo, hi):
                rminx, rmaxx = min(rminx, xs[k]), max(rmaxx, xs[k])
                rminy, rmaxy = min(rminy, ys[k]), max(rmaxy, ys[k])
        if np.sqrt(_geos_box_gap2(pminx, pminy, pmaxx, pmaxy, rminx, rminy, rmaxx, rmaxy)
                   ) > least:
            continue
        for i in range(first, last + 1):
            ax, ay, bx, by = path[i, 0], path[i, 1], path[i + 1, 0], path[i + 1, 1]
            gx = max(0.0, max(box[0] - max(ax, bx), min(ax, bx) - box[2]))
            gy = max(0.0, max(box[1] - max(ay, by), min(ay, by) - box[3]))
            if gx * gx + gy * gy > reach2:
                continue  # a far leg (see above)
            least = leg_ring_least(ax, ay, bx, by, rminx, rminy, rmaxx, rmaxy, xs, ys, lo, hi,
                                   least)
            if least <= 0.0:
                return least
    return least


@leaf_kernel
def geos_distance_among(path, xs, ys, ring_off, poly_ring, boxes, near, reach, legs
                        ):  # pragma: no cover - compiled
    """Return the least :func:`geos_rings_distance` over the polygons ``near``; -1.0: ask GEOS.

    ``reach`` and ``legs``: :func:`grid_candidates`'s.
    """
    least = np.inf
    for j in range(len(near)):
        k = near[j]
        if legs[j, 0] < 0:
            continue  # no leg within reach (cannot happen for a nearest one)
        d = geos_rings_distance(path, xs, ys, ring_off, poly_ring[k], poly_ring[k + 1], boxes[k],
                                reach, legs[j, 0], legs[j, 1])
        if d < 0.0:
            return -1.0
        least = min(least, d)
    return least
